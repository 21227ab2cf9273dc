"""Predicate roles in operators: who requires, adds and deletes each predicate, and opposites.

Two predicates that one operator adds and deletes against each other (same arguments) are
opposites in that domain (`open` adds `is_open` and deletes `is_closed`). Across domains, a
role profile — (operator verb, role) pairs — shows whether two predicates behave alike or
oppositely under the same skills; argument-position features show how their arguments line up.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from unidomain.domains.meta import DomainMeta, Skill
from unidomain.domains.normalize import name_key
from unidomain.domains.skills import verb_class
from unidomain.pddl.model import EQUALITY, Domain, Literal, Operator

PRE, PRE_NOT, ADD, DEL = "pre", "pre_not", "add", "del"
OPPOSITE_ROLE = {PRE: PRE_NOT, PRE_NOT: PRE, ADD: DEL, DEL: ADD}

Feature = tuple[str, ...]


@dataclass(frozen=True)
class PredicateRoles:
    """How one predicate is used by the operators of its domain."""

    profile: frozenset[tuple[str, str]] = frozenset()  # (verb class, role)
    positions: tuple[frozenset[Feature], ...] = ()  # per argument: co-occurrence features
    opposites: frozenset[str] = frozenset()  # predicates added/deleted against this one
    used: bool = False


def _role(lit: Literal, in_effect: bool) -> str:
    if in_effect:
        return ADD if lit.positive else DEL
    return PRE if lit.positive else PRE_NOT


def _skill_roles(skill: Skill | None) -> dict[str, str]:
    """Parameter -> its part in the operator's skill ("object", "target")."""
    out: dict[str, str] = {}
    if skill is not None:
        if skill.object:
            out[skill.object] = "object"
        if skill.target:
            out[skill.target] = "target"
    return out


def _tagged_literals(op: Operator) -> list[tuple[Literal, str]]:
    """The operator's literals (equality left out), each with its role."""
    tagged = [(lit, _role(lit, False)) for lit in op.precondition] + [
        (lit, _role(lit, True)) for lit in op.effect
    ]
    return [(lit, r) for lit, r in tagged if lit.predicate != EQUALITY]


@dataclass
class _RoleTables:
    """Roles of every declared predicate, filled operator by operator."""

    profile: dict[str, set[tuple[str, str]]]
    positions: dict[str, list[set[Feature]]]
    opposites: dict[str, set[str]]
    keys: dict[str, str]

    @classmethod
    def empty(cls, domain: Domain) -> _RoleTables:
        """No roles yet for the predicates of `domain`."""
        return cls(
            {n: set() for n in domain.predicates},
            {n: [set() for _ in p.params] for n, p in domain.predicates.items()},
            {n: set() for n in domain.predicates},
            {n: str(name_key(n)) for n in domain.predicates},
        )

    def add_uses(self, op: Operator, skill: Skill | None) -> None:
        """The roles `op` gives each predicate it mentions, and its arguments' company."""
        verb = verb_class(op.name)
        skill_role = _skill_roles(skill)
        tagged = _tagged_literals(op)
        by_term: dict[str, list[tuple[str, int, str]]] = {}
        for lit, role in tagged:
            for i, term in enumerate(lit.args):
                by_term.setdefault(term, []).append((lit.predicate, i, role))
        for lit, role in tagged:
            name = lit.predicate
            if name not in self.profile:
                continue
            self.profile[name].add((verb, role))
            slots = self.positions[name]
            for i, term in enumerate(lit.args[: len(slots)]):
                feats = slots[i]
                feats.add(("skill", verb, skill_role.get(term, "other"), role))
                for other, j, orole in by_term.get(term, []):
                    if other == name and j == i:
                        continue
                    feats.add(("with", role, self.keys.get(other, other), str(j), orole))

    def add_opposites(self, op: Operator) -> None:
        """Declared predicates `op` adds and deletes against each other (same arguments)."""
        adds = [lit for lit in op.effect if lit.positive]
        dels = [lit for lit in op.effect if not lit.positive]
        for a in adds:
            for d in dels:
                if (
                    a.predicate != d.predicate
                    and a.args == d.args
                    and a.predicate in self.opposites
                    and d.predicate in self.opposites
                ):
                    self.opposites[a.predicate].add(d.predicate)
                    self.opposites[d.predicate].add(a.predicate)

    def roles(self, name: str) -> PredicateRoles:
        """The finished roles of one predicate."""
        return PredicateRoles(
            frozenset(self.profile[name]),
            tuple(frozenset(s) for s in self.positions[name]),
            frozenset(self.opposites[name]),
            bool(self.profile[name]),
        )


def domain_roles(
    domain: Domain, skills: Mapping[str, Skill | None] | None = None
) -> dict[str, PredicateRoles]:
    """The roles of every declared predicate of `domain`."""
    skills = skills or {}
    tables = _RoleTables.empty(domain)
    for op in domain.operators.values():
        tables.add_uses(op, skills.get(op.name))
        tables.add_opposites(op)
    return {n: tables.roles(n) for n in domain.predicates}


def role_agreement(a: PredicateRoles, b: PredicateRoles) -> tuple[int, int]:
    """(agreements, conflicts) between two profiles.

    A conflict is a verb under which one predicate plays a role and the other the opposite
    role (one is added where the other is deleted), each role unique to its side.
    """
    return len(a.profile & b.profile), len(role_conflicts(a, b))


def role_conflicts(a: PredicateRoles, b: PredicateRoles) -> list[tuple[str, str]]:
    """The conflicts `role_agreement` counts, as (verb, the role `a` plays), sorted."""
    only_a, only_b = a.profile - b.profile, b.profile - a.profile
    return sorted((verb, role) for verb, role in only_a if (verb, OPPOSITE_ROLE[role]) in only_b)


def position_similarity(a: PredicateRoles, b: PredicateRoles, order: tuple[int, ...]) -> float:
    """How well argument i of `a` matches argument order[i] of `b` (mean Jaccard)."""
    if not a.positions or not b.positions:
        return 0.0
    total = 0.0
    for i, j in enumerate(order):
        fa, fb = a.positions[i], b.positions[j]
        union = fa | fb
        total += len(fa & fb) / len(union) if union else 0.0
    return total / len(order)


def operator_skills(meta: DomainMeta) -> dict[str, Skill | None]:
    """Each operator's skill annotation (None where it has none), by operator name."""
    return {n: info.skill for n, info in meta.operators.items()}
