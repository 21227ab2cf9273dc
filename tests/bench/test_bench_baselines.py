"""VLM-CoT and Code-as-Policies end to end: scripted answers on the fake server, evaluated."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest
from bench_testutil import CORN_OPTIMAL, META, eval_on_server

from unidomain.bench.methods import MethodSettings
from unidomain.bench.runner import run_eval
from unidomain.llm.fakeserver import FakeOpenAIServer, fake_openai_server

CORN = "Move the corn"
PEN = "Take the pen out"


@pytest.fixture
def server() -> Iterator[FakeOpenAIServer]:
    with fake_openai_server() as s:
        yield s


def _requests_ok(server: FakeOpenAIServer, stage: str, ids: list[str]) -> None:
    seen = server.chat_requests
    assert server.shape_errors == []
    assert sorted(r.prompt_id or "" for r in seen) == sorted(ids)
    assert {r.stage for r in seen} == {stage}
    first = seen[0]
    assert "pick_up(object" in first.text and "lean(object" in first.text  # the skill list
    parts = first.messages[-1]["content"]
    assert any(p.get("type") == "image_url" for p in parts)  # the scene image


def test_vlm_cot(small_suite: Path, server: FakeOpenAIServer, tmp_path: Path) -> None:
    server.add(
        "The bowl stands on the rack and the lid covers the pot, so both must come off "
        "first.\n\nPLAN:\n" + CORN_OPTIMAL,
        stage="baselines.vlm_cot",
        match=CORN,
    )
    server.add(
        "Plan: open the green drawer\n2. take the pen out of it\n3. put the pen on the desk\n",
        stage="baselines.vlm_cot",
        match=PEN,
    )
    report = eval_on_server(
        small_suite, server, tmp_path / "cache", "vlm-cot", ["kitchen_01", "desktop_01"]
    )
    results = {t.evaluation.task_id: t for t in report.tasks}
    assert results["kitchen_01"].evaluation.success
    assert results["kitchen_01"].evaluation.cost == 10
    assert results["desktop_01"].evaluation.success
    assert results["desktop_01"].evaluation.cost == 3
    assert all(t.llm_calls == 1 and t.thinking_time_s >= 0 for t in report.tasks)
    assert report.overall["SR"] == 1.0 and report.overall["llm_calls"] == 1.0
    _requests_ok(server, "baselines.vlm_cot", ["kitchen_01/vlm-cot", "desktop_01/vlm-cot"])


def test_code_as_policies(small_suite: Path, server: FakeOpenAIServer, tmp_path: Path) -> None:
    program = """Here is the program.
