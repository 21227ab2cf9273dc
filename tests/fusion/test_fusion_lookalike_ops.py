"""Structural mode: look-alike operators (moving up or down one static grid) stay apart."""

from __future__ import annotations

from pathlib import Path

from fusion_testutil import atomic

from shared_data import require
from unidomain.fusion.embeddings import make_embedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.merge import FusionConfig, fuse_pair
from unidomain.fusion.quality import load_source
from unidomain.fusion.symmetry import lookalike_operators
from unidomain.fusion.tree import leaf_of
from unidomain.pddl.model import Domain
from unidomain.pddl.reader import parse_domain

ON = FusionConfig(structural_operators=True)


def _grid(ident: str, relation: str, verb: str) -> str:
    """A robot stepping from ?x to ?y where the static `relation` ?y ?x holds."""
    return f"""(define (domain {ident}) (:requirements :strips)
  (:predicates (robot_at ?p) ({relation} ?a ?b))
  (:action {verb} :parameters (?x ?y)
    :precondition (and (robot_at ?x) ({relation} ?y ?x))
    :effect (and (robot_at ?y) (not (robot_at ?x)))))"""


def _fuse(left: str, right: str) -> tuple[int, list[dict[str, object]]]:
    a, b = leaf_of(atomic("a", left)), leaf_of(atomic("b", right))
    fused, report = fuse_pair(a, b, StructuralJudge(), make_embedder("hash"), ON, "n")
    return len(fused.domain.operators), report.operator_decisions


def test_binary_static_kinds_keep_same_skill_operators_apart() -> None:
    """Same verb, identical effects, but one requires `up ?y ?x` and the other `down ?y ?x`
    (antonyms, never merged): two operators, and the decision says why."""
    count, decisions = _fuse(_grid("a", "up", "step_x"), _grid("b", "down", "step_y"))
    assert count == 2
    reasons = [str(d["reason"]) for d in decisions if d["verdict"] == "separate"]
    assert any("different kinds of object or relation" in r for r in reasons)
    assert all("evidence" in d for d in decisions)


def test_same_static_relation_still_merges() -> None:
    count, _ = _fuse(_grid("a", "up", "step_up"), _grid("b", "up", "climb"))
    assert count == 1


def _door(ident: str, state: str, verb: str) -> str:
    """Entering a room: the door must be in `state` (a fluent another operator changes)."""
    return f"""(define (domain {ident}) (:requirements :strips)
  (:predicates (robot_at ?p) ({state} ?d))
  (:action {verb} :parameters (?x ?y ?d)
    :precondition (and (robot_at ?x) ({state} ?d))
    :effect (and (robot_at ?y) (not (robot_at ?x))))
  (:action toggle_{state} :parameters (?d) :precondition (and ({state} ?d))
    :effect (and (not ({state} ?d)))))"""


def test_identical_effects_with_other_skills_and_preconditions_stay_apart() -> None:
    """Identical effects, different verbs, different (fluent) preconditions: not one operator."""
    count, decisions = _fuse(_door("a", "open", "enter"), _door("b", "closed", "barge"))
    assert count >= 3  # enter, barge and the toggles (the toggles are antonyms)
    pair = [d for d in decisions if {d["left"], d["right"]} == {"enter", "barge"}]
    assert pair and pair[0]["verdict"] == "separate"
    assert "preconditions differ" in str(pair[0]["reason"])


def _apart_from_heldout(sources: tuple[tuple[str, str], ...]) -> None:
    """No source id or domain file of `sources` is one of the held-out set's."""
    from unidomain.fusion.quality import HELDOUT_SOURCES

    held = {s for s, _ in HELDOUT_SOURCES} | {p for _, p in HELDOUT_SOURCES}
    assert not held & ({s for s, _ in sources} | {p for _, p in sources})


def _shared_data() -> Path:
    """../shared/data, or skip the test without it."""
    data = Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
    require(data)
    return data


