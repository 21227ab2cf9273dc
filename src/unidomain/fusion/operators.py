"""Operator merging: parameter alignment, union of preconditions and effects, contradictions.

After the predicates of two domains are merged, operators are rewritten to the shared names;
two operators judged the same become one whose precondition and effect are the unions of
theirs, after the right operator's parameters are renamed to the left's. A union that requires
or makes both `p` and `(not p)` is rejected and reported, never written.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable
from dataclasses import dataclass

from unidomain.domains.meta import OperatorInfo
from unidomain.pddl.model import EQUALITY, Atom, Literal, Operator, TypedName
from unidomain.pddl.names import unique_names

TypeRel = Callable[[str, str], str | None]  # more specific common type, or None if unrelated

# Exhaustive alignment above this many parameters is too slow; larger operators are aligned
# by a bounded search over their literals (under 1 ms a pair on the quality sets).
_EXHAUSTIVE_LIMIT = 4
_ALIGN_STEPS = 20000


@dataclass(frozen=True)
class Alignment:
    """Which left parameter each right parameter stands for (unaligned ones get fresh names)."""

    pairs: tuple[tuple[str, str], ...]  # (right param, left param), in right-parameter order
    shared: int  # literals the two operators have in common under this alignment

    def mapping(self) -> dict[str, str]:
        """right parameter -> left parameter (also its JSON form)."""
        return dict(self.pairs)


def _map_literal(lit: Literal, mapping: dict[str, str]) -> Literal:
    return Literal(
        Atom(lit.predicate, tuple(mapping.get(a, a) for a in lit.args), lit.atom.pos), lit.positive
    )


def _literal_set(op: Operator) -> set[tuple[str, Literal]]:
    return {("pre", x) for x in op.precondition} | {("eff", x) for x in op.effect}


def _score(left_lits: set[tuple[str, Literal]], right: Operator, mapping: dict[str, str]) -> int:
    mapped = {("pre", _map_literal(x, mapping)) for x in right.precondition} | {
        ("eff", _map_literal(x, mapping)) for x in right.effect
    }
    return len(left_lits & mapped)


def align(left: Operator, right: Operator, specific: TypeRel) -> Alignment:
    """The parameter alignment that makes the most literals coincide.

    Ties prefer more aligned parameters, then equal parameter names, then the first in
    parameter order, so the result is deterministic.
    """
    lparams = list(left.parameters)
    rparams = list(right.parameters)
    options: list[list[str | None]] = []
    for rp in rparams:
        opts: list[str | None] = [lp.name for lp in lparams if specific(lp.type, rp.type)]
        opts.sort(key=lambda n: (n != rp.name,))
        options.append([*opts, None])
    left_lits = _literal_set(left)
    best: tuple[tuple[int, int, int], tuple[tuple[str, str], ...]] | None = None

    def consider(choice: tuple[str | None, ...]) -> None:
        nonlocal best
        targets = [c for c in choice if c is not None]
        if len(targets) != len(set(targets)):
            return
        pairs = tuple((rp.name, c) for rp, c in zip(rparams, choice) if c is not None)
        mapping = dict(pairs)
        score = (
            _score(left_lits, right, full_mapping(mapping, left, right)),
            len(pairs),
            sum(1 for r, lname in pairs if r == lname),
        )
        if best is None or score > best[0]:
            best = (score, pairs)

    if len(rparams) <= _EXHAUSTIVE_LIMIT and len(lparams) <= _EXHAUSTIVE_LIMIT:
        for choice in itertools.product(*options):
            consider(choice)
    else:
        consider(tuple(_completed({}, rparams, options)))  # greedy, by position
        # the greedy choice pairs parameters by position, which for nine coordinates of two
        # types is a guess; the literal search below pairs them by the atoms they occur in
        bound = _literal_binding(left, right, specific)
        consider(tuple(_completed(bound, rparams, options)))
    assert best is not None
    pairs = best[1]
    return Alignment(pairs, _score(left_lits, right, full_mapping(dict(pairs), left, right)))


def _completed(
    bound: dict[str, str], rparams: list[TypedName], options: list[list[str | None]]
) -> list[str | None]:
    """A choice per right parameter: its binding, else the first free compatible option."""
    taken = set(bound.values())
    out: list[str | None] = []
    for rp, opts in zip(rparams, options):
        pick = bound.get(rp.name)
        if pick is None:
            pick = next((o for o in opts if o is not None and o not in taken), None)
            if pick is not None:
                taken.add(pick)
        out.append(pick)
    return out


def extend_binding(
    pairs: Iterable[tuple[str, str]],
    binding: dict[str, str],
    rtypes: dict[str, str],
    ltypes: dict[str, str],
    fits: Callable[[str, str], bool],
) -> dict[str, str] | None:
    """`binding` (right parameter -> left parameter, one to one) extended by the argument
    pairs (right, left), or None when they contradict it. Constants match only themselves;
    `fits(right type, left type)` says which types may meet."""
    out = dict(binding)
    used = set(out.values())
    for r, lname in pairs:
        if r not in rtypes or lname not in ltypes:
            if r != lname:
                return None
            continue
        if r in out:
            if out[r] != lname:
                return None
            continue
        if lname in used or not fits(rtypes[r], ltypes[lname]):
            return None
        out[r] = lname
        used.add(lname)
    return out


@dataclass
class _LiteralSearch:
    """Branch and bound over right literals, each matching a left literal of the same
    section, sign and predicate (binding right parameters to compatible left ones, one to
    one) or none; keeps the binding under which the most literals match."""

    todo: list[tuple[Literal, list[tuple[int, Literal]]]]  # right literal, numbered left ones
    ltypes: dict[str, str]
    rtypes: dict[str, str]
    specific: TypeRel
    best: tuple[int, dict[str, str]] = (-1, {})
    steps: int = 0

    def fits(self, rtype: str, ltype: str) -> bool:
        """Whether a right and a left parameter type may meet."""
        return self.specific(ltype, rtype) is not None

    def bind(self, rlit: Literal, llit: Literal, binding: dict[str, str]) -> dict[str, str] | None:
        """`binding` extended so that `rlit` becomes `llit`, or None."""
        pairs = zip(rlit.args, llit.args)
        return extend_binding(pairs, binding, self.rtypes, self.ltypes, self.fits)

    def run(self, i: int, used: frozenset[int], binding: dict[str, str], score: int) -> None:
        """Extend a partial binding from right literal `i` on."""
        self.steps += 1
        if score + len(self.todo) - i <= self.best[0] or self.steps > _ALIGN_STEPS:
            return
        if i == len(self.todo):
            self.best = (score, binding)
            return
        rlit, cands = self.todo[i]
        for k, llit in cands:
            if k not in used:
                bound = self.bind(rlit, llit, binding)
                if bound is not None:
                    self.run(i + 1, used | {k}, bound, score + 1)
        self.run(i + 1, used, binding, score)


def _literal_binding(left: Operator, right: Operator, specific: TypeRel) -> dict[str, str]:
    """Right parameter -> left parameter making the most literals coincide (the most
    constrained right literals first; the best found within _ALIGN_STEPS steps)."""
    by_key: dict[tuple[str, bool, str, int], list[tuple[int, Literal]]] = {}
    lefts = sorted(_literal_set(left), key=lambda x: (x[0], x[1].sort_key()))
    for k, (sec, lit) in enumerate(lefts):
        by_key.setdefault((sec, lit.positive, lit.predicate, len(lit.args)), []).append((k, lit))
    todo = []
    for sec, lit in sorted(_literal_set(right), key=lambda x: (x[0], x[1].sort_key())):
        cands = by_key.get((sec, lit.positive, lit.predicate, len(lit.args)), [])
        if cands:
            todo.append((lit, cands))
    todo.sort(key=lambda t: len(t[1]))
    search = _LiteralSearch(
        todo,
        {p.name: p.type for p in left.parameters},
        {p.name: p.type for p in right.parameters},
        specific,
    )
    search.run(0, frozenset(), {}, 0)
    return search.best[1]


def full_mapping(mapping: dict[str, str], left: Operator, right: Operator) -> dict[str, str]:
    """`mapping` plus fresh names for unaligned right parameters that clash with left names."""
    taken = set(left.parameter_names) | set(mapping.values())
    fresh = [(p.name, p.name) for p in right.parameters if p.name not in mapping]
    return {**mapping, **unique_names(fresh, taken)}


def mapped(right: Operator, alignment: Alignment, left: Operator) -> Operator:
    """The right operator with its parameters renamed to the left's (fresh names for the rest)."""
    mapping = full_mapping(alignment.mapping(), left, right)
    params = tuple(TypedName(mapping[p.name], p.type) for p in right.parameters)
    cost = right.cost
    if isinstance(cost, Atom):
        cost = Atom(cost.predicate, tuple(mapping.get(a, a) for a in cost.args))
    return Operator(
        right.name,
        params,
        frozenset(_map_literal(x, mapping) for x in right.precondition),
        frozenset(_map_literal(x, mapping) for x in right.effect),
        cost,
    )


