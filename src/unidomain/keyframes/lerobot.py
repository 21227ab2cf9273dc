"""LeRobot-format datasets (v2.x, v3.0): metadata checked against a schema, one source per episode.

Metadata is read without lerobot. `meta/info.json` and each episode row are validated with
pydantic; a problem is a `SourceError` naming the file, the row and the field. A dataset whose
info.json is unusable is one bad input; an episode row that is unusable is one bad input too,
and the dataset's other episodes go on. Path templates may only use their documented fields
and must stay inside the dataset folder.
"""

from __future__ import annotations

import os
import re
import string
from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from unidomain.keyframes.sources import (
    BadInput,
    ParquetImageSource,
    Source,
    SourceError,
    SourceKind,
    VideoSource,
    natural_key,
    read_json_limited,
    read_jsonl_limited,
)

LEROBOT_EPISODES_MAX_BYTES = 512 * 10**6
"""Largest meta/episodes.jsonl read (big datasets list ~10^5 episodes); info.json uses the
general input limit of `unidomain.files`."""
DEFAULT_CHUNKS_SIZE = 1000  # LeRobot's own default when info.json does not say

Count = Annotated[int, Field(strict=True, ge=0)]
Positive = Annotated[int, Field(strict=True, ge=1)]
Seconds = Annotated[float, Field(strict=True, ge=0, allow_inf_nan=False)]
Rate = Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)]

# Fields each path template may use, by codebase version family and template.
TEMPLATE_FIELDS = {
    ("v2", "data_path"): frozenset({"episode_chunk", "episode_index"}),
    ("v2", "video_path"): frozenset({"episode_chunk", "episode_index", "video_key"}),
    ("v3", "data_path"): frozenset({"chunk_index", "file_index"}),
    ("v3", "video_path"): frozenset({"chunk_index", "file_index", "video_key"}),
}


class Feature(BaseModel):
    """One entry of info.json `features`; only its dtype matters here."""

    model_config = ConfigDict(extra="allow")

    dtype: Annotated[str, Field(strict=True)] | None = None


class Info(BaseModel):
    """The fields of meta/info.json that keyframe extraction reads."""

    model_config = ConfigDict(extra="allow")

    codebase_version: Annotated[str, Field(strict=True)] = "v2.0"
    fps: Rate | None = None
    chunks_size: Positive = DEFAULT_CHUNKS_SIZE
    data_path: Annotated[str, Field(strict=True)] | None = None
    video_path: Annotated[str, Field(strict=True)] | None = None
    features: dict[str, Feature]

    @property
    def family(self) -> str:
        """'v3' for codebase v3.x, else 'v2' (v2.0, v2.1 and older layouts)."""
        return "v3" if self.codebase_version.startswith("v3") else "v2"


class Episode(BaseModel):
    """One episode row of meta/episodes.jsonl (v2.x) or meta/episodes/*.parquet (v3.0)."""

    model_config = ConfigDict(extra="allow", populate_by_name=True)

    episode_index: Count
    length: Count | None = None
    tasks: list[Annotated[str, Field(strict=True)]] | None = None
    data_chunk_index: Count = Field(0, alias="data/chunk_index")
    data_file_index: Count = Field(0, alias="data/file_index")


class VideoSpan(BaseModel):
    """Where one camera's video of a v3.0 episode lives: file and time range."""

    chunk_index: Count = 0
    file_index: Count = 0
    from_timestamp: Seconds | None = None
    to_timestamp: Seconds | None = None

    @field_validator("to_timestamp")
    @classmethod
    def _after_start(cls, value: float | None, info: Any) -> float | None:
        start = info.data.get("from_timestamp")
        if value is not None and start is not None and value <= start:
            raise ValueError(f"must be after from_timestamp ({start})")
        return value


def schema_problem(exc: ValidationError, prefix: str = "") -> str:
    """The errors of a validation as `field: problem (got value)`, joined by '; '."""
    parts = []
    for error in exc.errors()[:3]:
        field = ".".join(str(x) for x in error["loc"]) or "(top level)"
        value = error.get("input")
        got = "" if error["type"] == "missing" else f" (got {_short(value)})"
        parts.append(f"{prefix}{field}: {error['msg']}{got}")
    more = len(exc.errors()) - 3
    return "; ".join(parts) + (f"; and {more} more" if more > 0 else "")


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def read_info(root: Path) -> Info:
    """meta/info.json of the dataset at `root`, validated (SourceError naming file and field)."""
    path = root / "meta" / "info.json"
    data = read_json_limited(path)
    if not isinstance(data, dict):
        raise SourceError(f"{path}: expected a JSON object, got {type(data).__name__}")
    if "features" not in data:
        raise SourceError(f"{path}: missing 'features'")
    try:
        return Info.model_validate(data)
    except ValidationError as exc:
        raise SourceError(f"{path}: {schema_problem(exc)}") from None


