"""Renaming by structure, argument permutation, operator names, contradictory unions."""

from __future__ import annotations

from fusion_testutil import atomic, domain

from unidomain.domains.fused import Rename, rename_operator
from unidomain.embeddings import HashEmbedder
from unidomain.fusion.judges import (
    Decision,
    OperatorQuestion,
    PredicateQuestion,
    StructuralJudge,
    Verdict,
)
from unidomain.fusion.pair import fuse_pair
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import leaf_of
from unidomain.fusion.verify import structural_problems
from unidomain.pddl.model import Atom
from unidomain.pddl.writer import write_domain

ON_OPEN = """(define (domain a) (:requirements :strips)
  (:predicates (on ?x ?y) (open_drawer ?d) (on_top ?x))
  (:action open_drawer :parameters (?d ?x ?y)
    :precondition (and (on ?x ?y) (on_top ?x))
    :effect (and (open_drawer ?d) (not (on ?x ?y)))))"""


def test_rename_is_structural_not_textual() -> None:
    op = domain(ON_OPEN).operators["open_drawer"]
    renamed = rename_operator(op, {"on": Rename("stacked", (1, 0))})
    preds = {lit.predicate for lit in renamed.literals()}
    assert preds == {"stacked", "open_drawer", "on_top"}  # `on` never touches open_drawer/on_top
    assert Atom("stacked", ("?y", "?x")) in {lit.atom for lit in renamed.precondition}
    assert renamed.name == "open_drawer"


def test_rename_composition() -> None:
    first, second = Rename("b", (1, 0, 2)), Rename("c", (2, 0, 1))
    atom = Atom("a", ("x", "y", "z"))
    assert first.then(second).apply(atom) == second.apply(first.apply(atom))


STACK_A = """(define (domain sa) (:requirements :strips :typing) (:types block)
  (:predicates (holding ?b - block) (hand_free) (on ?x ?y - block))
  (:action stack :parameters (?top ?bottom - block)
    :precondition (and (holding ?top))
    :effect (and (on ?top ?bottom) (hand_free) (not (holding ?top)))))"""
STACK_B = """(define (domain sb) (:requirements :strips :typing) (:types block)
  (:predicates (grasping ?b - block) (handempty) (supports ?lower ?upper - block))
  (:action put_on :parameters (?u ?l - block)
    :precondition (and (grasping ?u))
    :effect (and (supports ?l ?u) (handempty) (not (grasping ?u)))))"""


class _MergeThese:
    """A judge that merges exactly the listed pairs (with the given argument orders)."""

    name = "scripted"

    def __init__(self, preds: dict[tuple[str, str], tuple[int, ...]], ops: set[tuple[str, str]]):
        self.preds, self.ops = preds, ops

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        order = self.preds.get((q.left.name, q.right.name))
        if order is None:
            return Decision(Verdict.SEPARATE, True, self.name, "not listed")
        return Decision(Verdict.MERGE, True, self.name, "listed", q.left.name, order)

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        if (q.left.name, q.right.name) in self.ops:
            return Decision(Verdict.MERGE, True, self.name, "listed", q.left.name)
        return Decision(Verdict.SEPARATE, True, self.name, "not listed")


def test_argument_permutation_through_the_whole_merge() -> None:
    left, right = leaf_of(atomic("sa", STACK_A)), leaf_of(atomic("sb", STACK_B))
    judge = _MergeThese(
        {("holding", "grasping"): (0,), ("hand_free", "handempty"): (), ("on", "supports"): (1, 0)},
        {("stack", "put_on")},
    )
    fused, _ = fuse_pair(left, right, judge, HashEmbedder(), FusionConfig(), "m")
    assert set(fused.domain.predicates) == {"holding", "hand_free", "on"}
    op = fused.domain.operators["stack"]
    # (supports ?l ?u) became (on ?u ?l), and ?u/?l were aligned to ?top/?bottom.
    assert {str(lit) for lit in op.effect} == {
        "(on ?top ?bottom)",
        "(hand_free)",
        "(not (holding ?top))",
    }
    assert len(op.parameters) == 2 and "put_on" not in fused.domain.operators
    assert fused.renames["sb"]["supports"] == Rename("on", (1, 0))
    assert not structural_problems(fused, [left, right])


