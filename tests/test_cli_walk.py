"""Every command and sub-command, called wrongly: a usage message and exit 2, never a traceback.

The walk reads the command tree from the app itself, so a command added later is walked too.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import click
import pytest
import typer.main

from unidomain.cli import app, main

ROOT = Path(__file__).resolve().parents[1]


def _walk(
    cmd: click.Command, path: tuple[str, ...] = ()
) -> list[tuple[tuple[str, ...], click.Command]]:
    out = [(path, cmd)]
    if isinstance(cmd, click.Group):
        for name in sorted(cmd.commands):
            out += _walk(cmd.commands[name], (*path, name))
    return out


COMMANDS = _walk(typer.main.get_command(app))
IDS = [" ".join(p) or "unidomain" for p, _ in COMMANDS]


def _needs_arguments(cmd: click.Command) -> bool:
    return isinstance(cmd, click.Group) or any(p.required for p in cmd.params)


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    out = capsys.readouterr()
    code = exc.value.code if isinstance(exc.value.code, int) else 1
    return code, out.out + out.err


def test_the_walk_finds_every_stage() -> None:
    names = {p[0] for p, _ in COMMANDS if p}
    assert {"check", "solve", "graph", "fmt", "doctor", "keyframes", "llm", "fuse"} <= names
    assert len(COMMANDS) >= 10


@pytest.mark.parametrize("path", [p for p, _ in COMMANDS], ids=IDS)
def test_bogus_option_is_a_usage_error(
    path: tuple[str, ...], capsys: pytest.CaptureFixture[str]
) -> None:
    code, text = _run([*path, "--no-such-option-xyz"], capsys)
    assert code == 2, text
    assert "Traceback" not in text
    assert "Usage:" in text and "No such option" in text


@pytest.mark.parametrize(("path", "cmd"), COMMANDS, ids=IDS)
def test_no_arguments(
    path: tuple[str, ...], cmd: click.Command, capsys: pytest.CaptureFixture[str]
) -> None:
    if not _needs_arguments(cmd):
        pytest.skip("runs without arguments by design")
    code, text = _run(list(path), capsys)
    assert code == 2, text
    assert "Traceback" not in text
    assert "Usage:" in text


@pytest.mark.parametrize(("path", "cmd"), COMMANDS, ids=IDS)
def test_help_is_clean_and_names_exit_codes(
    path: tuple[str, ...], cmd: click.Command, capsys: pytest.CaptureFixture[str]
) -> None:
    code, text = _run([*path, "--help"], capsys)
    assert code == 0, text
    for artefact in ("<bool>", "<list[", "{INPUT", "...}...", "<class "):
        assert artefact not in text, (artefact, text)
    if not isinstance(cmd, click.Group):
        assert re.search(r"[Ee]xit codes?", text), f"{' '.join(path)} --help names no exit codes"


def test_unknown_command_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    code, text = _run(["no-such-command"], capsys)
    assert code == 2 and "No such command" in text and "Traceback" not in text


def test_installed_entry_point_gives_exit_2_not_a_traceback() -> None:
    # The real process path: the console script's `main`, stdout and stderr as a user sees them.
    p = subprocess.run(
        [sys.executable, "-m", "unidomain", "solve"], capture_output=True, text=True, timeout=60
    )
    assert p.returncode == 2
    assert "Traceback" not in p.stderr and "Missing argument" in p.stderr


def test_a_bug_is_one_line_with_exit_3(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import unidomain.doctor as doctor

    def broken(**_: object) -> dict[str, object]:
        raise ZeroDivisionError("simulated bug")

    monkeypatch.delenv("UNIDOMAIN_DEBUG", raising=False)
    monkeypatch.setattr(doctor, "collect", broken)
    code, text = _run(["doctor", "--json"], capsys)
    assert code == 3
    assert "Traceback" not in text
    assert "internal error: ZeroDivisionError: simulated bug" in text
