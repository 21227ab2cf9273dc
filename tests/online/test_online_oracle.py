"""Oracle grounding end to end: `plan --problem`, `demo` without an LLM, fallback, batch."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from online_testutil import DEMO, META, call_cli, optimal_cost

from unidomain.domains import DomainMeta, OperatorInfo, PredicateInfo, Skill, write_domain_folder
from unidomain.online.batch import plan_batch
from unidomain.online.pipeline import PlanConfig, TaskInput, TaskStatus, plan_task
from unidomain.pddl import parse_domain, read_domain, read_problem

JSON_KEYS = {
    "status",
    "plan",
    "cost",
    "skills",
    "llm_calls",
    "thinking_time_s",
    "planner_time_s",
    "operators_kept",
    "operators_total",
    "repairs",
}


def expected_kept(domain_text: str, problem_path: Path) -> set[str]:
    """O_pre ∪ O_eff computed here from the parsed texts, independently of the filter code."""
    domain = parse_domain(domain_text).model
    problem = read_problem(problem_path)
    used = {a.predicate for a in problem.init} | {lit.atom.predicate for lit in problem.goal}
    kept = set()
    for name, op in domain.operators.items():  # type: ignore[union-attr]
        pre = {lit.atom.predicate for lit in op.precondition}
        eff = {lit.atom.predicate for lit in op.effect}
        if pre & used or eff & used:
            kept.add(name)
    return kept


def test_demo_without_llm_prints_the_optimal_plan_and_validates(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "demo"
    code, stdout, _ = call_cli(
        ["demo", "-o", str(out)], monkeypatch, capsys, UNIDOMAIN_CACHE_DIR=str(tmp_path / "c")
    )
    assert code == 0, stdout
    assert "No LLM is configured: oracle grounding" in stdout
    assert "the plan validates" in stdout
    # The optimum, computed by the planner on the gold problem and the full meta-domain.
    plan = (out / "plan.txt").read_text().splitlines()
    steps = [line for line in plan if line.startswith("(")]
    assert len(steps) == optimal_cost(META / "domain.pddl", DEMO / "problem.pddl")
    for step in steps:
        assert step in stdout
    skills = json.loads((out / "skills.json").read_text())
    assert [s["action"] for s in skills] == steps
    assert all(s["words"] in stdout for s in skills)
    assert {"verb": "open", "object": "yellow_drawer", "target": None}.items() <= next(
        s for s in skills if s["verb"] == "open"
    ).items()
    report = (out / "report.html").read_text()
    assert "data:image/png;base64," in report and steps[0] in report
    assert "domain_compact" not in report  # the file's content is shown, not its name
    assert "(define (domain meta)" in report


def test_plan_with_problem_json_shape_and_outputs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    instruction = (DEMO / "instruction.txt").read_text().strip()
    args = [
        "plan",
        str(META),
        "--instruction",
        instruction,
        "--problem",
        str(DEMO / "problem.pddl"),
    ]
    code, stdout, _ = call_cli([*args, "-o", str(out), "--json"], monkeypatch, capsys)
    assert code == 0
    data = json.loads(stdout)
    assert set(data) == JSON_KEYS
    assert data["status"] == "solved" and data["llm_calls"] == 0 and data["repairs"] == 0
    assert data["cost"] == len(data["plan"]) == len(data["skills"])
    kept = expected_kept((META / "domain.pddl").read_text(), DEMO / "problem.pddl")
    assert data["operators_kept"] == len(kept) and data["operators_total"] == 26
    compact = read_domain(out / "domain_compact.pddl")
    assert set(compact.operators) == kept
    for name in ("problem_oracle.pddl", "problem.pddl", "plan.txt", "skills.json", "trace.jsonl"):
        assert (out / name).is_file(), name
    config = json.loads((out / "config.json").read_text())
    assert config["grounding"] == "oracle" and config["package"]["version"]
    assert config["plan"]["filtering"] is True
    summary = json.loads((out / "summary.json").read_text())
    assert summary["filtering"]["kept"] == sorted(kept)
    stages = [json.loads(line)["stage"] for line in (out / "trace.jsonl").read_text().splitlines()]
    assert stages == ["online.filter", "online.solve.compact"]


def test_no_filtering_keeps_every_operator(tmp_path: Path) -> None:
    task = TaskInput(META, "demo", problem=DEMO / "problem.pddl")
    result = plan_task(task, PlanConfig(filtering=False), out_dir=tmp_path)
    assert result.status is TaskStatus.SOLVED
    assert result.operators_kept == result.operators_total == 26
    assert result.cost == optimal_cost(META / "domain.pddl", DEMO / "problem.pddl")


def chain_folder(tmp: Path) -> Path:
    """A domain where the middle action mentions none of the problem's predicates."""
    text = """(define (domain chain) (:requirements :strips :typing) (:types thing)
      (:predicates (raw ?x - thing) (cut ?x - thing) (cooked ?x - thing) (served ?x - thing))
      (:action slice :parameters (?x - thing) :precondition (raw ?x)
        :effect (and (cut ?x) (not (raw ?x))))
      (:action cook :parameters (?x - thing) :precondition (cut ?x)
        :effect (and (cooked ?x) (not (cut ?x))))
      (:action serve :parameters (?x - thing) :precondition (cooked ?x) :effect (served ?x)))"""
    domain = parse_domain(text).model
    meta = DomainMeta(
        predicates={p: PredicateInfo("state") for p in ("raw", "cut", "cooked", "served")},
        operators={
            "slice": OperatorInfo(Skill("press", "?x")),
            "cook": OperatorInfo(Skill("turn_on", "?x")),
            "serve": OperatorInfo(Skill("push", "?x")),
        },
    )
    folder = write_domain_folder(tmp / "chain", domain, meta)  # type: ignore[arg-type]
    (tmp / "p.pddl").write_text(
        "(define (problem p) (:domain chain) (:objects soup - thing)"
        " (:init (raw soup)) (:goal (served soup)))"
    )
    return folder


