"""SIGTERM and Ctrl-C to any command: one line, exit 143 / 130, no child left behind."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _children_named(marker: str) -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().decode(errors="replace")
        except OSError:
            continue
        if marker in cmdline:
            found.append(int(entry.name))
    return found


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_fuse_stops_cleanly_on_a_signal(tmp_path: Path, sig: int, code: int) -> None:
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    env = {**os.environ, "TMPDIR": str(tmp)}
    inputs = sorted(str(p) for p in (ROOT / "data" / "atomic").iterdir())
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "unidomain",
            "fuse",
            *inputs,
            "-o",
            str(tmp_path / "out"),
            "--embedder",
            "hash",
            "--no-png",
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not any(tmp.iterdir()):
        time.sleep(0.02)  # wait until planner runs have started (they use TMPDIR)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert f"interrupted by {signal.Signals(sig).name}" in err and "Traceback" not in err
    time.sleep(0.2)
    assert _children_named(str(tmp)) == []
    assert list(tmp.iterdir()) == []
