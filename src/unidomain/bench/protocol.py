"""What every benchmark method is: the Method Protocol, its settings and its answer."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from unidomain.bench.suite import Task
from unidomain.domains import DomainFolder
from unidomain.errors import InputError
from unidomain.pddl.model import Problem

GROUNDINGS = ("oracle", "llm")
DEFAULT_META_DIR = Path("data/meta")


@dataclass
class MethodPlan:
    """A method's answer for one task; `text` None when it has no plan (then `reason`)."""

    text: str | None
    domain: DomainFolder | None = None
    reason: str = ""
    thinking_time_s: float = 0.0
    llm_calls: int = 0
    failure: str = "no_plan"  # the failure class when text is None (e.g. parse_error)
    problem: Problem | None = None  # the problem the method grounded (LLM grounding)


@dataclass
class MethodSettings:
    """What a method factory gets: grounding mode, the meta-domain folder, an LLM client."""

    grounding: str = "oracle"
    meta_dir: Path = DEFAULT_META_DIR
    client: Any = None
    options: dict[str, Any] = field(default_factory=dict)
    # Where a method keeps each task's run (answers, problems, trace): runs_dir/<task id>/
    runs_dir: Path | None = None

    def __post_init__(self) -> None:
        if self.grounding not in GROUNDINGS:
            raise InputError(f"unknown grounding '{self.grounding}' (use {', '.join(GROUNDINGS)})")


class Method(Protocol):
    """Plans one task."""

    name: str

    def plan(self, task: Task) -> MethodPlan:
        """The method's plan for the task."""
        ...
