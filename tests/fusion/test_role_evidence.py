"""Role evidence: unrelated names with the same roles merge; stated relations are not overruled."""

from __future__ import annotations

from fusion_testutil import domain, judge_pair

from unidomain.domains.skills import verb_class, verb_of
from unidomain.fusion.judges import Decision, Verdict
from unidomain.pddl.model import Domain

BLOCKS_A = domain("""(define (domain a) (:requirements :strips)
  (:predicates (clear ?x) (holding ?x) (on ?x ?y) (arm_empty))
  (:action unstack :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x) (arm_empty))
    :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (on ?x ?y)) (not (arm_empty))))
  (:action stack :parameters (?x ?y)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (on ?x ?y) (clear ?x) (arm_empty) (not (clear ?y)) (not (holding ?x)))))""")
BLOCKS_B = domain("""(define (domain b) (:requirements :strips)
  (:predicates (free_top ?b) (grasping ?b) (on ?b ?c) (arm_empty))
  (:action unstack :parameters (?b ?c)
    :precondition (and (on ?b ?c) (free_top ?b) (arm_empty))
    :effect (and (grasping ?b) (free_top ?c) (not (free_top ?b)) (not (on ?b ?c))
                 (not (arm_empty))))
  (:action stack :parameters (?b ?c)
    :precondition (and (grasping ?b) (free_top ?c))
    :effect (and (on ?b ?c) (free_top ?b) (arm_empty) (not (free_top ?c))
                 (not (grasping ?b)))))""")
POT_A = domain("""(define (domain pa) (:requirements :strips :typing) (:types lid pot)
  (:predicates (holding ?l - lid) (lid_on ?l - lid ?p - pot) (hand_free))
  (:action put_on_lid :parameters (?l - lid ?p - pot)
    :precondition (and (holding ?l))
    :effect (and (lid_on ?l ?p) (hand_free) (not (holding ?l))))
  (:action take_off_lid :parameters (?l - lid ?p - pot)
    :precondition (and (hand_free) (lid_on ?l ?p))
    :effect (and (holding ?l) (not (lid_on ?l ?p)) (not (hand_free)))))""")
POT_B = domain("""(define (domain pb) (:requirements :strips :typing) (:types lid pot)
  (:predicates (holding ?l - lid) (inside_pot ?l - lid ?p - pot) (hand_free))
  (:action put_in_pot :parameters (?l - lid ?p - pot)
    :precondition (and (holding ?l))
    :effect (and (inside_pot ?l ?p) (hand_free) (not (holding ?l))))
  (:action take_out_of_pot :parameters (?l - lid ?p - pot)
    :precondition (and (hand_free) (inside_pot ?l ?p))
    :effect (and (holding ?l) (not (inside_pot ?l ?p)) (not (hand_free)))))""")


def _ask(left: Domain, right: Domain, lname: str, rname: str) -> Decision:
    return judge_pair(left, right, lname, rname)


def test_unrelated_names_with_the_same_roles_merge_uncertainly() -> None:
    d = _ask(BLOCKS_A, BLOCKS_B, "clear", "free_top")
    assert d.verdict is Verdict.MERGE and not d.certain
    assert "same roles" in d.reason


def test_unrelated_names_with_different_roles_stay_apart() -> None:
    d = _ask(BLOCKS_A, BLOCKS_B, "clear", "grasping")
    assert d.verdict is Verdict.SEPARATE


def test_stated_relation_beats_role_evidence() -> None:
    # Putting a lid on a pot and putting it in a pot play the same roles; the names differ.
    d = _ask(POT_A, POT_B, "lid_on", "inside_pot")
    assert d.verdict is Verdict.SEPARATE


def test_run_together_operator_names_get_their_skill() -> None:
    assert verb_of("pickup") == "pick_up" and verb_of("putdown") == "put_down"
    assert verb_of("is_putdown") == "put_down" and verb_of("turnon") == "turn_on"
    assert verb_class("pickup") == verb_class("pick-up") == "pick_up"
    assert verb_of("moveto") is None
