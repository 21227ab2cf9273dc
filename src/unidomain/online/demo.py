"""`unidomain demo`: the paper's overview task on the shipped meta-domain, with a report."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from unidomain.console import ProgressCallback
from unidomain.domains import read_domain_folder
from unidomain.errors import InputError
from unidomain.files import read_text_limited
from unidomain.online.pipeline import PlanConfig, PlanTaskResult, TaskInput, plan_task
from unidomain.online.report import write_report
from unidomain.pddl.model import Plan
from unidomain.pddl.reader import read_problem
from unidomain.pddl.simulate import parse_plan, validate_plan

if TYPE_CHECKING:
    from unidomain.llm.client import LLMClient
    from unidomain.llm.config import LLMConfig

_REPO_DATA = Path(__file__).resolve().parents[3] / "data"
DEMO_TASK = _REPO_DATA / "demo"
DEMO_META = _REPO_DATA / "meta"
DEMO_ID = "demo_corn_towel"


def llm_configured(config: LLMConfig) -> bool:
    """Whether the user configured a model: a replay or script, an API key, or an endpoint."""
    from unidomain.llm.config import DEFAULT_BASE_URL, BackendKind

    if config.backend is BackendKind.OFF:
        return False
    if config.backend is not BackendKind.OPENAI:
        return True
    stage = config.for_stage("grounding")
    return bool(os.environ.get(stage.api_key_env)) or stage.base_url != DEFAULT_BASE_URL


@dataclass
class DemoResult:
    """The demo's outcome: the planning result, the plan check and the report."""

    result: PlanTaskResult
    mode: str  # "oracle" or "llm"
    valid: bool
    validation: str
    report: Path
    notes: list[str] = field(default_factory=list)


def _task_files(task_dir: Path) -> tuple[str, Path | None, str | None, Path]:
    instruction_path = task_dir / "instruction.txt"
    problem = task_dir / "problem.pddl"
    if not instruction_path.is_file() or not problem.is_file():
        raise InputError(f"{task_dir}: not a demo task folder (instruction.txt and problem.pddl)")
    image = task_dir / "scene.png"
    scene = task_dir / "scene.txt"
    return (
        read_text_limited(instruction_path).strip(),
        image if image.is_file() else None,
        read_text_limited(scene) if scene.is_file() else None,
        problem,
    )


def run_demo(
    out_dir: Path,
    *,
    client: LLMClient | None = None,
    task_dir: Path = DEMO_TASK,
    meta_dir: Path = DEMO_META,
    config: PlanConfig | None = None,
    progress: ProgressCallback | None = None,
    text_only: bool = False,
) -> DemoResult:
    """Plan the demo task (LLM grounding with a client, else oracle), validate, write a report.

    `text_only` sends the scene in words without the image (for a model that reads no image).
    """
    instruction, image, scene_text, gold = _task_files(task_dir)
    if text_only or (client is not None and not client.config.vision):
        image = None
    notes = []
    if client is None:
        notes.append(
            "No LLM is configured: oracle grounding (the shipped gold problem, no model call)."
        )
    task = TaskInput(
        meta_dir,
        instruction,
        image=image,
        scene_text=scene_text,
        problem=gold if client is None else None,
        task_id=DEMO_ID,
    )
    result = plan_task(task, config, client=client, out_dir=out_dir, progress=progress)
    if result.reason:
        notes.append(result.reason)
    valid, validation = _validate(result, meta_dir, out_dir)
    report = write_report(out_dir / "report.html", result, instruction, image, validation, notes)
    return DemoResult(
        result, "oracle" if client is None else "llm", valid, validation, report, notes
    )


def _validate(result: PlanTaskResult, meta_dir: Path, out_dir: Path) -> tuple[bool, str]:
    """Re-validate the written plan with our simulator on the full meta-domain."""
    if not result.status.solved or not (out_dir / "plan.txt").is_file():
        return False, "no plan to validate"
    domain = read_domain_folder(meta_dir).domain
    problem = read_problem(out_dir / "problem.pddl")
    plan: Plan = parse_plan(read_text_limited(out_dir / "plan.txt"), "plan.txt")
    check = validate_plan(domain, problem, plan)
    if check.valid:
        return True, f"the plan validates on the meta-domain (cost {check.cost})"
    return False, f"the plan does not validate: {check.message}"
