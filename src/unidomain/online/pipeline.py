"""`plan_task`: instruction + scene → grounded problem → compact domain → optimal plan → skills."""

from __future__ import annotations

import dataclasses
import enum
import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from unidomain import __version__
from unidomain.console import ProgressCallback
from unidomain.domains import DomainFolder, read_domain_folder
from unidomain.errors import InputError
from unidomain.files import atomic_write_json, atomic_write_text
from unidomain.llm.messages import Message
from unidomain.online import grounding
from unidomain.online.filtering import Filtering, filter_domain, no_filtering
from unidomain.online.problem_checks import adopt_domain_name, check_grounded
from unidomain.online.skills import SkillCommand, plan_skills
from unidomain.pddl.diagnostics import Diagnostic, has_errors, sort_diagnostics
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.reader import parse_problem, read_text
from unidomain.pddl.writer import write_domain, write_plan, write_problem
from unidomain.planner import DEFAULT_OPTIMAL, Limits, PlanResult, PlanStatus, solve
from unidomain.planner import configs as planner_configs

if TYPE_CHECKING:
    from unidomain.llm.client import LLMClient


def planner_searches() -> list[str]:
    """Names of the planner's search configurations (its registry)."""
    return planner_configs.SEARCHES.names()


class TaskStatus(str, enum.Enum):
    """What came of planning one task."""

    SOLVED = "solved"  # optimal plan on the compact domain
    SOLVED_FULL_DOMAIN = "solved_full_domain"  # compact domain has no plan, the full one has
    UNSOLVABLE = "unsolvable"  # no plan on the compact nor on the full domain
    INVALID_PROBLEM = "invalid_problem"  # the grounded problem still has errors
    PLANNER_FAILED = "planner_failed"  # timeout, memory, planner error

    @property
    def solved(self) -> bool:
        """Whether a plan is reported."""
        return self in (TaskStatus.SOLVED, TaskStatus.SOLVED_FULL_DOMAIN)


@dataclass(frozen=True)
class PlanConfig:
    """Settings of online planning (each default lives here only)."""

    grouping: bool = True  # predicates grouped in the prompts (--no-grouping)
    filtering: bool = True  # compact domain O_pre ∪ O_eff (--no-filtering)
    two_pass: bool = True  # pass 2 against the compact domain (--single-pass)
    max_repairs: int = 1  # repair calls per task (diagnostics or planner verdict quoted)
    full_domain_fallback: bool = True  # try the full domain when the compact one has no plan
    planner: str = DEFAULT_OPTIMAL
    time_limit_s: float = 120.0
    memory_limit_mb: int = 2048

    def __post_init__(self) -> None:
        if self.planner not in planner_searches():
            known = ", ".join(planner_searches())
            raise InputError(f"unknown planner search '{self.planner}' (use {known})")
        if self.max_repairs < 0:
            raise InputError("max_repairs must be 0 or more")


@dataclass(frozen=True)
class TaskInput:
    """One task: the meta-domain folder, the instruction, the scene, optionally a gold problem."""

    meta_dir: Path
    instruction: str
    image: Path | None = None
    scene_text: str | None = None
    problem: Path | None = None  # oracle grounding: this problem, no model call
    task_id: str = "task"


@dataclass
class Repair:
    """One repair call: after which step, and what it quoted."""

    after: str  # pass1, pass2, planner
    what: str
    details: list[str]

    def to_json(self) -> dict[str, Any]:
        """`{"after", "what", "details"}`."""
        return {"after": self.after, "what": self.what, "details": self.details}


@dataclass
class PlanTaskResult:
    """Everything planning one task produced."""

    status: TaskStatus
    grounding: str  # "oracle" or "llm"
    plan: list[str] = field(default_factory=list)
    cost: int | None = None
    skills: list[SkillCommand] = field(default_factory=list)
    llm_calls: int = 0  # grounding calls the method made (answered by a model or the cache)
    llm_requests: int = 0  # of those, HTTP requests actually sent (0 on a replayed run)
    thinking_time_s: float = 0.0
    planner_time_s: float = 0.0
    operators_kept: int = 0
    operators_total: int = 0
    repairs: list[Repair] = field(default_factory=list)
    reason: str = ""
    plan_domain: str = "compact"  # which domain the plan is for: compact or full
    planner_status: dict[str, str] = field(default_factory=dict)  # compact / full -> status
    filtering: Filtering | None = None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    passes: list[dict[str, Any]] = field(default_factory=list)
    output: Path | None = None

    def to_json(self) -> dict[str, Any]:
        """The `plan --json` shape (exactly these keys)."""
        return {
            "status": self.status.value,
            "plan": list(self.plan),
            "cost": self.cost,
            "skills": [s.to_json() for s in self.skills],
            "llm_calls": self.llm_calls,
            "thinking_time_s": round(self.thinking_time_s, 4),
            "planner_time_s": round(self.planner_time_s, 4),
            "operators_kept": self.operators_kept,
            "operators_total": self.operators_total,
            "repairs": len(self.repairs),
        }

    def summary(self) -> dict[str, Any]:
        """summary.json: the JSON shape plus how it came about."""
        return {
            **self.to_json(),
            "grounding": self.grounding,
            "llm_requests": self.llm_requests,
            "reason": self.reason,
            "plan_domain": self.plan_domain,
            "planner_status": dict(self.planner_status),
            "filtering": self.filtering.to_json() if self.filtering else None,
            "repair_calls": [r.to_json() for r in self.repairs],
            "passes": self.passes,
            "diagnostics": [d.to_dict() for d in self.diagnostics],
        }


