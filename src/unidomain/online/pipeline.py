"""`plan_task`: instruction + scene → grounded problem → compact domain → optimal plan → skills."""

from __future__ import annotations

import dataclasses
import enum
import hashlib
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
from unidomain.inputs import check_text
from unidomain.llm.messages import Message, estimate_tokens
from unidomain.online import grounding
from unidomain.online.feedback import repair_details, root_cause, unsolvable_details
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


ANSWER_FORMATS = ("auto", "json", "stated", "pddl")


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
    # json: the JSON object under the domain's schema; stated: that object with the facts keyed
    # by the task's statements (when the scene is text; json with an image); pddl: a
    # (define (problem ...)) form; auto: json when the endpoint enforces a schema (json_mode
    # json_schema, json_object_schema or auto after the probe), else pddl
    answer_format: str = "auto"

    def __post_init__(self) -> None:
        if self.answer_format not in ANSWER_FORMATS:
            raise InputError(
                f"unknown answer format '{self.answer_format}' (use {', '.join(ANSWER_FORMATS)})"
            )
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
    recorded_thinking_time_s: float = 0.0  # the model's time when its answers were recorded
    skipped_requests: int = 0  # repeats of an identical request that were not sent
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
            "recorded_thinking_time_s": round(self.recorded_thinking_time_s, 4),
            "skipped_requests": self.skipped_requests,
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


