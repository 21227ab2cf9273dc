"""Apply plans to problems: applicability with reasons, the first failing step, unmet goals."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from unidomain.errors import InputError
from unidomain.pddl.model import (
    EQUALITY,
    Atom,
    Domain,
    Literal,
    Operator,
    Plan,
    PlanStep,
    Problem,
)

_STEP = re.compile(r"^\s*(?:\d+(?:\.\d+)?\s*:\s*)?\(([^()]*)\)\s*(?:\[[^\]]*\])?\s*$")
_COST = re.compile(r";\s*cost\s*=\s*(\d+)", re.IGNORECASE)


class PlanSyntaxError(InputError):
    """A plan line that is not a step; says which file and line."""

    def __init__(self, file: str | None, line: int, detail: str) -> None:
        super().__init__(f"{file or '<plan>'}:{line}: {detail}")
        self.file = file
        self.line = line
        self.detail = detail


def parse_plan(text: str, file: str | None = None) -> Plan:
    """Read a plan: one `(op a b)` per line (IPC `0: (op a) [1]` also), `;` comments.

    Raises PlanSyntaxError (an InputError with the file and line) for a line that is no step.
    """
    steps: list[PlanStep] = []
    cost: int | None = None
    text = text.removeprefix("\ufeff")  # a byte-order mark is no step
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith(";"):
            m = _COST.match(line)
            if m:
                cost = int(m.group(1))
            continue
        line = line.split(";", 1)[0]
        m = _STEP.match(line)
        if not m or not m.group(1).split():
            raise PlanSyntaxError(
                file, lineno, f"expected a step like '(action arg ...)', got {raw.strip()!r}"
            )
        parts = m.group(1).lower().split()
        steps.append(PlanStep(parts[0], tuple(parts[1:]), lineno))
    return Plan(tuple(steps), cost)


@dataclass(frozen=True)
class StepFailure:
    """Why a plan step cannot be applied."""

    index: int  # 0-based position in the plan
    step: PlanStep
    reason: str
    false_preconditions: tuple[Literal, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """JSON shape."""
        return {
            "step": self.index + 1,
            "action": str(self.step),
            "reason": self.reason,
            "false_preconditions": [str(x) for x in self.false_preconditions],
        }


@dataclass
class ValidationResult:
    """The outcome of simulating a plan."""

    valid: bool
    steps_applied: int
    cost: int
    failure: StepFailure | None = None
    unmet_goals: tuple[Literal, ...] = ()
    final_state: frozenset[Atom] = field(default_factory=frozenset, repr=False)

    @property
    def message(self) -> str:
        """A one-line explanation."""
        if self.valid:
            return f"plan valid: {self.steps_applied} steps, cost {self.cost}"
        if self.failure is not None:
            f = self.failure
            detail = ""
            if f.false_preconditions:
                detail = ": false preconditions " + ", ".join(str(x) for x in f.false_preconditions)
            return f"step {f.index + 1} {f.step} is not applicable ({f.reason}){detail}"
        return "goal not reached: unmet " + ", ".join(str(x) for x in self.unmet_goals)

    def to_dict(self) -> dict[str, Any]:
        """JSON shape."""
        return {
            "valid": self.valid,
            "steps_applied": self.steps_applied,
            "cost": self.cost,
            "failure": self.failure.to_dict() if self.failure else None,
            "unmet_goals": [str(x) for x in self.unmet_goals],
            "message": self.message,
        }


class Simulator:
    """A state of a problem that ground actions can be applied to."""

    def __init__(self, domain: Domain, problem: Problem):
        self.domain = domain
        self.problem = problem
        self.objects: dict[str, str] = {**domain.constants, **problem.objects}
        self.state: set[Atom] = {Atom(a.predicate, a.args) for a in problem.init}
        self.cost = 0
        self.uses_costs = bool(problem.metric) and ":action-costs" in domain.requirements

    def ground(self, op: Operator, args: tuple[str, ...]) -> tuple[list[Literal], list[Literal]]:
        """Precondition and effect literals of `op` with its parameters bound to `args`."""
        binding = dict(zip(op.parameter_names, args))

        def sub(lit: Literal) -> Literal:
            atom = Atom(lit.predicate, tuple(binding.get(a, a) for a in lit.args))
            return Literal(atom, lit.positive)

        pre = sorted((sub(x) for x in op.precondition), key=Literal.sort_key)
        eff = sorted((sub(x) for x in op.effect), key=Literal.sort_key)
        return pre, eff

    def holds(self, lit: Literal) -> bool:
        """Whether a ground literal holds in the current state."""
        if lit.predicate == EQUALITY:
            value = len(lit.args) == 2 and lit.args[0] == lit.args[1]
        else:
            value = lit.atom in self.state
        return value if lit.positive else not value

    def check(self, step: PlanStep) -> tuple[str | None, list[Literal]]:
        """(reason, false preconditions) why `step` is not applicable; (None, []) if it is."""
        op = self.domain.operators.get(step.operator)
        if op is None:
            return f"unknown action '{step.operator}'", []
        if len(step.args) != len(op.parameters):
            return (
                f"'{op.name}' takes {len(op.parameters)} arguments, got {len(step.args)}",
                [],
            )
        for arg, param in zip(step.args, op.parameters):
            if arg not in self.objects:
                return f"unknown object '{arg}'", []
            have = self.objects[arg]
            if not self.domain.is_subtype(have, param.type):
                return f"'{arg}' is a '{have}', parameter {param.name} needs '{param.type}'", []
        pre, _ = self.ground(op, step.args)
        false = [lit for lit in pre if not self.holds(lit)]
        if false:
            return "preconditions do not hold", false
        return None, []

    def apply(self, step: PlanStep) -> None:
        """Apply an applicable step: delete effects first, then add effects."""
        op = self.domain.operators[step.operator]
        _, eff = self.ground(op, step.args)
        for lit in eff:
            if not lit.positive:
                self.state.discard(lit.atom)
        for lit in eff:
            if lit.positive:
                self.state.add(lit.atom)
        self.cost += self.step_cost(op, step.args) if self.uses_costs else 1

    def step_cost(self, op: Operator, args: tuple[str, ...]) -> int:
        """The action cost of `op` grounded with `args` (0 when it has no cost effect)."""
        if op.cost is None:
            return 0
        if isinstance(op.cost, int):
            return op.cost
        binding = dict(zip(op.parameter_names, args))
        fn = Atom(op.cost.predicate, tuple(binding.get(a, a) for a in op.cost.args))
        return self.problem.function_values.get(fn, 0)

    def unmet_goals(self) -> list[Literal]:
        """Goal literals that do not hold now."""
        return [g for g in sorted(self.problem.goal, key=Literal.sort_key) if not self.holds(g)]


def validate_plan(domain: Domain, problem: Problem, plan: Plan) -> ValidationResult:
    """Simulate `plan` from the initial state; report the first failing step or unmet goals."""
    sim = Simulator(domain, problem)
    for index, step in enumerate(plan.steps):
        reason, false = sim.check(step)
        if reason is not None:
            return ValidationResult(
                False,
                index,
                sim.cost,
                StepFailure(index, step, reason, tuple(false)),
                final_state=frozenset(sim.state),
            )
        sim.apply(step)
    unmet = sim.unmet_goals()
    return ValidationResult(
        not unmet, len(plan.steps), sim.cost, None, tuple(unmet), frozenset(sim.state)
    )
