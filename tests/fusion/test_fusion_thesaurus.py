"""The WordNet thesaurus (fusion/thesaurus.py) and what fusion does with it."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from fusion_testutil import atomic, judge_pair

from unidomain.domains.normalize import name_key
from unidomain.errors import InputError
from unidomain.fusion.embeddings import make_embedder
from unidomain.fusion.judges import PredicateQuestion, StructuralJudge, type_orders
from unidomain.fusion.judges.structural.thesaurus import (
    kind_words,
    load_thesaurus,
    name_link,
    names_apart,
    names_opposed,
    read_thesaurus,
    refining_kinds,
    refining_states,
    splitting,
)
from unidomain.fusion.merge import FusionConfig, TypeSystem, fuse_pair
from unidomain.fusion.roles import PredicateRoles
from unidomain.fusion.tree import leaf_of

# name -> (words, [(pointer symbol, target name)]): a tiny noun WordNet
_NOUNS = {
    "vehicle": (["vehicle"], []),
    "motor": (["motor_vehicle"], [("@", "vehicle")]),
    "truck": (["truck", "motortruck"], [("@", "motor")]),
    "lorry": (["lorry", "camion"], [("@", "truck")]),
    "craft": (["craft"], []),
    "aircraft": (["aircraft"], [("@", "craft")]),
    "airplane": (["airplane", "aeroplane", "plane"], [("@", "aircraft")]),
}


def _write_wordnet(folder: Path, newline: str) -> None:
    """WordNet database files for _NOUNS; offsets count bytes with "\\n" line ends, so a
    copy written with "\\r\\n" has offsets that no longer are byte positions."""
    folder.mkdir(parents=True)
    header = "  1 a license line\n"
    names = list(_NOUNS)

    def line(name: str, offsets: dict[str, int]) -> str:
        words, links = _NOUNS[name]
        ws = " ".join(f"{w} 0" for w in words)
        ps = " ".join(f"{sym} {offsets[t]:08d} n 0000" for sym, t in links)
        return f"{offsets[name]:08d} 06 n {len(words):02x} {ws} {len(links):03d} {ps} | gloss\n"

    offsets = dict.fromkeys(names, 0)
    at = len(header)
    for name in names:
        offsets[name] = at
        at += len(line(name, offsets))
    data = header + "".join(line(n, offsets) for n in names)
    (folder / "data.noun").write_bytes(data.replace("\n", newline).encode())
    index = {w: offsets[n] for n in names for w in _NOUNS[n][0]}
    rows = [f"{w} n 1 0 1 0 {off:08d}\n" for w, off in sorted(index.items())]
    (folder / "index.noun").write_text(header + "".join(rows))
    for pos in ("verb", "adj"):
        (folder / f"index.{pos}").write_text(header)
        (folder / f"data.{pos}").write_text(header)
    (folder / "noun.exc").write_text("lorries lorry\n")


@pytest.mark.parametrize("newline", ["\n", "\r\n"])
def test_a_small_wordnet_relates_kinds_of_things(tmp_path: Path, newline: str) -> None:
    folder = tmp_path / "wordnet-9.9"
    _write_wordnet(folder, newline)
    th = read_thesaurus(folder)
    assert th.version == "wordnet-9.9"
    assert th.related("truck", "lorry") and th.related("lorries", "motortruck")
    assert th.related("plane", "airplane")  # one synset
    assert not th.related("truck", "airplane")
    assert th.distant("truck", "airplane") and not th.distant("lorry", "vehicle")
    assert not th.distant("truck", "zeppelin")  # an unknown word is never distant
    assert name_link(th, "in_lorry", "inside_truck") == "lorry ~ truck"
    assert names_apart(th, "load_truck", "load_airplane") == "truck / airplane"


def test_a_folder_that_is_not_wordnet_is_an_input_error(tmp_path: Path) -> None:
    (tmp_path / "index.noun").write_text("truck n x\n")
    with pytest.raises(InputError, match="not a WordNet database folder"):
        read_thesaurus(tmp_path)


def test_the_installed_wordnet() -> None:
    th = load_thesaurus()
    assert th.related("truck", "lorry") and th.related("jet", "airplane")
    assert th.related("drink", "beverage") and th.related("decant", "pour")
    assert th.distant("truck", "airplane") and not th.distant("city", "town")
    assert not th.known("at") and not th.known("zzyzx")  # short and unknown words


@pytest.mark.parametrize(
    ("word", "kind"),
    [("truck", True), ("plane", True), ("jet", True), ("ball", True), ("parked", False),
     ("idle", False), ("intact", False), ("capable", False), ("undo", False), ("zzyzx", False)],
)  # fmt: skip
def test_only_nouns_name_kinds(word: str, kind: bool) -> None:
    """A noun with more senses than its adjective names a kind; states and verbs do not."""
    assert load_thesaurus().noun_like(word) is kind


def test_kind_words_need_every_distinct_word_to_be_a_kind() -> None:
    th = load_thesaurus()
    assert kind_words(th, "in_truck", "in_airplane")
    assert not kind_words(th, "parked", "stopped")  # states: WordNet distance means little
    assert not kind_words(th, "at_truck", "at_truck")  # nothing distinct
    # nouns too, and distant in WordNet, but the skill lexicon has both for picking up
    assert th.noun_like("grab") and th.noun_like("grasp") and th.distant("grab", "grasp")
    assert not kind_words(th, "grab", "grasp")
    assert kind_words(th, "grab_truck", "grasp_airplane")  # a kind still tells these apart


@pytest.mark.parametrize(
    ("a", "b", "opposed"),
    [("loose", "tight", True), ("slack", "tight", True), ("open", "closed", True),
     ("lorry", "truck", False), ("free", "vacant", False), ("loaded", "full", False)],
)  # fmt: skip
def test_antonyms_count_a_frequent_sense_against_any_sense(a: str, b: str, opposed: bool) -> None:
    """`tight` (frequent) is WordNet's antonym of a rare sense of `loose`: still antonyms."""
    th = load_thesaurus()
    assert th.opposite(a, b) is opposed and th.opposite(b, a) is opposed
    assert (names_opposed(th, f"nut_{a}", f"nut_{b}") is not None) is opposed


