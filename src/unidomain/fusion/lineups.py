"""Argument line-ups of two predicates: the orders in which one's arguments can read the other's."""

from __future__ import annotations

from collections.abc import Callable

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