def test_full_domain_fallback_is_reported(tmp_path: Path) -> None:
    folder = chain_folder(tmp_path)
    result = plan_task(TaskInput(folder, "serve the soup", problem=tmp_path / "p.pddl"))
    assert result.status is TaskStatus.SOLVED_FULL_DOMAIN
    assert result.filtering is not None and set(result.filtering.kept) == {"slice", "serve"}
    assert result.planner_status == {"compact": "unsolvable", "full": "solved_optimally"}
    assert result.plan == ["(slice soup)", "(cook soup)", "(serve soup)"]
    assert "full meta-domain has one" in result.reason
    assert result.to_json()["status"] == "solved_full_domain"
    assert [s.words for s in result.skills] == [
        "press the soup",
        "turn on the soup",
        "push the soup",
    ]


def test_oracle_problem_with_errors_is_an_input_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.pddl"
    bad.write_text((DEMO / "problem.pddl").read_text().replace("(hand_free)", "(hand_free corn)"))
    args = [
        "plan",
        str(META),
        "--instruction",
        "x",
        "--problem",
        str(bad),
        "-o",
        str(tmp_path / "o"),
    ]
    code, stdout, _ = call_cli(args, monkeypatch, capsys)
    assert code == 2
    assert "invalid_problem" in stdout and "hand_free" in stdout


def test_batch_over_a_manifest_resumes(tmp_path: Path) -> None:
    chain_folder(tmp_path)
    task = tmp_path / "tasks" / "soup"
    task.mkdir(parents=True)
    (task / "problem.pddl").write_text((tmp_path / "p.pddl").read_text())
    manifest = tmp_path / "tasks" / "manifest.jsonl"
    manifest.write_text(json.dumps({"id": "soup", "instruction": "serve", "path": "soup"}) + "\n")
    out = tmp_path / "batch"
    first = plan_batch(manifest, tmp_path / "chain", out)
    assert [(r["id"], r["status"], r["skipped"]) for r in first] == [
        ("soup", "solved_full_domain", False)
    ]
    assert (out / "soup" / "plan.txt").is_file()
    again = plan_batch(manifest, tmp_path / "chain", out)
    assert again[0]["skipped"] is True and again[0]["cost"] == 3
    lines = (out / "status.jsonl").read_text().splitlines()
    assert len(lines) == 1
    manifest.write_text(
        manifest.read_text()
        + json.dumps({"id": "soup2", "instruction": "serve", "path": "soup"})
        + "\n"
    )
    third = plan_batch(manifest, tmp_path / "chain", out)
    assert [r["skipped"] for r in third] == [True, False]
