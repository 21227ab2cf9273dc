"""The evaluator and the metrics on hand-checked plans: exact values worked out by hand."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from bench_testutil import (
    BLOCKS_INAPPLICABLE,
    CORN_OPTIMAL,
    CORN_WORDS,
    PARSE_ERROR,
    PEN_EXTRA_STEP,
    WIPE_UNMET,
)

from unidomain.bench.evaluate import evaluate_text
from unidomain.bench.metrics import Outcome, aggregate, by_class
from unidomain.bench.suite import read_suite, read_task


def _task(root: Path, cls: str, task_id: str):  # type: ignore[no-untyped-def]
    return read_task(root / cls / task_id)


def test_optimal_plan_as_skill_calls_and_as_words(small_suite: Path) -> None:
    task = _task(small_suite, "Kitchen", "kitchen_01")
    for text in (CORN_OPTIMAL, CORN_WORDS):
        ev = evaluate_text(task, text)
        assert ev.success, ev.failure
        assert (ev.cost, ev.optimal_cost, ev.failure) == (10, 10, None)
        actions = [s["action"] for s in ev.steps]
        assert actions[0] == "(pick_from_rack orange_bowl rack)"
        assert actions[1] == "(put_on_table orange_bowl table)"  # an omitted target is the table
        assert actions[2] == "(remove_lid lid pot table)"  # the lid is set down with it
        assert actions[4] == "(put_in_bowl corn orange_bowl table)"


def test_one_extra_step(small_suite: Path) -> None:
    ev = evaluate_text(_task(small_suite, "Desktop", "desktop_01"), PEN_EXTRA_STEP)
    assert ev.success and ev.cost == 4 and ev.optimal_cost == 3


def test_inapplicable_step_names_the_precondition(small_suite: Path) -> None:
    ev = evaluate_text(_task(small_suite, "BlockWorld", "blocks_01"), BLOCKS_INAPPLICABLE)
    assert not ev.success and ev.failure is not None
    assert (ev.failure.cls, ev.failure.step) == ("inapplicable", 1)
    assert "(clear red_block)" in ev.failure.reason
    assert ev.cost == 2


def test_goal_not_met(small_suite: Path) -> None:
    ev = evaluate_text(_task(small_suite, "Desktop", "desktop_02"), WIPE_UNMET)
    assert ev.failure is not None and ev.failure.cls == "goal_unmet"
    assert ev.failure.step is None and "(clean desk)" in ev.failure.reason


def test_parse_error_unknown_skill_and_object(small_suite: Path) -> None:
    task = _task(small_suite, "Kitchen", "kitchen_02")
    ev = evaluate_text(task, PARSE_ERROR)
    assert ev.failure is not None and (ev.failure.cls, ev.failure.step) == ("parse_error", 1)
    assert ev.cost is None
    ev = evaluate_text(task, "open(yellow_drawer)\nteleport(corn, orange_bowl)\n")
    assert ev.failure is not None and (ev.failure.cls, ev.failure.step) == ("unknown_skill", 2)
    ev = evaluate_text(task, "pick_up(banana)\n")
    assert ev.failure is not None and ev.failure.cls == "unknown_object"


def test_metrics_by_hand(small_suite: Path) -> None:
    plans = {
        "kitchen_01": CORN_OPTIMAL,
        "desktop_01": PEN_EXTRA_STEP,
        "blocks_01": BLOCKS_INAPPLICABLE,
        "desktop_02": WIPE_UNMET,
        "kitchen_02": PARSE_ERROR,
    }
    outcomes = []
    for task in read_suite(small_suite):
        ev = evaluate_text(task, plans[task.id])
        outcomes.append(Outcome(task.id, task.cls, ev.success, ev.cost, ev.optimal_cost))
    agg = aggregate(outcomes)
    # successes: corn 10/10 and pen 4/3; SR 2/5, SPL (1 + 3/4)/5, OR0 1/5, OR1 = OR2 = 2/5
    assert (agg["N"], agg["SR"], agg["SPL"]) == (5, 0.4, 0.35)
    assert (agg["OR0"], agg["OR1"], agg["OR2"]) == (0.2, 0.4, 0.4)
    # SR values 1,1,0,0,0: sample variance 0.3, standard error sqrt(0.3 / 5)
    assert agg["se"]["SR"] == pytest.approx(math.sqrt(0.3 / 5), abs=1e-6)
    classes = by_class(outcomes, ("BlockWorld", "Desktop", "Kitchen"))
    assert list(classes) == ["BlockWorld", "Desktop", "Kitchen"]
    assert classes["Desktop"]["SPL"] == 0.375 and classes["Desktop"]["OR0"] == 0.0
    assert classes["Desktop"]["OR1"] == 0.5 and classes["Kitchen"]["SR"] == 0.5
    assert classes["BlockWorld"]["SR"] == 0.0


def test_or_counts_only_successful_plans() -> None:
    # A failed plan shorter than c* is not "optimal" (the paper's formula omits succ_i).
    agg = aggregate([Outcome("t", "c", False, 1, 5)])
    assert (agg["OR0"], agg["OR1"], agg["OR2"], agg["SPL"]) == (0.0, 0.0, 0.0, 0.0)
