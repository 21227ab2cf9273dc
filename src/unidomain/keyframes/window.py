"""The adaptive extrema window K as a function of the demonstration length (paper appendix D)."""

from __future__ import annotations

# (upper length bound, window) pairs of the rule; beyond the last bound K grows by 10 per 200
# frames.
WINDOW_STEPS: tuple[tuple[int, int], ...] = ((100, 10), (150, 20), (200, 30), (500, 40))


def adaptive_window(length: int) -> int:
    """Return K for a demonstration of `length` frames.

    10 for l ≤ 100, 20 for l ≤ 150, 30 for l ≤ 200, 40 for l ≤ 500, and
    40 + 10·(⌊(l − 501)/200⌋ + 1) beyond.
    """
    if length < 0:
        raise ValueError(f"length must be non-negative, got {length}")
    for bound, window in WINDOW_STEPS:
        if length <= bound:
            return window
    return 40 + 10 * ((length - 501) // 200 + 1)


def resolve_window(length: int, override: int | None) -> int:
    """Return the override when given, else the adaptive window for `length`."""
    if override is not None:
        if override < 0:
            raise ValueError(f"window must be non-negative, got {override}")
        return override
    return adaptive_window(length)
