"""Refinements in structural mode: a longer name that adds a type or state word is another
predicate unless a role agrees (`cart_pos` is not `object_pos`, `resting_on` is `on`)."""

from __future__ import annotations

from typing import ClassVar

import pytest
from fusion_testutil import atomic, domain, judge_pair

from unidomain.embeddings import make_embedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.pair import fuse_pair
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import leaf_of


def _one(pred: str, types: str = "", op: str = "") -> str:
    return f"""(define (domain d) (:requirements :strips :typing)
  (:types {types})
  (:predicates {pred})
  {op})"""


@pytest.mark.parametrize(
    ("left", "right", "types"),
    [
        # cart is a type of cart_pos's own; object_pos is about any object
        (
            "(cart_pos ?c - cart ?x - xc)",
            "(object_pos ?o - object ?x - xc)",
            "cart xc",
        ),
        # empty has an opposite (full): an empty level is another fact than a level
        (
            "(shaker_empty_level ?s - shaker ?l - level)",
            "(shaker_level ?s - shaker ?l - level)",
            "shaker level",
        ),
        # resting adds nothing that changes the meaning
        ("(resting_on ?a - block ?b - block)", "(on ?a - block ?b - block)", "block"),
        # pot is a type of both: the name says no more than the types
        ("(lid_on_pot ?l - lid ?p - pot)", "(on_pot ?l - lid ?p - pot)", "lid pot"),
    ],
)
def test_one_name_refining_the_other_merges(left: str, right: str, types: str) -> None:
    lname, rname = left[1:].split()[0], right[1:].split()[0]
    ld, rd = domain(_one(left, types)), domain(_one(right, types))
    d = judge_pair(ld, rd, lname, rname)
    assert d.merge and "one name refines the other" in d.reason, d.reason


_LEVELS = """(define (domain {d}) (:requirements :strips :typing)
  (:types level)
  (:predicates (at ?l - level) (above ?a - level ?b - level) (spring ?l - level))
  (:action hop :parameters (?f - level ?t - level)
    :precondition (and (at ?f) (spring ?f) (above ?t ?f)) :effect (and (not (at ?f)) (at ?t)))
  (:action {name} :parameters (?f - level ?t - level)
    :precondition (and (at ?f) ({rel})) :effect (and (not (at ?f)) (at ?t))))"""


_HAS = """(define (domain {d}) (:requirements :strips :typing)
  (:types robot color)
  (:predicates ({p} ?r - robot ?c - color)))"""


_HOLD = """(define (domain {d}) (:requirements :strips :typing)
  (:types robot color)
  (:predicates ({p} ?r - robot ?c - color) (ready ?r - robot))
  (:action {op} :parameters (?r - robot ?c - color)
    :precondition (ready ?r) :effect ({effect})))"""


class _WordEmbedder:
    """Vectors chosen per word (names are the first word of an embedded text): `undo` is
    close to `vacant` and far from `open`, as sentence embeddings put them."""

    model_id = "words-test"
    VECTORS: ClassVar[dict[str, tuple[float, float, float]]] = {
        "open": (1.0, 0.0, 0.0),
        "undo": (0.3, 0.95, 0.0),
        "vacant": (0.0, 1.0, 0.0),
    }

    def embed(self, texts: list[str]):  # type: ignore[no-untyped-def]
        import numpy as np

        rows = []
        for t in texts:
            word = t.split()[0]
            rows.append(self.VECTORS.get(word, (0.0, 0.0, 1.0)))
        out = np.array(rows, dtype=np.float32)
        return out / np.linalg.norm(out, axis=1, keepdims=True)


MOVE_CAR = """(define (domain {d}) (:requirements :strips :typing)
  (:types car)
  (:predicates ({p} ?c - car) (parked ?c - car))
  (:action move_car :parameters (?c - car)
    :precondition (parked ?c) :effect {effect}){extra})"""


@pytest.mark.parametrize(
    ("right_name", "second", "merges"),
    [("at_curb", False, True), ("by_kerb", False, False), ("at_curb", True, False)],
)
def test_one_role_conflict_does_not_refuse_names_that_say_the_same(
    right_name: str, second: bool, merges: bool
) -> None:
    """One verb covers mirrored actions: moving a car to the curb adds `at_curb`, moving it
    off deletes it, so two demonstrations with one each look opposite. Against one name
    that is one conflict and no refusal; two conflicts, or names that differ, still refuse."""
    left = domain(MOVE_CAR.format(d="a", p="at_curb", effect="(at_curb ?c)", extra=""))
    extra = """
  (:action park_car :parameters (?c - car) :precondition (parked ?c)
    :effect (and (not (parked ?c)) ({p} ?c)))"""
    right = domain(
        MOVE_CAR.format(
            d="b",
            p=right_name,
            effect=f"(not ({right_name} ?c))",
            extra=extra.format(p=right_name) if second else "",
        )
    )
    if second:  # the left parks onto the curb: a second skill whose roles are opposite
        left = domain(
            MOVE_CAR.format(
                d="a",
                p="at_curb",
                effect="(at_curb ?c)",
                extra=extra.format(p="at_curb").replace("(at_curb ?c)))", "(not (at_curb ?c))))"),
            )
        )
    d = judge_pair(left, right, "at_curb", right_name)
    assert d.merge is merges, d.reason
    if merges:
        assert not d.certain and "1 role conflicts" in d.reason


def test_untyped_predicates_merged_by_name_keep_their_declared_order() -> None:
    """`(loose ?x ?y)` is declared untyped on both sides; one side's operators use it for a
    nut and a hub, the other's for a hub and a nut. The name merge keeps the declared order."""
    left = """(define (domain a) (:requirements :strips :typing) (:types nut hub)
  (:predicates (loose ?x ?y) (have ?x))
  (:action loosen :parameters (?n - nut ?h - hub)
    :precondition (have ?n) :effect (loose ?n ?h)))"""
    right = """(define (domain b) (:requirements :strips :typing) (:types nut hub)
  (:predicates (loose ?x ?y) (done ?x))
  (:action check :parameters (?h - hub ?n - nut)
    :precondition (loose ?h ?n) :effect (done ?h)))"""
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig()
    node, _ = fuse_pair(
        leaf_of(atomic("a", left)), leaf_of(atomic("b", right)), judge, emb, cfg, "n"
    )
    assert node.renames["a"]["loose"].order == (0, 1)
    assert node.renames["b"]["loose"].order == (0, 1)
    check = node.domain.operators["check"]
    assert all(lit.args == ("?h", "?n") for lit in check.precondition if lit.predicate == "loose")
