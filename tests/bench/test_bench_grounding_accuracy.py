"""Grounding accuracy: generated problems against gold problems, up to renaming of objects."""

from __future__ import annotations

from bench_testutil import META

from unidomain.bench.grounding_accuracy import compare_problems, relevant_predicates
from unidomain.domains import read_domain_folder
from unidomain.pddl.reader import parse_problem

DOMAIN = read_domain_folder(META).domain

GOLD = """(define (problem pen) (:domain meta)
  (:objects pen stapler - item green_drawer - drawer desk - surface)
  (:init (hand_free) (drawer_closed green_drawer) (inside pen green_drawer) (on_table stapler)
         (clean desk))
  (:goal (and (on_table pen))))"""


def _problem(text: str):  # type: ignore[no-untyped-def]
    model = parse_problem(text, "<test>").model
    assert model is not None
    return model


def _variant(**replace: str):  # type: ignore[no-untyped-def]
    text = GOLD
    for old, new in replace.items():
        text = text.replace(old, new)
    return _problem(text)


def test_same_problem_and_renamed_objects_are_exact() -> None:
    gold = _problem(GOLD)
    assert compare_problems(DOMAIN, gold, gold).exact
    renamed = _variant(pen="blue_pen", green_drawer="drawer_1")
    match = compare_problems(DOMAIN, renamed, gold)
    assert match.exact and match.equivalent


def test_an_irrelevant_fact_is_equivalent_not_exact() -> None:
    extra = _variant(**{"(clean desk)": "(dirty desk)"})
    match = compare_problems(DOMAIN, extra, _problem(GOLD))
    assert not match.exact and match.equivalent
    assert "dirty" not in relevant_predicates(DOMAIN, {"on_table"})
    assert {"holding", "drawer_open", "inside", "drawer_closed"} <= relevant_predicates(
        DOMAIN, {"on_table"}
    )


def test_a_relevant_difference_or_another_goal_is_neither() -> None:
    gold = _problem(GOLD)
    open_drawer = _variant(**{"(drawer_closed green_drawer)": "(drawer_open green_drawer)"})
    assert not compare_problems(DOMAIN, open_drawer, gold).equivalent
    other_goal = _variant(**{"(:goal (and (on_table pen)))": "(:goal (and (on_table stapler)))"})
    match = compare_problems(DOMAIN, other_goal, gold)
    assert not match.exact and not match.equivalent and match.reason
