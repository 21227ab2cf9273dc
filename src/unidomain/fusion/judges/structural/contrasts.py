"""Concepts the demonstrations themselves tell apart, learned once over every atomic domain.

Look-alike actions (sample soil, sample rock) coincide once their predicates are matched, and
two demonstrations with one each give no hint which is which. A demonstration that names both
side by side does: `at_soil_sample` and `at_rock_sample` in one domain differ in one concept
only, so soil and rock are two things in this corpus, and no merge may make them one anywhere
in the tree. Antonyms (left / right) are known already and not learned again.

Contrasts also mark *mirrored shapes*: an operator shape (its predicates' places, names
aside) that two operators named apart share somewhere in the corpus (move up / move down over
one `above`, get cheese / get chips). Two operators of such a shape fit each other under some
predicate matching whatever they mean, so their structure says nothing about which is which.
"""

from __future__ import annotations

import hashlib
import itertools
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from unidomain.domains.normalize import (
    ANTONYMS,
    NameKey,
    forget_names,
    name_key,
    stem,
    tokens,
    written_apart,
)
from unidomain.fusion.structure import equivalence
from unidomain.pddl.model import Domain, Operator


@dataclass(frozen=True)
class Contrasts:
    """Concept pairs some demonstration tells apart, each with the first example seen."""

    pairs: Mapping[frozenset[str], str] = field(default_factory=dict)
    # mirrored shape -> (two names told apart, the concept pairs that tell its look-alikes
    # apart: up / down, ...)
    mirrored: Mapping[str, tuple[str, tuple[tuple[str, str], ...]]] = field(default_factory=dict)
    words: frozenset[str] = frozenset()  # words some name of the corpus writes apart

    def __bool__(self) -> bool:
        return bool(self.pairs or self.mirrored)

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
        if self.mirrored:
            text += "\nmirrored\n" + "\n".join(sorted(self.mirrored))
        if self.words:
            text += "\nwords\n" + " ".join(sorted(self.words))
        for shape, (_, pairs) in sorted(self.mirrored.items()):
            text += "\n" + shape + " " + " ".join(f"{x}/{y}" for x, y in pairs)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def to_json(self) -> list[dict[str, str]]:
        """Sorted `{"concepts", "example"}` rows (for tree.json)."""
        rows = [{"concepts": " / ".join(sorted(p)), "example": e} for p, e in self.pairs.items()]
        return sorted(rows, key=lambda r: r["concepts"])

    def mirrored_json(self) -> list[dict[str, Any]]:
        """Sorted `{"shape", "told_apart_by", "example"}` rows (for tree.json)."""
        return [
            {
                "shape": shape,
                "told_apart_by": [f"{x} / {y}" for x, y in pairs],
                "example": example,
            }
            for shape, (example, pairs) in sorted(self.mirrored.items())
        ]

    def lookalikes(self, op: Operator) -> tuple[str, tuple[tuple[str, str], ...]] | None:
        """`op`'s shape's entry when it is mirrored: two names told apart, and the concept
        pairs that tell its look-alikes apart; None otherwise."""
        return self.mirrored.get(operator_shape(op))

    def mirror_of(self, op: Operator) -> str | None:
        """The two operators named apart that share `op`'s shape (`up / down`), or None."""
        seen = self.lookalikes(op)
        return seen[0] if seen is not None else None

    def telling(self, op: Operator) -> tuple[tuple[str, str], ...]:
        """The concept pairs that tell look-alikes of `op`'s shape apart (() if none)."""
        seen = self.lookalikes(op)
        return seen[1] if seen is not None else ()

    def undecided(self, op: Operator, own: NameKey, other: NameKey) -> str | None:
        """Whether two names (`op`'s own and another operator's) leave open which of `op`'s
        look-alikes the other is: they differ in a concept that tells look-alikes of `op`'s
        shape apart, or neither has any such concept (`struck` / `right` where up, down,
        left and right all look alike). Returns the look-alikes' example, or None when the
        names settle it (both say `washed`, where washed / used tells the look-alikes apart)
        or the shape is not mirrored."""
        return undecided_in(self.lookalikes(op), own, other)

    def splitting(self, tokens: Iterable[str]) -> frozenset[str]:
        """The corpus words inside these run-together tokens (`unloadplane` holds unload and
        plane when some name writes them apart): what it takes to split them as the corpus
        does, without carrying the whole corpus vocabulary into every name comparison."""
        out: set[str] = set()
        for tok in tokens:
            if tok in self.words:
                continue
            for head, tail in ((tok[:-1], tok[-1:]), (tok[:1], tok[1:])):
                # a letter run onto a word (`sumy`), both written apart elsewhere (`sum_y`)
                if min(len(head), len(tail)) == 1 and head in self.words and tail in self.words:
                    out.update((head, tail))
            if len(tok) < 6:
                continue
            for i in range(len(tok) - 2):
                for j in range(i + 3, min(len(tok), i + 16) + 1):
                    if tok[i:j] in self.words:
                        out.add(tok[i:j])
        return frozenset(out)


