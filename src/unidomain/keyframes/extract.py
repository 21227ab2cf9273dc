"""Extract the keyframes of one demonstration into its own output folder, in one streaming pass."""

from __future__ import annotations

import contextlib
import os
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Any

import unidomain
from unidomain.files import atomic_write_json
from unidomain.keyframes.config import IMAGE_FORMATS, KeyframeConfig
from unidomain.keyframes.energy import GRAYSCALE
from unidomain.keyframes.selection import EventKind, StreamingSelector, select_keyframes
from unidomain.keyframes.sources import TRUNCATED_HINT, Frame, Source, SourceError
from unidomain.keyframes.window import adaptive_window, resolve_window

ENERGY_FILE = "energy.json"
PLOT_FILE = "energy.png"
KEYFRAME_DIR = "keyframes"
SPILL_DIR = ".spill"
# Decoded frames held in memory while undecided. Normally 2-4 are; only sequences with many
# exactly equal window extrema hold more, and those are written to disk instead.
HOLD_LIMIT = 16

FramesCallback = Callable[[int], None]
"""`callback(count)`: called with the number of frames decoded since the last call."""


class ItemStatus(str, Enum):
    """Outcome of one input of a batch."""

    DONE = "done"
    SKIPPED = "skipped"  # finished in an earlier run with the same input and options
    FAILED = "failed"


@dataclass
class KeyframeResult:
    """What happened to one input; `to_json` is the CLI contract of DESIGN.md §4 (plus status)."""

    id: str
    input: str
    status: ItemStatus
    frames: int | None = None
    window: int | None = None
    keyframes: list[int] = field(default_factory=list)
    energy: str | None = None
    output: str | None = None
    error: str | None = None
    warnings: list[str] = field(default_factory=list)  # e.g. a truncated video kept
    seconds: float = 0.0
    second_pass: bool = False  # the frame-count hint was wrong and missing keyframes were re-read
    spilled: int = 0  # held frames written to disk to bound memory

    def to_json(self) -> dict[str, Any]:
        """The per-input object printed by `unidomain keyframes --json`."""
        return {
            "id": self.id,
            "input": self.input,
            "status": self.status.value,
            "frames": self.frames,
            "window": self.window,
            "keyframes": list(self.keyframes),
            "energy": self.energy,
            "output": self.output,
            "error": self.error,
            "warnings": list(self.warnings),
        }


def keyframe_name(index: int, image_format: str) -> str:
    """File name of the keyframe image for frame `index`."""
    return f"{index:06d}.{image_format}"


def output_dir(out_root: Path, source_id: str) -> Path:
    """Folder holding the outputs of one input."""
    return out_root / source_id


class _KeyframeWriter:
    """Saves and withdraws keyframe images inside the temporary output folder."""

    def __init__(self, folder: Path, image_format: str) -> None:
        self.folder = folder
        self.spill_folder = folder.parent / SPILL_DIR
        self.image_format = image_format
        self.written: set[int] = set()
        self.spilled = 0
        self.size: tuple[int, int] | None = None

    def check_size(self, source: Source, frame: Frame) -> None:
        """Remember the first frame's size; a frame of another size is an input error."""
        size = (int(frame.payload.width), int(frame.payload.height))
        if self.size is None:
            self.size = size
        elif size != self.size:
            raise SourceError(
                f"{source.path}: frame {frame.index} is {size[0]}x{size[1]} but the first frame "
                f"is {self.size[0]}x{self.size[1]}; energies of frames of different sizes "
                "cannot be compared"
            )

    def _write(self, frame: Frame, path: Path) -> None:
        # PNG level 1: lossless like level 6 but several times faster on noisy camera frames.
        options: dict[str, Any] = (
            {"quality": 95} if self.image_format == "jpg" else {"compress_level": 1}
        )
        frame.image().save(path, IMAGE_FORMATS[self.image_format], **options)

    def save(self, frame: Frame) -> None:
        path = self.folder / keyframe_name(frame.index, self.image_format)
        if isinstance(frame.payload, Path):
            os.replace(frame.payload, path)
        else:
            self._write(frame, path)
        self.written.add(frame.index)

    def spill(self, frame: Frame) -> None:
        """Write a held frame to disk and let go of its decoded pixels."""
        self.spill_folder.mkdir(exist_ok=True)
        path = self.spill_folder / keyframe_name(frame.index, self.image_format)
        self._write(frame, path)
        frame.payload = path
        self.spilled += 1

    def drop(self, index: int) -> None:
        (self.folder / keyframe_name(index, self.image_format)).unlink(missing_ok=True)
        self.written.discard(index)


def _replace_dir(tmp: Path, dest: Path) -> None:
    """Move the finished temporary folder into place, replacing an older result."""
    dest.parent.mkdir(parents=True, exist_ok=True)
    if dest.exists():
        old = dest.with_name(f".{dest.name}.old")
        if old.exists():
            shutil.rmtree(old)
        os.replace(dest, old)
        os.replace(tmp, dest)
        shutil.rmtree(old)
    else:
        os.replace(tmp, dest)


