"""Grounding in the JSON form under the domain's schema, against an endpoint like llama.cpp."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from online_testutil import DEMO, DEMO_PASS2, META

from unidomain.llm.backend import RawCompletion
from unidomain.llm.client import LLMClient
from unidomain.llm.config import LLMConfig
from unidomain.llm.errors import TransportError
from unidomain.online.grounding import split_statements
from unidomain.online.pipeline import PlanConfig, TaskInput, TaskStatus, plan_task
from unidomain.pddl.jsonforms import problem_to_json
from unidomain.pddl.reader import parse_problem

INSTRUCTION = (DEMO / "instruction.txt").read_text().strip()


def _gold_json() -> dict[str, Any]:
    problem = parse_problem(DEMO_PASS2, "x", lenient=True).model
    return problem_to_json(problem)


class SchemaServer:
    """Refuses json_schema with HTTP 500 (as llama.cpp does), enforces json_object + schema,
    and answers each request with the next scripted JSON object."""

    name = "schema-server"

    def __init__(self, *answers: Any, finish: str = "stop") -> None:
        self.answers = list(answers)
        self.payloads: list[dict[str, Any]] = []
        self.finish = finish

    def send(self, payload: dict[str, Any], *, prompt_id: str, **_: Any) -> RawCompletion:
        self.payloads.append(payload)
        fmt = payload.get("response_format") or {}
        if fmt.get("type") == "json_schema":
            raise TransportError(
                "HTTP 500: Input should be 'text' or 'json_object'", retryable=True, status=500
            )
        if prompt_id.startswith("probe/"):
            enum = (fmt.get("schema") or {}).get("properties", {}).get("probe", {}).get("enum")
            return RawCompletion(json.dumps({"probe": enum[0]} if enum else {}), "stop", "m", 9, 3)
        answer = self.answers.pop(0)
        text = answer if isinstance(answer, str) else json.dumps(answer)
        return RawCompletion(text, "stop", "m", 900, 120)

    async def asend(self, payload: dict[str, Any], **kw: Any) -> RawCompletion:
        return self.send(payload, **kw)

    def close(self) -> None:
        pass


def _client(tmp_path: Path, server: SchemaServer) -> LLMClient:
    config = LLMConfig(model="m", json_mode="auto", cache_dir=tmp_path / "c", max_attempts=3)
    return LLMClient(config, backend=server)


def _grounding_payloads(server: SchemaServer) -> list[dict[str, Any]]:
    return [p for p in server.payloads if "problem" in json.dumps(p.get("response_format"))]


def test_json_answers_under_the_compact_domains_schema_are_solved(tmp_path: Path) -> None:
    gold = _gold_json()
    server = SchemaServer(gold, gold)
    with _client(tmp_path, server) as client:
        result = plan_task(
            TaskInput(META, INSTRUCTION, task_id="demo"), client=client, out_dir=tmp_path / "o"
        )
    assert result.status is TaskStatus.SOLVED, result.reason
    assert [p["form"] for p in result.passes] == ["json", "json"]
    sent = [p for p in server.payloads if p.get("response_format", {}).get("schema")]
    grounding = [p for p in sent if "objects" in p["response_format"]["schema"]["properties"]]
    assert len(grounding) == 2
    schema = grounding[1]["response_format"]["schema"]  # pass 2: the compact domain's schema
    branches = schema["properties"]["init"]["items"]["anyOf"]
    names = {b["properties"]["predicate"]["enum"][0] for b in branches}
    assert "in_bowl" in names and len(names) < 22  # filtered: not every meta-domain predicate
    assert "JSON object" in grounding[0]["messages"][0]["content"]


def test_json_answer_with_untyped_objects_is_fixed_without_a_repair_call(tmp_path: Path) -> None:
    gold = _gold_json()
    sloppy = json.loads(json.dumps(gold))
    for obj in sloppy["objects"]:
        if obj["name"] == "corn":
            obj["type"] = "object"  # typed item from its facts (inside_pot corn pot)
    sloppy["objects"].append({"name": "drawer", "type": "drawer"})  # a type name, unused
    sloppy["init"] = [a for a in sloppy["init"] if a["predicate"] != "inside"]
    sloppy["init"].append({"predicate": "insides", "args": ["towel", "yellow_drawer"]})
    server = SchemaServer(sloppy, sloppy)
    with _client(tmp_path, server) as client:
        result = plan_task(TaskInput(META, INSTRUCTION, task_id="demo"), client=client)
    assert result.status is TaskStatus.SOLVED, result.reason
    assert result.llm_calls == 2 and result.repairs == []
    warnings = " ".join(result.passes[1]["warnings"])
    assert "[repair-object-type]" in warnings and "[repair-drop-type-object]" in warnings
    assert "[repair-predicate-name]" in warnings


def test_max_repairs_are_all_used_and_an_identical_request_is_never_sent(tmp_path: Path) -> None:
    gold = _gold_json()
    bad = json.loads(json.dumps(gold))
    bad["goal"] = [{"predicate": "flying", "args": ["corn"], "negated": False}]
    server = SchemaServer(gold, bad, bad, bad, gold)
    with _client(tmp_path, server) as client:
        result = plan_task(
            TaskInput(META, INSTRUCTION, task_id="demo"), PlanConfig(max_repairs=3), client=client
        )
    assert result.status is TaskStatus.SOLVED
    assert len(result.repairs) == 3 and result.llm_calls == 5
    assert all(r.after == "pass2" for r in result.repairs)
    assert "repeated the one before unchanged" in result.repairs[1].details[0]
    first = result.repairs[0].details[0]
    assert "[undefined-predicate]" in first and "Fix: use a declared predicate" in first
    answered = [
        p for p in server.payloads if p.get("response_format", {}).get("type") == "json_object"
    ]
    bodies = [json.dumps(p["messages"]) for p in answered if "objects" in json.dumps(p)]
    assert len(bodies) == 5 == len(set(bodies))  # no request was sent twice


def test_a_cut_off_answer_is_continued_once_then_read_whole(tmp_path: Path) -> None:
    gold = json.dumps(_gold_json())
    half = len(gold) // 2

    class Cutting(SchemaServer):
        def send(self, payload: dict[str, Any], *, prompt_id: str, **kw: Any) -> RawCompletion:
            if prompt_id == "demo/pass2":
                self.payloads.append(payload)
                return RawCompletion(gold[:half], "length", "m", 900, 700)
            if prompt_id == "demo/pass2#continue":
                self.payloads.append(payload)
                return RawCompletion(gold[half:], "stop", "m", 900, 700)
            return super().send(payload, prompt_id=prompt_id, **kw)

    server = Cutting(gold)
    with _client(tmp_path, server) as client:
        result = plan_task(TaskInput(META, INSTRUCTION, task_id="demo"), client=client)
    assert result.status is TaskStatus.SOLVED, result.reason
    cont = server.payloads[-1]
    assert "response_format" not in cont and "cut off" in cont["messages"][-1]["content"]


def test_a_small_context_gets_the_compact_listing_of_the_domain(tmp_path: Path) -> None:
    gold = _gold_json()
    prompts = {}
    for length in (None, 2600):
        server = SchemaServer(gold, gold)
        config = LLMConfig(
            model="m",
            json_mode="json_object_schema",
            cache_dir=tmp_path / f"c{length}",
            context_length=length,
            max_tokens=600,
        )
        with LLMClient(config, backend=server) as client:
            result = plan_task(TaskInput(META, INSTRUCTION, task_id="demo"), client=client)
        assert result.status is TaskStatus.SOLVED
        prompts[length] = server.payloads[0]["messages"][1]["content"]
    assert ":precondition" in prompts[None]
    assert ":precondition" not in prompts[2600] and "take_from_rack(" in prompts[2600]
    assert len(prompts[2600]) < len(prompts[None]) / 2


def _schema_payloads(server: SchemaServer) -> list[dict[str, Any]]:
    """The grounding requests (their schema has objects), not the probe's."""
    return [
        p
        for p in server.payloads
        if "objects" in (p.get("response_format") or {}).get("schema", {}).get("properties", {})
    ]


