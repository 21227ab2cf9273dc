"""Without PyAV and pyarrow (the `video` and `lerobot` extras): frame folders still work and a
video or a LeRobot dataset is a clear error naming the extra."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

# Importing `av` or `pyarrow` fails in the child, as in an install without the extras.
BLOCKED = (
    "import sys; sys.modules['av'] = None; sys.modules['pyarrow'] = None; "
    "from unidomain.cli import main; main()"
)


def _keyframes(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", BLOCKED, "keyframes", *args],
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_frame_folder_without_av_and_video_names_the_extra(tmp_path: Path) -> None:
    frames = tmp_path / "frames"
    frames.mkdir()
    rng = np.random.default_rng(0)
    for i in range(12):
        level = int(40 + 15 * abs(6 - i))
        img = np.full((24, 32, 3), level, dtype=np.uint8) + rng.integers(
            0, 3, (24, 32, 3), dtype=np.uint8
        )
        Image.fromarray(img).save(frames / f"{i:03d}.png")
    ok = _keyframes(str(frames), "-o", str(tmp_path / "out"), "--json")
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)[0]["frames"] == 12
    video = tmp_path / "demo.mp4"
    video.write_bytes(b"\x00" * 64)
    bad = _keyframes(str(video), "-o", str(tmp_path / "out2"))
    assert bad.returncode == 2 and "Traceback" not in bad.stderr, bad.stderr
    assert "pip install 'unidomain[video]'" in bad.stderr
