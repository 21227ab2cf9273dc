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

from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass

from unidomain.fusion.lineups import orders_where
from unidomain.fusion.operators import extend_binding
from unidomain.pddl.model import EQUALITY, Literal, Operator

# Literal-by-literal search: at most this many steps per operator pair (beyond: ambiguous),
# and at most this many distinct predicate maps collected.
MAX_STEPS = 20000
MAX_MAPS = 8

# (right pred, left pred, order), sorted; shared predicates appear as (p, p, order)
PredMap = tuple[tuple[str, str, tuple[int, ...]], ...]


def is_plain(m: PredMap) -> bool:
    """Whether a map renames nothing and reorders nothing: the operators are equal as written."""
    return all(r == lname and o == tuple(range(len(o))) for r, lname, o in m)


@dataclass(frozen=True)
class Equivalence:
    """A left and a right operator that coincide, and the predicate pairs that needs."""

    left: str
    right: str
    maps: tuple[PredMap, ...]  # every predicate map under which they coincide (>= 1)

    @property
    def certain(self) -> PredMap:
        """The predicate pairs every map agrees on."""
        common = set(self.maps[0])
        for m in self.maps[1:]:
            common &= set(m)
        return tuple(sorted(common))

    def order_only(self) -> tuple[tuple[str, str, frozenset[tuple[int, ...]]], ...]:
        """When the maps pair the same predicates and differ only in argument orders, the
        pairs whose order varies, each with every order shown: two parameters the operators
        treat alike (two persons walking together) let a relation on them read either way,
        and any of those orders makes the operators coincide. Empty otherwise."""
        if len(self.maps) < 2:
            return ()
        pairs = {tuple((r, lname) for r, lname, _ in m) for m in self.maps}
        if len(pairs) != 1:
            return ()
        orders: dict[tuple[str, str], set[tuple[int, ...]]] = {}
        for m in self.maps:
            for r, lname, o in m:
                orders.setdefault((r, lname), set()).add(o)
        return tuple(
            (r, lname, frozenset(os)) for (r, lname), os in sorted(orders.items()) if len(os) > 1
        )


def _sections(op: Operator) -> list[tuple[str, Literal]]:
    return [("pre", x) for x in op.precondition] + [("eff", x) for x in op.effect]


@dataclass
class _Search:
    """Backtracking over right literals: each takes a distinct left literal, binding right
    parameters to left parameters (same type, one-to-one) and right free predicates to left
    free predicates (same arity, one argument order, one-to-one). A predicate both sides
    already share matches only itself, in one argument order per operator pair: an order other
    than the identity says the earlier merge lined its arguments up wrongly."""

    left: list[tuple[str, Literal]]
    right: list[tuple[str, Literal]]
    left_free: frozenset[str]
    right_free: frozenset[str]
    ltypes: dict[str, str]
    rtypes: dict[str, str]
    found: set[PredMap]
    steps: int = 0

    def bind_args(
        self,
        largs: tuple[str, ...],
        rargs: tuple[str, ...],
        order: tuple[int, ...],
        params: dict[str, str],
    ) -> dict[str, str] | None:
        """`params` extended so that right args reordered by `order` become `largs`, or None."""
        pairs = ((rargs[i], largs[k]) for k, i in enumerate(order))
        return extend_binding(pairs, params, self.rtypes, self.ltypes, str.__eq__)

    def orders(
        self, rlit: Literal, llit: Literal, preds: dict[str, tuple[str, tuple[int, ...]]]
    ) -> list[tuple[int, ...]]:
        """Argument orders under which `rlit` may become `llit`, given the predicates bound."""
        n = len(rlit.args)
        if EQUALITY in (rlit.predicate, llit.predicate):
            # built in and symmetric: (= ?a ?b) is (= ?b ?a), and it is never renamed
            return [(0, 1), (1, 0)] if rlit.predicate == llit.predicate and n == 2 else []
        fixed = rlit.predicate not in self.right_free
        if fixed != (llit.predicate not in self.left_free):
            return []
        if fixed and llit.predicate != rlit.predicate:
            return []
        known = preds.get(rlit.predicate)
        if known is not None:
            return [known[1]] if known[0] == llit.predicate else []
        if not fixed and llit.predicate in {v[0] for v in preds.values()}:
            return []

        # parameters of different types never meet (bind_args refuses those orders anyway;
        # pruning them here lets any arity be tried)
        def fits(k: int, i: int) -> bool:
            r, x = rlit.args[i], llit.args[k]
            return r not in self.rtypes or x not in self.ltypes or self.rtypes[r] == self.ltypes[x]

        return orders_where(n, fits)

    def run(
        self,
        i: int,
        used: frozenset[int],
        params: dict[str, str],
        preds: dict[str, tuple[str, tuple[int, ...]]],
    ) -> None:
        """Extend a partial match from right literal `i` on; complete maps go into `found`."""
        if len(self.found) >= MAX_MAPS or self.steps > MAX_STEPS:
            return
        self.steps += 1
        if i == len(self.right):
            self.found.add(tuple(sorted((r, lname, o) for r, (lname, o) in preds.items())))
            return
        sec, rlit = self.right[i]
        for j, (lsec, llit) in enumerate(self.left):
            if j in used or lsec != sec or llit.positive != rlit.positive:
                continue
            if len(llit.args) != len(rlit.args):
                continue
            for order in self.orders(rlit, llit, preds):
                bound = self.bind_args(llit.args, rlit.args, order, params)
                if bound is None:
                    continue
                np = preds
                if rlit.predicate not in preds and rlit.predicate != EQUALITY:
                    np = {**preds, rlit.predicate: (llit.predicate, order)}
                self.run(i + 1, used | {j}, bound, np)