def test_structural_judge_finds_the_permutation_itself() -> None:
    left, right = leaf_of(atomic("sa", STACK_A)), leaf_of(atomic("sb", STACK_B))
    fused, _ = fuse_pair(left, right, StructuralJudge(), HashEmbedder(), FusionConfig(), "m")
    # 'supports' shares no word with 'on': kept apart (no merge by similarity alone) ...
    assert "supports" in fused.domain.predicates
    # ... while the synonyms merged and the operators stayed distinct and complete.
    assert {"holding", "hand_free"} <= set(fused.domain.predicates)
    assert set(fused.domain.operators) == {"stack", "put_on"}


SAME_NAME_A = """(define (domain x) (:requirements :strips)
  (:predicates (on_table ?o) (holding ?o) (hand_free))
  (:action pick_up :parameters (?o) :precondition (and (on_table ?o) (hand_free))
    :effect (and (holding ?o) (not (on_table ?o)) (not (hand_free)))))"""
SAME_NAME_B = """(define (domain y) (:requirements :strips)
  (:predicates (in_drawer ?o ?d) (holding ?o) (hand_free))
  (:action pick_up :parameters (?o ?d) :precondition (and (in_drawer ?o ?d) (hand_free))
    :effect (and (holding ?o) (not (in_drawer ?o ?d)) (not (hand_free)))))"""


def test_same_name_operators_never_overwrite_each_other() -> None:
    left, right = leaf_of(atomic("x", SAME_NAME_A)), leaf_of(atomic("y", SAME_NAME_B))
    fused, _ = fuse_pair(left, right, StructuralJudge(), HashEmbedder(), FusionConfig(), "m")
    ops = fused.domain.operators
    assert set(ops) == {"pick_up", "pick_up_2"}
    assert {lit.predicate for lit in ops["pick_up"].precondition} == {"on_table", "hand_free"}
    assert {lit.predicate for lit in ops["pick_up_2"].precondition} == {"in_drawer", "hand_free"}
    assert fused.meta.operators["pick_up_2"].sources == ["y/pick_up"]
    assert not structural_problems(fused, [left, right])


CONTRA_A = """(define (domain ca) (:requirements :strips :negative-preconditions)
  (:predicates (door_open ?d) (locked ?d))
  (:action open_door :parameters (?d) :precondition (and (not (locked ?d)))
    :effect (and (door_open ?d))))"""
CONTRA_B = """(define (domain cb) (:requirements :strips)
  (:predicates (door_open ?d) (locked ?d))
  (:action open_door :parameters (?d) :precondition (and (locked ?d))
    :effect (and (door_open ?d))))"""


def test_self_contradictory_union_is_rejected_and_reported() -> None:
    left, right = leaf_of(atomic("ca", CONTRA_A)), leaf_of(atomic("cb", CONTRA_B))
    # The structural judge keeps `locked` apart (required negated on one side, positive on the
    # other under the same skill), so no contradiction arises:
    fused, report = fuse_pair(left, right, StructuralJudge(), HashEmbedder(), FusionConfig(), "m")
    assert "locked_2" in fused.domain.predicates and not report.rejected_unions
    # A judge that merges everything (as an LLM might) makes the union contradictory:
    judge = _MergeThese(
        {("door_open", "door_open"): (0,), ("locked", "locked"): (0,)}, {("open_door", "open_door")}
    )
    fused, report = fuse_pair(left, right, judge, HashEmbedder(), FusionConfig(), "m")
    assert report.rejected_unions and report.merged_operators == 0
    rej = report.rejected_unions[0]
    assert rej["left"] == "open_door" and "(locked ?d)" in rej["contradictions"][0]
    assert set(fused.domain.operators) == {"open_door", "open_door_2"}
    text = write_domain(fused.domain)
    assert text.count("(:action") == 2
    for op in fused.domain.operators.values():
        pos = {lit.atom for lit in op.precondition if lit.positive}
        neg = {lit.atom for lit in op.precondition if not lit.positive}
        assert not pos & neg


LARGE_PICK = """(define (domain d) (:requirements :strips :typing)
  (:types xc yc xrel yrel robot cart item)
  (:predicates (base-pos ?r - robot ?x - xc ?y - yc) (cart-pos ?c - cart ?x - xc ?y - yc)
    (sum-x ?x - xc ?d - xrel ?s - xc) (sum-y ?y - yc ?d - yrel ?s - yc)
    (rel ?r - robot ?dx - xrel ?dy - yrel) (on-cart ?o - item ?c - cart)
    (holding ?r - robot ?o - item) (free ?r - robot))
  (:action get :parameters (PARAMS)
    :precondition (and (base-pos ?r ?x ?y) (rel ?r ?gx ?gy) (sum-x ?x ?gx ?cx)
      (sum-y ?y ?gy ?cy) (cart-pos ?c ?cx ?cy) (on-cart ?o ?c) (free ?r))
    :effect (and (holding ?r ?o) (not (free ?r)) (not (on-cart ?o ?c)))))"""


