"""The metrics of DESIGN.md §5: SR, SPL, OR(K) for K = 0, 1, 2, thinking time and LLM calls.

- SR = (1/N) Σ succ_i
- SPL = (1/N) Σ succ_i · c*_i / c_i
- OR(K) = (1/N) Σ 𝟙[succ_i ∧ c_i ≤ c*_i + K]: only successful plans count. The paper's
  formula leaves out "succ_i ∧"; without it a failed short plan would count as optimal.
- thinking time (LLM wall-clock, s) and LLM calls: means per task.

Each metric comes with its standard error, sqrt(s² / N) with the sample variance s² (0 for N < 2).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

METRICS = ("SR", "SPL", "OR0", "OR1", "OR2", "thinking_time_s", "llm_calls")
ORDER_K = (0, 1, 2)


@dataclass(frozen=True)
class Outcome:
    """What the metrics need from one task."""

    task_id: str
    task_class: str
    success: bool
    cost: int | None
    optimal_cost: int
    thinking_time_s: float = 0.0
    llm_calls: int = 0


def _spl(o: Outcome) -> float:
    if not o.success or o.cost is None:
        return 0.0
    if o.cost == 0:
        return 1.0
    return o.optimal_cost / o.cost


def _within(o: Outcome, k: int) -> float:
    return 1.0 if o.success and o.cost is not None and o.cost <= o.optimal_cost + k else 0.0


def per_task(o: Outcome) -> dict[str, float]:
    """The metric values of one task (their means over tasks are the metrics)."""
    values = {"SR": 1.0 if o.success else 0.0, "SPL": _spl(o)}
    for k in ORDER_K:
        values[f"OR{k}"] = _within(o, k)
    values["thinking_time_s"] = float(o.thinking_time_s)
    values["llm_calls"] = float(o.llm_calls)
    return values


def _mean_se(xs: list[float]) -> tuple[float, float]:
    n = len(xs)
    if n == 0:
        return 0.0, 0.0
    mean = sum(xs) / n
    if n < 2:
        return mean, 0.0
    var = sum((x - mean) ** 2 for x in xs) / (n - 1)
    return mean, math.sqrt(var / n)


def aggregate(outcomes: Iterable[Outcome]) -> dict[str, Any]:
    """`{"N", "SR", "SPL", "OR0", "OR1", "OR2", "thinking_time_s", "llm_calls", "se": {...}}`."""
    rows = [per_task(o) for o in outcomes]
    out: dict[str, Any] = {"N": len(rows)}
    se: dict[str, float] = {}
    for name in METRICS:
        mean, err = _mean_se([r[name] for r in rows])
        out[name] = round(mean, 6)
        se[name] = round(err, 6)
    out["se"] = se
    return out


def by_class(outcomes: Iterable[Outcome], order: Iterable[str] = ()) -> dict[str, dict[str, Any]]:
    """The aggregate per task class; classes in `order` first, then the rest by name."""
    groups: dict[str, list[Outcome]] = {}
    for o in outcomes:
        groups.setdefault(o.task_class, []).append(o)
    first = [c for c in order if c in groups]
    names = first + sorted(c for c in groups if c not in first)
    return {c: aggregate(groups[c]) for c in names}


def markdown_table(
    per_class: dict[str, dict[str, Any]], overall: dict[str, Any], title: str
) -> str:
    """A Markdown table: one row per class and one overall, metrics as mean ± standard error."""
    head = ["class", "N", "SR", "SPL", "OR2", "OR1", "OR0", "thinking time (s)", "LLM calls"]
    keys = ["SR", "SPL", "OR2", "OR1", "OR0", "thinking_time_s", "llm_calls"]
    lines = [f"### {title}", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, agg in [*per_class.items(), ("overall", overall)]:
        cells = [name, str(agg["N"])]
        for key in keys:
            cells.append(f"{agg[key]:.2f} ± {agg['se'][key]:.2f}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
