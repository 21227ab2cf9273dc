"""Batch manifests (DESIGN.md §3): JSON or JSONL of `{id, instruction, path}`, paths relative.

Every batch command (keyframes, pretrain, plan-batch) reads its manifest here, so the accepted
shapes and the error messages are the same everywhere: a JSON list, a JSON object with an
`"items"` list, or one JSON object per line (`.jsonl`, or any file whose text does not start
with `[` or `{`).
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from unidomain.errors import InputError
from unidomain.files import (
    MAX_INPUT_ENV,
    check_json_depth,
    max_input_bytes,
    read_bytes_limited,
    read_text_limited,
)
from unidomain.inputs import check_text


@dataclass(frozen=True)
class ManifestItem:
    """One item: `path` resolved against the manifest's folder; `fields` holds every other key."""

    id: str
    instruction: str
    path: Path
    fields: dict[str, Any] = field(default_factory=dict)
    original_id: str | None = None  # the id as the manifest wrote it, when it was not a name


def manifest_rows(path: str | Path) -> list[tuple[str, Any]]:
    """`(where, row)` for every item of a manifest (see `iter_manifest_rows`)."""
    return list(iter_manifest_rows(path))


def iter_manifest_rows(path: str | Path) -> Iterator[tuple[str, Any]]:
    """`(where, row)` for every item of a manifest; `where` names the file and line or item.

    JSONL is read one line at a time, so a manifest of any length streams (the input limit
    applies to each line); a JSON document is read whole, under the input limit. Raises
    InputError for a manifest that cannot be read (missing, too large, not JSON); single rows
    are returned as they are, for the caller to check.
    """
    manifest = Path(path)
    head = _first_char(manifest)
    if manifest.suffix.lower() != ".jsonl" and head in ("[", "{"):
        text = read_text_limited(manifest)
        check_json_depth(text, manifest)
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            if head == "[" or exc.msg != "Extra data":
                raise InputError(f"{manifest}:{exc.lineno}: invalid JSON: {exc.msg}") from None
            data = None  # several objects: one per line (JSONL), read below
        if isinstance(data, list):
            yield from ((f"{manifest}: item {i}", row) for i, row in enumerate(data, start=1))
            return
        if isinstance(data, dict) and "items" in data:
            if not isinstance(data["items"], list):
                raise InputError(f'{manifest}: "items" must be a list')
            yield from ((f"{manifest}: item {i}", r) for i, r in enumerate(data["items"], start=1))
            return
        if data is not None:
            yield f"{manifest}:1", data  # one object: a one-item manifest
            return
    for number, line in _lines(manifest):
        if not line.strip():
            continue
        check_json_depth(line, f"{manifest}:{number}")
        try:
            row = json.loads(line)
        except json.JSONDecodeError as exc:
            raise InputError(f"{manifest}:{number}: invalid JSON: {exc.msg}") from None
        yield f"{manifest}:{number}", row


def _first_char(manifest: Path) -> str:
    """The first character of the file that is not white space ('' for an empty file)."""
    for _number, line in _lines(manifest):
        if line.strip():
            return line.lstrip()[0]
    return ""


def _lines(manifest: Path) -> Iterator[tuple[int, str]]:
    """(number, text) of each line, decoded one at a time (BOM dropped, non-UTF-8 named)."""
    if not manifest.is_file():
        read_bytes_limited(manifest, limit=0)  # its error: missing, a folder, a pipe, ...
    cap = max_input_bytes()
    try:
        fh = manifest.open("rb")
    except OSError as exc:
        raise InputError(f"{manifest}: cannot read ({exc.strerror})") from None
    with fh:
        for number, raw in enumerate(iter(lambda: fh.readline(cap + 1), b""), start=1):
            if len(raw) > cap:
                raise InputError(
                    f"{manifest}:{number}: line longer than the input limit of "
                    f"{cap / 10**6:g} MB (set {MAX_INPUT_ENV} to read bigger lines)"
                )
            try:
                text = raw.decode("utf-8").rstrip("\r\n")
            except UnicodeDecodeError as exc:
                raise InputError(
                    f"{manifest}: line {number}: not UTF-8 text (byte 0x{raw[exc.start]:02x}); "
                    "save the file as UTF-8"
                ) from None
            yield number, text.removeprefix("\ufeff") if number == 1 else text


MAX_ID_LENGTH = 80
"""Longest item id kept as it is (a folder name, a provenance id, a prompt id prefix)."""
_NAME = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9._-]*")


def safe_id(raw: str) -> str:
    """An item id as a folder name (and provenance id).

    A name (letters, digits, `_`, `-`, `.`, not starting with `.`, at most MAX_ID_LENGTH
    long) is kept. Anything else keeps its safe characters (others become `_`, cut to fit)
    and gets `-` and 8 hex digits of the original's hash, so that distinct ids never meet
    (`démo` and `dèmo` become `d_mo-…` with two different hashes).
    """
    if len(raw) <= MAX_ID_LENGTH and _NAME.fullmatch(raw):
        return raw
    digest = hashlib.sha256(raw.encode("utf-8", "surrogatepass")).hexdigest()[:8]
    base = re.sub(r"[^A-Za-z0-9._-]+", "_", raw).strip("._")[: MAX_ID_LENGTH - 9].rstrip("._")
    return f"{base}-{digest}" if base else f"item-{digest}"


def iter_manifest(
    path: str | Path, *, require_id: bool = False, require_instruction: bool = True
) -> Iterator[ManifestItem]:
    """The items of a manifest, checked as they are read: each an object with a path (and an
    instruction), ids unique (only the ids are kept). Without an id, an item is named after its
    path (`safe_id` of the stem); an id that is not a name is sanitised (`safe_id`) and kept as
    `original_id`. An empty manifest is an InputError."""
    manifest = Path(path)
    seen: set[str] = set()
    for where, row in iter_manifest_rows(manifest):
        if not isinstance(row, dict):
            raise InputError(f"{where}: expected an object with id, instruction and path")
        needed = ["path"] + (["instruction"] if require_instruction else [])
        needed += ["id"] if require_id else []
        missing = [k for k in needed if not isinstance(row.get(k), str) or not row[k].strip()]
        if missing:
            raise InputError(f"{where}: missing or empty {', '.join(missing)}")
        item_path = (manifest.parent / row["path"]).resolve()
        raw_id = str(row.get("id") or item_path.stem)
        item_id = safe_id(raw_id)
        if item_id in seen:
            raise InputError(f"{where}: id '{item_id}' appears twice in the manifest")
        seen.add(item_id)
        extra = {k: v for k, v in row.items() if k not in ("id", "instruction", "path")}
        instruction = row.get("instruction")
        if instruction is not None and not isinstance(instruction, str):
            raise InputError(f"{where}: instruction must be a string")
        text = check_text(instruction or "", f"{where}: instruction", allow_empty=True)
        original = raw_id if item_id != raw_id and row.get("id") else None
        yield ManifestItem(item_id, text, item_path, extra, original)
    if not seen:
        raise InputError(f"{manifest}: the manifest has no items")


def read_manifest(
    path: str | Path, *, require_id: bool = False, require_instruction: bool = True
) -> list[ManifestItem]:
    """Every item of a manifest, checked (see `iter_manifest`)."""
    return list(iter_manifest(path, require_id=require_id, require_instruction=require_instruction))
