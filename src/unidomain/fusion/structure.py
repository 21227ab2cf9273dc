"""Operators by structure: two operators that coincide up to parameter and predicate renaming.

After a round of predicate merges, rewrite both sides' operators to the merged names. A left
and a right operator are *equivalent* when some bijection of their parameters (same types)
and some one-to-one map from the right side's unmerged predicates to the left side's unmerged
predicates (same arity, arguments possibly reordered) make their preconditions and effects
equal. Already merged predicates must match themselves. An equivalence that needs no new
predicate pair says the operators are one; one that needs new pairs is evidence that those
predicates are one (a fixpoint: the caller merges them, rewrites, and looks again).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from dataclasses import dataclass

from unidomain.pddl.model import EQUALITY, Atom, Literal, Operator

# Parameter bijections are enumerated exhaustively up to this many parameters.
MAX_PARAMETERS = 6

PredMap = tuple[tuple[str, str, tuple[int, ...]], ...]  # (right pred, left pred, order), sorted


@dataclass(frozen=True)
class Equivalence:
    """A left and a right operator that coincide, and the predicate pairs that needs."""

    left: str
    right: str
    predicates: PredMap  # right predicate -> left predicate with argument order


def _sections(op: Operator) -> list[tuple[str, Literal]]:
    return [("pre", x) for x in op.precondition] + [("eff", x) for x in op.effect]


def _order(left_args: tuple[str, ...], right_args: tuple[str, ...]) -> tuple[int, ...] | None:
    """order with left_args[i] == right_args[order[i]], when the arguments determine it."""
    if len(set(right_args)) != len(right_args):
        return tuple(range(len(left_args))) if left_args == right_args else None
    try:
        return tuple(right_args.index(a) for a in left_args)
    except ValueError:
        return None


def _match_free(
    lfree: list[tuple[str, Literal]],
    rfree: list[tuple[str, Literal]],
    binding: dict[str, tuple[str, tuple[int, ...]]],
) -> dict[str, tuple[str, tuple[int, ...]]] | None:
    """Pair each right free literal with a left one, predicates mapped one-to-one (backtracking)."""
    if not rfree:
        return binding
    sec, rlit = rfree[0]
    used_left = {v[0] for v in binding.values()}
    for i, (lsec, llit) in enumerate(lfree):
        if lsec != sec or llit.positive != rlit.positive or len(llit.args) != len(rlit.args):
            continue
        order = _order(llit.args, rlit.args)
        if order is None:
            continue
        known = binding.get(rlit.predicate)
        if known is not None and known != (llit.predicate, order):
            continue
        if known is None and llit.predicate in used_left:
            continue
        nb = {**binding, rlit.predicate: (llit.predicate, order)}
        got = _match_free(lfree[:i] + lfree[i + 1 :], rfree[1:], nb)
        if got is not None:
            return got
    return None


def _renamed(lit: Literal, mapping: dict[str, str]) -> Literal:
    return Literal(Atom(lit.predicate, tuple(mapping.get(a, a) for a in lit.args)), lit.positive)


def equivalence(
    left: Operator, right: Operator, left_free: frozenset[str], right_free: frozenset[str]
) -> list[PredMap]:
    """The distinct predicate maps under which `right` is `left` (empty list: not equivalent)."""
    if len(left.parameters) != len(right.parameters) or len(left.parameters) > MAX_PARAMETERS:
        return []
    if len(left.precondition) != len(right.precondition) or len(left.effect) != len(right.effect):
        return []
    if sorted(p.type for p in left.parameters) != sorted(p.type for p in right.parameters):
        return []
    lsec = _sections(left)
    lfixed = {(s, x) for s, x in lsec if x.predicate not in left_free}
    lfree = sorted(((s, x) for s, x in lsec if x.predicate in left_free), key=_key)
    found: set[PredMap] = set()
    for perm in itertools.permutations(left.parameters):
        if any(lp.type != rp.type for lp, rp in zip(perm, right.parameters)):
            continue
        mapping = {rp.name: lp.name for lp, rp in zip(perm, right.parameters)}
        rsec = [(s, _renamed(x, mapping)) for s, x in _sections(right)]
        rfixed = {(s, x) for s, x in rsec if x.predicate not in right_free}
        if rfixed != lfixed:
            continue
        rfree = sorted(((s, x) for s, x in rsec if x.predicate in right_free), key=_key)
        if len(rfree) != len(lfree):
            continue
        got = _match_free(lfree, rfree, {})
        if got is not None:
            found.add(tuple(sorted((r, lname, o) for r, (lname, o) in got.items())))
    return sorted(found)


def _key(item: tuple[str, Literal]) -> tuple[str, tuple[object, ...]]:
    return item[0], item[1].sort_key()


def equivalences(
    left_ops: dict[str, Operator],
    right_ops: dict[str, Operator],
    left_free: frozenset[str],
    right_free: frozenset[str],
) -> list[Equivalence]:
    """Operator pairs that coincide, each operator in at most one unambiguous pair.

    A pair counts only when its predicate map is unique and neither operator has another
    equivalent partner: two look-alike operators on one side (load a truck, load a plane)
    give no evidence about which is which.
    """
    pairs: dict[tuple[str, str], PredMap] = {}
    ambiguous: set[tuple[str, str]] = set()
    for ln, lop in sorted(left_ops.items()):
        if any(x.predicate == EQUALITY for x in lop.precondition):
            continue
        for rn, rop in sorted(right_ops.items()):
            maps = equivalence(lop, rop, left_free, right_free)
            if len(maps) == 1:
                pairs[(ln, rn)] = maps[0]
            elif maps:
                ambiguous.add((ln, rn))
    involved = list(pairs) + sorted(ambiguous)
    lcount = _count(ln for ln, _ in involved)
    rcount = _count(rn for _, rn in involved)
    return [
        Equivalence(ln, rn, pm)
        for (ln, rn), pm in sorted(pairs.items())
        if lcount[ln] == 1 and rcount[rn] == 1
    ]


def _count(names: Iterable[str]) -> dict[str, int]:
    out: dict[str, int] = {}
    for n in names:
        out[n] = out.get(n, 0) + 1
    return out
