"""Pretraining at batch scale: a manifest of demonstrations, workers, status.jsonl and resume.

Layout of the output folder DIR:

    DIR/domains/<id>/   passed demonstrations: the atomic domain folder (data/atomic format)
                        plus trace.jsonl and result.json; `unidomain fuse DIR/domains/*` reads it
    DIR/failed/<id>/    failed or errored demonstrations, the same files, kept for inspection
    DIR/keyframes/<id>/ keyframes extracted from videos, frame folders and LeRobot episodes
    DIR/status.jsonl    one line per finished item; a rerun skips those (no model request)
    DIR/summary.json    pass rate, mean rounds, failure modes, LLM calls and tokens
    DIR/config.json     the resolved pretraining settings

Each item is built in DIR/.work/<id>/ and renamed into place when it is complete, so a killed
run leaves no half-written item: it is redone on the next run (its answers come from the
LLM cache, so already answered calls are not sent again).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import shutil
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import unidomain
from unidomain.errors import ConfigError, InputError
from unidomain.executors import Done, ExecutorOptions, WorkerContext, make_executor
from unidomain.executors.llm import item_calls, worker_client
from unidomain.executors.options import executor_options
from unidomain.files import atomic_write_json, read_json
from unidomain.llm.client import LLMClient
from unidomain.llm.config import LLMConfig
from unidomain.llm.errors import LLMAuthError
from unidomain.manifest import iter_manifest as _iter_manifest
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.failures import add_counts
from unidomain.pretrain.loop import (
    RESULT_FILE,
    Demonstration,
    PretrainResult,
    Status,
    learn_atomic_domain,
    write_result,
)
from unidomain.status import append_status, load_status

DOMAINS_DIR = "domains"
FAILED_DIR = "failed"
KEYFRAMES_DIR = "keyframes"
WORK_DIR = ".work"
STATUS_FILE = "status.jsonl"
SUMMARY_FILE = "summary.json"
CONFIG_FILE = "config.json"
_IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")

ProgressCallback = Callable[[str, int, int], None]


@dataclass(frozen=True)
class ManifestItem:
    """One demonstration of a manifest: `path` is resolved against the manifest's folder."""

    id: str
    instruction: str
    path: Path
    episode: int | None = None  # which episode of a LeRobot dataset
    camera: str | None = None  # which camera of a LeRobot dataset (default: the first)
    original_id: str | None = None  # the manifest's id when it was not a name


def iter_items(path: str | Path) -> Iterator[ManifestItem]:
    """The items of a JSON or JSONL manifest of `{id, instruction, path}` (DESIGN.md §3), with
    the optional LeRobot keys `episode` (a non-negative integer) and `camera`, one at a time."""
    for number, item in enumerate(_iter_manifest(path), start=1):
        episode = item.fields.get("episode")
        if episode is not None and (
            not isinstance(episode, int) or isinstance(episode, bool) or episode < 0
        ):
            raise InputError(
                f"{path}: item {number}: episode must be a non-negative integer, got {episode!r}"
            )
        camera = item.fields.get("camera")
        yield ManifestItem(
            item.id,
            item.instruction,
            item.path,
            episode,
            str(camera) if camera else None,
            item.original_id,
        )


def read_manifest(path: str | Path) -> list[ManifestItem]:
    """Every item of a manifest (see `iter_items`)."""
    return list(iter_items(path))


def count_items(path: str | Path) -> int:
    """How many items a manifest holds, every one checked (only the ids are kept): a bad
    manifest fails here, before any work."""
    return sum(1 for _ in iter_items(path))


def _images(folder: Path) -> list[Path]:
    from unidomain.keyframes.sources import natural_key

    found = [p for p in folder.iterdir() if p.suffix.lower() in _IMAGE_SUFFIXES]
    return sorted(found, key=lambda p: natural_key(p.name))


def keyframes_for(item: ManifestItem, cache: Path) -> list[Path]:
    """The keyframe images of an item: extracted already, or extracted now into `cache`.

    A folder named `keyframes`, or one holding `keyframes/` (what `unidomain keyframes`
    writes) or `energy.json`, is keyframes already; any other input (video, GIF, frame folder,
    LeRobot episode) goes through keyframe extraction once and is reused afterwards.
    """
    path = item.path
    if path.is_dir():
        if (path / KEYFRAMES_DIR).is_dir():
            return _images(path / KEYFRAMES_DIR)
        if path.name == KEYFRAMES_DIR or (path / "energy.json").is_file():
            return _images(path)
    done = cache / item.id / KEYFRAMES_DIR
    if (cache / item.id / "energy.json").is_file() and done.is_dir():
        return _images(done)
    return _extract(item, cache)