def _errors(diags: list[Diagnostic]) -> list[str]:
    return [str(d) for d in diags if d.is_error]


class _Run:
    """The state of one task being planned."""

    def __init__(
        self,
        task: TaskInput,
        config: PlanConfig,
        folder: DomainFolder,
        client: LLMClient | None,
        out: Path | None,
        progress: ProgressCallback | None,
    ) -> None:
        self.task, self.config, self.folder = task, config, folder
        self.client, self.out = client, out
        self.progress = progress or (lambda _label, _done, _total: None)
        self.result = PlanTaskResult(
            TaskStatus.INVALID_PROBLEM,
            "oracle" if task.problem is not None else "llm",
            operators_total=len(folder.domain.operators),
        )
        self.scene = (
            grounding.Scene(task.image, task.scene_text, client.config.image_max_side)
            if client is not None
            else grounding.Scene(task.image, task.scene_text)
        )
        self.repairs_left = config.max_repairs
        self.last: grounding.Answer | None = None

    # -- output --------------------------------------------------------------------------
    def write(self, name: str, text: str) -> None:
        if self.out is not None:
            atomic_write_text(self.out / name, text)

    def trace(self, stage: str, **info: Any) -> None:
        if self.out is None:
            return
        self.out.mkdir(parents=True, exist_ok=True)
        line = json.dumps({"kind": "stage", "stage": f"online.{stage}", **info}, sort_keys=True)
        with (self.out / "trace.jsonl").open("a", encoding="utf-8") as fh:
            fh.write(line + "\n")

    # -- grounding -----------------------------------------------------------------------
    def call(self, messages: list[Message], label: str) -> grounding.Answer:
        assert self.client is not None
        prompt_id = f"{self.task.task_id}/{label}"
        answer = grounding.ask(self.client, messages, label, prompt_id)
        self.last = answer
        self.result.llm_calls += 1
        self.result.llm_requests += answer.requests
        self.result.thinking_time_s += answer.latency_s
        self.write(f"{label}.answer.txt", answer.text)
        if answer.problem is not None:
            self.write(f"problem_{label}.pddl", write_problem(answer.problem))
        return answer

    def checked(self, answer: grounding.Answer, domain: Domain) -> list[Diagnostic]:
        diags = list(answer.read_diagnostics)
        if answer.problem is not None:
            answer.problem, renamed = adopt_domain_name(answer.problem, domain)
            diags += renamed
        if answer.problem is not None and not has_errors(diags):
            diags += check_grounded(domain, answer.problem)
        diags = sort_diagnostics(diags)
        self.result.passes.append(
            {
                "pass": answer.label,
                "prompt_id": answer.prompt_id,
                "cached": answer.cached,
                "model": answer.model,
                "parsed": answer.problem is not None,
                "errors": _errors(diags),
                "warnings": [str(d) for d in diags if not d.is_error],
            }
        )
        self.trace(answer.label, prompt_id=answer.prompt_id, errors=len(_errors(diags)))
        return diags

    def grounded(
        self, messages: list[Message], label: str, domain: Domain
    ) -> tuple[grounding.Answer, list[Diagnostic], list[Message]]:
        """One pass, and one repair call if its problem has errors and the budget allows."""
        answer = self.call(messages, label)
        diags = self.checked(answer, domain)
        if has_errors(diags) and self.repairs_left > 0:
            details = _errors(diags)
            what = f"Our checks of the {label} answer found these errors:"
            answer, diags, messages = self.repair(messages, answer, domain, label, what, details)
        return answer, diags, messages

    def repair(
        self,
        messages: list[Message],
        answer: grounding.Answer,
        domain: Domain,
        after: str,
        what: str,
        details: list[str],
    ) -> tuple[grounding.Answer, list[Diagnostic], list[Message]]:
        self.repairs_left -= 1
        self.result.repairs.append(Repair(after, what, details))
        convo = grounding.repair_messages(messages, answer.text, domain, what, details)
        label = "repair" if len(self.result.repairs) == 1 else f"repair{len(self.result.repairs)}"
        fixed = self.call(convo, label)
        return fixed, self.checked(fixed, domain), convo

    def llm_problem(self) -> tuple[Problem | None, Domain, list[Message]]:
        """Pass 1, filtering, pass 2 (with repairs): the problem to solve and its domain."""
        full, meta, grouping_on = self.folder.domain, self.folder.meta, self.config.grouping
        self.progress("pass 1", 0, 3)
        msgs = grounding.pass1_messages(self.task.instruction, self.scene, full, meta, grouping_on)
        ans1, diags1, msgs = self.grounded(msgs, "pass1", full)
        p0 = ans1.problem
        usable0 = p0 if p0 is not None and not has_errors(diags1) else None
        compact = self.filtered(p0)
        if not self.config.two_pass:
            self.result.diagnostics = diags1
            return usable0, compact, msgs
        self.progress("pass 2", 1, 3)
        msgs = grounding.pass2_messages(
            self.task.instruction, self.scene, compact, meta, grouping_on, p0, ans1.text
        )
        ans2, diags2, msgs = self.grounded(msgs, "pass2", compact)
        self.result.diagnostics = diags2
        if ans2.problem is not None and not has_errors(diags2):
            return ans2.problem, compact, msgs
        if usable0 is not None and not has_errors(check_grounded(compact, usable0)):
            self.result.reason = "the pass-2 problem has errors; the pass-1 problem is used"
            return usable0, compact, msgs
        return None, compact, msgs

    def filtered(self, problem: Problem | None) -> Domain:
        """The compact domain for `problem` (the full domain when there is no problem)."""
        if problem is None:
            full = self.folder.domain
            compact, record = (
                full,
                Filtering((), (), (), tuple(sorted(full.operators)), len(full.operators)),
            )
        elif self.config.filtering:
            compact, record = filter_domain(self.folder.domain, problem)
        else:
            compact, record = no_filtering(self.folder.domain, problem)
        self.result.filtering = record
        self.result.operators_kept = len(record.kept)
        self.write("domain_compact.pddl", write_domain(compact))
        self.trace("filter", kept=len(record.kept), total=record.total)
        return compact

    def oracle_problem(self) -> tuple[Problem | None, Domain]:
        assert self.task.problem is not None
        path = self.task.problem
        res = parse_problem(read_text(path), str(path), lenient=True)
        if not isinstance(res.model, Problem):
            first = next((d for d in res.diagnostics if d.is_error), None)
            raise InputError(str(first) if first else f"{path}: not a PDDL problem")
        problem, renamed = adopt_domain_name(res.model, self.folder.domain)
        diags = sort_diagnostics(
            list(res.diagnostics) + renamed + check_grounded(self.folder.domain, problem)
        )
        self.result.diagnostics = diags
        self.result.passes.append({"pass": "oracle", "file": str(path), "errors": _errors(diags)})
        self.write("problem_oracle.pddl", write_problem(problem))
        compact = self.filtered(problem)
        return (None if has_errors(diags) else problem), compact

    # -- solving -------------------------------------------------------------------------
    def solve(self, domain: Domain, problem: Problem, which: str) -> PlanResult:
        limits = Limits(self.config.time_limit_s, self.config.memory_limit_mb)
        res = solve(domain, problem, self.config.planner, limits=limits)
        self.result.planner_time_s += res.time_s
        self.result.planner_status[which] = res.status.value
        self.trace(f"solve.{which}", status=res.status.value, time_s=round(res.time_s, 4))
        return res

    def solve_with_repair(
        self, problem: Problem, compact: Domain, messages: list[Message]
    ) -> tuple[Problem, PlanResult]:
        res = self.solve(compact, problem, "compact")
        if res.status is not PlanStatus.UNSOLVABLE or self.repairs_left == 0:
            return problem, res
        if self.client is None or self.task.problem is not None:
            return problem, res
        what = "The planner proves that no plan reaches the goal from this initial state."
        details = [
            f"planner verdict: {res.status.value}: {res.reason}".rstrip(": "),
            "check that the initial state matches the scene and the goal matches the instruction",
        ]
        assert self.last is not None
        fixed, diags, _ = self.repair(messages, self.last, compact, "planner", what, details)
        if fixed.problem is None or has_errors(diags):
            return problem, res
        return fixed.problem, self.solve(compact, fixed.problem, "compact_repaired")

    def finish(self, problem: Problem, compact: Domain, messages: list[Message]) -> None:
        problem, res = self.solve_with_repair(problem, compact, messages)
        problem = dataclasses.replace(problem, domain_name=compact.name)
        self.write("problem.pddl", write_problem(problem))
        plan_domain = compact
        fallback = (
            res.status is PlanStatus.UNSOLVABLE
            and self.config.full_domain_fallback
            and len(compact.operators) < len(self.folder.domain.operators)
        )
        if fallback:
            full = self.solve(self.folder.domain, problem, "full")
            if full.status.solved:
                self.result.status = TaskStatus.SOLVED_FULL_DOMAIN
                self.result.plan_domain = "full"
                self.result.reason = (
                    "the compact domain has no plan, but the full meta-domain has one: "
                    "filtering dropped an operator the task needs; the plan is for the full domain"
                )
                res, plan_domain = full, self.folder.domain
        self.report(res, plan_domain, problem)

    def report(self, res: PlanResult, domain: Domain, problem: Problem) -> None:
        r = self.result
        if res.status.solved and res.plan is not None:
            if r.status is not TaskStatus.SOLVED_FULL_DOMAIN:
                r.status = TaskStatus.SOLVED
            r.plan, r.cost = res.plan.lines(), res.cost
            r.skills = plan_skills(domain, self.folder.meta, res.plan.steps, problem.objects)
            self.write("plan.txt", write_plan(res.plan))
        elif res.status is PlanStatus.UNSOLVABLE:
            r.status = TaskStatus.UNSOLVABLE
            r.reason = r.reason or "no plan: the planner proves the problem unsolvable"
        elif res.status is PlanStatus.INPUT_ERROR:
            r.status = TaskStatus.INVALID_PROBLEM
            r.reason = res.reason
        else:
            r.status = TaskStatus.PLANNER_FAILED
            r.reason = f"{res.status.value}: {res.reason}"