def _digest(messages: list[Message]) -> str:
    """A request's identity for the repeat check (text and image hashes of every message)."""
    h = hashlib.sha256()
    for m in messages:
        h.update(m.role.encode() + b"\0" + m.text.encode() + b"\0")
        for image in m.images:
            h.update(image.sha256.encode())
    return h.hexdigest()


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
        if client is not None:
            # A text-only model is never sent the image, nor told that one is attached.
            image = task.image if client.config.vision else None
            self.scene = grounding.Scene(image, task.scene_text, client.config.image_max_side)
        else:
            self.scene = grounding.Scene(task.image, task.scene_text)
        self.repairs_left = config.max_repairs
        self.last: grounding.Answer | None = None
        self.sent: set[str] = set()
        self.form = grounding.Form(json=self._wants_json())
        if config.answer_format == "stated" and self.scene.image is None:
            self.form = grounding.statement_form(self.form, task.instruction, task.scene_text)

    def _wants_json(self) -> bool:
        if self.config.answer_format != "auto" or self.client is None:
            return self.config.answer_format in ("json", "stated")
        from unidomain.llm.config import JSONMode

        mode = self.client.json_mode(grounding.STAGE)
        return mode in (JSONMode.SCHEMA, JSONMode.OBJECT_SCHEMA)

    def fitted(self, build: Any) -> list[Message]:
        """Messages from `build(form)` that fit the model's context (compact listing if not)."""
        messages: list[Message] = build(self.form)
        limit = self.context_limit()
        if limit is not None and estimate_tokens(messages) > limit:
            self.form = dataclasses.replace(self.form, compact_listing=True)
            messages = build(self.form)
            self.trace("budget", limit=limit, compact_listing=True)
        return messages

    def context_limit(self) -> int | None:
        """Prompt tokens the model can take: its context length minus the answer's tokens."""
        if self.client is None:
            return None
        length = self.client.context_length(grounding.STAGE)
        if length is None:
            return None
        stage = self.client.config.for_stage(grounding.STAGE)
        return max(256, length - stage.max_tokens)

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
    def call(self, messages: list[Message], label: str, domain: Domain) -> grounding.Answer:
        assert self.client is not None
        prompt_id = f"{self.task.task_id}/{label}"
        answer = grounding.ask(self.client, messages, label, prompt_id, domain, self.form)
        self.sent.add(_digest(messages))
        self.last = answer
        self.result.llm_calls += 1
        self.result.llm_requests += answer.requests
        self.result.thinking_time_s += answer.latency_s
        self.result.recorded_thinking_time_s += answer.recorded_latency_s
        self.write(f"{label}.answer.txt", answer.text)
        if answer.problem is not None:
            self.write(f"problem_{label}.pddl", write_problem(answer.problem))
        return answer

    def checked(self, answer: grounding.Answer, domain: Domain) -> list[Diagnostic]:
        diags = list(answer.read_diagnostics)
        if answer.problem is not None:
            answer.problem, renamed = adopt_domain_name(answer.problem, domain)
            diags += renamed
        if answer.problem is not None:
            # Even after reading errors: the repair call must hear every problem at once.
            known = {d.message.split("'")[1] for d in diags if d.code == "untyped-object"}
            diags += [
                d
                for d in check_grounded(domain, answer.problem)
                if not (d.code == "untyped-object" and d.message.split("'")[1] in known)
            ]
        diags = sort_diagnostics(diags)
        self.result.passes.append(
            {
                "pass": answer.label,
                "prompt_id": answer.prompt_id,
                "cached": answer.cached,
                "model": answer.model,
                "parsed": answer.problem is not None,
                "form": answer.form,
                "finish_reason": answer.finish_reason,
                "errors": _errors(diags),
                "warnings": [str(d) for d in diags if not d.is_error],
            }
        )
        self.trace(answer.label, prompt_id=answer.prompt_id, errors=len(_errors(diags)))
        return diags

    def grounded(
        self, messages: list[Message], label: str, domain: Domain, repairs: bool = True
    ) -> tuple[grounding.Answer, list[Diagnostic], list[Message]]:
        """One pass, then repair calls while its problem has errors and the budget allows."""
        answer = self.call(messages, label, domain)
        diags = self.checked(answer, domain)
        previous = ""
        while repairs and has_errors(diags) and self.repairs_left > 0:
            details = repair_details(diags, domain, answer.problem)
            if answer.text == previous:
                details.insert(0, "your last answer repeated the one before unchanged: change it")
            what = f"Our checks of the {label} answer found these errors (the first is the cause):"
            previous = answer.text
            fixed = self.repair(messages, answer, domain, label, what, details)
            if fixed is None:
                break
            answer, diags, messages = fixed
        return answer, diags, messages

    def repair(
        self,
        messages: list[Message],
        answer: grounding.Answer,
        domain: Domain,
        after: str,
        what: str,
        details: list[str],
    ) -> tuple[grounding.Answer, list[Diagnostic], list[Message]] | None:
        """One repair call; None when it would repeat a request already sent (never sent)."""
        convo = grounding.repair_messages(messages, answer.text, domain, what, details, self.form)
        if _digest(convo) in self.sent:
            self.result.skipped_requests += 1
            return None
        self.repairs_left -= 1
        self.result.repairs.append(Repair(after, what, details))
        label = "repair" if len(self.result.repairs) == 1 else f"repair{len(self.result.repairs)}"
        fixed = self.call(convo, label, domain)
        return fixed, self.checked(fixed, domain), convo

    def llm_problem(self) -> tuple[Problem | None, Domain, list[Message]]:
        """Pass 1, filtering, pass 2 (with repairs): the problem to solve and its domain."""
        full, meta, grouping_on = self.folder.domain, self.folder.meta, self.config.grouping
        self.progress("pass 1", 0, 3)
        msgs = self.fitted(
            lambda form: grounding.pass1_messages(
                self.task.instruction, self.scene, full, meta, grouping_on, form
            )
        )
        # With two passes, pass 1 only drafts the problem for filtering: repair calls go to the
        # pass-2 problem, the one that is solved.
        ans1, diags1, msgs = self.grounded(msgs, "pass1", full, not self.config.two_pass)
        p0 = ans1.problem
        usable0 = p0 if p0 is not None and not has_errors(diags1) else None
        compact = self.filtered(p0)
        if not self.config.two_pass:
            self.result.diagnostics = diags1
            return usable0, compact, msgs
        self.progress("pass 2", 1, 3)
        msgs = self.fitted(
            lambda form: grounding.pass2_messages(
                self.task.instruction, self.scene, compact, meta, grouping_on, p0, ans1.text, form
            )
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
            *unsolvable_details(compact, problem),
        ]
        assert self.last is not None
        repaired = self.repair(messages, self.last, compact, "planner", what, details)
        if repaired is None:
            return problem, res
        fixed, diags, _ = repaired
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
    task = dataclasses.replace(
        task,
        instruction=check_text(task.instruction, f"{task.task_id}: instruction"),
        scene_text=None
        if task.scene_text is None
        else check_text(task.scene_text, f"{task.task_id}: scene text", allow_empty=True),
    )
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
        cause = root_cause(run.result.diagnostics)
        run.result.reason = str(cause) if cause is not None else "no usable problem"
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
