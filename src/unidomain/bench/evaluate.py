"""Evaluate a plan in a task's reference world: read it as skill calls, simulate, classify.

A plan line is one of: a PDDL step `(op a b)` of a domain whose `domain.meta.json` annotates
skills (the task's own world by default), a skill call `verb(object[, target])`, or words read
by the phrase parser. Each call is mapped to the reference world's operator of that skill whose
preconditions hold (an omitted target means the table when an operator of the skill puts things
there; any other free parameter is whatever makes the step applicable; among several, the
operator whose parameters have the most specific types, so a lid is put on a pot, not in it)
and applied. Failure
classes: parse_error, unknown_skill, unknown_object, inapplicable, goal_unmet, no_plan.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from unidomain.bench.phrases import ObjectIndex, PhraseError, parse_line
from unidomain.bench.suite import Task
from unidomain.domains import SKILLS, DomainFolder, DomainMeta
from unidomain.errors import InputError
from unidomain.pddl.model import Domain, Literal, PlanStep
from unidomain.pddl.simulate import Simulator

FAILURE_CLASSES = (
    "no_plan",
    "parse_error",
    "unknown_skill",
    "unknown_object",
    "inapplicable",
    "goal_unmet",
)
_PDDL_STEP = re.compile(r"^(?:\d+(?:\.\d+)?\s*:\s*)?\(([^()]*)\)\s*(?:\[[^\]]*\])?$")
_SKILL_CALL = re.compile(
    r"^(?:(?:step\s*)?\d+\s*[.):]\s*)?([A-Za-z][A-Za-z _-]*)\(([^()]*)\)\s*;?$"
)


@dataclass(frozen=True)
class SkillCall:
    """One primitive skill call and the plan line it came from."""

    verb: str
    object: str | None
    target: str | None
    line: int

    def __str__(self) -> str:
        args = ", ".join(a for a in (self.object, self.target) if a)
        return f"{self.verb}({args})"


@dataclass(frozen=True)
class Failure:
    """Why a plan failed: its class, the 1-based step (None for the goal), and a reason."""

    cls: str
    step: int | None
    reason: str

    def to_json(self) -> dict[str, Any]:
        """`{"class", "step", "reason"}`."""
        return {"class": self.cls, "step": self.step, "reason": self.reason}


@dataclass
class Evaluation:
    """The outcome of one plan in one task."""

    task_id: str
    task_class: str
    success: bool
    cost: int | None
    optimal_cost: int
    steps: list[dict[str, Any]] = field(default_factory=list)
    failure: Failure | None = None

    def to_json(self) -> dict[str, Any]:
        """The `evaluate --json` shape."""
        return {
            "success": self.success,
            "cost": self.cost,
            "optimal_cost": self.optimal_cost,
            "steps": list(self.steps),
            "failure": self.failure.to_json() if self.failure else None,
        }


class PlanReadError(Exception):
    """A plan line that cannot become a skill call."""

    def __init__(self, failure: Failure) -> None:
        super().__init__(failure.reason)
        self.failure = failure


# -- reading plans ----------------------------------------------------------------------------
def _clean(line: str) -> str:
    return line.split(";", 1)[0].strip() if line.lstrip().startswith("(") else line.strip()


def _pddl_call(
    text: str, lineno: int, step_no: int, domain: Domain, meta: DomainMeta | None
) -> SkillCall:
    parts = text.lower().split()
    op = domain.operators.get(parts[0])
    info = meta.operators.get(parts[0]) if meta else None
    if op is None or info is None or info.skill is None:
        why = "not an operator of the plan's domain" if op is None else "has no skill annotation"
        raise PlanReadError(Failure("unknown_skill", step_no, f"line {lineno}: '{parts[0]}' {why}"))
    if len(parts) - 1 != len(op.parameters):
        raise PlanReadError(
            Failure(
                "parse_error",
                step_no,
                f"line {lineno}: '{op.name}' takes {len(op.parameters)} arguments, "
                f"got {len(parts) - 1}",
            )
        )
    binding = dict(zip(op.parameter_names, parts[1:]))
    skill = info.skill
    for role, param in (("object", skill.object), ("target", skill.target)):
        if param is not None and param not in binding:
            raise PlanReadError(
                Failure(
                    "unknown_skill",
                    step_no,
                    f"line {lineno}: the skill annotation of '{op.name}' names {role} {param}, "
                    "which is not one of its parameters",
                )
            )
    obj = binding.get(skill.object) if skill.object else None
    target = binding.get(skill.target) if skill.target else None
    return SkillCall(skill.verb, obj, target, lineno)


def _skill_call(verb: str, args: str, lineno: int, step_no: int) -> SkillCall:
    name = "_".join(verb.strip().lower().replace("-", " ").split())
    if name not in SKILLS:
        raise PlanReadError(
            Failure("unknown_skill", step_no, f"line {lineno}: '{name}' is not one of the skills")
        )
    values = [a.strip().strip("'\"").lower() for a in args.split(",") if a.strip()]
    if not 1 <= len(values) <= 2:
        raise PlanReadError(
            Failure("parse_error", step_no, f"line {lineno}: a skill call takes 1 or 2 arguments")
        )
    return SkillCall(name, values[0], values[1] if len(values) > 1 else None, lineno)


def read_calls(
    text: str,
    objects: dict[str, str],
    plan_domain: DomainFolder | None = None,
) -> list[SkillCall]:
    """Every skill call of a plan text; PlanReadError (with its step number) on a bad line."""
    calls: list[SkillCall] = []
    index = ObjectIndex(objects)
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = _clean(raw)
        if not line or line.startswith(("#", ";")):
            continue
        step_no = len(calls) + 1
        m = _PDDL_STEP.match(line)
        if m and m.group(1).split():
            if plan_domain is None:
                raise PlanReadError(
                    Failure("parse_error", step_no, f"line {lineno}: a PDDL step needs a domain")
                )
            calls.append(
                _pddl_call(m.group(1), lineno, step_no, plan_domain.domain, plan_domain.meta)
            )
            continue
        m = _SKILL_CALL.match(line)
        if m:
            calls.append(_skill_call(m.group(1), m.group(2), lineno, step_no))
            continue
        try:
            phrased = parse_line(line, index, calls[-1].object if calls else None)
        except PhraseError as exc:
            raise PlanReadError(Failure(exc.kind, step_no, f"line {lineno}: {exc}")) from None
        calls.extend(SkillCall(c.verb, c.object, c.target, lineno) for c in phrased)
    return calls


# -- mapping calls to the reference world ------------------------------------------------------
def _groundings(sim: Simulator, meta: DomainMeta, call: SkillCall) -> list[PlanStep]:
    """Every ground step of the call's skill that fits its object and target, best first."""
    domain = sim.domain
    out: list[tuple[tuple[int, int, str], PlanStep]] = []
    for name in sorted(domain.operators):
        info = meta.operators.get(name)
        skill = info.skill if info else None
        if skill is None or skill.verb != call.verb or skill.object is None:
            continue
        if call.object is None:
            continue
        if call.target is not None and skill.target is None:
            continue
        op = domain.operators[name]
        fixed: dict[str, str] = {skill.object: call.object}
        if call.target is not None and skill.target is not None:
            fixed[skill.target] = call.target
        choices: list[list[str]] = []
        for p in op.parameters:
            if p.name in fixed:
                value = fixed[p.name]
                ok = value in sim.objects and domain.is_subtype(sim.objects[value], p.type)
                choices.append([value] if ok else [])
            else:
                choices.append(
                    sorted(n for n, t in sim.objects.items() if domain.is_subtype(t, p.type))
                )
        free_target = call.target is None and skill.target is not None
        table_target = free_target and any(
            domain.is_subtype(p.type, "table") for p in op.parameters if p.name == skill.target
        )
        rank = 0 if not free_target or table_target else 1
        # the operator made for the object's kind first: put_down(lid, pot) puts the lid on
        types = {p.name: p.type for p in op.parameters}
        specific = -sum(
            len(domain.supertypes(types[r])) for r in (skill.object, skill.target) if r in types
        )
        for args in itertools.product(*choices):
            out.append(((rank, specific, name), PlanStep(name, tuple(args))))
    out.sort(key=lambda x: x[0])
    return [step for _, step in out]


