"""Planners: the Planner protocol and its registry, the Fast Downward backend, results, limits."""

from unidomain.planner.base import DEFAULT_PLANNER, PLANNERS, Planner, PlannerRun, get_planner
from unidomain.planner.configs import (
    DEFAULT_OPTIMAL,
    DEFAULT_SATISFICING,
    SEARCHES,
    PlannerConfig,
    get_config,
)
from unidomain.planner.fast_downward import FastDownward
from unidomain.planner.result import (
    DEFAULT_LIMITS,
    MIN_TIME_S,
    Limits,
    PlanResult,
    PlanStatus,
)
from unidomain.planner.solve import solve, solve_files, solve_many

__all__ = [
    "DEFAULT_LIMITS",
    "DEFAULT_OPTIMAL",
    "DEFAULT_PLANNER",
    "DEFAULT_SATISFICING",
    "MIN_TIME_S",
    "PLANNERS",
    "SEARCHES",
    "FastDownward",
    "Limits",
    "PlanResult",
    "PlanStatus",
    "Planner",
    "PlannerConfig",
    "PlannerRun",
    "get_config",
    "get_planner",
    "solve",
    "solve_files",
    "solve_many",
]
