"""Batch extraction: many inputs, worker processes, resume by status.jsonl, progress callback."""

from __future__ import annotations

import hashlib
import multiprocessing
import os
import tempfile
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from unidomain.console import ProgressCallback
from unidomain.errors import InputError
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
) -> list[KeyframeResult]:
    """Keyframes of every input (videos, folders, datasets, manifests) into `out_root`.

    The output folder is checked before any work; each input that cannot be used becomes one
    FAILED result and the others go on. What the `unidomain keyframes` command runs.
    """
    if workers < 1:
        raise InputError(f"--workers must be >= 1, got {workers}")
    prepare_output(out_root)
    items = discover(inputs, camera=config.camera, decode_threads=config.decode_threads)
    return run_batch(items, out_root, config, workers, force, progress, on_result)


def run_batch(
    items: Sequence[Source | BadInput],
    out_root: Path,
    config: KeyframeConfig,
    workers: int = 1,
    force: bool = False,
    progress: ProgressCallback | None = None,
    on_result: Callable[[KeyframeResult], None] | None = None,
) -> list[KeyframeResult]:
    """Process `items` into `out_root`, skipping inputs finished by an earlier run.

    `progress(label, done, total)` is called once per input as it finishes (label: its id and
    status); `on_result` gets each result as it comes.
    """
    if workers < 1:
        raise InputError(f"--workers must be >= 1, got {workers}")
    out_root.mkdir(parents=True, exist_ok=True)
    status_path = out_root / STATUS_FILE
    status = load_status(status_path)
    results: dict[str, KeyframeResult] = {}
    keys: dict[str, str] = {}
    todo: list[Source] = []

    def record(result: KeyframeResult) -> None:
        results[result.id] = result
        if result.status is not ItemStatus.SKIPPED:
            line = result.to_json()
            line["key"] = keys.get(result.id)
            line["seconds"] = round(result.seconds, 3)
            try:
                append_status(status_path, line)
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

    if workers == 1 or len(todo) <= 1:
        for source in todo:
            record(run_one(source, out_root, config))
    else:
        _run_pool(todo, out_root, config, workers, record)
    return [results[item.id] for item in items]


def _finished(previous: dict[str, Any], key: str, out_root: Path, source_id: str) -> bool:
    return (
        previous.get("status") == ItemStatus.DONE.value
        and previous.get("key") == key
        and (output_dir(out_root, source_id) / ENERGY_FILE).is_file()
    )


def _run_pool(
    todo: Sequence[Source],
    out_root: Path,
    config: KeyframeConfig,
    workers: int,
    record: Callable[[KeyframeResult], None],
) -> None:
    # spawn, not fork: the caller may run threads (a progress bar), and forking a threaded
    # process is unsafe.
    ctx = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=min(workers, len(todo)), mp_context=ctx)
    try:
        futures: dict[Future[KeyframeResult], Source] = {
            pool.submit(run_one, source, out_root, config): source for source in todo
        }
        pending = set(futures)
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in sorted(done, key=lambda f: futures[f].id):
                source = futures[future]
                try:
                    result = future.result()
                except BrokenProcessPool:
                    result = _failed(
                        source, f"{source.path}: worker process died (the input may be corrupt)"
                    )
                record(result)
    except BaseException:
        # Ctrl-C or a failure here: do not start the queued inputs; resume picks them up.
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
