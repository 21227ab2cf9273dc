"""Delete-relaxed reachability: which ground atoms can ever become true from a problem's init.

Actions are applied ignoring their delete effects and their negative preconditions, so the set
found is an over-approximation of what any plan can reach: an atom outside it is unreachable
for certain. It explains an unsolvable problem in terms a model can act on (which goal fact,
and which missing fact blocks it), where the planner only says "unsolvable".
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from unidomain.pddl.model import EQUALITY, OBJECT, Atom, Domain, Literal, Operator, Problem

MAX_ATOMS = 200_000
"""Reachable atoms at most before giving up (a guard for very large problems)."""


@dataclass(frozen=True)
class Blocker:
    """One way to make a goal fact true, and the preconditions it can never meet."""

    action: str  # the action as a ground (or partly ground) call: "stack b3 b1"
    missing: tuple[Atom, ...]  # its positive preconditions outside the reachable set

    def __str__(self) -> str:
        needs = ", ".join(str(a) for a in self.missing)
        return f"({self.action}) needs {needs}, which no action can make true from this init"


@dataclass(frozen=True)
class Unreached:
    """A goal fact outside the relaxed reachable set, with what blocks each achiever."""

    goal: Literal
    blockers: tuple[Blocker, ...]


class _Grounder:
    """Bindings of an operator's parameters that satisfy its positive preconditions."""

    def __init__(self, domain: Domain, problem: Problem) -> None:
        self.domain = domain
        self.objects = {**domain.constants, **problem.objects}
        self.by_type: dict[str, list[str]] = {}

    def candidates(self, type_name: str) -> list[str]:
        """Objects of `type_name` (or below it), sorted."""
        if type_name not in self.by_type:
            self.by_type[type_name] = sorted(
                n for n, t in self.objects.items() if self.domain.is_subtype(t, type_name)
            )
        return self.by_type[type_name]

    def bindings(
        self, op: Operator, facts: dict[str, set[tuple[str, ...]]], fixed: dict[str, str]
    ) -> Iterator[dict[str, str]]:
        """Every binding extending `fixed` whose positive preconditions are all in `facts`."""
        types = {p.name: p.type for p in op.parameters}
        pre = sorted(
            (lit for lit in op.precondition if lit.positive and lit.predicate != EQUALITY),
            key=lambda lit: len(facts.get(lit.predicate, ())),
        )
        yield from self._match(pre, 0, dict(fixed), facts, types, op)

    def _match(
        self,
        pre: list[Literal],
        i: int,
        binding: dict[str, str],
        facts: dict[str, set[tuple[str, ...]]],
        types: dict[str, str],
        op: Operator,
    ) -> Iterator[dict[str, str]]:
        if i == len(pre):
            yield from self._rest(op, binding, types)
            return
        lit = pre[i]
        for args in sorted(facts.get(lit.predicate, ())):
            new = self.unify(lit.args, args, binding, types)
            if new is not None:
                yield from self._match(pre, i + 1, new, facts, types, op)

    def unify(
        self,
        terms: tuple[str, ...],
        args: tuple[str, ...],
        binding: dict[str, str],
        types: dict[str, str],
    ) -> dict[str, str] | None:
        """`binding` extended so that `terms` become `args` (types respected), or None."""
        if len(terms) != len(args):
            return None
        new = dict(binding)
        for term, obj in zip(terms, args):
            if not term.startswith("?"):
                if term != obj:
                    return None
            elif new.setdefault(term, obj) != obj or not self.domain.is_subtype(
                self.objects.get(obj, OBJECT), types.get(term, OBJECT)
            ):
                return None
        return new

    def _rest(
        self, op: Operator, binding: dict[str, str], types: dict[str, str]
    ) -> Iterator[dict[str, str]]:
        """Parameters no positive precondition binds range over their type's objects."""
        free = [p.name for p in op.parameters if p.name not in binding]
        if not free:
            yield binding
            return
        for obj in self.candidates(types.get(free[0], OBJECT)):
            yield from self._rest(op, {**binding, free[0]: obj}, types)


def _ground(atom: Atom, binding: dict[str, str]) -> Atom:
    return Atom(atom.predicate, tuple(binding.get(a, a) for a in atom.args))


def reachable(
    domain: Domain, problem: Problem, grounder: _Grounder | None = None
) -> frozenset[Atom] | None:
    """The atoms reachable under the delete relaxation (None past MAX_ATOMS)."""
    grounder = grounder or _Grounder(domain, problem)
    facts: dict[str, set[tuple[str, ...]]] = {}
    for atom in problem.init:
        facts.setdefault(atom.predicate, set()).add(atom.args)
    count = sum(len(v) for v in facts.values())
    ops = sorted(domain.operators.values(), key=lambda o: o.name)
    changed = True
    while changed:
        changed = False
        for op in ops:
            new: list[Atom] = []
            for binding in grounder.bindings(op, facts, {}):
                for atom in op.add_effects:
                    g = _ground(atom, binding)
                    if g.args not in facts.get(g.predicate, ()):
                        new.append(g)
            for g in new:
                bucket = facts.setdefault(g.predicate, set())
                if g.args not in bucket:
                    bucket.add(g.args)
                    count += 1
                    changed = True
            if count > MAX_ATOMS:
                return None
    return frozenset(Atom(p, args) for p, rows in facts.items() for args in rows)


def unreached_goals(domain: Domain, problem: Problem) -> list[Unreached] | None:
    """Positive goal facts outside the relaxed reachable set, each with its blockers (None when
    the problem is too large to tell)."""
    grounder = _Grounder(domain, problem)
    reach = reachable(domain, problem, grounder)
    if reach is None:
        return None
    out = []
    for lit in sorted(problem.goal, key=Literal.sort_key):
        if not lit.positive or lit.predicate == EQUALITY or lit.atom in reach:
            continue
        out.append(Unreached(lit, tuple(_blockers(domain, grounder, lit.atom, reach))))
    return out


def _blockers(
    domain: Domain, grounder: _Grounder, goal: Atom, reach: frozenset[Atom]
) -> Iterator[Blocker]:
    """For each action that adds `goal`, its preconditions (goal's arguments bound) outside
    the reachable set; a parameter the goal does not bind stays a variable."""
    for op in sorted(domain.operators.values(), key=lambda o: o.name):
        for add in sorted(op.add_effects, key=Atom.sort_key):
            if add.predicate != goal.predicate:
                continue
            types = {p.name: p.type for p in op.parameters}
            binding = grounder.unify(add.args, goal.args, {}, types)
            if binding is None:
                continue
            missing = tuple(
                sorted(
                    {
                        _ground(lit.atom, binding)
                        for lit in op.precondition
                        if lit.positive
                        and lit.predicate != EQUALITY
                        and not _can_hold(_ground(lit.atom, binding), reach)
                    },
                    key=Atom.sort_key,
                )
            )
            call = " ".join([op.name, *(binding.get(p.name, p.name) for p in op.parameters)])
            yield Blocker(call, missing)


def _can_hold(atom: Atom, reach: frozenset[Atom]) -> bool:
    """Whether some reachable atom matches `atom` (its variables match anything)."""
    if not any(a.startswith("?") for a in atom.args):
        return atom in reach
    return any(
        r.predicate == atom.predicate
        and len(r.args) == len(atom.args)
        and all(t.startswith("?") or t == a for t, a in zip(atom.args, r.args))
        for r in reach
    )
