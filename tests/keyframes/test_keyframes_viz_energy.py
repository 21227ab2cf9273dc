"""The energy-curve figure (`unidomain.viz.energy`): one PNG written atomically, even thumbnails."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from kf_testutil import moving_frames
from PIL import Image

from unidomain.viz.energy import MAX_THUMBNAILS, _pick, plot_energy


def test_plot_energy_writes_one_png_and_nothing_else(tmp_path: Path) -> None:
    thumbs = []
    for i, rgb in enumerate(moving_frames(3, seed=1)):
        thumbs.append(tmp_path / f"{i:06d}.png")
        Image.fromarray(rgb).save(thumbs[-1])
    out = tmp_path / "plot" / "energy.png"
    out.parent.mkdir()
    plot_energy([5, 9, 1, 7, 3], [0, 1, 2, 4], 1, out, title="demo", thumbnails=thumbs)
    with Image.open(out) as img:
        assert img.format == "PNG" and img.width == 1000 and img.height == 460
    assert sorted(p.name for p in out.parent.iterdir()) == ["energy.png"]
    plain = tmp_path / "plain.png"
    plot_energy([], [], 0, plain)  # an empty curve still gives a figure
    with Image.open(plain) as img:
        assert img.height == 320


def test_thumbnails_are_spread_over_the_keyframes() -> None:
    items = [Path(f"{i}.png") for i in range(40)]
    picked = _pick(items, MAX_THUMBNAILS)
    assert len(picked) == MAX_THUMBNAILS and picked[0] == items[0] and picked[-1] == items[-1]
    gaps = np.diff([int(p.stem) for p in picked])
    assert gaps.min() >= 3
    assert _pick(items[:5], MAX_THUMBNAILS) == items[:5]
