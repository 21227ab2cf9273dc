"""Planning on the real corpus: small tasks solve, PlanBench optimal costs, unsolvable, timeouts.

Tasks come from ../shared/data (see tests/conftest.py). Every plan is checked again here with
`validate_plan` on the models read from the files, independently of the check `solve` does.
"""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path
from typing import Any

import pytest

from shared_data import missing, require
from unidomain.pddl import (
    Diagnostic,
    Domain,
    Plan,
    Problem,
    parse_domain,
    parse_plan,
    parse_problem,
    validate_plan,
)
from unidomain.planner import Limits, PlanResult, PlanStatus, solve, solve_files

DATA_DIR = Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
COSTS_CSV = DATA_DIR / "derived" / "optimal_costs_index.csv"
PLANBENCH_JSON = DATA_DIR / "planbench/plan-bench/prompts/blocksworld/task_1_plan_generation.json"
PLANBENCH_YAML = DATA_DIR / "planbench/plan-bench/configs/blocksworld.yaml"
UNSOLVABLE = DATA_DIR / "ipc2016-unsolvability/domains/FINAL"


def read_task(pair: Any) -> tuple[Domain | None, Problem | None, list[Diagnostic]]:
    """Lenient reading of a pair, as `unidomain solve` does it."""
    assert pair.problem is not None
    dres = parse_domain(pair.domain.text, pair.domain.rel, lenient=True)
    pres = parse_problem(pair.problem.text, pair.problem.rel, lenient=True)
    dom = dres.model if dres.ok and isinstance(dres.model, Domain) else None
    prob = pres.model if pres.ok and isinstance(pres.model, Problem) else None
    return dom, prob, dres.diagnostics + pres.diagnostics


def assert_solved(result: PlanResult, dom: Domain, prob: Problem, status: PlanStatus) -> Plan:
    """A solved result whose plan validates, with the cost validation computes."""
    assert result.status is status, f"{result.status.value}: {result.reason}"
    assert result.plan is not None and result.cost is not None
    check = validate_plan(dom, prob, result.plan)
    assert check.valid, check.message
    assert check.cost == result.cost
    return result.plan


def _goal_room_has_no_key(text: str) -> bool:
    """PDDLGym doors: the goal location lies in a locked room that no key opens."""
    rooms = dict(re.findall(r"\(locinroom\s+(\S+)\s+(\S+)\)", text))
    opened = set(re.findall(r"\(keyforroom\s+\S+\s+(\S+)\)", text))
    opened |= set(re.findall(r"\(unlocked\s+(\S+)\)", text))
    goal = re.search(r"\(:goal\s*\(and\s*\(at\s+(\S+)\)", text)
    return goal is not None and rooms.get(goal.group(1)) not in opened


# Footwear tasks ground to so many actions that translation alone takes over 20 s.
TOO_BIG = "pddlgym/pddlgym/pddl/footwear_test/"


def _solve_small(pair: Any, slow: bool) -> None:
    if pair.problem.rel.startswith(TOO_BIG) and not slow:
        pytest.skip("translation takes over 20 s: checked in the slow sweep")
    outside = pair.domain.outside_subset() + pair.problem.outside_subset()
    dom, prob, diags = read_task(pair)
    if outside:
        # The planner is never asked: the construct is reported, at its line.
        errors = [d for d in diags if d.is_error]
        assert errors and all(d.code == "unsupported" for d in errors)
        assert {d.line for d in errors} == {c.line for c in outside}
        assert dom is None or prob is None
        return
    assert dom is not None and prob is not None, "\n".join(str(d) for d in diags if d.is_error)
    result = solve(dom, prob, "lama-first", Limits(time_s=20, memory_mb=2048), diagnostics=diags)
    if pair.problem.rel.startswith(TOO_BIG):
        assert result.status is PlanStatus.TIMEOUT and result.plan is None, result.reason
        return
    if pair.domain.name == "doors.pddl" and _goal_room_has_no_key(pair.problem.text):
        # Unsolvable as written (the translator proves it on the original files too).
        assert result.status is PlanStatus.UNSOLVABLE and result.plan is None, result.reason
        return
    plan = assert_solved(result, dom, prob, PlanStatus.SOLVED_SATISFICING)
    if prob.goal:
        assert len(plan) > 0 or all(g.atom in prob.init for g in prob.goal)


