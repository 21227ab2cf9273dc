"""The LLM judge through the fake OpenAI-compatible server: one call per uncertain pair only."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fusion_testutil import atomic

from unidomain.embeddings import HashEmbedder
from unidomain.fusion.judges import CascadeJudge, LLMJudge, StructuralJudge
from unidomain.fusion.pair import fuse_pair
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import leaf_of

fakeserver = pytest.importorskip("unidomain.testing.fakeserver")

A = """(define (domain a) (:requirements :strips :typing) (:types cup rack)
  (:predicates (hand_free) (holding ?c - cup) (on_rack ?c - cup ?r - rack))
  (:action take :parameters (?c - cup ?r - rack)
    :precondition (and (hand_free) (on_rack ?c ?r))
    :effect (and (holding ?c) (not (hand_free)) (not (on_rack ?c ?r)))))"""
B = """(define (domain b) (:requirements :strips :typing) (:types cup rack)
  (:predicates (handempty) (grasping ?c - cup) (rack_supports ?r - rack ?c - cup))
  (:action fetch :parameters (?x - cup ?y - rack)
    :precondition (and (handempty) (rack_supports ?y ?x))
    :effect (and (grasping ?x) (not (handempty)) (not (rack_supports ?y ?x)))))"""


def test_only_uncertain_pairs_reach_the_llm(tmp_path: Path) -> None:
    yes = json.dumps(
        {
            "merge": True,
            "name": "on_rack",
            "argument_order": [1, 0],
            "comment": "a rack supporting a cup is the cup on the rack",
        }
    )
    with fakeserver.fake_openai_server() as server:
        server.add(yes, match=r"rack_supports", stage="fusion_judge")
        server.add(json.dumps({"merge": False, "comment": "different"}), repeat_last=True)
        client = fakeserver.client_for(server, tmp_path / "cache")
        llm = LLMJudge(client)
        judge = CascadeJudge(StructuralJudge(), llm)
        left, right = leaf_of(atomic("a", A)), leaf_of(atomic("b", B))
        fused, report = fuse_pair(left, right, judge, HashEmbedder(), FusionConfig(), "m")
        client.close()
    # hand_free/handempty and holding/grasping are certain: never asked.
    asked = [r.text for r in server.chat_requests]
    assert asked and all("hand_free" not in t.split("Second")[0] for t in asked)
    assert llm.stats.llm_calls == len(server.chat_requests) == judge.passed_on
    assert judge.decided_first >= 2
    # The LLM's permutation was applied by structure.
    assert set(fused.domain.predicates) == {"hand_free", "holding", "on_rack"}
    assert fused.renames["b"]["rack_supports"].order == (1, 0)
    p_dec = [d for d in report.predicate_decisions if d["judge"] == "llm"]
    assert p_dec and "supporting" in p_dec[0]["reason"]
    # Merged predicates make the two operators identical: merged as one, certain.
    assert len(fused.domain.operators) == 1
