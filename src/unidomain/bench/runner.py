"""`run_eval`: score a method, or a folder of plan files, on a suite; results.json and results.md.

Plans come from a registered method (`--method`) or from `<task id>.plan` files in a folder
(directly or under `<class>/`), from any method, ours or not.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from unidomain import __version__
from unidomain.bench.evaluate import Evaluation, evaluate_file, evaluate_text, no_plan
from unidomain.bench.generators import CLASSES
from unidomain.bench.grounding_accuracy import GroundingMatch, compare_problems
from unidomain.bench.methods import MethodSettings, get_method
from unidomain.bench.metrics import Outcome, aggregate, by_class, markdown_table
from unidomain.bench.suite import Task, read_suite
from unidomain.domains import DomainFolder, read_domain_folder
from unidomain.errors import ConfigError, InputError
from unidomain.executors import Done, ExecutorOptions, WorkerContext, make_executor
from unidomain.executors.llm import item_calls, worker_client
from unidomain.executors.options import executor_options
from unidomain.files import atomic_write_json, atomic_write_text
from unidomain.llm.errors import LLMAuthError
from unidomain.pddl.model import Problem
from unidomain.pddl.reader import parse_problem, read_text

if TYPE_CHECKING:
    from unidomain.llm.config import LLMConfig

RESULTS_JSON = "results.json"
RESULTS_MD = "results.md"
PLANS_DIR = "plans"  # a method's plans, <task id>.plan: `eval --plans` scores them again


@dataclass
class TaskResult:
    """One task's evaluation with the method's usage."""

    evaluation: Evaluation
    thinking_time_s: float = 0.0
    llm_calls: int = 0
    grounding: GroundingMatch | None = None  # LLM grounding compared with the gold problem

    def outcome(self) -> Outcome:
        """What the metrics need."""
        e = self.evaluation
        return Outcome(
            e.task_id,
            e.task_class,
            e.success,
            e.cost,
            e.optimal_cost,
            self.thinking_time_s,
            self.llm_calls,
        )

    def to_json(self) -> dict[str, Any]:
        """`{"id", "class", "success", "cost", "optimal_cost", "failure", "steps", ...}`."""
        e = self.evaluation
        return {
            "id": e.task_id,
            "class": e.task_class,
            **e.to_json(),
            "thinking_time_s": round(self.thinking_time_s, 4),
            "llm_calls": self.llm_calls,
            "grounding": self.grounding.to_json() if self.grounding else None,
        }


@dataclass
class EvalReport:
    """Every task's result, the aggregate and the per-class table."""

    label: str
    tasks: list[TaskResult] = field(default_factory=list)
    settings: dict[str, Any] = field(default_factory=dict)

    @property
    def overall(self) -> dict[str, Any]:
        """The aggregate metrics over every task."""
        return aggregate(t.outcome() for t in self.tasks)

    @property
    def per_class(self) -> dict[str, dict[str, Any]]:
        """The aggregate metrics per class."""
        return by_class((t.outcome() for t in self.tasks), CLASSES)

    @property
    def grounding_accuracy(self) -> dict[str, dict[str, Any]]:
        """Per class and overall: how many grounded problems are exact / equivalent to gold."""
        rows: dict[str, list[GroundingMatch]] = {}
        for t in self.tasks:
            if t.grounding is not None:
                rows.setdefault(t.evaluation.task_class, []).append(t.grounding)
                rows.setdefault("overall", []).append(t.grounding)
        return {
            name: {
                "N": len(ms),
                "exact": round(sum(m.exact for m in ms) / len(ms), 6),
                "equivalent": round(sum(m.equivalent for m in ms) / len(ms), 6),
            }
            for name, ms in rows.items()
        }

    def to_json(self) -> dict[str, Any]:
        """results.json: settings, per-task results, aggregate and per-class metrics."""
        return {
            "method": self.label,
            "settings": self.settings,
            "package": {"name": "unidomain", "version": __version__},
            "aggregate": self.overall,
            "per_class": self.per_class,
            "grounding_accuracy": self.grounding_accuracy,
            "tasks": [t.to_json() for t in self.tasks],
        }

    def markdown(self) -> str:
        """results.md: the per-class table, and grounding accuracy when there is some."""
        text = markdown_table(self.per_class, self.overall, self.label)
        accuracy = self.grounding_accuracy
        if accuracy:
            lines = ["", "Grounding accuracy (generated problem vs gold, up to renaming):", ""]
            lines += ["| class | N | exact | equivalent |", "|---|---|---|---|"]
            for name, row in accuracy.items():
                lines.append(
                    f"| {name} | {row['N']} | {row['exact']:.2f} | {row['equivalent']:.2f} |"
                )
            text += "\n".join(lines) + "\n"
        return text


def find_plan(plans: Path, task: Task) -> Path | None:
    """`<task id>.plan` in the plans folder or its `<class>/` sub-folder."""
    for candidate in (plans / f"{task.id}.plan", plans / task.cls / f"{task.id}.plan"):
        if candidate.is_file():
            return candidate
    return None