def _describe_false(step: PlanStep, false: list[Literal]) -> str:
    return f"{step} needs " + ", ".join(str(x) for x in false)


def _no_operator(sim: Simulator, meta: DomainMeta, call: SkillCall) -> str:
    """Why no operator of the skill takes the call's arguments: the types they need."""
    needs = []
    for name in sorted(sim.domain.operators):
        skill = meta.operators[name].skill if name in meta.operators else None
        if skill is None or skill.verb != call.verb:
            continue
        types = {p.name: p.type for p in sim.domain.operators[name].parameters}
        roles = [types.get(skill.object or "", "?")]
        if skill.target is not None:
            roles.append(types.get(skill.target, "?"))
        needs.append(f"{name}({', '.join(roles)})")
    have = ", ".join(f"'{n}' is a {sim.objects[n]}" for n in (call.object, call.target) if n)
    if not needs:
        return f"the reference world has no '{call.verb}' operator"
    return f"no operator of '{call.verb}' takes these arguments ({have}); it has {'; '.join(needs)}"


def map_call(sim: Simulator, meta: DomainMeta, call: SkillCall) -> tuple[PlanStep | None, str]:
    """The applicable ground step for a call, or (None, which step came closest and why)."""
    best: tuple[int, PlanStep, list[Literal], str] | None = None
    for step in _groundings(sim, meta, call):
        reason, false = sim.check(step)
        if reason is None:
            return step, ""
        if best is None or len(false) < best[0]:
            best = (len(false) if false else 99, step, false, reason)
    if best is None:
        return None, _no_operator(sim, meta, call)
    _, step, false, reason = best
    return None, _describe_false(step, false) if false else f"{step}: {reason}"