def test_predicates_wordnet_calls_antonyms_are_refused() -> None:
    q = replace(_kind_question(("pre", "add")), opposed="slack / tight")
    assert "antonyms the thesaurus knows (slack / tight)" in (StructuralJudge.refusal(q) or "")


@pytest.mark.parametrize(
    ("token", "pieces"),
    [("coatup", {"coat", "up"}), ("spraystarboard", {"spray", "starboard"}),
     ("bothas", {"bot", "has"}), ("haverockanalysis", {"have", "rock", "analysis"}),
     ("planet", set()), ("zzyzxqq", set())],
)  # fmt: skip
def test_wordnet_splits_run_together_names(token: str, pieces: set[str]) -> None:
    """Fewest WordNet words, then the longest shortest one; a WordNet word stays whole."""
    assert splitting(load_thesaurus(), [token], frozenset()) == pieces


def test_a_token_the_names_already_split_is_left_to_them() -> None:
    """`basepos` is base + pos where the names write `base_pos`; WordNet alone would have
    chosen bas + epos."""
    th = load_thesaurus()
    assert splitting(th, ["basepos"], frozenset({"base", "pos"})) == frozenset()
    assert splitting(th, ["basepos"], frozenset()) != frozenset({"base", "pos"})


def _kind_question(roles: tuple[str, ...], arity: int = 1) -> PredicateQuestion:
    params = " ".join(f"?x{i}" for i in range(arity))
    ld = atomic("l", f"(define (domain l) (:predicates (truck {params})))").domain
    rd = atomic("r", f"(define (domain r) (:predicates (airplane {params})))").domain
    lp, rp = ld.predicates["truck"], rd.predicates["airplane"]
    profile = frozenset(("load", r) for r in roles)
    return PredicateQuestion(
        lp,
        rp,
        name_key("truck"),
        name_key("airplane"),
        PredicateRoles(profile, used=True),
        PredicateRoles(profile, used=True),
        frozenset(),
        frozenset(),
        type_orders(lp, rp, TypeSystem({}).compatible),
        0.5,
        apart="truck / airplane",
        kinds=True,
    )


