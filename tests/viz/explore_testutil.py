"""Helpers for the explorer tests: stage outputs made once per session, in temporary folders."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "data"
BENCHMARKS = REPO / "benchmarks"


def run_cli(*args: str, cwd: Path = REPO, timeout: float = 300) -> subprocess.CompletedProcess:
    """`python -m unidomain ARGS` with this checkout's code first on the path."""
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    env.pop("UNIDOMAIN_CONFIG", None)
    return subprocess.run(
        [sys.executable, "-m", "unidomain", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def paper_domain(out: Path) -> Path:
    """The generated paper-size domain folder (benchmarks/paper_domain.py)."""
    sys.path.insert(0, str(BENCHMARKS))
    try:
        import paper_domain as gen
    finally:
        sys.path.remove(str(BENCHMARKS))
    return gen.write(out)
