"""Structured (JSON) answers in pretraining, follow-up turns, and the bounds of a round."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from pretrain_testutil import FULL_DOMAIN, GOOD_TESTS, PICK_ONLY_DOMAIN, VALID, write_keyframes

from unidomain.errors import InputError
from unidomain.llm.client import LLMClient
from unidomain.llm.config import load_config
from unidomain.llm.scripted import Script, ScriptedBackend
from unidomain.pddl.reader import parse_domain
from unidomain.pddl.writer import write_domain
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.jsonforms import domain_from_json, domain_schema
from unidomain.pretrain.loop import Demonstration, Status, learn_atomic_domain
from unidomain.prompts import load_prompt

ROOT = Path(__file__).resolve().parents[2]
INSTRUCTION = "Put the cup on the rack."
FAST = PretrainConfig(tests=3, planner_time_s=2.0)


def _lit(pred: str, *args: str, negated: bool = False) -> dict[str, Any]:
    return {"predicate": pred, "args": list(args), "negated": negated}


def _param(name: str, tp: str) -> dict[str, str]:
    return {"name": name, "type": tp}


KITCHEN_JSON = {
    "types": [{"name": "robot", "parent": "object"}, {"name": "item", "parent": "object"}],
    "predicates": [
        {"name": "on_table", "params": [_param("?o", "item")]},
        {"name": "on_rack", "params": [_param("?o", "item")]},
        {"name": "holding", "params": [_param("?r", "robot"), _param("?o", "item")]},
        {"name": "hand_free", "params": [_param("?r", "robot")]},
    ],
    "actions": [
        {
            "name": "pick_up",
            "params": [_param("?r", "robot"), _param("?o", "item")],
            "precondition": [_lit("on_table", "?o"), _lit("hand_free", "?r")],
            "effect": [
                _lit("holding", "?r", "?o"),
                _lit("on_table", "?o", negated=True),
                _lit("hand_free", "?r", negated=True),
            ],
        },
        {
            "name": "place_on_rack",
            # A small model's shortcuts: a parameter as a PDDL string, a literal as one.
            "params": ["?r - robot", _param("o", "item")],
            "precondition": ["(holding ?r ?o)"],
            "effect": [
                _lit("on_rack", "?o"),
                _lit("hand_free", "?r"),
                "(not (holding ?r ?o))",
            ],
        },
    ],
}


def _problem(objects: list[tuple[str, str]], init: list[Any], goal: list[Any]) -> dict[str, Any]:
    return {
        "objects": [{"name": n, "type": t} for n, t in objects],
        "init": [{"predicate": p, "args": a} for p, *a in init],
        "goal": [{"predicate": p, "args": a, "negated": False} for p, *a in goal],
    }


TESTS_JSON = {
    "problems": [
        _problem(
            [("r1", "robot"), ("cup", "item")],
            [("hand_free", "r1"), ("on_table", "cup")],
            [("holding", "r1", "cup")],
        ),
        _problem(
            [("r1", "robot"), ("cup", "item")],
            [("hand_free", "r1"), ("on_table", "cup")],
            [("on_rack", "cup")],
        ),
        _problem(
            [("r1", "robot"), ("cup", "item"), ("mug", "item")],
            [("hand_free", "r1"), ("on_table", "cup"), ("on_table", "mug")],
            [("on_rack", "cup"), ("on_rack", "mug")],
        ),
    ]
}


def _learn(
    tmp_path: Path, answers: dict[str, list[str]], config: PretrainConfig = FAST, **llm: str
) -> tuple[Any, ScriptedBackend]:
    script = Script()
    for stage, texts in answers.items():
        script.add(*texts, stage=stage, repeat_last=True)
    backend = ScriptedBackend(script)
    overrides = {"cache_mode": "off", "json_mode": "json_object_schema", **llm}
    client = LLMClient(load_config(overrides=overrides), backend=backend)
    demo = Demonstration("demo_01", INSTRUCTION, write_keyframes(tmp_path / "kf"))
    try:
        return learn_atomic_domain(demo, client, config), backend
    finally:
        client.close()


def test_json_answers_become_the_domain_and_the_tests(tmp_path: Path) -> None:
    domain = json.dumps(KITCHEN_JSON)
    res, backend = _learn(
        tmp_path,
        {
            "proposal": [domain],
            "revision": [domain],
            "test_problems": [json.dumps(TESTS_JSON)],
            "verification": ['{"valid": true, "violations": []}'],
        },
    )
    assert res.status is Status.PASSED and res.score == 1.0 and len(res.rounds) == 1
    assert sorted(res.domain.operators) == ["pick_up", "place_on_rack"]
    place = res.domain.operators["place_on_rack"]
    assert [p.name for p in place.parameters] == ["?r", "?o"]
    assert [p.type for p in place.parameters] == ["robot", "item"]
    stages = [r for r in res.trace if r["kind"] == "stage"]
    forms = [r.get("form") for r in stages if r["stage"] in ("revision", "solve")]
    assert forms == ["json", "json"]
    # Every request carries its schema in the form the server enforces (llama.cpp here).
    for payload in backend.requests:
        fmt = payload["response_format"]
        assert fmt["type"] == "json_object" and fmt["schema"]["type"] == "object"
    tests_schema = backend.requests[-2]["response_format"]["schema"]
    problems = tests_schema["properties"]["problems"]
    assert problems["minItems"] == problems["maxItems"] == 3  # exactly K tests
    # The test request names the types and predicates, never the operators.
    tests_text = backend.requests[-2]["messages"][1]["content"]
    assert "(holding ?r - robot ?o - item)" in tests_text and "pick_up" not in tests_text


def test_free_text_answers_to_structured_requests_are_read_leniently(tmp_path: Path) -> None:
    res, _ = _learn(
        tmp_path,
        {
            "proposal": [FULL_DOMAIN],
            "revision": [FULL_DOMAIN],
            "test_problems": [GOOD_TESTS],
            "verification": [VALID],
        },
    )
    assert res.status is Status.PASSED
    revision = [r for r in res.trace if r["kind"] == "stage" and r["stage"] == "revision"]
    assert [r["form"] for r in revision] == ["pddl"]


def test_an_unreadable_verdict_gets_a_follow_up_then_fails_the_round(tmp_path: Path) -> None:
    answers = {
        "proposal": [FULL_DOMAIN],
        "revision": [FULL_DOMAIN],
        "test_problems": [GOOD_TESTS],
        "verification": ["The robot did well overall.", '{"note": "fine"}'],
    }
    res, backend = _learn(tmp_path, answers, PretrainConfig(tests=3, rounds=1))
    assert res.status is Status.FAILED
    assert res.failure_modes == {"unreadable_verification": 1}
    assert res.to_json()["failure_modes"] == {"unreadable_verification": 1}
    followup = backend.requests[-1]["messages"]
    assert followup[-2]["role"] == "assistant" and "could not be read" in followup[-1]["content"]
    # Read on the follow-up: a pass.
    answers["verification"] = ["", '{"valid": true, "violations": []}']
    res, backend = _learn(tmp_path, answers, PretrainConfig(tests=3, rounds=1))
    assert res.status is Status.PASSED and res.failure_modes == {}
    assert sum(1 for p in backend.requests if "Check whether" in str(p["messages"])) == 2


def test_two_tests_can_pass_and_an_impossible_minimum_is_refused(tmp_path: Path) -> None:
    two = {"problems": TESTS_JSON["problems"][:2]}
    answers = {
        "proposal": [FULL_DOMAIN],
        "revision": [FULL_DOMAIN],
        "test_problems": [json.dumps(two)],
        "verification": [VALID],
    }
    res, _ = _learn(tmp_path, answers, PretrainConfig(tests=2, rounds=1))
    assert res.status is Status.PASSED and res.rounds[0].valid_tests == 2
    assert PretrainConfig(tests=2).required_valid_tests == 2
    assert PretrainConfig(tests=5).required_valid_tests == 3
    with pytest.raises(InputError, match="--min-valid-tests 3 is more than --tests 2"):
        PretrainConfig(tests=2, min_valid_tests=3)
    with pytest.raises(InputError, match="--answer-format"):
        PretrainConfig(answer_format="yaml")


def test_placeholders_in_json_are_dropped_and_said() -> None:
    data = json.loads(json.dumps(KITCHEN_JSON))
    data["types"].append({"name": "...", "parent": "object"})
    data["actions"].append(
        {"name": "NAME", "params": [], "precondition": [], "effect": [_lit("on_rack", "?o")]}
    )
    data["predicates"].append({"name": "on?", "params": ["?o"]})
    reading = domain_from_json(data, "kitchen")
    assert reading.domain is not None
    assert sorted(reading.domain.operators) == ["pick_up", "place_on_rack"]
    assert "..." not in reading.domain.types and "on" in reading.domain.predicates
    assert any("placeholder" in d for d in reading.dropped)
    assert "predicate 'on?' written as 'on'" in reading.repairs


def test_worked_examples_are_our_shipped_atomic_domain() -> None:
    shipped = parse_domain((ROOT / "data/atomic/demo_08_open_drawer/domain.pddl").read_text())
    assert shipped.model is not None
    want = shipped.model.operators["open_drawer"]
    text = load_prompt("pretrain_format_domain_json")
    example = json.loads(text[text.index('{"types"') :])
    from_json = domain_from_json(example, "open-drawer").domain
    assert from_json is not None and from_json.operators["open_drawer"] == want
    pddl = load_prompt("pretrain_format_domain_pddl")
    body = pddl[pddl.index("(:types") :]
    parsed = parse_domain(f"(define (domain open-drawer) {body})")
    assert parsed.model is not None and parsed.model.operators["open_drawer"] == want
    # Every field name of the schema appears in the prompt that asks for it.
    names = set(domain_schema()["properties"])
    names |= {"name", "parent", "params", "type", "precondition", "effect", "predicate"}
    names |= {"args", "negated"}
    assert all(f'"{n}"' in text for n in names)
    assert write_domain(from_json).count("(:action") == 1


def test_a_refinement_that_changes_nothing_ends_the_loop(tmp_path: Path) -> None:
    # The recorded 1.5B refinement answered "The domain is already correct" with the same
    # domain: every later round would send the same requests and get the same answers.
    answers = {
        "proposal": [FULL_DOMAIN],
        "revision": [PICK_ONLY_DOMAIN],
        "test_problems": [GOOD_TESTS],
        "refinement": [PICK_ONLY_DOMAIN],
    }
    res, backend = _learn(tmp_path, answers, PretrainConfig(tests=3, rounds=5))
    assert res.status is Status.FAILED and len(res.rounds) == 2
    assert res.llm_calls == len(backend.requests) == 5  # 2 proposals, revision, tests, refinement
    routes = [r["to"] for r in res.trace if r.get("stage") == "route"]
    assert routes == ["refinement", "refinement", "stop"]
