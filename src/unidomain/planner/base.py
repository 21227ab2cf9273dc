"""The neutral planner protocol, what a backend returns, and the `{name: factory}` registry."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

from unidomain.planner.configs import PlannerConfig
from unidomain.planner.result import Limits, PlanStatus
from unidomain.registry import Registry


@dataclass
class PlannerRun:
    """What one backend call produced, already mapped to a neutral status by the backend.

    `status` is the backend's verdict before our validation: a `solved_*` status must come
    with at least one plan text in `plans` (best last); `solve` re-validates it.
    """

    status: PlanStatus
    reason: str = ""
    plans: list[str] = field(default_factory=list)
    exit_code: int | None = None
    time_s: float = 0.0
    translator_log: str = ""
    search_log: str = ""


class Planner(Protocol):
    """What a planner backend provides: a name, a version, and one call on PDDL text."""

    name: str

    @property
    def version(self) -> str:
        """Backend version."""
        ...

    def run(
        self, domain_text: str, problem_text: str, config: PlannerConfig, limits: Limits
    ) -> PlannerRun:
        """Run on PDDL text within `limits`, clean up every child process and file, and
        return the outcome with the backend's own exit codes mapped to a `PlanStatus`."""
        ...


def _fast_downward() -> Planner:
    from unidomain.planner.fast_downward import FastDownward

    return FastDownward()


PLANNERS: Registry[Callable[[], Planner]] = Registry(
    "planner backend", {"fast-downward": _fast_downward}
)
"""Planner backends by name; adding one is one class and one line here."""
DEFAULT_PLANNER = "fast-downward"


def get_planner(name: str = DEFAULT_PLANNER) -> Planner:
    """A new backend by registry name, with the valid names in the error."""
    return PLANNERS.lookup(name)()