def test_kinds_the_thesaurus_tells_apart_are_refused() -> None:
    assert "kinds the thesaurus tells apart" in (
        StructuralJudge.refusal(_kind_question(("pre",))) or ""
    )
    assert StructuralJudge.refusal(_kind_question(("pre", "add"))) is None  # not a kind
    assert StructuralJudge.refusal(_kind_question(("pre",), arity=2)) is None
    # states the thesaurus calls distant are no kinds: their words decide nothing
    assert StructuralJudge.refusal(replace(_kind_question(("pre",)), kinds=False)) is None


_LOADS = """(define (domain DOM) (:requirements :strips)
  (:predicates (KIND ?v) (at ?x ?l) (in ?x ?v))
  (:action load_KIND :parameters (?x ?v ?l)
    :precondition (and (KIND ?v) (at ?x ?l) (at ?v ?l))
    :effect (and (in ?x ?v) (not (at ?x ?l)))))"""


@pytest.mark.parametrize(("thesaurus", "merged"), [(True, False), (False, True)])
def test_structure_alone_does_not_make_a_truck_a_plane(thesaurus: bool, merged: bool) -> None:
    """Loading a truck and loading an airplane coincide once `truck` reads as `airplane`:
    structure alone would merge the kinds; the thesaurus keeps them apart."""
    cfg = FusionConfig(structural_operators=True, thesaurus=thesaurus)
    left = leaf_of(atomic("a", _LOADS.replace("DOM", "a").replace("KIND", "truck")))
    right = leaf_of(atomic("b", _LOADS.replace("DOM", "b").replace("KIND", "airplane")))
    node, report = fuse_pair(left, right, StructuralJudge(), make_embedder("hash"), cfg, "n")
    assert ("airplane" in node.domain.predicates) is not merged
    assert (len(node.domain.operators) == 1) is merged
    assert ("thesaurus" in cfg.to_json()) and (cfg.to_json()["thesaurus"] is not None) is thesaurus
    if not merged:
        vetoes = [d for d in report.predicate_decisions if "tells apart" in d["reason"]]
        assert vetoes and vetoes[0]["evidence"]["thesaurus_apart"] == "truck / airplane"


@pytest.mark.parametrize(
    ("left_roles", "right_roles", "merge"),
    [
        ({("load", "pre")}, {("load", "pre")}, True),  # roles agree
        ({("load", "add")}, {("stow", "add")}, False),  # nothing in common
        ({("load", "pre")}, {("stow", "pre")}, True),  # kinds: only required, never changed
    ],
)
def test_names_the_thesaurus_links_merge_when_their_roles_agree_or_they_are_kinds(
    left_roles: set[tuple[str, str]], right_roles: set[tuple[str, str]], merge: bool
) -> None:
    ld = atomic("l", "(define (domain l) (:predicates (in_truck ?x ?v)))").domain
    rd = atomic("r", "(define (domain r) (:predicates (inside_lorry ?x ?v)))").domain
    lp, rp = ld.predicates["in_truck"], rd.predicates["inside_lorry"]
    q = PredicateQuestion(
        lp,
        rp,
        name_key("in_truck"),
        name_key("inside_lorry"),
        PredicateRoles(frozenset(left_roles), used=True),
        PredicateRoles(frozenset(right_roles), used=True),
        frozenset(),
        frozenset(),
        type_orders(lp, rp, TypeSystem({}).compatible),
        0.2,
        link="truck ~ lorry",
    )
    d = StructuralJudge().judge_predicates(q)
    assert d.merge is merge and not d.certain
    assert ("thesaurus relates" in d.reason) is merge


