"""Planner results: a status enum, limits, and the result dataclass with its JSON shape."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any

from unidomain.errors import InputError
from unidomain.pddl.diagnostics import Diagnostic
from unidomain.pddl.model import Plan


class PlanStatus(str, enum.Enum):
    """What came of a planner call. Only the two `solved_*` statuses carry a plan."""

    SOLVED_OPTIMALLY = "solved_optimally"
    SOLVED_SATISFICING = "solved_satisficing"
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    MEMOUT = "memout"
    INPUT_ERROR = "input_error"
    ERROR = "error"

    @property
    def solved(self) -> bool:
        """Whether a (validated) plan was found."""
        return self in (PlanStatus.SOLVED_OPTIMALLY, PlanStatus.SOLVED_SATISFICING)

    @property
    def exit_code(self) -> int:
        """CLI exit code: 0 plan found, 2 input error, 1 otherwise."""
        if self.solved:
            return 0
        return 2 if self is PlanStatus.INPUT_ERROR else 1


MIN_TIME_S = 1.0
"""Smallest time limit: the planner's CPU-time limits are whole seconds per component."""
MIN_MEMORY_MB = 1
"""Smallest memory limit; too little memory for the planner is reported as `memout`."""


@dataclass(frozen=True)
class Limits:
    """Resource limits of one planner call (translator and search together).

    `time_s` is CPU time, as Fast Downward counts it; a limit below `MIN_TIME_S` (or not a
    finite number) is an `InputError`, raised when the limits are made.
    """

    time_s: float = 300.0
    memory_mb: int = 4096

    def __post_init__(self) -> None:
        if not isinstance(self.time_s, (int, float)) or not math.isfinite(self.time_s):
            raise InputError(f"time limit {self.time_s!r}: expected a number of seconds")
        if self.time_s < MIN_TIME_S:
            raise InputError(
                f"time limit {self.time_s:g} s is below the minimum of {MIN_TIME_S:g} s "
                "(the planner limits CPU time in whole seconds)"
            )
        whole = isinstance(self.memory_mb, int) or (
            isinstance(self.memory_mb, float) and self.memory_mb.is_integer()
        )
        if isinstance(self.memory_mb, bool) or not whole:
            raise InputError(f"memory limit {self.memory_mb!r}: expected a whole number of MB")
        if self.memory_mb < MIN_MEMORY_MB:
            raise InputError(
                f"memory limit {self.memory_mb} MB is below the minimum of {MIN_MEMORY_MB} MB"
            )


DEFAULT_LIMITS = Limits()
"""The limits used when none are given (the CLI's defaults come from here)."""


@dataclass
class PlanResult:
    """The outcome of one planner call, with the evidence behind it."""

    status: PlanStatus
    plan: Plan | None = None
    cost: int | None = None
    planner: dict[str, str] = field(default_factory=dict)
    time_s: float = 0.0
    diagnostics: list[Diagnostic] = field(default_factory=list)
    reason: str = ""
    exit_code: int | None = None
    translator_log: str = field(default="", repr=False)
    search_log: str = field(default="", repr=False)

    def to_dict(self) -> dict[str, Any]:
        """The `unidomain solve --json` shape of DESIGN.md §4 (plus `reason` and `exit_code`)."""
        return {
            "status": self.status.value,
            "plan": self.plan.lines() if self.plan is not None else [],
            "cost": self.cost,
            "planner": dict(self.planner),
            "time_s": round(self.time_s, 4),
            "diagnostics": [d.to_dict() for d in self.diagnostics],
            "reason": self.reason,
            "exit_code": self.exit_code,
        }
