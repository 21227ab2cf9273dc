"""Planners: the Planner protocol, the Fast Downward backend, results and configurations."""

from unidomain.planner.configs import CONFIGS, PlannerConfig, get_config
from unidomain.planner.fast_downward import FastDownward
from unidomain.planner.result import Limits, PlanResult, PlanStatus
from unidomain.planner.solve import Planner, solve, solve_files

__all__ = [
    "CONFIGS",
    "FastDownward",
    "Limits",
    "PlanResult",
    "PlanStatus",
    "Planner",
    "PlannerConfig",
    "get_config",
    "solve",
    "solve_files",
]
