"""Hostile inputs (issue 9): truncated videos, frames of different sizes, bad LeRobot metadata."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from kf_testutil import moving_frames
from PIL import Image
from typer.testing import CliRunner

from unidomain.cli import app
from unidomain.keyframes.synthetic import SceneConfig, write_video

FRAMES = 120


def run_cli(*args: str) -> tuple[int, list[dict[str, Any]], str]:
    result = CliRunner().invoke(app, ["keyframes", *args, "--quiet", "--json", "--no-plot"])
    assert not result.exception or isinstance(result.exception, SystemExit), result.exception
    assert "Traceback" not in result.stderr
    data = json.loads(result.stdout) if result.stdout.strip() else []
    return result.exit_code, data, result.stderr


@pytest.fixture(scope="module")
def truncated(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A rendered 120-frame faststart mp4 (index at the front) with its second half cut off."""
    folder = tmp_path_factory.mktemp("truncated")
    cfg = SceneConfig(width=128, height=96, durations=(20, 10, 18, 20, 18, 10, 24), noise=1.0)
    assert cfg.length == FRAMES
    whole = folder / "whole.mp4"
    write_video(cfg, whole, crf=23, preset="veryfast", container_options={"movflags": "faststart"})
    data = whole.read_bytes()
    assert data.index(b"moov") < data.index(b"mdat")  # faststart: the index comes first
    cut = folder / "cut.mp4"
    cut.write_bytes(data[: len(data) // 2])
    return cut


def test_truncated_faststart_mp4_fails_naming_both_counts(truncated: Path, tmp_path: Path) -> None:
    good = truncated.with_name("whole.mp4")
    out = tmp_path / "out"
    code, data, stderr = run_cli(str(truncated), str(good), "-o", str(out))
    assert code == 2
    assert [d["status"] for d in data] == ["failed", "done"]
    error = data[0]["error"]
    assert str(truncated) in error and f"of the {FRAMES} frames" in error
    decoded = int(error.split("decoded ")[1].split(" ")[0])
    assert 0 < decoded < FRAMES // 2
    assert "--allow-truncated" in error
    assert [line for line in stderr.splitlines() if line.startswith("error:")] == [
        f"error: {error}"
    ]
    assert data[1]["frames"] == FRAMES
    assert sorted(p.name for p in out.iterdir()) == ["status.jsonl", "whole"]  # nothing of cut


def test_truncated_single_threaded_decoding_fails_too(truncated: Path, tmp_path: Path) -> None:
    """With workers the decoder runs single-threaded and raises instead of stopping quietly."""
    good = truncated.with_name("whole.mp4")
    code, data, _ = run_cli(str(truncated), str(good), "-o", str(tmp_path / "o"), "-j", "2")
    assert code == 2 and data[0]["status"] == "failed"
    assert str(truncated) in data[0]["error"] and f"of the {FRAMES} frames" in data[0]["error"]


def test_allow_truncated_keeps_the_frames_with_a_warning(truncated: Path, tmp_path: Path) -> None:
    code, data, stderr = run_cli(str(truncated), "-o", str(tmp_path / "o"), "--allow-truncated")
    assert code == 0
    [item] = data
    assert item["status"] == "done" and 0 < item["frames"] < FRAMES // 2
    [warning] = item["warnings"]
    assert str(truncated) in warning and f"of the {FRAMES} frames" in warning
    assert f"warning: {warning}" in stderr.splitlines()
    record = json.loads(Path(item["energy"]).read_text())
    assert record["warnings"] == [warning]
    assert record["announced_frames"] == FRAMES and record["frames"] == item["frames"]
    assert len(record["energies"]) == item["frames"]
    # Resume: the skipped item still reports its warning; without the flag it is redone.
    code, again, _ = run_cli(str(truncated), "-o", str(tmp_path / "o"), "--allow-truncated")
    assert again[0]["status"] == "skipped" and again[0]["warnings"] == [warning]
    code, strict, _ = run_cli(str(truncated), "-o", str(tmp_path / "o"))
    assert code == 2 and strict[0]["status"] == "failed"


def test_complete_videos_have_no_warnings(truncated: Path, tmp_path: Path) -> None:
    code, data, _ = run_cli(str(truncated.with_name("whole.mp4")), "-o", str(tmp_path / "o"))
    assert code == 0 and data[0]["warnings"] == [] and data[0]["frames"] == FRAMES
    record = json.loads(Path(data[0]["energy"]).read_text())
    assert record["warnings"] == [] and record["announced_frames"] == FRAMES


def test_frames_of_different_sizes_are_refused_naming_the_frame(tmp_path: Path) -> None:
    folder = tmp_path / "mixed"
    folder.mkdir()
    frames = moving_frames(8, seed=3)
    for i, rgb in enumerate(frames):
        if i == 5:
            rgb = np.ascontiguousarray(rgb[:40, :60])
        Image.fromarray(rgb).save(folder / f"f{i}.png")
    code, data, stderr = run_cli(str(folder), "-o", str(tmp_path / "o"))
    assert code == 2 and data[0]["status"] == "failed"
    error = data[0]["error"]
    assert error.startswith(str(folder / "f5.png")) and "60x40" in error and "64x48" in error
    assert "first frame f0.png" in error
    assert stderr.count("error:") == 1
    assert not (tmp_path / "o" / "mixed").exists()


def test_a_frame_of_another_size_in_any_source_is_refused(tmp_path: Path) -> None:
    from collections.abc import Generator

    from unidomain.keyframes.config import KeyframeConfig
    from unidomain.keyframes.extract import extract
    from unidomain.keyframes.sources import Frame, Source, SourceError, SourceKind

    class Resizing(Source):
        def frames(self) -> Generator[Frame, None, None]:
            for i, size in enumerate([(8, 6), (8, 6), (4, 3)]):
                yield Frame(i, i, Image.new("RGB", size, (i, i, i)))

    with pytest.raises(
        SourceError, match=r"stream\.mp4: frame 2 is 4x3 but the first frame is 8x6"
    ):
        extract(
            Resizing("s", tmp_path / "stream.mp4", SourceKind.VIDEO), tmp_path, KeyframeConfig()
        )
    assert list(tmp_path.iterdir()) == []


def test_fewer_frames_reaching_the_announced_end_are_not_a_shortfall(tmp_path: Path) -> None:
    """An edit list hides leading frames: fewer than announced, but the video is complete."""
    from unidomain.keyframes.sources import SourceKind, VideoSource

    source = VideoSource("v", tmp_path / "v.mp4", SourceKind.VIDEO, fps=30.0)
    source.announced_frames, source.announced_end_s = 120, 4.0
    source.last_time = 3.9667
    assert source.truncation(110) is None
    source.last_time = 2.0
    assert (
        source.truncation(61)
        == f"{tmp_path / 'v.mp4'}: decoded 61 of the 120 frames its container announces"
    )
    assert source.truncation(120) is None
    ranged = VideoSource(
        "r", tmp_path / "r.mp4", SourceKind.LEROBOT, fps=10.0, start_s=1.0, end_s=3.0
    )
    ranged.last_time = 1.9
    assert "runs to 3.000 s" in (ranged.truncation(10) or "")
    ranged.last_time = 2.9
    assert ranged.truncation(20) is None