@pytest.mark.parametrize(("thesaurus", "operators"), [(True, 2), (False, 1)])
def test_operators_wordnet_calls_antonyms_stay_two(thesaurus: bool, operators: int) -> None:
    """Raising and lowering along a ladder of levels coincide once `next` is read the other
    way; WordNet lists raise / lower as antonyms, so they stay two operators."""
    up = """(define (domain u) (:requirements :strips)
  (:predicates (level ?l) (next ?a ?b))
  (:action raise :parameters (?l ?m)
    :precondition (and (level ?l) (next ?l ?m)) :effect (and (level ?m) (not (level ?l)))))"""
    down = up.replace("(domain u)", "(domain d)").replace("raise", "lower")
    down = down.replace("(next ?l ?m)", "(next ?m ?l)")
    cfg = FusionConfig(structural_operators=True, thesaurus=thesaurus)
    node, _ = fuse_pair(
        leaf_of(atomic("u", up)),
        leaf_of(atomic("d", down)),
        StructuralJudge(),
        make_embedder("hash"),
        cfg,
        "n",
    )
    assert len(node.domain.operators) == operators
    th = load_thesaurus()
    assert th.opposite("raise", "lower") and not th.opposite("raise", "lift")


@pytest.mark.parametrize(
    ("a", "b", "kinds"),
    [("in_municipality", "in", "municipality"), ("on", "on_table", "table"),
     ("located_at", "at", None), ("in_city", "at_city", None)],
)  # fmt: skip
def test_refining_kinds_are_the_nouns_a_longer_name_adds(a: str, b: str, kinds: str | None) -> None:
    assert refining_kinds(load_thesaurus(), a, b) == kinds


@pytest.mark.parametrize(("refined_by", "merged"), [("city", False), (None, True)])
def test_a_name_refined_by_a_kind_needs_agreeing_roles(
    refined_by: str | None, merged: bool
) -> None:
    """`in_city ?l ?c` is no `in ?p ?t` for their names alone when the longer adds a kind of
    thing: untyped domains name their kinds in predicates."""
    ld = atomic("l", "(define (domain l) (:predicates (in ?x ?y)))").domain
    rd = atomic("r", "(define (domain r) (:predicates (in_city ?x ?y)))").domain
    d = judge_pair(ld, rd, "in", "in_city", strict=True, refined_by=refined_by)
    assert d.merge is merged
    assert ("a kind of thing (city)" in d.reason) is not merged


@pytest.mark.parametrize(
    ("word", "state"),
    [("bare", True), ("unfilled", True), ("dirty", True), ("resting", False),
     ("located", False), ("top", False), ("truck", False), ("zzyzx", False)],
)  # fmt: skip
def test_state_words_are_adjectives_with_an_opposite(word: str, state: bool) -> None:
    """Mostly an adjective, and WordNet opposes a frequent sense to another."""
    assert load_thesaurus().state_with_opposite(word) is state


@pytest.mark.parametrize(
    ("a", "b", "states"),
    [("shaker_bare_level", "shaker_level", "bare"), ("resting_on", "on", None),
     ("bare_level", "unfilled_level", None)],
)  # fmt: skip
def test_refining_states_are_what_a_longer_name_adds(a: str, b: str, states: str | None) -> None:
    assert refining_states(load_thesaurus(), a, b) == states


@pytest.mark.parametrize(("refined_state", "merged"), [("bare", False), (None, True)])
def test_a_name_refined_by_an_opposed_state_needs_agreeing_roles(
    refined_state: str | None, merged: bool
) -> None:
    """`shaker_bare_level` is another fact than `shaker_level` unless roles say otherwise."""
    text = "(define (domain {d}) (:types shaker level) (:predicates ({p} ?s - shaker ?l - level)))"
    ld = atomic("l", text.format(d="l", p="shaker_level")).domain
    rd = atomic("r", text.format(d="r", p="shaker_bare_level")).domain
    d = judge_pair(
        ld, rd, "shaker_level", "shaker_bare_level", strict=True, refined_state=refined_state
    )
    assert d.merge is merged
    assert ("a state word the thesaurus opposes (bare)" in d.reason) is not merged
