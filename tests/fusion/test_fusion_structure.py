"""Operators by structure: equivalence up to renaming, look-alikes refused, the fixpoint."""

from __future__ import annotations

from pathlib import Path

import pytest
from fusion_testutil import atomic, domain

from unidomain.fusion.embeddings import make_embedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.merge import FusionConfig, fuse_pair
from unidomain.fusion.structure import equivalence, equivalences
from unidomain.fusion.tree import leaf_of

LEFT = """(define (domain l) (:requirements :strips)
  (:predicates (carry ?o ?g) (free ?g) (at ?o ?r) (robot_at ?r))
  (:action pick :parameters (?o ?r ?g)
    :precondition (and (at ?o ?r) (robot_at ?r) (free ?g))
    :effect (and (carry ?o ?g) (not (at ?o ?r)) (not (free ?g)))))"""
RIGHT = """(define (domain r) (:requirements :strips)
  (:predicates (transporting ?h ?x) (vacant ?h) (situated ?r ?x) (bot_in ?r))
  (:action grab :parameters (?h ?x ?r)
    :precondition (and (situated ?r ?x) (bot_in ?r) (vacant ?h))
    :effect (and (transporting ?h ?x) (not (situated ?r ?x)) (not (vacant ?h)))))"""


def test_equivalence_maps_renamed_and_reordered_predicates() -> None:
    left, right = domain(LEFT), domain(RIGHT)
    maps = equivalence(
        left.operators["pick"],
        right.operators["grab"],
        frozenset(left.predicates),
        frozenset(right.predicates),
    )
    assert len(maps) == 1
    got = {r: (lname, order) for r, lname, order in maps[0]}
    assert got["situated"] == ("at", (1, 0))
    assert got["transporting"] == ("carry", (1, 0))
    assert got["vacant"] == ("free", (0,))


def test_look_alike_operators_give_no_evidence() -> None:
    right = domain(
        RIGHT.replace(
            "(:action grab",
            "(:action grab2 :parameters (?h ?x ?r) :precondition (and (situated ?r ?x) "
            "(bot_in ?r) (vacant ?h)) :effect (and (transporting ?h ?x) (not (situated ?r ?x)) "
            "(not (vacant ?h))))\n  (:action grab",
        )
    )
    left = domain(LEFT)
    eqs = equivalences(
        left.operators, right.operators, frozenset(left.predicates), frozenset(right.predicates)
    )
    assert eqs == []


def test_fixpoint_merges_synonyms_and_operator_only_when_enabled() -> None:
    a, b = atomic("a", LEFT), atomic("b", RIGHT)
    emb = make_embedder("hash")
    on = FusionConfig(structural_operators=True)
    fused, report = fuse_pair(leaf_of(a), leaf_of(b), StructuralJudge(), emb, on, "n")
    assert len(fused.domain.predicates) == 4 and len(fused.domain.operators) == 1
    structural = [d for d in report.predicate_decisions if d["judge"] == "structure"]
    assert structural and all(d["evidence"]["operators"] == ["pick", "grab"] for d in structural)
    off, _ = fuse_pair(leaf_of(a), leaf_of(b), StructuralJudge(), emb, FusionConfig(), "n")
    assert len(off.domain.operators) == 2
    assert "structural_operators" not in FusionConfig().to_json()  # old node ids stay valid


def test_antonym_veto_beats_structure() -> None:
    left = LEFT.replace("free", "empty_hand")
    right = RIGHT.replace("vacant", "full_hand")
    a, b = atomic("a", left), atomic("b", right)
    on = FusionConfig(structural_operators=True)
    fused, report = fuse_pair(
        leaf_of(a), leaf_of(b), StructuralJudge(), make_embedder("hash"), on, "n"
    )
    vetoed = [d for d in report.predicate_decisions if d["evidence"].get("veto")]
    assert any({d["left"], d["right"]} == {"empty_hand", "full_hand"} for d in vetoed)
    assert "empty_hand" in fused.domain.predicates and "full_hand" in fused.domain.predicates


