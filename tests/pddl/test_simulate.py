"""Simulator: applicability, the first failing step with its false preconditions, unmet goals."""

from __future__ import annotations

from pathlib import Path

import pytest

from unidomain.errors import InputError
from unidomain.pddl.model import Plan, PlanStep
from unidomain.pddl.reader import read_domain, read_problem
from unidomain.pddl.simulate import parse_plan, validate_plan

BLOCKS = Path(__file__).resolve().parents[2] / "data" / "examples" / "blocks"


@pytest.fixture(scope="module")
def task():  # type: ignore[no-untyped-def]
    return read_domain(BLOCKS / "domain.pddl"), read_problem(BLOCKS / "three-blocks.pddl")


def test_good_plan_is_valid(task) -> None:  # type: ignore[no-untyped-def]
    plan = parse_plan((BLOCKS / "three-blocks.plan").read_text())
    res = validate_plan(*task, plan)
    assert res.valid and res.cost == 6 and res.steps_applied == 6


def test_first_failing_step_and_false_preconditions(task) -> None:  # type: ignore[no-untyped-def]
    plan = parse_plan((BLOCKS / "three-blocks-bad.plan").read_text())
    res = validate_plan(*task, plan)
    assert not res.valid
    assert res.failure is not None
    assert res.failure.index == 1 and str(res.failure.step) == "(pick-up b)"
    assert [str(x) for x in res.failure.false_preconditions] == ["(handempty)"]
    assert "step 2" in res.message


def test_unmet_goals(task) -> None:  # type: ignore[no-untyped-def]
    plan = Plan((PlanStep("unstack", ("c", "a")), PlanStep("put-down", ("c",))))
    res = validate_plan(*task, plan)
    assert not res.valid and res.failure is None
    assert sorted(str(g) for g in res.unmet_goals) == ["(on a b)", "(on b c)"]


@pytest.mark.parametrize(
    ("step", "reason"),
    [
        (PlanStep("fly", ("a",)), "unknown action"),
        (PlanStep("pick-up", ("a", "b")), "takes 1 arguments"),
        (PlanStep("pick-up", ("zz",)), "unknown object"),
    ],
)
def test_bad_steps(task, step: PlanStep, reason: str) -> None:  # type: ignore[no-untyped-def]
    res = validate_plan(*task, Plan((step,)))
    assert res.failure is not None and reason in res.failure.reason


def test_parse_plan_formats() -> None:
    plan = parse_plan("; a comment\n0: (PICK-UP a) [1]\n(stack a b)\n; cost = 2 (unit cost)\n")
    assert [str(s) for s in plan.steps] == ["(pick-up a)", "(stack a b)"]
    assert plan.cost == 2
    with pytest.raises(InputError, match=r"p.plan:2:"):
        parse_plan("(pick-up a)\npick-up b\n", "p.plan")
