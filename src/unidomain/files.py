"""File helpers: atomic writes (temp file + rename) and size-limited reads of user inputs.

Reading user input: `read_text_limited(path)` / `read_bytes_limited(path)` read a regular file
of at most `max_input_bytes()` bytes (16 MB unless the environment variable
`UNIDOMAIN_MAX_INPUT_MB` says otherwise) and raise `InputError`, naming the file, for anything
else: a missing file, a directory, a FIFO or device that never ends (`/dev/zero`), a file past
the limit, or a read error. Text is UTF-8: a byte-order mark is dropped, and bytes that are not
UTF-8 are an InputError naming the file and line (`decode_text`). JSON input goes through
`read_json` / `loads_json`, which bound the nesting depth before parsing.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import re
import shutil
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from unidomain.errors import InputError

DEFAULT_MAX_INPUT_MB = 16
"""Largest input file read by default, in MB (10**6 bytes); see `max_input_bytes`."""
MAX_INPUT_ENV = "UNIDOMAIN_MAX_INPUT_MB"


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write `data` to `path` so that readers see the old or the new file, never a part."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        # mkstemp creates the file 0600; give it the mode a plain open() would.
        os.chmod(tmp, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_text(path: str | Path, text: str) -> None:
    """Atomically write UTF-8 text."""
    atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_json(path: str | Path, obj: Any) -> None:
    """Atomically write indented, key-sorted JSON with a trailing newline."""
    atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=True, ensure_ascii=False) + "\n")


def max_input_bytes() -> int:
    """The input size limit in bytes: `$UNIDOMAIN_MAX_INPUT_MB` (a positive number) or 16 MB."""
    raw = os.environ.get(MAX_INPUT_ENV, "").strip()
    if not raw:
        return DEFAULT_MAX_INPUT_MB * 10**6
    try:
        value = float(raw)
    except ValueError:
        value = -1.0
    if not 0 < value < float("inf"):
        raise InputError(f"{MAX_INPUT_ENV}={raw!r}: expected a positive number of megabytes")
    return max(1, int(value * 10**6))


def _kind_of(mode: int) -> str | None:
    """What a non-regular file is, in words (None for a regular file)."""
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a pipe (FIFO)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def read_bytes_limited(path: str | Path, limit: int | None = None) -> bytes:
    """The bytes of the regular file `path`, at most `limit` bytes (default `max_input_bytes()`).

    Raises InputError naming the file when it is missing, unreadable, not a regular file
    (directory, FIFO, device, socket) or larger than the limit. Never blocks on a FIFO and never
    reads more than `limit + 1` bytes, whatever the file claims its size is.
    """
    p = Path(path)
    cap = max_input_bytes() if limit is None else limit
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except FileNotFoundError:
        raise InputError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{p}: is a directory, expected a file") from None
    except OSError as exc:
        raise InputError(f"{p}: cannot read ({exc.strerror})") from None
    try:
        kind = _kind_of(os.fstat(fd).st_mode)
        if kind is not None:
            raise InputError(f"{p}: is {kind}, expected a regular file")
        chunks: list[bytes] = []
        size = 0
        while size <= cap:
            chunk = os.read(fd, min(1 << 20, cap + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise InputError(f"{p}: cannot read ({exc.strerror})") from None
    finally:
        os.close(fd)
    if size > cap:
        raise InputError(
            f"{p}: larger than the input limit of {_megabytes(cap)} "
            f"(set {MAX_INPUT_ENV} to read bigger files)"
        )
    return b"".join(chunks)


def _megabytes(n: int) -> str:
    return f"{n / 10**6:g} MB"


def decode_text(data: bytes, where: str | Path) -> str:
    """`data` as UTF-8 text without a leading byte-order mark; InputError naming `where` and
    the line of the first byte that is not UTF-8."""
    try:
        return data.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise InputError(
            f"{where}: line {line}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
            f"{exc.start}); save the file as UTF-8"
        ) from None


def read_text_limited(path: str | Path, limit: int | None = None) -> str:
    """`read_bytes_limited` decoded by `decode_text` (UTF-8, BOM dropped, bad bytes refused)."""
    return decode_text(read_bytes_limited(path, limit), path)


MAX_JSON_DEPTH = 64
"""Deepest nesting of arrays and objects accepted in JSON input (no input of ours needs 10)."""
_JSON_STRING = re.compile(r'"(?:[^"\\]|\\.)*"')
_JSON_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')
_DEPTH_STEP = {"[": 1, "{": 1, "]": -1, "}": -1}


def check_json_depth(text: str, where: str | Path, max_depth: int = MAX_JSON_DEPTH) -> None:
    """Raise InputError (file and line) when `text` nests arrays/objects deeper than allowed.

    Runs before `json.loads`, so hostile input never reaches the parser's recursion.
    """
    brackets = re.sub(r"[^\[\]{}]", "", _JSON_STRING.sub("", text))
    if not brackets or max(itertools.accumulate(_DEPTH_STEP[c] for c in brackets)) <= max_depth:
        return
    depth = 0
    for match in _JSON_TOKEN.finditer(text):
        depth += _DEPTH_STEP.get(match.group(), 0)
        if depth > max_depth:
            at = f" line {text.count(chr(10), 0, match.start()) + 1}:" if "\n" in text else ""
            raise InputError(f"{where}:{at} JSON nested deeper than {max_depth} levels")


def loads_json(text: str, where: str | Path, max_depth: int = MAX_JSON_DEPTH) -> Any:
    """Parse JSON text from `where` (depth bounded first); InputError with file and line."""
    check_json_depth(text, where, max_depth)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{where}: line {exc.lineno}: invalid JSON: {exc.msg}") from None
    except RecursionError:  # pragma: no cover - the depth check runs first
        raise InputError(f"{where}: JSON nested too deeply") from None


def read_json(path: str | Path, limit: int | None = None) -> Any:
    """The JSON value of the file `path`: size-limited, UTF-8 (BOM dropped), depth bounded."""
    return loads_json(read_text_limited(path, limit), path)


def probe_writable_folder(folder: str | Path, target: str | Path, what: str = "it") -> None:
    """Create and remove a file in `folder`, so that a read-only mount or a missing permission
    shows now, before any work, as an InputError naming `target`."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"{target}: cannot write {what}, {folder} is not a directory")
    try:
        fd, probe = tempfile.mkstemp(prefix=".unidomain-probe-", dir=folder)
    except OSError as exc:
        raise InputError(f"{target}: cannot write {what} ({exc.strerror or exc})") from None
    os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(probe)


