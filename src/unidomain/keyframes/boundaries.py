"""How close selected frames fall to known phase boundaries: precision and recall within ±N."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MatchCounts:
    """One-to-one matches between selected frames and boundaries within a tolerance."""

    matched: int
    selected: int
    boundaries: int

    def __add__(self, other: MatchCounts) -> MatchCounts:
        return MatchCounts(
            self.matched + other.matched,
            self.selected + other.selected,
            self.boundaries + other.boundaries,
        )

    @property
    def precision(self) -> float:
        """Share of selected frames within tolerance of a distinct boundary."""
        return self.matched / self.selected if self.selected else 0.0

    @property
    def recall(self) -> float:
        """Share of boundaries with a distinct selected frame within tolerance."""
        return self.matched / self.boundaries if self.boundaries else 0.0


def match(selected: Sequence[int], boundaries: Sequence[int], tolerance: int) -> MatchCounts:
    """Greedy one-to-one matching, closest pairs first; a frame counts for one boundary only."""
    pairs = sorted(
        (abs(s - b), i, j)
        for i, s in enumerate(selected)
        for j, b in enumerate(boundaries)
        if abs(s - b) <= tolerance
    )
    used_s: set[int] = set()
    used_b: set[int] = set()
    for _, i, j in pairs:
        if i not in used_s and j not in used_b:
            used_s.add(i)
            used_b.add(j)
    return MatchCounts(len(used_s), len(selected), len(boundaries))


def uniform_frames(length: int, count: int) -> list[int]:
    """`count` frames spread evenly over [0, length − 1], endpoints included."""
    if count <= 0 or length <= 0:
        return []
    if count == 1:
        return [0]
    return sorted(set(np.linspace(0, length - 1, count).round().astype(int).tolist()))


def interior(frames: Sequence[int], length: int) -> list[int]:
    """Frames other than the first and last (both methods always include those)."""
    return [f for f in frames if 0 < f < length - 1]
