"""The per-demonstration loop through the real client and the fake server, scripted by stage."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path

import pytest
from pretrain_testutil import (
    ARITY_DOMAIN,
    BLOCKS_DOMAIN,
    BROKEN_DOMAIN,
    CONFLICT_DOMAIN,
    FIXED_DOMAIN,
    FULL_DOMAIN,
    INVALID,
    PICK_ONLY_DOMAIN,
    PROPOSAL_PICK,
    PROPOSAL_PLACE,
    TESTS_WITH_INVALID,
    UNSOLVABLE_DOMAIN,
    VALID,
    blocks_problem,
    problems_answer,
    script_item,
    write_keyframes,
)

from unidomain.domains import read_domain_folder
from unidomain.fusion.atomic import load_atomic
from unidomain.llm.client import LLMClient
from unidomain.llm.fakeserver import FakeOpenAIServer, client_for, fake_openai_server
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.loop import Demonstration, Status, learn_atomic_domain, write_result

INSTRUCTION = "Put the cup on the rack."
FAST = PretrainConfig(tests=3, planner_time_s=2.0)  # K = 3 keeps the planner calls few


@pytest.fixture()
def server() -> Iterator[FakeOpenAIServer]:
    with fake_openai_server() as srv:
        yield srv


@pytest.fixture()
def demo(tmp_path: Path) -> Demonstration:
    return Demonstration("demo_01", INSTRUCTION, write_keyframes(tmp_path / "kf"))


def _client(server: FakeOpenAIServer, tmp_path: Path) -> LLMClient:
    return client_for(server, tmp_path / "cache")


def _stages(server: FakeOpenAIServer) -> list[str]:
    return [r.stage or "" for r in server.chat_requests]


def _last(server: FakeOpenAIServer, stage: str) -> str:
    return [r for r in server.chat_requests if r.stage == stage][-1].text


def test_missing_operator_is_added_by_refinement_in_round_2(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path
) -> None:
    script_item(server, "cup on the rack", revision=PICK_ONLY_DOMAIN, refinement=FULL_DOMAIN)
    res = learn_atomic_domain(demo, _client(server, tmp_path), FAST)
    assert res.status is Status.PASSED
    assert len(res.rounds) == 2 and res.score == 1.0
    assert res.rounds[0].score == pytest.approx(1 / 3)
    assert res.failure_modes == {"missing_operator": 2}
    # Round 2 asks no new tests: the vocabulary is unchanged and every test was valid, so the
    # same request would get the same answer; round 1's tests are used again.
    assert _stages(server) == [
        "proposal",
        "proposal",
        "revision",
        "test_problems",
        "refinement",
        "verification",
    ]
    # Every request names its stage and a prompt id that starts with the item id.
    for req in server.chat_requests:
        assert req.prompt_id is not None and req.prompt_id.startswith("demo_01/")
    assert [r.prompt_id for r in server.chat_requests][:3] == [
        "demo_01/proposal/01",
        "demo_01/proposal/02",
        "demo_01/revision",
    ]
    # A proposal shows the two keyframes; the test problems never see an operator.
    first = server.chat_requests[0].messages[-1]["content"]
    assert [p["type"] for p in first].count("image_url") == 2
    tests_req = _last(server, "test_problems")
    assert "(:action" not in tests_req and "pick_up" not in tests_req
    assert "(holding ?r - robot ?o - item)" in tests_req
    # The refinement quotes the planner's verdict and the failure modes.
    refine = _last(server, "refinement")
    assert "no operator makes the goal (on_rack cup) true" in refine
    assert "missing_operator 2" in refine
    assert "test 1: solved" in refine
    assert res.llm_calls == 6 and res.tokens_in > 0 and res.tokens_out > 0

    out = write_result(res, tmp_path / "out" / "demo_01")
    folder = read_domain_folder(out)
    assert sorted(folder.domain.operators) == ["pick_up", "place_on_rack"]
    assert [name for name, _ in folder.tests] == [f"task_0{i}.pddl" for i in range(1, 4)]
    assert folder.instruction == INSTRUCTION
    atomic = load_atomic(out)
    assert atomic.meta.operators["pick_up"].sources == ["demo_01/pick_up"]
    assert atomic.meta.operators["pick_up"].skill is not None
    assert atomic.meta.operators["pick_up"].skill.verb == "pick_up"
    assert (out / "trace.jsonl").read_text().count('"kind": "llm_call"') == 6


@pytest.mark.parametrize(
    ("broken", "mode", "quoted"),
    [
        (BROKEN_DOMAIN, "syntax_error", "domain.pddl:"),
        (ARITY_DOMAIN, "undefined_predicate", "predicate 'holding' takes 2 arguments"),
        (CONFLICT_DOMAIN, "logical_conflict", "both adds and deletes (hand_free ?r)"),
    ],
)
def test_static_failure_is_caught_before_the_planner_and_repaired(
    server: FakeOpenAIServer,
    demo: Demonstration,
    tmp_path: Path,
    broken: str,
    mode: str,
    quoted: str,
) -> None:
    script_item(server, "cup on the rack", revision=broken, refinement=FULL_DOMAIN)
    res = learn_atomic_domain(demo, _client(server, tmp_path), FAST)
    assert res.status is Status.PASSED and len(res.rounds) == 2
    assert mode in res.failure_modes
    assert res.rounds[0].outcomes == []  # no test, no planner call in the failed round
    assert _stages(server)[3:5] == ["refinement", "test_problems"]
    assert quoted in _last(server, "refinement")


def test_unsolvable_tests_are_quoted_to_refinement_with_the_planner_verdict(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path
) -> None:
    script_item(server, "cup on the rack", revision=UNSOLVABLE_DOMAIN, refinement=FULL_DOMAIN)
    res = learn_atomic_domain(demo, _client(server, tmp_path), FAST)
    assert res.status is Status.PASSED and len(res.rounds) == 2
    assert res.failure_modes == {"unsolvable_test": 2}
    assert [o.status for o in res.rounds[0].outcomes] == ["solved_optimally"] + ["unsolvable"] * 2
    refine = _last(server, "refinement")
    assert "test 2: unsolvable" in refine and "planner log (end):" in refine
    assert "translator error: Simplified to trivially false goal" in refine
    assert "Task is provably unsolvable." in refine  # the end of the planner's log
    assert "(define (problem test_2)" in refine  # the failed test itself is shown


def test_commonsense_violation_fails_the_round(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path
) -> None:
    script_item(server, "cup on the rack", verification=[INVALID, VALID], refinement=FIXED_DOMAIN)
    res = learn_atomic_domain(demo, _client(server, tmp_path), FAST)
    assert res.status is Status.PASSED and len(res.rounds) == 2
    assert res.failure_modes == {"commonsense_violation": 1}
    refine = _last(server, "refinement")
    assert "while holding the cup" in refine
    assert "put_on_rack" in res.domain_text
    # The hardest solved test (longest plan) was the one verified.
    assert "(on_rack plate)" in server.chat_requests[4].text


def test_never_converging_domain_fails_after_l_rounds(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path
) -> None:
    # Each refinement is broken differently (a refinement that returns the same text would
    # make the next round repeat every request, which ends the loop early).
    again = BROKEN_DOMAIN.replace("(:predicates", "\n  (:predicates")
    script_item(
        server, "cup on the rack", revision=BROKEN_DOMAIN, refinement=[again, BROKEN_DOMAIN]
    )
    cfg = replace(FAST, rounds=3)
    res = learn_atomic_domain(demo, _client(server, tmp_path), cfg)
    assert res.status is Status.FAILED and len(res.rounds) == 3
    assert _stages(server).count("refinement") == 2
    assert res.failure_modes == {"syntax_error": 3}
    out = write_result(res, tmp_path / "demo_01")
    assert (out / "result.json").is_file() and (out / "trace.jsonl").is_file()
    assert (out / "domain.txt").read_text() == res.domain_text  # kept for inspection


def test_invalid_tests_are_counted_and_the_domain_passes_on_the_valid_ones(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path
) -> None:
    script_item(server, "cup on the rack", tests=TESTS_WITH_INVALID)
    res = learn_atomic_domain(demo, _client(server, tmp_path), replace(FAST, tests=5))
    assert res.status is Status.PASSED and len(res.rounds) == 1
    assert res.to_json()["invalid_tests"] == 2
    assert res.failure_modes == {"invalid_test": 2}
    reasons = [o.reason for o in res.rounds[0].outcomes if o.status == "invalid"]
    assert "'mug'" in reasons[0] and "already holds" in reasons[1]
    assert [name for name, _ in res.tests] == ["task_01.pddl", "task_03.pddl", "task_05.pddl"]


def test_fewer_than_three_valid_tests_fail_the_round(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path
) -> None:
    two = problems_answer(*TESTS_WITH_INVALID.split("```pddl")[1:3])
    script_item(server, "cup on the rack", tests=two)
    res = learn_atomic_domain(demo, _client(server, tmp_path), PretrainConfig(rounds=1))
    assert res.status is Status.FAILED
    assert res.rounds[0].valid_tests == 1 and res.to_json()["invalid_tests"] == 4


def test_a_test_that_times_out_is_not_solved(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path
) -> None:
    tests = problems_answer(*(blocks_problem(i, n) for i, n in enumerate((3, 4, 5, 6, 11), 1)))
    script_item(server, "cup on the rack", revision=BLOCKS_DOMAIN, tests=tests)
    res = learn_atomic_domain(demo, _client(server, tmp_path), PretrainConfig(planner_time_s=1.0))
    outcome = res.rounds[0].outcomes[4]
    assert outcome.status == "timeout" and not outcome.solved and outcome.plan == []
    assert res.status is Status.PASSED and res.score == pytest.approx(0.8)
    assert res.failure_modes == {"planner_timeout": 1}
    assert [name for name, _ in res.tests][-1] == "task_05.pddl"  # valid, kept for fusion


def test_vision_off_asks_one_proposal_for_all_steps(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path
) -> None:
    # Without images, per-step requests would differ only by the step number (a real model
    # answered steps 2-6 byte-identically): one request asks for every step's action.
    server.add(PROPOSAL_PICK + "\n" + PROPOSAL_PLACE, stage="proposal")
    script_item(server, "cup on the rack")
    res = learn_atomic_domain(demo, _client(server, tmp_path), replace(FAST, vision=False))
    assert res.status is Status.PASSED
    assert _stages(server)[:2] == ["proposal", "revision"]
    proposal = server.chat_requests[0]
    assert proposal.prompt_id == "demo_01/proposal/all"
    assert all(isinstance(m["content"], str) for m in proposal.messages)
    assert "about 2 steps" in proposal.text and INSTRUCTION in proposal.text


@pytest.mark.parametrize(
    ("switch", "stages"),
    [
        # D0 keeps the proposal's missing ')': round 1 fails on syntax, refinement fixes it.
        ("revision", ["proposal", "proposal", "refinement", "test_problems", "verification"]),
        ("solvability", ["proposal", "proposal", "revision"]),
        ("verification", ["proposal", "proposal", "revision", "test_problems"]),
    ],
)
def test_ablation_switches_skip_their_stage(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path, switch: str, stages: list[str]
) -> None:
    script_item(server, "cup on the rack")
    cfg = replace(FAST, **{switch: False})  # type: ignore[arg-type]
    res = learn_atomic_domain(demo, _client(server, tmp_path), cfg)
    assert _stages(server) == stages
    assert res.status is Status.PASSED


def test_no_closed_loop_is_one_round_without_refinement(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path
) -> None:
    script_item(server, "cup on the rack", revision=PICK_ONLY_DOMAIN)
    res = learn_atomic_domain(demo, _client(server, tmp_path), replace(FAST, closed_loop=False))
    assert res.status is Status.FAILED and len(res.rounds) == 1
    assert "refinement" not in _stages(server)


def test_a_failing_model_ends_in_status_error(
    server: FakeOpenAIServer, demo: Demonstration, tmp_path: Path
) -> None:
    from unidomain.llm.scripted import Reply

    server.add(Reply.error(400, "model not found"), stage="proposal", repeat_last=True)
    res = learn_atomic_domain(demo, _client(server, tmp_path), FAST)
    assert res.status is Status.ERROR and res.error and "model not found" in res.error
    assert res.to_json()["status"] == "error"
    assert VALID  # the scripted answers module stays importable