def test_heldout_generator_is_seeded_and_truthful(tmp_path: Path) -> None:
    from shared_data import require
    from unidomain.fusion.atomic import load_all
    from unidomain.fusion.quality import HOLDOUT, TUNE, generate_heldout, half_of

    data = Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
    require(data)
    t1 = generate_heldout(data, tmp_path / "a", 3, ["ipc-gripper", "ipc-miconic"])
    t2 = generate_heldout(data, tmp_path / "b", 3, ["ipc-gripper", "ipc-miconic"])
    assert t1 == t2 and t1["seed"] == 3
    assert {half_of("ipc-gripper"), half_of("ipc-miconic")} <= {TUNE, HOLDOUT}
    atomics = load_all([str(tmp_path / "a" / "ipc-gripper"), str(tmp_path / "a" / "ipc-miconic")])
    refs = {
        s.lower()
        for a in atomics
        for t in (a.meta.predicates, a.meta.operators)
        for i in t.values()
        for s in i.sources
    }
    assert refs == {k.lower() for k in t1["nodes"]}
    ops = [(v["source"], v["original"]) for v in t1["nodes"].values() if v["kind"] == "o"]
    assert all(ops.count(o) >= 2 for o in ops)  # every operator is seen at least twice


def test_fuse_cli_structural_operators_flag(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from unidomain.cli import app
    from unidomain.domains import write_domain_folder
    from unidomain.fusion.atomic import default_meta

    for ident, text in (("a", LEFT), ("b", RIGHT)):
        dom = domain(text)
        write_domain_folder(tmp_path / "in" / ident, dom, default_meta(ident, dom))
    args = ["fuse", str(tmp_path / "in"), "--embedder", "hash", "--no-smoke-test", "-q"]
    on = CliRunner().invoke(app, [*args, "-o", str(tmp_path / "on"), "--structural-operators"])
    off = CliRunner().invoke(app, [*args, "-o", str(tmp_path / "off")])
    assert on.exit_code == 0 and off.exit_code == 0, on.output + off.output
    assert "operators: 1" in on.output and "operators: 2" in off.output


def test_self_merge_joins_copies_inside_one_node() -> None:
    from unidomain.fusion.merge import NodeReport, TypeSystem, self_merge

    a, b = atomic("a", LEFT), atomic("b", RIGHT)
    emb = make_embedder("hash")
    plain, _ = fuse_pair(leaf_of(a), leaf_of(b), StructuralJudge(), emb, FusionConfig(), "n")
    assert len(plain.domain.operators) == 2  # the name judge alone keeps the copies apart
    report = NodeReport()
    merged = self_merge(plain, TypeSystem(plain.domain.types), report)
    assert len(merged.domain.predicates) == 4 and len(merged.domain.operators) == 1
    (op,) = merged.meta.operators.values()
    assert sorted(op.sources) == ["a/pick", "b/grab"]
    # every original predicate of both leaves still resolves to a declared predicate
    for table in merged.renames.values():
        assert all(r.name in merged.domain.predicates for r in table.values())
    assert all(d["evidence"]["within_node"] for d in report.predicate_decisions)


COPY = """(define (domain c) (:requirements :strips)
  (:predicates (gripping ?g ?o) (idle ?g) (loc ?o ?r) (rob_loc ?r))
  (:action seize :parameters (?g ?o ?r)
    :precondition (and (loc ?o ?r) (rob_loc ?r) (idle ?g))
    :effect (and (gripping ?g ?o) (not (loc ?o ?r)) (not (idle ?g)))))"""


def test_self_merge_joins_three_copies() -> None:
    """Three mutually equivalent operators are copies: each has two partners, and the
    predicate pairs they show (in either direction) agree, so all three become one."""
    from unidomain.fusion.merge import NodeReport, TypeSystem, self_merge

    emb, cfg, judge = make_embedder("hash"), FusionConfig(), StructuralJudge()
    ab, _ = fuse_pair(leaf_of(atomic("a", LEFT)), leaf_of(atomic("b", RIGHT)), judge, emb, cfg, "n")
    abc, _ = fuse_pair(ab, leaf_of(atomic("c", COPY)), judge, emb, cfg, "m")
    assert len(abc.domain.operators) == 3
    merged = self_merge(abc, TypeSystem(abc.domain.types), NodeReport())
    assert len(merged.domain.operators) == 1 and len(merged.domain.predicates) == 4
    (op,) = merged.meta.operators.values()
    assert sorted(op.sources) == ["a/pick", "b/grab", "c/seize"]
    # the reordered arguments of `transporting` and `gripping` still line up with `carry`
    assert merged.renames["b"]["transporting"] == merged.renames["c"]["gripping"]


def _kind_leaf(ident: str, kind: str, verb: str) -> str:
    return f"""(define (domain {ident}) (:requirements :strips)
  (:predicates ({kind} ?v) (in ?o ?v) (at ?o ?l))
  (:action {verb} :parameters (?o ?v ?l)
    :precondition (and ({kind} ?v) (at ?o ?l))
    :effect (and (in ?o ?v) (not (at ?o ?l)))))"""


def test_self_merge_keeps_look_alike_kinds_apart_by_the_thesaurus_not_a_closer_name() -> None:
    """Loading a truck and loading an airplane coincide once `airplane` reads as `truck`. A clearly
    closer name in the node (`jet`) no longer vetoes inside a node (as often it is another
    copy of the same concept: consumed / used / dirtied); the thesaurus tells the kinds apart."""
    from unidomain.fusion.merge import NodeReport, TypeSystem, self_merge

    # operators kept apart while building the node: the name judge would merge them
    emb, cfg, judge = make_embedder("hash"), FusionConfig(merge_operators=False), StructuralJudge()
    t = leaf_of(atomic("t", _kind_leaf("t", "truck", "load_truck")))
    p = leaf_of(atomic("p", _kind_leaf("p", "airplane", "load_airplane")))
    fly = """(define (domain f) (:requirements :strips)
  (:predicates (jet ?v) (flying ?v))
  (:action fly :parameters (?v) :precondition (and (jet ?v)) :effect (and (flying ?v))))"""
    tp, _ = fuse_pair(t, p, judge, emb, cfg, "n")
    node, _ = fuse_pair(tp, leaf_of(atomic("f", fly)), judge, emb, cfg, "m")
    ts = TypeSystem(node.domain.types)
    assert len(node.domain.operators) == 3
    near = {frozenset(("airplane", "jet")): 0.9}

    def similar(a: str, b: str) -> float:
        return near.get(frozenset((a, b)), 0.3)

    assert len(self_merge(node, ts, NodeReport(), similar).domain.operators) == 2
    report = NodeReport()
    structural = FusionConfig(structural_operators=True)
    kept = self_merge(node, ts, report, similar, structural)
    assert len(kept.domain.operators) == 3
    assert {"truck", "airplane"} <= set(kept.domain.predicates)
    vetoes = [d["evidence"]["veto"] for d in report.predicate_decisions]
    assert any(v and "kinds the thesaurus tells apart" in v for v in vetoes), vetoes


def test_vetoed_look_alike_pairs_are_no_counter_evidence() -> None:
    """`truck` is shown as `lorry` (drive) and as `plane` (a look-alike load); `jet` is shown as
    `lorry` (a look-alike unload). Once the names refuse the look-alikes, truck = lorry stands."""
    from unidomain.fusion.merge import _RIGHT, _induced
    from unidomain.fusion.structure import Equivalence

    eqs = [
        Equivalence("drive", "drive2", (((_RIGHT + "truck", "lorry", (0,)),),)),
        Equivalence("load", "load2", (((_RIGHT + "truck", "plane", (0,)),),)),
        Equivalence("unload", "unload2", (((_RIGHT + "jet", "lorry", (0,)),),)),
    ]
    refused = {("plane", "truck"), ("lorry", "jet")}

    def veto(left: str, right: str, _order: tuple[int, ...]) -> str | None:
        return "names" if (left, right) in refused else None

    assert "truck" not in _induced(eqs, lambda _a, _b: 0.0)  # without the vetoes: conflicting
    got = _induced(eqs, lambda _a, _b: 0.0, veto)
    assert got["truck"][:2] == ("lorry", (0,))
    assert got["jet"][:2] == ("lorry", (0,))  # kept so that its veto is recorded


_ORDER_L = """(define (domain l) (:requirements :strips)
  (:predicates (after ?c ?f) (free ?c) (spot ?c))
  (:action shift :parameters (?c ?s ?d)
    :precondition (and (after ?c ?s) (free ?c) (free ?d))
    :effect (and (after ?c ?d) (not (after ?c ?s)) (not (free ?d)) (free ?s)))
  (:action park :parameters (?c ?s)
    :precondition (and (after ?c ?s) (free ?c))
    :effect (and (spot ?c) (not (after ?c ?s)) (free ?s))))"""
_ORDER_R1 = """(define (domain r1) (:requirements :strips)
  (:predicates (back ?c ?f) (free ?c))
  (:action slide :parameters (?c ?s ?d)
    :precondition (and (back ?c ?s) (free ?c) (free ?d))
    :effect (and (back ?c ?d) (not (back ?c ?s)) (not (free ?d)) (free ?s))))"""
# the same predicate with its arguments the other way round, and other names for the rest
_ORDER_R2 = """(define (domain r2) (:requirements :strips)
  (:predicates (back ?f ?c) (loose ?c) (docked ?c))
  (:action stow :parameters (?c ?s)
    :precondition (and (back ?s ?c) (loose ?c))
    :effect (and (docked ?c) (not (back ?s ?c)) (loose ?s))))"""


def test_self_merge_lines_up_a_merge_made_the_wrong_way() -> None:
    """`back` of r1 and r2 merge by name with the identity order, wrong for r2. Equivalent
    operators then show back = after one way (slide) and the other way (stow): r2's atoms are
    lined up again and the merges follow."""
    from unidomain.fusion.merge import NodeReport, TypeSystem, self_merge

    emb, cfg, judge = make_embedder("hash"), FusionConfig(), StructuralJudge()
    r1, r2 = leaf_of(atomic("r1", _ORDER_R1)), leaf_of(atomic("r2", _ORDER_R2))
    right, _ = fuse_pair(r1, r2, judge, emb, cfg, "r")
    assert right.renames["r1"]["back"] == right.renames["r2"]["back"]  # the wrong line-up
    node, _ = fuse_pair(leaf_of(atomic("l", _ORDER_L)), right, judge, emb, cfg, "n")
    assert len(node.domain.operators) == 4
    report = NodeReport()
    merged = self_merge(node, TypeSystem(node.domain.types), report)
    assert len(merged.domain.operators) == 2
    after = merged.renames["l"]["after"]
    assert merged.renames["r1"]["back"] == after
    assert merged.renames["r2"]["back"].name == after.name
    assert merged.renames["r2"]["back"].order == tuple(reversed(after.order))
    fixes = [d for d in report.predicate_decisions if "reordered_leaves" in d["evidence"]]
    assert [d["evidence"]["reordered_leaves"] for d in fixes] == [["r2"]]


def test_structural_mode_keeps_operators_whose_effects_only_contain_each_other() -> None:
    """Pouring into a clean container also marks it used; pouring into a used one does not.
    The name judge merges them (one's effects contain the other's); structure keeps them."""
    clean = """(define (domain a) (:requirements :strips)
  (:predicates (full ?c) (clean ?c) (used ?c))
  (:action pour :parameters (?c) :precondition (and (clean ?c))
    :effect (and (full ?c) (used ?c) (not (clean ?c)))))"""
    used = """(define (domain b) (:requirements :strips)
  (:predicates (full ?c) (used ?c))
  (:action pour :parameters (?c) :precondition (and (used ?c)) :effect (and (full ?c))))"""
    a, b = leaf_of(atomic("a", clean)), leaf_of(atomic("b", used))
    emb, judge = make_embedder("hash"), StructuralJudge()
    plain, _ = fuse_pair(a, b, judge, emb, FusionConfig(), "n")
    assert len(plain.domain.operators) == 1
    on, report = fuse_pair(a, b, judge, emb, FusionConfig(structural_operators=True), "n")
    assert len(on.domain.operators) == 2
    assert any("effects differ" in d["reason"] for d in report.operator_decisions)


_WEAK_L = """(define (domain l) (:requirements :strips)
  (:predicates (in ?o ?v) (at ?o ?l))
  (:action load :parameters (?o ?v ?l)
    :precondition (and (at ?o ?l)) :effect (and (in ?o ?v) (not (at ?o ?l)))))"""
_WEAK_R = """(define (domain r) (:requirements :strips)
  (:predicates (loadedin ?o ?v) (at ?o ?l) (in_town ?l ?t))
  (:action stow :parameters (?o ?v ?l)
    :precondition (and (at ?o ?l)) :effect (and (loadedin ?o ?v) (not (at ?o ?l))))
  (:action drive :parameters (?v ?a ?b ?t)
    :precondition (and (at ?v ?a) (in_town ?a ?t) (in_town ?b ?t))
    :effect (and (at ?v ?b) (not (at ?v ?a)))))"""


def test_structure_is_weighed_before_a_name_that_only_refines() -> None:
    """`in` refines into both `loadedin` and `in_town` by name; equivalent operators (load /
    stow) show which one it is before the weaker name evidence is used."""
    a, b = leaf_of(atomic("l", _WEAK_L)), leaf_of(atomic("r", _WEAK_R))
    emb, judge = make_embedder("hash"), StructuralJudge()
    plain, _ = fuse_pair(a, b, judge, emb, FusionConfig(), "n")
    assert plain.renames["l"]["in"].name == plain.renames["r"]["in_town"].name  # names alone
    on, _ = fuse_pair(a, b, judge, emb, FusionConfig(structural_operators=True), "n")
    assert on.renames["l"]["in"].name == on.renames["r"]["loadedin"].name
    assert on.renames["r"]["in_town"].name != on.renames["l"]["in"].name
    assert len(on.domain.operators) == 2


def test_self_proposals_break_a_tie_by_a_clearly_closer_name() -> None:
    """`raising` is shown as `lifting` and as `hoisting`, once each, and nothing shows those
    two as one: no merge, unless one name is clearly closer."""
    from unidomain.fusion.merge import _self_proposals

    fd = leaf_of(atomic("a", LEFT))  # only its weights are read: every name weighs 1
    evidence = {
        ("lifting", "raising"): {(0, 1): [("let_go", "release")]},
        ("hoisting", "raising"): {(0, 1): [("elevator", "raise")]},
    }
    assert _self_proposals(fd, evidence) == {}
    near = {frozenset(("lifting", "raising")): 0.8}

    def similar(a: str, b: str) -> float:
        return near.get(frozenset((a, b)), 0.5)

    got = _self_proposals(fd, evidence, similar)
    assert got == {"raising": ("lifting", (0, 1), "let_go / release")}
    near[frozenset(("hoisting", "raising"))] = 0.7  # not clearly closer: no merge again
    assert _self_proposals(fd, evidence, similar) == {}


_SLICE = """(define (domain {d}) (:requirements :strips)
  (:predicates (whole ?v) (sliced ?v) (holding ?t) (at ?v ?l) ({place} ?l))
  (:action {name} :parameters (?v ?t ?l)
    :precondition (and (whole ?v) (holding ?t) (at ?v ?l) ({place} ?l))
    :effect (and (sliced ?v) (not (whole ?v)))))"""


@pytest.mark.parametrize(
    ("left_op", "right_op", "merged"),
    [("slice", "slice", True), ("slice_veg", "slice-veg", True), ("slice", "chop", False)],
)
def test_operators_of_one_name_show_kinds_the_thesaurus_tells_apart(
    left_op: str, right_op: str, merged: bool
) -> None:
    """Slicing at a `station` and slicing at a `workspace`: the thesaurus calls them different
    kinds of place, which alone keeps kinds apart (truck / airplane play the same roles by
    design). Operators of one name that coincide once the two read as one say the action needs
    the same place; operators of other names do not overrule the thesaurus."""
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(structural_operators=True)
    a = leaf_of(atomic("a", _SLICE.format(d="a", name=left_op, place="is_station")))
    b = leaf_of(atomic("b", _SLICE.format(d="b", name=right_op, place="is_workspace")))
    node, report = fuse_pair(a, b, judge, emb, cfg, "n")
    assert (len(node.domain.operators) == 1) is merged
    assert ({"is_station", "is_workspace"} <= set(node.domain.predicates)) is not merged
    vetoes = [str(d["evidence"].get("veto")) for d in report.predicate_decisions]
    assert any("kinds the thesaurus tells apart" in v for v in vetoes) is not merged


_APART_GO = """(define (domain {d}) (:requirements :strips :equality)
  (:predicates (at ?x ?l) (road ?a ?b) ({safe} ?l))
  (:action {name} :parameters (?x ?y ?a ?b)
    :precondition (and (at ?x ?a) (at ?y ?a) (road ?a ?b) ({safe} ?a) {eq})
    :effect (and (at ?x ?b) (not (at ?x ?a)))))"""


@pytest.mark.parametrize(
    ("left_eq", "right_eq"),
    [
        ("", ""),
        ("(not (= ?x ?y))", "(not (= ?x ?y))"),
        ("(not (= ?x ?y))", "(not (= ?y ?x))"),
        ("(= ?x ?y)", "(= ?y ?x)"),
    ],
)
@pytest.mark.parametrize("right_name", ["go", "travel"])
def test_operators_with_equality_are_compared_by_structure(
    left_eq: str, right_eq: str, right_name: str
) -> None:
    """An operator that says two of its parameters differ is compared like any other (it was
    skipped), and equality is symmetric: (= ?y ?x) is (= ?x ?y), never a line-up to fix nor
    a relation the union requires both ways. The operators coincide once `secure` reads as
    `safe`, so both merge, with one equality literal."""
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(structural_operators=True)
    a = _APART_GO.format(d="a", name="go", safe="safe", eq=left_eq)
    b = _APART_GO.format(d="b", name=right_name, safe="secure", eq=right_eq)
    left, right = domain(a), domain(b)
    free_l, free_r = frozenset({"safe"}), frozenset({"secure"})
    maps = equivalence(left.operators["go"], right.operators[right_name], free_l, free_r)
    assert maps and all("=" not in (r, lname) for m in maps for r, lname, _ in m)
    node, _ = fuse_pair(leaf_of(atomic("a", a)), leaf_of(atomic("b", b)), judge, emb, cfg, "n")
    assert sorted(node.domain.predicates) == ["at", "road", "safe"]
    (op,) = node.domain.operators.values()
    assert len([x for x in op.precondition if x.predicate == "="]) == (1 if left_eq else 0)


_TOGETHER = """(define (domain {d}) (:requirements :strips :typing)
  (:types couple person place)
  (:predicates ({partners}) (at ?p - person ?l - place) ({next} ?a - place ?b - place))
  (:action {name} :parameters ({params})
    :precondition (and ({partners_atom}) (at ?p1 ?from) (at ?p2 ?from) ({next} ?from ?to))
    :effect (and (at ?p1 ?to) (at ?p2 ?to) (not (at ?p1 ?from)) (not (at ?p2 ?from)))))"""


@pytest.mark.parametrize("with_asymmetric_user", [False, True])
def test_a_relation_on_two_parameters_treated_alike_is_shown_in_either_order(
    with_asymmetric_user: bool,
) -> None:
    """Two persons walking together: the operators coincide with `companions` read as
    `partners` in two orders (the persons can swap), so no map is certain, yet every map
    pairs the same predicates. The pair is shown (it was not, and the operators stayed
    apart). When another operator pair shows one of those orders, that order is taken."""
    left = _TOGETHER.format(
        d="l",
        partners="partners ?c - couple ?a - person ?b - person",
        next="next",
        name="walk_together",
        params="?c - couple ?p1 - person ?p2 - person ?from - place ?to - place",
        partners_atom="partners ?c ?p1 ?p2",
    )
    right = _TOGETHER.format(
        d="r",
        partners="companions ?a - person ?c - couple ?b - person",
        next="following",
        name="stroll_together",
        params="?p2 - person ?to - place ?c - couple ?p1 - person ?from - place",
        partners_atom="companions ?p2 ?c ?p1",
    )
    if with_asymmetric_user:  # a proposal: ?a asks ?b, so the order of the persons matters
        asks = """  (:action propose :parameters (?c - couple ?a - person ?b - person ?l - place)
    :precondition (and ({atom}) (at ?a ?l) (at ?b ?l)) :effect (and (not (at ?a ?l)))))"""
        left = left[: left.rindex(")")] + "\n" + asks.format(atom="partners ?c ?a ?b")
        right = right[: right.rindex(")")] + "\n" + asks.format(atom="companions ?a ?c ?b")
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(structural_operators=True)
    l_dom, r_dom = domain(left), domain(right)
    free_l, free_r = frozenset({"partners", "next"}), frozenset({"companions", "following"})
    (eq,) = [
        e
        for e in equivalences(l_dom.operators, r_dom.operators, free_l, free_r)
        if e.left == "walk_together"
    ]
    assert len(eq.maps) == 2 and ("companions", "partners") not in {
        (r, x) for r, x, _ in eq.certain
    }
    assert [(r, x) for r, x, _ in eq.order_only()] == [("companions", "partners")]
    node, _ = fuse_pair(
        leaf_of(atomic("l", left)), leaf_of(atomic("r", right)), judge, emb, cfg, "n"
    )
    assert sorted(node.domain.predicates) == ["at", "next", "partners"]
    assert (
        "walk_together" in node.domain.operators and "stroll_together" not in node.domain.operators
    )
    if with_asymmetric_user:
        # the proposal fixed the order: ?a (first person) stays first
        assert node.renames["r"]["companions"].order == (1, 0, 2)
        assert sorted(node.domain.operators) == ["propose", "walk_together"]
