"""A pretraining run of the local Qwen2.5-Coder-1.5B server with the current prompts, replayed.

tests/fixtures/real-runs/pretrain/ holds the answers (only) of real runs made with structured
answers (json_object_schema on llama-cpp-python's server), and what the run gave. The answers
are fed by stage, in their order, and the outcome the loop now gives is pinned, so a real
model's mistakes stay handled when the code changes.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from pretrain_testutil import write_keyframes

from unidomain.llm.client import LLMClient
from unidomain.llm.config import load_config
from unidomain.llm.scripted import Reply, Script, ScriptedBackend
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.loop import Demonstration, PretrainResult, learn_atomic_domain

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "real-runs" / "pretrain"


def _replay(fixture: dict[str, Any], tmp_path: Path) -> tuple[PretrainResult, ScriptedBackend]:
    script = Script()
    stages = sorted({a["stage"] for a in fixture["answers"]})
    for stage in stages:
        replies = [
            Reply.answer(a["text"], finish_reason=a["finish_reason"])
            for a in fixture["answers"]
            if a["stage"] == stage
        ]
        script.add(*replies, stage=stage, repeat_last=True)
    backend = ScriptedBackend(script, model=fixture["config"]["llm"]["model"])
    overrides = {"cache_mode": "off", "json_mode": "json_object_schema"}
    client = LLMClient(load_config(overrides=overrides), backend=backend)
    settings = fixture["config"]["pretrain"]
    config = PretrainConfig(
        rounds=settings["rounds"],
        tests=settings["tests"],
        vision=settings["vision"],
        answer_format=settings["answer_format"],
        planner_time_s=2.0,
    )
    demo = Demonstration(
        "demo_video_refined",
        "Put the red block on the blue plate.",
        write_keyframes(tmp_path / "kf", 7),
    )
    try:
        return learn_atomic_domain(demo, client, config), backend
    finally:
        client.close()


def _fixture(name: str) -> dict[str, Any]:
    path = FIXTURES / name
    if not path.is_file():
        pytest.skip(f"{path} absent")
    data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return data


def test_run1_one_test_per_answer_is_routed_by_cause(tmp_path: Path) -> None:
    # The 1.5B proposed one action (pick_up_object) and, under a schema that allowed one
    # problem, wrote one test each time; its goal (is_on_plate red_block) needs an action
    # the domain lacks. A missing operator is the domain's fault: the refinement is asked
    # (it changed only the types), never for the missing tests alone.
    fixture = _fixture("qwen15-pick_place-run1.json")
    res, backend = _replay(fixture, tmp_path)
    assert res.status.value == "failed" and len(res.rounds) == 2
    stages = [r["stage"] for r in res.trace if r["kind"] == "llm_call"]
    assert stages == [
        "proposal",
        "revision",
        "test_problems",
        "test_problems",
        "refinement",
        "test_problems",
        "test_problems",
    ]
    assert res.failure_modes == {"invalid_test": 4, "missing_operator": 2}
    first = res.rounds[0]
    assert [o.status for o in first.outcomes] == ["no_operator_adds", "invalid", "invalid"]
    assert "no operator makes the goal (is_on_plate red_block) true" in first.outcomes[0].reason
    # `object` stays the root type: the test request shows an untyped vocabulary (the run
    # showed a type object_name, made from the reserved word, and the model copied it).
    assert "object_name" not in backend.requests[2]["messages"][1]["content"]
    # The follow-up said how many tests were missing; the schema now asks for exactly K.
    followup = backend.requests[3]["messages"][-1]["content"]
    assert "1 of 3 tests can be used; at least 3 are needed" in followup
    schema = backend.requests[2]["response_format"]["schema"]
    assert schema["properties"]["problems"]["minItems"] == 3
