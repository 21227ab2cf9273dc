"""The recorded real-model runs (../shared/data/real-runs) replayed through today's grounding.

The recordings were made with older prompts, so their cache keys no longer match a request;
what stays true is the model's answer to each step. A backend answers each request by its
prompt id (`<task>/pass1`, `<task>/pass2`, `<task>/repair`, ...) with the recorded answer of
that model, and the test pins what the current code makes of those answers: the status, the
requests made, the root cause it reports and the deterministic repairs it applied. A request
for a step that was never recorded fails the test.
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path
from typing import Any

import pytest

from unidomain.llm.backend import RawCompletion
from unidomain.llm.client import LLMClient
from unidomain.llm.config import LLMConfig
from unidomain.online.feedback import root_cause
from unidomain.online.pipeline import PlanConfig, TaskInput, TaskStatus, plan_task

META = Path(__file__).resolve().parents[2] / "data" / "meta"
Q15 = "qwen2.5-coder-1.5b-instruct-q4_k_m.gguf"
Q05 = "qwen2.5-coder-0.5b-instruct-q4.gguf"


class Recorded:
    """Answers a grounding request with the recorded answer of its prompt id."""

    name = "recorded"

    def __init__(self, answers: dict[str, str], model: str) -> None:
        self.answers, self.model, self.asked = answers, model, []

    def send(self, _payload: dict[str, Any], *, stage: str, prompt_id: str, **_: Any) -> Any:
        self.asked.append(prompt_id)
        assert stage == "grounding"
        assert prompt_id in self.answers, f"no recorded answer for {prompt_id}"
        return RawCompletion(self.answers[prompt_id], "stop", self.model, 900, 200)

    async def asend(self, payload: dict[str, Any], **kw: Any) -> Any:
        return self.send(payload, **kw)

    def close(self) -> None:
        pass


def _recorded(root: Path, model: str) -> dict[str, str]:
    db = sqlite3.connect(f"file:{root / 'llm-cache.sqlite'}?mode=ro", uri=True)
    try:
        rows = db.execute(
            "SELECT prompt_id, answer FROM answers WHERE stage = 'grounding' AND model = ?",
            (model,),
        ).fetchall()
    finally:
        db.close()
    return {pid: json.loads(answer)["text"] for pid, answer in rows}


# model, task -> (status, root-cause code, repair warnings the pass-2 answer needed)
PINNED = {
    (Q15, "blocks_03"): (
        "invalid_problem",
        "untyped-object",
        {"repair-declare-object", "repair-object-type"},
    ),
    (Q15, "combo_01"): ("invalid_problem", "undefined-predicate", {"repair-object-type"}),
    (Q15, "desktop_04"): (
        "invalid_problem",
        "undefined-predicate",
        {"repair-declare-object", "repair-drop-type-object", "repair-object-type"},
    ),
    (Q15, "kitchen_01"): (
        "invalid_problem",
        "arity-mismatch",
        {"repair-drop-type-object", "repair-drop-unused-object", "repair-object-type"},
    ),
    (Q05, "blocks_03"): ("invalid_problem", "no-problem", set()),
    (Q05, "desktop_04"): ("invalid_problem", "syntax", set()),
    (Q05, "kitchen_01"): ("invalid_problem", "no-problem", set()),
}


@pytest.mark.parametrize(("model", "task_id"), sorted(PINNED), ids=lambda v: v.split("-q")[0])
def test_recorded_answers_replayed_through_todays_grounding(
    shared_data: Path, model: str, task_id: str
) -> None:
    root = shared_data / "real-runs"
    if not (root / "llm-cache.sqlite").is_file():
        pytest.skip(f"recorded real runs not found at {root}")
    task = next((root / "inputs" / "suite4").glob(f"*/{task_id}"))
    instruction = json.loads((task / "task.json").read_text())["instruction"]
    backend = Recorded(_recorded(root, model), model)
    config = LLMConfig(model=model, cache_mode="off", max_attempts=1)
    with LLMClient(config, backend=backend) as client:
        result = plan_task(
            TaskInput(
                META, instruction, scene_text=(task / "scene.txt").read_text(), task_id=task_id
            ),
            PlanConfig(max_repairs=1),
            client=client,
        )
    status, cause, repairs = PINNED[(model, task_id)]
    assert result.status is TaskStatus(status)
    # Pass 1 drafts for filtering (no repair call); the one repair goes to pass 2.
    assert backend.asked == [f"{task_id}/pass1", f"{task_id}/pass2", f"{task_id}/repair"]
    found = root_cause(result.diagnostics)
    assert found is not None and found.code == cause
    assert result.reason == str(found)
    pass2 = next(p for p in result.passes if p["pass"] == "pass2")
    codes = {w.rsplit("[", 1)[-1].rstrip("]") for w in pass2["warnings"]}
    assert {c for c in codes if c.startswith("repair-") and c not in _READER} == repairs
    # The repair call was told the root cause first, with what to write.
    details = result.repairs[0].details
    assert f"[{cause}]" in details[0] or cause in ("no-problem", "syntax")


_READER = {"repair-fence", "repair-prose", "repair-goal-and", "repair-missing-domain"}
