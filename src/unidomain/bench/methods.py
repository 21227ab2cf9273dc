"""Methods that produce plans for benchmark tasks: the Protocol and its `{name: factory}` registry.

A method reads a task (instruction, scene image and words, gold problem for oracle grounding)
and returns a plan text in any form the evaluator reads, with the domain of PDDL steps and its
thinking time and LLM calls. Adding a method means one class and one line in `METHODS`.
"""

from __future__ import annotations

import dataclasses
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from unidomain.bench.baselines import CodeAsPolicies, ReAct, VlmCot, VlmPddl
from unidomain.bench.baselines.bon_ivml import BonIvml
from unidomain.bench.baselines.isr_llm import IsrLlm
from unidomain.bench.protocol import (
    DEFAULT_META_DIR,
    GROUNDINGS,
    Method,
    MethodPlan,
    MethodSettings,
)
from unidomain.bench.suite import GOLD_NOTE, Task
from unidomain.domains import read_domain_folder, write_domain_folder
from unidomain.errors import InputError
from unidomain.files import read_text_limited
from unidomain.pddl.model import Problem
from unidomain.pddl.reader import parse_problem

__all__ = [
    "DEFAULT_META_DIR",
    "GROUNDINGS",
    "METHODS",
    "Method",
    "MethodPlan",
    "MethodSettings",
    "NoFusion",
    "UnidomainMethod",
    "get_method",
    "needs_client",
]


class UnidomainMethod:
    """Ours: online planning on the meta-domain (`unidomain.online.plan_task`).

    Oracle grounding plans from the task's gold problem (no model call); LLM grounding asks the
    configured model for the problem from the instruction and the scene.
    """

    name = "unidomain"
    uses_llm = False  # only with --grounding llm

    def __init__(self, settings: MethodSettings) -> None:
        self.settings = settings
        if settings.grounding == "llm" and settings.client is None:
            raise InputError("LLM grounding needs a configured model (see `unidomain llm ask`)")
        self.folder = read_domain_folder(settings.meta_dir)

    ablation: dict[str, Any] = {}  # noqa: RUF012 (class constant) PlanConfig fields switched off

    def plan_config(self) -> Any:
        """The online planning settings of this variant."""
        from unidomain.online.pipeline import PlanConfig

        return dataclasses.replace(PlanConfig(), **self.ablation)

    def plan(self, task: Task) -> MethodPlan:
        """Plan the task on the meta-domain; the plan's PDDL steps refer to it."""
        from unidomain.online.pipeline import TaskInput, plan_task

        gold = None
        if self.settings.grounding == "oracle":
            gold = task.gold
            if gold is None:
                note = task.path / "gold" / GOLD_NOTE
                why = read_text_limited(note).strip() if note.is_file() else ""
                return MethodPlan(None, reason=f"no gold problem ({why or 'not in the suite'})")
        scene = task.scene_text or None
        inputs = TaskInput(
            self.settings.meta_dir, task.instruction, task.image, scene, gold, task.id
        )
        if gold is not None:
            result = plan_task(inputs, self.plan_config())
            problem = None
        else:
            if self.settings.runs_dir is not None:  # kept: answers, problems, trace
                run_dir = Path(self.settings.runs_dir) / task.id
                result = plan_task(
                    inputs, self.plan_config(), client=self.settings.client, out_dir=run_dir
                )
                problem = _read_problem(run_dir / "problem.pddl")
            else:
                with tempfile.TemporaryDirectory(prefix="unidomain-eval-") as tmp:
                    result = plan_task(
                        inputs, self.plan_config(), client=self.settings.client, out_dir=Path(tmp)
                    )
                    problem = _read_problem(Path(tmp) / "problem.pddl")
        time_s, calls = result.thinking_time_s, result.llm_calls
        if not result.status.solved:
            reason = f"{result.status.value}: {result.reason}".rstrip(": ")
            return MethodPlan(None, None, reason, time_s, calls, problem=problem)
        text = "\n".join(result.plan) + "\n"
        return MethodPlan(text, self.folder, "", time_s, calls, problem=problem)