def test_small_tasks_solve(small_task: Any) -> None:
    """The first problem of every domain folder solves (lama-first, 20 s), with a valid plan;
    tasks outside the subset are refused with `unsupported` before the planner runs."""
    _solve_small(small_task, slow=False)


@pytest.mark.slow
def test_small_tasks_solve_full_sweep(small_task: Any) -> None:
    """The same for the first two problems of every domain folder."""
    _solve_small(small_task, slow=True)


# --- PlanBench blocksworld: optimal plan lengths ---------------------------------------------


def _cost_rows() -> list[dict[str, str]]:
    if not COSTS_CSV.is_file():
        return []
    with COSTS_CSV.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


ROWS = _cost_rows()
# Every 33rd task, plus the two longest plans: 17 tasks across the cost range.
SAMPLE = sorted(
    {*range(0, len(ROWS), 33), *sorted(range(len(ROWS)), key=lambda i: -int(ROWS[i]["cost"]))[:2]}
)


def _row_id(row: dict[str, str]) -> str:
    return row["problem"].rsplit("/", 1)[-1]


def _gold_plans() -> dict[int, str]:
    data = json.loads(PLANBENCH_JSON.read_text(encoding="utf-8"))
    return {inst["instance_id"]: inst["ground_truth_plan"] for inst in data["instances"]}


def _colour_names() -> dict[str, str]:
    # encoded_objects: {"a": "red block", ...}; the gold plans use the colours.
    text = PLANBENCH_YAML.read_text(encoding="utf-8")
    return {colour: letter for letter, colour in re.findall(r'"(\w)":\s*"(\w+) block"', text)}


def _check_optimal(row: dict[str, str]) -> None:
    domain, problem = DATA_DIR / row["domain"], DATA_DIR / row["problem"]
    result = solve_files(domain, problem, "astar-lmcut", Limits(time_s=60, memory_mb=2048))
    assert result.status is PlanStatus.SOLVED_OPTIMALLY, result.reason
    assert result.plan is not None
    assert len(result.plan) == int(row["cost"]) == result.cost


@pytest.mark.parametrize(
    "index",
    SAMPLE if ROWS else [-1],
    ids=[_row_id(ROWS[i]) for i in SAMPLE] if ROWS else ["missing"],
)
def test_planbench_optimal_lengths_sample(index: int) -> None:
    """A* with LM-cut finds plans of exactly the optimal length in the index."""
    if index < 0:
        pytest.skip(missing(COSTS_CSV))
    _check_optimal(ROWS[index])


@pytest.mark.slow
@pytest.mark.parametrize("row", ROWS, ids=[_row_id(r) for r in ROWS])
def test_planbench_optimal_lengths_all(row: dict[str, str]) -> None:
    """The same for all 500 tasks."""
    _check_optimal(row)


def test_planbench_gold_plans_validate() -> None:
    """The gold plans of PlanBench (colour names mapped to objects) validate in our simulator,
    with the optimal cost of the index; and one step less is never enough."""
    if not ROWS:
        pytest.skip(missing(COSTS_CSV))
    gold, colours = _gold_plans(), _colour_names()
    assert len(colours) == 12
    dom = parse_domain((DATA_DIR / ROWS[0]["domain"]).read_text(), lenient=False).model
    assert isinstance(dom, Domain)
    checked = 0
    for row in ROWS:
        number = re.search(r"instance-(\d+)", row["problem"])
        assert number is not None
        instance = int(number.group(1))
        text = re.sub(r"\b(\w+)\b", lambda m: colours.get(m.group(1), m.group(1)), gold[instance])
        plan = parse_plan(text)
        prob = parse_problem((DATA_DIR / row["problem"]).read_text(), lenient=False).model
        assert isinstance(prob, Problem)
        check = validate_plan(dom, prob, plan)
        assert check.valid, f"{row['problem']}: {check.message}"
        assert check.cost == len(plan) == int(row["cost"])
        shorter = validate_plan(dom, prob, Plan(plan.steps[:-1]))
        assert not shorter.valid
        checked += 1
    assert checked == 500


