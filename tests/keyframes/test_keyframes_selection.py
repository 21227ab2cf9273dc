"""Keyframe selection: offline and streaming agree with a direct implementation of the rule."""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kf_testutil import naive_keyframes

from unidomain.keyframes.selection import (
    EventKind,
    StreamingSelector,
    run_streaming,
    select_keyframes,
)

# Small value ranges make ties and plateaus common; large ones make them rare.
energies_st = st.one_of(
    st.lists(st.integers(0, 3), max_size=60),
    st.lists(st.integers(0, 10**12), max_size=60),
)


@settings(max_examples=400, deadline=None)
@given(energies_st, st.integers(0, 12), st.sampled_from([0, 1, 2, 3, 7]))
def test_offline_matches_direct_rule(energies: list[int], window: int, spacing: int) -> None:
    assert select_keyframes(energies, window, spacing) == naive_keyframes(energies, window, spacing)


@settings(max_examples=400, deadline=None)
@given(energies_st, st.integers(0, 12), st.sampled_from([0, 1, 2, 3, 7]))
def test_streaming_matches_direct_rule(energies: list[int], window: int, spacing: int) -> None:
    assert run_streaming(energies, window, spacing) == naive_keyframes(energies, window, spacing)


@settings(max_examples=200, deadline=None)
@given(energies_st, st.integers(0, 12), st.sampled_from([0, 2, 5]))
def test_streaming_events_carry_the_right_payloads(
    energies: list[int], window: int, spacing: int
) -> None:
    selector: StreamingSelector[str] = StreamingSelector(window, spacing)
    kept: dict[int, str] = {}
    events = []
    for i, e in enumerate(energies):
        events.extend(selector.push(e, f"frame-{i}"))
    events.extend(selector.finish())
    for event in events:
        if event.kind is EventKind.KEEP:
            assert event.payload == f"frame-{event.index}"
            kept[event.index] = event.payload
        else:
            del kept[event.index]  # only frames kept earlier are ever withdrawn
    assert sorted(kept) == selector.kept == naive_keyframes(energies, window, spacing)


def test_random_long_sequences_and_large_windows() -> None:
    rng = random.Random(7)
    for _ in range(40):
        n = rng.randint(100, 1500)
        window = rng.choice([10, 40, 90, 300])
        energies = [rng.randint(0, 50) for _ in range(n)]
        assert select_keyframes(energies, window) == naive_keyframes(energies, window)
        assert run_streaming(energies, window) == naive_keyframes(energies, window)


def test_plateau_gives_one_keyframe() -> None:
    e = [0, 1, 2, 9, 9, 9, 9, 3, 2, 1, 0, 1, 2]
    assert select_keyframes(e, 3) == [0, 3, 10, 12]
    # A plateau at a minimum too, and one touching the end is represented by the last frame.
    e = [9, 1, 1, 1, 9, 9, 8, 7, 7, 7]
    assert select_keyframes(e, 2) == [0, 1, 4, 9]
    # Constant sequence: just the first and last frames.
    assert select_keyframes([4] * 20, 5) == [0, 19]
    assert select_keyframes([4], 5) == [0]
    assert select_keyframes([], 5) == []


def test_window_extrema_simple_case() -> None:
    e = [0, 1, 2, 3, 10, 3, 2, 1, 0, 1, 2, 3, 4, 5]
    assert select_keyframes(e, 2) == [0, 4, 8, 13]
    # With a window larger than the sequence, only the global extremes and the endpoints.
    assert select_keyframes(e, 100) == [0, 4, 8, 13]
    # Window 0: every frame is its own extreme; equal neighbours collapse.
    assert select_keyframes([1, 2, 2, 3], 0) == [0, 1, 3]


def test_clipping_at_the_ends() -> None:
    # Frame 1 is the maximum of the clipped window [0, 3] although t−K < 0.
    e = [1, 5, 2, 2, 2, 2, 2, 2]
    assert 1 in select_keyframes(e, 2)


def test_min_spacing() -> None:
    e = [0, 9, 0, 9, 0, 9, 0, 9, 0, 9, 0]
    assert select_keyframes(e, 1) == list(range(11))
    assert select_keyframes(e, 1, min_spacing=3) == [0, 3, 6, 10]
    # The last frame replaces a too-close previous keyframe instead of being dropped.
    assert select_keyframes(e, 1, min_spacing=4) == [0, 4, 10]
    assert select_keyframes([1, 2, 3], 1, min_spacing=10) == [0, 2]


def test_streaming_memory_stays_flat() -> None:
    rng = random.Random(3)
    selector: StreamingSelector[int] = StreamingSelector(40)
    peak = 0
    for i in range(20_000):
        selector.push(rng.randint(0, 10**9), i)
        peak = max(peak, selector.held)
    selector.finish()
    assert peak <= 4, peak  # window max, window min, newest frame (+ frame 0 at the start)


@pytest.mark.parametrize("pattern", ["constant", "steps", "steps-with-noise"])
def test_plateaus_of_identical_frames_hold_one_payload(pattern: str) -> None:
    """Static stretches (duplicated frames) must not make memory grow with K or the length."""
    rng = random.Random(5)
    selector: StreamingSelector[int] = StreamingSelector(500)
    peak = 0
    energies = []
    for i in range(20_000):
        if pattern == "constant":
            e = 7
        elif pattern == "steps":
            e = (i // 3000) % 3
        else:
            e = (i // 700) % 4 * 10 + (rng.randint(0, 3) if i % 1400 < 700 else 0)
        energies.append(e)
        selector.push(e, i)
        peak = max(peak, selector.held)
    selector.finish()
    assert selector.kept == naive_keyframes(energies, 500)
    if pattern == "steps-with-noise":
        # Hundreds of equal, non-adjacent window maxima: each is a keyframe by the rule and is
        # held until decided; extract() spills such payloads to disk (tested there).
        assert peak > 50
    else:
        assert peak <= 4, peak


def test_negative_window_rejected() -> None:
    with pytest.raises(ValueError):
        select_keyframes([1, 2], -1)
    with pytest.raises(ValueError):
        StreamingSelector(-1)