def choose_camera(available: Sequence[str], wanted: str | None, where: Path) -> str:
    """The camera feature key: exact match, else the unique key containing `wanted`."""
    if not available:
        raise SourceError(f"{where}: dataset has no video or image features")
    if wanted is None:
        return available[0]
    if wanted in available:
        return wanted
    matches = [k for k in available if wanted in k]
    if len(matches) == 1:
        return matches[0]
    what = "matches several cameras" if matches else "is not a camera"
    raise SourceError(f"{where}: --camera {wanted!r} {what}; available: {', '.join(available)}")


def fill_template(root: Path, info: Info, name: str, **values: Any) -> Path:
    """Fill info.json's `name` template; the result must be a path inside the dataset folder."""
    where = f"{root / 'meta' / 'info.json'}: {name}"
    template = getattr(info, name)
    if not isinstance(template, str) or not template:
        raise SourceError(f"{where}: no usable path template (got {template!r})")
    allowed = TEMPLATE_FIELDS[(info.family, name)]
    try:
        fields = [f for _, f, _, _ in string.Formatter().parse(template) if f is not None]
    except ValueError as exc:
        raise SourceError(f"{where}: template {template!r} is malformed: {exc}") from None
    for field in fields:
        if field not in allowed:
            raise SourceError(
                f"{where}: template {template!r} uses {{{field}}}; allowed: "
                + ", ".join(f"{{{f}}}" for f in sorted(allowed))
            )
    try:
        relative = template.format(**values)
    except (KeyError, IndexError, ValueError) as exc:
        raise SourceError(f"{where}: template {template!r} cannot be filled: {exc}") from None
    normal = os.path.normpath(relative)
    if os.path.isabs(relative) or normal == ".." or normal.startswith(".." + os.sep):
        raise SourceError(
            f"{where}: template {template!r} gives {relative!r}, which leaves the dataset folder"
        )
    return root / normal


def lerobot_sources(
    root: Path, camera: str | None, decode_threads: int = 0
) -> list[Source | BadInput]:
    """One source per episode of a LeRobot dataset for the chosen camera; bad rows are BadInput."""
    info = read_info(root)
    cameras = [k for k, f in info.features.items() if f.dtype in ("video", "image")]
    key = choose_camera(cameras, camera, root)
    # A template problem concerns every episode: one error for the dataset, found up front
    # (indices are non-negative integers, so zeros show whether a template leaves the folder).
    needed = "data_path" if info.features[key].dtype == "image" else "video_path"
    zeros = dict.fromkeys(TEMPLATE_FIELDS[(info.family, needed)], 0)
    fill_template(root, info, needed, **(zeros | {"video_key": key}))
    name = root.resolve().name
    out: list[Source | BadInput] = []
    for number, (where, row) in enumerate(_episode_rows(root, info), start=1):
        try:
            out.append(_episode_source(root, info, key, name, where, row, decode_threads))
        except SourceError as exc:
            index = row.get("episode_index") if isinstance(row, dict) else None
            label = f"episode_{index:06d}" if _is_count(index) else f"episode_row_{number}"
            out.append(BadInput(f"{name}/{label}", root, str(exc)))
    return out


