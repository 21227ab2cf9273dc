"""The structural judge: synonyms merged, antonyms and opposite roles kept apart."""

from __future__ import annotations

from fusion_testutil import domain, judge_pair

from unidomain.fusion.judges import Decision, Verdict

LEFT = domain("""(define (domain a) (:requirements :strips :typing)
  (:types item drawer)
  (:predicates (hand_free) (holding ?o - item) (is_open ?d - drawer) (is_closed ?d - drawer)
               (on ?x ?y - item))
  (:action open_drawer :parameters (?d - drawer)
    :precondition (and (hand_free) (is_closed ?d))
    :effect (and (is_open ?d) (not (is_closed ?d))))
  (:action stack :parameters (?x ?y - item)
    :precondition (and (holding ?x))
    :effect (and (on ?x ?y) (hand_free) (not (holding ?x)))))""")
RIGHT = domain("""(define (domain b) (:requirements :strips :typing)
  (:types item drawer)
  (:predicates (handempty) (grasped ?o - item) (gaping ?d - drawer) (sealed ?d - drawer)
               (below ?b ?a - item) (gripper_full))
  (:action open :parameters (?d - drawer)
    :precondition (and (handempty) (sealed ?d))
    :effect (and (gaping ?d) (not (sealed ?d))))
  (:action put_on :parameters (?a ?b - item)
    :precondition (and (grasped ?a))
    :effect (and (below ?b ?a) (handempty) (not (grasped ?a)))))""")


def _ask(lname: str, rname: str) -> Decision:
    return judge_pair(LEFT, RIGHT, lname, rname)


def test_synonyms_merge_with_certainty() -> None:
    d = _ask("hand_free", "handempty")
    assert d.verdict is Verdict.MERGE and d.certain
    d = _ask("holding", "grasped")
    assert d.verdict is Verdict.MERGE and d.certain


def test_antonyms_kept_apart() -> None:
    # is_open / is_closed score 0.73 with MiniLM: the judge must not follow similarity.
    d = _ask("is_open", "sealed")
    assert d.verdict is Verdict.SEPARATE and d.certain


def test_opposite_roles_detected_without_any_lexicon() -> None:
    # "gaping" and "sealed" are in no word list: only their roles under the open skill
    # (one is added where the other is deleted) show that is_closed is not gaping.
    d = _ask("is_closed", "gaping")
    assert d.verdict is Verdict.SEPARATE and d.certain
    assert "role" in d.reason


def test_arity_and_types_decide_first() -> None:
    d = _ask("hand_free", "gripper_full")
    assert d.verdict is Verdict.SEPARATE  # antonym free/full
    d = _ask("holding", "gaping")
    assert d.verdict is Verdict.SEPARATE and d.certain and "types" in d.reason


def test_converse_name_merges_with_swapped_arguments() -> None:
    d = _ask("on", "below")
    assert d.verdict is Verdict.MERGE
    assert d.order == (1, 0)
