"""Concepts the demonstrations themselves tell apart, learned once over every atomic domain.

Look-alike actions (sample soil, sample rock) coincide once their predicates are matched, and
two demonstrations with one each give no hint which is which. A demonstration that names both
side by side does: `at_soil_sample` and `at_rock_sample` in one domain differ in one concept
only, so soil and rock are two things in this corpus, and no merge may make them one anywhere
in the tree. Antonyms (left / right) are known already and not learned again.
"""

from __future__ import annotations

import hashlib
import itertools
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from unidomain.fusion.normalize import ANTONYMS, NameKey, name_key, written_apart
from unidomain.fusion.structure import equivalence
from unidomain.pddl.model import Domain


@dataclass(frozen=True)
class Contrasts:
    """Concept pairs some demonstration tells apart, each with the first example seen."""

    pairs: Mapping[frozenset[str], str] = field(default_factory=dict)

    def __bool__(self) -> bool:
        return bool(self.pairs)

    def __hash__(self) -> int:
        return hash(self.digest())

    def between(self, a: NameKey, b: NameKey) -> str | None:
        """How the learned pairs tell two names apart (`soil / rock: at_soil_sample /
        at_rock_sample in rover-05`): a concept only one has against one only the other has.
        None when they cannot (different negation: that is another question)."""
        if a.negated != b.negated:
            return None
        only_a, only_b = sorted(a.concepts - b.concepts), sorted(b.concepts - a.concepts)
        for x, y in itertools.product(only_a, only_b):
            seen = self.pairs.get(frozenset((x, y)))
            if seen is not None:
                return f"{x} / {y}: {seen}"
        return None

    def digest(self) -> str:
        """A short hash of the pairs (part of node ids: other pairs, other merges)."""
        text = "\n".join(sorted("|".join(sorted(p)) for p in self.pairs))
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def to_json(self) -> list[dict[str, str]]:
        """Sorted `{"concepts", "example"}` rows (for tree.json)."""
        rows = [{"concepts": " / ".join(sorted(p)), "example": e} for p, e in self.pairs.items()]
        return sorted(rows, key=lambda r: r["concepts"])


def _one_apart(a: NameKey, b: NameKey) -> frozenset[str] | None:
    """The two concepts two names differ in, when they have the same negation and differ in
    exactly one concept each (and those are not antonyms): `sample_soil` / `sample_rock`,
    and also one-word names (`up` / `down` as renamed by another author)."""
    only_a, only_b = a.concepts - b.concepts, b.concepts - a.concepts
    if a.negated != b.negated or len(only_a) != 1 or len(only_b) != 1:
        return None
    pair = only_a | only_b
    return None if pair in ANTONYMS else pair


def domain_contrasts(ident: str, dom: Domain) -> dict[frozenset[str], str]:
    """The concept pairs one domain tells apart: two of its operators that coincide once
    their predicates are renamed (look-alike actions) and whose names differ in one concept
    (sample_soil / sample_rock), and the predicates that renaming pairs off whose names differ
    so (at_soil_sample / at_rock_sample). Names alone teach nothing: a domain may well call
    one thing a truck here and a van there."""
    vocab = written_apart([*dom.predicates, *dom.operators, *dom.types])
    keys = {n: name_key(n, vocab) for n in [*dom.predicates, *dom.operators]}
    every = frozenset(dom.predicates)
    out: dict[frozenset[str], str] = {}
    for a, b in itertools.combinations(sorted(dom.operators), 2):
        pair = _one_apart(keys[a], keys[b])
        if pair is None:
            continue
        maps = equivalence(dom.operators[a], dom.operators[b], every, every)
        if not maps:
            continue
        out.setdefault(pair, f"{a} / {b} in {ident}")
        for m in maps:
            for r, q, _ in m:
                shown = _one_apart(keys[q], keys[r]) if q != r else None
                if shown is not None:
                    out.setdefault(shown, f"{q} / {r} ({a} / {b}) in {ident}")
    return out


def learn_contrasts(domains: Iterable[tuple[str, Domain]]) -> Contrasts:
    """Every concept pair some (id, domain) tells apart; the example kept is the first by id.

    The domains are read as they come (one at a time: a tree of 10,000 leaves read from
    disk is never held whole), keeping per pair only the example of the smallest id."""
    found: dict[frozenset[str], tuple[str, str]] = {}
    for ident, dom in domains:
        for pair, example in domain_contrasts(ident, dom).items():
            if pair not in found or ident < found[pair][0]:
                found[pair] = (ident, example)
    return Contrasts({p: found[p][1] for p in sorted(found, key=sorted)})
