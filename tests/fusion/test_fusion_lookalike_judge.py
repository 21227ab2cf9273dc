"""`--judge llm` in structural mode: look-alike operators whose names leave open which is which
go to the model, batched, and its answer decides both the operators and their predicates."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from fusion_testutil import atomic

from unidomain.domains.atomic import AtomicDomain
from unidomain.domains.fused import FusedDomain
from unidomain.fusion.embeddings import HashEmbedder
from unidomain.fusion.judges import CascadeJudge, LLMJudge, StructuralJudge
from unidomain.fusion.judges.structural.contrasts import Contrasts, learn_contrasts, marked_key
from unidomain.fusion.merge import FusionConfig, _unnamed_mirror, fuse_pair
from unidomain.fusion.tree import leaf_of
from unidomain.pddl.model import Operator
from unidomain.testing.scripted import Reply, Script

fakeserver = pytest.importorskip("unidomain.testing.fakeserver")

_TENT = """(:action {name} :parameters (?p - person ?t - tent ?l - place)
    :precondition (and (at_person ?p ?l) (at_tent ?t ?l) ({before} ?t))
    :effect (and ({after} ?t) (not ({before} ?t))))"""


def _tents(ident: str, up: str, down: str, raise_op: str, lower_op: str) -> AtomicDomain:
    """A hiker who puts a tent up (`raise_op`: `down` becomes `up`) and takes it down."""
    ops = (
        _TENT.format(name=raise_op, before=down, after=up),
        _TENT.format(name=lower_op, before=up, after=down),
    )
    text = f"""(define (domain {ident}) (:requirements :strips :typing)
  (:types person tent place)
  (:predicates (at_person ?p - person ?l - place) (at_tent ?t - tent ?l - place)
    ({up} ?t - tent) ({down} ?t - tent))
  {ops[0]}
  {ops[1]})"""
    return atomic(ident, text)


# Another author's tent: `pitch` and `strike` are what one does to a tent, which no lexicon
# entry or frequent WordNet sense relates to up and down.
LEFT = _tents("a", "up", "down", "put_up", "put_down")
RIGHT = _tents("b", "pitched", "struck", "pitch_shelter", "strike_shelter")
_SAME = {("put_up", "pitch_shelter"), ("put_down", "strike_shelter")}
_PAIR = re.compile(
    r"Pair (\d+)\nAction from model A:\s*\(:action (\S+).*?model B:\s*\(:action (\S+)", re.S
)


class TentExpert(Script):
    """Answers like a chatty model that knows tents: a pitched tent is up, a struck one down.
    A batch reply is a fenced list with a trailing comma; a single reply is prose then JSON."""

    def next_reply(self, stage: str | None, text: str) -> Reply | None:
        """One answer to a `fusion_judge` prompt."""
        del stage
        pairs = _PAIR.findall(text)
        if pairs:
            rows = [
                {
                    "pair": int(i),
                    "merge": (a, b) in _SAME,
                    "name": a if (a, b) in _SAME else "",
                    "comment": "pitching a tent puts it up" if (a, b) in _SAME else "opposite",
                }
                for i, a, b in pairs
            ]
            body = json.dumps(rows, indent=1)[:-2] + ",\n]"
            return Reply.answer(f"Sure! Going through them:\n```json\n{body}\n```")
        m = re.search(r"model A:\s*\(:action (\S+).*?model B:\s*\(:action (\S+)", text, re.S)
        same = m is not None and (m.group(1), m.group(2)) in _SAME
        return Reply.answer(
            f'I think so.\n{{"merge": {json.dumps(same)}, "name": "", "comment": "."}}'
        )


def _fuse(judge: object) -> tuple[FusedDomain, object]:
    learned = learn_contrasts([("a", LEFT.domain), ("b", RIGHT.domain)])
    cfg = FusionConfig(structural_operators=True, learned=learned)
    return fuse_pair(leaf_of(LEFT), leaf_of(RIGHT), judge, HashEmbedder(), cfg, "m")  # type: ignore[arg-type]


def _groups(fused: FusedDomain, kind: str) -> set[frozenset[str]]:
    table = fused.meta.predicates if kind == "p" else fused.meta.operators
    return {frozenset(s.split("/")[-1] for s in info.sources) for info in table.values()}


def test_structure_alone_keeps_unnamed_lookalikes_apart() -> None:
    fused, report = _fuse(StructuralJudge())
    assert len(fused.domain.operators) == 4 and len(fused.domain.predicates) == 6
    reasons = {d["reason"] for d in report.operator_decisions}  # type: ignore[attr-defined]
    assert any("look-alike operators" in r for r in reasons)


def test_the_model_settles_lookalikes_in_one_batch(tmp_path: Path) -> None:
    with fakeserver.fake_openai_server(TentExpert()) as server:
        client = fakeserver.client_for(server, tmp_path / "cache")
        llm = LLMJudge(client, batch_size=8)
        judge = CascadeJudge(StructuralJudge(), llm, mixed_only=True)
        fused, report = _fuse(judge)
        client.close()
        prompts = [r.text for r in server.chat_requests]
    assert _groups(fused, "o") == {
        frozenset({"put_up", "pitch_shelter"}),
        frozenset({"put_down", "strike_shelter"}),
    }
    assert {frozenset({"up", "pitched"}), frozenset({"down", "struck"})} <= _groups(fused, "p")
    # the four look-alike pairs went out together, as predicate evidence, in one call
    batches = [p for p in prompts if "Pair 4\n" in p and "look-alike" in p]
    assert len(batches) == 1 and "Pair 5\n" not in batches[0]
    assert judge.counts()["lookalikes_asked"] == 4
    assert llm.stats.llm_calls == len(prompts) == 1  # and the operators are not asked again
    assert llm.stats.batch_unusable == 0
    asked = [d for d in report.operator_decisions if d.get("evidence", {}).get("lookalike")]  # type: ignore[attr-defined]
    assert sorted((d["left"], d["right"], d["verdict"]) for d in asked) == [
        ("put_down", "pitch_shelter", "separate"),
        ("put_down", "strike_shelter", "merge"),
        ("put_up", "pitch_shelter", "merge"),
        ("put_up", "strike_shelter", "separate"),
    ]


def test_an_unusable_batch_keeps_lookalikes_apart(tmp_path: Path) -> None:
    with fakeserver.fake_openai_server() as server:
        server.add("I am not sure what you mean by look-alike.", repeat_last=True)
        client = fakeserver.client_for(server, tmp_path / "cache")
        judge = CascadeJudge(StructuralJudge(), LLMJudge(client, batch_size=8), mixed_only=True)
        fused, _ = _fuse(judge)
        client.close()
    assert len(fused.domain.operators) == 4
    assert judge.counts()["unusable_answers"] >= 4


def _ops(text: str) -> dict[str, Operator]:
    return atomic("x", text).domain.operators


_LOAD = """(:action {name} :parameters (?o - obj ?v - obj ?l - obj)
    :precondition (and ({kind} ?v) (pkg ?o) (at ?o ?l) (at ?v ?l))
    :effect (and (in ?o ?v) (not (at ?o ?l))))"""


def _loader(ident: str, ops: dict[str, str]) -> str:
    body = "\n  ".join(_LOAD.format(name=n, kind=k) for n, k in ops.items())
    kinds = " ".join(f"({k} ?x)" for k in sorted(set(ops.values())))
    return f"""(define (domain {ident}) (:requirements :strips)
  (:predicates (pkg ?x) (at ?x ?y) (in ?x ?y) {kinds})
  {body})"""


@pytest.mark.parametrize(
    ("name", "settled"),
    [
        ("put_into_lorry", True),  # lorry: a truck (WordNet), not an airplane
        ("load_van", True),  # van: no airplane, and one sense of van is a truck
        ("load_jet", False),  # a jet is an airplane: the truck's mirror
        ("stow_thing", False),  # says neither
    ],
)
def test_the_thesaurus_says_which_lookalike_a_name_means(name: str, settled: bool) -> None:
    corpus = _loader("l", {"load_truck": "truck", "load_airplane": "airplane"})
    told = learn_contrasts([("l", atomic("l", corpus).domain)])
    assert told.telling(_ops(corpus)["load_truck"]) == (("airplane", "truck"),)
    truck = _ops(corpus)["load_truck"]
    other = _ops(_loader("r", {name: "kind"}))[name]
    refused = _unnamed_mirror(truck, other, frozenset(), True, told)
    assert (refused is None) is settled
    assert _unnamed_mirror(truck, other, frozenset(), False, told) is not None  # no thesaurus
    assert isinstance(told, Contrasts) and marked_key(name, frozenset()).concepts


_STACK = """(define (domain {ident}) (:requirements :strips :typing) (:types block)
  (:predicates (holding ?x - block) (clear ?x - block) ({decl}))
  (:action stack :parameters (?x - block ?y - block)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and {lit} (clear ?x) (not (holding ?x)) (not (clear ?y)))))"""


@pytest.mark.parametrize(("answered", "order"), [(None, (1, 0)), ([0, 1], (0, 1))])
def test_a_merge_without_an_argument_order_takes_the_one_roles_fit(
    answered: list[int] | None, order: tuple[int, ...]
) -> None:
    """`below ?b ?a` is `above ?a ?b` read the other way round: the stacked block is its
    second argument. A model that merges them and gives no order gets the order the roles
    show; one it gives stands."""
    from unidomain.domains.normalize import name_key
    from unidomain.fusion.judges import PredicateAnswer, PredicateQuestion, type_orders
    from unidomain.fusion.merge import TypeSystem
    from unidomain.fusion.roles import domain_roles

    left = atomic(
        "l", _STACK.format(ident="l", decl="above ?a - block ?b - block", lit="(above ?x ?y)")
    )
    right = atomic(
        "r", _STACK.format(ident="r", decl="below ?b - block ?a - block", lit="(below ?y ?x)")
    )
    lp, rp = left.domain.predicates["above"], right.domain.predicates["below"]
    q = PredicateQuestion(
        lp,
        rp,
        name_key("above"),
        name_key("below"),
        domain_roles(left.domain)["above"],
        domain_roles(right.domain)["below"],
        frozenset(),
        frozenset(),
        type_orders(lp, rp, TypeSystem({}).compatible),
        0.4,
    )
    answer = PredicateAnswer(merge=True, name="above", argument_order=answered, comment="same")
    d = LLMJudge(client=None)._predicate_decision(q, answer)  # type: ignore[arg-type]
    assert d.merge and d.order == order


_WALK = """(:action {name} :parameters (?p - person ?a - place ?b - place)
    :precondition (and ({at} ?p ?a) (trail ?a ?b))
    :effect (and ({at} ?p ?b) (not ({at} ?p ?a))))"""


def _camper(ident: str, at: str, up: str, down: str, raise_op: str, walk_op: str) -> AtomicDomain:
    """A hiker who walks (`walk_op`) and puts a tent up, where `at` says where people are."""
    tent = _TENT.format(name=raise_op, before=down, after=up).replace("at_person", at)
    text = f"""(define (domain {ident}) (:requirements :strips :typing)
  (:types person tent place)
  (:predicates ({at} ?p - person ?l - place) (at_tent ?t - tent ?l - place)
    (trail ?a - place ?b - place) ({up} ?t - tent) ({down} ?t - tent))
  {tent}
  {_WALK.format(name=walk_op, at=at)})"""
    return atomic(ident, text)


class Skeptic(Script):
    """A model that takes no two look-alikes for one action (a fenced list, chatter around)."""

    def next_reply(self, stage: str | None, text: str) -> Reply | None:
        """`merge: false` for every pair of the prompt."""
        del stage
        rows = [
            {"pair": int(i), "merge": False, "comment": "no"} for i, _, _ in _PAIR.findall(text)
        ]
        return Reply.answer(f"Here you go:\n```json\n{json.dumps({'answers': rows})}\n```\nBye")


def test_a_lookalike_the_model_refused_is_no_evidence_in_later_rounds(tmp_path: Path) -> None:
    """Round 1 merges where people are (the walks coincide) and asks about the tents; round 2
    finds the tents coinciding again: the model's no still holds."""
    left = _camper("a", "at_person", "up", "down", "put_up", "walk")
    right = _camper("b", "stands_on", "pitched", "struck", "pitch_shelter", "hike")
    corpus = [("a", left.domain), ("b", right.domain), ("c", LEFT.domain)]
    cfg = FusionConfig(structural_operators=True, learned=learn_contrasts(corpus))
    with fakeserver.fake_openai_server(Skeptic()) as server:
        client = fakeserver.client_for(server, tmp_path / "cache")
        judge = CascadeJudge(StructuralJudge(), LLMJudge(client, batch_size=8), mixed_only=True)
        fused, _ = fuse_pair(leaf_of(left), leaf_of(right), judge, HashEmbedder(), cfg, "m")
        client.close()
    assert frozenset({"at_person", "stands_on"}) in _groups(fused, "p")
    assert frozenset({"walk", "hike"}) in _groups(fused, "o")
    assert judge.counts()["lookalikes_asked"] == 1
    assert not any({"up", "pitched"} <= g for g in _groups(fused, "p"))
    assert not any({"put_up", "pitch_shelter"} <= g for g in _groups(fused, "o"))