def _extract(item: ManifestItem, cache: Path) -> list[Path]:
    from unidomain.keyframes.extract import KeyframeConfig, extract
    from unidomain.keyframes.sources import BadInput, SourceError, expand_input

    try:
        sources = expand_input(item.path, camera=item.camera, sid=item.id)
    except SourceError as exc:
        raise InputError(str(exc)) from None
    good = [s for s in sources if not isinstance(s, BadInput)]
    if item.episode is not None:
        label = f"episode_{item.episode:06d}"
        good = [s for s in good if s.id.endswith(f"/{label}")]
        if not good:
            raise InputError(f"{item.path}: has no {label}")
    else:
        bad = [s for s in sources if isinstance(s, BadInput)]
        if bad:
            raise InputError(bad[0].error)
    if len(good) != 1:
        raise InputError(
            f"{item.path}: holds {len(good)} demonstrations; a manifest item names one "
            "(a video, a frame folder, a keyframe folder, or a LeRobot dataset with "
            '"episode": N)'
        )
    source = good[0]
    source.id = item.id
    result = extract(source, cache, KeyframeConfig(plot=False))
    return _images(Path(result.output or cache / item.id) / KEYFRAMES_DIR)


def item_key(item: ManifestItem, config: PretrainConfig, model: str) -> str:
    """What a finished item was made from: a rerun redoes the item when this changes."""
    data = [item.id, item.instruction, str(item.path), config.fingerprint(), model]
    return hashlib.sha256(json.dumps(data).encode()).hexdigest()[:20]


@dataclass
class BatchSummary:
    """What a batch did; `to_json` is summary.json (the LLM totals are added under "llm")."""

    items: int = 0
    passed: int = 0
    failed: int = 0
    errors: int = 0
    skipped: int = 0
    rounds: list[int] = field(default_factory=list)
    failure_modes: dict[str, int] = field(default_factory=dict)
    llm_calls: int = 0
    tokens: dict[str, int] = field(default_factory=dict)
    retried: int = 0  # items that had ended in `error` in an earlier run, run again
    seconds: float = 0.0
    results: dict[str, dict[str, Any]] = field(default_factory=dict)

    def add(self, item_id: str, result: dict[str, Any], skipped: bool) -> None:
        """Count one finished item from its result.json."""
        self.results[item_id] = {k: result[k] for k in ("status", "error") if k in result}
        status = result.get("status")
        self.passed += status == Status.PASSED.value
        self.failed += status == Status.FAILED.value
        self.errors += status == Status.ERROR.value
        self.skipped += skipped
        if result.get("rounds"):
            self.rounds.append(int(result["rounds"]))
        self.failure_modes = add_counts(self.failure_modes, result.get("failure_modes", {}))
        self.llm_calls += int(result.get("llm_calls", 0))
        self.tokens = add_counts(self.tokens, result.get("tokens", {}))

    def to_json(self) -> dict[str, Any]:
        """Pass rate, mean rounds, failure modes, calls, tokens and each item's status."""
        return {
            "items": self.items,
            "passed": self.passed,
            "failed": self.failed,
            "errors": self.errors,
            "skipped": self.skipped,
            "retried": self.retried,
            "pass_rate": round(self.passed / self.items, 4) if self.items else 0.0,
            "mean_rounds": round(sum(self.rounds) / len(self.rounds), 4) if self.rounds else 0.0,
            "failure_modes": self.failure_modes,
            "llm_calls": self.llm_calls,
            "tokens": self.tokens,
            "seconds": round(self.seconds, 3),
            "status": {k: self.results[k].get("status") for k in sorted(self.results)},
        }


def item_folder(out: Path, item_id: str, status: str) -> Path:
    """Where a finished item lives: domains/ when it passed, failed/ otherwise."""
    return out / (DOMAINS_DIR if status == Status.PASSED.value else FAILED_DIR) / item_id