def contradictions(op: Operator) -> list[str]:
    """Why an operator contradicts itself: requires p and (not p), or adds and deletes p."""
    out: list[str] = []
    pos = {x.atom for x in op.precondition if x.positive}
    neg = {x.atom for x in op.precondition if not x.positive}
    for atom in sorted(pos & neg, key=Atom.sort_key):
        out.append(f"precondition requires {atom} and (not {atom})")
    for atom in sorted(op.add_effects & op.del_effects, key=Atom.sort_key):
        out.append(f"effect adds and deletes {atom}")
    return out


def union(
    left: Operator,
    right_mapped: Operator,
    name: str,
    specific: TypeRel,
) -> tuple[Operator, list[str]]:
    """The merged operator and the contradictions the union introduces (empty when it is sound).

    Contradictions already present in one of the inputs are not blamed on the union.
    """
    types = {p.name: p.type for p in right_mapped.parameters}
    params: list[TypedName] = []
    for p in left.parameters:
        other = types.get(p.name)
        tp = p.type if other is None else (specific(p.type, other) or p.type)
        params.append(TypedName(p.name, tp))
    known = {p.name for p in params}
    params += [p for p in right_mapped.parameters if p.name not in known]
    cost = left.cost if left.cost is not None else right_mapped.cost
    if isinstance(left.cost, int) and isinstance(right_mapped.cost, int):
        cost = max(left.cost, right_mapped.cost)
    merged = Operator(
        name,
        tuple(params),
        left.precondition | _new_equalities(left.precondition, right_mapped.precondition),
        left.effect | right_mapped.effect,
        cost,
    )
    before = set(contradictions(left)) | set(contradictions(right_mapped))
    flaws = [c for c in contradictions(merged) if c not in before]
    return merged, flaws


