"""Helpers for LLM tests that run the real CLI in a subprocess."""

from __future__ import annotations

import os
import subprocess
import sys


def clean_env(**extra: str) -> dict[str, str]:
    """This process's environment without any LLM settings, plus `extra`."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("OPENAI_", "UNIDOMAIN_")) and k != "XDG_CACHE_HOME"}
    env.update(extra)
    return env


def run_cli(
    args: list[str], env: dict[str, str], timeout: float = 60.0
) -> subprocess.CompletedProcess[bytes]:
    """Run the real `unidomain` entry point in a subprocess."""
    return subprocess.run(
        [sys.executable, "-c", "from unidomain.cli import main; main()", *args],
        env=env, capture_output=True, timeout=timeout, check=False,
    )
