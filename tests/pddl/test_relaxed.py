"""Delete-relaxed reachability and the explanation of unreachable goal facts."""

from __future__ import annotations

from unidomain.online.feedback import unsolvable_details
from unidomain.pddl.model import Atom
from unidomain.pddl.reader import parse_domain, parse_problem
from unidomain.pddl.relaxed import MAX_ATOMS, reachable, unreached_goals

BLOCKS = """(define (domain bw) (:requirements :strips)
 (:predicates (on ?x ?y) (on-table ?x) (clear ?x) (holding ?x) (arm-empty))
 (:action pickup :parameters (?x)
  :precondition (and (clear ?x) (on-table ?x) (arm-empty))
  :effect (and (holding ?x) (not (clear ?x)) (not (on-table ?x)) (not (arm-empty))))
 (:action stack :parameters (?x ?y)
  :precondition (and (holding ?x) (clear ?y))
  :effect (and (on ?x ?y) (clear ?x) (arm-empty) (not (holding ?x)) (not (clear ?y))))
 (:action unstack :parameters (?x ?y)
  :precondition (and (on ?x ?y) (clear ?x) (arm-empty))
  :effect (and (holding ?x) (clear ?y) (not (on ?x ?y)) (not (clear ?x)) (not (arm-empty)))))
"""

TYPED = """(define (domain kitchen) (:requirements :strips :typing)
 (:types cup box - object)
 (:predicates (in ?c - cup ?b - box) (out ?c - cup) (hand_free))
 (:action put :parameters (?c - cup ?b - box)
  :precondition (and (out ?c) (hand_free)) :effect (and (in ?c ?b) (not (out ?c)))))
"""


def _problem(text: str, domain: str = BLOCKS):  # type: ignore[no-untyped-def]
    return parse_domain(domain, "d").model, parse_problem(text, "p", lenient=True).model


def test_reachable_atoms_follow_the_actions_ignoring_deletes() -> None:
    domain, problem = _problem(
        "(define (problem p) (:domain bw) (:objects a b)"
        " (:init (on-table a) (on-table b) (clear a) (clear b) (arm-empty)) (:goal (on a b)))"
    )
    reach = reachable(domain, problem)
    assert reach is not None
    assert Atom("on", ("a", "b")) in reach and Atom("on", ("b", "a")) in reach
    assert Atom("holding", ("a",)) in reach
    assert Atom("on", ("a", "a")) in reach  # the relaxation allows it: clear a stays true
    assert unreached_goals(domain, problem) == []


def test_a_missing_init_fact_is_named_as_what_blocks_the_goal() -> None:
    # b2 is under b3 but nothing says what is on b3 or that the arm is empty.
    domain, problem = _problem(
        "(define (problem p) (:domain bw) (:objects b1 b2 b3)"
        " (:init (clear b1) (holding b1) (on b3 b2) (on-table b2)) (:goal (and (on b2 b3))))"
    )
    unreached = unreached_goals(domain, problem)
    assert unreached is not None and [str(u.goal) for u in unreached] == ["(on b2 b3)"]
    (blocker,) = unreached[0].blockers
    assert blocker.action == "stack b2 b3"
    assert [str(a) for a in blocker.missing] == ["(clear b3)", "(holding b2)"]
    (line,) = unsolvable_details(domain, problem)
    assert "goal (on b2 b3) can never become true" in line and "(clear b3)" in line


def test_types_bound_what_an_action_can_reach() -> None:
    # The only box is typed cup, so nothing can be put in it.
    domain, problem = _problem(
        "(define (problem p) (:domain kitchen) (:objects mug - cup jar - cup)"
        " (:init (out mug) (hand_free)) (:goal (in mug jar)))",
        TYPED,
    )
    unreached = unreached_goals(domain, problem)
    assert unreached is not None and len(unreached) == 1
    assert unreached[0].blockers == ()  # no action can add (in mug jar) for these types
    assert "no action makes it true" in unsolvable_details(domain, problem)[0]
    fixed = _problem(
        "(define (problem p) (:domain kitchen) (:objects mug - cup jar - box)"
        " (:init (out mug) (hand_free)) (:goal (in mug jar)))",
        TYPED,
    )
    assert unreached_goals(*fixed) == []


def test_goal_facts_reachable_alone_are_said_to_conflict_together() -> None:
    # Each of (holding a) and (holding b) is reachable, not both: the relaxation cannot tell.
    domain, problem = _problem(
        "(define (problem p) (:domain bw) (:objects a b)"
        " (:init (on-table a) (on-table b) (clear a) (clear b) (arm-empty))"
        " (:goal (and (holding a) (holding b))))"
    )
    assert unreached_goals(domain, problem) == []
    assert "not all of them together" in unsolvable_details(domain, problem)[0]


def test_a_problem_too_large_to_relax_is_not_guessed_about(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    import unidomain.pddl.relaxed as relaxed

    domain, problem = _problem(
        "(define (problem p) (:domain bw) (:objects a b c)"
        " (:init (on-table a) (on-table b) (on-table c) (clear a) (clear b) (clear c)"
        " (arm-empty)) (:goal (on a b)))"
    )
    assert MAX_ATOMS > 100
    monkeypatch.setattr(relaxed, "MAX_ATOMS", 10)
    assert relaxed.reachable(domain, problem) is None
    assert unsolvable_details(domain, problem) == [
        "check that the initial state matches the scene and the goal matches the instruction"
    ]
