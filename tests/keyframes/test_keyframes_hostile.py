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


# ----------------------------------------------------------------------------- LeRobot metadata


def _dataset(root: Path, **info_changes: Any) -> Path:
    from kf_lerobot import build_v21

    build_v21(root)
    info_path = root / "meta" / "info.json"
    info = json.loads(info_path.read_text())
    info.update(info_changes)
    info_path.write_text(json.dumps(info))
    return root


def _errors(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if line.startswith("error:")]


def test_fractional_chunks_size_is_one_bad_input_and_the_batch_goes_on(tmp_path: Path) -> None:
    bad = _dataset(tmp_path / "bad", chunks_size=0.5)
    good = _dataset(tmp_path / "good")
    code, data, stderr = run_cli(str(bad), str(good), "-o", str(tmp_path / "o"))
    assert code == 2
    assert [d["status"] for d in data] == ["failed", "done", "done"]
    info = bad / "meta" / "info.json"
    assert data[0]["error"] == (f"{info}: chunks_size: Input should be a valid integer (got 0.5)")
    assert _errors(stderr) == [f"error: {data[0]['error']}"]


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"chunks_size": 0}, "chunks_size: Input should be greater than or equal to 1 (got 0)"),
        ({"fps": "fast"}, "fps: Input should be a valid number (got 'fast')"),
        ({"fps": float("inf")}, "fps: Input should be a finite number"),
        ({"features": ["front"]}, "features: Input should be a valid dictionary"),
        ({"codebase_version": 3}, "codebase_version: Input should be a valid string (got 3)"),
        (
            {"features": {"cam": {"dtype": ["video"]}}},
            "features.cam.dtype: Input should be a valid string",
        ),
    ],
)
def test_info_json_schema_names_file_and_field(
    tmp_path: Path, change: dict[str, Any], expected: str
) -> None:
    from unidomain.keyframes.sources import SourceError, expand_input

    root = _dataset(tmp_path / "ds", **change)
    with pytest.raises(SourceError) as caught:
        expand_input(root)
    message = str(caught.value)
    assert message.startswith(f"{root / 'meta' / 'info.json'}: ") and expected in message


def test_bad_episode_rows_are_bad_inputs_and_the_other_episodes_go_on(tmp_path: Path) -> None:
    root = _dataset(tmp_path / "ds")
    episodes = root / "meta" / "episodes.jsonl"
    lines = episodes.read_text().splitlines()
    # JSON as Python writes it can say Infinity; and a row can lack keys or have wrong types.
    lines[0] = lines[0].replace('"episode_index": 0', '"episode_index": Infinity')
    lines.append('{"episode_index": 7, "tasks": "not a list", "length": 3}')
    lines.append('{"tasks": ["no index"]}')
    lines.append("[1, 2]")
    episodes.write_text("\n".join(lines) + "\n")
    code, data, stderr = run_cli(str(root), "-o", str(tmp_path / "o"))
    assert code == 2
    by_status = [(d["id"], d["status"]) for d in data]
    assert ("ds/episode_000001", "done") in by_status
    failed = [d for d in data if d["status"] == "failed"]
    assert len(failed) == 4 and len(_errors(stderr)) == 4
    messages = sorted(d["error"] for d in failed)
    assert f"{episodes}:1: episode_index: Input should be a valid integer (got inf)" in messages
    assert f"{episodes}:3: tasks: Input should be a valid list (got 'not a list')" in messages
    assert f"{episodes}:4: episode_index: Field required" in messages
    assert f"{episodes}:5: an episode is an object, got list" in messages


@pytest.mark.parametrize(
    "template",
    [
        "../{video_key}/episode_{episode_index:06d}.mp4",
        "videos/../../outside/{episode_index}.mp4",
        "/etc/{video_key}/{episode_index}.mp4",
    ],
)
def test_video_path_templates_that_leave_the_dataset_are_refused(
    tmp_path: Path, template: str
) -> None:
    root = _dataset(tmp_path / "ds", video_path=template)
    code, data, stderr = run_cli(str(root), "-o", str(tmp_path / "o"))
    assert code == 2 and len(data) == 1 and data[0]["status"] == "failed"
    error = data[0]["error"]
    assert error.startswith(f"{root / 'meta' / 'info.json'}: video_path: template ")
    assert error.endswith("which leaves the dataset folder")
    assert len(_errors(stderr)) == 1


