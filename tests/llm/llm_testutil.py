"""Helpers for LLM tests that run the real CLI in a subprocess."""

from __future__ import annotations

import os
import subprocess
import sys


def clean_env(**extra: str) -> dict[str, str]:
    """This process's environment without any LLM settings, plus `extra`."""
    env = {
        k: v
        for k, v in os.environ.items()
        if not k.startswith(("OPENAI_", "UNIDOMAIN_")) and k != "XDG_CACHE_HOME"
    }
    env.update(extra)
    return env


def run_cli(
    args: list[str], env: dict[str, str], timeout: float = 60.0
) -> subprocess.CompletedProcess[bytes]:
    """Run the real `unidomain` entry point in a subprocess."""
    return subprocess.run(
        [sys.executable, "-c", "from unidomain.cli import main; main()", *args],
        env=env,
        capture_output=True,
        timeout=timeout,
        check=False,
    )


def call_main(
    args: list[str], env: dict[str, str], monkeypatch: object, capsys: object
) -> tuple[int, str, str]:
    """Run the real entry point `unidomain.cli.main` in this process (faster than a subprocess).

    `env` replaces every OPENAI_* and UNIDOMAIN_* variable. Returns (exit code, stdout, stderr).
    """
    import pytest

    assert isinstance(monkeypatch, pytest.MonkeyPatch)
    for name in list(os.environ):
        if name.startswith(("OPENAI_", "UNIDOMAIN_")) or name == "XDG_CACHE_HOME":
            monkeypatch.delenv(name)
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    monkeypatch.setattr(sys, "argv", ["unidomain", *args])
    from unidomain.cli import main

    with pytest.raises(SystemExit) as info:
        main()
    out = capsys.readouterr()  # type: ignore[attr-defined]
    code = info.value.code
    return (code if isinstance(code, int) else 0), out.out, out.err