```python
def move(thing, source, target):
    pick_up(thing, source)
    put_down(thing, target)

move("orange_bowl", "rack", "table")
pick_up("lid", "pot")
move("corn", "pot", "orange_bowl")
open("yellow_drawer")
pick_up("towel", "yellow_drawer")
wipe("towel", "table")
put_down("towel", "yellow_drawer")
for d in ["yellow_drawer"]:
    close(d)
```"""
    server.add(program, stage="baselines.code_as_policies", match=CORN)
    server.add(
        "```python\nimport os\nos.system('rm -rf /')\n```",
        stage="baselines.code_as_policies",
        match=PEN,
    )
    report = eval_on_server(
        small_suite, server, tmp_path / "cache", "code-as-policies", ["kitchen_01", "desktop_01"]
    )
    results = {t.evaluation.task_id: t.evaluation for t in report.tasks}
    assert results["kitchen_01"].success and results["kitchen_01"].cost == 10
    failure = results["desktop_01"].failure
    assert failure is not None and failure.cls == "parse_error"
    assert "imports are not allowed" in failure.reason
    assert report.overall["SR"] == 0.5
    _requests_ok(
        server,
        "baselines.code_as_policies",
        ["kitchen_01/code-as-policies", "desktop_01/code-as-policies"],
    )


def test_unidomain_with_llm_grounding(
    small_suite: Path, server: FakeOpenAIServer, tmp_path: Path
) -> None:
    gold = (small_suite / "Desktop" / "desktop_01" / "gold" / "problem.pddl").read_text()
    server.add(f"The problem:\n```pddl\n{gold}```\n", stage="grounding", repeat_last=True)
    report = eval_on_server(
        small_suite,
        server,
        tmp_path / "cache",
        "unidomain",
        ["desktop_01"],
        grounding="llm",
        meta_dir=META,
    )
    (result,) = report.tasks
    assert result.evaluation.success and result.evaluation.cost == 3
    assert result.llm_calls == 2
    assert result.grounding is not None and result.grounding.exact
    assert report.grounding_accuracy["Desktop"] == {"N": 1, "exact": 1.0, "equivalent": 1.0}
    assert [r.prompt_id for r in server.chat_requests] == ["desktop_01/pass1", "desktop_01/pass2"]


def test_react_observations_from_the_reference_world(
    small_suite: Path, server: FakeOpenAIServer, tmp_path: Path
) -> None:
    server.add(
        "Thought: the pen is in the drawer.\nAction: pick_up(pen, green_drawer)",
        "Thought: it is closed, open it.\nAction: open(green_drawer)",
        "Action: take the pen out of the green drawer",
        "Action: teleport(pen)",
        "Thought: now onto the desk.\nAction: put_down(pen, desk)",
        "Action: done",
        stage="baselines.react",
    )
    report = eval_on_server(small_suite, server, tmp_path / "cache", "react", ["desktop_01"])
    (result,) = report.tasks
    assert result.evaluation.success and result.evaluation.cost == 3
    assert result.llm_calls == 6
    seen = server.chat_requests
    assert [r.prompt_id for r in seen] == [f"desktop_01/react/{i:02d}" for i in range(6)]
    assert "pick_up(pen, green_drawer) failed" in seen[1].text
    assert "(drawer_open green_drawer)" in seen[1].text
    assert "open(green_drawer) done" in seen[2].text
    assert "could not read the action" in seen[4].text


def test_react_budget_is_twice_the_optimum(
    small_suite: Path, server: FakeOpenAIServer, tmp_path: Path
) -> None:
    server.add("Action: fold(towel)", stage="baselines.react", repeat_last=True)
    report = eval_on_server(small_suite, server, tmp_path / "cache", "react", ["desktop_01"])
    (result,) = report.tasks
    assert result.llm_calls == 2 * 3  # c* = 3
    assert result.evaluation.failure is not None
    assert result.evaluation.failure.cls == "no_plan"


def test_ablations_are_methods(small_suite: Path) -> None:
    from unidomain.bench.methods import METHODS, NoFiltering

    assert {"unidomain-no-grouping", "unidomain-no-filtering", "unidomain-single-pass"} <= set(
        METHODS
    )
    assert NoFiltering(MethodSettings(meta_dir=META)).plan_config().filtering is False
    report = run_eval(
        small_suite,
        method="unidomain-no-filtering",
        settings=MethodSettings(meta_dir=META),
        only=["desktop_01"],
    )
    (result,) = report.tasks
    assert result.evaluation.success and result.evaluation.cost == 3
    assert report.label == "unidomain-no-filtering (oracle grounding)"


VLM_PDDL_ANSWER = """Here is my model.
```pddl
(define (domain desk)
  (:requirements :strips :typing)
  (:types thing drawer)
  (:predicates (in ?o - thing ?d - drawer) (shut ?d - drawer) (opened ?d - drawer)
               (free) (held ?o - thing) (on_desk ?o - thing))
  (:action open
    :parameters (?d - drawer)
    :precondition (and (shut ?d) (free))
    :effect (and (opened ?d) (not (shut ?d))))
  (:action pick_up_from_drawer
    :parameters (?o - thing ?d - drawer)
    :precondition (and (in ?o ?d) (opened ?d) (free))
    :effect (and (held ?o) (not (in ?o ?d)) (not (free))))
  (:action put_down
    :parameters (?o - thing)
    :precondition (held ?o)
    :effect (and (on_desk ?o) (free) (not (held ?o)))))
```
```pddl
(define (problem pen) (:domain desk)
  (:objects pen - thing green_drawer - drawer)
  (:init (in pen green_drawer) (shut green_drawer) (free))
  (:goal (on_desk pen)))
```"""


def test_vlm_pddl(small_suite: Path, server: FakeOpenAIServer, tmp_path: Path) -> None:
    from unidomain.bench.baselines import skill_of_action
    from unidomain.domains import Skill

    assert skill_of_action("pick_up_from_drawer", ("?o", "?d")) == Skill("pick_up", "?o", "?d")
    assert skill_of_action("turn_on_lamp", ("?l",)) == Skill("turn_on", "?l", None)
    assert skill_of_action("teleport", ("?x",)) is None
    server.add(VLM_PDDL_ANSWER, stage="baselines.vlm_pddl", match=PEN)
    server.add("I cannot write PDDL for this.", stage="baselines.vlm_pddl", match=CORN)
    report = eval_on_server(
        small_suite, server, tmp_path / "cache", "vlm-pddl", ["desktop_01", "kitchen_01"]
    )
    results = {t.evaluation.task_id: t.evaluation for t in report.tasks}
    pen = results["desktop_01"]
    assert pen.success and pen.cost == 3
    assert [s["action"] for s in pen.steps][-1] == "(put_on_table pen desk)"
    corn = results["kitchen_01"].failure
    assert corn is not None and corn.cls == "parse_error"


def test_eval_folder_keeps_each_tasks_answers_and_problems(
    small_suite: Path, server: FakeOpenAIServer, tmp_path: Path
) -> None:
    from unidomain.llm.fakeserver import client_for

    gold = (small_suite / "Desktop" / "desktop_01" / "gold" / "problem.pddl").read_text()
    server.add(f"```pddl\n{gold}```\n", stage="grounding", repeat_last=True)
    out = tmp_path / "eval"
    with client_for(server, tmp_path / "cache") as client:
        settings = MethodSettings(client=client, grounding="llm", meta_dir=META)
        run_eval(
            small_suite, method="unidomain", settings=settings, only=["desktop_01"], out_dir=out
        )
    run = out / "runs" / "desktop_01"
    assert (run / "pass1.answer.txt").read_text().startswith("```pddl")
    assert (run / "pass2.answer.txt").is_file() and (run / "problem.pddl").is_file()
    summary = json.loads((run / "summary.json").read_text())
    assert summary["status"] == "solved" and "recorded_thinking_time_s" in summary