def test_large_operators_are_aligned_by_their_atoms_not_by_position() -> None:
    """Nine parameters, four of two coordinate types (tidybot's get-from-cart), listed in
    another order and named otherwise on the right: pairing them by position puts the
    robot's x on the cart's x, and the union would require every position atom twice."""
    import re

    from unidomain.fusion.operators import align, mapped, union

    params = (
        "?r - robot ?x - xc ?y - yc ?gx - xrel ?gy - yrel ?o - item ?c - cart ?cx - xc ?cy - yc"
    )
    shuffled = (
        "?cx - xc ?o - item ?y - yc ?cy - yc ?x - xc ?gx - xrel ?gy - yrel ?r - robot ?c - cart"
    )
    left = domain(LARGE_PICK.replace("PARAMS", params)).operators["get"]
    # names that cannot help: ?x becomes ?v_x, and so on
    right_text = re.sub(r"\?(\w+)", r"?v_\1", LARGE_PICK.replace("PARAMS", shuffled))
    right = domain(right_text).operators["get"]

    def same(a: str, b: str) -> str | None:
        return a if a == b else None

    al = align(left, right, same)
    assert al.mapping() == {f"?v_{p.name[1:]}": p.name for p in left.parameters}
    assert al.shared == len(left.precondition) + len(left.effect)
    merged, flaws = union(left, mapped(right, al, left), "get", same)
    assert flaws == []
    assert (merged.precondition, merged.effect) == (left.precondition, left.effect)


_POUR = """(define (domain {d}) (:requirements :strips :typing) (:types shaker liquid)
  (:predicates (in ?l - liquid ?s - shaker) (held ?l - liquid) (used ?s - shaker)
               (clean ?s - shaker))
  (:action {name} :parameters (?l - liquid ?s - shaker)
    :precondition (and (held ?l) {pre})
    :effect (and (in ?l ?s) (not (held ?l)) {effect})))"""


def _operators_after(left: str, right: str) -> tuple[int, list[dict[str, object]]]:
    """Operators of the fused domain and the operator decisions (every pair a candidate)."""
    cfg = FusionConfig(tau_operators=-1.0)
    fused, report = fuse_pair(
        leaf_of(atomic("a", left)), leaf_of(atomic("b", right)), StructuralJudge(),
        HashEmbedder(), cfg, "n",
    )  # fmt: skip
    return len(fused.domain.operators), report.operator_decisions


def test_operators_whose_effects_only_contain_each_other_stay_two() -> None:
    """Pouring into a clean shaker also dirties it; pouring into a used one does not: the
    structural judge would merge them (same skill, one's effects contain the other's)."""
    left = _POUR.format(d="a", name="pour", pre="(clean ?s)", effect="(used ?s) (not (clean ?s))")
    right = _POUR.format(d="b", name="pour", pre="(used ?s)", effect="")
    n, decisions = _operators_after(left, right)
    assert n == 2
    (d,) = [x for x in decisions if x["left"] == "pour" and x["right"] == "pour"]
    assert d["verdict"] == "separate" and d["judge"] == "structure"
    assert str(d["reason"]).startswith("effects differ (structural: same skill (pour)")


def test_equal_effects_merge_only_when_preconditions_or_skills_confirm() -> None:
    """Identical effects under one skill merge with certainty whatever the preconditions;
    under two skills with different preconditions they stay two, and with the same
    preconditions they merge."""
    same_skill = _POUR.format(d="b", name="pour", pre="(used ?s)", effect="")
    other_skill = _POUR.format(d="b", name="push", pre="(used ?s)", effect="")
    left = _POUR.format(d="a", name="pour", pre="(clean ?s)", effect="")
    assert _operators_after(left, same_skill)[0] == 1
    n, decisions = _operators_after(left, other_skill)
    assert n == 2
    (d,) = [x for x in decisions if x["right"] == "push"]
    assert "preconditions differ and the skills do not confirm" in str(d["reason"])
    alike = _POUR.format(d="b", name="push", pre="(clean ?s)", effect="")
    assert _operators_after(left, alike)[0] == 1
