"""Batch extraction: many inputs, worker processes, resume by status.jsonl, progress callback."""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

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
from unidomain.keyframes.sources import BadInput, Source, SourceKind, discover
from unidomain.status import append_status, load_status

STATUS_FILE = "status.jsonl"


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


def extract_batch(
    inputs: Sequence[Path],
    out_root: Path,
    config: KeyframeConfig,
    workers: int = 1,
    force: bool = False,
    progress: ProgressCallback | None = None,
    on_result: Callable[[KeyframeResult], None] | None = None,
    executor: ExecutorOptions | None = None,
) -> list[KeyframeResult]:
    """Keyframes of every input (videos, folders, datasets, manifests) into `out_root`.

    The output folder is checked before any work; each input that cannot be used becomes one
    FAILED result and the others go on. What the `unidomain keyframes` command runs.
    """
    if workers < 1:
        raise InputError(f"--workers must be >= 1, got {workers}")
    prepare_output(out_root)
    items = discover(inputs, camera=config.camera, decode_threads=config.decode_threads)
    return run_batch(items, out_root, config, workers, force, progress, on_result, executor)


def run_batch(
    items: Sequence[Source | BadInput],
    out_root: Path,
    config: KeyframeConfig,
    workers: int = 1,
    force: bool = False,
    progress: ProgressCallback | None = None,
    on_result: Callable[[KeyframeResult], None] | None = None,
    executor: ExecutorOptions | None = None,
) -> list[KeyframeResult]:
    """Process `items` into `out_root`, skipping inputs finished by an earlier run.

    `progress(label, done, total)` is called once per input as it finishes (label: its id and
    status); `on_result` gets each result as it comes. Inputs run through the executor
    `executor` names (default: the local one with `workers` processes).
    """
    if workers < 1:
        raise InputError(f"--workers must be >= 1, got {workers}")
    out_root.mkdir(parents=True, exist_ok=True)
    status_path = out_root / STATUS_FILE
    status = load_status(status_path)
    results: dict[str, KeyframeResult] = {}
    keys: dict[str, str] = {}
    todo: list[Source] = []

    def record(result: KeyframeResult, written: bool = False) -> None:
        results[result.id] = result
        if result.status is not ItemStatus.SKIPPED and not written:
            try:
                append_status(status_path, _status_line(result, keys.get(result.id)))
            except OSError as exc:
                raise InputError(
                    f"{status_path}: cannot record the result of {result.id}: {exc.strerror or exc}"
                ) from exc
        if on_result is not None:
            on_result(result)
        if progress is not None:
            progress(f"{result.id} {result.status.value}", len(results), len(items))

    for item in items:
        if isinstance(item, BadInput):
            record(_failed(item, item.error))
            continue
        keys[item.id] = key = job_key(item, config)
        previous = status.get(item.id)
        if previous is not None and not force and _finished(previous, key, out_root, item.id):
            record(_skipped(item, previous))
        else:
            todo.append(item)

    options = executor_options(executor, min(workers, max(1, len(todo))))
    runner = make_executor(options)

    def jobs() -> Iterator[tuple[Source, str]]:
        for source in todo:
            yield source, keys[source.id]

    done = _reporter(record)

    try:
        runner.run(KeyframeWork(out_root, config), jobs(), done)
    finally:
        runner.close()
    return [results[item.id] for item in items]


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
