"""The shipped examples offline: scripted grounding answers and the demo manifest (README)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from online_testutil import DEMO, META, call_cli, optimal_cost

SCRIPT = f"scripted:{DEMO / 'grounding-script.json'}"
INSTRUCTION = (DEMO / "instruction.txt").read_text().strip()


def test_plan_with_the_shipped_scripted_answers(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "llm"
    args = ["plan", str(META), "--instruction", INSTRUCTION, "--image", str(DEMO / "scene.png")]
    args += ["--scene-text", str(DEMO / "scene.txt"), "--id", "demo", "--llm", SCRIPT]
    code, stdout, stderr = call_cli(
        [*args, "-o", str(out), "--json"], monkeypatch, capsys, UNIDOMAIN_CACHE_DIR=str(tmp_path)
    )
    assert code == 0, stderr
    data = json.loads(stdout)
    # Pass 1 only drafts the problem for filtering: its errors are recorded, not repaired by a
    # call; pass 2 is right at once.
    assert (data["llm_calls"], data["repairs"]) == (2, 0)
    assert data["cost"] == optimal_cost(META / "domain.pddl", DEMO / "problem.pddl")
    summary = json.loads((out / "summary.json").read_text())
    details = summary["passes"][0]["errors"]
    assert any("[arity-mismatch]" in d for d in details)
    # The undeclared rack1 beside the type name rack declared as an object: fixed by code.
    warnings = summary["passes"][0]["warnings"]
    assert any("[repair-declare-object]" in w and "rack1" in w for w in warnings)
    assert any("[repair-drop-type-object]" in w and "'rack'" in w for w in warnings)
    # Positions are those of the model's whole answer (prose and fence lines included).
    answer = (out / "pass1.answer.txt").read_text().splitlines()
    line = int(details[0].split(":")[1])
    assert "(on_table orange_bowl table)" in answer[line - 1]


def test_demo_with_scripted_answers_and_batch_over_the_demo_manifest(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    env = {"UNIDOMAIN_CACHE_DIR": str(tmp_path / "cache")}
    code, stdout, _ = call_cli(
        ["demo", "--llm", SCRIPT, "-o", str(tmp_path / "d"), "--json"], monkeypatch, capsys, **env
    )
    assert code == 0
    data = json.loads(stdout)
    assert data["mode"] == "llm" and data["valid"] and data["llm_calls"] == 2
    batch = ["plan-batch", str(DEMO / "manifest.jsonl"), str(META), "--oracle", "--json"]
    batch += ["-o", str(tmp_path / "b")]
    code, stdout, _ = call_cli(batch, monkeypatch, capsys, **env)
    assert code == 0 and json.loads(stdout)[0]["status"] == "solved"
    code, stdout, _ = call_cli(batch, monkeypatch, capsys, **env)
    assert code == 0 and json.loads(stdout)[0]["skipped"] is True
