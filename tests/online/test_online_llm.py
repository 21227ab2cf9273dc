"""LLM grounding through the real client and the fake server: passes, repairs, images, ablations."""

from __future__ import annotations

import base64
import json
from pathlib import Path

import pytest
from online_testutil import (
    BLOCKS_FIXED,
    BLOCKS_INSTRUCTION,
    BLOCKS_PASS1,
    DEMO,
    DEMO_PASS1,
    DEMO_PASS2,
    DEMO_PASS2_UNSOLVABLE,
    META,
    PASS1_MATCH,
    PASS2_MATCH,
    REPAIR_MATCH,
    VILAIN_BW,
    call_cli,
    ipc_blocks_folder,
    optimal_cost,
    real_answer,
    vilain_blocks_folder,
)
from test_online_oracle import JSON_KEYS

from shared_data import require
from unidomain.online.grounding import read_answer
from unidomain.online.pipeline import PlanConfig, TaskInput, TaskStatus, plan_task
from unidomain.online.problem_checks import check_grounded
from unidomain.pddl import read_domain, read_problem
from unidomain.testing.fakeserver import FakeOpenAIServer, client_for
from unidomain.testing.scripted import Reply

INSTRUCTION = (DEMO / "instruction.txt").read_text().strip()


def script(server: FakeOpenAIServer, pass1: str, pass2: str, *repairs: str) -> None:
    """Answers by stage and by which turn the request is (repair turns first: they quote pass 1)."""
    if repairs:
        server.add(*repairs, stage="grounding", match=REPAIR_MATCH)
    server.add(pass2, stage="grounding", match=PASS2_MATCH)
    server.add(pass1, stage="grounding", match=PASS1_MATCH)


def o_pre_o_eff(domain_path: Path, problem_path: Path) -> set[str]:
    """O_pre ∪ O_eff from the files, computed here independently of the filter."""
    domain = read_domain(domain_path)
    problem = read_problem(problem_path)
    used = {a.predicate for a in problem.init} | {lit.atom.predicate for lit in problem.goal}
    return {
        name
        for name, op in domain.operators.items()
        if {lit.atom.predicate for lit in [*op.precondition, *op.effect]} & used
    }


def test_correct_run_two_calls_optimal_plan_headers_and_image(
    grounding_server: FakeOpenAIServer, tmp_path: Path
) -> None:
    script(grounding_server, DEMO_PASS1, DEMO_PASS2)
    out = tmp_path / "run"
    client = client_for(grounding_server, tmp_path / "cache", run_dir=out)
    task = TaskInput(META, INSTRUCTION, image=DEMO / "scene.png", task_id="demo_task")
    with client:
        result = plan_task(task, client=client, out_dir=out)
    assert result.status is TaskStatus.SOLVED, result.reason
    assert result.llm_calls == 2 and not result.repairs
    assert result.cost == optimal_cost(META / "domain.pddl", DEMO / "problem.pddl")
    seen = grounding_server.chat_requests
    assert [(r.stage, r.prompt_id) for r in seen] == [
        ("grounding", "demo_task/pass1"),
        ("grounding", "demo_task/pass2"),
    ]
    # The scene image went through the image path: a PNG data URL with the file's bytes.
    parts = seen[0].messages[-1]["content"]
    url = next(p["image_url"]["url"] for p in parts if p["type"] == "image_url")
    assert base64.b64decode(url.split(",", 1)[1]) == (DEMO / "scene.png").read_bytes()
    # Pass 1 shows the grouped predicates and every operator; pass 2 only the compact domain.
    assert "spatial:" in seen[0].text and "(:action wipe_surface" in seen[0].text
    assert "(:action pour" in seen[0].text and "(:action pour" not in seen[1].text
    kept = o_pre_o_eff(META / "domain.pddl", out / "problem_pass1.pddl")
    assert set(read_domain(out / "domain_compact.pddl").operators) == kept
    assert result.operators_kept == len(kept) < result.operators_total
    for name in ("pass1.answer.txt", "problem_pass2.pddl", "problem.pddl", "plan.txt"):
        assert (out / name).is_file()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["llm"]["calls"] == 2 and summary["status"] == "solved"
    trace = [json.loads(line) for line in (out / "trace.jsonl").read_text().splitlines()]
    assert [t.get("prompt_id") for t in trace if t["stage"] == "grounding"] == [
        "demo_task/pass1",
        "demo_task/pass2",
    ]
    config = json.loads((out / "config.json").read_text())
    assert config["llm"]["model"] == "fake-model" and config["grounding"] == "llm"


