"""A small pretraining batch against the fake server, and how to compare its outputs."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "pretrain"))

import contextlib

from pretrain_testutil import script_item, write_keyframes

from unidomain.status import load_status
from unidomain.testing.fakeserver import FakeOpenAIServer

ROOT = Path(__file__).resolve().parents[2]
ITEMS = 4
TESTS = 3  # test problems per round
VOLATILE = ("latency_s", "recorded_latency_s", "cached", "seconds", "time", "time_s")


def instruction(i: int) -> str:
    """The instruction of item i (distinct, so the script answers each item)."""
    return f"Put item {i} on the rack."


def make_manifest(tmp: Path, count: int = ITEMS) -> Path:
    """`count` items with three keyframes each; the manifest path."""
    rows = []
    for i in range(count):
        write_keyframes(tmp / f"d{i}" / "keyframes")
        rows.append({"id": f"d{i}", "instruction": instruction(i), "path": f"d{i}"})
    path = tmp / "manifest.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return path


def script(server: FakeOpenAIServer, count: int = ITEMS) -> None:
    """Answers for every item: each passes in one round."""
    for i in range(count):
        script_item(server, instruction(i))


def _normal(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _normal(v) for k, v in value.items() if k not in VOLATILE}
    if isinstance(value, list):
        return [_normal(v) for v in value]
    return value


def outputs(out: Path) -> dict[str, bytes]:
    """Every item file under domains/ and failed/; trace lines without timings and cache use."""
    files: dict[str, bytes] = {}
    for sub in ("domains", "failed"):
        for path in sorted((out / sub).rglob("*")) if (out / sub).is_dir() else []:
            if not path.is_file():
                continue
            data = path.read_bytes()
            if path.name == "trace.jsonl":
                lines = [
                    json.dumps(_normal(json.loads(x)), sort_keys=True) for x in data.splitlines()
                ]
                data = "\n".join(lines).encode()
            files[str(path.relative_to(out))] = data
    return files


def status_counts(out: Path) -> Counter[str]:
    """How many status lines each id has."""
    text = (out / "status.jsonl").read_text() if (out / "status.jsonl").is_file() else ""
    return Counter(json.loads(line)["id"] for line in text.splitlines() if line.strip())


def env_for(server: FakeOpenAIServer, tmp: Path) -> dict[str, str]:
    """The environment of a CLI run against the fake server (no real keys or settings)."""
    env = {
        k: v
        for k, v in os.environ.items()
        if not k.startswith(("OPENAI_", "UNIDOMAIN_")) and k != "XDG_CACHE_HOME"
    }
    env.update(
        OPENAI_BASE_URL=server.base_url,
        UNIDOMAIN_CACHE_DIR=str(tmp / "cache"),
        UNIDOMAIN_LLM_BACKOFF_BASE="0.01",
        UNIDOMAIN_LLM_MODEL="fake-model",
        PYTHONPATH=str(ROOT / "src"),
    )
    return env


def cli(manifest: Path, out: Path, *extra: str) -> list[str]:
    """The `unidomain pretrain` command line."""
    return [
        sys.executable,
        "-m",
        "unidomain",
        "pretrain",
        str(manifest),
        "-o",
        str(out),
        "-q",
        "--tests",
        str(TESTS),
        "--planner-time",
        "5",
        *extra,
    ]


def wait_for(condition: Callable[[], bool], timeout: float = 90.0) -> None:
    """Poll until `condition()` holds (AssertionError after `timeout`)."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError("timed out waiting")
        time.sleep(0.02)


def finished(out: Path) -> int:
    """Items recorded in the status ledger."""
    return len(load_status(out / "status.jsonl"))


def pool_workers(parent: int) -> list[int]:
    """Process ids of the local pool's workers under `parent`."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmdline = (entry / "cmdline").read_bytes()
        except OSError:
            continue
        ppid = int(stat.rsplit(")", 1)[1].split()[1])
        if ppid == parent and b"spawn_main" in cmdline:
            found.append(int(entry.name))
    return found


def kill(pids: list[int], sig: int = signal.SIGKILL) -> None:
    """Send `sig` to each process (gone already is fine)."""
    for pid in pids:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, sig)


def start(cmd: list[str], env: dict[str, str]) -> subprocess.Popen[str]:
    """Start a driver (its own session, so signals reach it alone)."""
    return subprocess.Popen(
        cmd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
