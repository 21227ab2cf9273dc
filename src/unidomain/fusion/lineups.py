"""Argument line-ups of one merged predicate across demonstrations, from equivalent operators.

A merge by name cannot tell how to line up the arguments of a predicate whose arguments share
one type (`(on ?a ?b)` written `(on ?b ?a)` by another demonstration): it keeps them as they
stand. Equivalent operators from other demonstrations later show the line-up: `stack` of one
demonstration equals `stack` of another once `(on ?x ?y)` of the second reads `(on ?y ?x)`.
This module solves those observations for one predicate: each demonstration gets the rewrite
that brings its atoms to the line-up of a reference group, or nothing when they contradict.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

Order = tuple[int, ...]
# At most this many argument orders are listed for one pair of predicates or atoms: with
# types, a predicate of five or six arguments has a handful (bag-barman's counters); untyped,
# the first ones in lexicographic order stand for the rest.
MAX_ORDERS = 120


def orders_where(n: int, fits: Callable[[int, int], bool], limit: int = MAX_ORDERS) -> list[Order]:
    """The argument orders p of n arguments (position k of one side reads position p[k] of
    the other) with fits(k, p[k]) at every k, in lexicographic order (identity first), at
    most `limit`; found by backtracking, so that types prune them at any arity."""
    out: list[Order] = []
    chosen: list[int] = []
    free = [True] * n

    def extend(k: int) -> None:
        if len(out) >= limit:
            return
        if k == n:
            out.append(tuple(chosen))
            return
        for j in range(n):
            if free[j] and fits(k, j):
                free[j] = False
                chosen.append(j)
                extend(k + 1)
                chosen.pop()
                free[j] = True

    extend(0)
    return out


def identity(n: int) -> Order:
    """The order that changes nothing."""
    return tuple(range(n))


def inverse(order: Order) -> Order:
    """The argument order that undoes `order`."""
    out = [0] * len(order)
    for i, j in enumerate(order):
        out[j] = i
    return tuple(out)


def then(first: Order, second: Order) -> Order:
    """Rewrite by `first` (new[k] = old[first[k]]), then by `second`, as one rewrite."""
    return tuple(first[second[j]] for j in range(len(first)))


@dataclass(frozen=True)
class Observation:
    """Operator `right` equals operator `left` once its atoms of the predicate are rewritten
    by `order` (new args[k] = old args[order[k]])."""

    left: str
    right: str
    order: Order


@dataclass(frozen=True)
class Rewrite:
    """Demonstrations (and their operators) whose atoms of the predicate get rewritten."""

    leaves: frozenset[str]
    operators: tuple[str, ...]
    order: Order


def line_up(
    arity: int,
    operator_leaves: dict[str, frozenset[str]],
    observations: Iterable[Observation],
) -> list[Rewrite] | None:
    """Rewrites that make every observation an identity, the largest group left as it is.

    `operator_leaves` maps each operator using the predicate to the demonstrations behind it
    (one operator is written once, so its demonstrations share one line-up). None when the
    observations contradict each other or nothing needs rewriting.
    """
    obs = [o for o in observations if o.left in operator_leaves and o.right in operator_leaves]
    if not any(o.order != identity(arity) for o in obs):
        return None
    edges: dict[str, list[tuple[str, Order]]] = {}

    def link(a: str, b: str, order: Order) -> None:
        # rewrite(b) = then(order, rewrite(a)); the way back uses the inverse
        edges.setdefault(a, []).append((b, order))
        edges.setdefault(b, []).append((a, inverse(order)))

    for name, leaves in sorted(operator_leaves.items()):
        for leaf in sorted(leaves):
            link(f"op:{name}", f"leaf:{leaf}", identity(arity))
    for o in obs:
        link(f"op:{o.left}", f"op:{o.right}", o.order)
    out: list[Rewrite] = []
    seen: set[str] = set()
    for start in sorted(edges):
        if start in seen:
            continue
        rewrite = {start: identity(arity)}
        stack = [start]
        while stack:
            node = stack.pop()
            for nxt, order in edges[node]:
                want = then(order, rewrite[node])
                if nxt not in rewrite:
                    rewrite[nxt] = want
                    stack.append(nxt)
                elif rewrite[nxt] != want:
                    return None
        seen |= set(rewrite)
        out += _relative_to_largest(arity, rewrite)
    return out or None


def _relative_to_largest(arity: int, rewrite: dict[str, Order]) -> list[Rewrite]:
    """One connected component's rewrites, relative to its group with the most demonstrations
    (ties: the smallest leaf name), which stays as it stands."""
    groups: dict[Order, set[str]] = {}
    for node, order in rewrite.items():
        groups.setdefault(order, set()).add(node)

    def size(order: Order) -> tuple[int, str]:
        leaves = sorted(n for n in groups[order] if n.startswith("leaf:"))
        return (-len(leaves), leaves[0] if leaves else "~")

    ref = min(groups, key=size)
    back = inverse(ref)
    out = []
    for order, nodes in sorted(groups.items()):
        relative = then(order, back)
        if order == ref or relative == identity(arity):
            continue
        out.append(
            Rewrite(
                frozenset(n[5:] for n in nodes if n.startswith("leaf:")),
                tuple(sorted(n[3:] for n in nodes if n.startswith("op:"))),
                relative,
            )
        )
    return out
