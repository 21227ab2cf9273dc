"""Batch extraction: many inputs, worker processes, resume by status.jsonl, progress callback."""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Callable, Iterable, Iterator, Sequence, Sized
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar, overload

from unidomain.console import ProgressCallback
from unidomain.errors import InputError
from unidomain.executors import Done, ExecutorOptions, WorkerContext, WorkerLost, make_executor
from unidomain.executors.options import executor_options
from unidomain.keyframes.extract import (
    ENERGY_FILE,
    ItemStatus,
    KeyframeConfig,
    KeyframeResult,
    extract,
    output_dir,
)
from unidomain.keyframes.sources import BadInput, Source, SourceKind, iter_sources
from unidomain.status import append_status, load_status

STATUS_FILE = "status.jsonl"
K = TypeVar("K")


def job_key(source: Source, config: KeyframeConfig) -> str:
    """Identity of a unit of work: the input's signature and the options that shape outputs."""
    options = config.fingerprint(uses_camera=source.kind is SourceKind.LEROBOT)
    text = f"{source.id}\n{source.signature()}\n{options}"
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _failed(source: Source | BadInput, message: str) -> KeyframeResult:
    return KeyframeResult(source.id, str(source.path), ItemStatus.FAILED, error=message)


def run_one(source: Source, out_root: Path, config: KeyframeConfig) -> KeyframeResult:
    """Extract one input; any failure becomes a FAILED result naming the file."""
    try:
        return extract(source, out_root, config)
    except InputError as exc:
        return _failed(source, str(exc))
    except Exception as exc:  # an unexpected failure on one input must not stop the batch
        return _failed(source, f"{source.path}: unexpected {type(exc).__name__}: {exc}")


def _status_line(result: KeyframeResult, key: str | None) -> dict[str, Any]:
    line = result.to_json()
    line["key"] = key
    line["seconds"] = round(result.seconds, 3)
    return line


@dataclass(frozen=True)
class KeyframeWork:
    """Extract one input in a worker and append its status line as soon as it is written."""

    out_root: Path
    config: KeyframeConfig
    io_bound = False

    def __call__(self, job: tuple[Source, str], context: WorkerContext) -> KeyframeResult:  # noqa: ARG002
        source, key = job
        result = run_one(source, self.out_root, self.config)
        status_path = self.out_root / STATUS_FILE
        try:
            append_status(status_path, _status_line(result, key))
        except OSError as exc:
            raise InputError(
                f"{status_path}: cannot record the result of {result.id}: {exc.strerror or exc}"
            ) from exc
        return result


def _skipped(source: Source, record: dict[str, Any]) -> KeyframeResult:
    return KeyframeResult(
        source.id,
        str(source.path),
        ItemStatus.SKIPPED,
        frames=record.get("frames"),
        window=record.get("window"),
        keyframes=list(record.get("keyframes") or []),
        warnings=list(record.get("warnings") or []),
        energy=record.get("energy"),
        output=record.get("output"),
    )


def prepare_output(out_root: Path) -> None:
    """Make sure `out_root` is a folder we can write into, before any work (InputError if not)."""
    if out_root.exists() and not out_root.is_dir():
        raise InputError(f"{out_root}: output exists and is not a folder")
    for parent in out_root.parents:
        if parent.exists():
            if not parent.is_dir():
                raise InputError(f"{out_root}: cannot create the output folder: {parent} is a file")
            break
    try:
        out_root.mkdir(parents=True, exist_ok=True)
        # Write a real file: permissions, read-only mounts and full disks all show up here.
        fd, probe = tempfile.mkstemp(prefix=".write-test.", dir=out_root)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise InputError(f"{out_root}: output folder is not writable: {reason}") from exc


@overload
def extract_batch(
    inputs: Sequence[Path],
    out_root: Path,
    config: KeyframeConfig,
    workers: int = 1,
    force: bool = False,
    progress: ProgressCallback | None = None,
    on_result: Callable[[KeyframeResult], None] | None = None,
    executor: ExecutorOptions | None = None,
) -> list[KeyframeResult]: ...


@overload
def extract_batch(
    inputs: Sequence[Path],
    out_root: Path,
    config: KeyframeConfig,
    workers: int = 1,
    force: bool = False,
    progress: ProgressCallback | None = None,
    on_result: Callable[[KeyframeResult], None] | None = None,
    executor: ExecutorOptions | None = None,
    *,
    keep: Callable[[KeyframeResult], K],
) -> list[K]: ...