def test_extra_tune_set_is_apart_from_the_heldout_set(tmp_path: Path) -> None:
    """The extra tune sources never overlap the held-out ones, all parse, and are one half."""
    from unidomain.fusion.quality import EXTRA_TUNE, EXTRA_TUNE_SOURCES, generate_extra_tune

    _apart_from_heldout(EXTRA_TUNE_SOURCES)
    truth = generate_extra_tune(_shared_data(), tmp_path, 1)
    assert set(truth["sources"]) == {s for s, _ in EXTRA_TUNE_SOURCES}
    assert {v["half"] for v in truth["sources"].values()} == {EXTRA_TUNE}
    assert {v["source"] for v in truth["nodes"].values()} == set(truth["sources"])


def test_renamed_tune_set_renames_what_the_extra_set_keeps(tmp_path: Path) -> None:
    """The renamed tune set holds no held-out source, uses its own random stream, and
    renames words only the second synonym list has (`stack`, `paint`), which the extra tune
    set keeps; the first list wins where both have a word."""
    from unidomain.fusion.quality import (
        HELDOUT_SYNONYMS,
        RENAMED_SYNONYMS,
        RENAMED_TUNE,
        RENAMED_TUNE_SOURCES,
        RENAMED_TUNE_SYNONYMS,
        generate_extra_tune,
        generate_renamed_tune,
    )

    _apart_from_heldout(RENAMED_TUNE_SOURCES)
    assert all(RENAMED_SYNONYMS[w] == alts for w, alts in HELDOUT_SYNONYMS.items())
    assert set(RENAMED_SYNONYMS) == set(HELDOUT_SYNONYMS) | set(RENAMED_TUNE_SYNONYMS)
    data = _shared_data()
    sources = ["ipc-blocks", "ipc-floortile"]
    renamed = generate_renamed_tune(data, tmp_path / "r", 3, sources)
    extra = generate_extra_tune(data, tmp_path / "e", 3, sources)
    assert {v["half"] for v in renamed["sources"].values()} == {RENAMED_TUNE}

    def names(truth: dict[str, object], original: str) -> set[str]:
        nodes = truth["nodes"]
        assert isinstance(nodes, dict)
        return {r.split("/")[-1].lower() for r, n in nodes.items() if n["original"] == original}

    assert names(extra, "stack") == {"stack"}
    assert not any(w in n for n in names(extra, "paint-up") for w in ("coat", "spray", "colour"))
    assert names(renamed, "stack") - {"stack"}  # pile, place_on, heap
    assert renamed == generate_renamed_tune(data, tmp_path / "r2", 3, sources)  # deterministic


def test_structure_tune_set_is_apart_and_its_parameters_distinct(tmp_path: Path) -> None:
    """The structure tune set holds no source of the other sets, edits storage into our
    subset, writes parseable demonstrations whose parameters never share a name (bag-barman's
    ?l1 and ?l at positions 1 and 11 once both became ?l11), and is deterministic."""
    from unidomain.fusion.quality import (
        RENAMED_TUNE_SOURCES,
        SOURCE_EDITS,
        STRUCTURE_TUNE,
        STRUCTURE_TUNE_SOURCES,
        generate_structure_tune,
    )
    from unidomain.pddl.reader import read_domain

    _apart_from_heldout(STRUCTURE_TUNE_SOURCES)
    others = {p for _, p in RENAMED_TUNE_SOURCES}
    assert not others & {p for _, p in STRUCTURE_TUNE_SOURCES}
    assert set(SOURCE_EDITS) <= {p for _, p in STRUCTURE_TUNE_SOURCES}
    data = _shared_data()
    sources = ["ipc-bag-barman", "ipc-storage"]
    truth = generate_structure_tune(data, tmp_path / "s", 3, sources)
    assert set(truth["sources"]) == set(sources)
    assert {v["half"] for v in truth["sources"].values()} == {STRUCTURE_TUNE}
    assert truth["sources"]["ipc-bag-barman"]["operators"] == 26
    for path in (tmp_path / "s").rglob("domain.pddl"):
        for op in read_domain(path).operators.values():
            names = [p.name for p in op.parameters]
            assert len(names) == len(set(names)), (path, op.name)
    assert truth == generate_structure_tune(data, tmp_path / "s2", 3, sources)


def test_direction_words_are_antonyms_even_run_together() -> None:
    from unidomain.fusion.normalize import Relation, name_key, relation

    assert relation(name_key("move_left"), name_key("moveright")) is Relation.ANTONYM
    assert relation(name_key("grasp-cart-above"), name_key("grasp_cart_below")) is (
        Relation.ANTONYM
    )
    assert relation(name_key("go_north"), name_key("go-south")) is Relation.ANTONYM