def _unknown(call: SkillCall, objects: dict[str, str]) -> str | None:
    for name in (call.object, call.target):
        if name is not None and name not in objects:
            return name
    return None


def evaluate_calls(task: Task, calls: list[SkillCall]) -> Evaluation:
    """Simulate skill calls in the task's reference world."""
    sim = Simulator(task.world, task.problem)
    result = Evaluation(task.id, task.cls, False, len(calls), task.optimal_cost)
    for i, call in enumerate(calls, start=1):
        record: dict[str, Any] = {"step": i, "line": call.line, "call": str(call), "action": None}
        result.steps.append(record)
        missing = _unknown(call, sim.objects)
        if missing is not None:
            result.failure = Failure(
                "unknown_object", i, f"{call}: no object '{missing}' in the scene"
            )
            return result
        step, why = map_call(sim, task.world_meta, call)
        if step is None:
            result.failure = Failure("inapplicable", i, f"{call}: {why}")
            return result
        record["action"] = str(step)
        sim.apply(step)
    unmet = sim.unmet_goals()
    if unmet:
        result.failure = Failure(
            "goal_unmet", None, "goal not met: " + ", ".join(str(g) for g in unmet)
        )
        return result
    if len(calls) < task.optimal_cost:
        # Unit-cost skills: a valid plan shorter than c* proves the task's c* wrong, and SPL
        # would exceed 1. The suite is broken, not the plan.
        raise InputError(
            f"{task.path / 'task.json'}: optimal_cost {task.optimal_cost} is wrong: a valid "
            f"plan of {len(calls)} skill calls reaches the goal (recompute c* with an optimal "
            "planner)"
        )
    result.success = True
    return result


class WorldSession:
    """A task's reference world stepped one skill call at a time (ReAct's observations)."""

    def __init__(self, task: Task) -> None:
        self.task = task
        self.sim = Simulator(task.world, task.problem)

    def try_call(self, call: SkillCall) -> tuple[PlanStep | None, str]:
        """Apply the call if some operator of its skill applies: (the step, "") or (None, why)."""
        missing = _unknown(call, self.sim.objects)
        if missing is not None:
            return None, f"there is no '{missing}' in the scene"
        step, why = map_call(self.sim, self.task.world_meta, call)
        if step is not None:
            self.sim.apply(step)
        return step, why

    def goal_reached(self) -> bool:
        """Whether the task's goal holds now."""
        return not self.sim.unmet_goals()


def evaluate_text(task: Task, text: str, plan_domain: DomainFolder | None = None) -> Evaluation:
    """Read a plan text (PDDL, skill calls or words) and evaluate it in the task."""
    domain = plan_domain
    if domain is None:
        domain = DomainFolder(task.path / "world", task.world, task.world_meta)
    try:
        calls = read_calls(text, dict(task.problem.objects), domain)
    except PlanReadError as exc:
        return Evaluation(task.id, task.cls, False, None, task.optimal_cost, failure=exc.failure)
    if not calls:
        return Evaluation(
            task.id,
            task.cls,
            False,
            0,
            task.optimal_cost,
            failure=Failure("no_plan", None, "empty plan"),
        )
    return evaluate_calls(task, calls)


def no_plan(task: Task, reason: str, cls: str = "no_plan") -> Evaluation:
    """The evaluation of a task for which the method gave no plan (or no readable one)."""
    failure = Failure(cls, None, reason)
    return Evaluation(task.id, task.cls, False, None, task.optimal_cost, failure=failure)


def evaluate_file(task: Task, plan: Path, plan_domain: DomainFolder | None = None) -> Evaluation:
    """Evaluate a plan file in a task."""
    from unidomain.pddl.reader import read_text

    return evaluate_text(task, read_text(plan), plan_domain)


def evaluate_path(task_dir: Path, plan: Path, domain_dir: Path | None = None) -> Evaluation:
    """`unidomain evaluate`: read the task folder (and the plan's domain folder) and evaluate."""
    from unidomain.bench.suite import read_task
    from unidomain.domains import read_domain_folder

    task = read_task(task_dir)
    domain = read_domain_folder(domain_dir) if domain_dir is not None else None
    return evaluate_file(task, plan, domain)
