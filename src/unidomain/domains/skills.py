"""Skill annotations: which of the 16 primitive skills an operator means, with object and target.

The name heuristic reads the operator's name (`take_out_of_drawer` -> pick_up); the parameters
come from the operator's structure: the object of pick_up is the parameter that becomes held,
the object of put_down the one that stops being held, and so on.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Protocol

from unidomain.domains.meta import Skill
from unidomain.domains.normalize import name_key, raw_tokens, segment, stem
from unidomain.domains.words import table, words
from unidomain.pddl.model import Domain, Operator

# Checked in order (skill_verbs.toml): the first skill one of whose phrases is in the name wins.
_VERB_WORDS: tuple[tuple[str, tuple[tuple[str, ...], ...]], ...] = tuple(
    (row["skill"], tuple(tuple(phrase.split()) for phrase in row["phrases"]))
    for row in table("skill_verbs")["skills"]
)
_ROBOT_WORDS = words("robot_words")


@lru_cache(maxsize=1 << 14)
def verb_of(name: str) -> str | None:
    """The primitive skill an operator name means, or None (navigation, slicing, ...)."""
    raw = raw_tokens(name)
    found = _match_verb(raw)
    if found is None:
        # Run-together names (`pickup`, `putdown`, `turnon`): retry on their segmented words.
        pieces = [w for t in raw for w in segment(t)]
        if pieces != raw:
            found = _match_verb(pieces)
    return found


def _match_verb(raw: list[str]) -> str | None:
    words = [stem(t) for t in raw]
    for verb, patterns in _VERB_WORDS:
        for pattern in patterns:
            n = len(pattern)
            for i in range(len(words) - n + 1):
                window = tuple(words[i : i + n])
                if window == pattern or tuple(raw[i : i + n]) == pattern:
                    return verb
    return None


@lru_cache(maxsize=1 << 14)
def verb_class(name: str) -> str:
    """A coarse class of an operator name for role profiles: its skill, or its first word."""
    verb = verb_of(name)
    if verb is not None:
        return verb
    words = [stem(t) for t in raw_tokens(name)]
    return f"other:{words[0]}" if words else "other:"


def _is_robot(domain: Domain, type_name: str) -> bool:
    return any(t in _ROBOT_WORDS for tp in domain.supertypes(type_name) for t in raw_tokens(tp))


def _holds(pred: str) -> bool:
    return "hold" in name_key(pred).concepts


def annotate(op: Operator, domain: Domain) -> Skill | None:
    """The skill annotation of an operator by name heuristic and structure, or None."""
    verb = verb_of(op.name)
    if verb is None:
        return None
    params = [p.name for p in op.parameters if not _is_robot(domain, p.type)]
    if not params:
        return Skill(verb)
    held_pre = [
        a
        for lit in op.precondition
        if lit.positive and _holds(lit.predicate)
        for a in lit.args
        if a in params
    ]
    held_add = [
        a
        for lit in op.effect
        if lit.positive and _holds(lit.predicate)
        for a in lit.args
        if a in params
    ]
    changed = [
        a
        for lit in sorted(op.effect, key=lambda x: x.sort_key())
        for a in lit.args
        if a in params and not _holds(lit.predicate)
    ]
    if verb == "pick_up" and held_add:
        obj = held_add[0]
    elif held_pre:
        obj = held_pre[0]
    elif changed:
        obj = changed[0]
    else:
        obj = params[0]
    rest_changed = [a for a in changed if a != obj]
    rest = [a for a in params if a != obj]
    target = rest_changed[0] if rest_changed else (rest[0] if rest else None)
    return Skill(verb, obj, target)


class SkillAnnotator(Protocol):
    """Assigns each operator of a domain its skill annotation (None: none of the 16)."""

    def skills(self, domain: Domain) -> dict[str, Skill | None]:
        """operator name -> skill annotation."""
        ...


class HeuristicAnnotator:
    """The offline annotation: the operator's name and its structure."""

    def skills(self, domain: Domain) -> dict[str, Skill | None]:
        """operator name -> skill annotation."""
        return {n: annotate(op, domain) for n, op in sorted(domain.operators.items())}