def test_stated_answers_key_the_facts_by_each_sentence_of_the_task(tmp_path: Path) -> None:
    import jsonschema

    gold = _gold_json()
    scene_text = (DEMO / "scene.txt").read_text()
    sentences = split_statements(scene_text, INSTRUCTION)
    keys = [f"{i}. {' '.join(s.split())}" for i, s in enumerate(sentences, start=1)]

    def stated(answer: dict[str, Any]) -> dict[str, Any]:
        # Init facts under the first statement, goals under the last (the instruction).
        facts: dict[str, Any] = {k: {"says": "nothing", "atoms": []} for k in keys}
        now = [{**a, "negated": False} for a in answer["init"]]
        facts[keys[0]] = {"says": "true now", "atoms": now}
        facts[keys[-1]] = {"says": "to make true", "atoms": answer["goal"]}
        return {"objects": answer["objects"], "facts": facts}

    server = SchemaServer(stated(gold), stated(gold))
    task = TaskInput(META, INSTRUCTION, scene_text=scene_text, task_id="demo")
    with _client(tmp_path, server) as client:
        result = plan_task(task, PlanConfig(answer_format="stated"), client=client)
    assert result.status is TaskStatus.SOLVED, result.reason
    sent = _schema_payloads(server)
    assert len(sent) == 2
    for payload in sent:
        schema = payload["response_format"]["schema"]
        assert schema["properties"]["facts"]["required"] == keys  # every sentence, in order
        jsonschema.validate(stated(gold), schema)
        prompt = payload["messages"][-1]["content"]
        assert all(k in prompt for k in keys)
    # A statement left out is refused by the schema, so a model under it cannot skip one.
    skipped = stated(gold)
    del skipped["facts"][keys[1]]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(skipped, sent[0]["response_format"]["schema"])


def test_the_stated_form_falls_back_to_json_when_an_image_is_sent(tmp_path: Path) -> None:
    gold = _gold_json()
    server = SchemaServer(gold, gold)
    task = TaskInput(META, INSTRUCTION, image=DEMO / "scene.png", task_id="demo")
    config = LLMConfig(model="m", json_mode="auto", cache_dir=tmp_path / "c", vision=True)
    with LLMClient(config, backend=server) as client:
        result = plan_task(task, PlanConfig(answer_format="stated"), client=client)
    assert result.status is TaskStatus.SOLVED, result.reason
    schema = _schema_payloads(server)[0]["response_format"]["schema"]
    assert set(schema["properties"]) == {"objects", "init", "goal"}