def test_unsolvable_problem_is_repaired_with_the_planner_verdict(
    grounding_server: FakeOpenAIServer, tmp_path: Path
) -> None:
    script(grounding_server, DEMO_PASS1, DEMO_PASS2_UNSOLVABLE, DEMO_PASS2)
    with client_for(grounding_server, tmp_path / "cache") as client:
        result = plan_task(TaskInput(META, INSTRUCTION, task_id="t1"), client=client)
    assert result.status is TaskStatus.SOLVED
    assert result.llm_calls == 3 and len(result.repairs) == 1
    assert result.repairs[0].after == "planner"
    repair_text = grounding_server.chat_requests[-1].messages[-1]["content"]
    assert "planner verdict: unsolvable" in repair_text
    # The delete relaxation names the goal fact and the fact its action lacks.
    assert "goal (in_bowl corn orange_bowl) can never become true" in repair_text
    assert "needs (holding corn)" in repair_text
    assert grounding_server.chat_requests[-1].prompt_id == "t1/repair"
    assert result.planner_status["compact"] == "unsolvable"
    assert result.planner_status["compact_repaired"] == "solved_optimally"
    assert result.cost == optimal_cost(META / "domain.pddl", DEMO / "problem.pddl")


def test_user_domain_pass1_mistakes_repaired_via_cli(
    grounding_server: FakeOpenAIServer,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    folder = vilain_blocks_folder(tmp_path)
    # Single pass: the pass-1 problem is the one solved, so its errors get the repair call.
    script(grounding_server, BLOCKS_PASS1, "", BLOCKS_FIXED)
    out = tmp_path / "out"
    image = VILAIN_BW / "observations" / "problem1.jpg"
    args = ["plan", str(folder), "--instruction", BLOCKS_INSTRUCTION, "--image", str(image)]
    args.append("--single-pass")
    code, stdout, stderr = call_cli(
        [*args, "--id", "bw1", "-o", str(out), "--json"],
        monkeypatch,
        capsys,
        OPENAI_BASE_URL=grounding_server.base_url,
        UNIDOMAIN_CACHE_DIR=str(tmp_path / "cache"),
    )
    assert code == 0, stderr
    data = json.loads(stdout)
    assert set(data) == JSON_KEYS
    assert data["status"] == "solved" and data["llm_calls"] == 2 and data["repairs"] == 1
    gold = VILAIN_BW / "problems" / "problem1.pddl"
    assert data["cost"] == optimal_cost(folder / "domain.pddl", gold) == len(data["plan"])
    # The repair quoted each of our diagnostics: undeclared object, arity, undeclared predicate.
    repair = grounding_server.chat_requests[1]
    assert repair.prompt_id == "bw1/repair" and repair.stage == "grounding"
    quoted = repair.messages[-1]["content"]
    domain = read_domain(folder / "domain.pddl")
    problem, read = read_answer(BLOCKS_PASS1, "pass1", domain=domain)
    assert problem is not None
    errors = [d for d in [*read, *check_grounded(domain, problem)] if d.is_error]
    assert {d.code for d in errors} >= {"arity-mismatch", "undefined-predicate"}
    for d in errors:
        assert d.message in quoted
    # pink_block, used but not declared, was declared by code (typed block from its use).
    assert "handempty" in quoted and "arm_free" in quoted and "[undefined-object]" not in quoted
    assert any(
        "pink_block" in w
        for w in json.loads((out / "summary.json").read_text())["passes"][0]["warnings"]
    )
    # The real ViLaIn photo went out as a JPEG data URL.
    url = next(
        p["image_url"]["url"]
        for p in grounding_server.chat_requests[0].messages[-1]["content"]
        if p["type"] == "image_url"
    )
    assert url.startswith("data:image/jpeg;base64,")
    kept = o_pre_o_eff(folder / "domain.pddl", out / "problem_repair.pddl")
    assert set(read_domain(out / "domain_compact.pddl").operators) == kept
    assert data["operators_kept"] == len(kept)
    assert [s["verb"] for s in data["skills"]] == ["pick_up", "put_down"] * 3
    assert data["skills"][-1]["words"] == "put the pink block on the red block"


def test_single_pass_and_no_grouping(grounding_server: FakeOpenAIServer, tmp_path: Path) -> None:
    script(grounding_server, DEMO_PASS1, DEMO_PASS2)
    config = PlanConfig(two_pass=False, grouping=False)
    with client_for(grounding_server, tmp_path / "cache") as client:
        result = plan_task(TaskInput(META, INSTRUCTION), config, client=client)
    assert result.status is TaskStatus.SOLVED and result.llm_calls == 1
    (request,) = grounding_server.chat_requests
    assert "spatial:" not in request.text and "(in_bowl ?x - item ?y - bowl)" in request.text


def test_replayed_run_makes_no_request(grounding_server: FakeOpenAIServer, tmp_path: Path) -> None:
    script(grounding_server, DEMO_PASS1, DEMO_PASS2)
    task = TaskInput(META, INSTRUCTION, image=DEMO / "scene.png", task_id="r")
    with client_for(grounding_server, tmp_path / "cache") as client:
        first = plan_task(task, client=client)
    with client_for(grounding_server, tmp_path / "cache", cache_mode="replay") as client:
        second = plan_task(task, client=client)
    assert len(grounding_server.chat_requests) == 2
    assert second.to_json()["plan"] == first.to_json()["plan"]
    assert second.llm_calls == 2  # calls counted, answered from the cache
    assert (first.llm_requests, second.llm_requests) == (2, 0)


def test_unusable_answers_give_invalid_problem(
    grounding_server: FakeOpenAIServer, tmp_path: Path
) -> None:
    chatter = "I'm sorry, I cannot see any objects in this image."
    script(grounding_server, chatter, chatter, chatter)
    with client_for(grounding_server, tmp_path / "cache") as client:
        result = plan_task(TaskInput(META, INSTRUCTION), client=client, out_dir=tmp_path / "o")
    assert result.status is TaskStatus.INVALID_PROBLEM
    assert result.llm_calls == 3 and len(result.repairs) == 1
    assert "no PDDL (define (problem" in result.reason


def test_demo_with_an_llm_runs_the_full_pipeline(
    grounding_server: FakeOpenAIServer,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    script(grounding_server, DEMO_PASS1, DEMO_PASS2)
    out = tmp_path / "demo"
    code, stdout, stderr = call_cli(
        ["demo", "-o", str(out), "--json"],
        monkeypatch,
        capsys,
        OPENAI_BASE_URL=grounding_server.base_url,
        UNIDOMAIN_CACHE_DIR=str(tmp_path / "cache"),
    )
    assert code == 0, stderr
    data = json.loads(stdout)
    assert data["mode"] == "llm" and data["valid"] is True and data["llm_calls"] == 2
    assert data["cost"] == optimal_cost(META / "domain.pddl", DEMO / "problem.pddl")
    assert [r.prompt_id for r in grounding_server.chat_requests] == [
        "demo_corn_towel/pass1",
        "demo_corn_towel/pass2",
    ]
    assert "image_url" in json.dumps(grounding_server.chat_requests[0].messages)
    assert Path(data["report"]).is_file()


def test_plan_batch_with_llm_failure_is_retried_on_rerun(
    grounding_server: FakeOpenAIServer,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    manifest = tmp_path / "manifest.json"
    items = [{"id": "corn", "instruction": INSTRUCTION, "path": str(DEMO)}]
    manifest.write_text(json.dumps(items))
    env = {
        "OPENAI_BASE_URL": grounding_server.base_url,
        "UNIDOMAIN_CACHE_DIR": str(tmp_path / "cache"),
        "UNIDOMAIN_LLM_MAX_ATTEMPTS": "1",
    }
    args = ["plan-batch", str(manifest), str(META), "-o", str(tmp_path / "b"), "--json"]
    grounding_server.add(Reply.error(400, "model not loaded"), stage="grounding")
    code, stdout, _ = call_cli(args, monkeypatch, capsys, **env)
    assert code == 1
    (first,) = json.loads(stdout)
    assert first["status"] == "failed" and "model not loaded" in first["error"]
    script(grounding_server, DEMO_PASS1, DEMO_PASS2)
    code, stdout, _ = call_cli(args, monkeypatch, capsys, **env)
    assert code == 0
    (second,) = json.loads(stdout)
    assert second["status"] == "solved" and second["skipped"] is False
    assert second["llm_calls"] == 2
    code, stdout, _ = call_cli(args, monkeypatch, capsys, **env)
    assert code == 0 and json.loads(stdout)[0]["skipped"] is True
    assert len(grounding_server.chat_requests) == 3


def test_broken_pass2_falls_back_to_the_checked_pass1_problem(
    grounding_server: FakeOpenAIServer, tmp_path: Path
) -> None:
    broken = DEMO_PASS2.replace("(dirty table)", "(dirty table kitchen)")
    script(grounding_server, DEMO_PASS1, broken, broken)
    with client_for(grounding_server, tmp_path / "cache") as client:
        result = plan_task(TaskInput(META, INSTRUCTION), client=client)
    assert result.status is TaskStatus.SOLVED and result.llm_calls == 3
    assert result.repairs[0].after == "pass2"
    assert any("[arity-mismatch]" in d and "dirty" in d for d in result.repairs[0].details)
    assert "pass-1 problem is used" in result.reason


def test_folder_without_metadata_plans_with_unannotated_skills(tmp_path: Path) -> None:
    from unidomain.domains import write_domain_folder

    gold = VILAIN_BW / "problems" / "problem1.pddl"
    require(gold)
    folder = write_domain_folder(tmp_path / "bw", read_domain(VILAIN_BW / "domain.pddl"))
    result = plan_task(TaskInput(folder, BLOCKS_INSTRUCTION, problem=gold))
    assert result.status is TaskStatus.SOLVED
    assert result.cost == optimal_cost(folder / "domain.pddl", gold)
    assert result.skills[0].verb is None and result.skills[0].words.startswith("pick up ")


BW3 = "Stack a on b and b on c (c is on a; a and b are on the table; the hand is empty)."


def test_real_small_model_answers_no_problem_form_then_repaired(
    grounding_server: FakeOpenAIServer, tmp_path: Path
) -> None:
    # Qwen2.5-Coder-0.5B wrote a domain and an "(define (initial-state) ...)" instead of a problem.
    folder = ipc_blocks_folder(tmp_path)
    pass1 = real_answer("q05-qb_problem.txt")
    repair = real_answer("q15-noamx-contended-qb_problem.txt")
    pass2 = real_answer("q15-qb_problem_guided.txt")
    script(grounding_server, pass1, pass2, repair)
    out = tmp_path / "o"
    with client_for(grounding_server, tmp_path / "cache") as client:
        result = plan_task(TaskInput(folder, BW3, task_id="bw3"), client=client, out_dir=out)
    assert result.status is TaskStatus.SOLVED, result.reason
    # Pass 1 gave no problem (filtering keeps the whole domain); pass 2 is read, not repaired.
    assert result.llm_calls == 2 and result.repairs == []
    assert "no (define (problem ...)) form" in result.passes[0]["errors"][0]
    assert result.cost == optimal_cost(folder / "domain.pddl", out / "problem.pddl") == 6


def test_real_small_model_unsolvable_problem_repaired(
    grounding_server: FakeOpenAIServer, tmp_path: Path
) -> None:
    # Qwen2.5-Coder-1.5B's problem passes every check but block b is nowhere: no plan exists.
    folder = ipc_blocks_folder(tmp_path)
    pass1 = real_answer("q15-noamx-contended-qb_problem.txt")
    pass2 = real_answer("q15-qb_problem.txt")
    fixed = real_answer("q15-qb_problem_guided.txt")
    script(grounding_server, pass1, pass2, fixed)
    with client_for(grounding_server, tmp_path / "cache") as client:
        result = plan_task(TaskInput(folder, BW3, task_id="bw3"), client=client)
    assert result.status is TaskStatus.SOLVED and result.cost == 6
    assert [r.after for r in result.repairs] == ["planner"]
    assert result.planner_status["compact"] == "unsolvable"
