"""Argument line-ups of one merged predicate, solved from equivalent operators (lineups.py)."""

from __future__ import annotations

import itertools
import random

import pytest
from fusion_testutil import atomic

from unidomain.fusion import merge
from unidomain.fusion.embeddings import make_embedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.judges.structural.contrasts import learn_contrasts
from unidomain.fusion.lineups import Observation, identity, inverse, line_up, then
from unidomain.fusion.merge import FusionConfig, NodeReport, TypeSystem, fuse_pair, self_merge
from unidomain.fusion.tree import leaf_of
from unidomain.pddl.reader import parse_domain


def _rewrite(args: tuple[str, ...], order: tuple[int, ...]) -> tuple[str, ...]:
    return tuple(args[order[k]] for k in range(len(order)))


def test_then_composes_two_rewrites() -> None:
    args = ("a", "b", "c")
    for first, second in itertools.product(itertools.permutations(range(3)), repeat=2):
        assert _rewrite(_rewrite(args, first), second) == _rewrite(args, then(first, second))
        assert _rewrite(_rewrite(args, first), inverse(first)) == args


def test_the_smaller_group_is_lined_up_again() -> None:
    ops = {"stack": frozenset({"a", "b"}), "unstack_a": frozenset({"a"}), "unstack_c": {"c"}}
    fixes = line_up(
        2,
        {k: frozenset(v) for k, v in ops.items()},
        [Observation("unstack_a", "unstack_c", (1, 0))],
    )
    assert fixes is not None and len(fixes) == 1
    assert fixes[0].leaves == {"c"} and fixes[0].operators == ("unstack_c",)
    assert fixes[0].order == (1, 0)


def test_contradicting_or_uninformative_observations_fix_nothing() -> None:
    ops = {"x": frozenset({"a"}), "y": frozenset({"b"}), "z": frozenset({"c"})}
    contradicting = [
        Observation("x", "y", (1, 0)),
        Observation("y", "z", (1, 0)),
        Observation("x", "z", (1, 0)),
    ]
    assert line_up(2, ops, contradicting) is None
    assert line_up(2, ops, [Observation("x", "y", (0, 1))]) is None
    # an operator the predicate's demonstrations do not use is no evidence
    assert line_up(2, ops, [Observation("x", "w", (1, 0))]) is None


@pytest.mark.parametrize("seed", range(20))
def test_random_line_ups_are_all_brought_to_one(seed: int) -> None:
    """Each demonstration writes a ternary predicate in its own order; observations between
    random operator pairs follow from those orders. After the rewrites every operator of a
    connected group writes the predicate the same way."""
    rng = random.Random(seed)
    truth = ("x", "y", "z")
    perms = list(itertools.permutations(range(3)))
    leaves = [f"d{i}" for i in range(6)]
    written = {leaf: rng.choice(perms) for leaf in leaves}  # leaf writes truth as so
    ops = {f"op{i}": frozenset({leaf}) for i, leaf in enumerate(leaves)}
    args = {f"op{i}": _rewrite(truth, written[leaf]) for i, leaf in enumerate(leaves)}
    obs = []
    for a, b in itertools.combinations(sorted(ops), 2):
        if rng.random() < 0.5:
            continue
        # the order that rewrites b's atom into a's
        order = next(p for p in perms if _rewrite(args[b], p) == args[a])
        obs.append(Observation(a, b, order))
    fixes = line_up(3, ops, obs) or []
    after = dict(args)
    for fix in fixes:
        for op in fix.operators:
            after[op] = _rewrite(after[op], fix.order)
    for o in obs:
        assert after[o.left] == after[o.right]
    if not any(o.order != identity(3) for o in obs):
        assert fixes == []


_STACKER = """(define (domain a) (:requirements :strips)
  (:predicates (on ?x ?y) (holding ?x) (clear ?x) (handempty))
  (:action stack :parameters (?x ?y)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (on ?x ?y) (clear ?x) (handempty) (not (holding ?x)) (not (clear ?y))))
  (:action unstack :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (on ?x ?y)) (not (clear ?x))
      (not (handempty)))))"""
_STACK_ONLY = _STACKER.replace("(domain a)", "(domain b)").split("  (:action unstack")[0] + ")"
# the same unstack, written with `on` the other way round
_UNSTACK_SWAPPED = """(define (domain c) (:requirements :strips)
  (:predicates (on ?y ?x) (holding ?x) (clear ?x) (handempty))
  (:action unstack :parameters (?x ?y)
    :precondition (and (on ?y ?x) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (on ?y ?x)) (not (clear ?x))
      (not (handempty)))))"""


