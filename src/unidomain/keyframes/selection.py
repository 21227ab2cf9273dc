"""Keyframe selection: local extrema of the energy over [t−K, t+K], offline and streaming.

The rule, exactly:

1. Frame t is a candidate when E_t is the maximum or the minimum of E over
   [max(0, t−K), min(n−1, t+K)]. The first and last frames are always candidates.
2. A plateau — a run of consecutive candidates with equal energy — yields one keyframe: its
   first frame, or the last frame of the video when the run reaches the end (the last frame is
   mandatory); a run spanning the whole video yields the first and the last frame.
3. With a minimum spacing m > 1, keyframes are taken greedily from the start, dropping any that
   is closer than m frames to the previous kept one. The last frame is always kept: when it is
   too close, it replaces the previous kept keyframe (unless that is frame 0).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from enum import Enum
from typing import Generic, TypeVar

import numpy as np

T = TypeVar("T")


def _sliding_extreme(values: np.ndarray, radius: int, op: np.ufunc) -> np.ndarray:
    """out[t] = op-reduction of values[max(0, t−r) : t+r+1] in O(n) for any r.

    numpy has no sliding max; sliding_window_view costs O(n·K) and K reaches thousands on long
    videos, so this is the van Herk / Gil-Werman block prefix/suffix scheme.
    """
    n = len(values)
    if radius == 0 or n == 0:
        return values.copy()
    info = np.iinfo(np.int64)
    fill = info.min if op is np.maximum else info.max
    width = 2 * radius + 1
    padded_len = n + 2 * radius
    blocks = -(-padded_len // width)
    padded = np.full(blocks * width, fill, dtype=np.int64)
    padded[radius : radius + n] = values
    grid = padded.reshape(blocks, width)
    prefix = op.accumulate(grid, axis=1).ravel()
    suffix = op.accumulate(grid[:, ::-1], axis=1)[:, ::-1].ravel()
    start = np.arange(n)
    result: np.ndarray = op(suffix[start], prefix[start + width - 1])
    return result


def candidate_mask(energies: Sequence[int] | np.ndarray, window: int) -> np.ndarray:
    """Boolean mask of rule-1 candidates (window extrema plus the first and last frame)."""
    e = np.asarray(energies, dtype=np.int64)
    if e.size == 0:
        return np.zeros(0, dtype=bool)
    mask = (e == _sliding_extreme(e, window, np.maximum)) | (
        e == _sliding_extreme(e, window, np.minimum)
    )
    mask[0] = mask[-1] = True
    return mask


def collapse_plateaus(candidates: Sequence[int], energies: Sequence[int], length: int) -> list[int]:
    """Rule 2: one representative per run of consecutive equal-energy candidates."""
    reps: list[int] = []
    run_start: int | None = None
    previous: int | None = None
    for t in candidates:
        if previous is not None and t == previous + 1 and energies[t] == energies[previous]:
            previous = t
            continue
        if run_start is not None:
            reps.append(run_start)
        run_start = previous = t
    if run_start is not None:
        if previous == length - 1 and run_start != 0:
            reps.append(length - 1)
        else:
            reps.append(run_start)
            if previous == length - 1 and run_start != length - 1:
                reps.append(length - 1)
    return reps


def apply_spacing(keyframes: Sequence[int], length: int, min_spacing: int) -> list[int]:
    """Rule 3: greedy minimum spacing that never loses the first or the last frame."""
    if min_spacing <= 1 or not keyframes:
        return list(keyframes)
    kept = [keyframes[0]]
    for t in keyframes[1:]:
        if t - kept[-1] >= min_spacing:
            kept.append(t)
    last = length - 1
    if kept[-1] != last:
        if kept[-1] != 0:
            kept[-1] = last
        else:
            kept.append(last)
    return kept


def select_keyframes(
    energies: Sequence[int] | np.ndarray, window: int, min_spacing: int = 0
) -> list[int]:
    """Keyframe indices of a whole energy sequence by the rule in this module's docstring."""
    if window < 0:
        raise ValueError(f"window must be non-negative, got {window}")
    e = [int(v) for v in energies]
    n = len(e)
    if n == 0:
        return []
    candidates = np.flatnonzero(candidate_mask(e, window)).tolist()
    return apply_spacing(collapse_plateaus(candidates, e, n), n, min_spacing)