def extract(
    source: Source,
    out_root: Path,
    config: KeyframeConfig,
    progress: FramesCallback | None = None,
) -> KeyframeResult:
    """Decode `source` once, select keyframes, write images, energy.json and the plot."""
    started = time.perf_counter()
    source.open()
    dest = output_dir(out_root, source.id)
    tmp = dest.with_name(f".{dest.name}.partial")
    if tmp.exists():
        shutil.rmtree(tmp)  # left by a crashed run
    (tmp / KEYFRAME_DIR).mkdir(parents=True)
    try:
        result = _extract_into(source, tmp, config, progress)
        _replace_dir(tmp, dest)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    result.output = str(dest)
    result.energy = str(dest / ENERGY_FILE)
    result.seconds = time.perf_counter() - started
    return result


def _extract_into(
    source: Source, tmp: Path, config: KeyframeConfig, progress: FramesCallback | None
) -> KeyframeResult:
    hint = source.length_hint
    if config.window is not None:
        predicted = config.window
    else:
        predicted = adaptive_window(hint) if hint else adaptive_window(500)
    selector: StreamingSelector[Frame] = StreamingSelector(predicted, config.min_spacing)
    writer = _KeyframeWriter(tmp / KEYFRAME_DIR, config.image_format)
    source.allow_truncated = config.allow_truncated
    _stream(source, selector, writer, progress)

    energies = selector.energies
    n = len(energies)
    warnings: list[str] = []
    shortfall = source.truncation(n)
    if shortfall is not None:
        if not config.allow_truncated:
            raise SourceError(shortfall + TRUNCATED_HINT)
        warnings.append(f"{shortfall}; kept the {n} frames decoded (--allow-truncated)")
    window = resolve_window(n, config.window)
    keyframes = select_keyframes(energies, window, config.min_spacing)
    second_pass = keyframes != selector.kept and _repair(source, writer, keyframes)
    shutil.rmtree(writer.spill_folder, ignore_errors=True)
    images = [f"{KEYFRAME_DIR}/{keyframe_name(i, config.image_format)}" for i in keyframes]
    record: dict[str, Any] = source.describe()
    record.update(
        {
            "id": source.id,
            "frames": n,
            "expected_frames": hint,
            "announced_frames": source.announced_frames,
            "width": writer.size[0] if writer.size else None,
            "height": writer.size[1] if writer.size else None,
            "window": window,
            "window_rule": "override" if config.window is not None else "adaptive",
            "min_spacing": config.min_spacing,
            "grayscale": GRAYSCALE,
            "energy_definition": "E_t = sum over all pixels of L_t(i, j)^2",
            "energies": energies,
            "keyframes": keyframes,
            "keyframe_images": images,
            "warnings": warnings,
            "unidomain": unidomain.__version__,
        }
    )
    atomic_write_json(tmp / ENERGY_FILE, record)
    if config.plot:
        from unidomain.viz.energy import plot_energy

        plot_energy(
            energies,
            keyframes,
            window,
            tmp / PLOT_FILE,
            title=source.id,
            thumbnails=[tmp / p for p in images],
        )
    return KeyframeResult(
        id=source.id,
        input=str(source.path),
        status=ItemStatus.DONE,
        frames=n,
        window=window,
        keyframes=keyframes,
        warnings=warnings,
        second_pass=second_pass,
        spilled=writer.spilled,
    )


def _stream(
    source: Source,
    selector: StreamingSelector[Frame],
    writer: _KeyframeWriter,
    progress: FramesCallback | None,
) -> None:
    """Decode every frame once, feeding the selector; keep, drop and spill images as told."""

    def handle(events: list[Any]) -> None:
        for event in events:
            if event.kind is EventKind.KEEP:
                writer.save(event.payload)
            else:
                writer.drop(event.index)

    pending = 0
    for frame in source.frames():
        writer.check_size(source, frame)
        handle(selector.push(frame.energy, frame))
        if selector.held > HOLD_LIMIT:
            for held in selector.held_payloads():
                if held is not frame and not isinstance(held.payload, Path):
                    writer.spill(held)
        pending += 1
        if progress is not None and pending >= 32:
            progress(pending)
            pending = 0
    handle(selector.finish())
    if progress is not None and pending:
        progress(pending)


def _repair(source: Source, writer: _KeyframeWriter, keyframes: list[int]) -> bool:
    """The frame-count hint was wrong, so K changed: fix the saved set (True: frames re-read)."""
    wanted = set(keyframes)
    for index in sorted(writer.written - wanted):
        writer.drop(index)
    missing = wanted - writer.written
    if not missing:
        return False
    last = max(missing)
    with contextlib.closing(source.frames()) as again:
        for frame in again:
            if frame.index in missing:
                writer.save(frame)
            if frame.index >= last:
                break
    return True
