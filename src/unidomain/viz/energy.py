"""Energy-curve figure: E_t over the demonstration with the keyframes marked and shown."""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from unidomain.files import atomic_write_bytes

MAX_THUMBNAILS = 12


def _pick(items: Sequence[Path], limit: int) -> list[Path]:
    if len(items) <= limit:
        return list(items)
    picks = np.linspace(0, len(items) - 1, limit).round().astype(int)
    return [items[i] for i in sorted(set(picks.tolist()))]


def plot_energy(
    energies: Sequence[int],
    keyframes: Sequence[int],
    window: int,
    path: Path,
    title: str = "",
    thumbnails: Sequence[Path] = (),
) -> None:
    """Write a PNG of the energy curve with keyframes marked; thumbnails of keyframes below."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    e = np.asarray(energies, dtype=np.float64)
    scale = 10 ** int(np.floor(np.log10(e.max()))) if e.size and e.max() > 0 else 1
    shown = _pick(list(thumbnails), MAX_THUMBNAILS)
    rows = 2 if shown else 1
    fig = plt.figure(figsize=(10, 4.6 if shown else 3.2), dpi=100)
    grid = fig.add_gridspec(rows, max(1, len(shown)), height_ratios=[3, 1.4] if shown else [1])
    ax = fig.add_subplot(grid[0, :])
    t = np.arange(e.size)
    ax.plot(t, e / scale, color="#3b6ea8", linewidth=1.2, label="energy")
    k = np.asarray(keyframes, dtype=int)
    if k.size:
        ax.scatter(k, e[k] / scale, color="#d1495b", zorder=3, s=28, label="keyframes")
        for x in k:
            ax.axvline(x, color="#d1495b", alpha=0.18, linewidth=0.8)
    ax.set_xlabel("frame")
    ax.set_ylabel(f"energy (×{scale:.0e})" if scale != 1 else "energy")
    ax.set_xlim(-0.5, max(e.size - 0.5, 0.5))
    summary = f"{e.size} frames, window K={window}, {k.size} keyframes"
    ax.set_title(f"{title}: {summary}" if title else summary, fontsize=10)
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.25)
    for column, thumb in enumerate(shown):
        sub = fig.add_subplot(grid[1, column])
        with Image.open(thumb) as img:
            img.thumbnail((240, 240))
            sub.imshow(np.asarray(img.convert("RGB")))
        sub.set_title(thumb.stem.lstrip("0") or "0", fontsize=7)
        sub.axis("off")
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    atomic_write_bytes(path, buffer.getvalue())
