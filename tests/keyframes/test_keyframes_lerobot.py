"""LeRobot-format datasets (v2.1, v3.0) built with pyarrow and PyAV, read without lerobot."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from kf_lerobot import CAMERAS, FPS, LENGTHS, build_v21, build_v30, energies_of_file, episode_table
from kf_testutil import moving_frames
from PIL import Image

from unidomain.keyframes.energy import image_energy
from unidomain.keyframes.extract import KeyframeConfig, extract
from unidomain.keyframes.sources import (
    BadInput,
    ParquetImageSource,
    SourceError,
    VideoSource,
    expand_input,
    is_lerobot_dataset,
)


def test_v21_dataset_camera_choice_and_energies(tmp_path: Path) -> None:
    root = tmp_path / "my_dataset"
    videos = build_v21(root)
    assert is_lerobot_dataset(root)
    for camera, c in ((None, 0), ("wrist", 1), (CAMERAS[0], 0)):
        sources = expand_input(root, camera=camera)
        assert [s.id for s in sources] == ["my_dataset/episode_000000", "my_dataset/episode_000001"]
        for e, source in enumerate(sources):
            assert isinstance(source, VideoSource) and source.path == videos[(c, e)]
            source.open()
            assert source.length_hint == LENGTHS[e]
            got = [f.energy for f in source.frames()]
            assert got == energies_of_file(videos[(c, e)])
        assert sources[1].instruction == "put the cube in the bowl"
        assert sources[0].describe()["camera"] == CAMERAS[c]
    assert energies_of_file(videos[(0, 0)]) != energies_of_file(videos[(1, 0)])


def test_camera_errors_list_the_cameras(tmp_path: Path) -> None:
    root = tmp_path / "ds"
    build_v21(root)
    with pytest.raises(SourceError, match=r"matches several cameras.*observation\.images\.front"):
        expand_input(root, camera="images")
    with pytest.raises(SourceError, match=r"'top' is not a camera; available: "):
        expand_input(root, camera="top")


def test_v30_episodes_are_time_ranges_of_one_file(tmp_path: Path) -> None:
    root = tmp_path / "v3"
    videos = build_v30(root)
    for camera, c in ((None, 0), ("wrist", 1)):
        whole = energies_of_file(videos[c])
        assert len(whole) == sum(LENGTHS)
        sources = expand_input(root, camera=camera)
        assert len(sources) == 2
        slices = [whole[: LENGTHS[0]], whole[LENGTHS[0] :]]
        for source, expected in zip(sources, slices, strict=True):
            source.open()
            assert [f.energy for f in source.frames()] == expected
        assert sources[0].instruction == "stack the blocks"


def test_v30_extraction_end_to_end(tmp_path: Path) -> None:
    root = tmp_path / "v3"
    build_v30(root)
    source = expand_input(root, camera="front")[1]
    result = extract(source, tmp_path / "out", KeyframeConfig(plot=False))
    record = json.loads(Path(result.energy or "").read_text())
    assert record["frames"] == LENGTHS[1] == result.frames
    assert record["episode"] == 1 and record["camera"] == CAMERAS[0]
    assert record["instruction"] == "unstack the blocks"
    for name in record["keyframe_images"]:
        assert (tmp_path / "out" / source.id / name).is_file()


def test_image_features_in_parquet(tmp_path: Path) -> None:
    root = tmp_path / "imgds"
    (root / "meta").mkdir(parents=True)
    info = {
        "codebase_version": "v2.0",
        "fps": FPS,
        "chunks_size": 1000,
        "data_path": "data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet",
        "video_path": None,
        "features": {"observation.image": {"dtype": "image", "shape": [48, 64, 3]}},
    }
    (root / "meta" / "info.json").write_text(json.dumps(info))
    frames = moving_frames(7, seed=4)
    cells = []
    for rgb in frames:
        buf = io.BytesIO()
        Image.fromarray(rgb).save(buf, "PNG")
        cells.append({"bytes": buf.getvalue(), "path": None})
    table = episode_table(0, len(frames), 0).append_column(
        "observation.image",
        pa.array(cells, pa.struct([("bytes", pa.binary()), ("path", pa.string())])),
    )
    data = root / "data" / "chunk-000" / "episode_000000.parquet"
    data.parent.mkdir(parents=True)
    pq.write_table(table, data)
    # No episodes.jsonl: episodes come from the parquet files themselves.
    sources = expand_input(root)
    assert len(sources) == 1 and isinstance(sources[0], ParquetImageSource)
    sources[0].open()
    got = [f.energy for f in sources[0].frames()]
    assert got == [image_energy(Image.fromarray(rgb)) for rgb in frames]


def test_broken_dataset_metadata(tmp_path: Path) -> None:
    root = tmp_path / "broken"
    (root / "meta").mkdir(parents=True)
    (root / "meta" / "info.json").write_text("{not json")
    with pytest.raises(SourceError, match=r"info\.json"):
        expand_input(root)
    (root / "meta" / "info.json").write_text(json.dumps({"fps": 10}))
    with pytest.raises(SourceError, match="missing 'features'"):
        expand_input(root)
    build_v21(tmp_path / "ok")
    info = json.loads((tmp_path / "ok" / "meta" / "info.json").read_text())
    del info["video_path"]
    (tmp_path / "ok" / "meta" / "info.json").write_text(json.dumps(info))
    with pytest.raises(SourceError, match="no usable path template"):
        expand_input(tmp_path / "ok")
    info["video_path"] = "videos/{video_key}/episode_{episode_index:06d}.mp4"
    (tmp_path / "ok" / "meta" / "info.json").write_text(json.dumps(info))
    (tmp_path / "ok" / "meta" / "episodes.jsonl").write_text('{"length": 3}\n')
    [bad] = expand_input(tmp_path / "ok")
    assert isinstance(bad, BadInput)
    assert (
        bad.error
        == f"{tmp_path / 'ok' / 'meta' / 'episodes.jsonl'}:1: episode_index: Field required"
    )
