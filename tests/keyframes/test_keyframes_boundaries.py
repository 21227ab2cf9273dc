"""Boundary evaluation: the matching metric, uniform sampling, rendered scenes, annotations."""

from __future__ import annotations

import json

import numpy as np
import pytest
from kf_testutil import DATA, FIXTURES

from shared_data import missing
from unidomain.keyframes.boundaries import MatchCounts, interior, match, uniform_frames
from unidomain.keyframes.synthetic import PHASES, SceneConfig, poses, random_scene, render_frames


def test_match_is_one_to_one_within_tolerance() -> None:
    counts = match([10, 11, 12, 50], [11, 30], tolerance=2)
    assert counts == MatchCounts(matched=1, selected=4, boundaries=2)
    assert counts.precision == 0.25 and counts.recall == 0.5
    assert match([10, 29], [11, 30], 1).matched == 2
    assert match([10, 29], [11, 30], 0).matched == 0
    # Closest pairs first: 20 goes to 21, leaving 17 for 18.
    assert match([17, 20], [18, 21], 1).matched == 2
    assert match([], [5], 3).precision == 0.0 and match([5], [], 3).recall == 0.0
    total = match([1], [1], 0) + match([4], [9], 0)
    assert (total.matched, total.selected, total.boundaries) == (1, 2, 2)


def test_uniform_and_interior() -> None:
    assert uniform_frames(51, 5) == [0, 12, 25, 38, 50]
    assert uniform_frames(10, 1) == [0] and uniform_frames(10, 0) == []
    assert interior([0, 3, 9], 10) == [3]


def test_rendered_phase_boundaries_are_exact() -> None:
    cfg = SceneConfig(durations=(5, 4, 6, 5, 6, 4, 5))
    states = list(poses(cfg))
    assert len(states) == cfg.length == 35
    start = cfg.boundaries
    assert list(start) == list(PHASES) and start["grasp"] == 5 and start["retreat"] == 30

    def phase_of(t: int) -> str:
        return [p for p in PHASES if start[p] <= t][-1]

    for t in range(1, len(states)):
        before, now = states[t - 1], states[t]
        phase = phase_of(t)
        moved = (now.x, now.y) != (before.x, before.y)
        gripping = now.gap != before.gap
        assert gripping == (phase in ("grasp", "release")), (t, phase)
        assert moved == (phase in ("approach", "lift", "move", "place", "retreat")), (t, phase)
        carried = (now.block_x, now.block_y) != (before.block_x, before.block_y)
        assert carried == (phase in ("lift", "move", "place")), (t, phase)


def test_random_scenes_render() -> None:
    cfg = random_scene(np.random.default_rng(0), 80, width=64, height=48)
    frames = list(render_frames(cfg))
    assert len(frames) == cfg.length and frames[0].shape == (48, 64, 3)
    assert not np.array_equal(frames[0], frames[-1])
    again = list(render_frames(cfg))
    assert all(np.array_equal(a, b) for a, b in zip(frames, again, strict=True))  # seeded


def test_franka_annotations_are_consistent() -> None:
    notes = json.loads((FIXTURES / "franka_boundaries.json").read_text())["demos"]
    assert set(notes) == {"keyboard-teleop-install-gear.gif", "spacemouse-teleop-pouring.gif"}
    for name, note in notes.items():
        values = list(note["boundaries"].values())
        assert values[0] == 0 and values == sorted(values) and len(set(values)) == len(values)
        assert set(note["tolerance"]) == set(note["boundaries"])
        assert {"grasp", "lift", "move", "place", "release"} <= set(note["boundaries"])
        assert values[-1] < note["frames"]
        gif = DATA / note["path"]
        if gif.is_file():
            from PIL import Image

            with Image.open(gif) as im:
                assert im.n_frames == note["frames"], name
        else:
            pytest.skip(missing(gif))
