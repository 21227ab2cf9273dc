"""What a grounding repair call is told: the root cause first, and for each error what to write."""

from __future__ import annotations

import re

from unidomain.pddl.diagnostics import Diagnostic
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.problem_repair import name_key
from unidomain.pddl.relaxed import unreached_goals
from unidomain.pddl.writer import predicate_text

# Errors in the order of cause to consequence: a problem that cannot be read makes every later
# check meaningless; an undeclared or untyped object makes goals look unreachable.
_CAUSE_ORDER = (
    "no-problem",
    "cut-off",
    "json-syntax",
    "json-shape",
    "syntax",
    "undefined-predicate",
    "arity-mismatch",
    "undefined-type",
    "untyped-object",
    "undefined-object",
    "duplicate-object",
    "type-mismatch",
    "contradictory-init",
    "empty-goal",
    "goal-already-true",
    "no-free-hand",
    "goal-unreachable",
)
_RANK = {code: i for i, code in enumerate(_CAUSE_ORDER)}
_QUOTED = re.compile(r"'([^']+)'")


def by_cause(diags: list[Diagnostic]) -> list[Diagnostic]:
    """The errors of `diags`, root causes first (stable within a kind)."""
    errors = [d for d in diags if d.is_error]
    return sorted(errors, key=lambda d: _RANK.get(d.code, len(_RANK)))


def root_cause(diags: list[Diagnostic]) -> Diagnostic | None:
    """The error that explains the others (e.g. untyped objects before unreachable goals)."""
    ranked = by_cause(diags)
    return ranked[0] if ranked else None


def _signature(domain: Domain, name: str) -> str:
    return predicate_text(domain.predicates[name], domain.typed)


def _achievable(domain: Domain) -> list[str]:
    made = sorted({e.predicate for op in domain.operators.values() for e in op.effect})
    return [_signature(domain, n) for n in made if n in domain.predicates]


def _close_predicates(domain: Domain, name: str) -> list[str]:
    """Declared predicates sharing a word with `name` (all of them when none does)."""
    words = set(name_key(name))
    close = [n for n in sorted(domain.predicates) if words & set(name_key(n))]
    return close or sorted(domain.predicates)


def hint(diag: Diagnostic, domain: Domain, problem: Problem | None) -> str:
    """What to write instead, concretely (empty when the message already says it)."""
    names = _QUOTED.findall(diag.message)
    if diag.code == "undefined-predicate" and names:
        options = "; ".join(_signature(domain, n) for n in _close_predicates(domain, names[0])[:6])
        return f"use a declared predicate instead, one of: {options}"
    if diag.code == "arity-mismatch" and names and names[0] in domain.predicates:
        return f"write it with its declared arguments: {_signature(domain, names[0])}"
    if diag.code == "undefined-object" and names:
        types = ", ".join(sorted(domain.types)) or "object"
        return f"declare '{names[0]}' in the objects with its type (one of: {types}), or drop it"
    if diag.code == "type-mismatch" and len(names) >= 3:
        return f"give '{names[0]}' the type '{names[2]}' (or a type below it)"
    if diag.code == "goal-unreachable":
        options = "; ".join(_achievable(domain)[:10])
        return f"write what the instruction asks with facts that actions make true: {options}"
    if diag.code == "goal-already-true":
        return "write as goal the facts the instruction changes, not facts that already hold"
    if diag.code == "untyped-object" and problem is not None and names:
        return f"write '{names[0]}' with a type, e.g. {names[0]} - <type>"
    return ""


def repair_details(diags: list[Diagnostic], domain: Domain, problem: Problem | None) -> list[str]:
    """One line per error, root causes first, each with what to write."""
    out = []
    for d in by_cause(diags):
        text = str(d)
        extra = hint(d, domain, problem)
        out.append(f"{text}. Fix: {extra}" if extra else text)
    return list(dict.fromkeys(out))


MAX_BLOCKERS = 4
"""Achievers listed at most per unreachable goal fact (the prompt stays short)."""


def unsolvable_details(domain: Domain, problem: Problem) -> list[str]:
    """Why no plan exists, as far as the delete relaxation tells: each goal fact that can never
    become true and what each of its actions lacks; else that the facts conflict together."""
    unreached = unreached_goals(domain, problem)
    if unreached is None:
        return [
            "check that the initial state matches the scene and the goal matches the instruction"
        ]
    if not unreached:
        return [
            "each goal fact can be reached alone but not all of them together: check that the "
            "initial state matches the scene and the goal matches the instruction"
        ]
    out = []
    for u in unreached:
        blocked = [b for b in u.blockers if b.missing][:MAX_BLOCKERS]
        if not u.blockers:
            out.append(
                f"goal {u.goal}: no action makes it true; write the goal with facts that "
                "actions make true"
            )
            continue
        reasons = "; ".join(str(b) for b in blocked) or "its actions' other conditions conflict"
        out.append(
            f"goal {u.goal} can never become true: {reasons}. Fix: add to the init the facts "
            "of the scene that are missing, or correct the goal"
        )
    return out