class EventKind(str, Enum):
    """What the streaming selector decided about a frame."""

    KEEP = "keep"
    DROP = "drop"  # a frame kept earlier is withdrawn (only at the end of the stream)


@dataclass
class Event(Generic[T]):
    """A decision about frame `index`; KEEP events carry the frame's payload."""

    kind: EventKind
    index: int
    payload: T | None = None


class _Extremes:
    """Sliding max and min over a window of recent indices (monotonic deques)."""

    def __init__(self, energies: list[int]) -> None:
        self._e = energies
        self._max: deque[int] = deque()
        self._min: deque[int] = deque()

    def push(self, index: int) -> None:
        e = self._e
        value = e[index]
        while self._max and e[self._max[-1]] <= value:
            self._max.pop()
        self._max.append(index)
        while self._min and e[self._min[-1]] >= value:
            self._min.pop()
        self._min.append(index)

    def evict_before(self, start: int) -> None:
        while self._max[0] < start:
            self._max.popleft()
        while self._min[0] < start:
            self._min.popleft()

    def bounds(self) -> tuple[int, int]:
        return self._e[self._min[0]], self._e[self._max[0]]


class _Alive:
    """Undecided frames that are still possible window maxima (or minima).

    Every member has the same energy: for members t1 < t2, E_t2 is at least everything in
    [t2−K, now] ∋ t1 and E_t1 is at least everything after it, t2 included. So a newer, larger
    (smaller) value rules out all members at once and updates are O(1) amortized.
    """

    def __init__(self, energies: list[int], sign: int) -> None:
        self._e = energies
        self._sign = sign  # +1 for maxima, −1 for minima
        self.members: set[int] = set()
        self._order: deque[int] = deque()
        self.value: int | None = None

    def observe(self, index: int, is_window_extreme: bool) -> None:
        value = self._e[index]
        if self.value is not None and self._sign * (value - self.value) > 0:
            self.members.clear()
            self._order.clear()
            self.value = None
        if is_window_extreme:
            self.members.add(index)
            self._order.append(index)
            self.value = value

    def forget_before(self, start: int) -> None:
        while self._order and self._order[0] < start:
            self.members.discard(self._order.popleft())
        if not self._order:
            self.value = None


