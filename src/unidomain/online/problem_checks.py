"""Checks of a grounded problem between the passes (ours, no model call), as diagnostics."""

from __future__ import annotations

import dataclasses
import re

from unidomain.pddl.checks import check_problem
from unidomain.pddl.diagnostics import Diagnostic, Severity, sort_diagnostics
from unidomain.pddl.model import EQUALITY, OBJECT, Atom, Domain, Literal, Operator, Problem
from unidomain.pddl.problem_repair import object_uses, plain_objects

_TOKENS = re.compile(r"[_\-\s]+")


def _is_hand_name(name: str, arity: int) -> bool:
    """Whether a predicate name speaks of the hand or gripper (or, nullary, of being free)."""
    tokens = [t for t in _TOKENS.split(name.lower()) if t]
    if any(t.startswith(("hand", "gripper")) or t in ("arm", "robot") for t in tokens):
        return True
    return arity == 0 and any(t in ("free", "empty") for t in tokens)


def _error(code: str, message: str, file: str | None) -> Diagnostic:
    return Diagnostic(Severity.ERROR, code, message, file)


def _untyped_objects(domain: Domain, problem: Problem, file: str | None) -> list[Diagnostic]:
    if not domain.types:
        return []
    atoms = [*problem.init, *(lit.atom for lit in problem.goal)]
    plain = plain_objects(object_uses(domain, atoms))
    return [
        _error(
            "untyped-object",
            f"object '{name}' has no type; the domain's types are "
            f"{', '.join(sorted(domain.types))}",
            file,
        )
        for name, tp in sorted(problem.objects.items())
        if tp == OBJECT and name not in domain.constants and name not in plain
    ]


def _goal_already_true(problem: Problem, file: str | None) -> list[Diagnostic]:
    goal = [lit for lit in problem.goal if lit.predicate != EQUALITY]
    if not goal:
        return [_error("empty-goal", "the goal is empty: nothing to do", file)]
    if all((lit.atom in problem.init) == lit.positive for lit in goal):
        return [
            _error(
                "goal-already-true",
                "every goal fact already holds in the initial state: the goal must say what "
                "the instruction asks to change",
                file,
            )
        ]
    return []


def _types_fit(
    domain: Domain, op: Operator, atom: Atom, lit: Literal, objects: dict[str, str]
) -> bool:
    """Whether `lit` of `op` could be grounded to `atom` given the objects' types."""
    params = dict((p.name, p.type) for p in op.parameters)
    binding: dict[str, str] = {}
    for term, obj in zip(lit.args, atom.args):
        if term.startswith("?"):
            if binding.setdefault(term, obj) != obj:
                return False
            have = objects.get(obj, domain.constants.get(obj, OBJECT))
            if not domain.is_subtype(have, params.get(term, OBJECT)):
                return False
        elif term != obj:
            return False
    return True


def _achievers(domain: Domain, lit: Literal, objects: dict[str, str]) -> list[str]:
    """Operators with an effect that makes `lit` true for these objects."""
    found = []
    for op in sorted(domain.operators.values(), key=lambda o: o.name):
        for eff in op.effect:
            if (
                eff.positive == lit.positive
                and eff.predicate == lit.predicate
                and len(eff.args) == len(lit.args)
                and _types_fit(domain, op, lit.atom, eff, objects)
            ):
                found.append(op.name)
                break
    return found


def _unreachable_goals(domain: Domain, problem: Problem, file: str | None) -> list[Diagnostic]:
    objects = {**domain.constants, **problem.objects}
    out = []
    for lit in sorted(problem.goal, key=Literal.sort_key):
        if lit.predicate == EQUALITY or (lit.atom in problem.init) == lit.positive:
            continue
        if lit.predicate not in domain.predicates:
            continue  # reported by check_problem
        if not _achievers(domain, lit, objects):
            verb = "makes" if lit.positive else "deletes"
            out.append(
                _error(
                    "goal-unreachable",
                    f"goal {lit} does not hold initially and no action of the domain {verb} "
                    f"{lit.atom} for objects of these types",
                    file,
                )
            )
    return out


def hand_predicates(domain: Domain) -> list[str]:
    """Predicates that say the robot's hand is free: named so, and required by some action."""
    required = {
        lit.predicate for op in domain.operators.values() for lit in op.precondition if lit.positive
    }
    return sorted(
        n for n, p in domain.predicates.items() if n in required and _is_hand_name(n, p.arity)
    )


def _held_predicates(domain: Domain, hands: list[str]) -> set[str]:
    """Predicates made true by actions that take the hand (the 'holding' facts)."""
    held: set[str] = set()
    for op in domain.operators.values():
        if any(a.predicate in hands for a in op.del_effects):
            held |= {a.predicate for a in op.add_effects}
    return held


def _missing_hand(domain: Domain, problem: Problem, file: str | None) -> list[Diagnostic]:
    hands = hand_predicates(domain)
    if not hands:
        return []
    held = _held_predicates(domain, hands)
    if any(a.predicate in hands or a.predicate in held for a in problem.init):
        return []
    pred = domain.predicates[hands[0]]
    example = "(" + " ".join([pred.name, *(f"<{t}>" for t in pred.types)]) + ")"
    return [
        _error(
            "no-free-hand",
            f"the initial state says nothing about the robot's hand: add {example} when the "
            "hand is free (or the fact of what it holds)",
            file,
        )
    ]


def adopt_domain_name(problem: Problem, domain: Domain) -> tuple[Problem, list[Diagnostic]]:
    """The problem addressed to `domain` (models name domains freely); a warning if renamed."""
    if problem.domain_name == domain.name:
        return problem, []
    file = problem.pos.file if problem.pos else None
    note = Diagnostic(
        Severity.WARNING,
        "repair-domain-name",
        f"the problem names domain '{problem.domain_name}'; it is read as a problem of "
        f"'{domain.name}'",
        file,
    )
    return dataclasses.replace(problem, domain_name=domain.name), [note]


def check_grounded(domain: Domain, problem: Problem) -> list[Diagnostic]:
    """Every check between passes: declarations, types, arity, goal, reachability, free hand."""
    file = problem.pos.file if problem.pos else None
    diags = list(check_problem(domain, problem))
    diags += _untyped_objects(domain, problem, file)
    diags += _goal_already_true(problem, file)
    diags += _unreachable_goals(domain, problem, file)
    diags += _missing_hand(domain, problem, file)
    return sort_diagnostics(diags)