def test_self_merge_lines_up_one_predicate_a_name_merge_guessed() -> None:
    """b and c share no operator, so `on` merges by name as written (wrong for c). Inside the
    node with a, unstack of a and of c coincide only with `on` turned around: c's atoms are
    lined up again, and the two unstack operators become one."""
    emb, cfg, judge = make_embedder("hash"), FusionConfig(), StructuralJudge()
    b, c = leaf_of(atomic("b", _STACK_ONLY)), leaf_of(atomic("c", _UNSTACK_SWAPPED))
    right, _ = fuse_pair(b, c, judge, emb, cfg, "r")
    assert right.renames["b"]["on"] == right.renames["c"]["on"]  # the guess
    node, _ = fuse_pair(leaf_of(atomic("a", _STACKER)), right, judge, emb, cfg, "n")
    report = NodeReport()
    merged = self_merge(node, TypeSystem(node.domain.types), report)
    assert sorted(merged.domain.operators) == ["stack", "unstack"]
    on_a = merged.renames["a"]["on"]
    assert merged.renames["b"]["on"] == on_a
    assert merged.renames["c"]["on"].order == tuple(reversed(on_a.order))
    fixes = [d for d in report.predicate_decisions if d["evidence"].get("reordered_leaves")]
    assert len(fixes) == 1 and fixes[0]["evidence"]["reordered_leaves"] in (["b"], ["c"])


@pytest.mark.parametrize(
    ("other", "thesaurus", "shown"),
    [
        ("lower", False, False),
        ("raise", False, True),
        ("hoist", False, False),
        ("hoist", True, True),
        ("bump", True, False),
    ],
)
def test_a_static_relation_turned_around_needs_agreeing_names(
    other: str, thesaurus: bool, shown: bool
) -> None:
    """Going up a ladder of levels and going down it differ only in which way `next` is read:
    operators whose names differ show no line-up of a static relation; the same name does,
    and so (with the thesaurus) does a name WordNet makes say the same (hoist ~ raise)."""
    up = """(define (domain u) (:requirements :strips)
  (:predicates (level ?l) (next ?a ?b))
  (:action raise :parameters (?l ?m)
    :precondition (and (level ?l) (next ?l ?m)) :effect (and (level ?m) (not (level ?l)))))"""
    down = up.replace("(domain u)", "(domain d)").replace("raise", other)
    down = down.replace("(next ?l ?m)", "(next ?m ?l)")
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(merge_operators=False)
    node, _ = fuse_pair(leaf_of(atomic("u", up)), leaf_of(atomic("d", down)), judge, emb, cfg, "n")
    assert len(node.domain.operators) == 2
    same: dict[str, list[Observation]] = {}
    merge._self_evidence(node, same, thesaurus)
    assert ("next" in same) is shown


_LADDER = """(define (domain u) (:requirements :strips)
  (:predicates (level ?l) (next ?a ?b))
  (:action raise :parameters (?l ?m)
    :precondition (and (level ?l) (next ?l ?m)) :effect (and (level ?m) (not (level ?l)))))"""


@pytest.mark.parametrize(("mirrored", "shown"), [(False, True), (True, False)])
def test_a_corpus_without_the_mirror_lets_other_names_show_a_line_up(
    mirrored: bool, shown: bool
) -> None:
    """`raise` and `bump` read `next` in two orders. When the corpus has no demonstration
    with two operators named apart in that shape, turning `next` around mirrors nothing it
    knows, so the pair shows the line-up; a demonstration with raise and lower side by side
    marks the shape mirrored, and then only agreeing names may show it."""
    down = _LADDER.replace("(domain u)", "(domain d)").replace("raise", "bump")
    down = down.replace("(next ?l ?m)", "(next ?m ?l)")
    corpus = [("u", parse_domain(_LADDER, "u").model), ("d", parse_domain(down, "d").model)]
    if mirrored:
        both = _LADDER.replace("(domain u)", "(domain m)").replace(
            "(not (level ?l)))))",
            "(not (level ?l))))\n  (:action lower :parameters (?l ?m) :precondition (and "
            "(level ?m) (next ?l ?m)) :effect (and (level ?l) (not (level ?m)))))",
        )
        corpus.append(("m", parse_domain(both, "m").model))
    told_apart = learn_contrasts(corpus)
    assert (told_apart.mirror_of(corpus[0][1].operators["raise"]) is not None) is mirrored
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(merge_operators=False)
    u, d = leaf_of(atomic("u", _LADDER)), leaf_of(atomic("d", down))
    node, _ = fuse_pair(u, d, judge, emb, cfg, "n")
    same: dict[str, list[Observation]] = {}
    merge._self_evidence(node, same, False, told_apart)
    assert ("next" in same) is shown


