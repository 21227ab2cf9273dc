"""The one check of a command's inputs and outputs, run before any work.

Every command that reads paths or writes outputs calls `check_paths(inputs, outputs)` first:

- each input exists and is of the expected kind (a file, a folder, or either);
- each output folder is not an existing file and does not lie under one, each output file is
  not a folder, and both can be written now (permissions, read-only mounts);
- no output overwrites an input: an output folder that is an input, contains one, or lies
  inside one is refused, and an output file that is an input is refused.

It also holds the checks of user text (`check_text`: instructions and scene descriptions, not
empty and bounded in size), of names (`check_name`), and the output-folder lock
(`output_lock`). Errors are `InputError`s naming the path or option (exit 2). A leaf module: it
imports no stage.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import socket
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from unidomain.errors import InputError
from unidomain.files import check_writable_file, check_writable_folder

Kind = Literal["file", "folder", "any"]


@dataclass(frozen=True)
class In:
    """An input path of a command: `label` names it in errors (an option or argument name)."""

    path: Path | str | None
    kind: Kind = "any"
    label: str = ""


@dataclass(frozen=True)
class Out:
    """An output path of a command: a folder written into, or a file written whole."""

    path: Path | str | None
    kind: Literal["file", "folder"] = "folder"
    label: str = "-o"
    apart: bool = True  # a folder of its own: refused when it contains an input (not --logs)


def _of(label: str) -> str:
    return f" ({label})" if label else ""


def _file_above(path: Path) -> Path | None:
    """The nearest ancestor of `path` that exists and is not a folder (None: there is none)."""
    for parent in path.absolute().parents:
        if parent.exists():
            return None if parent.is_dir() else parent
    return None


def _check_input(spec: In) -> Path:
    path = Path(spec.path)  # type: ignore[arg-type]
    name = str(path)
    of = _of(spec.label)
    if not path.exists():
        above = _file_above(path)
        if above is not None:
            raise InputError(f"{name}: no such file or folder ({above} is a file, not a folder)")
        what = {"file": "file", "folder": "folder", "any": "file or folder"}[spec.kind]
        raise InputError(f"{name}: no such {what}{of}")
    if spec.kind == "folder" and not path.is_dir():
        raise InputError(f"{name}: is a file, expected a folder{of}")
    if spec.kind == "file" and path.is_dir():
        raise InputError(f"{name}: is a directory, expected a file{of}")
    return path


def _check_output(spec: Out) -> Path:
    path = Path(spec.path)  # type: ignore[arg-type]
    name = str(path)
    of = _of(spec.label)
    above = _file_above(path)
    if above is not None:
        raise InputError(f"{name}: cannot be created, {above} is a file, not a folder{of}")
    if spec.kind == "folder":
        if path.exists() and not path.is_dir():
            raise InputError(f"{name}: exists and is not a folder, it is a file{of}")
        check_writable_folder(path)
    else:
        if path.is_dir():
            raise InputError(f"{name}: is a directory, expected a file to write{of}")
        check_writable_file(path)
    return path


def _inside(inner: Path, outer: Path) -> bool:
    return inner == outer or outer in inner.parents


def check_overlap(
    outputs: Iterable[Out], inputs: Iterable[Path | str], *, inputs_label: str = "input"
) -> None:
    """Refuse an output folder that is, contains or lies inside an input, or an output file
    that is an input (paths compared after resolving symbolic links)."""
    outs = [(spec, Path(spec.path)) for spec in outputs if spec.path is not None]
    targets = [(spec, out, out.resolve()) for spec, out in outs]
    for p in inputs:  # streamed: a manifest's paths are never held together
        given, real = Path(p), Path(p).resolve()
        for spec, out, target in targets:
            name = str(out)
            if spec.kind == "file":
                if target == real:
                    raise InputError(
                        f"{name}: is the {inputs_label} {given}; it would be overwritten"
                    )
                continue
            if target == real:
                raise InputError(
                    f"{name}: is the {inputs_label} {given}; choose an output folder apart "
                    "from the inputs"
                )
            if _inside(target, real):
                raise InputError(
                    f"{name}: lies inside the {inputs_label} {given}; choose an output "
                    "folder apart from the inputs"
                )
            if spec.apart and _inside(real, target):
                raise InputError(
                    f"{name}: contains the {inputs_label} {given}; choose an output folder "
                    "apart from the inputs"
                )


def check_paths(inputs: Iterable[In] = (), outputs: Iterable[Out] = ()) -> None:
    """The shared check of a command's paths, before any work (see the module docstring).

    `None` paths (options not given) are skipped. Inputs are checked first, then outputs,
    then that no output overwrites an input.
    """
    given_inputs = [s for s in inputs if s.path is not None]
    given_outputs = [s for s in outputs if s.path is not None]
    paths = [_check_input(s) for s in given_inputs]
    for spec in given_outputs:
        _check_output(spec)
    check_overlap(given_outputs, paths)
    outs = [(Path(s.path).resolve(), s) for s in given_outputs]  # type: ignore[arg-type]
    for i, (a, sa) in enumerate(outs):
        for b, sb in outs[i + 1 :]:
            if a == b:
                raise InputError(f"{sa.path}: {sa.label} and {sb.label} are the same path")


# ------------------------------------------------------------------------------ text inputs

MAX_TEXT_ENV = "UNIDOMAIN_MAX_TEXT_CHARS"
DEFAULT_MAX_TEXT_CHARS = 20_000
"""Longest instruction or scene description accepted (characters); every model request
carries it whole, so a megabyte would be sent (and paid for) in every call."""


def max_text_chars() -> int:
    """The text limit: `$UNIDOMAIN_MAX_TEXT_CHARS` (a positive integer) or 20000."""
    raw = os.environ.get(MAX_TEXT_ENV, "").strip()
    if not raw:
        return DEFAULT_MAX_TEXT_CHARS
    if not raw.isdigit() or int(raw) < 1:
        raise InputError(f"{MAX_TEXT_ENV}={raw!r}: expected a positive number of characters")
    return int(raw)


def check_text(text: str, what: str, *, allow_empty: bool = False) -> str:
    """`text` stripped; InputError naming `what` when it is empty (unless allowed) or longer
    than `max_text_chars()`."""
    stripped = text.strip()
    if not stripped and not allow_empty:
        raise InputError(f"{what}: is empty; say what the task is")
    limit = max_text_chars()
    if len(stripped) > limit:
        raise InputError(
            f"{what}: {len(stripped)} characters, more than the limit of {limit} "
            f"(set {MAX_TEXT_ENV} to allow longer text)"
        )
    return stripped


# ------------------------------------------------------------------------------------ names

NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,127}")
"""A name usable as a file name on every system: letters, digits, '.', '_', '-', <= 128."""


def is_name(value: object) -> bool:
    """Whether `value` is a string that `NAME_PATTERN` accepts whole (never '.' or '..')."""
    return isinstance(value, str) and NAME_PATTERN.fullmatch(value) is not None


def check_name(value: object, what: str) -> str:
    """`value` when it is a name (see `NAME_PATTERN`), else InputError naming `what`."""
    if not is_name(value):
        raise InputError(
            f"{what}: {value!r} is not a name (letters, digits, '.', '_' or '-', starting "
            "with a letter or digit, at most 128 characters)"
        )
    return str(value)


# ------------------------------------------------------------------------- output folder lock

LOCK_SUFFIX = ".lock"


def lock_path(folder: Path | str) -> Path:
    """Where the lock of an output folder lives: a hidden file beside it."""
    folder = Path(folder).absolute()
    return folder.parent / f".{folder.name}{LOCK_SUFFIX}"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # someone else's process
    except OSError:
        return False
    return True


def _holder(path: Path) -> dict[str, object] | None:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


@contextlib.contextmanager
def output_lock(folder: Path | str, command: str = "unidomain") -> Iterator[Path]:
    """Hold the lock of an output folder for the duration of the block.

    A second run writing the same folder is refused with an InputError saying which process
    (pid, host, start time) holds it. A lock left by a process that is gone (same host, pid
    not running) is taken over. The lock file is removed when the block ends.
    """
    path = lock_path(folder)
    path.parent.mkdir(parents=True, exist_ok=True)
    host = socket.gethostname()
    record = {"pid": os.getpid(), "host": host, "since": time.time(), "command": command}
    payload = json.dumps(record, sort_keys=True).encode()
    for _attempt in range(3):
        try:
            fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        except FileExistsError:
            holder = _holder(path)
            pid = holder.get("pid") if holder else None
            stale = (
                holder is not None
                and holder.get("host") == host
                and isinstance(pid, int)
                and not _alive(pid)
            )
            if holder is None and _age(path) < 5.0:
                time.sleep(0.2)  # being written right now
                continue
            if stale or holder is None:
                # Move the dead run's lock aside first, so of two runs taking it over one wins.
                aside = path.with_name(f"{path.name}.{os.getpid()}.stale")
                try:
                    os.replace(path, aside)
                except FileNotFoundError:
                    continue
                if _holder(aside) != holder:
                    # Another run took the lock over between our read and the move: give it
                    # back (a hard link fails if a third run holds the name by now).
                    with contextlib.suppress(OSError):
                        os.link(aside, path)
                aside.unlink(missing_ok=True)
                continue
            assert holder is not None
            since = holder.get("since")
            when = (
                time.strftime(" since %Y-%m-%d %H:%M:%S", time.localtime(since))
                if isinstance(since, int | float)
                else ""
            )
            raise InputError(
                f"{folder}: another run is writing this folder (pid {pid} on "
                f"{holder.get('host')}{when}, {holder.get('command')}); wait for it to end, "
                f"or remove {path} if that process is gone"
            ) from None
        else:
            with os.fdopen(fd, "wb") as fh:
                fh.write(payload)
            break
    else:
        raise InputError(f"{folder}: cannot take the lock {path} (another run keeps taking it)")
    try:
        yield path
    finally:
        if _holder(path) == record:
            with contextlib.suppress(FileNotFoundError):
                path.unlink()


def _age(path: Path) -> float:
    try:
        return time.time() - path.stat().st_mtime
    except OSError:
        return float("inf")
