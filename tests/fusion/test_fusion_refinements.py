"""Refinements in structural mode: a longer name that adds a type or state word is another
predicate unless a role agrees (`cart_pos` is not `object_pos`, `resting_on` is `on`)."""

from __future__ import annotations

from typing import ClassVar

import pytest
from fusion_testutil import atomic, domain, judge_pair

from unidomain.fusion.embeddings import make_embedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.merge import FusionConfig, fuse_pair
from unidomain.fusion.tree import leaf_of


def _one(pred: str, types: str = "", op: str = "") -> str:
    return f"""(define (domain d) (:requirements :strips :typing)
  (:types {types})
  (:predicates {pred})
  {op})"""


@pytest.mark.parametrize(
    ("left", "right", "types", "strict_merges", "why"),
    [
        # cart is a type of cart_pos's own; object_pos is about any object
        (
            "(cart_pos ?c - cart ?x - xc)",
            "(object_pos ?o - object ?x - xc)",
            "cart xc",
            False,
            "a type of its own (cart)",
        ),
        # empty has an opposite (full): an empty level is another fact than a level
        (
            "(shaker_empty_level ?s - shaker ?l - level)",
            "(shaker_level ?s - shaker ?l - level)",
            "shaker level",
            False,
            "a state word (free)",
        ),
        # resting adds nothing that changes the meaning
        ("(resting_on ?a - block ?b - block)", "(on ?a - block ?b - block)", "block", True, ""),
        # pot is a type of both: the name says no more than the types
        ("(lid_on_pot ?l - lid ?p - pot)", "(on_pot ?l - lid ?p - pot)", "lid pot", True, ""),
    ],
)
def test_refinements_by_a_type_or_state_word_need_an_agreeing_role(
    left: str, right: str, types: str, strict_merges: bool, why: str
) -> None:
    lname, rname = left[1:].split()[0], right[1:].split()[0]
    ld, rd = domain(_one(left, types)), domain(_one(right, types))
    assert judge_pair(ld, rd, lname, rname).merge  # default mode keeps its rule
    d = judge_pair(ld, rd, lname, rname, strict=True)
    assert d.merge is strict_merges
    assert why in d.reason


@pytest.mark.parametrize(("effect", "merges"), [("(not ({p} ?c ?x))", True), ("", False)])
def test_agreeing_roles_let_a_typed_refinement_merge(effect: str, merges: bool) -> None:
    """Picking up requires the position and deletes it on both sides: two roles agree. One
    agreeing role (the precondition alone) is not enough."""
    op = """(:action pick_up :parameters (?c - {t} ?x - xc)
    :precondition ({p} ?c ?x) :effect (and EFFECT (held ?c)))""".replace("EFFECT", effect)
    ld = domain(
        _one(
            "(cart_pos ?c - cart ?x - xc) (held ?c - cart)",
            "cart xc",
            op.format(t="cart", p="cart_pos"),
        )
    )
    rd = domain(
        _one(
            "(object_pos ?o - object ?x - xc) (held ?o - object)",
            "cart xc",
            op.format(t="object", p="object_pos"),
        )
    )
    d = judge_pair(ld, rd, "cart_pos", "object_pos", strict=True)
    assert d.merge is merges, d.reason


_LEVELS = """(define (domain {d}) (:requirements :strips :typing)
  (:types level)
  (:predicates (at ?l - level) (above ?a - level ?b - level) (spring ?l - level))
  (:action hop :parameters (?f - level ?t - level)
    :precondition (and (at ?f) (spring ?f) (above ?t ?f)) :effect (and (not (at ?f)) (at ?t)))
  (:action {name} :parameters (?f - level ?t - level)
    :precondition (and (at ?f) ({rel})) :effect (and (not (at ?f)) (at ?t))))"""


def test_one_mirrored_pair_does_not_turn_a_merged_relation_around() -> None:
    """Both sides write `above` alike. `climb` of one side and `descend` of the other look
    alike once `above` is turned around, but `hop` / `hop` shows it lined up as merged: the
    relation stays as it is, the hops become one and climbing stays apart from descending."""
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(structural_operators=True, thesaurus=False)
    a = leaf_of(atomic("a", _LEVELS.format(d="a", name="climb", rel="above ?t ?f")))
    b = leaf_of(atomic("b", _LEVELS.format(d="b", name="descend", rel="above ?f ?t")))
    node, report = fuse_pair(a, b, judge, emb, cfg, "n")
    assert node.renames["a"]["above"] == node.renames["b"]["above"]
    ops = sorted(sorted(i.sources) for i in node.meta.operators.values())
    assert ops == [["a/climb"], ["a/hop", "b/hop"], ["b/descend"]]
    assert not [d for d in report.predicate_decisions if "line the arguments up" in d["reason"]]