def undecided_in(
    seen: tuple[str, tuple[tuple[str, str], ...]] | None, own: NameKey, other: NameKey
) -> str | None:
    """`Contrasts.undecided` given the shape's entry (`Contrasts.lookalikes`), for callers
    that ask about several names for one operator."""
    if seen is None:
        return None
    example, pairs = seen
    some = False
    for x, y in pairs:
        sides = (x in own.concepts, y in own.concepts)
        if sides != (x in other.concepts, y in other.concepts):
            return example
        some = some or any(sides)
    return None if some else example


_POLES = frozenset(w for pair in ANTONYMS for w in pair)


@lru_cache(maxsize=1 << 15)
def marked_key(name: str, vocab: frozenset[str]) -> NameKey:
    """A name's key with the antonym words it says kept as concepts even where a phrase
    absorbed them (`put_down` normalizes to place; a mirror of `put_up` still says down)."""
    key = name_key(name, vocab)
    poles = {w for w in (stem(t) for t in tokens(name, vocab)) if w in _POLES}
    return NameKey(key.concepts | poles, key.negated) if poles - key.concepts else key


def forget_keys() -> None:
    """Drop the remembered name keys and marked keys (see `normalize.forget_names`)."""
    marked_key.cache_clear()
    forget_names()


def operator_shape(op: Operator) -> str:
    """An operator's form with its own names left out: its parameter types and, per
    predicate, the types it takes (in sorted order: argument order is a predicate's own
    choice) and its places (precondition, add, delete, negated precondition). Operators that
    coincide under some renaming of predicates and parameters have the same shape."""
    types = {p.name: p.type for p in op.parameters}
    places: dict[str, list[str]] = {}
    kinds: dict[str, set[str]] = {}
    for section, lits in (("p", op.precondition), ("e", op.effect)):
        for x in lits:
            places.setdefault(x.predicate, []).append(section + ("+" if x.positive else "-"))
            kinds.setdefault(x.predicate, set()).add(
                ",".join(sorted(types.get(a, "=") for a in x.args))
            )
    # every use's types, sorted: literals are a frozenset, whose order varies by process
    rows = sorted(f"({'/'.join(sorted(kinds[n]))}){','.join(sorted(v))}" for n, v in places.items())
    return ",".join(sorted(types.values())) + "|" + ";".join(rows)


def _one_apart(a: NameKey, b: NameKey) -> frozenset[str] | None:
    """The two concepts two names differ in, when they have the same negation and differ in
    exactly one concept each (and those are not antonyms): `sample_soil` / `sample_rock`,
    and also one-word names (`up` / `down` as renamed by another author)."""
    only_a, only_b = a.concepts - b.concepts, b.concepts - a.concepts
    if a.negated != b.negated or len(only_a) != 1 or len(only_b) != 1:
        return None
    pair = only_a | only_b
    return None if pair in ANTONYMS else pair