@pytest.mark.parametrize(("name", "shown"), [("get_right", False), ("get_up", True)])
def test_run_together_antonym_names_give_no_evidence_inside_a_node(name: str, shown: bool) -> None:
    """`getleft` and `get_right` are antonyms once the node's own words split `getleft`:
    their look-alike structure shows nothing about `at` / `glowing`."""
    left = """(define (domain a) (:requirements :strips)
  (:predicates (at ?p) (west ?p ?q))
  (:action getleft :parameters (?p ?q)
    :precondition (and (at ?p) (west ?q ?p)) :effect (and (at ?q) (not (at ?p)))))"""
    right = """(define (domain b) (:requirements :strips)
  (:predicates (glowing ?p) (west ?p ?q))
  (:action NAME :parameters (?p ?q)
    :precondition (and (glowing ?p) (west ?p ?q)) :effect (and (glowing ?q) (not (glowing ?p)))))"""
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(merge_operators=False)
    a, b = leaf_of(atomic("a", left)), leaf_of(atomic("b", right.replace("NAME", name)))
    node, _ = fuse_pair(a, b, judge, emb, cfg, "n")
    assert {"at", "glowing"} <= set(node.domain.predicates)
    assert (("at", "glowing") in merge._self_evidence(node)) is shown


@pytest.mark.parametrize("right_name", ["clean", "shiny"])
def test_role_conflicts_do_not_refuse_a_pair_that_operators_show(right_name: str) -> None:
    """Roles come from operator verbs: `scrub` adds `clean` on one side and deletes it on the
    other (one verb for mirrored actions). Name judging refuses on that unless the names say
    the same; a pair equivalent operators show is not refused for it."""
    from unidomain.domains.normalize import name_key
    from unidomain.fusion.judges import PredicateQuestion, type_orders
    from unidomain.fusion.roles import PredicateRoles

    left = """(define (domain l) (:requirements :strips) (:predicates (clean ?c))
  (:action scrub :parameters (?c) :precondition (and) :effect (clean ?c)))"""
    right = """(define (domain r) (:requirements :strips) (:predicates (NAME ?c))
  (:action scrub :parameters (?c) :precondition (NAME ?c) :effect (not (NAME ?c))))"""
    ld = atomic("l", left).domain
    rd = atomic("r", right.replace("NAME", right_name)).domain
    lp, rp = ld.predicates["clean"], rd.predicates[right_name]
    q = PredicateQuestion(
        lp,
        rp,
        name_key("clean"),
        name_key(right_name),
        PredicateRoles(frozenset({("scrub", "add")}), used=True),
        PredicateRoles(frozenset({("scrub", "del"), ("scrub", "pre")}), used=True),
        frozenset(),
        frozenset(),
        type_orders(lp, rp, TypeSystem({}).compatible),
        0.5,
    )
    refused = StructuralJudge.refusal(q)
    if right_name == "clean":  # against names that say the same, one conflict is no refusal
        assert refused is None
    else:
        assert "opposite roles" in (refused or "")
    assert StructuralJudge.refusal(q, shown_by_operators=True) is None


def test_ordinals_number_one_thing_alike() -> None:
    from unidomain.domains.normalize import Relation, name_key, relation

    vocab = frozenset({"cocktail", "part"})
    for a, b in [("cocktail_part1", "cocktailfirstpart"), ("part2", "second_part")]:
        assert relation(name_key(a, vocab), name_key(b, vocab)) is Relation.EQUAL
    assert relation(name_key("part1"), name_key("part2")) is not Relation.EQUAL


def test_of_two_maps_names_pick_the_one_pairing_alike_names() -> None:
    """Mixing two ingredients fits `part1 -> first_part` and `part1 -> second_part` alike
    (the ingredients are interchangeable); the names tell which is meant."""
    right = merge._RIGHT
    straight = ((right + "part1", "first_part", (0, 1)), (right + "part2", "second_part", (0, 1)))
    crossed = ((right + "part1", "second_part", (0, 1)), (right + "part2", "first_part", (0, 1)))
    assert merge._by_names((crossed, straight), frozenset()) == straight
    tie = ((right + "x", "first_part", (0, 1)), (right + "y", "second_part", (0, 1)))
    other = ((right + "x", "second_part", (0, 1)), (right + "y", "first_part", (0, 1)))
    assert merge._by_names((tie, other), frozenset()) is None


