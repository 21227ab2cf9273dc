"""Demonstration inputs (videos, frame folders, GIFs, LeRobot datasets) as streams of frames."""

from __future__ import annotations

import functools
import hashlib
import json
import os
import re
from collections import deque
from collections.abc import Generator, Iterable, Iterator, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Any

try:  # video files need PyAV (the `video` extra); frame folders, GIFs and images do not
    import av
except ImportError:  # pragma: no cover - exercised by installs without the extra
    av = None  # type: ignore[assignment]
from PIL import Image, ImageSequence

from unidomain.errors import InputError
from unidomain.files import check_json_depth, loads_json, read_text_limited
from unidomain.images import open_image
from unidomain.keyframes.energy import image_energy, video_frame_energy
from unidomain.manifest import iter_manifest_rows

IMAGE_SUFFIXES = frozenset({".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".ppm"})
VIDEO_SUFFIXES = frozenset(
    {
        ".mp4",
        ".m4v",
        ".mov",
        ".mkv",
        ".avi",
        ".webm",
        ".mpg",
        ".mpeg",
        ".ts",
        ".flv",
        ".wmv",
        ".ogv",
    }
)
GIF_SUFFIXES = frozenset({".gif"})
MANIFEST_SUFFIXES = frozenset({".json", ".jsonl"})


@functools.cache
def _accurate() -> Any:
    """Accurate YUV → RGB for saved keyframe images (swscale's fast path is off by ~1.4 levels)."""
    from av.video.reformatter import Interpolation

    return (
        Interpolation.BILINEAR
        | Interpolation.ACCURATE_RND
        | Interpolation.FULL_CHR_H_INT
        | Interpolation.BITEXACT
    )


_LOOKAHEAD = 3  # decoded frames waiting for their energy
TRUNCATED_HINT = " (a truncated or damaged file; --allow-truncated keeps the frames decoded)"


class SourceError(InputError):
    """An input that cannot be read: the message names the file and the problem."""


class SourceKind(str, Enum):
    """What an input is."""

    VIDEO = "video"
    FRAMES = "frames"
    GIF = "gif"
    LEROBOT = "lerobot"


@dataclass
class Frame:
    """One decoded frame: its index, its energy and what is needed to save it as an image."""

    index: int
    energy: int
    payload: Any  # av.VideoFrame, PIL.Image.Image, or the Path of an image spilled to disk

    def image(self) -> Image.Image:
        """The frame as an RGB image."""
        if isinstance(self.payload, Path):
            with Image.open(self.payload) as img:
                return img.convert("RGB")
        if isinstance(self.payload, Image.Image):
            return self.payload if self.payload.mode == "RGB" else self.payload.convert("RGB")
        rgb = self.payload.reformat(format="rgb24", interpolation=_accurate())
        image: Image.Image = rgb.to_image()
        return image


def natural_key(name: str) -> tuple[tuple[Any, ...], str]:
    """Sort key putting `2.jpg` before `10.jpg` (digit runs compare as numbers).

    Five lines do not justify a dependency on natsort. re.split with a capture group alternates
    text and digit runs, so tuples compare str with str and int with int; the name breaks ties.
    """
    parts = re.split(r"(\d+)", name)
    key = tuple(int(p) if i % 2 else p.lower() for i, p in enumerate(parts))
    return key, name


def _signature(path: Path) -> str:
    try:
        st = path.stat()
    except OSError:
        return f"{path}:missing"
    return f"{path.resolve()}:{st.st_size}:{st.st_mtime_ns}"


@dataclass
class Source:
    """A demonstration to extract keyframes from; subclasses decode their frames."""

    id: str
    path: Path
    kind: SourceKind
    fps: float | None = None
    length_hint: int | None = None  # expected frame count, exact where the format says so
    instruction: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)
    # Set by the caller: a decoding error ends the stream (kept as `stop_reason`) instead of
    # failing it, and the shortfall is reported by `truncation()` as a warning.
    allow_truncated: bool = False
    announced_frames: int | None = field(default=None, init=False)  # as the container states
    stop_reason: str | None = field(default=None, init=False)

    def frames(self) -> Generator[Frame, None, None]:
        """Decode frames in order, computing energies on the way."""
        raise NotImplementedError

    def truncation(self, decoded: int) -> str | None:
        """Why `decoded` frames are fewer than the input announces; None when they are not."""
        if self.stop_reason is not None:
            return f"{self.path}: decoding stopped after {decoded} frames: {self.stop_reason}"
        return None

    def open(self) -> None:
        """Read headers (frame count, fps); raise SourceError when unusable."""

    def signature(self) -> str:
        """Changes when the input's content may have changed (for resume)."""
        return _signature(self.path)

    def describe(self) -> dict[str, Any]:
        """Metadata recorded in energy.json."""
        out: dict[str, Any] = {"source": str(self.path), "kind": self.kind.value, "fps": self.fps}
        if self.instruction is not None:
            out["instruction"] = self.instruction
        out.update(self.extra)
        return out


@dataclass
class VideoSource(Source):
    """Any file FFmpeg can read, decoded with PyAV; optionally a time range of it (LeRobot v3)."""

    start_s: float | None = None
    end_s: float | None = None
    decode_threads: int = 0  # 0: FFmpeg's automatic frame/slice threading; 1: single thread
    announced_end_s: float | None = field(default=None, init=False)  # end of the stream
    last_time: float | None = field(default=None, init=False)  # of the last decoded frame
    reached_end: bool = field(default=False, init=False)  # the time range's end was reached

    def signature(self) -> str:
        """The file's signature plus the time range, if any."""
        return f"{_signature(self.path)}:{self.start_s}:{self.end_s}"

    def open(self) -> None:
        """Probe the container for fps, the frame count and the duration it announces."""
        container = _open_container(self.path)
        with container:
            stream = container.streams.video[0]
            rate = stream.average_rate or stream.guessed_rate
            if rate:
                self.fps = float(rate)
            if stream.frames:
                self.announced_frames = int(stream.frames)
            if stream.duration and stream.time_base:
                start = stream.start_time or 0
                self.announced_end_s = float((start + stream.duration) * stream.time_base)
            elif container.duration:
                self.announced_end_s = container.duration / 1_000_000
            if self.start_s is not None and self.end_s is not None and self.fps:
                self.length_hint = self.length_hint or round((self.end_s - self.start_s) * self.fps)
            elif not self.length_hint:
                if stream.frames:
                    self.length_hint = int(stream.frames)
                elif stream.duration and stream.time_base and self.fps:
                    self.length_hint = round(float(stream.duration * stream.time_base) * self.fps)
                elif container.duration and self.fps:
                    self.length_hint = round(container.duration / 1_000_000 * self.fps)

    def frames(self) -> Generator[Frame, None, None]:
        """Decode the video stream (or the selected time range) frame by frame."""
        container = _open_container(self.path)
        with container:
            stream = container.streams.video[0]
            if self.decode_threads == 1:
                stream.thread_type = "NONE"
            else:
                stream.thread_type = "AUTO"
                if self.decode_threads > 1:
                    stream.thread_count = self.decode_threads
            half = 0.5 / self.fps if self.fps else 1e-6
            if self.start_s and stream.time_base:
                # Seek to the keyframe before the range, then skip to its first frame.
                container.seek(int(self.start_s / stream.time_base), stream=stream, backward=True)
            self.stop_reason, self.last_time, self.reached_end = None, None, False
            index = 0
            # Energies run on a helper thread while the decoder works on the next frames
            # (Pillow and PyAV release the GIL); a short queue keeps memory flat.
            pending: deque[tuple[av.VideoFrame, Future[int]]] = deque()
            with ThreadPoolExecutor(max_workers=1, thread_name_prefix="energy") as pool:
                try:
                    for frame in container.decode(stream):
                        if not self._in_range(frame, half):
                            if self.reached_end:
                                break
                            continue
                        pending.append((frame, pool.submit(video_frame_energy, frame)))
                        if len(pending) > _LOOKAHEAD:
                            done, energy = pending.popleft()
                            self.last_time = done.time
                            yield Frame(index, energy.result(), done)
                            index += 1
                except av.FFmpegError as exc:
                    decoded = index + len(pending)
                    if not self.allow_truncated or decoded == 0:
                        raise SourceError(
                            f"{self.path}: video decoding failed after {decoded}"
                            f"{self._of_announced()} frames: {exc}{TRUNCATED_HINT}"
                        ) from exc
                    self.stop_reason = str(exc)
                while pending:
                    done, energy = pending.popleft()
                    self.last_time = done.time
                    yield Frame(index, energy.result(), done)
                    index += 1
            if index == 0:
                raise SourceError(f"{self.path}: no decodable video frames")

    def _in_range(self, frame: av.VideoFrame, half: float) -> bool:
        """Whether `frame` is inside the time range; sets `reached_end` past its end."""
        if self.start_s is None and self.end_s is None:
            return True
        t = frame.time if frame.time is not None else 0.0
        if self.end_s is not None and t >= self.end_s - half:
            self.reached_end = True
            return False
        return self.start_s is None or t >= self.start_s - half

    def _of_announced(self) -> str:
        if self.start_s is None and self.end_s is None and self.announced_frames:
            return f" of the {self.announced_frames}"
        return ""

    def truncation(self, decoded: int) -> str | None:
        """A shortfall against the container's frame count, or a time range left unfinished.

        Fewer frames than announced is not a shortfall when the last frame still reaches the
        announced end of the stream (an edit list that hides leading frames).
        """
        if self.stop_reason is not None:
            return (
                f"{self.path}: decoding stopped after {decoded}{self._of_announced()} frames: "
                f"{self.stop_reason}"
            )
        step = 1.5 / self.fps if self.fps else 0.0
        if self.start_s is not None or self.end_s is not None:
            if self.end_s is None or self.reached_end or self.last_time is None:
                return None
            if self.last_time + step >= self.end_s:
                return None
            return (
                f"{self.path}: the video ends at {self.last_time:.3f} s after {decoded} frames of "
                f"the episode, which runs to {self.end_s:.3f} s"
            )
        announced = self.announced_frames
        if not announced or decoded >= announced:
            return None
        end = self.announced_end_s
        if end is not None and self.last_time is not None and self.last_time + step >= end:
            return None
        return f"{self.path}: decoded {decoded} of the {announced} frames its container announces"


def _open_container(path: Path) -> Any:
    if not path.is_file():
        what = "not a regular file" if path.exists() else "file not found"
        raise SourceError(f"{path}: {what}")
    if av is None:
        raise SourceError(f"{path}: reading a video needs PyAV: pip install 'unidomain[video]'")
    try:
        container = av.open(str(path))
    except (av.FFmpegError, OSError) as exc:
        raise SourceError(f"{path}: not a readable video: {exc}") from exc
    if not container.streams.video:
        container.close()
        raise SourceError(f"{path}: contains no video stream")
    return container


@dataclass
class FrameFolderSource(Source):
    """A folder of frame images in natural order."""

    files: list[Path] = field(default_factory=list)

    def open(self) -> None:
        """List the frame images."""
        if not self.files:
            self.files = list_frame_files(self.path)
        if not self.files:
            raise SourceError(f"{self.path}: no frame images ({', '.join(sorted(IMAGE_SUFFIXES))})")
        self.length_hint = len(self.files)

    def signature(self) -> str:
        """Folder signature over every frame file."""
        files = self.files or list_frame_files(self.path)
        digest = hashlib.sha256("\n".join(_signature(f) for f in files).encode()).hexdigest()
        return f"{self.path.resolve()}:{len(files)}:{digest}"

    def frames(self) -> Generator[Frame, None, None]:
        """Open each image with Pillow; every frame must have the first frame's size."""
        first: tuple[Path, tuple[int, int]] | None = None
        for index, file in enumerate(self.files):
            try:
                image = open_image(file)
            except InputError as exc:
                raise SourceError(f"cannot read frame image: {exc}") from None
            if first is None:
                first = (file, image.size)
            elif image.size != first[1]:
                (w, h), (w0, h0) = image.size, first[1]
                raise SourceError(
                    f"{file}: frame is {w}x{h} but the first frame {first[0].name} is {w0}x{h0}; "
                    "all frames of a folder must have one size (energies of different sizes "
                    "cannot be compared)"
                )
            yield Frame(index, image_energy(image), image)


def list_frame_files(folder: Path) -> list[Path]:
    """Image files directly inside `folder`, naturally sorted (hidden files skipped)."""
    try:
        entries = list(os.scandir(folder))
    except OSError as exc:
        raise SourceError(f"{folder}: cannot list folder: {exc}") from exc
    files = [
        Path(e.path)
        for e in entries
        if e.is_file()
        and not e.name.startswith(".")
        and Path(e.name).suffix.lower() in IMAGE_SUFFIXES
    ]
    return sorted(files, key=lambda p: natural_key(p.name))


@dataclass
class GifSource(Source):
    """An animated GIF, composited frame by frame by Pillow."""

    def open(self) -> None:
        """Read the frame count and the frame duration."""
        if not self.path.is_file():
            raise SourceError(f"{self.path}: file not found")
        try:
            open_image(self.path)  # the first frame: size limit and readability
        except InputError as exc:
            raise SourceError(str(exc)) from None
        try:
            with Image.open(self.path) as img:
                self.length_hint = int(getattr(img, "n_frames", 1))
                duration = img.info.get("duration")
                if duration:
                    self.fps = 1000.0 / float(duration)
        except (OSError, SyntaxError, ValueError) as exc:
            raise SourceError(f"{self.path}: not a readable GIF: {exc}") from exc

    def frames(self) -> Generator[Frame, None, None]:
        """Iterate the composited frames as RGB images."""
        index = 0
        try:
            with Image.open(self.path) as img:
                for frame in ImageSequence.Iterator(img):
                    rgb = frame.convert("RGB")
                    yield Frame(index, image_energy(rgb), rgb)
                    index += 1
        except (OSError, SyntaxError, ValueError, EOFError) as exc:
            raise SourceError(
                f"{self.path}: GIF decoding failed after {index} frames: {exc}"
            ) from exc
        if index == 0:
            raise SourceError(f"{self.path}: GIF has no frames")


@dataclass
class ParquetImageSource(Source):
    """A LeRobot image feature stored in parquet (struct of PNG/JPEG bytes) for one episode."""

    column: str = ""
    episode: int = 0
    data_file: Path = Path()

    def signature(self) -> str:
        """Signature of the parquet file holding the episode."""
        return _signature(self.data_file) + f":{self.column}:{self.episode}"

    def frames(self) -> Generator[Frame, None, None]:
        """Stream the episode's rows in record batches and decode each image."""

        from unidomain.keyframes.lerobot import parquet

        pq = parquet()

        try:
            parquet = pq.ParquetFile(self.data_file)
            columns = [self.column]
            has_episode = "episode_index" in parquet.schema_arrow.names
            if has_episode:
                columns.append("episode_index")
            index = 0
            for batch in parquet.iter_batches(columns=columns, batch_size=64):
                cells = batch.column(0).to_pylist()
                episodes = (
                    batch.column(1).to_pylist() if has_episode else [self.episode] * len(cells)
                )
                for cell, episode in zip(cells, episodes, strict=True):
                    if episode != self.episode:
                        continue
                    data = cell.get("bytes") if isinstance(cell, dict) else cell
                    if not data:
                        raise SourceError(
                            f"{self.data_file}: row {index} of {self.column} has no image bytes"
                        )
                    image = open_image(data, f"{self.data_file}: row {index} of {self.column}")
                    image = image.convert("RGB")
                    yield Frame(index, image_energy(image), image)
                    index += 1
        except SourceError:
            raise
        except InputError as exc:
            raise SourceError(str(exc)) from None
        except Exception as exc:  # pyarrow and Pillow raise many types for broken files
            raise SourceError(f"{self.data_file}: cannot read {self.column}: {exc}") from exc
        if index == 0:
            raise SourceError(f"{self.data_file}: episode {self.episode} has no rows")


# ----------------------------------------------------------------------------- metadata files


def is_lerobot_dataset(folder: Path) -> bool:
    """A LeRobot-format dataset has meta/info.json (of any kind: reading it reports a bad one)."""
    return (folder / "meta" / "info.json").exists()


def _read_text(path: Path, limit: int | None) -> str:
    """The text of a metadata file: regular files only, size-limited (`unidomain.files`)."""
    try:
        return read_text_limited(path, limit)
    except InputError as exc:
        raise SourceError(str(exc)) from None


def read_json_limited(path: Path, limit: int | None = None) -> Any:
    """A JSON file (a manifest, info.json), refused past the size limit or when not a file."""
    try:
        return loads_json(_read_text(path, limit), path)
    except InputError as exc:
        raise SourceError(str(exc)) from None


def read_jsonl_limited(path: Path, limit: int | None = None) -> list[tuple[int, Any]]:
    """(line number, value) of every non-blank line of a JSONL file."""
    rows: list[tuple[int, Any]] = []
    for number, line in enumerate(_read_text(path, limit).splitlines(), start=1):
        if not line.strip():
            continue
        try:
            check_json_depth(line, f"{path}:{number}")
            rows.append((number, json.loads(line)))
        except InputError as exc:
            raise SourceError(str(exc)) from None
        except json.JSONDecodeError as exc:
            raise SourceError(f"{path}:{number}: invalid JSON line: {exc.msg}") from None
    return rows


# ----------------------------------------------------------------------------- discovery


@dataclass
class BadInput:
    """An input that could not even be turned into a source; reported, never fatal to a batch."""

    id: str
    path: Path
    error: str


def _source_for_file(path: Path, sid: str, decode_threads: int) -> Source:
    suffix = path.suffix.lower()
    if suffix in GIF_SUFFIXES:
        return GifSource(sid, path, SourceKind.GIF)
    if suffix in IMAGE_SUFFIXES:
        raise SourceError(f"{path}: a single image is not a demonstration; pass its folder")
    return VideoSource(sid, path, SourceKind.VIDEO, decode_threads=decode_threads)


def _is_media_file(path: Path) -> bool:
    suffix = path.suffix.lower()
    return suffix in VIDEO_SUFFIXES or suffix in GIF_SUFFIXES


def expand_input(
    path: Path, camera: str | None = None, decode_threads: int = 0, sid: str | None = None
) -> list[Source | BadInput]:
    """The sources one input stands for; parts of it that cannot be used come back as BadInput.

    Raises SourceError when the input as a whole cannot be used (missing, not a file or folder,
    an unreadable manifest or dataset, a folder with nothing to extract).
    """
    return list(iter_input(path, camera, decode_threads, sid))


def iter_input(
    path: Path, camera: str | None = None, decode_threads: int = 0, sid: str | None = None
) -> Iterator[Source | BadInput]:
    """`expand_input`, one source at a time: a manifest's items are read as they are taken
    (after one pass that checks the manifest as a whole, so its errors come before any item)."""
    if path.is_file() and path.suffix.lower() in MANIFEST_SUFFIXES:
        yield from iter_manifest_sources(path, camera, decode_threads)
        return
    yield from _expand(path, camera, decode_threads, sid)


def _expand(
    path: Path, camera: str | None, decode_threads: int, sid: str | None
) -> list[Source | BadInput]:
    if not path.exists():
        raise SourceError(f"{path}: no such file or folder")
    if not path.is_file() and not path.is_dir():
        raise SourceError(f"{path}: not a regular file or folder (a pipe, device or socket)")
    base = sid or (path.name if path.is_dir() else path.stem)
    if path.is_file():
        if path.suffix.lower() in MANIFEST_SUFFIXES:
            return read_manifest(path, camera, decode_threads)
        return [_source_for_file(path, base, decode_threads)]
    if is_lerobot_dataset(path):
        from unidomain.keyframes.lerobot import lerobot_sources

        episodes = lerobot_sources(path, camera, decode_threads)
        if sid:
            for item in episodes:
                item.id = f"{sid}/{item.id.split('/', 1)[1]}"
        return episodes
    if list_frame_files(path):
        return [FrameFolderSource(base, path, SourceKind.FRAMES)]
    found = _expand_folder(path, base, camera, decode_threads)
    if not found:
        raise SourceError(
            f"{path}: no frame images, videos, GIFs, frame folders or LeRobot datasets found"
        )
    return found


def _expand_folder(
    folder: Path, base: str, camera: str | None, decode_threads: int
) -> list[Source | BadInput]:
    """The inputs inside a folder, one level deep; a bad one does not hide the others."""
    found: list[Source | BadInput] = []
    for entry in sorted(os.scandir(folder), key=lambda e: natural_key(e.name)):
        if entry.name.startswith("."):
            continue
        child = Path(entry.path)
        try:
            found.extend(_expand_child(child, base, camera, decode_threads))
        except SourceError as exc:
            found.append(BadInput(f"{base}/{child.name}", child, str(exc)))
    return found


def _expand_child(
    child: Path, base: str, camera: str | None, decode_threads: int
) -> list[Source | BadInput]:
    if child.is_file():
        if _is_media_file(child):
            return [_source_for_file(child, f"{base}/{child.stem}", decode_threads)]
        return []
    if not child.is_dir():
        return []
    if is_lerobot_dataset(child):
        from unidomain.keyframes.lerobot import lerobot_sources

        episodes = lerobot_sources(child, camera, decode_threads)
        for item in episodes:
            item.id = f"{base}/{item.id}"
        return episodes
    if list_frame_files(child):
        return [FrameFolderSource(f"{base}/{child.name}", child, SourceKind.FRAMES)]
    return []


def read_manifest(path: Path, camera: str | None, decode_threads: int) -> list[Source | BadInput]:
    """Sources of a manifest: a JSON list or JSONL of {id, instruction, path}, paths relative.

    An item that cannot be used is one BadInput; the manifest's other items go on.
    """
    return list(iter_manifest_sources(path, camera, decode_threads))


def iter_manifest_sources(
    path: Path, camera: str | None, decode_threads: int
) -> Iterator[Source | BadInput]:
    """`read_manifest`, one item at a time (a first pass checks that every line reads)."""
    try:
        for _ in iter_manifest_rows(path):
            pass
        rows = iter_manifest_rows(path)
        for number, (where, row) in enumerate(rows, start=1):
            yield from _manifest_item(path, number, where, row, camera, decode_threads)
    except InputError as exc:
        raise SourceError(str(exc)) from None


def _manifest_item(
    path: Path, number: int, where: str, row: Any, camera: str | None, decode_threads: int
) -> list[Source | BadInput]:
    if not isinstance(row, dict) or not isinstance(row.get("path"), str) or not row["path"]:
        return [BadInput(f"{path.stem}/item_{number}", path, f"{where} has no 'path'")]
    item_path = (path.parent / row["path"]).resolve()
    item_id = str(row.get("id") or item_path.stem)
    try:
        found = expand_input(item_path, camera, decode_threads, sid=item_id)
    except SourceError as exc:
        return [BadInput(item_id, item_path, str(exc))]
    for item in found:
        if isinstance(item, Source) and row.get("instruction") and item.instruction is None:
            item.instruction = str(row["instruction"])
    return found


def _safe_id(sid: str) -> str:
    parts = [re.sub(r"[^A-Za-z0-9._+-]+", "_", p).strip("._") or "input" for p in sid.split("/")]
    return "/".join(parts)


def discover(
    inputs: Sequence[Path], camera: str | None = None, decode_threads: int = 0
) -> list[Source | BadInput]:
    """Expand command-line inputs into sources with unique, filesystem-safe ids."""
    return list(iter_sources(inputs, camera, decode_threads))


def iter_sources(
    inputs: Iterable[Path], camera: str | None = None, decode_threads: int = 0
) -> Iterator[Source | BadInput]:
    """`discover`, one source at a time (only the ids seen so far are kept)."""
    seen: dict[str, int] = {}
    for path in inputs:
        try:
            for item in iter_input(path, camera, decode_threads):
                yield _unique(item, seen)
        except SourceError as exc:
            yield _unique(BadInput(path.stem or path.name, path, str(exc)), seen)
        except Exception as exc:  # one input that breaks in an unforeseen way never stops a batch
            problem = f"{path}: unexpected {type(exc).__name__}: {exc}"
            yield _unique(BadInput(path.stem or path.name, path, problem), seen)


def _unique(item: Source | BadInput, seen: dict[str, int]) -> Source | BadInput:
    base = _safe_id(item.id)
    count = seen.get(base, 0) + 1
    seen[base] = count
    item.id = base if count == 1 else f"{base}-{count}"
    return item
