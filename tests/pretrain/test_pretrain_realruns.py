"""Pretraining on a real small model's recorded answers (Qwen2.5-Coder-1.5B, ../shared/data).

The recorded runs (real-runs/runs/c/pretrain and c/pretrain-video) failed: a template echo
became an action named `name`, `(define (action ...))` gave no action, tests written as prose
gave "0 problems" three times, the refinement was asked to fix a domain when only the tests
had failed, and `on?` was split into `on ?`. Our prompts changed since, so the cache keys do
not match: the recorded answers are fed by stage, in their order, through the scripted
backend, and what the loop now makes of them is pinned.
"""

from __future__ import annotations

import json
import sqlite3
from dataclasses import replace
from pathlib import Path
from typing import Any

from pretrain_testutil import write_keyframes

from shared_data import SHARED_DATA, unless_present
from unidomain.llm.client import LLMClient
from unidomain.llm.config import load_config
from unidomain.llm.scripted import Script, ScriptedBackend
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.loop import Demonstration, Status, learn_atomic_domain, static_check
from unidomain.pretrain.proposal import Draft, domain_text_from_answer

RUNS = SHARED_DATA / "real-runs"
pytestmark = unless_present(RUNS / "llm-cache.sqlite", RUNS / "runs" / "c")
INSTRUCTION = "Put the red block on the blue plate."
# The recorded runs' settings: --vision off --rounds 2 --tests 3.
RECORDED = PretrainConfig(rounds=2, tests=3, vision=False, planner_time_s=2.0)


def recorded_answers(run: str) -> list[dict[str, Any]]:
    """The answers of one recorded run, in call order: matched to its trace by prompt id
    and recorded latency (the cache keys of the trace are those of the old prompts)."""
    trace = RUNS / "runs" / "c" / run / "failed" / "demo_video_refined" / "trace.jsonl"
    calls = [json.loads(line) for line in trace.read_text().splitlines()]
    calls = [c for c in calls if c["kind"] == "llm_call"]
    with sqlite3.connect(RUNS / "llm-cache.sqlite") as db:
        rows = db.execute(
            "select stage, prompt_id, answer from answers where prompt_id like 'demo_video%'"
        ).fetchall()
    out = []
    for call in calls:
        for stage, prompt_id, answer in rows:
            data = json.loads(answer)
            if prompt_id == call["prompt_id"] and abs(data["latency_s"] - call["latency_s"]) < 1e-3:
                out.append({"stage": stage, "prompt_id": prompt_id, "text": data["text"]})
                break
        else:
            raise AssertionError(f"{run}: no recorded answer for {call['prompt_id']}")
    return out


def by_stage(answers: list[dict[str, Any]], stage: str) -> list[str]:
    return [a["text"] for a in answers if a["stage"] == stage]


def replay(
    tmp_path: Path, answers: dict[str, list[str]], config: PretrainConfig = RECORDED
) -> tuple[Any, ScriptedBackend]:
    """Learn the demonstration with the recorded answers fed by stage (the last repeats)."""
    script = Script()
    for stage, texts in answers.items():
        script.add(*texts, stage=stage, repeat_last=True)
    backend = ScriptedBackend(script, model="qwen2.5-coder-1.5b-instruct-q4_k_m.gguf")
    cfg = load_config(overrides={"cache_mode": "off", "json_mode": "json_object"})
    client = LLMClient(cfg, backend=backend)
    demo = Demonstration("demo_video_refined", INSTRUCTION, write_keyframes(tmp_path / "kf", 3))
    try:
        return learn_atomic_domain(demo, client, config), backend
    finally:
        client.close()


def _stages(backend: ScriptedBackend) -> list[str]:
    return [payload_stage(p) for p in backend.requests]


def payload_stage(payload: dict[str, Any]) -> str:
    text = payload["messages"][1]["content"]
    text = text if isinstance(text, str) else text[0]["text"]
    for stage, marker in (
        ("proposal", "We are learning a PDDL domain"),
        ("revision", "Below is a draft PDDL domain"),
        ("test_problems", "test problems for this task"),
        ("refinement", "it failed our checks"),
        ("verification", "Check whether the plan"),
    ):
        if marker in text:
            return stage
    return "?"


def _user_text(payload: dict[str, Any]) -> str:
    return "\n".join(str(m["content"]) for m in payload["messages"] if m["role"] == "user")


def test_recorded_runs_are_found() -> None:
    assert [a["prompt_id"].split("/", 1)[1] for a in recorded_answers("pretrain")] == [
        "proposal/01",
        "proposal/02",
        "revision",
        "test_problems/r1",
        "refinement/r1",
        "test_problems/r2",
    ]
    assert len(recorded_answers("pretrain-video")) == 8


