"""`unidomain solve` as a library call: outputs checked before the work, written after it."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from unidomain.errors import InputError
from unidomain.files import atomic_write_text, nearest_existing, probe_writable_folder
from unidomain.pddl.writer import write_plan
from unidomain.planner.base import Planner
from unidomain.planner.configs import DEFAULT_OPTIMAL, DEFAULT_SATISFICING
from unidomain.planner.result import DEFAULT_LIMITS, Limits, PlanResult
from unidomain.planner.solve import solve_files

TRANSLATOR_LOG = "translate.log"
SEARCH_LOG = "search.log"


def check_output_file(path: Path, what: str) -> None:
    """Raise InputError unless `path` can be written as a file (its folders may be missing)."""
    if path.is_dir():
        raise InputError(f"{path}: is a folder; {what} needs a file path")
    probe_writable_folder(nearest_existing(path.parent), path, what)


def check_output_folder(path: Path, what: str) -> None:
    """Raise InputError unless `path` is, or can be created as, a writable folder."""
    if path.exists() and not path.is_dir():
        raise InputError(f"{path}: is a file; {what} needs a folder")
    probe_writable_folder(nearest_existing(path), path, what)


@dataclass
class SolveOutcome:
    """A solve result and the messages of outputs that could not be written after it."""

    result: PlanResult
    write_errors: list[str] = field(default_factory=list)


def write_outputs(result: PlanResult, plan_out: Path | None, logs: Path | None) -> list[str]:
    """Write the plan and the logs; one message per output that failed (nothing raised)."""
    errors: list[str] = []
    writes: list[tuple[Path, str, str]] = []
    if plan_out is not None and result.plan is not None:
        writes.append((plan_out, write_plan(result.plan), "the plan"))
    if logs is not None:
        writes.append((logs / TRANSLATOR_LOG, result.translator_log, "the translator log"))
        writes.append((logs / SEARCH_LOG, result.search_log, "the search log"))
    for path, text, what in writes:
        try:
            atomic_write_text(path, text)
        except OSError as exc:
            errors.append(f"cannot write {what} to {path} ({exc.strerror or exc})")
    return errors


def solve_and_write(
    domain: str | Path,
    problem: str | Path,
    *,
    search: str | None = None,
    optimal: bool = True,
    time_s: float | None = None,
    memory_mb: int | None = None,
    lenient: bool = True,
    plan_out: Path | None = None,
    logs: Path | None = None,
    planner: Planner | None = None,
) -> SolveOutcome:
    """What `unidomain solve` does: check the outputs (InputError), solve, write the outputs.

    `search` None picks the optimal or the satisficing default; limits left None take the
    defaults of `Limits`. A failed write after the solve does not lose the result: it is
    returned with the messages in `write_errors`.
    """
    if plan_out is not None:
        check_output_file(plan_out, "the plan")
    if logs is not None:
        check_output_folder(logs, "the logs")
    limits = Limits(
        DEFAULT_LIMITS.time_s if time_s is None else time_s,
        DEFAULT_LIMITS.memory_mb if memory_mb is None else memory_mb,
    )
    name = search or (DEFAULT_OPTIMAL if optimal else DEFAULT_SATISFICING)
    result = solve_files(domain, problem, name, limits, lenient=lenient, planner=planner)
    return SolveOutcome(result, write_outputs(result, plan_out, logs))
