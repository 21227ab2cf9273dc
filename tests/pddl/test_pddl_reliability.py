"""Regressions of issue 9 (hostile inputs) for the PDDL core, each from its reproduction."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from unidomain.cli import main

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "data" / "examples"


def cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    """Run `unidomain ARGS` in process: (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as exc:
        main(list(args))
    out, err = capsys.readouterr()
    code = exc.value.code
    return (code if isinstance(code, int) else 0), out, err


def assert_clean_failure(code: int, err: str, expected: int = 2) -> None:
    """A one-line error, the expected exit code, no traceback."""
    assert code == expected, err
    assert "Traceback" not in err and "internal error" not in err, err


# --- item 4: unbounded reads -----------------------------------------------------------------


def test_check_dev_zero_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = cli(capsys, "check", "/dev/zero")
    assert_clean_failure(code, err)
    assert "/dev/zero: is a device" in err


def test_check_fifo_and_directory_are_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    fifo = tmp_path / "domain.pddl"
    os.mkfifo(fifo)
    code, _, err = cli(capsys, "check", str(fifo))
    assert_clean_failure(code, err)
    assert "is a pipe" in err
    code, _, err = cli(capsys, "check", str(tmp_path))
    assert_clean_failure(code, err)
    assert "is a directory" in err


def test_check_refuses_a_file_past_the_limit(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    big = tmp_path / "big.pddl"
    big.write_text("(define (domain d)\n" + " " * 5000 + ")\n")
    monkeypatch.setenv("UNIDOMAIN_MAX_INPUT_MB", "0.001")
    code, _, err = cli(capsys, "check", str(big))
    assert_clean_failure(code, err)
    assert "big.pddl: larger than the input limit" in err
    monkeypatch.setenv("UNIDOMAIN_MAX_INPUT_MB", "1")
    code, out, _ = cli(capsys, "check", "--json", str(big))
    assert code == 0 and json.loads(out)["ok"]
