"""The README's quick-start commands and Python example run and behave as documented."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _section(title: str) -> str:
    m = re.search(rf"^## {re.escape(title)}\n(.*?)(?=^## |\Z)", README, re.S | re.M)
    assert m, f"README has no '## {title}' section"
    return m.group(1)


def _blocks(text: str, lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", text, re.S)


def _commands() -> list[tuple[str, int]]:
    out = []
    for block in _blocks(_section("Quick start"), "bash"):
        for line in block.splitlines():
            line = line.strip()
            if not line.startswith("unidomain "):
                continue
            m = re.search(r"#\s*exit (\d+)\s*$", line)
            code = int(m.group(1)) if m else 0
            out.append((line.split("  #")[0].strip(), code))
    return out


def test_install_and_test_commands_are_documented() -> None:
    assert 'pip install -e ".[dev]"' in _section("Install")
    assert "pytest -n 2" in _section("Test")
    ci = (ROOT / ".ci" / "run").read_text()
    assert 'pip install -e ".[dev]"' in ci and "pytest -n 2" in ci


@pytest.mark.parametrize(("command", "code"), _commands(), ids=lambda x: str(x)[:60])
def test_quick_start_command(command: str, code: int) -> None:
    args = shlex.split(command)[1:]
    p = subprocess.run(
        [sys.executable, "-m", "unidomain", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == code, (command, p.stdout[-2000:], p.stderr[-2000:])
    assert "Traceback" not in p.stderr


def test_python_example(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    blocks = _blocks(_section("PDDL support"), "python")
    assert blocks
    exec(compile(blocks[0], "README.md", "exec"), {})
