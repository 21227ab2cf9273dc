"""`keyframes -o DIR` that cannot be written: one clear error before any work, exit 2."""

from __future__ import annotations

import errno
import os
import tempfile
from pathlib import Path

import pytest
from kf_testutil import encode_video, moving_frames
from typer.testing import CliRunner

from unidomain.cli import app
from unidomain.keyframes import batch


def _run(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(app, ["keyframes", *args, "--quiet"])
    assert not result.exception or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.stderr


def _no_work(monkeypatch: pytest.MonkeyPatch) -> list[object]:
    calls: list[object] = []

    def iter_sources(*args: object, **kwargs: object) -> list[object]:
        calls.append((args, kwargs))
        return []

    monkeypatch.setattr(batch, "iter_sources", iter_sources)
    return calls


def test_output_that_is_a_file_or_under_a_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    calls = _no_work(monkeypatch)
    (tmp_path / "file").write_text("x")
    code, stderr = _run("missing.mp4", "-o", str(tmp_path / "file"))
    assert (
        code == 2 and stderr == f"error: {tmp_path / 'file'}: output exists and is not a folder\n"
    )
    code, stderr = _run("missing.mp4", "-o", str(tmp_path / "file" / "sub" / "dir"))
    assert code == 2 and "cannot create the output folder" in stderr and "is a file" in stderr
    assert stderr.count("\n") == 1 and "Traceback" not in stderr
    assert calls == []  # no input was even looked at


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_read_only_output_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    calls = _no_work(monkeypatch)
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        for target in (ro, ro / "new"):
            code, stderr = _run("missing.mp4", "-o", str(target))
            assert code == 2 and "is not writable" in stderr and "Traceback" not in stderr
    finally:
        ro.chmod(0o755)
    assert calls == []


def test_read_only_mount_is_caught_by_a_real_write(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A read-only mount passes permission checks; writing a probe file is what fails."""
    calls = _no_work(monkeypatch)

    def read_only(*_args: object, **_kwargs: object) -> tuple[int, str]:
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    code, stderr = _run("missing.mp4", "-o", str(tmp_path / "out"))
    assert code == 2
    assert (
        stderr
        == f"error: {tmp_path / 'out'}: output folder is not writable: Read-only file system\n"
    )
    assert calls == []


def test_writable_output_leaves_no_probe_file(tmp_path: Path) -> None:
    video = encode_video(tmp_path / "v.mp4", moving_frames(12))
    code, _ = _run(str(video), "-o", str(tmp_path / "a" / "b"), "--no-plot")
    assert code == 0
    assert sorted(p.name for p in (tmp_path / "a" / "b").iterdir()) == ["status.jsonl", "v"]
