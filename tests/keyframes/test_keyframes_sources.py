"""Inputs: natural sort, frame folders, GIFs, videos, folders of them, manifests, bad files."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from kf_testutil import FRANKA_GIFS, encode_video, moving_frames
from PIL import Image, ImageSequence

from shared_data import missing
from unidomain.keyframes.sources import (
    BadInput,
    FrameFolderSource,
    GifSource,
    SourceError,
    SourceKind,
    VideoSource,
    discover,
    expand_input,
    natural_key,
)


def direct_energy(image: Image.Image) -> int:
    luma = np.asarray(image.convert("L"), dtype=np.int64)
    return int((luma * luma).sum())


def energies(source: FrameFolderSource | GifSource | VideoSource) -> list[int]:
    source.open()
    return [f.energy for f in source.frames()]


def test_natural_sort() -> None:
    names = [
        "10.jpg",
        "2.jpg",
        "1.jpg",
        "frame_11.png",
        "frame_2.png",
        "frame_02.png",
        "b.png",
        "A.png",
        "x10y2",
        "x10y10",
        "x9y99",
    ]
    assert sorted(names, key=natural_key) == [
        "1.jpg",
        "2.jpg",
        "10.jpg",
        "A.png",
        "b.png",
        "frame_02.png",
        "frame_2.png",
        "frame_11.png",
        "x9y99",
        "x10y2",
        "x10y10",
    ]


def test_frame_folder_in_natural_order(tmp_path: Path) -> None:
    folder = tmp_path / "frames"
    folder.mkdir()
    expected = []
    for i in range(13):
        image = Image.new("RGB", (8, 6), (i * 19, 255 - i * 7, i))
        image.save(folder / f"{i}.png")
        expected.append(direct_energy(image))
    (folder / "notes.txt").write_text("not a frame")
    (folder / ".hidden.png").write_bytes(b"junk")
    source = FrameFolderSource("frames", folder, SourceKind.FRAMES)
    assert energies(source) == expected
    assert [f.name for f in source.files][:4] == ["0.png", "1.png", "2.png", "3.png"]
    assert source.length_hint == 13


def test_gif_frames_and_energies(tmp_path: Path) -> None:
    frames = [Image.fromarray(f) for f in moving_frames(9)]
    path = tmp_path / "anim.gif"
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=50, loop=0)
    source = GifSource("anim", path, SourceKind.GIF)
    got = energies(source)
    with Image.open(path) as im:
        expected = [direct_energy(f.convert("RGB")) for f in ImageSequence.Iterator(im)]
    assert got == expected and len(got) == 9
    assert source.fps == pytest.approx(20.0)


@pytest.mark.parametrize("gif", FRANKA_GIFS, ids=lambda p: p.stem)
def test_franka_gif_energies_equal_pil_l(gif: Path) -> None:
    if not gif.is_file():
        pytest.skip(missing(gif))
    got = energies(GifSource(gif.stem, gif, SourceKind.GIF))
    with Image.open(gif) as im:
        expected = [direct_energy(f) for f in ImageSequence.Iterator(im)]  # P → L directly
    assert got == expected
    assert len(got) in (51, 54)


def test_video_source_counts_and_fps(tmp_path: Path) -> None:
    video = encode_video(tmp_path / "clip.mp4", moving_frames(23), fps=15)
    source = VideoSource("clip", video, SourceKind.VIDEO)
    got = energies(source)
    assert len(got) == 23 and source.length_hint == 23
    assert source.fps == pytest.approx(15.0)
    single = VideoSource("clip", video, SourceKind.VIDEO, decode_threads=1)
    assert energies(single) == got  # threading does not change a single value


def test_corrupt_inputs_name_the_file(tmp_path: Path) -> None:
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(bytes(range(256)) * 40)
    with pytest.raises(SourceError, match=r"junk\.mp4"):
        energies(VideoSource("junk", junk, SourceKind.VIDEO))
    good = encode_video(tmp_path / "good.mp4", moving_frames(20))
    truncated = tmp_path / "truncated.mp4"
    truncated.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    with pytest.raises(SourceError, match=r"truncated\.mp4"):
        energies(VideoSource("t", truncated, SourceKind.VIDEO))
    folder = tmp_path / "frames"
    folder.mkdir()
    Image.new("RGB", (4, 4)).save(folder / "1.png")
    (folder / "2.png").write_bytes(b"\x89PNG\r\n\x1a\n broken")
    with pytest.raises(SourceError, match=r"2\.png"):
        energies(FrameFolderSource("f", folder, SourceKind.FRAMES))
    bad_gif = tmp_path / "bad.gif"
    bad_gif.write_bytes(b"GIF89a" + b"\x00" * 5)
    with pytest.raises(SourceError, match=r"bad\.gif"):
        energies(GifSource("g", bad_gif, SourceKind.GIF))
    audio_only = tmp_path / "frames.txt"
    audio_only.write_text("hello")
    with pytest.raises(SourceError, match=r"frames\.txt"):
        energies(VideoSource("a", audio_only, SourceKind.VIDEO))


def test_expand_errors(tmp_path: Path) -> None:
    with pytest.raises(SourceError, match="no such file"):
        expand_input(tmp_path / "missing.mp4")
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(SourceError, match="empty"):
        expand_input(empty)
    Image.new("RGB", (4, 4)).save(tmp_path / "one.png")
    with pytest.raises(SourceError, match="single image"):
        expand_input(tmp_path / "one.png")


def test_folder_of_videos_and_frame_folders(tmp_path: Path) -> None:
    root = tmp_path / "demos"
    root.mkdir()
    encode_video(root / "b10.mp4", moving_frames(5))
    encode_video(root / "b2.mp4", moving_frames(5))
    frames = root / "a_frames"
    frames.mkdir()
    Image.new("RGB", (4, 4)).save(frames / "1.png")
    (root / "readme.txt").write_text("x")
    (root / "empty_dir").mkdir()
    sources = expand_input(root)
    assert [(s.id, s.kind) for s in sources] == [
        ("demos/a_frames", SourceKind.FRAMES),
        ("demos/b2", SourceKind.VIDEO),
        ("demos/b10", SourceKind.VIDEO),
    ]


def test_manifest(tmp_path: Path) -> None:
    encode_video(tmp_path / "v.mp4", moving_frames(5))
    (tmp_path / "m.jsonl").write_text(
        json.dumps({"id": "demo_1", "instruction": "put the block on the plate", "path": "v.mp4"})
        + "\n\n"
        + json.dumps({"path": "v.mp4"})
        + "\n"
    )
    sources = expand_input(tmp_path / "m.jsonl")
    assert [(s.id, s.instruction) for s in sources] == [
        ("demo_1", "put the block on the plate"),
        ("v", None),
    ]
    (tmp_path / "bad.jsonl").write_text('{"path": "v.mp4"}\n{oops\n')
    with pytest.raises(SourceError, match=r"bad\.jsonl:2"):
        expand_input(tmp_path / "bad.jsonl")
    # One unusable item is one bad input; the manifest's other items go on.
    (tmp_path / "nopath.json").write_text(
        json.dumps([{"id": "x"}, {"id": "y", "path": "v.mp4"}, {"path": "gone.mp4"}])
    )
    found = expand_input(tmp_path / "nopath.json")
    assert [type(x).__name__ for x in found] == ["BadInput", "VideoSource", "BadInput"]
    assert isinstance(found[0], BadInput) and "item 1 has no 'path'" in found[0].error
    assert isinstance(found[2], BadInput) and "gone.mp4: no such file" in found[2].error


def test_discover_keeps_going_and_makes_unique_ids(tmp_path: Path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    first = encode_video(tmp_path / "a" / "clip.mp4", moving_frames(4))
    second = encode_video(tmp_path / "b" / "clip.mp4", moving_frames(4))
    found = discover([first, tmp_path / "nothing.mp4", second])
    assert [type(x).__name__ for x in found] == ["VideoSource", "BadInput", "VideoSource"]
    assert [x.id for x in found] == ["clip", "nothing", "clip-2"]
    bad = found[1]
    assert isinstance(bad, BadInput) and "nothing.mp4" in bad.error
