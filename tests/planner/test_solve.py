"""Planner: exit-code mapping, validated plans, optimal costs, timeouts never counted solved."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from unidomain.pddl.model import Domain, Plan, PlanStep, Problem
from unidomain.pddl.reader import read_domain, read_problem
from unidomain.planner import Limits, PlannerRun, PlanStatus, solve, solve_files
from unidomain.planner.fast_downward import status_for_exit

BLOCKS = Path(__file__).resolve().parents[2] / "data" / "examples" / "blocks"


@pytest.mark.parametrize(
    ("code", "has_plan", "optimal", "status"),
    [
        (0, True, True, PlanStatus.SOLVED_OPTIMALLY),
        (0, True, False, PlanStatus.SOLVED_SATISFICING),
        (0, False, True, PlanStatus.ERROR),
        (2, True, False, PlanStatus.SOLVED_SATISFICING),
        (23, True, False, PlanStatus.SOLVED_SATISFICING),
        (23, False, True, PlanStatus.TIMEOUT),
        (21, False, True, PlanStatus.TIMEOUT),
        (22, False, True, PlanStatus.MEMOUT),
        (20, False, True, PlanStatus.MEMOUT),
        (10, False, True, PlanStatus.UNSOLVABLE),
        (11, False, True, PlanStatus.UNSOLVABLE),
        (12, False, False, PlanStatus.UNSOLVABLE),
        (31, False, True, PlanStatus.INPUT_ERROR),
        (36, False, True, PlanStatus.INPUT_ERROR),
        (35, False, True, PlanStatus.ERROR),
        (-9, False, True, PlanStatus.ERROR),
        (-24, False, True, PlanStatus.TIMEOUT),
        (232, False, True, PlanStatus.TIMEOUT),
        (99, False, True, PlanStatus.ERROR),
    ],
)
def test_exit_code_mapping(code: int, has_plan: bool, optimal: bool, status: PlanStatus) -> None:
    got, reason = status_for_exit(code, has_plan, optimal)
    assert got is status
    if not got.solved:
        assert reason


def test_paper_eight_block_task_is_24_steps_optimal() -> None:
    res = solve_files(
        BLOCKS / "domain.pddl", BLOCKS / "eight-blocks.pddl", "astar-lmcut", Limits(time_s=60)
    )
    assert res.status is PlanStatus.SOLVED_OPTIMALLY
    assert res.plan is not None and len(res.plan) == 24 and res.cost == 24
    assert res.planner["name"] == "fast-downward" and res.planner["search"] == "astar(lmcut())"
    assert "Running search" in res.search_log and res.translator_log


def test_satisficing_mode() -> None:
    res = solve_files(BLOCKS / "domain.pddl", BLOCKS / "three-blocks.pddl", "lama-first")
    assert res.status is PlanStatus.SOLVED_SATISFICING and res.cost is not None
    assert res.cost >= 6


class _LyingPlanner:
    """A backend that returns a fixed plan and status, to test our re-validation."""

    name = "liar"
    version = "0"

    def __init__(self, plan: str, status: PlanStatus = PlanStatus.SOLVED_OPTIMALLY):
        self.plan, self.status = plan, status

    def run(self, domain_text, problem_text, config, limits):  # type: ignore[no-untyped-def]
        del domain_text, problem_text, config, limits
        return PlannerRun(self.status, plans=[self.plan] if self.plan else [], time_s=0.01)


def task() -> tuple[Domain, Problem]:
    return read_domain(BLOCKS / "domain.pddl"), read_problem(BLOCKS / "three-blocks.pddl")


def test_invalid_plan_from_planner_is_an_error_not_a_success() -> None:
    res = solve(*task(), planner=_LyingPlanner("(unstack c a)\n(pick-up b)\n; cost = 2\n"))
    assert res.status is PlanStatus.ERROR and res.plan is None
    assert "failed validation" in res.reason and "step 2" in res.reason


def test_wrong_reported_cost_is_an_error() -> None:
    good = (BLOCKS / "three-blocks.plan").read_text() + "; cost = 5\n"
    res = solve(*task(), planner=_LyingPlanner(good))
    assert res.status is PlanStatus.ERROR and "cost" in res.reason


def test_timeout_with_no_plan_is_timeout() -> None:
    res = solve(*task(), planner=_LyingPlanner("", PlanStatus.TIMEOUT))
    assert res.status is PlanStatus.TIMEOUT and not res.status.solved and res.plan is None


def test_input_errors_do_not_reach_the_planner(tmp_path: Path) -> None:
    prob = tmp_path / "p.pddl"
    prob.write_text(
        "(define (problem p) (:domain blocks) (:objects a - block)"
        " (:init (ontable a) (clear a) (handempty)) (:goal (on a zz)))"
    )
    res = solve_files(BLOCKS / "domain.pddl", prob, planner=_LyingPlanner("(x)"))
    assert res.status is PlanStatus.INPUT_ERROR
    assert any(d.code == "undefined-object" for d in res.diagnostics)


def _tower_problem(n: int) -> str:
    blocks = [f"b{i}" for i in range(n)]
    on = " ".join(f"(on {a} {b})" for a, b in itertools.pairwise(blocks))
    goal = " ".join(f"(on {b} {a})" for a, b in itertools.pairwise(blocks))
    return (
        f"(define (problem tower) (:domain blocks) (:objects {' '.join(blocks)} - block)"
        f" (:init (handempty) (clear b0) (ontable {blocks[-1]}) {on})"
        f" (:goal (and {goal})))"
    )


@pytest.mark.parametrize("limit", [1.0, 2.0])
def test_real_timeout(tmp_path: Path, limit: float) -> None:
    # Blind A* cannot reverse a 14-block tower within the limit (translator or search time).
    prob = tmp_path / "tower.pddl"
    prob.write_text(_tower_problem(14))
    res = solve_files(BLOCKS / "domain.pddl", prob, "astar-blind", Limits(time_s=limit))
    assert res.status is PlanStatus.TIMEOUT and res.plan is None
    assert res.exit_code in (23, 232, -24)
    assert res.time_s < limit + 10


def test_plan_object_cost_and_lines() -> None:
    plan = Plan((PlanStep("a", ("x",)),))
    assert plan.lines() == ["(a x)"]
