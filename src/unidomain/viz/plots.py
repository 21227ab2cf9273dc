"""Figures for papers as PNG (matplotlib, Agg): operator verbs, counts per fusion level."""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

from unidomain.files import atomic_write_bytes


def _save(fig: Any, path: Path) -> None:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())


def verb_png(graph: dict[str, Any], path: Path, title: str) -> None:
    """Bar chart of operators per verb, most frequent first."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    counts, basis = graph["verb_counts"], graph["verb_basis"]
    items = sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))
    fig, ax = plt.subplots(figsize=(max(5.0, 0.42 * len(items) + 1.5), 3.6), dpi=110)
    ax.bar([k for k, _ in items], [v for _, v in items], color="#f0a030")
    for x, (_, v) in enumerate(items):
        ax.text(x, v, str(v), ha="center", va="bottom", fontsize=7)
    ax.set_ylabel("operators")
    ax.set_title(f"{title}: {sum(counts.values())} operators by verb ({basis})", fontsize=9)
    ax.tick_params(axis="x", rotation=60, labelsize=8)
    ax.grid(axis="y", alpha=0.25)
    _save(fig, path)


def level_counts(source: Path, tree: dict[str, Any]) -> list[dict[str, Any]]:
    """Per fusion level: predicates, operators and causal edges summed over that level's domains.

    A domain carried up unchanged counts at each level it stands in. Level 0 (the atomic
    domains) comes from the tree's summary; its causal edges are unknown unless the leaves'
    folders are found.
    """
    from unidomain.pddl.graph import build_graph, graph_stats
    from unidomain.pddl.reader import read_domain

    dirs: dict[str, Path] = {}
    if (source / "nodes").is_dir():
        for node_dir in (source / "nodes").iterdir():
            dirs[node_dir.name.rsplit("-", 1)[-1]] = node_dir
    per_node: dict[str, dict[str, int]] = {}
    for rec in tree["nodes"]:
        counts = {"predicates": rec.get("predicates") or 0, "operators": rec.get("operators") or 0}
        d = dirs.get(rec["id"])
        if d is not None and (d / "domain.pddl").is_file():
            counts["causal_edges"] = graph_stats(build_graph(read_domain(d / "domain.pddl")))[
                "causal_edges"
            ]
        per_node[rec["id"]] = counts
    summary = tree.get("summary", {})
    rows = [
        {
            "level": 0,
            "domains": len(tree["levels"][0]),
            "predicates": summary.get("input_predicates"),
            "operators": summary.get("input_operators"),
            "causal_edges": None,
        }
    ]
    standing: dict[str, dict[str, int]] = {}
    for depth, level in enumerate(tree["levels"][1:], start=1):
        for nid in level:
            if nid in per_node:
                standing[nid] = per_node[nid]
        present = [standing[n] for n in level if n in standing]
        carried = len(level) - len(present)
        row: dict[str, Any] = {"level": depth, "domains": len(level), "carried": carried}
        for key in ("predicates", "operators", "causal_edges"):
            vals = [p.get(key) for p in present]
            row[key] = (
                sum(v for v in vals if v is not None)
                if carried == 0 and all(v is not None for v in vals)
                else None
            )
        rows.append(row)
    return rows


def levels_png(rows: list[dict[str, Any]], path: Path, title: str) -> None:
    """Line chart of predicate, operator and causal-edge counts per fusion level."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6), dpi=110)
    for key, color in (
        ("predicates", "#6fa8dc"),
        ("operators", "#f0a030"),
        ("causal_edges", "#555"),
    ):
        pts = [(r["level"], r[key]) for r in rows if r.get(key) is not None]
        if pts:
            ax.plot(*zip(*pts), marker="o", color=color, label=key.replace("_", " "))
            for x, y in pts:
                ax.annotate(str(y), (x, y), fontsize=6, xytext=(2, 3), textcoords="offset points")
    ax.set_xlabel("fusion level (0: atomic domains, summed)")
    ax.set_ylabel("count, summed over the level's domains")
    ax.set_yscale("log")
    ax.set_title(f"{title}: counts per fusion level", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.25)
    _save(fig, path)


def write_plots(source: Path, data: dict[str, Any], out: Path) -> list[Path]:
    """verbs.png when there is a graph; levels.png (+ levels.json) when there is a fusion tree."""
    out.mkdir(parents=True, exist_ok=True)
    written = []
    title = data.get("title", "")
    if "graph" in data and data["graph"]["stats"]["operators"]:
        verb_png(data["graph"], out / "verbs.png", title)
        written.append(out / "verbs.png")
    if data["kind"] == "fusion":
        rows = level_counts(source, json.loads((source / "tree.json").read_text(encoding="utf-8")))
        levels_png(rows, out / "levels.png", title)
        from unidomain.files import atomic_write_text

        atomic_write_text(out / "levels.json", json.dumps(rows, indent=1) + "\n")
        written += [out / "levels.png", out / "levels.json"]
    return written
