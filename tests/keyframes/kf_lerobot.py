"""LeRobot-format datasets (v2.1, v3.0) for tests, built with pyarrow and PyAV."""

from __future__ import annotations

import json
from pathlib import Path

import av
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
from kf_testutil import encode_video, moving_frames

from unidomain.keyframes.energy import video_frame_energy

CAMERAS = ("observation.images.front", "observation.images.wrist")
LENGTHS = (12, 9)
FPS = 10


def video_feature() -> dict[str, object]:
    return {
        "dtype": "video",
        "shape": [48, 64, 3],
        "names": ["height", "width", "channels"],
        "info": {"video.fps": FPS, "video.codec": "h264", "video.pix_fmt": "yuv420p"},
    }


def episode_table(episode: int, length: int, start_index: int) -> pa.Table:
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


def episode_frames(camera: int, episode: int, length: int) -> list[np.ndarray]:
    return moving_frames(length, seed=10 * camera + episode)


def energies_of_file(path: Path) -> list[int]:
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
            CAMERAS[0]: video_feature(),
            "observation.state": {"dtype": "float32"},
            CAMERAS[1]: video_feature(),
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
        pq.write_table(episode_table(e, n, start), data)
        start += n
        for c, cam in enumerate(CAMERAS):
            path = root / "videos" / "chunk-000" / cam / f"episode_{e:06d}.mp4"
            path.parent.mkdir(parents=True, exist_ok=True)
            videos[(c, e)] = encode_video(path, episode_frames(c, e, n), fps=FPS)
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
        "features": {CAMERAS[0]: video_feature(), CAMERAS[1]: video_feature()},
    }
    (root / "meta" / "info.json").write_text(json.dumps(info))
    data = root / "data" / "chunk-000" / "file-000.parquet"
    data.parent.mkdir(parents=True)
    pq.write_table(
        pa.concat_tables(
            [episode_table(0, LENGTHS[0], 0), episode_table(1, LENGTHS[1], LENGTHS[0])]
        ),
        data,
    )
    videos = {}
    for c, cam in enumerate(CAMERAS):
        path = root / "videos" / cam / "chunk-000" / "file-000.mp4"
        path.parent.mkdir(parents=True)
        frames = episode_frames(c, 0, LENGTHS[0]) + episode_frames(c, 1, LENGTHS[1])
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