def run_eval(
    suite: Path,
    *,
    method: str | None = None,
    plans: Path | None = None,
    settings: MethodSettings | None = None,
    plan_domain: Path | None = None,
    out_dir: Path | None = None,
    only: list[str] | None = None,
    progress: Callable[[str, int, int], None] | None = None,
    executor: ExecutorOptions | None = None,
) -> EvalReport:
    """Evaluate a method or a plans folder on every task of the suite (or those in `only`).

    A method's tasks run through the executor `executor` names (default: one at a time here).
    """
    if (method is None) == (plans is None):
        raise InputError("give exactly one of a method or a plans folder")
    if plans is not None and not plans.is_dir():
        raise InputError(f"{plans}: plans folder not found")
    tasks = [t for t in read_suite(suite) if not only or t.id in only]
    domain: DomainFolder | None = read_domain_folder(plan_domain) if plan_domain else None
    settings = settings or MethodSettings()
    if out_dir is not None and settings.runs_dir is None:
        settings = dataclasses.replace(settings, runs_dir=out_dir / "runs")
    runner = get_method(method, settings) if method is not None else None
    label = method if method is not None else f"plans:{plans}"
    report = EvalReport(
        f"{label} ({settings.grounding} grounding)" if runner else label,
        settings={
            "suite": str(suite),
            "method": method,
            "plans": str(plans) if plans else None,
            "grounding": settings.grounding if runner else None,
            "meta_dir": str(settings.meta_dir) if runner else None,
            "plan_domain": str(plan_domain) if plan_domain else None,
        },
    )
    finished: dict[str, TaskResult] = {}

    def record(task: Task, result: TaskResult) -> None:
        finished[task.id] = result
        if progress is not None:
            progress(task.id, len(finished), len(tasks))

    if runner is None:
        assert plans is not None
        for task in tasks:
            path = find_plan(plans, task)
            if path is None:
                evaluation = no_plan(task, f"no {task.id}.plan in {plans}")
            else:
                evaluation = evaluate_file(task, path, domain)
            record(task, TaskResult(evaluation))
    else:
        assert method is not None
        _run_method(method, settings, tasks, domain, out_dir, record, executor)
    report.tasks.extend(finished[t.id] for t in tasks)
    if out_dir is not None:
        write_report(report, out_dir)
    return report


@dataclass(frozen=True)
class EvalWork:
    """Plan one task with a method in a worker, and score the plan."""

    method: str
    grounding: str
    meta_dir: Path
    options: dict[str, Any]
    llm_config: LLMConfig | None
    domain: DomainFolder | None
    out_dir: Path | None
    io_bound = True

    def __call__(self, task: Task, context: WorkerContext) -> tuple[TaskResult, list[Any]]:
        client = worker_client(context, self.llm_config) if self.llm_config else context.client
        runs = self.out_dir / "runs" if self.out_dir is not None else None
        settings = MethodSettings(self.grounding, self.meta_dir, client, dict(self.options), runs)
        runner = context.memo(f"method:{self.method}", lambda: get_method(self.method, settings))
        with item_calls(client) as calls:
            answer = runner.plan(task)
        if self.out_dir is not None and answer.text is not None:
            atomic_write_text(self.out_dir / PLANS_DIR / f"{task.id}.plan", answer.text)
        if answer.text is None:
            reason = answer.reason or "the method gave no plan"
            evaluation = no_plan(task, reason, answer.failure)
        else:
            evaluation = evaluate_text(task, answer.text, answer.domain or self.domain)
        match = _grounding_match(task, answer.problem, settings)
        return TaskResult(evaluation, answer.thinking_time_s, answer.llm_calls, match), calls


def _run_method(
    method: str,
    settings: MethodSettings,
    tasks: list[Task],
    domain: DomainFolder | None,
    out_dir: Path | None,
    record: Callable[[Task, TaskResult], None],
    executor: ExecutorOptions | None,
) -> None:
    client = settings.client
    config = client.config if client is not None and executor is not None else None
    work = EvalWork(
        method, settings.grounding, settings.meta_dir, settings.options, config, domain, out_dir
    )

    def done(d: Done[Task, tuple[TaskResult, list[Any]]]) -> None:
        if isinstance(d.error, LLMAuthError):
            raise ConfigError(f"{d.item.id}: {d.error}") from None
        if d.error is not None:
            raise d.error
        assert d.result is not None
        result, calls = d.result
        if client is not None:
            client.ledger.add(calls)
        record(d.item, result)

    runner = make_executor(executor_options(executor, 1, client))
    try:
        runner.run(work, iter(tasks), done, client=client)
    finally:
        runner.close()


def _grounding_match(
    task: Task, problem: Problem | None, settings: MethodSettings
) -> GroundingMatch | None:
    """The grounded problem against the task's gold problem (None without either)."""
    if problem is None or task.gold is None:
        return None
    gold = parse_problem(read_text(task.gold), str(task.gold), lenient=True).model
    if not isinstance(gold, Problem):
        return None
    domain = read_domain_folder(settings.meta_dir).domain
    return compare_problems(domain, problem, gold)


def write_report(report: EvalReport, out_dir: Path) -> None:
    """results.json and results.md in out_dir (atomically)."""
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError(f"{out_dir}: exists and is not a folder")
    atomic_write_json(out_dir / RESULTS_JSON, report.to_json())
    atomic_write_text(out_dir / RESULTS_MD, report.markdown())