_HAS = """(define (domain {d}) (:requirements :strips :typing)
  (:types robot color)
  (:predicates ({p} ?r - robot ?c - color)))"""


@pytest.mark.parametrize(("below", "merges"), [(["l/agent_has", "x/robot_has"], True), ([], False)])
def test_groups_that_share_a_name_below_are_judged_by_it(below: list[str], merges: bool) -> None:
    """Left named its group `agent_has` after one member; another member was `robot_has`,
    the right side's name. By their current names the thesaurus tells robot from agent."""
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(structural_operators=True)
    left = leaf_of(atomic("l", _HAS.format(d="l", p="agent_has")))
    if below:
        left.meta.predicates["agent_has"].sources = below
    right = leaf_of(atomic("r", _HAS.format(d="r", p="robot_has")))
    node, report = fuse_pair(left, right, judge, emb, cfg, "n")
    assert (len(node.domain.predicates) == 1) is merges
    (d,) = [d for d in report.predicate_decisions if d["right"] == "robot_has"]
    assert d["verdict"] == ("merge" if merges else "separate")
    assert ("as named below (robot_has / robot_has)" in d["reason"]) is merges


_HOLD = """(define (domain {d}) (:requirements :strips :typing)
  (:types robot color)
  (:predicates ({p} ?r - robot ?c - color) (ready ?r - robot))
  (:action {op} :parameters (?r - robot ?c - color)
    :precondition (ready ?r) :effect ({effect})))"""


@pytest.mark.parametrize(("below", "merges"), [(["x/robot_has"], True), ([], False)])
def test_copies_inside_a_node_named_alike_below_merge(below: list[str], merges: bool) -> None:
    """Inside one node, `agent_has` (one of its demonstrations wrote `robot_has`) and
    `robot-has` come from disjoint demonstrations and no operators show them one: the name
    they share below does."""
    from unidomain.fusion.merge import NodeReport, TypeSystem, self_merge

    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(structural_operators=True)
    a = leaf_of(
        atomic("a", _HOLD.format(d="a", p="agent_has", op="take", effect="agent_has ?r ?c"))
    )
    b = leaf_of(
        atomic("b", _HOLD.format(d="b", p="robot-has", op="drop", effect="not (robot-has ?r ?c)"))
    )
    node, _ = fuse_pair(a, b, judge, emb, cfg, "n")
    assert {"agent_has", "robot-has"} <= set(node.domain.predicates)
    node.meta.predicates["agent_has"].sources += below
    report = NodeReport()
    merged = self_merge(node, TypeSystem(node.domain.types), report, None, cfg)
    assert ("robot-has" not in merged.domain.predicates) is merges
    assert merged.renames["b"]["robot-has"].name == ("agent_has" if merges else "robot-has")
    named = [d for d in report.predicate_decisions if "named alike below" in d["reason"]]
    assert len(named) == int(merges)


@pytest.mark.parametrize(("second", "merges"), [("robot", False), ("color", True)])
def test_static_relations_named_alike_below_are_left_to_structure(
    second: str, merges: bool
) -> None:
    """Static relations (never in an effect) whose arguments could trade places are not
    merged inside a node by a shared name: their copies are as often converses and mirrors
    (`right` / `left of` read both ways). When the types fix the order (a robot has a
    colour), the copies are one fluent these demonstrations happen never to change."""
    from unidomain.fusion.merge import NodeReport, TypeSystem, self_merge

    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(structural_operators=True)
    text = """(define (domain {d}) (:requirements :strips :typing)
  (:types robot color)
  (:predicates ({p} ?r - robot ?c - SECOND) (ready ?r - robot))
  (:action {op} :parameters (?r - robot ?c - SECOND)
    :precondition (and ({p} ?r ?c) (not (= ?r ?c))) :effect {effect}))""".replace(
        "SECOND", second
    )  # the equality is static too, and declared nowhere
    a = leaf_of(atomic("a", text.format(d="a", p="agent_has", op="take", effect="(ready ?r)")))
    b = leaf_of(
        atomic("b", text.format(d="b", p="robot-has", op="drop", effect="(not (ready ?r))"))
    )
    node, _ = fuse_pair(a, b, judge, emb, cfg, "n")
    assert {"agent_has", "robot-has"} <= set(node.domain.predicates)
    node.meta.predicates["agent_has"].sources += ["x/robot_has"]
    report = NodeReport()
    kept = self_merge(node, TypeSystem(node.domain.types), report, None, cfg)
    assert ({"agent_has", "robot-has"} <= set(kept.domain.predicates)) is not merges
    named = [d for d in report.predicate_decisions if "named alike below" in d["reason"]]
    assert len(named) == int(merges)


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