def _place(work: Path, out: Path, item_id: str, status: str) -> Path:
    """Move a finished item folder into place, replacing an older one (atomic rename)."""
    for old in (item_folder(out, item_id, "passed"), item_folder(out, item_id, "failed")):
        if old.exists():
            shutil.rmtree(old)
    dest = item_folder(out, item_id, status)
    dest.parent.mkdir(parents=True, exist_ok=True)
    os.replace(work, dest)
    return dest


class _Batch:
    """The driver's side of a run: progress counts and the summary (the ledger is the record)."""

    def __init__(self, total: int, progress: ProgressCallback | None) -> None:
        self.total = total
        self.progress = progress
        self.lock = threading.Lock()
        self.counts = {"passed": 0, "failed": 0, "error": 0, "running": 0}
        self.done = 0
        self.summary = BatchSummary(items=total)

    def report(self) -> None:
        if self.progress is None:
            return
        with self.lock:
            c = dict(self.counts)
            done = self.done
        label = f"passed {c['passed']} · failed {c['failed'] + c['error']} · running {c['running']}"
        self.progress(label, done, self.total)

    def started(self, count: int = 1) -> None:
        with self.lock:
            self.counts["running"] += count
        self.report()

    def finish(self, item_id: str, result: dict[str, Any], skipped: bool) -> None:
        with self.lock:
            status = str(result.get("status"))
            self.counts[status if status in self.counts else "error"] += 1
            if not skipped:
                self.counts["running"] = max(0, self.counts["running"] - 1)
            self.done += 1
            self.summary.add(item_id, result, skipped)
        self.report()


@dataclass(frozen=True)
class PretrainWork:
    """Learn one manifest item in a worker: keyframes, the loop, the item folder, the ledger.

    The status line is appended here, right after the item folder is in place, so an item
    that finished is recorded even when the driver dies a moment later.
    """

    out: Path
    config: PretrainConfig
    llm_config: LLMConfig | None
    io_bound = True

    def __call__(self, job: tuple[ManifestItem, str], context: WorkerContext) -> dict[str, Any]:
        item, key = job
        client = worker_client(context, self.llm_config)
        if client is None:
            raise InputError("pretraining needs an LLM client")
        with item_calls(client) as calls:
            result = self._learn(item, client)
        # Built under a folder of this attempt (a retry of the item may run elsewhere at the
        # same time), named by the id: the folder name is the atomic domain's id.
        attempt = self.out / WORK_DIR / f"{os.getpid()}.{threading.get_ident()}"
        work = attempt / item.id
        if work.exists():
            shutil.rmtree(work)
        write_result(result, work)
        dest = _place(work, self.out, item.id, result.status.value)
        shutil.rmtree(attempt, ignore_errors=True)
        record = {
            "id": item.id,
            "key": key,
            "status": result.status.value,
            "folder": str(dest.relative_to(self.out)),
        }
        if item.original_id is not None:
            record["original_id"] = item.original_id
        append_status(self.out / STATUS_FILE, record)
        return {"id": item.id, "result": _brief(result.to_json()), "calls": calls}

    def _learn(self, item: ManifestItem, client: LLMClient) -> PretrainResult:
        """Learn one item; an unexpected failure ends it in `error`, not the batch."""
        try:
            frames = keyframes_for(item, self.out / KEYFRAMES_DIR)
        except InputError as exc:
            return PretrainResult(item.id, item.instruction, Status.ERROR, error=str(exc))
        demo = Demonstration(item.id, item.instruction, frames)
        try:
            return learn_atomic_domain(demo, client, self.config)
        except LLMAuthError:
            raise
        except (OSError, InputError, ValueError, RuntimeError) as exc:
            error = f"{type(exc).__name__}: {exc}"
            return PretrainResult(demo.id, demo.instruction, Status.ERROR, error=error)


def _brief(result: dict[str, Any]) -> dict[str, Any]:
    """What the driver keeps of an item's result.json: what the summary counts."""
    keep = ("status", "error", "rounds", "failure_modes", "llm_calls", "tokens")
    return {k: result[k] for k in keep if k in result}


def _resumed(out: Path, record: dict[str, Any]) -> dict[str, Any] | None:
    """The result.json of an item finished earlier, or None when its folder is gone."""
    path = out / str(record.get("folder", "")) / RESULT_FILE
    try:
        data = read_json(path)
    except InputError:
        return None
    return data if isinstance(data, dict) else None