def _new_equalities(left: frozenset[Literal], right: frozenset[Literal]) -> frozenset[Literal]:
    """`right` without the equalities `left` states turned around ((= ?b ?a) is (= ?a ?b))."""

    def swapped(x: Literal) -> Literal:
        return Literal(Atom(EQUALITY, (x.atom.args[1], x.atom.args[0])), x.positive)

    return frozenset(
        x
        for x in right
        if x.predicate != EQUALITY or len(x.atom.args) != 2 or swapped(x) not in left
    )


def merged_operator_info(
    left: OperatorInfo | None, right: OperatorInfo | None, mapping: dict[str, str]
) -> OperatorInfo:
    """The metadata of two merged operators: both sources, the left skill annotation, else the
    right one with its parameters renamed by `mapping` (right parameter -> merged one)."""
    skill = (
        left.skill
        if left and left.skill
        else (right.skill.renamed(mapping) if right and right.skill else None)
    )
    return OperatorInfo(
        skill, sorted({*(left.sources if left else []), *(right.sources if right else [])})
    )


def effects_refusal(left: Operator, right_aligned: Operator, certain: bool) -> str | None:
    """Why two aligned operators a judge would merge stay two, or None: their effects differ
    (effects that only contain each other are two actions: pouring into a clean or into a used
    shaker), or, for a merge the judge is not certain of, only their effects coincide while
    their preconditions differ (moving up or down one grid)."""
    if left.effect != right_aligned.effect:
        return "effects differ"
    if not certain and left.precondition != right_aligned.precondition:
        return "preconditions differ and the skills do not confirm"
    return None