@pytest.mark.parametrize(("vacant_type", "merges"), [("hub", True), ("box", False)])
def test_a_closer_name_vetoes_only_a_rival_used_with_the_same_kinds(
    vacant_type: str, merges: bool
) -> None:
    """`undo` (untyped, another author's word for open) shares no concept with `open`;
    equivalent operators (fetch / bring) show them one. A name closer to `undo` (`vacant`) vetoes
    that only when it could stand for the same objects: used with hubs, never boxes, it
    cannot be what `undo` says of a box. (Inside the node the two merge either way.) Fetching
    changes `open` here: static predicates with unrelated names are never shown one by their
    operators alone."""
    base = """(define (domain {d}) (:requirements :strips :typing)
  (:types box hub thing)
  (:predicates ({p} ?x) (vacant ?x) (in ?t ?x) (have ?t))
  (:action fetch :parameters (?t - thing ?b - box)
    :precondition (and (in ?t ?b) ({p} ?b))
    :effect (and (have ?t) (not (in ?t ?b)) (not ({p} ?b)))){extra})"""
    extra = """
  (:action mount :parameters (?t - thing ?h - VT)
    :precondition (and (have ?t) (vacant ?h)) :effect (and (not (have ?t)) (not (vacant ?h))))"""
    a = leaf_of(atomic("a", base.format(d="a", p="open", extra=extra.replace("VT", vacant_type))))
    right = base.format(d="b", p="undo", extra="").replace(" (vacant ?x)", "")
    b = leaf_of(atomic("b", right.replace("fetch", "bring")))
    cfg = FusionConfig(structural_operators=True)
    _, report = fuse_pair(a, b, StructuralJudge(), _WordEmbedder(), cfg, "n")  # type: ignore[arg-type]
    reasons = [d["reason"] for d in report.predicate_decisions if d["right"] == "undo"]
    shown = "equivalent operators fetch / bring use them in the same places"
    assert (shown in reasons) is merges
    assert any("undo is closer to vacant" in r for r in reasons) is not merges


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


@pytest.mark.parametrize("structural", [True, False])
def test_untyped_predicates_are_lined_up_by_the_types_their_operators_use(
    structural: bool,
) -> None:
    """`(loose ?x ?y)` is declared untyped on both sides; one side's operators use it for a
    nut and a hub, the other's for a hub and a nut. No operator pair shows the line-up, so
    the name merge reads the arguments in the order the operators' types fit (structural
    mode; the default mode keeps the declared order)."""
    left = """(define (domain a) (:requirements :strips :typing) (:types nut hub)
  (:predicates (loose ?x ?y) (have ?x))
  (:action loosen :parameters (?n - nut ?h - hub)
    :precondition (have ?n) :effect (loose ?n ?h)))"""
    right = """(define (domain b) (:requirements :strips :typing) (:types nut hub)
  (:predicates (loose ?x ?y) (done ?x))
  (:action check :parameters (?h - hub ?n - nut)
    :precondition (loose ?h ?n) :effect (done ?h)))"""
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(structural_operators=structural)
    node, _ = fuse_pair(
        leaf_of(atomic("a", left)), leaf_of(atomic("b", right)), judge, emb, cfg, "n"
    )
    assert node.renames["a"]["loose"].order == (0, 1)
    assert node.renames["b"]["loose"].order == ((1, 0) if structural else (0, 1))
    check = node.domain.operators["check"]
    assert (
        check.precondition == {lit for lit in check.precondition if lit.args == ("?n", "?h")}
    ) is structural
