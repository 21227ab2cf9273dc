"""Atomic writes: content replaced whole, no temp files left, normal file mode."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from unidomain.errors import InputError
from unidomain.files import (
    DEFAULT_MAX_INPUT_MB,
    MAX_INPUT_ENV,
    atomic_write_json,
    atomic_write_text,
    check_writable_file,
    max_input_bytes,
    read_bytes_limited,
    read_text_limited,
)


def test_atomic_write_replaces_and_leaves_nothing(tmp_path: Path) -> None:
    target = tmp_path / "sub" / "out.txt"
    atomic_write_text(target, "one")
    atomic_write_text(target, "two")
    assert target.read_text() == "two"
    assert sorted(p.name for p in target.parent.iterdir()) == ["out.txt"]
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask


def test_failed_write_keeps_old_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "o.json"
    atomic_write_json(target, {"a": 1})

    def crash(*_args: str) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError, match="disk full"):
        atomic_write_json(target, {"a": 2})
    assert target.read_text() == '{\n  "a": 1\n}\n'
    assert [p.name for p in tmp_path.iterdir()] == ["o.json"]


# --- size-limited reads (issue 9, item 4: `unidomain check /dev/zero` grew to 13 GB) ---------


def test_read_limited_reads_regular_files(tmp_path: Path) -> None:
    f = tmp_path / "a.pddl"
    f.write_bytes("\ufeff(define (domain d))\n".encode())
    assert read_text_limited(f) == "(define (domain d))\n"  # the BOM is dropped
    assert read_bytes_limited(f, limit=len(f.read_bytes())) == f.read_bytes()


def test_read_limited_refuses_past_the_limit(tmp_path: Path) -> None:
    f = tmp_path / "big.pddl"
    f.write_bytes(b"x" * 101)
    with pytest.raises(InputError, match=r"big\.pddl: larger than the input limit"):
        read_text_limited(f, limit=100)


def test_limit_from_the_environment(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    f = tmp_path / "f.txt"
    f.write_bytes(b"y" * 2000)
    monkeypatch.setenv(MAX_INPUT_ENV, "0.001")
    assert max_input_bytes() == 1000
    with pytest.raises(InputError, match="UNIDOMAIN_MAX_INPUT_MB"):
        read_text_limited(f)
    monkeypatch.setenv(MAX_INPUT_ENV, "0.002")
    assert len(read_text_limited(f)) == 2000
    monkeypatch.delenv(MAX_INPUT_ENV)
    assert max_input_bytes() == DEFAULT_MAX_INPUT_MB * 10**6
    for bad in ("zero", "0", "-3", "nan", "inf"):
        monkeypatch.setenv(MAX_INPUT_ENV, bad)
        with pytest.raises(InputError, match="positive number"):
            max_input_bytes()


def test_read_limited_refuses_what_never_ends(tmp_path: Path) -> None:
    """A device (/dev/zero), a FIFO nobody writes to, a directory: refused at once, by name."""
    with pytest.raises(InputError, match=r"/dev/zero: is a device"):
        read_text_limited("/dev/zero")
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match=r"pipe: is a pipe \(FIFO\)"):
        read_text_limited(fifo)
    with pytest.raises(InputError, match="is a directory"):
        read_text_limited(tmp_path)
    with pytest.raises(InputError, match="no such file"):
        read_text_limited(tmp_path / "missing.pddl")


# --- output paths checked before the work (issue 9, item 15) ---------------------------------


def test_check_writable_file(tmp_path: Path) -> None:
    check_writable_file(tmp_path / "new" / "deeper" / "out.html")  # folders get created
    existing = tmp_path / "x.txt"
    existing.write_text("x")
    check_writable_file(existing)
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no probe left
    with pytest.raises(InputError, match="is a directory"):
        check_writable_file(tmp_path)
    existing.chmod(0o444)
    with pytest.raises(InputError, match=r"x\.txt: is read-only"):
        check_writable_file(existing)
    with pytest.raises(InputError, match="is not a directory"):
        check_writable_file(existing / "below.txt")
    with pytest.raises(InputError, match="cannot write it"):
        check_writable_file("/proc/unidomain-probe.html")
