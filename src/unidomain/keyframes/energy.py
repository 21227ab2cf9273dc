"""Frame energy E = Σ L², with L the full-range BT.601 luma of the frame (Pillow's 'L' mode)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

import numpy as np
from PIL import Image

if TYPE_CHECKING:
    import av

GRAYSCALE = (
    "ITU-R BT.601 full-range luma L in 0..255, as Pillow's 'L' conversion: "
    "L = (19595 R + 38470 G + 7471 B + 32768) >> 16. YUV video: the decoded Y plane, "
    "limited-range Y mapped through LUT[y] = clip(round((y - 16) * 255 / 219), 0, 255), "
    "full-range Y used as is. Energy = sum of L^2 over all pixels, in exact integers."
)

_LEVELS = np.arange(256, dtype=np.int64)

# Y (studio swing, 16..235) → full-range luma. Values outside 16..235 occur (ringing, noise) and
# are clipped just as an RGB conversion clips them.
LIMITED_TO_FULL: np.ndarray = np.clip(np.round((_LEVELS - 16) * 255 / 219), 0, 255).astype(np.uint8)

# Energy contributed by one pixel of each Y value. Applying the LUT to a 256-bin histogram is
# exact (every pixel of value y maps to LUT[y]) and costs 256 multiplies instead of one per pixel.
SQUARES: np.ndarray = _LEVELS**2
_LIMITED_SQUARES: np.ndarray = LIMITED_TO_FULL.astype(np.int64) ** 2

# 8-bit pixel formats whose first plane is the luma plane, one byte per pixel.
Y8_FORMATS = frozenset(
    {
        "yuv420p",
        "yuv422p",
        "yuv444p",
        "yuv411p",
        "yuv410p",
        "yuv440p",
        "yuvj420p",
        "yuvj422p",
        "yuvj444p",
        "yuvj411p",
        "yuvj440p",
        "yuva420p",
        "yuva422p",
        "yuva444p",
        "nv12",
        "nv21",
        "nv16",
        "nv24",
        "nv42",
    }
)
_AVCOL_RANGE_JPEG = 2  # FFmpeg's AVColorRange for full-range ("pc", "jpeg") content


def histogram_energy(histogram: np.ndarray | list[int], squares: np.ndarray = SQUARES) -> int:
    """Energy from a 256-bin luma histogram: Σ_v count(v)·squares[v], as a Python int."""
    counts = np.asarray(histogram, dtype=np.int64)
    if counts.shape != (256,):
        raise ValueError(f"expected a 256-bin histogram, got shape {counts.shape}")
    return int(counts @ squares)


def image_energy(image: Image.Image) -> int:
    """Energy of a PIL image through Pillow's own 'L' conversion."""
    luma = image if image.mode == "L" else image.convert("L")
    return histogram_energy(luma.histogram())


def is_full_range(frame: av.VideoFrame) -> bool:
    """True when a YUV frame stores full-range (0..255) luma rather than studio swing."""
    if frame.format.name.startswith("yuvj"):
        return True
    return int(frame.color_range) == _AVCOL_RANGE_JPEG


def luma_plane(frame: av.VideoFrame) -> Image.Image:
    """The Y plane of an 8-bit YUV frame as an 'L' image sharing the decoder's buffer."""
    plane = frame.planes[0]
    return Image.frombuffer(
        "L", (frame.width, frame.height), cast(Any, plane), "raw", "L", plane.line_size, 1
    )


def video_frame_energy(frame: av.VideoFrame) -> int:
    """Energy of a decoded video frame: LUT-mapped Y plane for 8-bit YUV, else via RGB."""
    if frame.format.name in Y8_FORMATS:
        squares = SQUARES if is_full_range(frame) else _LIMITED_SQUARES
        return histogram_energy(luma_plane(frame).histogram(), squares)
    return image_energy(frame.to_image())


def video_frame_luma(frame: av.VideoFrame) -> np.ndarray:
    """Full-range luma of a decoded 8-bit YUV frame as a uint8 array (for inspection, tests)."""
    if frame.format.name not in Y8_FORMATS:
        return np.asarray(frame.to_image().convert("L"))
    y = np.asarray(luma_plane(frame))
    return y if is_full_range(frame) else LIMITED_TO_FULL[y]
