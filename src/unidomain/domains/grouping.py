"""Predicate groups (category / state / spatial / affordance): offline heuristic, LLM optional."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol

from unidomain.domains.normalize import name_key, raw_tokens
from unidomain.domains.words import SPATIAL_CONCEPTS
from unidomain.pddl.model import Domain, Predicate

_AFFORDANCE_SUFFIXES = ("able", "ible")
# Words that merely end like an affordance (`on_table`, `ontable` are spatial relations).
_NOT_AFFORDANCES = ("table", "tables", "cable", "cables", "vegetable", "vegetables", "stable")


class Grouper(Protocol):
    """Assigns each predicate of a domain to a group."""

    def groups(self, domain: Domain) -> dict[str, str]:
        """predicate name -> group."""
        ...


def changed_predicates(domain: Domain) -> set[str]:
    """Predicates some operator adds or deletes (the others are static)."""
    return {lit.predicate for op in domain.operators.values() for lit in op.effect}


def heuristic_group(pred: Predicate, fluent: bool) -> str:
    """The group of a predicate from its name, arity and whether any operator changes it."""
    words = raw_tokens(pred.name)
    key = name_key(pred.name)
    if any(
        w.endswith(_AFFORDANCE_SUFFIXES) and not w.endswith(_NOT_AFFORDANCES) for w in words
    ) or (words and words[0] == "can"):
        return "affordance"
    if key.concepts & SPATIAL_CONCEPTS and (pred.arity >= 2 or fluent):
        return "spatial"
    if pred.arity == 1 and not fluent:
        return "category"
    return "state"


class HeuristicGrouper:
    """The offline grouping: name patterns, arity and fluency."""

    def groups(self, domain: Domain) -> dict[str, str]:
        """predicate name -> group."""
        fluents = changed_predicates(domain)
        return {n: heuristic_group(p, n in fluents) for n, p in sorted(domain.predicates.items())}


def majority_group(groups: Mapping[str, int]) -> str | None:
    """The most frequent group (ties broken by the fixed group order)."""
    if not groups:
        return None
    order = {"spatial": 0, "state": 1, "affordance": 2, "category": 3}
    return min(groups, key=lambda g: (-groups[g], order.get(g, 9), g))
