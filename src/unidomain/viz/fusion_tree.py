"""The fusion tree drawn as a PNG (deterministic bytes for the same tree)."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

from unidomain.files import atomic_write_bytes


def tree_png(tree: dict[str, Any], path: str | Path) -> None:
    """Draw `tree.json` content as a PNG (deterministic bytes for the same tree)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    levels: list[list[str]] = tree["levels"]
    leaves = {leaf["id"]: leaf["atomic"] for leaf in tree["leaves"]}
    records = {n["id"]: n for n in tree["nodes"]}
    width = max(1, len(levels[0]))
    xs: dict[str, float] = {}
    ys: dict[str, float] = {}
    for i, nid in enumerate(levels[0]):
        xs[nid], ys[nid] = float(i), 0.0
    for depth, level in enumerate(levels[1:], start=1):
        for nid in level:
            rec = records.get(nid)
            if rec is None:  # carried up unchanged
                continue
            xs[nid] = (xs[rec["left"]] + xs[rec["right"]]) / 2
            ys[nid] = float(depth)
    fig_w = min(40.0, max(6.0, width * 0.45))
    fig, ax = plt.subplots(figsize=(fig_w, 2.0 + 0.9 * len(levels)), dpi=80)
    for nid, rec in sorted(records.items()):
        for child in (rec["left"], rec["right"]):
            ax.plot([xs[nid], xs[child]], [ys[nid], ys[child]], color="#888888", lw=0.8, zorder=1)
    for nid in sorted(xs):
        if nid in leaves:
            ax.scatter([xs[nid]], [ys[nid]], s=18, color="#4a7bd0", zorder=2)
            ax.text(
                xs[nid], ys[nid] - 0.08, leaves[nid], rotation=90, ha="center", va="top", fontsize=6
            )
        else:
            rec = records[nid]
            color = "#2e9e4f" if rec["mode"] == "full" else "#d0443a"
            ax.scatter([xs[nid]], [ys[nid]], s=30, color=color, zorder=2)
            rep = rec["report"]
            ax.text(
                xs[nid],
                ys[nid] + 0.1,
                f"p{rep['merged_predicates']} o{rep['merged_operators']}",
                ha="center",
                va="bottom",
                fontsize=6,
            )
    ax.set_title("fusion tree (label: merged predicates / operators; red: fell back)", fontsize=9)
    ax.set_ylim(-3.2, len(levels) - 0.4)
    ax.set_xlim(-1, width)
    ax.axis("off")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())
