"""Grounding accuracy: is a generated problem the gold problem, up to renaming of objects?

As Planetarium does for text-to-PDDL: objects are matched one to one (same type, same role in
the facts), then the initial states and goals are compared as sets of ground atoms.

- exact: some renaming makes the initial states and the goals equal;
- equivalent: some renaming makes the goals equal and the initial states equal on the
  predicates the goal depends on (the goal's predicates, and backwards through the domain:
  the preconditions of every operator that adds a predicate already relevant).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

from unidomain.pddl.model import Atom, Domain, Problem

MAX_TRIES = 20_000
"""Renamings tried at most before giving up (signatures make almost every match unique)."""


@dataclass(frozen=True)
class GroundingMatch:
    """How a generated problem compares with the gold one."""

    exact: bool
    equivalent: bool
    reason: str = ""

    def to_json(self) -> dict[str, object]:
        """`{"exact", "equivalent", "reason"}`."""
        return {"exact": self.exact, "equivalent": self.equivalent, "reason": self.reason}


def relevant_predicates(domain: Domain, goal_predicates: set[str]) -> set[str]:
    """The goal's predicates and, to a fixpoint, preconditions of operators adding relevant ones."""
    relevant = set(goal_predicates)
    changed = True
    while changed:
        changed = False
        for op in domain.operators.values():
            if any(a.predicate in relevant for a in op.add_effects):
                pre = {lit.predicate for lit in op.precondition}
                if not pre <= relevant:
                    relevant |= pre
                    changed = True
    return relevant


def _facts(problem: Problem, keep: set[str] | None) -> frozenset[Atom]:
    return frozenset(
        Atom(a.predicate, a.args) for a in problem.init if keep is None or a.predicate in keep
    )


def _goal(problem: Problem) -> frozenset[tuple[bool, Atom]]:
    return frozenset((g.positive, Atom(g.predicate, g.args)) for g in problem.goal)


def _signature(
    name: str, kind: str, init: frozenset[Atom], goal: frozenset[tuple[bool, Atom]]
) -> tuple[object, ...]:
    roles: Counter[tuple[str, str, int]] = Counter()
    for atom in init:
        for i, arg in enumerate(atom.args):
            if arg == name:
                roles[("init", atom.predicate, i)] += 1
    for positive, atom in goal:
        for i, arg in enumerate(atom.args):
            if arg == name:
                roles[("goal" if positive else "not", atom.predicate, i)] += 1
    return (kind, tuple(sorted(roles.items())))


def _rename_init(facts: frozenset[Atom], mapping: dict[str, str]) -> frozenset[Atom]:
    return frozenset(Atom(a.predicate, tuple(mapping.get(x, x) for x in a.args)) for a in facts)


def _rename_goal(
    goal: frozenset[tuple[bool, Atom]], mapping: dict[str, str]
) -> frozenset[tuple[bool, Atom]]:
    return frozenset(
        (p, Atom(a.predicate, tuple(mapping.get(x, x) for x in a.args))) for p, a in goal
    )


def _find_renaming(
    gen: Problem, gold: Problem, keep: set[str] | None
) -> tuple[dict[str, str] | None, str]:
    """A renaming of generated objects to gold objects making facts and goals equal."""
    g_init, o_init = _facts(gen, keep), _facts(gold, keep)
    g_goal, o_goal = _goal(gen), _goal(gold)
    used_gen = {x for a in g_init for x in a.args} | {x for _, a in g_goal for x in a.args}
    used_gold = {x for a in o_init for x in a.args} | {x for _, a in o_goal for x in a.args}
    groups: dict[tuple[object, ...], tuple[list[str], list[str]]] = {}
    for name in sorted(used_gen):
        sig = _signature(name, gen.objects.get(name, "?"), g_init, g_goal)
        groups.setdefault(sig, ([], []))[0].append(name)
    for name in sorted(used_gold):
        sig = _signature(name, gold.objects.get(name, "?"), o_init, o_goal)
        groups.setdefault(sig, ([], []))[1].append(name)
    if any(len(a) != len(b) for a, b in groups.values()):
        return None, "the objects play different roles (no one-to-one matching)"
    pairs = [(sorted(a, key=lambda n: (n not in b, n)), b) for a, b in groups.values()]
    tries = [0]

    def extend(i: int, mapping: dict[str, str]) -> dict[str, str] | None:
        if i == len(pairs):
            tries[0] += 1
            ok = _rename_init(g_init, mapping) == o_init and _rename_goal(g_goal, mapping) == o_goal
            return dict(mapping) if ok else None
        gens, golds = pairs[i]
        return assign(i, gens, golds, 0, set(), mapping)

    def assign(
        i: int, gens: list[str], golds: list[str], j: int, taken: set[str], mapping: dict[str, str]
    ) -> dict[str, str] | None:
        if j == len(gens):
            return extend(i + 1, mapping)
        order = sorted(golds, key=lambda n: (n != gens[j], n))  # same name first
        for target in order:
            if target in taken or tries[0] > MAX_TRIES:
                continue
            mapping[gens[j]] = target
            found = assign(i, gens, golds, j + 1, taken | {target}, mapping)
            if found is not None:
                return found
            del mapping[gens[j]]
        return None

    found = extend(0, {})
    if found is None:
        return None, "no renaming makes the facts and goals equal"
    return found, ""


def compare_problems(domain: Domain, generated: Problem, gold: Problem) -> GroundingMatch:
    """Exact and goal-equivalent match of a generated problem with the gold problem."""
    exact, why = _find_renaming(generated, gold, None)
    if exact is not None:
        return GroundingMatch(True, True)
    keep = relevant_predicates(domain, {g.predicate for g in gold.goal})
    equivalent, why_eq = _find_renaming(generated, gold, keep)
    if equivalent is not None:
        return GroundingMatch(
            False, True, f"initial states differ only on facts the goal does not need ({why})"
        )
    return GroundingMatch(False, False, why_eq)