def extract_batch(
    inputs: Sequence[Path],
    out_root: Path,
    config: KeyframeConfig,
    workers: int = 1,
    force: bool = False,
    progress: ProgressCallback | None = None,
    on_result: Callable[[KeyframeResult], None] | None = None,
    executor: ExecutorOptions | None = None,
    *,
    keep: Callable[[KeyframeResult], Any] | None = None,
) -> list[Any]:
    """Keyframes of every input (videos, folders, datasets, manifests) into `out_root`.

    The output folder is checked before any work; each input that cannot be used becomes one
    FAILED result and the others go on. Inputs are discovered as the workers take them (one
    pass counts them first, for the progress total), so a manifest of any length streams;
    `keep` says what is kept of each result (default: all of it). What the `unidomain
    keyframes` command runs.
    """
    if workers < 1:
        raise InputError(f"--workers must be >= 1, got {workers}")
    prepare_output(out_root)

    def sources() -> Iterator[Source | BadInput]:
        return iter_sources(inputs, camera=config.camera, decode_threads=config.decode_threads)

    total = sum(1 for _ in sources())
    return run_batch(
        sources(),
        out_root,
        config,
        workers,
        force,
        progress,
        on_result,
        executor,
        keep=keep,
        total=total,
    )


def run_batch(
    items: Iterable[Source | BadInput],
    out_root: Path,
    config: KeyframeConfig,
    workers: int = 1,
    force: bool = False,
    progress: ProgressCallback | None = None,
    on_result: Callable[[KeyframeResult], None] | None = None,
    executor: ExecutorOptions | None = None,
    *,
    keep: Callable[[KeyframeResult], Any] | None = None,
    total: int | None = None,
) -> list[Any]:
    """Process `items` into `out_root`, skipping inputs finished by an earlier run.

    `items` are taken as the executor has room for them (a generator streams; the driver keeps
    the status ledger, the ids and what `keep` keeps of each result, by default all of it).
    `progress(label, done, total)` is called once per input as it finishes (`total`: given,
    or the length of `items`, else 0 for unknown); `on_result` gets each result as it comes.
    The kept results come back in input order. Inputs run through the executor `executor`
    names (default: the local one with `workers` processes).
    """
    if workers < 1:
        raise InputError(f"--workers must be >= 1, got {workers}")
    out_root.mkdir(parents=True, exist_ok=True)
    if total is None:
        total = len(items) if isinstance(items, Sized) else 0
    record = _Recorder(out_root / STATUS_FILE, keep or _whole, on_result, progress, total)
    status = load_status(record.status_path)

    def jobs() -> Iterator[tuple[Source, str]]:
        for item in items:
            record.seen(item.id)
            if isinstance(item, BadInput):
                record(_failed(item, item.error))
                continue
            key = job_key(item, config)
            previous = status.get(item.id)
            if previous is not None and not force and _finished(previous, key, out_root, item.id):
                record(_skipped(item, previous))
            else:
                yield item, key

    runner = make_executor(executor_options(executor, min(workers, total or workers)))
    try:
        runner.run(KeyframeWork(out_root, config), jobs(), _reporter(record))
    finally:
        runner.close()
    return record.in_order()


class _Recorder:
    """The driver's record of finished inputs: the status ledger, callbacks, kept results."""

    def __init__(
        self,
        status_path: Path,
        keep: Callable[[KeyframeResult], Any],
        on_result: Callable[[KeyframeResult], None] | None,
        progress: ProgressCallback | None,
        total: int,
    ) -> None:
        self.status_path = status_path
        self.keep, self.on_result = keep, on_result
        self.progress, self.total = progress, total
        self.kept: dict[str, Any] = {}
        self.order: list[str] = []
        self.finished = 0

    def seen(self, item_id: str) -> None:
        """An input read (its place in the results)."""
        self.order.append(item_id)

    def __call__(self, result: KeyframeResult, written: bool = False) -> None:
        self.finished += 1
        self.kept[result.id] = self.keep(result)
        if result.status is not ItemStatus.SKIPPED and not written:
            try:
                append_status(self.status_path, _status_line(result, None))
            except OSError as exc:
                raise InputError(
                    f"{self.status_path}: cannot record the result of {result.id}: "
                    f"{exc.strerror or exc}"
                ) from exc
        if self.on_result is not None:
            self.on_result(result)
        if self.progress is not None:
            self.progress(f"{result.id} {result.status.value}", self.finished, self.total)

    def in_order(self) -> list[Any]:
        """The kept results, in input order."""
        return [self.kept[i] for i in self.order]


def _whole(result: KeyframeResult) -> KeyframeResult:
    return result


def _reporter(
    record: Callable[..., None],
) -> Callable[[Done[tuple[Source, str], KeyframeResult]], None]:
    """The executor's callback: each finished input recorded (a lost worker: a failed input)."""

    def done(d: Done[tuple[Source, str], KeyframeResult]) -> None:
        source = d.item[0]
        if d.result is not None:
            record(d.result, written=True)
        elif isinstance(d.error, InputError):
            raise d.error
        elif isinstance(d.error, WorkerLost):
            record(
                _failed(source, f"{source.path}: worker process died (the input may be corrupt)")
            )
        else:
            error = d.error
            record(_failed(source, f"{source.path}: unexpected {type(error).__name__}: {error}"))

    return done


def _finished(previous: dict[str, Any], key: str, out_root: Path, source_id: str) -> bool:
    return (
        previous.get("status") == ItemStatus.DONE.value
        and previous.get("key") == key
        and (output_dir(out_root, source_id) / ENERGY_FILE).is_file()
    )
