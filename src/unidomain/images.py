"""The one way user images are opened: a pixel limit before decoding, one clear error.

`open_image(source, name)` reads a file, a byte string or a file object with Pillow and returns
the decoded image. An image with more pixels than `max_image_pixels()` (Pillow's own limit,
about 89 megapixels, unless `UNIDOMAIN_MAX_IMAGE_MEGAPIXELS` says otherwise) is refused before
its pixels are decoded, so a small file that expands to gigabytes (a decompression bomb) costs
nothing. Pillow's warnings are captured, never printed; every error names the image by `name`.
"""

from __future__ import annotations

import io
import os
import re
import warnings
from pathlib import Path
from typing import IO

from PIL import Image, UnidentifiedImageError

from unidomain.errors import InputError

MAX_PIXELS_ENV = "UNIDOMAIN_MAX_IMAGE_MEGAPIXELS"


def max_image_pixels() -> int:
    """The largest image accepted (pixels): `$UNIDOMAIN_MAX_IMAGE_MEGAPIXELS` or Pillow's limit."""
    raw = os.environ.get(MAX_PIXELS_ENV, "").strip()
    if not raw:
        return int(Image.MAX_IMAGE_PIXELS or 89_478_485)
    try:
        value = float(raw)
    except ValueError:
        value = -1.0
    if not 0 < value < float("inf"):
        raise InputError(f"{MAX_PIXELS_ENV}={raw!r}: expected a positive number of megapixels")
    return max(1, int(value * 10**6))


def _too_large(name: str, size: tuple[int, int] | int, limit: int) -> InputError:
    dims = (
        f"{size[0]}x{size[1]} pixels"
        if isinstance(size, tuple)
        else f"{size / 10**6:.1f} megapixels"
    )
    return InputError(
        f"{name}: image of {dims} is larger than the limit of {limit / 10**6:.1f} megapixels "
        f"(set {MAX_PIXELS_ENV} to accept bigger images)"
    )


def open_image(
    source: str | Path | bytes | IO[bytes], name: str | Path | None = None
) -> Image.Image:
    """Decode an image (a path, bytes or a binary file object) fully, within the pixel limit.

    Raises InputError naming `name` (default: the path) for an unreadable, truncated or
    oversized image. The returned image (its `format` kept) no longer needs `source`.
    """
    label = str(name if name is not None else source if isinstance(source, str | Path) else "image")
    limit = max_image_pixels()
    stream: str | Path | IO[bytes] = io.BytesIO(source) if isinstance(source, bytes) else source
    with warnings.catch_warnings():
        # Pillow warns (DecompressionBombWarning) past its limit and raises past twice it; the
        # size check below decides instead, and nothing reaches the terminal.
        warnings.simplefilter("ignore")
        try:
            with Image.open(stream) as img:
                if img.width * img.height > limit:
                    raise _too_large(label, img.size, limit)
                img.load()
                image = img.copy()  # closing `img` frees its pixels; the copy keeps them
                image.format = img.format
        except Image.DecompressionBombError as exc:
            found = re.search(r"\((\d+) pixels\)", str(exc))
            raise _too_large(label, int(found.group(1)) if found else limit + 1, limit) from None
        except FileNotFoundError:
            raise InputError(f"{label}: no such image file") from None
        except IsADirectoryError:
            raise InputError(f"{label}: is a directory, expected an image file") from None
        except (UnidentifiedImageError, OSError, SyntaxError, ValueError, EOFError) as exc:
            raise InputError(f"{label}: not a readable image ({_reason(exc)})") from None
    return image


def _reason(exc: BaseException) -> str:
    """Pillow's message without the repr of the stream it was reading."""
    text = str(exc)
    if isinstance(exc, UnidentifiedImageError):
        return "unknown image format"
    return text.split(" <_io.", 1)[0].rstrip(" :") or type(exc).__name__