def test_antonym_operator_names_stay_apart_however_alike() -> None:
    """step_left and step_right over one static relation coincide as written: only the
    names tell the two directions apart, and they are antonyms."""
    count, decisions = _fuse(_grid("a", "adj", "step_left"), _grid("b", "adj", "step_right"))
    assert count == 2
    pair = [d for d in decisions if {d["left"], d["right"]} == {"step_left", "step_right"}]
    assert pair and pair[0]["verdict"] == "separate"
    assert "antonym operator names" in str(pair[0]["reason"])
    assert "evidence" in pair[0]


def test_self_merge_skips_antonym_operators() -> None:
    """Inside one node, step_left and step_right (disjoint demonstrations) are equal as
    written, but antonyms: they stay two operators."""
    from unidomain.fusion.merge import NodeReport, TypeSystem, self_merge

    emb, judge = make_embedder("hash"), StructuralJudge()
    off = FusionConfig(merge_operators=False)
    a = leaf_of(atomic("a", _grid("a", "adj", "step_left")))
    b = leaf_of(atomic("b", _grid("b", "adj", "step_right")))
    node, _ = fuse_pair(a, b, judge, emb, off, "n")
    assert len(node.domain.operators) == 2
    report = NodeReport()
    kept = self_merge(node, TypeSystem(node.domain.types), report)
    assert len(kept.domain.operators) == 2
    assert not any(d["verdict"] == "merge" for d in report.operator_decisions)


def test_given_predicates_keep_the_draw_but_not_the_renaming(tmp_path: Path) -> None:
    """`given_predicates` makes the same demonstrations with the same operator names, every
    predicate as its source declares it (name, argument order), so that operator errors left
    are the operator matching's own."""
    from unidomain.fusion.quality import generate_renamed_tune
    from unidomain.pddl.reader import read_domain

    data = _shared_data()
    sources = ["ipc-floortile"]
    full = generate_renamed_tune(data, tmp_path / "f", 2, sources)
    given = generate_renamed_tune(data, tmp_path / "g", 2, sources, given_predicates=True)
    assert given["given_predicates"] is True and "given_predicates" not in full

    def split(truth: dict[str, object], kind: str) -> dict[str, object]:
        nodes = truth["nodes"]
        assert isinstance(nodes, dict)
        return {r: n for r, n in nodes.items() if n["kind"] == kind}

    assert split(given, "o") == split(full, "o")  # same demonstrations, same operator names
    gp, fp = split(given, "p"), split(full, "p")
    assert all(r.split("/")[-1] == n["original"] for r, n in gp.items())
    assert all(n["order"] == sorted(n["order"]) for n in gp.values())
    # the full draw renamed or permuted some of the same predicates
    assert any(
        r.split("/")[-1] != n["original"] or n["order"] != sorted(n["order"]) for r, n in fp.items()
    )
    source = read_domain(data / full["sources"]["ipc-floortile"]["origin"])
    ops = split(given, "o")
    for leaf in given["sources"]["ipc-floortile"]["atomic_domains"]:
        dom = read_domain(tmp_path / "g" / "ipc-floortile" / leaf / "domain.pddl")
        other = read_domain(tmp_path / "f" / "ipc-floortile" / leaf / "domain.pddl")
        wanted = {
            lit.predicate
            for r, n in ops.items()
            if r.split("/")[0] == leaf
            for lit in source.operators[str(n["original"])].literals()
        }
        assert set(dom.predicates) == wanted
        assert len(other.predicates) == len(wanted)
        for name, pred in dom.predicates.items():
            assert pred.types == source.predicates[name].types


