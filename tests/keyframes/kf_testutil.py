"""Helpers for keyframe tests: data paths, a direct implementation of the rule, video encoding."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import av
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATA = (ROOT / ".." / "shared" / "data").resolve()
FRANKA = DATA / "franka-control-media" / "docs" / "assets"
FRANKA_GIFS = [
    FRANKA / "keyboard-teleop-install-gear.gif",
    FRANKA / "spacemouse-teleop-pouring.gif",
]
EXAMPLES = ROOT / "data" / "examples" / "keyframes"
FIXTURES = ROOT / "tests" / "fixtures" / "keyframes"


def naive_keyframes(energies: Sequence[int], window: int, min_spacing: int = 0) -> list[int]:
    """The rule written as plainly as possible (quadratic, no cleverness) to compare against."""
    e = list(energies)
    if not e:
        return []
    reps = _plateau_representatives(e, _naive_candidates(e, window))
    return _naive_spacing(reps, len(e), min_spacing)


def _naive_candidates(e: list[int], window: int) -> list[int]:
    """Frames that are the max or min of their window, plus both ends."""
    n = len(e)
    candidates = []
    for t in range(n):
        span = e[max(0, t - window) : min(n - 1, t + window) + 1]
        if t in (0, n - 1) or e[t] == max(span) or e[t] == min(span):
            candidates.append(t)
    return candidates


def _plateau_representatives(e: list[int], candidates: list[int]) -> list[int]:
    """One frame per run of consecutive equal-energy candidates."""
    n = len(e)
    runs: list[list[int]] = []
    for t in candidates:
        if runs and runs[-1][-1] == t - 1 and e[t - 1] == e[t]:
            runs[-1].append(t)
        else:
            runs.append([t])
    reps: list[int] = []
    for run in runs:
        first, last = run[0], run[-1]
        if last == n - 1 and first != 0:
            reps.append(n - 1)
        elif first == 0 and last == n - 1 and n > 1:
            reps.extend([0, n - 1])
        else:
            reps.append(first)
    return reps


def _naive_spacing(reps: list[int], n: int, min_spacing: int) -> list[int]:
    """Greedy minimum spacing from the start; the last frame replaces a too-close predecessor."""
    if min_spacing <= 1:
        return reps
    kept = [reps[0]]
    for t in reps[1:]:
        if t - kept[-1] >= min_spacing:
            kept.append(t)
    if kept[-1] != n - 1:
        if kept[-1] != 0:
            kept[-1] = n - 1
        else:
            kept.append(n - 1)
    return kept


def encode_video(
    path: Path,
    frames: Sequence[np.ndarray],
    fps: int = 10,
    codec: str = "libx264",
    pix_fmt: str = "yuv420p",
    options: dict[str, str] | None = None,
) -> Path:
    """Encode RGB frames (H×W×3 uint8) into `path` with PyAV."""
    h, w = frames[0].shape[:2]
    with av.open(str(path), "w") as container:
        stream = container.add_stream(codec, rate=fps)
        stream.width, stream.height, stream.pix_fmt = w, h, pix_fmt
        stream.options = options or {}
        for rgb in frames:
            for packet in stream.encode(av.VideoFrame.from_ndarray(rgb, format="rgb24")):
                container.mux(packet)
        for packet in stream.encode():
            container.mux(packet)
    return path


def moving_frames(n: int, h: int = 48, w: int = 64, seed: int = 0) -> list[np.ndarray]:
    """Frames of a bright square moving and pulsing over a textured background."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[0:h, 0:w]
    base = np.stack([xx * 255 // w, yy * 255 // h, (xx + yy) * 127 // (w + h)], -1).astype(np.int16)
    out = []
    for t in range(n):
        img = base.copy()
        size = 6 + int(5 * (1 + np.sin(t / 4)))
        x = int((w - size) * (0.5 + 0.5 * np.sin(t / 7)))
        y = int((h - size) * (0.5 + 0.5 * np.cos(t / 5)))
        img[y : y + size, x : x + size] = (240, 230, 60)
        img += rng.integers(-3, 4, img.shape, dtype=np.int16)
        out.append(np.clip(img, 0, 255).astype(np.uint8))
    return out
