"""Object identifiers in names: grounded domains (psr's `closed_sd1`, `updated_cb1`) write the
object into the name, and two names about different objects are two predicates or operators
however alike their roles."""

from __future__ import annotations

import pytest
from fusion_testutil import domain, judge_pair

from unidomain.fusion.judges import Verdict
from unidomain.fusion.judges.structural.identifiers import identifiers, identifiers_differ


def test_identifiers_are_codes_written_onto_numbers() -> None:
    assert identifiers("not_closed_sd1") == (("sd", "1"),)
    assert identifiers("closedsd2") == (("closedsd", "2"),)
    assert identifiers("wait_cb1_condeff0_yes") == (("cb", "1"), ("condeff", "0"))
    # a number on a word is an ordinal or a run-on suffix, one after a separator a suffix
    assert identifiers("cocktail-part1") == ()
    assert identifiers("done0") == ()
    assert identifiers("on_table_2") == ()


@pytest.mark.parametrize(
    ("a", "b"),
    [
        ("closed_sd1", "shutsd1"),  # the code run onto a synonym
        ("closedsd1", "sealedsd1"),  # both run together
        ("sealsd1condeff0false0", "close_sd1_condeff0_no_0"),  # a run-on suffix
        ("cocktail-part1", "cocktail_component1"),  # words, not codes: synonyms may differ
        ("done0", "done_0"),
    ],
)
def test_names_of_one_object_are_not_told_apart(a: str, b: str) -> None:
    assert identifiers_differ(a, b, nullary=True) is None


@pytest.mark.parametrize(
    ("a", "b", "why"),
    [
        ("closedsd2", "shutsd1", "different objects"),
        ("not_closed_cb1", "not-sealed-sd1", "different objects"),
        ("doclosesd1condeffs", "not-updated-cb1", "different objects"),
        ("do_regular", "updated_cb1", "only one names an object"),
    ],
)
def test_names_of_different_objects_are_told_apart(a: str, b: str, why: str) -> None:
    found = identifiers_differ(a, b, nullary=True)
    assert found is not None and why in found


def test_an_identifier_on_one_side_only_tells_apart_only_propositions() -> None:
    """`at_r1 ?x` against `at ?x`: the lifted name may well be the same relation."""
    assert identifiers_differ("at_r1", "located") is None
    assert identifiers_differ("at_r1", "located", nullary=True) is not None


_PSR = """(define (domain {name}) (:requirements :strips)
  (:predicates ({closed}) ({done}))
  (:action {act} :parameters ()
    :precondition (and ({done}))
    :effect (and ({closed}))))"""


def test_the_judge_refuses_propositions_about_different_objects() -> None:
    """Two breakers closed by look-alike actions: roles and structure agree, the objects
    in the names do not."""
    left = domain(_PSR.format(name="a", closed="closed_sd1", done="done_0", act="close_sd1"))
    right = domain(_PSR.format(name="b", closed="shut_sd2", done="done_0", act="close_sd2"))
    d = judge_pair(left, right, "closed_sd1", "shut_sd2")
    assert d.verdict is Verdict.SEPARATE and d.certain
    assert "names of different objects" in d.reason
    same = domain(_PSR.format(name="c", closed="shutsd1", done="done_0", act="close_sd1"))
    assert "different objects" not in judge_pair(left, same, "closed_sd1", "shutsd1").reason