def domain_contrasts(
    ident: str, dom: Domain, vocab: frozenset[str] | None = None
) -> dict[frozenset[str], str]:
    """The concept pairs one domain tells apart: two of its operators that coincide once
    their predicates are renamed (look-alike actions) and whose names differ in one concept
    (sample_soil / sample_rock), and the predicates that renaming pairs off whose names differ
    so (at_soil_sample / at_rock_sample). Names alone teach nothing: a domain may well call
    one thing a truck here and a van there. `vocab`: the domain's words written apart, when
    the caller has them already."""
    if vocab is None:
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


def _mirror(
    keys: set[NameKey], partners: Mapping[str, frozenset[str]]
) -> list[tuple[str, str, str]]:
    """The concept pairs (`partners`: concept -> the concepts it is told apart from) that
    tell some two of these names apart, sorted, each as (concept, concept, an example: two
    names it tells apart)."""
    having: dict[str, list[NameKey]] = {}
    for k in keys:
        for c in k.concepts:
            having.setdefault(c, []).append(k)
    out = []
    for x in sorted(having):
        for y in sorted(partners.get(x, ())):
            if x >= y or y not in having:
                continue
            with_x = sorted((k for k in having[x] if y not in k.concepts), key=str)
            with_y = sorted((k for k in having[y] if x not in k.concepts), key=str)
            if with_x and with_y:
                out.append((x, y, f"{with_x[0]} / {with_y[0]}"))
    return out


def _partners(pairs: Iterable[frozenset[str]]) -> dict[str, frozenset[str]]:
    """concept -> the concepts some pair tells it apart from."""
    out: dict[str, set[str]] = {}
    for pair in pairs:
        x, y = sorted(pair)
        out.setdefault(x, set()).add(y)
        out.setdefault(y, set()).add(x)
    return {c: frozenset(v) for c, v in out.items()}


def learn_contrasts(domains: Iterable[tuple[str, Domain]]) -> Contrasts:
    """Every concept pair some (id, domain) tells apart, and the mirrored operator shapes;
    the example kept is the first by id.

    The domains are read as they come (one at a time: a tree of 10,000 leaves read from
    disk is never held whole), keeping per pair only the example of the smallest id, and per
    operator shape the distinct normalized names."""
    found: dict[frozenset[str], tuple[str, str]] = {}
    shapes: dict[str, set[NameKey]] = {}
    words: set[str] = set()
    letters: set[str] = set()  # single letters some name writes apart (`sum_y`)
    for ident, dom in domains:
        spelled = written_apart([*dom.predicates, *dom.operators, *dom.types], shortest=1)
        vocab = frozenset(w for w in spelled if len(w) > 1)
        for pair, example in domain_contrasts(ident, dom, vocab).items():
            if pair not in found or ident < found[pair][0]:
                found[pair] = (ident, example)
        words |= vocab
        letters.update(w for w in spelled if len(w) == 1)
        for name, op in dom.operators.items():
            shape = operator_shape(op)
            shapes.setdefault(shape, set()).add(marked_key(name, vocab))
        forget_keys()  # the next domain has another vocabulary
    mirrored: dict[str, tuple[str, tuple[tuple[str, str], ...]]] = {}
    partners = _partners([*ANTONYMS, *found])
    for shape, keys in sorted(shapes.items()):
        if len(keys) > 1 and (apart := _mirror(keys, partners)):
            mirrored[shape] = (apart[0][2], tuple((x, y) for x, y, _ in apart))
    pairs = {p: found[p][1] for p in sorted(found, key=sorted)}
    corpus_words = frozenset({*(w for w in words if len(w) >= 3), *letters})
    return Contrasts(pairs, mirrored, corpus_words)
