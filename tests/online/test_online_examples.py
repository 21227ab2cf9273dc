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
    assert (data["llm_calls"], data["repairs"]) == (3, 1)
    assert data["cost"] == optimal_cost(META / "domain.pddl", DEMO / "problem.pddl")
    summary = json.loads((out / "summary.json").read_text())
    details = summary["repair_calls"][0]["details"]
    assert any("[arity-mismatch]" in d for d in details)
    assert any("[undefined-object]" in d and "rack1" in d for d in details)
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
    assert data["mode"] == "llm" and data["valid"] and data["llm_calls"] == 3
    batch = ["plan-batch", str(DEMO / "manifest.jsonl"), str(META), "--oracle", "--json"]
    batch += ["-o", str(tmp_path / "b")]
    code, stdout, _ = call_cli(batch, monkeypatch, capsys, **env)
    assert code == 0 and json.loads(stdout)[0]["status"] == "solved"
    code, stdout, _ = call_cli(batch, monkeypatch, capsys, **env)
    assert code == 0 and json.loads(stdout)[0]["skipped"] is True