@dataclass
class StreamingSelector(Generic[T]):
    """The same rule applied online: frame t is decided once frame t+K has been pushed.

    Only payloads (e.g. decoded images) of frames that can still become keyframes are held: the
    newest frame, frame 0 until decided, and the undecided window maxima and minima that do not
    merely repeat their predecessor's energy. Plateaus of identical frames therefore hold one
    payload, not K, and memory does not grow with the video length.
    """

    window: int
    min_spacing: int = 0
    energies: list[int] = field(default_factory=list)
    kept: list[int] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.window < 0:
            raise ValueError(f"window must be non-negative, got {self.window}")
        self._decide = _Extremes(self.energies)  # window [t−K, t+K] of the frame being decided
        self._trail = _Extremes(self.energies)  # window [s−K, s] of the newest frame s
        self._max = _Alive(self.energies, +1)
        self._min = _Alive(self.energies, -1)
        self._held: dict[int, T] = {}
        self._next = 0  # next frame to decide
        self._prev_candidate = False
        self._run_start: int | None = None
        self._finished = False

    @property
    def held(self) -> int:
        """Number of payloads currently held in memory."""
        return len(self._held)

    def held_payloads(self) -> list[T]:
        """The payloads currently held, oldest first."""
        return list(self._held.values())

    def push(self, energy: int, payload: T) -> list[Event[T]]:
        """Add the next frame; return the decisions that became final."""
        if self._finished:
            raise RuntimeError("push() after finish()")
        s = len(self.energies)
        self.energies.append(int(energy))
        self._trail.push(s)
        self._trail.evict_before(s - self.window)
        low, high = self._trail.bounds()
        self._max.observe(s, self.energies[s] == high)
        self._min.observe(s, self.energies[s] == low)
        self._held[s] = payload
        self._release(s)
        self._decide.push(s)
        events: list[Event[T]] = []
        # With K = 0 a frame is still decided one frame late: only then is it known not to be last.
        t = s - max(self.window, 1)
        if t >= 0:
            events.extend(self._decide_frame(t, is_last=False))
        return events

    def finish(self) -> list[Event[T]]:
        """End of stream: decide the remaining frames, enforce the last-frame rules."""
        if self._finished:
            return []
        self._finished = True
        n = len(self.energies)
        events: list[Event[T]] = []
        for t in range(self._next, n):
            events.extend(self._decide_frame(t, is_last=t == n - 1))
        self._held.clear()
        return events

    def _types(self, t: int) -> tuple[bool, bool]:
        return t in self._max.members, t in self._min.members

    def _release(self, newest: int) -> None:
        """Forget payloads of frames that can no longer be kept."""
        e = self.energies
        for t in list(self._held):
            if t == newest or t == 0 or t < self._next:
                continue
            is_max, is_min = self._types(t)
            if not (is_max or is_min):
                del self._held[t]
                continue
            # Same energy as t−1 and alive in no way t−1 is not: whenever t turns out to be a
            # candidate, so does t−1, and t is folded into t−1's plateau.
            if e[t - 1] == e[t] and t - 1 >= self._next:
                prev_max, prev_min = self._types(t - 1)
                if (prev_max or not is_max) and (prev_min or not is_min):
                    del self._held[t]

    def _decide_frame(self, t: int, is_last: bool) -> list[Event[T]]:
        e = self.energies
        if self.window == 0:
            candidate = True  # every frame is the extreme of its own one-frame window
        else:
            self._decide.evict_before(t - self.window)
            low, high = self._decide.bounds()
            candidate = t == 0 or is_last or e[t] in (low, high)
        self._next = t + 1
        self._max.forget_before(t + 1)
        self._min.forget_before(t + 1)
        events: list[Event[T]] = []
        held = self._held.pop(t, None)
        in_run = candidate and self._prev_candidate and e[t - 1] == e[t]
        self._prev_candidate = candidate
        if not candidate:
            self._run_start = None
            return events
        if in_run:
            if is_last and self._run_start != 0:
                # The plateau reaches the end: its representative is the last frame.
                if self._run_start is not None and self.kept and self.kept[-1] == self._run_start:
                    self.kept.pop()
                    events.append(Event(EventKind.DROP, self._run_start))
                events.extend(self._keep_last(t, held))
            elif is_last:
                events.extend(self._keep_last(t, held))
            return events
        self._run_start = t
        if is_last:
            events.extend(self._keep_last(t, held))
        elif not self.kept or self.min_spacing <= 1 or t - self.kept[-1] >= self.min_spacing:
            self.kept.append(t)
            events.append(Event(EventKind.KEEP, t, self._require(held, t)))
        return events

    def _keep_last(self, t: int, held: T | None) -> list[Event[T]]:
        events: list[Event[T]] = []
        spacing = self.min_spacing
        too_close = spacing > 1 and bool(self.kept) and t - self.kept[-1] < spacing
        if too_close and self.kept[-1] != 0:
            events.append(Event(EventKind.DROP, self.kept.pop()))
        if not self.kept or self.kept[-1] != t:
            self.kept.append(t)
            events.append(Event(EventKind.KEEP, t, self._require(held, t)))
        return events

    @staticmethod
    def _require(held: T | None, t: int) -> T:
        if held is None:  # would be a bug in the holding logic, not a user error
            raise RuntimeError(f"frame {t} was selected but its payload was not held")
        return held


def run_streaming(
    energies: Sequence[int],
    window: int,
    min_spacing: int = 0,
    on_event: Callable[[Event[int]], None] | None = None,
) -> list[int]:
    """Feed a whole sequence through StreamingSelector (payload = index); return its keyframes."""
    selector: StreamingSelector[int] = StreamingSelector(window, min_spacing)
    for index, energy in enumerate(energies):
        for event in selector.push(energy, index):
            if on_event:
                on_event(event)
    for event in selector.finish():
        if on_event:
            on_event(event)
    return list(selector.kept)
