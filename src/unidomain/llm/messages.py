"""Chat messages with text and image parts; images become resized base64 data URLs."""

from __future__ import annotations

import base64
import hashlib
import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from PIL import Image

from unidomain.errors import InputError
from unidomain.files import read_bytes_limited
from unidomain.images import open_image

Role = Literal["system", "user", "assistant"]
DEFAULT_MAX_SIDE = 1024


@dataclass(frozen=True)
class TextPart:
    """A piece of text."""

    text: str


@dataclass(frozen=True)
class ImagePart:
    """An encoded image (PNG or JPEG bytes) sent as a data URL."""

    data: bytes
    mime: str
    detail: str | None = None

    @property
    def sha256(self) -> str:
        """Hash of the encoded bytes (used in cache summaries instead of the bytes)."""
        return hashlib.sha256(self.data).hexdigest()

    def data_url(self) -> str:
        """`data:<mime>;base64,<bytes>`."""
        return f"data:{self.mime};base64,{base64.b64encode(self.data).decode('ascii')}"


Part = TextPart | ImagePart


@dataclass(frozen=True)
class Message:
    """One chat turn."""

    role: Role
    parts: tuple[Part, ...]

    @property
    def text(self) -> str:
        """The text parts joined by newlines."""
        return "\n".join(p.text for p in self.parts if isinstance(p, TextPart))

    @property
    def images(self) -> tuple[ImagePart, ...]:
        """The image parts."""
        return tuple(p for p in self.parts if isinstance(p, ImagePart))

    def to_openai(self) -> dict[str, Any]:
        """The OpenAI chat format: a plain string when the message is text only."""
        if all(isinstance(p, TextPart) for p in self.parts):
            return {"role": self.role, "content": self.text}
        content: list[dict[str, Any]] = []
        for part in self.parts:
            if isinstance(part, TextPart):
                content.append({"type": "text", "text": part.text})
            else:
                image_url: dict[str, Any] = {"url": part.data_url()}
                if part.detail:
                    image_url["detail"] = part.detail
                content.append({"type": "image_url", "image_url": image_url})
        return {"role": self.role, "content": content}


def system(text: str) -> Message:
    """A system message."""
    return Message("system", (TextPart(text),))


def assistant(text: str) -> Message:
    """An assistant message (a previous answer, quoted back in follow-up turns)."""
    return Message("assistant", (TextPart(text),))


def user(*parts: str | Part) -> Message:
    """A user message from text and image parts, in order."""
    built: list[Part] = [TextPart(p) if isinstance(p, str) else p for p in parts]
    if not built:
        raise ValueError("a user message needs at least one part")
    return Message("user", tuple(built))


def as_messages(prompt: str | Message | Sequence[Message]) -> tuple[Message, ...]:
    """Accept a bare prompt string, one message, or a sequence of messages."""
    if isinstance(prompt, str):
        return (user(prompt),)
    if isinstance(prompt, Message):
        return (prompt,)
    messages = tuple(prompt)
    if not messages:
        raise ValueError("no messages to send")
    return messages


CHARS_PER_TOKEN = 3.5
IMAGE_TOKENS = 800


def estimate_tokens(messages: Sequence[Message]) -> int:
    """A cautious token count of messages (about 3.5 characters a token, an image ~ 800)."""
    chars = sum(len(m.text) for m in messages)
    return int(chars / CHARS_PER_TOKEN) + IMAGE_TOKENS * sum(len(m.images) for m in messages)


def to_openai(messages: Sequence[Message]) -> list[dict[str, Any]]:
    """Messages in the OpenAI chat format."""
    return [m.to_openai() for m in messages]


def _encode(image: Image.Image, fmt: str) -> bytes:
    buffer = io.BytesIO()
    if fmt == "JPEG":
        image.convert("RGB").save(buffer, format="JPEG", quality=90)
    else:
        image.save(buffer, format="PNG", optimize=False)
    return buffer.getvalue()


def _fit(image: Image.Image, max_side: int) -> Image.Image | None:
    """`image` shrunk so its longest side is `max_side`, or None when it already fits."""
    longest = max(image.size)
    if longest <= max_side:
        return None
    scale = max_side / longest
    size = (max(1, round(image.width * scale)), max(1, round(image.height * scale)))
    return image.resize(size, Image.Resampling.LANCZOS)


def image_from_file(
    path: str | Path, max_side: int = DEFAULT_MAX_SIDE, detail: str | None = None
) -> ImagePart:
    """Load an image file; PNG and JPEG that already fit are sent as they are, byte for byte."""
    path = Path(path)
    raw = read_bytes_limited(path)
    image = open_image(raw, path)
    fmt = image.format or "PNG"
    resized = _fit(image, max_side)
    if resized is None and fmt in ("PNG", "JPEG"):
        return ImagePart(raw, f"image/{fmt.lower()}", detail)
    out_fmt = "JPEG" if fmt == "JPEG" else "PNG"
    if out_fmt == "PNG" and image.mode not in ("RGB", "RGBA", "L", "LA"):
        image = image.convert("RGBA" if "A" in image.getbands() else "RGB")
        resized = _fit(image, max_side)
    data = _encode(resized if resized is not None else image, out_fmt)
    return ImagePart(data, f"image/{out_fmt.lower()}", detail)


def image_from_array(
    array: np.ndarray[Any, Any], max_side: int = DEFAULT_MAX_SIDE, detail: str | None = None
) -> ImagePart:
    """Encode an HxW, HxWx3 or HxWx4 array (uint8, or float in [0, 1]) as PNG."""
    arr = np.asarray(array)
    if arr.ndim not in (2, 3) or (arr.ndim == 3 and arr.shape[2] not in (1, 3, 4)):
        raise InputError(f"image array must be HxW, HxWx3 or HxWx4, got shape {arr.shape}")
    if arr.size == 0:
        raise InputError("image array is empty")
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[:, :, 0]
    if np.issubdtype(arr.dtype, np.floating):
        if not np.isfinite(arr).all() or arr.min() < 0.0 or arr.max() > 1.0:
            raise InputError("float image arrays must hold finite values in [0, 1]")
        arr = np.round(arr * 255.0).astype(np.uint8)
    elif arr.dtype != np.uint8:
        raise InputError(f"image arrays must be uint8 or float, got {arr.dtype}")
    image = Image.fromarray(np.ascontiguousarray(arr))
    resized = _fit(image, max_side)
    return ImagePart(_encode(resized if resized is not None else image, "PNG"), "image/png", detail)


def summarize_payload(payload: dict[str, Any]) -> dict[str, Any]:
    """A copy of a request payload with each image data URL replaced by its hash and size."""

    def shrink(value: Any) -> Any:
        if isinstance(value, dict):
            return {k: shrink(v) for k, v in value.items()}
        if isinstance(value, list):
            return [shrink(v) for v in value]
        if isinstance(value, str) and value.startswith("data:image/") and ";base64," in value:
            head, _, body = value.partition(";base64,")
            data = base64.b64decode(body)
            return f"{head};sha256={hashlib.sha256(data).hexdigest()};bytes={len(data)}"
        return value

    return {k: shrink(v) for k, v in payload.items()}
