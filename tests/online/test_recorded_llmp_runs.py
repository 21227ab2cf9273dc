"""Answers a real model (Qwen2.5-Coder-1.5B) wrote to today's grounding prompts, replayed.

tests/fixtures/real-runs/*.json hold, per LLM+P task and answer form (free text or the JSON
object under the schema), the model's answers by prompt id and what the recording run made of
them. Each is replayed by prompt id through the same settings as benchmarks/real_model.py; the
status and the equivalence to the gold problem must stay what they were. The domains and gold
problems are read from ../shared/data.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from unidomain.bench.grounding_accuracy import compare_problems
from unidomain.domains import write_domain_folder
from unidomain.llm.backend import RawCompletion
from unidomain.llm.client import LLMClient
from unidomain.llm.config import LLMConfig
from unidomain.online.pipeline import PlanConfig, TaskInput, plan_task
from unidomain.pddl import read_domain, read_problem

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "real-runs"


def _runs() -> list[tuple[str, dict[str, Any]]]:
    out = []
    for path in sorted(FIXTURES.glob("*.json")):
        data = json.loads(path.read_text())
        for run in data["runs"]:
            out.append((path.name, {**run, "model": data["model"], "domain": data["domain"]}))
    return out


class ByPromptId:
    """Answers each grounding request with the recorded answer of its prompt id."""

    name = "recorded"

    def __init__(self, answers: dict[str, str]) -> None:
        self.answers, self.asked = answers, []

    def send(self, _payload: dict[str, Any], *, stage: str, prompt_id: str, **_: Any) -> Any:
        self.asked.append(prompt_id)
        if stage == "probe":  # the recording server enforced json_object + schema
            return RawCompletion('{"probe": "enforced_b7"}', "stop", "m", 9, 3)
        assert prompt_id in self.answers, f"the model was never asked {prompt_id}"
        return RawCompletion(self.answers[prompt_id], "stop", "m", 900, 100)

    async def asend(self, payload: dict[str, Any], **kw: Any) -> Any:
        return self.send(payload, **kw)

    def close(self) -> None:
        pass


RUNS = _runs()


@pytest.mark.skipif(not RUNS, reason="no recorded real-model fixtures")
@pytest.mark.parametrize(
    ("fixture", "run"), RUNS, ids=[f"{r['domain']}-{r['task']}-{r['form']}" for _, r in RUNS]
)
def test_recorded_answer_replays_to_the_same_outcome(
    shared_data: Path, tmp_path: Path, fixture: str, run: dict[str, Any]
) -> None:
    base = shared_data / "llm-plus-p" / "domains" / run["domain"]
    if not base.is_dir():
        pytest.skip(f"LLM+P data not found at {base}")
    folder = write_domain_folder(tmp_path / "domain", read_domain(base / "domain.pddl"))
    backend = ByPromptId(run["answers"])
    config = LLMConfig(model=run["model"], json_mode="auto", cache_mode="off", max_attempts=1)
    with LLMClient(config, backend=backend) as client:
        result = plan_task(
            TaskInput(
                folder, (base / f"{run['task']}.nl").read_text().strip(), task_id=run["task"]
            ),
            PlanConfig(two_pass=False, max_repairs=1, answer_format=run["form"], time_limit_s=60),
            client=client,
            out_dir=tmp_path / "out",
        )
    assert result.status.value == run["status"], (fixture, result.reason)
    assert result.llm_calls == run["llm_calls"]
    equivalent = False
    if (tmp_path / "out" / "problem.pddl").is_file() and result.status.value != "invalid_problem":
        problem = read_problem(tmp_path / "out" / "problem.pddl")
        gold = read_problem(base / f"{run['task']}.pddl")
        equivalent = compare_problems(read_domain(base / "domain.pddl"), problem, gold).equivalent
    assert equivalent == run["equivalent"]