def nearest_existing(path: str | Path) -> Path:
    """`path` itself when it exists, else its closest existing ancestor."""
    current = Path(path).absolute()
    while not current.exists() and current != current.parent:
        current = current.parent
    return current


def check_writable_file(path: str | Path) -> None:
    """Raise InputError (naming the file) unless `path` can be written as a file now.

    Call it before long work, so a bad output path fails first. Refused: a directory, an
    existing file without write permission (its mode has no write bit, even for root), a
    path below something that is not a directory, a folder where no file can be created
    (read-only mount, permissions). Missing parent folders are fine (writes create them).
    """
    p = Path(path)
    if p.is_dir():
        raise InputError(f"{p}: is a directory, expected a file to write")
    if p.exists():
        mode = p.stat().st_mode
        if not mode & 0o222 or not os.access(p, os.W_OK):
            raise InputError(f"{p}: is read-only, cannot write it")
    probe_writable_folder(nearest_existing(p.parent), p)


def check_writable_folder(path: str | Path, what: str = "into it") -> None:
    """Raise InputError unless `path` is, or can be created as, a folder we can write into."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise InputError(f"{p}: exists and is not a folder")
    probe_writable_folder(nearest_existing(p), p, what)


@contextlib.contextmanager
def atomic_folder(path: str | Path, replaceable: frozenset[str] | None = None) -> Iterator[Path]:
    """Build a folder in a temporary sibling and rename it to `path` when the block ends.

    Readers see the old folder or the whole new one, never a part (a signal or a crash
    inside the block leaves `path` as it was). An existing `path` is replaced only when it
    holds nothing but the names in `replaceable` (what this kind of folder holds): anything
    else in it is the user's, and an InputError says so before any work.
    """
    target = Path(path)
    if target.exists():
        if not target.is_dir():
            raise InputError(f"{target}: exists and is not a folder")
        foreign = sorted(
            p.name
            for p in target.iterdir()
            if not p.name.startswith(".") and (replaceable is None or p.name not in replaceable)
        )
        if foreign:
            raise InputError(
                f"{target}: holds files this command does not write ({', '.join(foreign[:3])}"
                f"{', ...' if len(foreign) > 3 else ''}); choose a new or empty output folder"
            )
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    try:
        yield tmp
        os.chmod(tmp, 0o777 & ~_umask())
        if target.exists():
            old = Path(
                tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".old", dir=target.parent)
            )
            os.replace(target, old / "previous")
            os.replace(tmp, target)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