def _is_count(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def _episode_source(
    root: Path,
    info: Info,
    key: str,
    name: str,
    where: str,
    row: Any,
    decode_threads: int,
) -> Source:
    if not isinstance(row, dict):
        raise SourceError(f"{where}: an episode is an object, got {type(row).__name__}")
    try:
        episode = Episode.model_validate(row)
    except ValidationError as exc:
        raise SourceError(f"{where}: {schema_problem(exc)}") from None
    index = episode.episode_index
    instruction = "; ".join(episode.tasks) if episode.tasks else None
    extra = {
        "camera": key,
        "episode": index,
        "dataset": str(root),
        "format": f"lerobot {info.codebase_version}",
    }
    sid = f"{name}/episode_{index:06d}"
    base: dict[str, Any] = {
        "fps": info.fps,
        "length_hint": episode.length,
        "instruction": instruction,
        "extra": extra,
    }
    chunk = index // info.chunks_size
    if info.features[key].dtype == "image":
        if info.family == "v3":
            places = {
                "chunk_index": episode.data_chunk_index,
                "file_index": episode.data_file_index,
            }
        else:
            places = {"episode_chunk": chunk, "episode_index": index}
        data_file = fill_template(root, info, "data_path", **places)
        return ParquetImageSource(
            sid,
            data_file,
            SourceKind.LEROBOT,
            **base,
            column=key,
            episode=index,
            data_file=data_file,
        )
    if info.family != "v3":
        video = fill_template(
            root, info, "video_path", episode_chunk=chunk, video_key=key, episode_index=index
        )
        return VideoSource(sid, video, SourceKind.LEROBOT, **base, decode_threads=decode_threads)
    span = _video_span(row, key, where)
    places = {"chunk_index": span.chunk_index, "file_index": span.file_index}
    video = fill_template(root, info, "video_path", video_key=key, **places)
    return VideoSource(
        sid,
        video,
        SourceKind.LEROBOT,
        **base,
        start_s=span.from_timestamp,
        end_s=span.to_timestamp,
        decode_threads=decode_threads,
    )


def _video_span(row: dict[str, Any], key: str, where: str) -> VideoSpan:
    prefix = f"videos/{key}/"
    fields = {k[len(prefix) :]: v for k, v in row.items() if k.startswith(prefix)}
    try:
        return VideoSpan.model_validate(fields)
    except ValidationError as exc:
        raise SourceError(f"{where}: {schema_problem(exc, prefix)}") from None


def _episode_rows(root: Path, info: Info) -> list[tuple[str, Any]]:
    """Episode rows with where each comes from (`file:line` or `file: row n`), in file order."""
    meta = root / "meta"
    if info.family == "v3":
        return _parquet_episode_rows(meta / "episodes")
    episodes_file = meta / "episodes.jsonl"
    if episodes_file.is_file():
        rows = read_jsonl_limited(episodes_file, LEROBOT_EPISODES_MAX_BYTES)
        return sorted(((f"{episodes_file}:{line}", row) for line, row in rows), key=_row_order)
    return _episodes_from_data_files(root)


def parquet() -> Any:
    """`pyarrow.parquet`, or a clear error: LeRobot datasets need the `lerobot` extra."""
    try:
        import pyarrow.parquet as pq
    except ImportError:
        raise SourceError(
            "reading a LeRobot dataset needs pyarrow: pip install 'unidomain[lerobot]'"
        ) from None
    return pq


def _parquet_episode_rows(folder: Path) -> list[tuple[str, Any]]:
    pq = parquet()

    found = [p for p in folder.rglob("*.parquet") if p.is_file()]  # never a FIFO that blocks
    files = sorted(found, key=lambda p: natural_key(str(p)))
    if not files:
        raise SourceError(f"{folder}: no episode metadata parquet files")
    rows: list[tuple[str, Any]] = []
    for file in files:
        try:
            table = pq.read_table(file).to_pylist()
        except Exception as exc:  # pyarrow raises several types for broken files
            raise SourceError(f"{file}: cannot read episode metadata: {exc}") from exc
        rows.extend((f"{file}: row {n}", row) for n, row in enumerate(table, start=1))
    return sorted(rows, key=_row_order)


def _row_order(item: tuple[str, Any]) -> tuple[int, int]:
    """Sort by episode index; rows without a usable one keep their order, at the end."""
    index = item[1].get("episode_index") if isinstance(item[1], dict) else None
    return (0, index) if isinstance(index, int) and _is_count(index) else (1, 0)


def _episodes_from_data_files(root: Path) -> list[tuple[str, Any]]:
    """No episode list: one episode per data/**/episode_N.parquet, its length from the footer."""
    pq = parquet()

    rows: list[tuple[str, Any]] = []
    files = sorted((root / "data").rglob("episode_*.parquet"), key=lambda p: natural_key(p.name))
    for file in files:
        match = re.search(r"episode_(\d+)", file.name)
        if match:
            try:
                length = pq.ParquetFile(file).metadata.num_rows
            except Exception as exc:
                raise SourceError(f"{file}: cannot read parquet footer: {exc}") from exc
            rows.append((str(file), {"episode_index": int(match.group(1)), "length": length}))
    if not rows:
        raise SourceError(f"{root}: LeRobot dataset without meta/episodes.jsonl or episode files")
    return rows
