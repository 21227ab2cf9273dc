"""Compare result folders: SR, SPL and OR at K = 2, 1, 0 per method, a small table per class.

Each folder holds the results.json of an `unidomain eval` run. The table is shaped like the
paper's main figure; `--png` draws the same numbers as grouped bar charts (one per metric).
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from unidomain.bench.generators import CLASSES
from unidomain.bench.runner import RESULTS_JSON
from unidomain.errors import InputError
from unidomain.files import atomic_write_bytes, read_json

REPORT_METRICS = ("SR", "SPL", "OR2", "OR1", "OR0")


@dataclass
class Comparison:
    """Per method (a results folder): its label and metrics per class and overall."""

    rows: list[tuple[str, dict[str, dict[str, Any]]]]

    @property
    def classes(self) -> list[str]:
        """Every class seen, in suite order, then overall."""
        names: list[str] = []
        for _, per_class in self.rows:
            names += [c for c in per_class if c not in names and c != "overall"]
        known = {c: i for i, c in enumerate(CLASSES)}
        names.sort(key=lambda c: (known.get(c, len(known)), c))
        return [*names, "overall"]

    def to_json(self) -> dict[str, Any]:
        """`{"methods": [{"method", "per_class": {...}}]}`."""
        return {"methods": [{"method": m, "per_class": pc} for m, pc in self.rows]}

    def markdown(self) -> str:
        """A table per class (a row per method: SR / SPL / OR2 / OR1 / OR0), then LLM usage."""
        head = "| method | " + " | ".join(REPORT_METRICS) + " |"
        rule = "|---|" + "---:|" * len(REPORT_METRICS)
        lines: list[str] = []
        for c in self.classes:
            lines += [f"**{c}**", "", head, rule]
            for method, per_class in self.rows:
                agg = per_class.get(c)
                cells = [f"{agg[m]:.2f}" if agg else "-" for m in REPORT_METRICS]
                lines.append(f"| {method} | " + " | ".join(cells) + " |")
            lines.append("")
        lines += [
            "**LLM usage (overall)**",
            "",
            "| method | thinking time (s) per task | LLM calls per task |",
            "|---|---:|---:|",
        ]
        for method, per_class in self.rows:
            overall = per_class["overall"]
            lines.append(
                f"| {method} | {overall['thinking_time_s']:.2f} | {overall['llm_calls']:.2f} |"
            )
        return "\n".join(lines) + "\n"


def _read(folder: Path) -> tuple[str, dict[str, dict[str, Any]]]:
    path = folder / RESULTS_JSON if folder.is_dir() else folder
    if not path.exists():
        raise InputError(f"{path}: no results (run `unidomain eval ... -o DIR` first)")
    data = read_json(path)
    if not isinstance(data, dict) or "per_class" not in data or "aggregate" not in data:
        raise InputError(f"{path}: not an eval results.json (no per_class/aggregate)")
    return str(data.get("method") or folder.name), {
        **data["per_class"],
        "overall": data["aggregate"],
    }


def compare_results(folders: list[Path], png: Path | None = None) -> Comparison:
    """Read every results folder; with `png`, also draw the bar charts there."""
    if not folders:
        raise InputError("give at least one results folder")
    comparison = Comparison([_read(f) for f in folders])
    if png is not None:
        atomic_write_bytes(png, bar_charts(comparison))
    return comparison


def bar_charts(comparison: Comparison) -> bytes:
    """PNG bytes: one panel per metric, bars per class grouped by method."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    classes = comparison.classes
    fig, axes = plt.subplots(1, len(REPORT_METRICS), figsize=(4 * len(REPORT_METRICS), 3.6))
    width = 0.8 / max(1, len(comparison.rows))
    for ax, metric in zip(axes, REPORT_METRICS):
        for i, (method, per_class) in enumerate(comparison.rows):
            values = [float(per_class.get(c, {}).get(metric, 0.0)) for c in classes]
            ax.bar([x + i * width for x in range(len(classes))], values, width, label=method)
        ax.set_title(metric)
        ax.set_ylim(0, 1)
        ax.set_xticks([x + 0.4 - width / 2 for x in range(len(classes))])
        ax.set_xticklabels(classes, rotation=30, ha="right", fontsize=8)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=100, metadata={"Software": None})
    plt.close(fig)
    return out.getvalue()
