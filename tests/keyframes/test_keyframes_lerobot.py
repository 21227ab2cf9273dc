"""LeRobot-format datasets (v2.1, v3.0) built with pyarrow and PyAV, read without lerobot."""

from __future__ import annotations

import io
import json
from pathlib import Path

import av
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from kf_testutil import encode_video, moving_frames
from PIL import Image

from unidomain.keyframes.energy import image_energy, video_frame_energy
from unidomain.keyframes.extract import KeyframeConfig, extract
from unidomain.keyframes.sources import (
    BadInput,
    ParquetImageSource,
    SourceError,
    VideoSource,
    expand_input,
    is_lerobot_dataset,
)

CAMERAS = ("observation.images.front", "observation.images.wrist")
LENGTHS = (12, 9)
FPS = 10


def _video_feature() -> dict[str, object]:
    return {
        "dtype": "video",
        "shape": [48, 64, 3],
        "names": ["height", "width", "channels"],
        "info": {"video.fps": FPS, "video.codec": "h264", "video.pix_fmt": "yuv420p"},
    }


def _episode_table(episode: int, length: int, start_index: int) -> pa.Table:
    return pa.table(
        {
            "timestamp": pa.array([i / FPS for i in range(length)], pa.float32()),
            "frame_index": pa.array(range(length), pa.int64()),
            "episode_index": pa.array([episode] * length, pa.int64()),
            "index": pa.array(range(start_index, start_index + length), pa.int64()),
            "task_index": pa.array([0] * length, pa.int64()),
            "observation.state": pa.array(
                [[0.1 * i, 0.2] for i in range(length)], pa.list_(pa.float32())
            ),
        }
    )


def _frames(camera: int, episode: int, length: int) -> list[np.ndarray]:
    return moving_frames(length, seed=10 * camera + episode)


def _energies_of_file(path: Path) -> list[int]:
    with av.open(str(path)) as container:
        return [video_frame_energy(f) for f in container.decode(video=0)]


def build_v21(root: Path) -> dict[tuple[int, int], Path]:
    """Two episodes, two cameras, one mp4 per episode and camera."""
    (root / "meta").mkdir(parents=True)
    info = {
        "codebase_version": "v2.1",
        "robot_type": "franka",
        "fps": FPS,
        "chunks_size": 1000,
        "total_episodes": 2,
        "total_frames": sum(LENGTHS),
        "data_path": "data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet",
        "video_path": (
            "videos/chunk-{episode_chunk:03d}/{video_key}/episode_{episode_index:06d}.mp4"
        ),
        "features": {
            CAMERAS[0]: _video_feature(),
            "observation.state": {"dtype": "float32"},
            CAMERAS[1]: _video_feature(),
            "timestamp": {"dtype": "float32"},
        },
    }
    (root / "meta" / "info.json").write_text(json.dumps(info))
    tasks = ["pick up the cube", "put the cube in the bowl"]
    (root / "meta" / "episodes.jsonl").write_text(
        "".join(
            json.dumps({"episode_index": e, "tasks": [tasks[e]], "length": n}) + "\n"
            for e, n in enumerate(LENGTHS)
        )
    )
    (root / "meta" / "tasks.jsonl").write_text(
        "".join(json.dumps({"task_index": i, "task": t}) + "\n" for i, t in enumerate(tasks))
    )
    videos = {}
    start = 0
    for e, n in enumerate(LENGTHS):
        data = root / "data" / "chunk-000" / f"episode_{e:06d}.parquet"
        data.parent.mkdir(parents=True, exist_ok=True)
        pq.write_table(_episode_table(e, n, start), data)
        start += n
        for c, cam in enumerate(CAMERAS):
            path = root / "videos" / "chunk-000" / cam / f"episode_{e:06d}.mp4"
            path.parent.mkdir(parents=True, exist_ok=True)
            videos[(c, e)] = encode_video(path, _frames(c, e, n), fps=FPS)
    return videos


def build_v30(root: Path) -> dict[int, Path]:
    """Two episodes concatenated in one mp4 per camera, located by from/to timestamps."""
    (root / "meta" / "episodes" / "chunk-000").mkdir(parents=True)
    info = {
        "codebase_version": "v3.0",
        "fps": FPS,
        "chunks_size": 1000,
        "data_path": "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet",
        "video_path": "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4",
        "features": {CAMERAS[0]: _video_feature(), CAMERAS[1]: _video_feature()},
    }
    (root / "meta" / "info.json").write_text(json.dumps(info))
    data = root / "data" / "chunk-000" / "file-000.parquet"
    data.parent.mkdir(parents=True)
    pq.write_table(
        pa.concat_tables(
            [_episode_table(0, LENGTHS[0], 0), _episode_table(1, LENGTHS[1], LENGTHS[0])]
        ),
        data,
    )
    videos = {}
    for c, cam in enumerate(CAMERAS):
        path = root / "videos" / cam / "chunk-000" / "file-000.mp4"
        path.parent.mkdir(parents=True)
        frames = _frames(c, 0, LENGTHS[0]) + _frames(c, 1, LENGTHS[1])
        videos[c] = encode_video(path, frames, fps=FPS, options={"g": "4"})
    starts = [0.0, LENGTHS[0] / FPS]
    rows = {
        "episode_index": [0, 1],
        "tasks": [["stack the blocks"], ["unstack the blocks"]],
        "length": list(LENGTHS),
        "data/chunk_index": [0, 0],
        "data/file_index": [0, 0],
        "dataset_from_index": [0, LENGTHS[0]],
        "dataset_to_index": [LENGTHS[0], sum(LENGTHS)],
    }
    for cam in CAMERAS:
        rows[f"videos/{cam}/chunk_index"] = [0, 0]
        rows[f"videos/{cam}/file_index"] = [0, 0]
        rows[f"videos/{cam}/from_timestamp"] = starts
        rows[f"videos/{cam}/to_timestamp"] = [starts[1], sum(LENGTHS) / FPS]
    pq.write_table(pa.table(rows), root / "meta" / "episodes" / "chunk-000" / "file-000.parquet")
    return videos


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
            assert got == _energies_of_file(videos[(c, e)])
        assert sources[1].instruction == "put the cube in the bowl"
        assert sources[0].describe()["camera"] == CAMERAS[c]
    assert _energies_of_file(videos[(0, 0)]) != _energies_of_file(videos[(1, 0)])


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
        whole = _energies_of_file(videos[c])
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
    table = _episode_table(0, len(frames), 0).append_column(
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
