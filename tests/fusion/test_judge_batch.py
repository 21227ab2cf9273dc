"""Batched `fusion_judge` calls: several pairs per call, read leniently, unusable ones fall back."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest
from fusion_testutil import atomic

from unidomain.embeddings import HashEmbedder
from unidomain.fusion.judges import (
    BatchAnswer,
    CascadeJudge,
    Decision,
    LLMJudge,
    StructuralJudge,
    Verdict,
)
from unidomain.fusion.judges.llm import _answers_by_pair
from unidomain.fusion.pair import fuse_pair
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import leaf_of

fakeserver = pytest.importorskip("unidomain.testing.fakeserver")

# Three predicate pairs the structural judge is unsure of, with evidence both ways: the
# converse-named rack pair and two same-named pairs whose roles conflict.
A = """(define (domain a) (:requirements :strips :typing) (:types cup rack)
  (:predicates (hand_free) (holding ?c - cup) (on_rack ?c - cup ?r - rack)
    (wet ?c - cup) (shiny ?c - cup))
  (:action take :parameters (?c - cup ?r - rack)
    :precondition (and (hand_free) (on_rack ?c ?r) (wet ?c) (shiny ?c))
    :effect (and (holding ?c) (not (wet ?c)) (not (shiny ?c)) (not (hand_free))
      (not (on_rack ?c ?r)))))"""
B = """(define (domain b) (:requirements :strips :typing) (:types cup rack)
  (:predicates (handempty) (grasping ?c - cup) (rack_supports ?r - rack ?c - cup)
    (wet ?c - cup) (shiny ?c - cup))
  (:action fetch :parameters (?x - cup ?y - rack)
    :precondition (and (handempty) (rack_supports ?y ?x) (wet ?x) (shiny ?x))
    :effect (and (grasping ?x) (wet ?x) (shiny ?x) (not (handempty))
      (not (rack_supports ?y ?x)))))"""

CHATTY = """Let me go through the pairs one by one.

```json
[
  {{"pair": "5", "merge": true, "name": "on_rack", "argument_order": [1, 0],
    "comment": "a rack supporting a cup is the cup on the rack"}},
  // pair 1 left out
  {{"pair": 3, "merge": false, "comment": "shiny is not wet"}},
  {{"index": 4, "merge": false, "comment": "wet is not shiny"}},
  {{"pair": 2, "merge": "perhaps", "comment": "not sure"}},
]
```
{tail}"""


def _fuse(
    tmp_path: Path, answer: str
) -> tuple[CascadeJudge, LLMJudge, list[dict[str, object]], object]:
    with fakeserver.fake_openai_server() as server:
        server.add(answer, stage="fusion_judge", match="model A predicate")
        server.add(json.dumps({"merge": False, "comment": "different"}), repeat_last=True)
        client = fakeserver.client_for(server, tmp_path / "cache")
        llm = LLMJudge(client, batch_size=8)
        judge = CascadeJudge(StructuralJudge(), llm, mixed_only=True)
        left, right = leaf_of(atomic("a", A)), leaf_of(atomic("b", B))
        fused, report = fuse_pair(left, right, judge, HashEmbedder(), FusionConfig(), "m")
        client.close()
    return judge, llm, report.predicate_decisions, (fused, server)


def test_one_call_for_the_predicate_pairs_answers_read_and_fallbacks_recorded(
    tmp_path: Path,
) -> None:
    judge, llm, decisions, (fused, server) = _fuse(tmp_path, CHATTY.format(tail="Hope it helps."))
    batch = [r for r in server.chat_requests if "model A predicate" in r.text]
    assert len(batch) == 1
    # The five predicate candidates the cascade passes on, in the loop's order, in one call.
    assert all(f"Pair {i}\n" in batch[0].text for i in range(1, 6))
    assert "Pair 6\n" not in batch[0].text
    assert llm.stats.batch_calls == 2  # the predicates, then the operators (one pair)
    assert llm.stats.llm_calls == 2 and llm.stats.batched_pairs == 6
    by_pair = {(d["left"], d["right"]): d for d in decisions}
    rack = by_pair[("on_rack", "rack_supports")]
    assert rack["judge"] == "llm" and "supporting" in str(rack["reason"])
    assert fused.renames["b"]["rack_supports"].order == (1, 0)  # type: ignore[attr-defined]
    fallbacks = [d for d in decisions if "LLM answer unusable" in str(d["reason"])]
    assert {d["left"] for d in fallbacks} == {"shiny", "wet"}
    reasons = " ".join(str(d["reason"]) for d in fallbacks)
    assert "answered invalidly (merge" in reasons and "missing from the batch answer" in reasons
    assert all(d["judge"] == "structural" for d in fallbacks)
    # Pair 1 (shiny) missing, pair 2 (wet) invalid; the operator batch got no list at all.
    assert judge.fallbacks == 3 and llm.stats.batch_unusable == 3


def test_answers_keyed_leniently() -> None:
    items = BatchAnswer.model_validate(
        [{"pair": 2}, {"index": "1"}, {"pair": 2, "x": 1}, 5]
    ).answers
    got = _answers_by_pair(items, 2)
    assert got == {2: {"pair": 2}, 1: {"index": "1"}}
    assert BatchAnswer.model_validate({"answers": [{"id": 1}]}).answers == [{"id": 1}]
    assert _answers_by_pair([{"pair": 9}, {"pair": True}], 3) == {}


def test_prefetch_skips_pairs_whose_names_a_settled_merge_takes() -> None:
    class First:
        name = "first"

        def judge_predicates(self, q: Any) -> Decision:
            certain = (q.left.name, q.right.name) == ("a", "x")
            return Decision(Verdict.MERGE, certain, self.name, "stub")

    class Second(LLMJudge):
        def prefetch_predicates(self, qs: Any) -> None:
            self.sent = [(q.left.name, q.right.name) for q in qs]

    def q(left: str, right: str) -> Any:
        return SimpleNamespace(left=SimpleNamespace(name=left), right=SimpleNamespace(name=right))

    second = Second(client=None)  # type: ignore[arg-type]
    judge = CascadeJudge(First(), second)  # type: ignore[arg-type]
    judge.prefetch_predicates([q("b", "y"), q("a", "x"), q("a", "y"), q("c", "x"), q("c", "z")])
    # a/x is settled (certain): a/y and c/x can never be merged, so they are not asked.
    assert second.sent == [("b", "y"), ("c", "z")]
