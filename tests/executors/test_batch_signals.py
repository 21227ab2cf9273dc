"""SIGTERM to `plan-batch`, `eval --method` and `keyframes` with 2 workers: exit 143 within 5 s,
no new item started, and what finished kept (and skipped by a rerun where the batch resumes).

The pretraining batch, which also counts model requests, is tested in test_executor_faults.py.
"""

from __future__ import annotations

import json
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from exec_testutil import start, wait_for

from unidomain.status import load_status

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "data"


def _env(tmp: Path) -> dict[str, str]:
    import os

    env = {k: v for k, v in os.environ.items() if not k.startswith(("OPENAI_", "UNIDOMAIN_"))}
    env.update(UNIDOMAIN_CACHE_DIR=str(tmp / "cache"), PYTHONPATH=str(ROOT / "src"))
    return env


def _plan_batch(tmp: Path) -> tuple[list[str], Path]:
    """`plan-batch --oracle` over the suite's tasks, 2 workers."""
    rows = []
    for task in sorted((DATA / "bench").glob("*/*/task.json")):
        rows.append({"id": task.parent.name, "instruction": "x", "path": str(task.parent)})
    manifest = tmp / "manifest.jsonl"
    manifest.write_text("".join(json.dumps(r) + "\n" for r in rows), encoding="utf-8")
    out = tmp / "out"
    argv = ["plan-batch", str(manifest), str(DATA / "meta"), "-o", str(out), "--oracle"]
    return [*argv, "--workers", "2"], out


def _keyframes(tmp: Path) -> tuple[list[str], Path]:
    """`keyframes` over 40 copies of the shipped frame folder, 2 workers."""
    inputs = []
    for i in range(40):
        copy = tmp / "inputs" / f"frames_{i:02d}"
        shutil.copytree(DATA / "examples" / "keyframes" / "pick_place_frames", copy)
        inputs.append(str(copy))
    out = tmp / "out"
    return ["keyframes", *inputs, "-o", str(out), "--workers", "2"], out


def _eval(tmp: Path) -> tuple[list[str], Path]:
    """`eval --method unidomain --grounding oracle` over the suite, 2 workers."""
    out = tmp / "out"
    argv = ["eval", "--suite", str(DATA / "bench"), "--method", "unidomain", "--meta"]
    argv.append(str(DATA / "meta"))
    return [*argv, "--grounding", "oracle", "-o", str(out), "--workers", "2"], out


def _recorded(out: Path) -> int:
    return len(load_status(out / "status.jsonl"))


def _plans(out: Path) -> int:
    return len(list((out / "plans").glob("*.plan"))) if (out / "plans").is_dir() else 0


BATCHES: dict[str, tuple[Callable[[Path], tuple[list[str], Path]], Callable[[Path], int]]] = {
    "plan-batch": (_plan_batch, _recorded),
    "keyframes": (_keyframes, _recorded),
    "eval": (_eval, _plans),
}


@pytest.mark.parametrize("name", sorted(BATCHES))
def test_sigterm_with_two_workers_stops_within_seconds(name: str, tmp_path: Path) -> None:
    build, done = BATCHES[name]
    argv, out = build(tmp_path)
    env = _env(tmp_path)
    proc = start([sys.executable, "-m", "unidomain", *argv], env)
    wait_for(lambda: done(out) >= 1 or proc.poll() is not None, timeout=240)
    assert proc.poll() is None, proc.communicate()[1]
    signalled = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    elapsed = time.monotonic() - signalled
    assert proc.returncode == 143, err
    assert "Traceback" not in err
    assert elapsed <= 5.0, f"{name} took {elapsed:.1f} s to stop"
    stopped_at = done(out)
    time.sleep(1.0)
    assert done(out) == stopped_at, "work went on after the driver exited"
    if name == "eval":
        return  # eval keeps plan files, not a ledger: nothing to resume from
    recorded = load_status(out / "status.jsonl")
    assert recorded, "nothing that finished was recorded"
    rerun = subprocess.run(
        [sys.executable, "-m", "unidomain", *argv, "--json"],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert rerun.returncode in (0, 1), rerun.stderr
    again = load_status(out / "status.jsonl")
    assert set(recorded) <= set(again)
    for key, record in recorded.items():
        assert again[key] == record, f"{key}: a finished item was redone"