def equivalence(
    left: Operator, right: Operator, left_free: frozenset[str], right_free: frozenset[str]
) -> list[PredMap]:
    """The distinct predicate maps under which `right` is `left` (empty: not equivalent, or
    the search gave up after MAX_STEPS steps)."""
    if len(left.parameters) != len(right.parameters):
        return []
    if len(left.precondition) != len(right.precondition) or len(left.effect) != len(right.effect):
        return []
    if sorted(p.type for p in left.parameters) != sorted(p.type for p in right.parameters):
        return []
    rsec = sorted(_sections(right), key=lambda x: (x[1].predicate in right_free, _key(x)))
    search = _Search(
        _sections(left),
        rsec,
        left_free,
        right_free,
        {p.name: p.type for p in left.parameters},
        {p.name: p.type for p in right.parameters},
        set(),
    )
    search.run(0, frozenset(), {}, {})
    if search.steps > MAX_STEPS:
        return []
    return sorted(search.found)


def _key(item: tuple[str, Literal]) -> tuple[str, tuple[object, ...]]:
    return item[0], item[1].sort_key()


def equivalences(
    left_ops: dict[str, Operator],
    right_ops: dict[str, Operator],
    left_free: frozenset[str],
    right_free: frozenset[str],
    affinity: Callable[[str, str], int] | None = None,
    ask: Callable[[list[tuple[str, str]]], set[tuple[str, str]]] | None = None,
) -> list[Equivalence]:
    """Operator pairs that coincide, each operator in at most one unambiguous pair.

    A pair counts only when neither operator has another equivalent partner: two look-alike
    operators on one side (load a truck, load a plane) give no evidence about which is which.
    Given `affinity` (how alike two operator names are: higher is closer, 0 unrelated), an
    operator with several partners keeps the one whose name is closer than every rival's,
    when it is related at all: `paint_up` finds `paint_up`, not its mirror `paint_down`.
    Given `ask` (a second opinion: the pairs it takes for one action), the pairs still
    ambiguous are put to it, and those it accepts count when they pair off one to one.
    """
    pairs: dict[tuple[str, str], tuple[PredMap, ...]] = {}
    for ln, lop in sorted(left_ops.items()):
        for rn, rop in sorted(right_ops.items()):
            maps = equivalence(lop, rop, left_free, right_free)
            if maps:
                pairs[(ln, rn)] = tuple(maps)
    lpart: dict[str, list[str]] = {}
    rpart: dict[str, list[str]] = {}
    for ln, rn in pairs:
        lpart.setdefault(ln, []).append(rn)
        rpart.setdefault(rn, []).append(ln)

    def unambiguous(ln: str, rn: str) -> bool:
        if len(lpart[ln]) == 1 and len(rpart[rn]) == 1:
            return True
        if affinity is None:
            return False
        best = affinity(ln, rn)
        return (
            best > 0
            and all(affinity(ln, x) < best for x in lpart[ln] if x != rn)
            and all(affinity(y, rn) < best for y in rpart[rn] if y != ln)
        )

    kept = sorted(k for k in pairs if unambiguous(*k))
    if ask is not None:
        taken_l, taken_r = {ln for ln, _ in kept}, {rn for _, rn in kept}
        open_pairs = [
            (ln, rn) for ln, rn in sorted(pairs) if ln not in taken_l and rn not in taken_r
        ]
        accepted = ask(open_pairs) if open_pairs else set()
        lcount = Counter(ln for ln, _ in accepted)
        rcount = Counter(rn for _, rn in accepted)
        kept = sorted([*kept, *(k for k in accepted if lcount[k[0]] == rcount[k[1]] == 1)])
    return [Equivalence(ln, rn, pairs[(ln, rn)]) for ln, rn in kept]
