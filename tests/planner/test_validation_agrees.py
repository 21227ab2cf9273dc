"""Plan validation agrees with the planner: its plans validate, mutated plans fail where they must.

The expected outcome of every mutated plan (which step fails, which preconditions are false,
or which goals stay unmet) is computed by `replay`, a small STRIPS interpreter written here
independently of `unidomain.pddl.simulate`.
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass
from typing import Any

import pytest

from unidomain.pddl import (
    Domain,
    Plan,
    PlanStep,
    Problem,
    ValidationResult,
    parse_domain,
    parse_problem,
    validate_plan,
)
from unidomain.planner import Limits, PlanStatus, solve

# (domain file under the data folder, config): the first problem of each. Chosen to cover
# typing, untyped domains, negative preconditions, equality, action costs (constant and
# function-valued), constants, and LLM+P's problem objects named by actions (tyreworld).
TASKS = [
    ("ipc-downward-benchmarks/blocks/domain.pddl", "astar-lmcut"),
    ("ipc-downward-benchmarks/gripper/domain.pddl", "astar-lmcut"),
    ("ipc-downward-benchmarks/logistics00/domain.pddl", "astar-lmcut"),
    ("ipc-downward-benchmarks/depot/domain.pddl", "astar-lmcut"),
    ("ipc-downward-benchmarks/sokoban-opt08-strips/domain.pddl", "astar-lmcut"),
    ("ipc-downward-benchmarks/hiking-opt14-strips/domain.pddl", "lama-first"),
    ("ipc-downward-benchmarks/floortile-opt11-strips/domain.pddl", "lama-first"),
    ("ipc-downward-benchmarks/barman-opt11-strips/domain.pddl", "lama-first"),
    ("llm-plus-p/domains/manipulation/domain.pddl", "astar-lmcut"),
    ("llm-plus-p/domains/tyreworld/domain.pddl", "lama-first"),
    ("pddlgym/pddlgym/pddl/rearrangement.pddl", "astar-lmcut"),
    ("vilain-prodg/data/cooking/domain.pddl", "astar-lmcut"),
    ("ipc-potassco/ipc-2000/domains/elevator-strips-simple-typed/domain.pddl", "astar-lmcut"),
]

Lit = tuple[str, tuple[str, ...], bool]


@dataclass(frozen=True)
class Outcome:
    """What simulating a plan gives: a failing step (with its false preconditions, None for a
    wrong action/argument), an unmet goal set, or validity with a cost."""

    kind: str  # "step", "goal" or "valid"
    index: int  # the failing step, or the plan length
    false: frozenset[Lit] | None = None
    unmet: frozenset[Lit] = frozenset()
    cost: int = 0


def _ancestors(domain: Domain, tp: str) -> set[str]:
    seen = {tp, "object"}
    while tp in domain.types and domain.types[tp] not in seen:
        tp = domain.types[tp]
        seen.add(tp)
    return seen


def replay(domain: Domain, problem: Problem, steps: tuple[PlanStep, ...]) -> Outcome:
    """Apply `steps` from the initial state: delete effects, then add effects."""
    objects = {**domain.constants, **problem.objects}
    state = {(a.predicate, a.args) for a in problem.init}
    uses_costs = problem.metric is not None and ":action-costs" in domain.requirements
    cost = 0
    for i, step in enumerate(steps):
        op = domain.operators.get(step.operator)
        if op is None or len(step.args) != len(op.parameters):
            return Outcome("step", i)
        if any(
            a not in objects or p.type not in _ancestors(domain, objects[a])
            for a, p in zip(step.args, op.parameters)
        ):
            return Outcome("step", i)
        bind = dict(zip(op.parameter_names, step.args))

        def ground(args: tuple[str, ...], bind: dict[str, str] = bind) -> tuple[str, ...]:
            return tuple(bind.get(a, a) for a in args)

        false = set()
        for lit in op.precondition:
            args = ground(lit.args)
            holds = args[0] == args[1] if lit.predicate == "=" else (lit.predicate, args) in state
            if holds != lit.positive:
                false.add((lit.predicate, args, lit.positive))
        if false:
            return Outcome("step", i, frozenset(false))
        dels = {(lit.predicate, ground(lit.args)) for lit in op.effect if not lit.positive}
        adds = {(lit.predicate, ground(lit.args)) for lit in op.effect if lit.positive}
        state = (state - dels) | adds
        if not uses_costs:
            cost += 1
        elif isinstance(op.cost, int):
            cost += op.cost
        elif op.cost is not None:
            key = next(
                a
                for a in problem.function_values
                if a.predicate == op.cost.predicate and a.args == ground(op.cost.args)
            )
            cost += problem.function_values[key]
    unmet = frozenset(
        (g.predicate, g.args, g.positive)
        for g in problem.goal
        if ((g.args[0] == g.args[1]) if g.predicate == "=" else (g.predicate, g.args) in state)
        != g.positive
    )
    if unmet:
        return Outcome("goal", len(steps), unmet=unmet)
    return Outcome("valid", len(steps), cost=cost)


def _as_outcome(result: ValidationResult, steps: int) -> Outcome:
    if result.failure is not None:
        false = frozenset(
            (x.predicate, x.args, x.positive) for x in result.failure.false_preconditions
        )
        return Outcome("step", result.failure.index, false or None)
    if not result.valid:
        return Outcome(
            "goal",
            steps,
            unmet=frozenset((g.predicate, g.args, g.positive) for g in result.unmet_goals),
        )
    return Outcome("valid", steps, cost=result.cost)


def mutations(
    domain: Domain, problem: Problem, plan: Plan, rng: random.Random
) -> list[tuple[str, tuple[PlanStep, ...]]]:
    """Every single-step drop, every adjacent swap, per step one changed argument, and per step
    two arguments made equal (in place, and inserted as an extra step)."""
    steps = plan.steps
    out = [(f"drop {k + 1}", steps[:k] + steps[k + 1 :]) for k in range(len(steps))]
    out += [
        (f"swap {k + 1},{k + 2}", (*steps[:k], steps[k + 1], steps[k], *steps[k + 2 :]))
        for k in range(len(steps) - 1)
        if steps[k] != steps[k + 1]
    ]
    objects = {**domain.constants, **problem.objects}
    for k, step in enumerate(steps):
        op = domain.operators[step.operator]
        j = rng.randrange(len(step.args)) if step.args else None
        if j is None:
            continue
        want = op.parameters[j].type
        others = sorted(
            o for o, t in objects.items() if o != step.args[j] and want in _ancestors(domain, t)
        )
        if others:
            args = (*step.args[:j], rng.choice(others), *step.args[j + 1 :])
            out.append(
                (
                    f"change step {k + 1} arg {j + 1}",
                    (*steps[:k], PlanStep(step.operator, args), *steps[k + 1 :]),
                )
            )
        # Two parameters bound to the same object (e.g. move from a room to itself): an atom
        # is then both deleted and added, where only delete-then-add semantics keeps it.
        for i, j in (
            (i, j)
            for i in range(len(step.args))
            for j in range(len(step.args))
            if i != j and step.args[i] != step.args[j]
        ):
            if op.parameters[j].type in _ancestors(domain, objects[step.args[i]]):
                same = PlanStep(step.operator, (*step.args[:j], step.args[i], *step.args[j + 1 :]))
                out.append(
                    (
                        f"step {k + 1} arg {j + 1} := arg {i + 1}",
                        (*steps[:k], same, *steps[k + 1 :]),
                    )
                )
                # ... and inserted before step k, where it is often an applicable no-op.
                out.append((f"insert {same} before step {k + 1}", (*steps[:k], same, *steps[k:])))
                break
    return out


def _first_problem(corpus: Any, domain_rel: str) -> tuple[Domain, Problem]:
    dom_file = corpus.file(domain_rel)
    prob_file = corpus.problems_of(dom_file)[0]
    dom = parse_domain(dom_file.text, dom_file.rel, lenient=True)
    prob = parse_problem(prob_file.text, prob_file.rel, lenient=True)
    assert dom.ok and prob.ok
    assert isinstance(dom.model, Domain) and isinstance(prob.model, Problem)
    return dom.model, prob.model


@pytest.mark.parametrize(("domain_rel", "config"), TASKS, ids=[d for d, _ in TASKS])
def test_plans_validate_and_mutations_fail_where_replay_says(
    corpus: Any, domain_rel: str, config: str
) -> None:
    """The planner's plan validates at the cost the planner reports; every mutation of it gets
    the outcome the independent replay computes (same step, same false preconditions, same
    unmet goals)."""
    dom, prob = _first_problem(corpus, domain_rel)
    result = solve(dom, prob, config, Limits(time_s=30, memory_mb=2048))
    assert result.status.solved, result.reason
    assert result.plan is not None
    check = validate_plan(dom, prob, result.plan)
    assert check.valid, check.message
    assert replay(dom, prob, result.plan.steps) == Outcome(
        "valid", len(result.plan), cost=check.cost
    )
    reported = re.search(r"Plan cost: (\d+)", result.search_log)
    assert reported is not None and int(reported.group(1)) == result.cost == check.cost
    if result.status is PlanStatus.SOLVED_OPTIMALLY:
        assert result.plan.cost == check.cost
    rng = random.Random(domain_rel)
    kinds = {"step": 0, "goal": 0, "valid": 0}
    for label, steps in mutations(dom, prob, result.plan, rng):
        want = replay(dom, prob, steps)
        got = _as_outcome(validate_plan(dom, prob, Plan(steps)), len(steps))
        assert got == want, f"{label}: validate_plan says {got}, replay says {want}"
        kinds[want.kind] += 1
    # Not vacuous: mutations of a real plan do break it, at a step.
    assert kinds["step"] > 0


def test_failure_reports_the_step_and_reason(corpus: Any) -> None:
    """The message of a failing plan names the 1-based step, the action and the false
    preconditions, as `unidomain check` prints it."""
    dom, prob = _first_problem(corpus, "ipc-downward-benchmarks/blocks/domain.pddl")
    result = solve(dom, prob, "astar-lmcut", Limits(time_s=30))
    assert result.plan is not None and len(result.plan) >= 2
    steps = result.plan.steps[1:]  # the first step made the second applicable
    want = replay(dom, prob, steps)
    assert want.kind == "step" and want.false
    res = validate_plan(dom, prob, Plan(steps))
    assert res.failure is not None
    assert res.to_dict()["failure"]["step"] == want.index + 1
    assert f"step {want.index + 1} {steps[want.index]}" in res.message
    for pred, args, positive in want.false:
        text = "(" + " ".join((pred, *args)) + ")"
        assert (text if positive else f"(not {text})") in res.message
