"""Predicate merging: candidate pairs, their threshold ranges, merged declarations and metadata."""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from unidomain.domains.grouping import majority_group
from unidomain.domains.meta import PredicateInfo
from unidomain.domains.normalize import written_apart
from unidomain.pddl.model import Domain, Predicate, TypedName


def merged_declaration(
    name: str,
    left: Predicate,
    right: Predicate,
    order: tuple[int, ...],
    general: Callable[[str, str], str],
) -> Predicate:
    """The declaration of a merged predicate: left's parameter names, the more general types."""
    params = tuple(
        TypedName(lp.name, general(lp.type, right.params[order[i]].type))
        for i, lp in enumerate(left.params)
    )
    return Predicate(name, params)


@dataclass(frozen=True)
class Candidate:
    """A candidate pair of names (left domain, right domain) and why it was proposed."""

    left: str
    right: str
    similarity: float
    same_name: bool
    same_key: bool

    def rank_key(self) -> tuple[int, int, float, str, str]:
        """Exact names first, then equal normalized names, then similarity; names break ties."""
        return (
            -int(self.same_name),
            -int(self.same_key),
            -round(self.similarity, 6),
            self.left,
            self.right,
        )


def candidate_pairs(
    left: list[str],
    right: list[str],
    sims: np.ndarray,
    tau: float | None,
    keys_left: Mapping[str, object],
    keys_right: Mapping[str, object],
) -> tuple[list[Candidate], TauRange]:
    """Pairs with similarity >= tau, equal names, or equal normalized keys, ranked; and the
    thresholds under which exactly these pairs are proposed.

    `tau` None: similarity proposes nothing, only equal names and keys are candidates.
    """
    dtype = str(sims.dtype)
    out: list[Candidate] = []
    if not left or not right:
        return out, TauRange(dtype=dtype)
    named = _by_name(left, right, keys_left, keys_right)
    taken = sims >= tau if tau is not None else np.zeros(sims.shape, dtype=bool)
    rows, cols = np.nonzero(named | taken)
    for i, j in zip(rows.tolist(), cols.tolist()):
        ln, rn = left[i], right[j]
        out.append(Candidate(ln, rn, float(sims[i, j]), ln == rn, keys_left[ln] == keys_right[rn]))
    out.sort(key=Candidate.rank_key)
    free = ~named & ~np.isnan(sims)
    below, above = sims[free & ~taken], sims[free & taken]
    return out, TauRange(
        float(below.max()) if below.size else None,
        float(above.min()) if above.size else None,
        dtype,
    )


def _by_name(
    left: list[str],
    right: list[str],
    keys_left: Mapping[str, object],
    keys_right: Mapping[str, object],
) -> np.ndarray:
    """Which pairs are candidates whatever the threshold: equal names or equal keys."""
    out = np.zeros((len(left), len(right)), dtype=bool)
    right_index = {n: j for j, n in enumerate(right)}
    by_key: dict[object, list[int]] = {}
    for j, n in enumerate(right):
        by_key.setdefault(keys_right[n], []).append(j)
    for i, n in enumerate(left):
        same = right_index.get(n)
        if same is not None:
            out[i, same] = True
        out[i, by_key.get(keys_left[n], [])] = True
    return out


@dataclass(frozen=True)
class TauRange:
    """The thresholds under which `candidate_pairs` proposed what it did: every tau with
    `below` < tau <= `above` (compared as `candidate_pairs` compares, similarities as `dtype`),
    and None (no pair by similarity) exactly when no pair was taken by similarity.

    `below`: the highest similarity of a pair left out for being under the threshold (None:
    none was); `above`: the lowest similarity of a pair taken for reaching it (None: none was).
    Pairs with equal names or keys are candidates under every threshold and bound nothing.
    """

    below: float | None = None
    above: float | None = None
    dtype: str = "float32"  # the similarities' type (a threshold is compared to it as such)

    def _reaches(self, similarity: float, tau: float) -> bool:
        """Whether a similarity of this range passes threshold `tau` in `candidate_pairs`."""
        return bool((np.array([similarity], dtype=self.dtype) >= tau)[0])

    def admits(self, tau: float | None) -> bool:
        """Whether `candidate_pairs` proposes the same pairs under `tau`."""
        if tau is None:
            return self.above is None
        return (self.below is None or not self._reaches(self.below, tau)) and (
            self.above is None or self._reaches(self.above, tau)
        )

    def meet(self, other: TauRange) -> TauRange:
        """The thresholds both ranges admit."""
        if self.below is self.above is None:
            return other
        if other.below is other.above is None:
            return self
        if self.dtype != other.dtype:
            raise ValueError(f"similarities of two types: {self.dtype} and {other.dtype}")
        below = max((b for b in (self.below, other.below) if b is not None), default=None)
        above = min((a for a in (self.above, other.above) if a is not None), default=None)
        return TauRange(below, above, self.dtype)

    def to_json(self, keep: float | None = None) -> dict[str, object]:
        """`{"below", "above", "dtype"}` (null: unbounded), narrowed to STORED_DIGITS decimals.

        Embedding libraries' releases move similarities in the 7th decimal; bounds rounded
        inwards stay byte-identical across them and admit only thresholds the exact range
        admits (a few at its very edges are given up). A bound close to `keep` (the threshold
        the range was computed under) takes as many more decimals, up to MAX_STORED_DIGITS,
        as it needs for `keep` to stay admitted (0.29969 under 0.3: 0.2997), and stays exact
        only closer than that."""
        below, above = self.below, self.above
        if below is not None:
            below = _inward(below, math.ceil, lambda r: keep is None or not self._reaches(r, keep))
        if above is not None:
            above = _inward(above, math.floor, lambda r: keep is None or self._reaches(r, keep))
        return {"below": below, "above": above, "dtype": self.dtype}

    @classmethod
    def from_json(cls, value: Mapping[str, object]) -> TauRange:
        """Inverse of `to_json`."""
        return cls(
            _bound(value["below"]), _bound(value["above"]), str(np.dtype(str(value["dtype"])))
        )


STORED_DIGITS = 3
MAX_STORED_DIGITS = 6  # releases move similarities in the 7th decimal


def _inward(
    bound: float, direction: Callable[[float], int], fits: Callable[[float], bool]
) -> float:
    """`bound` rounded (`direction`: ceil or floor) to the fewest decimals, from
    STORED_DIGITS to MAX_STORED_DIGITS, that `fits`; the exact bound when none does."""
    for digits in range(STORED_DIGITS, MAX_STORED_DIGITS + 1):
        scale = 10**digits
        rounded = direction(bound * scale) / scale
        if fits(rounded):
            return rounded
    return bound


def _bound(value: object) -> float | None:
    """A stored threshold bound (null or a number)."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"a threshold bound must be a number or null, not {value!r}")
    return float(value)


def merged_info(a: PredicateInfo | None, b: PredicateInfo | None) -> PredicateInfo:
    """The metadata of two merged predicates: both sources, the group most sources vote for."""
    sources = sorted({*(a.sources if a else []), *(b.sources if b else [])})
    votes: Counter[str] = Counter()
    for info in (a, b):
        if info and info.group:
            votes[info.group] += max(1, len(info.sources))
    return PredicateInfo(majority_group(votes), sources)


def vocabulary(*domains: Domain) -> frozenset[str]:
    """Words that appear separated in some name: they help split run-together names."""
    return written_apart([n for d in domains for n in [*d.predicates, *d.operators, *d.types]])
