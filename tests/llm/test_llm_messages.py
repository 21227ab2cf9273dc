"""Messages with text and images: resizing, encoding, data URLs, clear input errors."""

from __future__ import annotations

import base64
import io
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from unidomain.errors import InputError
from unidomain.llm.messages import (
    ImagePart,
    image_from_array,
    image_from_file,
    summarize_payload,
    system,
    to_openai,
    user,
)


def decode(part: ImagePart) -> Image.Image:
    return Image.open(io.BytesIO(part.data))


def test_large_file_is_resized_to_longest_side(tmp_path: Path) -> None:
    path = tmp_path / "scene.jpg"
    Image.new("RGB", (1600, 900), (200, 30, 30)).save(path, quality=95)
    part = image_from_file(path, max_side=512)
    image = decode(part)
    assert image.size == (512, 288)
    assert part.mime == "image/jpeg" and image.format == "JPEG"


def test_small_png_is_sent_byte_for_byte(tmp_path: Path) -> None:
    path = tmp_path / "frame.png"
    Image.new("RGB", (64, 48), (0, 128, 255)).save(path)
    part = image_from_file(path, max_side=512)
    assert part.data == path.read_bytes()
    url = part.data_url()
    assert url.startswith("data:image/png;base64,")
    assert base64.b64decode(url.split(",", 1)[1]) == path.read_bytes()


def test_other_formats_become_png(tmp_path: Path) -> None:
    path = tmp_path / "frame.bmp"
    Image.new("RGB", (300, 600), (1, 2, 3)).save(path)
    image = decode(image_from_file(path, max_side=100))
    assert (image.format, image.size) == ("PNG", (50, 100))


def test_arrays_uint8_and_float() -> None:
    arr = np.zeros((40, 80, 3), dtype=np.uint8)
    arr[:, :40] = 255
    image = decode(image_from_array(arr, max_side=20))
    assert image.size == (20, 10)
    assert image.getpixel((2, 5))[0] > 200 and image.getpixel((17, 5))[0] < 50
    gray = decode(image_from_array(np.full((10, 10), 0.5), max_side=64))
    assert gray.mode == "L" and gray.getpixel((0, 0)) == 128
    # Encoding is deterministic: same pixels, same bytes (so the same cache key).
    assert image_from_array(arr).data == image_from_array(arr.copy()).data


@pytest.mark.parametrize(
    ("array", "message"),
    [
        (np.zeros((4, 4, 2), np.uint8), "HxW, HxWx3 or HxWx4"),
        (np.full((4, 4), 1.5), r"in \[0, 1\]"),
        (np.zeros((4, 4), np.int64), "uint8 or float"),
        (np.zeros((0, 4), np.uint8), "empty"),
    ],
)
def test_bad_arrays(array: np.ndarray, message: str) -> None:
    with pytest.raises(InputError, match=message):
        image_from_array(array)


def test_bad_files_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"missing\.png: no such file"):
        image_from_file(tmp_path / "missing.png")
    bad = tmp_path / "notes.png"
    bad.write_text("this is not an image")
    with pytest.raises(InputError, match=r"notes\.png: not a readable image"):
        image_from_file(bad)


def test_openai_format_and_summary() -> None:
    part = image_from_array(np.zeros((8, 8, 3), np.uint8))
    messages = [system("You are a robot."), user("What is on the table?", part)]
    wire = to_openai(messages)
    assert wire[0] == {"role": "system", "content": "You are a robot."}
    assert wire[1]["content"][0] == {"type": "text", "text": "What is on the table?"}
    assert wire[1]["content"][1]["image_url"]["url"] == part.data_url()
    summary = summarize_payload({"messages": wire})
    url = summary["messages"][1]["content"][1]["image_url"]["url"]
    assert url == f"data:image/png;sha256={part.sha256};bytes={len(part.data)}"