def test_template_echo_is_left_out_and_define_action_is_read() -> None:
    first, second = by_stage(recorded_answers("pretrain"), "proposal")
    draft = Draft("demo_video_refined")
    # The answer quotes the prompt's template `(:action NAME :parameters (...) ...)` and
    # `(:types ...)`: before, an action named `name` and a type `...` fed every later call.
    assert draft.add_answer(first, "proposal 1") == 1
    assert list(draft.actions) == ["move_block"]
    assert "..." not in draft.types and "name" not in draft.actions
    assert any("(:action NAME" in r and "'...'" in r for r in draft.rejected)
    # `(define (action put_red_block_on_blue_plate) ...)` gave 0 actions, silently.
    assert draft.add_answer(second, "proposal 2") == 1
    assert "put_red_block_on_blue_plate" in draft.actions
    assert draft.repairs == [
        "proposal 2: read (define (action put_red_block_on_blue_plate) ...) as "
        "(:action put_red_block_on_blue_plate ...)"
    ]
    assert "(:action NAME" not in draft.text() and "..." not in draft.text()


def test_question_mark_names_no_longer_fail_the_recorded_domains() -> None:
    # Before: 7 and 15 undeclared-parameter errors (syntax_error), from `on?` split into `on ?`.
    video = recorded_answers("pretrain-video")
    for answer in [*by_stage(video, "revision"), *by_stage(video, "refinement")]:
        text, _, form = domain_text_from_answer(answer, "demo_video_refined")
        check = static_check(text, "demo_video_refined")
        assert form == "pddl" and check.ok, [str(d) for d in check.diagnostics if d.is_error]
        assert check.domain is not None
        assert {"on", "empty", "at"} <= set(check.domain.predicates)
        codes = {d.code for d in check.diagnostics}
        assert "repair-name-question-mark" in codes and "repair-whitespace" not in codes
        # `?robot` is used but not a parameter: declared as one, and said so.
        put_on = check.domain.operators["put-on"]
        assert put_on.parameter_names == ("?block1", "?plate", "?robot")
        assert "repair-undeclared-parameter" in codes


def test_recorded_pretrain_run_routes_prose_tests_to_the_test_writer(tmp_path: Path) -> None:
    answers = recorded_answers("pretrain")
    res, backend = replay(
        tmp_path,
        {
            "proposal": by_stage(answers, "proposal"),
            "revision": by_stage(answers, "revision"),
            "test_problems": by_stage(answers, "test_problems"),
            "refinement": by_stage(answers, "refinement"),
        },
    )
    assert res.status is Status.FAILED
    # One proposal for the whole demonstration (no images: the steps would all look alike),
    # and never a refinement: only the tests failed, and the domain is not blamed for them.
    stages = _stages(backend)
    assert stages == ["proposal", "revision"] + ["test_problems"] * 4
    assert res.failure_modes == {"invalid_test": 6} and len(res.rounds) == 2
    reasons = {o.reason for r in res.rounds for o in r.outcomes}
    assert reasons == {
        "missing: the tests are written as prose with headings ('Goal:', 'Init:', "
        "'Objects:'), which cannot be read; each test must be one problem in the answer "
        "format, with its objects, initial facts and goal facts"
    }
    tests = [p for p in backend.requests if payload_stage(p) == "test_problems"]
    # The follow-up turn of each round quotes the diagnosis; round 2's request carries it too.
    assert (
        len(tests[1]["messages"]) == 4 and "written as prose" in tests[1]["messages"][3]["content"]
    )
    assert "Tests written earlier" not in _user_text(tests[0])
    assert "Tests written earlier for this task could not be used" in _user_text(tests[2])
    # No request went out twice. The recorded server setting (json_object: JSON, but no
    # schema enforced) makes the default answer format free-text PDDL.
    bodies = [json.dumps(p, sort_keys=True) for p in backend.requests]
    assert len(set(bodies)) == len(bodies)
    assert not any("response_format" in p for p in backend.requests)
    draft = next(r for r in res.trace if r.get("stage") == "draft")
    assert draft["actions"] == ["move_block"] and draft["rejected"]
    assert res.domain is not None
    assert sorted(res.domain.operators) == [
        "move_blue_to_table",
        "move_red_to_blue",
        "move_red_to_table",
        "put_red_on_blue",
    ]


def test_recorded_video_run_reaches_the_tests_and_stops_when_nothing_new_can_be_asked(
    tmp_path: Path,
) -> None:
    video = recorded_answers("pretrain-video")
    tests = by_stage(recorded_answers("pretrain"), "test_problems")  # the same model's tests
    res, backend = replay(
        tmp_path,
        {
            "proposal": by_stage(video, "proposal"),
            "revision": by_stage(video, "revision"),
            "test_problems": tests,
            "refinement": by_stage(video, "refinement"),
        },
        replace(RECORDED, rounds=4),
    )
    # Before: round 1 and 2 failed with 7 and 15 syntax errors, the tests were never asked.
    assert res.rounds[0].diagnostics and not any(d.is_error for d in res.rounds[0].diagnostics)
    assert res.status is Status.FAILED and res.failure_modes == {"invalid_test": 9}
    # Round 3 would send round 2's requests again (the same answer gives the same feedback):
    # they are not sent, and the loop stops instead of running round 4.
    assert len(res.rounds) == 3
    assert _stages(backend) == ["proposal", "revision"] + ["test_problems"] * 4
    route = [r for r in res.trace if r.get("stage") == "route"]
    assert [r["to"] for r in route] == ["test_problems", "test_problems", "stop"]
    assert sum(1 for r in res.trace if r.get("reused")) == 2