def _resolved_config(
    task: TaskInput, config: PlanConfig, client: LLMClient | None
) -> dict[str, Any]:
    llm: dict[str, Any] | None = None
    if client is not None:
        stage = client.config.for_stage(grounding.STAGE)
        llm = {
            "backend": str(getattr(client.config.backend, "value", client.config.backend)),
            "base_url": stage.base_url,
            "model": stage.model,
            "temperature": stage.temperature,
            "max_tokens": stage.max_tokens,
            "seed": client.config.seed,
            "sources": list(client.config.sources),
        }
    return {
        "package": {"name": "unidomain", "version": __version__},
        "task": {
            "id": task.task_id,
            "meta_dir": str(task.meta_dir),
            "instruction": task.instruction,
            "image": str(task.image) if task.image else None,
            "scene_text": task.scene_text,
            "problem": str(task.problem) if task.problem else None,
        },
        "grounding": "oracle" if task.problem is not None else "llm",
        "plan": dataclasses.asdict(config),
        "llm": llm,
        "seed": client.config.seed if client is not None else None,
    }


def plan_task(
    task: TaskInput,
    config: PlanConfig | None = None,
    *,
    client: LLMClient | None = None,
    out_dir: Path | None = None,
    progress: ProgressCallback | None = None,
) -> PlanTaskResult:
    """Plan one task; with `task.problem` set, oracle grounding (no model call)."""
    config = config or PlanConfig()
    if task.problem is None and client is None:
        raise InputError("LLM grounding needs a model client (or give a problem file: oracle)")
    if task.image is not None and not Path(task.image).is_file():
        raise InputError(f"{task.image}: image file not found")
    folder = read_domain_folder(task.meta_dir)
    out = Path(out_dir) if out_dir is not None else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        atomic_write_json(out / "config.json", _resolved_config(task, config, client))
    run = _Run(task, config, folder, client, out, progress)
    started = time.perf_counter()
    messages: list[Message] = []
    if task.problem is not None:
        problem, compact = run.oracle_problem()
    else:
        problem, compact, messages = run.llm_problem()
    run.progress("solve", 2, 3)
    if problem is None:
        run.result.status = TaskStatus.INVALID_PROBLEM
        errors = _errors(run.result.diagnostics)
        run.result.reason = errors[0] if errors else "no usable problem"
    else:
        run.finish(problem, compact, messages)
    run.progress("done", 3, 3)
    run.result.output = out
    if out is not None:
        summary = {**run.result.summary(), "wall_time_s": round(time.perf_counter() - started, 4)}
        atomic_write_json(out / "summary.json", summary)
        atomic_write_json(out / "skills.json", [s.to_json() for s in run.result.skills])
        if client is not None:
            client.ledger.write_summary(out / "summary.json")
    return run.result
