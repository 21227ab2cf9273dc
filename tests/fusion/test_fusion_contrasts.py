"""Concepts the demonstrations tell apart (contrasts.py): look-alike actions side by side in
one demonstration keep their look-alike predicates apart everywhere in the tree."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fusion_testutil import atomic, domain

from unidomain.domains.atomic import AtomicDomain
from unidomain.domains.normalize import name_key
from unidomain.fusion.embeddings import HashEmbedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.judges.structural.contrasts import (
    Contrasts,
    domain_contrasts,
    learn_contrasts,
)
from unidomain.fusion.merge import FusionConfig
from unidomain.fusion.tree import TreeConfig, fuse_tree

_SAMPLE = """(:action sample_{x} :parameters (?r - rover ?w - waypoint)
    :precondition (and (at ?r ?w) ({at_x} ?w))
    :effect (and (not ({at_x} ?w)) ({have_x} ?r ?w)))"""


def _rover(ident: str, kinds: dict[str, tuple[str, str]]) -> str:
    """A rover domain sampling each kind x with predicates (at_x, have_x) named as given."""
    preds = "".join(
        f"({a} ?w - waypoint) ({h} ?r - rover ?w - waypoint)" for a, h in kinds.values()
    )
    ops = "\n  ".join(_SAMPLE.format(x=x, at_x=a, have_x=h) for x, (a, h) in kinds.items())
    return f"""(define (domain {ident}) (:requirements :strips :typing)
  (:types rover waypoint)
  (:predicates (at ?r - rover ?w - waypoint) {preds})
  {ops})"""


SOIL = ("at_soil_sample", "have_soil_analysis")
ROCK = ("at_rock_sample", "have_rock_analysis")


def test_look_alike_actions_side_by_side_teach_their_concepts() -> None:
    dom = domain(_rover("c", {"soil": SOIL, "rock": ROCK}))
    learned = domain_contrasts("c", dom)
    assert set(learned) == {frozenset({"soil", "rock"})}
    assert "sample_rock / sample_soil in c" in learned[frozenset({"soil", "rock"})]


@pytest.mark.parametrize(
    "text",
    [
        # the predicates alone: a domain may call one thing a truck here and a van there
        """(define (domain d) (:requirements :strips)
          (:predicates (at_soil_sample ?w) (at_rock_sample ?w)))""",
        # antonyms are known already
        """(define (domain d) (:requirements :strips) (:predicates (left_of ?w) (right_of ?w))
          (:action go_left :parameters (?w) :precondition (left_of ?w) :effect (not (left_of ?w)))
          (:action go_right :parameters (?w) :precondition (right_of ?w)
            :effect (not (right_of ?w))))""",
    ],
)
def test_names_alone_teach_nothing(text: str) -> None:
    assert domain_contrasts("d", domain(text)) == {}


def test_one_word_look_alike_actions_teach_their_names() -> None:
    """`pitched` / `folded` (another author's up / down) share no word; that they coincide
    structurally in one domain is what makes them two."""
    text = """(define (domain d) (:requirements :strips :typing) (:types f)
      (:predicates (at ?f - f) (over ?a - f ?b - f))
      (:action pitched :parameters (?a - f ?b - f)
        :precondition (and (at ?a) (over ?b ?a)) :effect (and (not (at ?a)) (at ?b)))
      (:action folded :parameters (?a - f ?b - f)
        :precondition (and (at ?a) (over ?a ?b)) :effect (and (not (at ?a)) (at ?b))))"""
    learned = domain_contrasts("d", domain(text))
    assert learned == {frozenset({"pitch", "fold"}): "folded / pitched in d"}


def test_a_learned_contrast_tells_names_apart_in_any_spelling() -> None:
    learned = learn_contrasts([("c", domain(_rover("c", {"soil": SOIL, "rock": ROCK})))])
    seen = learned.between(name_key("located_at_soil_sample"), name_key("atRockSample"))
    assert seen is not None and seen.startswith("soil / rock: sample_rock / sample_soil in c")
    assert learned.between(name_key("at_soil_sample"), name_key("at-soil-sample")) is None
    assert learned.digest() != Contrasts().digest() and not Contrasts()


def _digest(leaves: list[AtomicDomain]) -> str:
    return learn_contrasts((a.id, a.domain) for a in leaves).digest()


@pytest.mark.parametrize("contrasts", [True, False])
def test_a_third_demonstration_keeps_soil_and_rock_apart(tmp_path: Path, contrasts: bool) -> None:
    """`a` samples soil only, `b` rock only (named its own way): their actions coincide and,
    alone, would make soil and rock one. `c` samples both side by side."""
    leaves = [
        atomic("a", _rover("a", {"soil": SOIL})),
        atomic("b", _rover("b", {"rock": ("rock_sample_at", "got_rock_analysis")})),
        atomic("c", _rover("c", {"soil": SOIL, "rock": ROCK})),
    ]
    fusion = FusionConfig(structural_operators=True, thesaurus=False, contrasts=contrasts)
    cfg = TreeConfig(fusion, smoke_test=False)
    res = fuse_tree(leaves, tmp_path, StructuralJudge(), HashEmbedder(), cfg)
    groups = {frozenset(i.sources) for i in res.root.meta.predicates.values()}
    soil_with_rock = any({"a/at_soil_sample", "b/rock_sample_at"} <= g for g in groups)
    assert soil_with_rock is not contrasts
    tree = json.loads((tmp_path / "tree.json").read_text())
    assert ("contrasts" in tree) is contrasts
    if contrasts:
        assert tree["contrasts"] == [
            {"concepts": "rock / soil", "example": "sample_rock / sample_soil in c"}
        ]
        assert tree["config"]["fusion"]["contrasts"] == _digest(leaves)
