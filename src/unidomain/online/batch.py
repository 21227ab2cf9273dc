"""Batch planning over a manifest of tasks, resumable through `status.jsonl`."""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from unidomain.console import ProgressCallback
from unidomain.errors import ConfigError, InputError, UnidomainError
from unidomain.executors import Done, ExecutorOptions, WorkerContext, make_executor
from unidomain.executors.llm import item_calls, worker_client
from unidomain.executors.options import executor_options
from unidomain.files import atomic_write_json, read_text_limited
from unidomain.llm.errors import LLMAuthError
from unidomain.manifest import ManifestItem
from unidomain.manifest import read_manifest as _read_manifest
from unidomain.online.pipeline import PlanConfig, TaskInput, plan_task
from unidomain.status import append_status, load_status

if TYPE_CHECKING:
    from unidomain.llm.client import LLMClient
    from unidomain.llm.config import LLMConfig

STATUS_FILE = "status.jsonl"
SUMMARY_FILE = "batch_summary.json"
# Where a task folder keeps its scene and its gold problem (the benchmark layout, DESIGN §8).
_IMAGES = ("scene.png", "scene.jpg")
_SCENE_TEXT = "scene.txt"
_GOLD = ("gold/problem.pddl", "problem.pddl")


def read_manifest(path: Path) -> list[ManifestItem]:
    """Read a JSON (list) or JSONL manifest of tasks; each needs an id, instruction and path."""
    return _read_manifest(path, require_id=True)


def task_for(item: ManifestItem, meta_dir: Path, oracle: bool) -> TaskInput:
    """A manifest item as a task: its scene image and text and (oracle) its gold problem."""
    folder = item.path
    if not folder.exists():
        raise InputError(f"{item.id}: {folder}: no such folder (the item's path)")
    image = folder if folder.is_file() else None
    scene_text = None
    problem = None
    if folder.is_dir():
        image = next((folder / n for n in _IMAGES if (folder / n).is_file()), None)
        if (folder / _SCENE_TEXT).is_file():
            scene_text = read_text_limited(folder / _SCENE_TEXT)
        problem = next((folder / n for n in _GOLD if (folder / n).is_file()), None)
    if oracle and problem is None:
        raise InputError(f"{folder}: no gold problem ({' or '.join(_GOLD)}) for oracle grounding")
    return TaskInput(
        meta_dir,
        item.instruction,
        image=image,
        scene_text=scene_text,
        problem=problem if oracle else None,
        task_id=item.id,
    )


def _key(item: ManifestItem, meta_dir: Path, config: PlanConfig, oracle: bool) -> str:
    text = json.dumps(
        [
            item.id,
            item.instruction,
            str(item.path),
            str(meta_dir),
            oracle,
            dataclasses.asdict(config),
        ],
        sort_keys=True,
    )
    return hashlib.sha256(text.encode()).hexdigest()[:20]


@dataclass(frozen=True)
class PlanWork:
    """Plan one manifest task in a worker and append its status line when it is written."""

    meta_dir: Path
    out_root: Path
    config: PlanConfig
    oracle: bool
    llm_config: LLMConfig | None
    io_bound = True

    def __call__(self, job: tuple[ManifestItem, str], context: WorkerContext) -> dict[str, Any]:
        item, key = job
        client = None if self.oracle else worker_client(context, self.llm_config)
        record: dict[str, Any] = {"id": item.id, "key": key, "finished": True}
        if item.original_id is not None:
            record["original_id"] = item.original_id
        with item_calls(client) as calls:
            try:
                task = task_for(item, self.meta_dir, self.oracle)
                result = plan_task(
                    task, self.config, client=client, out_dir=self.out_root / item.id
                )
                record.update(result.to_json())
            except LLMAuthError:
                raise  # the batch's configuration: it stops the batch, nothing is recorded
            except UnidomainError as exc:
                # Not finished: a rerun tries this item again (a model call may have failed).
                record.update({"status": "failed", "error": str(exc), "finished": False})
        append_status(self.out_root / STATUS_FILE, record)
        return {"record": record, "calls": calls}


def plan_batch(
    manifest: Path,
    meta_dir: Path,
    out_root: Path,
    config: PlanConfig | None = None,
    *,
    client: LLMClient | None = None,
    progress: ProgressCallback | None = None,
    executor: ExecutorOptions | None = None,
) -> list[dict[str, Any]]:
    """Plan every task of `manifest` into `out_root/<id>/`; finished items are skipped on rerun.

    Without a client every task uses oracle grounding (its gold problem). Tasks run through
    the executor `executor` names (default: one at a time in this process); a refused API
    key (401/403) stops the batch with a ConfigError.
    """
    config = config or PlanConfig()
    items = read_manifest(manifest)
    out_root.mkdir(parents=True, exist_ok=True)
    status_path = out_root / STATUS_FILE
    previous = load_status(status_path)
    oracle = client is None
    report = progress or (lambda _label, _done, _total: None)
    records: dict[str, dict[str, Any]] = {}
    todo: list[tuple[ManifestItem, str]] = []
    for item in items:
        key = _key(item, meta_dir, config, oracle)
        old = previous.get(item.id)
        if old and old.get("key") == key and old.get("finished"):
            records[item.id] = {**old, "skipped": True}
        else:
            todo.append((item, key))
    report("planning", len(records), len(items))

    def done(d: Done[tuple[ManifestItem, str], dict[str, Any]]) -> None:
        item = d.item[0]
        if isinstance(d.error, LLMAuthError):
            raise ConfigError(f"{item.id}: {d.error}") from None
        if d.error is not None:
            error = f"{type(d.error).__name__}: {d.error}"
            records[item.id] = {"id": item.id, "status": "failed", "error": error}
            records[item.id].update(finished=False, skipped=False)
        else:
            assert d.result is not None
            if client is not None:
                client.ledger.add(d.result["calls"])
            records[item.id] = {**d.result["record"], "skipped": False}
        report(item.id, len(records), len(items))

    runner = make_executor(executor_options(executor, 1, client))
    try:
        work = PlanWork(meta_dir, out_root, config, oracle, client.config if client else None)
        runner.run(work, iter(todo), done, client=client)
    finally:
        runner.close()
    report("done", len(items), len(items))
    ordered = [records[item.id] for item in items]
    counts: dict[str, int] = {}
    for r in ordered:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    atomic_write_json(out_root / SUMMARY_FILE, {"tasks": len(ordered), "status": counts})
    return ordered
