"""A model's "merge" is checked against structure: refused pairs stay apart, names keep meaning."""

from __future__ import annotations

from fusion_testutil import atomic

from unidomain.embeddings import HashEmbedder
from unidomain.fusion.judges import (
    JUDGES,
    Decision,
    OperatorQuestion,
    PredicateQuestion,
    StructureChecked,
    Verdict,
)
from unidomain.fusion.pair import fuse_pair
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import leaf_of

LEFT = """(define (domain l) (:requirements :strips :typing) (:types drawer cloth)
  (:predicates (handempty) (opened ?d - drawer) (folded ?c - cloth))
  (:action open_drawer :parameters (?d - drawer)
    :precondition (and (handempty) (not (opened ?d))) :effect (opened ?d))
  (:action fold_cloth :parameters (?c - cloth)
    :precondition (handempty) :effect (folded ?c)))"""
RIGHT = """(define (domain r) (:requirements :strips :typing) (:types drawer cloth)
  (:predicates (hand_free) (closed ?d - drawer) (crumpled ?c - cloth))
  (:action close_drawer :parameters (?d - drawer)
    :precondition (and (hand_free) (not (closed ?d))) :effect (closed ?d))
  (:action crumple :parameters (?c - cloth)
    :precondition (hand_free) :effect (crumpled ?c)))"""


class YesToAll:
    """A judge that answers "merge" to every pair with one meaningless name, as a small model
    did in a recorded run."""

    name = "llm"

    def __init__(self) -> None:
        self.asked = 0

    def judge_predicates(self, _q: PredicateQuestion) -> Decision:
        self.asked += 1
        return Decision(Verdict.MERGE, False, self.name, "same", "handstate", None)

    def judge_operators(self, _q: OperatorQuestion) -> Decision:
        self.asked += 1
        return Decision(Verdict.MERGE, False, self.name, "same", "do_it")


def _fuse(judge: object) -> tuple[set[str], list[dict[str, object]]]:
    left, right = leaf_of(atomic("l", LEFT)), leaf_of(atomic("r", RIGHT))
    cfg = FusionConfig(tau_predicates=-1.0, tau_operators=-1.0)
    fused, report = fuse_pair(left, right, judge, HashEmbedder(), cfg, "n")  # type: ignore[arg-type]
    return set(fused.domain.predicates), report.predicate_decisions


def test_unchecked_yes_merges_antonyms() -> None:
    """The failure being guarded against: without the check, antonyms become one predicate."""
    preds, _ = _fuse(YesToAll())
    assert not {"opened", "closed"} <= preds


def test_checked_judge_vetoes_antonyms_and_keeps_names() -> None:
    inner = YesToAll()
    judge = StructureChecked(inner)
    preds, decisions = _fuse(judge)
    assert inner.asked > 0
    assert {"opened", "closed"} <= preds  # antonyms stay apart
    vetoed = [d for d in decisions if "vetoed by structure" in str(d["reason"])]
    assert any({d["left"], d["right"]} == {"opened", "closed"} for d in vetoed)
    assert all(d["verdict"] == "separate" for d in vetoed)
    assert {"left": "opened", "right": "closed"}.items() <= next(
        v for v in judge.vetoes if v["left"] == "opened"
    ).items()
    # hand_free / handempty say the same: merged, under one of their own names
    assert "handstate" not in preds
    assert len({"handempty", "hand_free"} & preds) == 1
    assert judge.counts()["vetoed_merges"] == len(judge.vetoes) > 0


def test_llm_only_is_checked() -> None:
    class Source:
        def client(self) -> object:
            return object()

    judge = JUDGES["llm-only"](Source())
    assert isinstance(judge, StructureChecked)