_APART = """(define (domain {d}) (:requirements :strips :equality)
  (:predicates (at ?x ?l) (road ?a ?b) (here ?l))
  (:action {name} :parameters ({params})
    :precondition (and (at ?x ?a) (road ?a ?b) (not (= ?a ?b)))
    :effect (and (at ?x ?b) (not (at ?x ?a)))))"""


def test_equality_in_equivalent_operators_is_no_line_up() -> None:
    """Operators from different demonstrations that coincide and both say (not (= ?a ?b)):
    equality is built in and symmetric, it has no declaration nor a line-up to fix (the self
    merge crashed with KeyError '=')."""
    one = _APART.format(d="one", name="go", params="?x ?a ?b")
    two = _APART.format(d="two", name="go", params="?b ?a ?x").replace("(= ?a ?b)", "(= ?b ?a)")
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(merge_operators=False)
    node, _ = fuse_pair(leaf_of(atomic("u", one)), leaf_of(atomic("d", two)), judge, emb, cfg, "n")
    assert len(node.domain.operators) == 2
    same: dict[str, list[Observation]] = {}
    merge._self_evidence(node, same, False)
    assert "=" not in same
    structural = FusionConfig(structural_operators=True)
    merged = self_merge(node, TypeSystem(node.domain.types), NodeReport(), config=structural)
    assert "=" not in merged.domain.predicates
    for op in merged.domain.operators.values():
        assert any(x.predicate == "=" and not x.positive for x in op.precondition)


def test_orders_where_lists_typed_orders_at_any_arity() -> None:
    """Types prune the orders of a five-argument predicate to the few that fit, identity
    first and in lexicographic order; without constraints the list stops at the limit."""
    from itertools import permutations

    from unidomain.fusion.lineups import MAX_ORDERS, orders_where

    left = ("shot", "object", "object", "object", "snum")
    right = ("object", "shot", "snum", "object", "object")
    got = orders_where(5, lambda k, j: left[k] == right[j])
    want = [p for p in permutations(range(5)) if all(left[k] == right[p[k]] for k in range(5))]
    assert got == want and len(got) == 6 and got[0] == (1, 0, 3, 4, 2)

    def anything(k: int, j: int) -> bool:
        return k >= 0 and j >= 0

    assert orders_where(3, anything) == list(permutations(range(3)))
    assert len(orders_where(7, anything)) == MAX_ORDERS
    assert orders_where(4, lambda k, j: j != 0 or k < 0) == []


_COUNTER = """(define (domain {d}) (:requirements :strips :typing)
  (:types shot snum hand)
  (:predicates ({count} {count_params}) (holding ?h - hand ?s - shot) (less ?a - snum ?b - snum))
  (:action {name} :parameters (?h - hand ?s - shot ?x - object ?y - object ?z - object
      ?n - snum ?m - snum)
    :precondition (and (holding ?h ?s) ({count_atom_n}) (less ?m ?n))
    :effect (and (not ({count_atom_n})) ({count_atom_m}))))"""


def test_a_five_argument_predicate_written_in_another_order_is_matched() -> None:
    """A counter of five arguments (a shot, three properties, a number), written in another
    argument order by another demonstration: the operators coincide once the orders are
    lined up, which the search tried only as written beyond four arguments."""
    left = _COUNTER.format(
        d="l",
        count="count_shot",
        count_params="?s - shot ?a - object ?b - object ?c - object ?n - snum",
        name="empty_shot",
        count_atom_n="count_shot ?s ?x ?y ?z ?n",
        count_atom_m="count_shot ?s ?x ?y ?z ?m",
    )
    right = _COUNTER.format(
        d="r",
        count="tally_glass",
        count_params="?a - object ?s - shot ?n - snum ?b - object ?c - object",
        name="bare_glass",
        count_atom_n="tally_glass ?x ?s ?n ?y ?z",
        count_atom_m="tally_glass ?x ?s ?m ?y ?z",
    )
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = FusionConfig(structural_operators=True)
    node, _ = fuse_pair(
        leaf_of(atomic("l", left)), leaf_of(atomic("r", right)), judge, emb, cfg, "n"
    )
    assert sorted(node.domain.predicates) == ["count_shot", "holding", "less"]
    assert sorted(node.domain.operators) == ["empty_shot"]
    assert node.renames["r"]["tally_glass"].order == (1, 0, 3, 4, 2)
