"""Look-alike operators (structural mode): names break ties between operators that structure
cannot tell apart, and mirrored shapes learned from the corpus make unnamed look-alikes no
evidence (move up / move down over one relation, get cheese / get chips)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fusion_testutil import atomic, domain

from unidomain.domains.meta import OperatorInfo
from unidomain.domains.normalize import name_key, segment
from unidomain.fusion.embeddings import HashEmbedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.judges.structural.contrasts import (
    Contrasts,
    learn_contrasts,
    marked_key,
    operator_shape,
)
from unidomain.fusion.merge import (
    _RIGHT,
    FusionConfig,
    _induced,
    _name_affinity,
    _opposed_names,
    _sources_opposed,
)
from unidomain.fusion.structure import Equivalence, equivalences
from unidomain.fusion.tree import TreeConfig, fuse_tree

_PAINT = """(:action {name} :parameters (?r - robot ?x - tile ?y - tile)
    :precondition (and (robot_at ?r ?x) {rel})
    :effect (and (painted ?y)))"""


def _painter(ident: str, ops: dict[str, str], relation: str) -> str:
    """A painter whose operators (name -> literal over `relation`) paint the next tile."""
    body = "\n  ".join(_PAINT.format(name=n, rel=rel) for n, rel in ops.items())
    return f"""(define (domain {ident}) (:requirements :strips :typing) (:types robot tile)
  (:predicates (robot_at ?r - robot ?x - tile) (painted ?x - tile) ({relation} ?a ?b - tile))
  {body})"""


def test_a_closer_name_picks_among_mirrored_partners() -> None:
    """`paint_up` on the left fits both `paint_up` and its mirror `paint_down` on the right
    (the relation read either way round); only the names say which."""
    left = domain(_painter("l", {"paint_up": "(above ?y ?x)"}, "above"))
    right = domain(
        _painter("r", {"paint_up": "(higher ?y ?x)", "paint_down": "(higher ?x ?y)"}, "higher")
    )
    lfree, rfree = frozenset({"above"}), frozenset({"higher"})
    assert equivalences(left.operators, right.operators, lfree, rfree) == []
    affinity = _name_affinity(frozenset(), False, None)
    found = equivalences(left.operators, right.operators, lfree, rfree, affinity)
    assert [(e.left, e.right) for e in found] == [("paint_up", "paint_up")]
    assert [m for m in found[0].maps if ("higher", "above", (0, 1)) in m] == list(found[0].maps)


def test_the_better_named_pair_settles_a_line_up() -> None:
    """Two operator pairs show one predicate pair with opposite argument orders: unnamed
    look-alikes (`down` / `pitched`) and a pair named alike (`paint_up` / `paint-up`)."""
    unnamed = Equivalence("down", "pitched", (((_RIGHT + "raised", "pitched", (0, 1)),),))
    named = Equivalence("paint_up", "paint-up", (((_RIGHT + "raised", "pitched", (1, 0)),),))

    def sim(_a: str, _b: str) -> float:
        return 0.5

    assert "raised" not in _induced([unnamed, named], sim)  # conflicting: dropped
    affinity = _name_affinity(frozenset(), False, None)
    found = _induced([unnamed, named], sim, affinity=affinity)
    assert found["raised"] == ("pitched", (1, 0), named)


_MOVE = """(:action {name} :parameters (?r - robot ?x - tile ?y - tile)
    :precondition (and (robot_at ?r ?x) ({rel} ?y ?x))
    :effect (and (not (robot_at ?r ?x)) (robot_at ?r ?y)))"""


def _grid(ident: str, moves: dict[str, str]) -> str:
    """A grid robot whose moves (name -> direction relation) each step to the next tile."""
    body = "\n  ".join(_MOVE.format(name=n, rel=rel) for n, rel in moves.items())
    rels = " ".join(f"({r} ?a ?b - tile)" for r in sorted(set(moves.values())))
    return f"""(define (domain {ident}) (:requirements :strips :typing) (:types robot tile)
  (:predicates (robot_at ?r - robot ?x - tile) {rels})
  {body})"""


def test_operator_shapes_ignore_names_and_argument_order() -> None:
    a = domain(_grid("a", {"up": "above"})).operators["up"]
    b = domain(_grid("b", {"struck": "lower"})).operators["struck"]
    assert operator_shape(a) == operator_shape(b)
    typed = domain(_grid("c", {"up": "above"}).replace("robot", "bot"))
    assert operator_shape(typed.operators["up"]) != operator_shape(a)


def test_mirrored_shapes_are_learned_from_antonyms_and_contrasts() -> None:
    learned = learn_contrasts(
        [
            ("g1", domain(_grid("g1", {"move_up": "above", "move_down": "below"}))),
            ("g2", domain(_grid("g2", {"struck": "under"}))),
        ]
    )
    op = domain(_grid("g2", {"struck": "under"})).operators["struck"]
    assert learned.mirror_of(op) == "down+move / move+up"
    # the names settle it when both say the same side; not when one says none
    assert learned.undecided(op, name_key("move_up"), name_key("go_up")) is None
    assert learned.undecided(op, name_key("struck"), name_key("move_up")) is not None
    assert learned.undecided(op, name_key("struck"), name_key("right")) is not None
    assert learned.digest() != learn_contrasts([]).digest()


@pytest.mark.parametrize("contrasts", [True, False])
def test_unnamed_look_alikes_stay_two(tmp_path: Path, contrasts: bool) -> None:
    """`a` moves by `struck` (another author's down), `b` by `right`: alone, structure makes
    them one. `c` moves up and down side by side, so the corpus knows moves of this shape
    come mirrored, and then only names could tell which one `struck` is."""
    leaves = [
        atomic("a", _grid("a", {"struck": "struck"})),
        atomic("b", _grid("b", {"right": "right"})),
        atomic("c", _grid("c", {"up": "above", "down": "below"})),
    ]
    fusion = FusionConfig(structural_operators=True, thesaurus=False, contrasts=contrasts)
    res = fuse_tree(leaves, tmp_path, StructuralJudge(), HashEmbedder(), TreeConfig(fusion))
    groups = {frozenset(i.sources) for i in res.root.meta.operators.values()}
    merged = any({"a/struck", "b/right"} <= g for g in groups)
    assert merged is not contrasts
    tree = json.loads((tmp_path / "tree.json").read_text())
    if contrasts:
        assert tree["mirrored_shapes"] == [
            {
                "shape": operator_shape(leaves[2].domain.operators["up"]),
                "told_apart_by": ["down / up"],
                "example": "down / up",
            }
        ]
        reasons = [
            d["reason"]
            for f in sorted((tmp_path / "nodes").glob("*/node.json"))
            for d in json.loads(f.read_text())["report"]["operator_decisions"]
        ]
        assert any("look-alike operators (down / up have this shape)" in r for r in reasons)


def test_corpus_words_split_run_together_names() -> None:
    corpus = Contrasts(words=frozenset({"unload", "plane", "sum", "y"}))
    found = corpus.splitting(["unloadplane", "sumy", "plane"])
    assert found == {"unload", "plane", "sum", "y"}
    assert segment("sumy", ["sum", "y"]) == ["sum", "y"]
    assert segment("sumy", ["sum"]) == ["sumy"]  # a letter only where the vocabulary has it


def test_antonyms_a_phrase_absorbed_still_oppose() -> None:
    assert name_key("put_down").concepts == {"place"}
    assert marked_key("put_down", frozenset()).concepts == {"place", "down"}
    assert _opposed_names("put_up", "put_down", frozenset(), False, None) is None
    opposed = _opposed_names("put_up", "put_down", frozenset(), False, Contrasts())
    assert opposed == "antonym operator names (put_up vs put_down, as written)"


def test_operators_merged_from_opposed_names_stay_two() -> None:
    up = OperatorInfo(None, ["a/base_up", "b/baseraised"])
    down = OperatorInfo(None, ["c/basefolded", "d/base_down"])
    also_up = OperatorInfo(None, ["e/base-up", "f/basepitched"])
    told = Contrasts()
    assert _sources_opposed(up, down, frozenset(), False, told) is not None
    assert _sources_opposed(up, also_up, frozenset(), False, told) is None