def test_predicates_an_operator_shares_a_name_with_stay_in_the_truth(tmp_path: Path) -> None:
    """Truth references are names, and floortile's demonstrations call an action and a
    relation alike (`down`); the operator's entry takes `nodes`, the predicate's is kept
    apart, and `truth_by_kind` scores both."""
    from unidomain.fusion.quality import generate_extra_tune, truth_by_kind
    from unidomain.pddl.reader import read_domain

    out = tmp_path / "e"
    truth = generate_extra_tune(_shared_data(), out, 1, ["ipc-floortile"])
    shared = set()
    for leaf in truth["sources"]["ipc-floortile"]["atomic_domains"]:
        dom = read_domain(out / "ipc-floortile" / leaf / "domain.pddl")
        shared |= {f"{leaf}/{n}".lower() for n in set(dom.predicates) & set(dom.operators)}
    assert shared  # the draw has such names
    hidden = {r.lower(): n for r, n in truth["shadowed_predicates"].items()}
    assert set(hidden) == shared and {n["kind"] for n in hidden.values()} == {"p"}
    by_kind = truth_by_kind(truth)
    assert shared <= set(by_kind["p"]) and shared <= set(by_kind["o"])
    assert all(by_kind["o"][r]["kind"] == "o" for r in shared)
    assert len(by_kind["p"]) + len(by_kind["o"]) == len(truth["nodes"]) + len(hidden)


def _domain(text: str) -> Domain:
    res = parse_domain(text, "t.pddl")
    assert isinstance(res.model, Domain) and res.ok
    return res.model


_LIFT = """(define (domain lift) (:requirements :typing)
  (:types floor box)
  (:predicates (at ?f - floor) (above ?a ?b - floor) (heavy ?b - box) (light ?b - box)
               (held ?b - box) (lit ?f - floor))
  (:action up :parameters (?x ?y - floor)
    :precondition (and (at ?x) (above ?y ?x)) :effect (and (at ?y) (not (at ?x))))
  (:action down :parameters (?y ?x - floor)
    :precondition (and (above ?y ?x) (at ?y)) :effect (and (not (at ?y)) (at ?x)))
  (:action grab-heavy :parameters (?b - box)
    :precondition (heavy ?b) :effect (held ?b))
  (:action grab-light :parameters (?b - box)
    :precondition (light ?b) :effect (held ?b))
  EXTRA)"""


def test_lookalike_operators_mirror_each_other_with_names_blind() -> None:
    """up / down read one `above` in the two orders; grab-heavy / grab-light require two
    interchangeable type-like facts: with predicate names blind, each pair is alike."""
    assert lookalike_operators(_domain(_LIFT.replace("EXTRA", ""))) == {
        "down": ("up",),
        "up": ("down",),
        "grab-heavy": ("grab-light",),
        "grab-light": ("grab-heavy",),
    }


def test_one_operator_can_break_a_mirror_for_the_whole_domain() -> None:
    """An operator that reads `above` one way only (light the floor above) tells its two
    argument positions apart, and with them up from down; a second `heavy` user does the same
    for the grabs."""
    extra = """(:action light-on :parameters (?x ?y - floor)
    :precondition (and (at ?x) (above ?y ?x)) :effect (lit ?y))
  (:action drop-heavy :parameters (?b - box)
    :precondition (and (heavy ?b) (held ?b)) :effect (not (held ?b)))"""
    assert lookalike_operators(_domain(_LIFT.replace("EXTRA", extra))) == {}


def test_lookalike_operators_of_real_domains() -> None:
    """Floortile's four moves and four paints mirror each other; rover's rock and soil
    families are interchangeable; logistics' loads differ in type-like facts that other
    operators tell apart (a truck drives in a city, an airplane flies between airports);
    termes' moves up and down are told apart by the blocks placed, which read `succ` one way."""
    data = _shared_data()
    floor = lookalike_operators(
        load_source(data, "planetarium/planetarium/domains/floor-tile.pddl")
    )
    assert floor["up"] == ("down", "left", "right")
    assert floor["paint-up"] == ("paint-down", "paint-left", "paint-right")
    assert "change-color" not in floor
    rover = lookalike_operators(load_source(data, "planetarium/planetarium/domains/rover.pddl"))
    assert rover == {
        "communicate_rock_data": ("communicate_soil_data",),
        "communicate_soil_data": ("communicate_rock_data",),
        "sample_rock": ("sample_soil",),
        "sample_soil": ("sample_rock",),
    }
    termes = "ipc-downward-benchmarks/termes-opt18-strips/domain.pddl"
    assert lookalike_operators(load_source(data, termes)) == {}
    logistics = "ipc-downward-benchmarks/logistics00/domain.pddl"
    assert lookalike_operators(load_source(data, logistics)) == {}