def _read_problem(path: Path) -> Problem | None:
    """The grounded problem a run wrote, if it wrote a readable one."""
    if not path.is_file():
        return None
    res = parse_problem(read_text_limited(path), str(path), lenient=True)
    return res.model if isinstance(res.model, Problem) else None


class NoGrouping(UnidomainMethod):
    """Ablation: predicates not grouped in the grounding prompts."""

    name = "unidomain-no-grouping"
    ablation = {"grouping": False}  # noqa: RUF012


class NoFiltering(UnidomainMethod):
    """Ablation: the planner gets every operator of the meta-domain."""

    name = "unidomain-no-filtering"
    ablation = {"filtering": False}  # noqa: RUF012


class SinglePass(UnidomainMethod):
    """Ablation: no second grounding pass against the compact domain."""

    name = "unidomain-single-pass"
    ablation = {"two_pass": False}  # noqa: RUF012


DEFAULT_ATOMIC_DIR = Path("data/atomic")  # the atomic domains the w/o-fusion union is made of


class NoFusion(UnidomainMethod):
    """Ablation (the paper's w/o fusion): plan on the naive union of the atomic domains.

    The union (`ablations.naive_union` of every atomic domain under `options["atomic_dirs"]`,
    default data/atomic) is written once per run to a temporary domain folder. Its vocabulary
    is not the meta-domain's, so the gold problems do not fit it: LLM grounding only, and no
    grounding accuracy (the gold problems cannot be compared with a union-vocabulary problem).
    """

    name = "unidomain-no-fusion"

    def __init__(self, settings: MethodSettings) -> None:
        if settings.grounding == "oracle":
            raise InputError(
                f"{self.name}: oracle grounding is not possible (the gold problems are written "
                "in the meta-domain's vocabulary, not the union's); use --grounding llm"
            )
        from unidomain.bench.ablations import naive_union
        from unidomain.fusion.atomic import load_all

        dirs = [Path(d) for d in settings.options.get("atomic_dirs", [DEFAULT_ATOMIC_DIR])]
        atomics = load_all(list(dirs))
        if not atomics:
            shown = ", ".join(str(d) for d in dirs)
            raise InputError(f"{self.name}: no atomic domain folder under {shown}")
        union = naive_union(atomics)
        self._tmp = tempfile.TemporaryDirectory(prefix="unidomain-union-")
        root = write_domain_folder(Path(self._tmp.name) / "union", union.domain, union.meta)
        super().__init__(dataclasses.replace(settings, meta_dir=root))

    def plan(self, task: Task) -> MethodPlan:
        """Plan on the union; the grounded problem is not reported (a different vocabulary)."""
        answer = super().plan(task)
        answer.problem = None
        return answer


METHODS: dict[str, Callable[[MethodSettings], Method]] = {
    "unidomain": UnidomainMethod,
    "unidomain-no-grouping": NoGrouping,
    "unidomain-no-filtering": NoFiltering,
    "unidomain-single-pass": SinglePass,
    "unidomain-no-fusion": NoFusion,
    "vlm-cot": VlmCot,
    "code-as-policies": CodeAsPolicies,
    "react": ReAct,
    "vlm-pddl": VlmPddl,
    "isr-llm": IsrLlm,
    "bon-ivml": BonIvml,
}
"""Methods by name: the `eval --method` choices and help come from here."""


def get_method(name: str, settings: MethodSettings) -> Method:
    """Make the method `name`; InputError naming the known ones."""
    if name not in METHODS:
        raise InputError(f"unknown method '{name}' (known: {', '.join(METHODS)})")
    return METHODS[name](settings)


def needs_client(name: str, grounding: str) -> bool:
    """Whether the method `name` needs an LLM client with this grounding."""
    return bool(getattr(METHODS.get(name), "uses_llm", False)) or grounding == "llm"
