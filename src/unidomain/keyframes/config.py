"""Options of keyframe extraction (a light module: the CLI reads defaults from it at startup)."""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass

from unidomain.errors import InputError

IMAGE_FORMATS = {"png": "PNG", "jpg": "JPEG"}
"""Keyframe image formats: CLI name → Pillow format."""
METHOD_VERSION = 1  # bump when the energy or selection rule changes, so resume redoes items


@dataclass(frozen=True)
class KeyframeConfig:
    """Options of keyframe extraction; None window means the adaptive rule."""

    window: int | None = None
    min_spacing: int = 0
    camera: str | None = None
    image_format: str = "png"
    plot: bool = True
    decode_threads: int = 0  # 0: automatic; 1: single-threaded decoding (best with many workers)
    allow_truncated: bool = False  # keep a video that decodes fewer frames than announced

    def __post_init__(self) -> None:
        if self.window is not None and self.window < 0:
            raise InputError(f"--window must be >= 0, got {self.window}")
        if self.min_spacing < 0:
            raise InputError(f"--min-spacing must be >= 0, got {self.min_spacing}")
        if self.image_format not in IMAGE_FORMATS:
            choices = ", ".join(IMAGE_FORMATS)
            raise InputError(f"--image-format must be one of {choices}, got {self.image_format!r}")

    def fingerprint(self, uses_camera: bool = True) -> str:
        """Hash of every option that changes the outputs (decoder threads do not)."""
        data = asdict(self)
        data.pop("decode_threads")
        if not uses_camera:
            data.pop("camera")
        if not self.allow_truncated:
            data.pop("allow_truncated")  # fingerprints from before the option stay valid
        data["method"] = METHOD_VERSION
        return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]
