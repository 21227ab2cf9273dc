"""Batch extraction: many inputs, a progress bar, worker processes, resume via status.jsonl."""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import os
import queue as queue_module
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from unidomain.errors import InputError
from unidomain.keyframes.extract import (
    ENERGY_FILE,
    ItemStatus,
    KeyframeConfig,
    KeyframeResult,
    extract,
    output_dir,
)
from unidomain.keyframes.sources import BadInput, Source, SourceKind

STATUS_FILE = "status.jsonl"

_progress_queue: Any = None  # set in each worker process by _init_worker


def job_key(source: Source, config: KeyframeConfig) -> str:
    """Identity of a unit of work: the input's signature and the options that shape outputs."""
    options = config.fingerprint(uses_camera=source.kind is SourceKind.LEROBOT)
    text = f"{source.id}\n{source.signature()}\n{options}"
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def load_status(path: Path) -> dict[str, dict[str, Any]]:
    """Latest status record per id; a torn last line (crash mid-write) is ignored."""
    records: dict[str, dict[str, Any]] = {}
    if not path.is_file():
        return records
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(record, dict) and isinstance(record.get("id"), str):
            records[record["id"]] = record
    return records


def _append_status(path: Path, record: dict[str, Any]) -> None:
    with path.open("a", encoding="utf-8") as fh:
        fh.write(json.dumps(record, sort_keys=True) + "\n")
        fh.flush()
        os.fsync(fh.fileno())


def _failed(source: Source | BadInput, message: str) -> KeyframeResult:
    return KeyframeResult(source.id, str(source.path), ItemStatus.FAILED, error=message)


def run_one(
    source: Source,
    out_root: Path,
    config: KeyframeConfig,
    progress: Callable[[int], None] | None = None,
) -> KeyframeResult:
    """Extract one input; any failure becomes a FAILED result naming the file."""
    try:
        return extract(source, out_root, config, progress)
    except InputError as exc:
        return _failed(source, str(exc))
    except Exception as exc:  # an unexpected failure on one input must not stop the batch
        return _failed(source, f"{source.path}: unexpected {type(exc).__name__}: {exc}")


def _init_worker(progress_queue: Any) -> None:
    global _progress_queue
    _progress_queue = progress_queue


def _work(source: Source, out_root: Path, config: KeyframeConfig) -> KeyframeResult:
    q = _progress_queue
    return run_one(source, out_root, config, q.put if q is not None else None)


def _skipped(source: Source, record: dict[str, Any]) -> KeyframeResult:
    return KeyframeResult(
        source.id,
        str(source.path),
        ItemStatus.SKIPPED,
        frames=record.get("frames"),
        window=record.get("window"),
        keyframes=list(record.get("keyframes") or []),
        energy=record.get("energy"),
        output=record.get("output"),
    )


def run_batch(
    items: Sequence[Source | BadInput],
    out_root: Path,
    config: KeyframeConfig,
    workers: int = 1,
    force: bool = False,
    show_progress: bool = True,
    console: Console | None = None,
    on_result: Callable[[KeyframeResult], None] | None = None,
) -> list[KeyframeResult]:
    """Process `items` into `out_root`, skipping inputs finished by an earlier run."""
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
            _append_status(status_path, line)
        if on_result is not None:
            on_result(result)

    for item in items:
        if isinstance(item, BadInput):
            record(_failed(item, item.error))
            continue
        keys[item.id] = key = job_key(item, config)
        previous = status.get(item.id)
        finished = (
            previous is not None
            and previous.get("status") == ItemStatus.DONE.value
            and previous.get("key") == key
            and (output_dir(out_root, item.id) / ENERGY_FILE).is_file()
        )
        if finished and not force and previous is not None:
            record(_skipped(item, previous))
        else:
            todo.append(item)

    progress = Progress(
        TextColumn("[bold]keyframes[/bold] {task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[frames]:,} frames"),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=console or Console(stderr=True),
        disable=not show_progress,
        transient=False,
    )
    with progress:
        task = progress.add_task("", total=len(items), completed=len(items) - len(todo), frames=0)
        frames = [0]

        def advance_frames(count: int) -> None:
            frames[0] += count
            progress.update(task, frames=frames[0])

        if workers == 1 or len(todo) <= 1:
            for source in todo:
                progress.update(task, description=source.id)
                record(run_one(source, out_root, config, advance_frames))
                progress.advance(task)
        else:
            _run_pool(
                todo,
                out_root,
                config,
                workers,
                record,
                advance_frames,
                lambda: progress.advance(task),
            )
        progress.update(task, description="")
    return [results[item.id] for item in items]


def _run_pool(
    todo: Sequence[Source],
    out_root: Path,
    config: KeyframeConfig,
    workers: int,
    record: Callable[[KeyframeResult], None],
    advance_frames: Callable[[int], None],
    advance_item: Callable[[], None],
) -> None:
    # spawn, not fork: the rich progress bar runs a thread, and forking a threaded process is
    # unsafe.
    ctx = multiprocessing.get_context("spawn")
    progress_queue = ctx.Queue()

    def drain() -> None:
        while True:
            try:
                advance_frames(progress_queue.get_nowait())
            except queue_module.Empty:
                return

    pool = ProcessPoolExecutor(
        max_workers=min(workers, len(todo)),
        mp_context=ctx,
        initializer=_init_worker,
        initargs=(progress_queue,),
    )
    try:
        futures: dict[Future[KeyframeResult], Source] = {
            pool.submit(_work, source, out_root, config): source for source in todo
        }
        pending = set(futures)
        while pending:
            done, pending = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
            drain()
            for future in sorted(done, key=lambda f: futures[f].id):
                source = futures[future]
                try:
                    result = future.result()
                except BrokenProcessPool:
                    result = _failed(
                        source, f"{source.path}: worker process died (the input may be corrupt)"
                    )
                record(result)
                advance_item()
    except BaseException:
        # Ctrl-C or a failure here: do not start the queued inputs; resume picks them up.
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    drain()