def pretrain_batch(
    manifest: str | Path,
    out: str | Path,
    config: PretrainConfig | None = None,
    client: LLMClient | None = None,
    *,
    workers: int = 1,
    force: bool = False,
    progress: ProgressCallback | None = None,
    executor: ExecutorOptions | None = None,
) -> BatchSummary:
    """Learn an atomic domain for every item of `manifest` into `out`; resumable.

    Items run through the executor `executor` names (default: the local one, `workers` at
    once); every worker shares one model budget (the client's concurrency and rate limits).
    Items finished by an earlier run with the same settings are skipped without any request;
    items that ended in `error` (not those that `failed` on their merits) are run again. A
    refused API key (401/403) stops the batch at once with a ConfigError.
    """
    if workers < 1:
        raise InputError(f"--workers must be at least 1, got {workers}")
    config = config or PretrainConfig()
    total = count_items(manifest)
    root = Path(out)
    if root.exists() and not root.is_dir():
        raise InputError(f"{root}: exists and is not a folder")
    own = client is None
    client = client or LLMClient(run_dir=root)
    options = executor_options(executor, workers, client)
    runner = make_executor(options)
    try:
        root.mkdir(parents=True, exist_ok=True)
        shutil.rmtree(root / WORK_DIR, ignore_errors=True)  # cut-off items of a killed run
        model = client.config.model
        atomic_write_json(
            root / CONFIG_FILE,
            {
                "pretrain": config.to_json(),
                "llm": {"model": model, "seed": client.config.seed},
                "workers": options.workers or 1,
                "executor": options.name,
                "version": unidomain.__version__,
            },
        )
        started = time.monotonic()
        batch = _Batch(total, progress)
        status = {} if force else load_status(root / STATUS_FILE)
        # Read lazily, so the batch is never held in memory: the executor takes the next item
        # when it has room, and finished items are counted as the reading passes them.
        todo = _todo(iter_items(manifest), status, root, batch, config, model)
        batch.report()
        # Asked of the server once here, so every worker fits its prompts to the same window.
        length = client.context_length("proposal")
        llm_config = client.config
        if length is not None and llm_config.context_length is None:
            llm_config = dataclasses.replace(llm_config, context_length=length)
        work = PretrainWork(root, config, llm_config)

        def jobs() -> Iterator[tuple[ManifestItem, str]]:
            for job in todo:
                batch.started()
                yield job

        def done(d: Done[tuple[ManifestItem, str], dict[str, Any]]) -> None:
            item = d.item[0]
            if isinstance(d.error, LLMAuthError):
                raise ConfigError(f"{item.id}: {d.error}") from None
            if d.error is not None:
                # The item could not even be run (its worker died, a bug): an `error` that a
                # rerun tries again; nothing of it is in place.
                error = f"{type(d.error).__name__}: {d.error}"
                batch.finish(item.id, {"status": Status.ERROR.value, "error": error}, False)
                return
            assert d.result is not None
            client.ledger.add(d.result["calls"])
            batch.finish(item.id, d.result["result"], skipped=False)

        runner.run(work, jobs(), done, client=client)
    finally:
        runner.close()
        shutil.rmtree(root / WORK_DIR, ignore_errors=True)
    summary = batch.summary
    summary.seconds = time.monotonic() - started
    atomic_write_json(root / SUMMARY_FILE, summary.to_json())
    if own:
        client.write_summary(root / SUMMARY_FILE)
        client.close()
    return summary


def _todo(
    items: Iterable[ManifestItem],
    status: dict[str, dict[str, Any]],
    root: Path,
    batch: _Batch,
    config: PretrainConfig,
    model: str,
) -> Iterator[tuple[ManifestItem, str]]:
    """The items to run; finished ones are counted as skipped, errored ones are run again."""
    for item in items:
        key = item_key(item, config, model)
        record = status.get(item.id)
        earlier = _resumed(root, record) if record and record.get("key") == key else None
        if earlier is not None and earlier.get("status") != Status.ERROR.value:
            batch.finish(item.id, _brief(earlier), skipped=True)
            continue
        if earlier is not None:
            batch.summary.retried += 1
        yield item, key