# --- unsolvable tasks and timeouts ----------------------------------------------------------

# Blind A* exhausts these state spaces in seconds. bag-gripper/prob03 is out of reach of every
# configuration we have (blind and merge-and-shrink A* both run out of 3 GB after minutes); the
# slow test checks it is reported as a limit, never as solved.
UNSOLVABLE_TASKS = [
    ("sliding-tiles/domain.pddl", "sliding-tiles/prob01.pddl"),
    ("sliding-tiles/domain.pddl", "sliding-tiles/prob02.pddl"),
    ("sliding-tiles/domain.pddl", "sliding-tiles/prob03.pddl"),
    ("bottleneck/domain.pddl", "bottleneck/prob01.pddl"),
    ("bottleneck/domain.pddl", "bottleneck/prob02.pddl"),
    ("bottleneck/domain.pddl", "bottleneck/prob03.pddl"),
    ("bag-barman/dom01.pddl", "bag-barman/prob01.pddl"),
]


@pytest.mark.parametrize(
    ("domain", "problem"), UNSOLVABLE_TASKS, ids=[p for _, p in UNSOLVABLE_TASKS]
)
def test_ipc2016_unsolvable_tasks_are_unsolvable(domain: str, problem: str) -> None:
    """The unsolvability-track tasks come back `unsolvable` (exit 1 in the CLI), with no plan."""
    require(UNSOLVABLE)
    result = solve_files(
        UNSOLVABLE / domain, UNSOLVABLE / problem, "astar-blind", Limits(time_s=60, memory_mb=2048)
    )
    assert result.status is PlanStatus.UNSOLVABLE, result.reason
    assert result.plan is None and result.cost is None
    assert result.exit_code in (10, 11, 12)
    assert result.status.exit_code == 1


@pytest.mark.slow
def test_out_of_reach_unsolvable_task_is_never_solved() -> None:
    """bag-gripper/prob03 within 20 s: a limit is reported, not a plan."""
    result = solve_files(
        UNSOLVABLE / "bag-gripper/domain.pddl",
        UNSOLVABLE / "bag-gripper/prob03.pddl",
        "astar-blind",
        Limits(time_s=20, memory_mb=2048),
    )
    assert result.status in (PlanStatus.TIMEOUT, PlanStatus.MEMOUT), result.reason
    assert not result.status.solved and result.plan is None


def test_too_hard_optimal_task_times_out() -> None:
    """IPC blocks 15-1 with A* + LM-cut and a 2 s limit is a timeout: no plan, not solved,
    CLI exit 1, although the task is solvable (LAMA finds a plan, which validates)."""
    blocks = DATA_DIR / "ipc-downward-benchmarks/blocks"
    require(blocks)
    domain, problem = blocks / "domain.pddl", blocks / "probBLOCKS-15-1.pddl"
    result = solve_files(domain, problem, "astar-lmcut", Limits(time_s=2, memory_mb=2048))
    assert result.status is PlanStatus.TIMEOUT, result.reason
    assert result.plan is None and result.cost is None and not result.status.solved
    assert result.to_dict()["plan"] == [] and result.status.exit_code == 1
    assert result.time_s < 30
    satisficing = solve_files(domain, problem, "lama-first", Limits(time_s=20, memory_mb=2048))
    dom = parse_domain(domain.read_text(), lenient=False).model
    prob = parse_problem(problem.read_text(), lenient=False).model
    assert isinstance(dom, Domain) and isinstance(prob, Problem)
    assert_solved(satisficing, dom, prob, PlanStatus.SOLVED_SATISFICING)
