"""The `--judge llm` cascade asks only about pairs whose structural evidence is mixed."""

from __future__ import annotations

from typing import Any

from fusion_testutil import atomic
from test_llm_judge import A, B

from unidomain.embeddings import HashEmbedder
from unidomain.fusion.judges import (
    JUDGES,
    CascadeJudge,
    Decision,
    OperatorQuestion,
    PredicateQuestion,
    StructuralJudge,
    Verdict,
)
from unidomain.fusion.pair import fuse_pair
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import leaf_of

# Two unused predicates with unrelated names: uncertain, but nothing speaks for merging them.
A2 = A.replace("(hand_free)", "(hand_free) (dirty ?c - cup)", 1)
B2 = B.replace("(handempty)", "(handempty) (sparkling ?c - cup)", 1)


class Recorder:
    """A second judge that records what it is asked and always keeps pairs apart."""

    name = "recorder"

    def __init__(self) -> None:
        self.asked: list[tuple[str, str]] = []

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        self.asked.append((q.left.name, q.right.name))
        return Decision(Verdict.SEPARATE, False, self.name, "asked")

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        self.asked.append((q.left.name, q.right.name))
        return Decision(Verdict.SEPARATE, False, self.name, "asked")


def _fuse(mixed_only: bool) -> tuple[CascadeJudge, Recorder, list[dict[str, object]]]:
    rec = Recorder()
    judge = CascadeJudge(StructuralJudge(), rec, mixed_only=mixed_only)
    _, report = fuse_pair(
        leaf_of(atomic("a", A2)),
        leaf_of(atomic("b", B2)),
        judge,
        HashEmbedder(),
        FusionConfig(),
        "m",
    )
    return judge, rec, report.predicate_decisions


def test_one_sided_pairs_are_kept_apart_without_a_call() -> None:
    old, old_rec, _ = _fuse(False)
    new, new_rec, decisions = _fuse(True)
    assert ("dirty", "sparkling") in old_rec.asked
    assert ("dirty", "sparkling") not in new_rec.asked
    # The converse-named pair (on_rack / rack_supports) has evidence both ways: still asked.
    assert ("on_rack", "rack_supports") in new_rec.asked
    assert new.counts() == {
        "decided_structurally": old.decided_first,
        "skipped_one_sided": 1,
        "asked": old.passed_on - 1,
        "unusable_answers": 0,
    }
    (skipped,) = [d for d in decisions if d["left"] == "dirty"]
    assert skipped["judge"] == "structural" and skipped["verdict"] == "separate"
    assert "one-sided evidence, not asked; against: names share no concept" in str(
        skipped["reason"]
    )


def test_registry_cascade_asks_mixed_pairs_only() -> None:
    class Source:
        def client(self) -> object:
            return object()

    judge = JUDGES["llm"](Source())
    assert isinstance(judge, CascadeJudge) and judge.mixed_only


def _stepping(ident: str, args: str) -> str:
    """A robot stepping up a static `above` relation, written `(above <args>)`."""
    return f"""(define (domain {ident}) (:requirements :strips :typing) (:types cell robot)
  (:predicates (robot_at ?r - robot ?c - cell) (above ?a ?b - cell))
  (:action climb :parameters (?r - robot ?from ?to - cell)
    :precondition (and (robot_at ?r ?from) (above {args}))
    :effect (and (robot_at ?r ?to) (not (robot_at ?r ?from)))))"""


def test_a_guessed_line_up_of_static_relations_is_asked_about() -> None:
    """Two demonstrations write one static relation either way round (`above ?to ?from`,
    `above ?from ?to`); the same name merges them, but which way they line up is a guess
    (several orders fit the types, and roles read off look-alike actions point both ways).
    The structural judge alone is certain; the `--judge llm` cascade asks (a second judge can
    read the line-up off the declarations), and not about a relation whose types fix it."""
    left = leaf_of(atomic("a", _stepping("a", "?to ?from")))
    right = leaf_of(atomic("b", _stepping("b", "?from ?to")))
    cfg = FusionConfig()
    _, report = fuse_pair(left, right, StructuralJudge(), HashEmbedder(), cfg, "s")
    (above,) = [d for d in report.predicate_decisions if d["left"] == "above"]
    assert above["certain"] is True and above["judge"] == "structural"
    for mixed_only, wanted in ((True, [("above", "above")]), (False, [])):
        rec = Recorder()
        judge = CascadeJudge(StructuralJudge(), rec, mixed_only=mixed_only)
        fuse_pair(left, right, judge, HashEmbedder(), cfg, "c")
        # robot_at's types fix its order: never asked; the old cascade trusts the name
        assert [a for a in rec.asked if a[0] in ("above", "robot_at")] == wanted
    reasons = predicate_signals_of(left, right, "above")
    assert any("argument order a guess" in c for c in reasons[1])
    assert not predicate_signals_of(left, right, "robot_at")[1]


def predicate_signals_of(left: Any, right: Any, name: str) -> tuple[tuple[str, ...], ...]:
    """The cascade's signals for the pair (`name`, `name`), caught as the cascade asks."""
    import unidomain.fusion.judges.cascade as cascade_module

    caught: dict[str, tuple[tuple[str, ...], ...]] = {}
    real = cascade_module.predicate_signals

    def spy(q: PredicateQuestion) -> tuple[tuple[str, ...], tuple[str, ...]]:
        out = real(q)
        caught.setdefault(q.left.name, out)
        return out

    cascade_module.predicate_signals = spy  # type: ignore[assignment]
    try:
        judge = CascadeJudge(StructuralJudge(), Recorder(), mixed_only=True)
        fuse_pair(left, right, judge, HashEmbedder(), FusionConfig(), "x")
    finally:
        cascade_module.predicate_signals = real  # type: ignore[assignment]
    return caught.get(name, ((), ()))