def test_a_camera_key_cannot_lead_out_of_the_dataset(tmp_path: Path) -> None:
    from unidomain.keyframes.sources import SourceError, expand_input

    feature = {"dtype": "video", "shape": [48, 64, 3]}
    root = _dataset(tmp_path / "ds", features={"../../../x": feature})
    with pytest.raises(SourceError, match="leaves the dataset folder"):
        expand_input(root)


def test_templates_use_only_their_fields(tmp_path: Path) -> None:
    from unidomain.keyframes.sources import SourceError, expand_input

    root = _dataset(tmp_path / "ds", video_path="videos/{episode_index.__class__}.mp4")
    with pytest.raises(SourceError, match=r"uses \{episode_index.__class__\}; allowed: "):
        expand_input(root)


def test_v30_episode_with_a_bad_time_range(tmp_path: Path) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq
    from kf_lerobot import CAMERAS, build_v30

    from unidomain.keyframes.sources import BadInput, VideoSource, expand_input

    root = tmp_path / "v3"
    build_v30(root)
    meta = root / "meta" / "episodes" / "chunk-000" / "file-000.parquet"
    table = pq.read_table(meta).to_pydict()
    table[f"videos/{CAMERAS[0]}/to_timestamp"][0] = -1.0
    pq.write_table(pa.table(table), meta)
    found = expand_input(root)
    assert isinstance(found[0], BadInput) and isinstance(found[1], VideoSource)
    assert found[0].error.startswith(f"{meta}: row 1: videos/{CAMERAS[0]}/to_timestamp: ")


def test_a_bad_dataset_in_a_folder_does_not_hide_its_neighbours(tmp_path: Path) -> None:
    from unidomain.keyframes.sources import BadInput, Source, expand_input

    _dataset(tmp_path / "all" / "a_bad", chunks_size=0.5)
    _dataset(tmp_path / "all" / "b_good")
    found = expand_input(tmp_path / "all")
    assert [type(x).__name__ for x in found] == ["BadInput", "VideoSource", "VideoSource"]
    assert isinstance(found[0], BadInput) and "chunks_size" in found[0].error
    assert all(x.id.startswith("all/b_good/") for x in found[1:] if isinstance(x, Source))


# ----------------------------------------------------------------------------- unbounded reads


def test_fifos_and_huge_metadata_are_refused_at_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import os

    fifo = tmp_path / "stream.mp4"
    os.mkfifo(fifo)
    manifest = tmp_path / "m.jsonl"
    manifest.write_text(json.dumps({"path": "stream.mp4"}) + "\n" + " " * 3000 + "\n")
    root = _dataset(tmp_path / "ds")
    info = root / "meta" / "info.json"
    info.unlink()
    os.mkfifo(info)
    code, data, _ = run_cli(str(fifo), str(manifest), str(root), "-o", str(tmp_path / "o"))
    assert code == 2 and [d["status"] for d in data] == ["failed"] * 3
    assert data[0]["error"] == f"{fifo}: not a regular file or folder (a pipe, device or socket)"
    assert data[1]["error"].startswith(f"{fifo}: not a regular file")
    assert data[2]["error"] == f"{info}: is a pipe (FIFO), expected a regular file"
    monkeypatch.setenv("UNIDOMAIN_MAX_INPUT_MB", "0.001")  # 1000 bytes
    code, data, _ = run_cli(str(manifest), "-o", str(tmp_path / "o2"))
    assert code == 2 and len(data) == 1
    # JSONL streams, so the limit holds per line: the 3,000-byte line is refused by number.
    assert data[0]["error"].startswith(f"{manifest}:2: line longer than the input limit of 0.001")


def test_metadata_reads_refuse_non_regular_files(tmp_path: Path) -> None:
    import os

    from unidomain.keyframes.sources import SourceError, read_json_limited, read_jsonl_limited

    fifo = tmp_path / "info.json"
    os.mkfifo(fifo)
    with pytest.raises(SourceError, match=r"info\.json: is a pipe \(FIFO\), expected a regular"):
        read_json_limited(fifo)
    with pytest.raises(SourceError, match="is a device"):
        read_jsonl_limited(Path("/dev/zero"))
    big = tmp_path / "episodes.jsonl"
    big.write_text('{"episode_index": 0}\n' * 100)
    with pytest.raises(SourceError, match="larger than the input limit"):
        read_jsonl_limited(big, limit=500)
    assert len(read_jsonl_limited(big, limit=5000)) == 100
