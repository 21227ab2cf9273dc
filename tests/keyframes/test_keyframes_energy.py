"""Frame energies: exact PIL 'L' sums for images; the video Y-plane LUT checked on real frames."""

from __future__ import annotations

from pathlib import Path

import av
import numpy as np
import pytest
from kf_testutil import FRANKA_GIFS, encode_video, moving_frames
from PIL import Image, ImageSequence

from shared_data import missing
from unidomain.keyframes.energy import (
    LIMITED_TO_FULL,
    histogram_energy,
    image_energy,
    is_full_range,
    luma_plane,
    video_frame_energy,
    video_frame_luma,
)
from unidomain.keyframes.sources import Frame


def direct_energy(image: Image.Image) -> int:
    """Σ L² with Pillow's own conversion, summed as int64 (obviously correct, slow)."""
    luma = np.asarray(image.convert("L"), dtype=np.int64)
    return int((luma * luma).sum())


def accurate_luma(frame: av.VideoFrame) -> np.ndarray:
    """PIL 'L' of an accurate (not fast-path) RGB conversion of a decoded frame."""
    rgb = Frame(0, 0, frame).image()
    return np.asarray(rgb.convert("L"), dtype=np.int64)


@pytest.mark.parametrize("mode", ["RGB", "RGBA", "L", "P", "LA", "CMYK"])
def test_image_energy_equals_pil_l_sum(mode: str) -> None:
    rng = np.random.default_rng(1)
    rgb = Image.fromarray(rng.integers(0, 256, (37, 53, 3), dtype=np.uint8))
    image = rgb.convert(mode)
    assert image_energy(image) == direct_energy(image)


def test_energy_of_a_large_white_frame_does_not_overflow() -> None:
    image = Image.new("L", (4000, 3000), 255)
    expected = 4000 * 3000 * 255 * 255  # 7.8e11 > 2^32
    assert image_energy(image) == expected
    assert isinstance(image_energy(image), int)


def test_histogram_energy_rejects_bad_input() -> None:
    with pytest.raises(ValueError):
        histogram_energy([1, 2, 3])


def test_limited_range_lut() -> None:
    assert LIMITED_TO_FULL.dtype == np.uint8
    assert LIMITED_TO_FULL[16] == 0 and LIMITED_TO_FULL[235] == 255
    assert (LIMITED_TO_FULL[:17] == 0).all() and (LIMITED_TO_FULL[235:] == 255).all()
    assert (np.diff(LIMITED_TO_FULL.astype(int)) >= 0).all()
    for y in range(16, 236):
        assert LIMITED_TO_FULL[y] == round((y - 16) * 255 / 219)


def _franka_frames(count: int = 12) -> list[np.ndarray]:
    gif = FRANKA_GIFS[1]
    if not gif.is_file():
        pytest.skip(missing(gif))
    with Image.open(gif) as im:
        return [np.asarray(f.convert("RGB"))[:172] for f in ImageSequence.Iterator(im)][:count]


@pytest.mark.parametrize("pix_fmt", ["yuv420p", "yuvj420p"])
def test_y_plane_lut_equals_pil_l_on_real_frames(tmp_path: Path, pix_fmt: str) -> None:
    """Real Franka camera frames through H.264: LUT(Y) is PIL's L of the RGB frame.

    Equal up to ±1 rounding of the fixed-point YUV→RGB conversion (and clipping of out-of-gamut
    pixels); without the LUT, limited-range Y is off by percent.
    """
    video = encode_video(tmp_path / f"franka_{pix_fmt}.mp4", _franka_frames(), pix_fmt=pix_fmt)
    with av.open(str(video)) as container:
        for frame in container.decode(video=0):
            assert frame.format.name == pix_fmt
            reference = accurate_luma(frame)
            ours = video_frame_luma(frame).astype(np.int64)
            within_one = (np.abs(ours - reference) <= 1).mean()
            assert within_one >= 0.995, within_one
            e_ref = int((reference**2).sum())
            e_ours = video_frame_energy(frame)
            assert e_ours == int((ours**2).sum())  # histogram route == per-pixel route, exactly
            assert abs(e_ours - e_ref) / e_ref < 5e-4
            raw = np.asarray(luma_plane(frame), dtype=np.int64)
            e_raw = int((raw**2).sum())
            if pix_fmt == "yuv420p":
                assert not is_full_range(frame)
                assert abs(e_raw - e_ref) / e_ref > 10 * abs(e_ours - e_ref) / e_ref
                assert abs(e_raw - e_ref) / e_ref > 0.005
            else:
                assert is_full_range(frame) and e_raw == e_ours


def test_raw_y_is_far_off_on_dark_frames(tmp_path: Path) -> None:
    frames = [np.full((32, 32, 3), 40 + i, np.uint8) for i in range(4)]
    video = encode_video(tmp_path / "dark.mp4", frames, options={"crf": "0"})
    with av.open(str(video)) as container:
        for frame in container.decode(video=0):
            e_ref = int((accurate_luma(frame) ** 2).sum())
            raw = np.asarray(luma_plane(frame), dtype=np.int64)
            assert abs(int((raw**2).sum()) - e_ref) / e_ref > 0.2
            assert abs(video_frame_energy(frame) - e_ref) / e_ref < 0.03


def test_color_range_flag_selects_the_lut() -> None:
    """A yuv420p frame tagged full range (AVCOL_RANGE_JPEG) uses Y as is; untagged uses the LUT."""
    rgb = moving_frames(1)[0]
    for tag, full in ((2, True), (1, False), (0, False)):
        frame = av.VideoFrame.from_ndarray(rgb, format="rgb24").reformat(format="yuv420p")
        frame.color_range = tag
        assert frame.format.name == "yuv420p"
        assert is_full_range(frame) is full
        raw = np.asarray(luma_plane(frame), dtype=np.int64)
        mapped = LIMITED_TO_FULL[raw].astype(np.int64)
        expected = raw if full else mapped
        assert video_frame_energy(frame) == int((expected**2).sum())


def test_rgb_video_energy_is_exact_pil_l(tmp_path: Path) -> None:
    """Lossless RGB video (PNG codec) goes through the RGB path: exactly PIL's L."""
    frames = moving_frames(6)
    video = encode_video(tmp_path / "rgb.mov", frames, codec="png", pix_fmt="rgb24")
    with av.open(str(video)) as container:
        decoded = list(container.decode(video=0))
    assert len(decoded) == len(frames)
    for frame, rgb in zip(decoded, frames, strict=True):
        assert frame.format.name == "rgb24"
        assert video_frame_energy(frame) == direct_energy(Image.fromarray(rgb))
