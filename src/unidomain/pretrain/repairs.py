"""Deterministic repairs of a learned domain: what code can infer is fixed before any model call.

Each repair is a warning diagnostic saying what it changed, so the refinement call (and the
trace) sees it; what is left after these repairs is what a model must fix.
"""

from __future__ import annotations

from dataclasses import replace

from unidomain.pddl.diagnostics import Diagnostic, Severity
from unidomain.pddl.model import (
    EQUALITY,
    OBJECT,
    Domain,
    Operator,
    Predicate,
    SourcePos,
    TypedName,
)


def _warn(code: str, message: str, pos: SourcePos | None) -> Diagnostic:
    return Diagnostic.at(Severity.WARNING, code, message, pos, "domain.pddl")


def _implied_types(domain: Domain, op: Operator, var: str) -> set[str]:
    """The declared types of the predicate arguments where `var` occurs in `op`."""
    seen: set[str] = set()
    for lit in op.literals():
        pred = domain.predicates.get(lit.predicate)
        if pred is None or pred.arity != len(lit.args):
            continue
        for arg, tp in zip(lit.args, pred.types):
            if arg == var:
                seen.add(tp)
    return seen


def declare_used_variables(domain: Domain) -> list[Diagnostic]:
    """Variables an action uses but does not list become parameters (typed from their use).

    A small model writes `(on ?b ?robot)` in an action whose parameters are `(?b ?p)`; the
    action cannot mean anything else than one more parameter.
    """
    notes: list[Diagnostic] = []
    for name, op in sorted(domain.operators.items()):
        declared = set(op.parameter_names)
        extra: list[TypedName] = []
        for lit in sorted(op.literals(), key=lambda x: x.sort_key()):
            for arg in lit.args:
                if not arg.startswith("?") or arg in declared or len(arg) < 2:
                    continue
                declared.add(arg)
                types = _implied_types(domain, op, arg) - {OBJECT}
                tp = types.pop() if len(types) == 1 else OBJECT
                extra.append(TypedName(arg, tp))
                typed = f" of type '{tp}'" if tp != OBJECT else ""
                notes.append(
                    _warn(
                        "repair-undeclared-parameter",
                        f"'{arg}' is used in action '{name}' but is not one of its parameters; "
                        f"added it as a parameter{typed}",
                        lit.pos or op.pos,
                    )
                )
        if extra:
            domain.operators[name] = replace(op, parameters=(*op.parameters, *extra))
    return notes


def declare_used_types(domain: Domain) -> list[Diagnostic]:
    """Types that parameters or predicates use but nobody declares become subtypes of object."""
    notes: list[Diagnostic] = []
    declared = domain.all_types()
    used: dict[str, SourcePos | None] = {}
    for pred in domain.predicates.values():
        for p in pred.params:
            used.setdefault(p.type, p.pos or pred.pos)
    for op in domain.operators.values():
        for p in op.parameters:
            used.setdefault(p.type, p.pos or op.pos)
    for tp in sorted(set(used) - declared):
        domain.types[tp] = OBJECT
        notes.append(
            _warn(
                "repair-undeclared-type",
                f"type '{tp}' is used but not declared; declared '{tp} - object'",
                used[tp],
            )
        )
    return notes


def declare_used_predicates(domain: Domain) -> list[Diagnostic]:
    """Predicates an action uses but nobody declares are declared with the arity used."""
    notes: list[Diagnostic] = []
    for op in sorted(domain.operators.values(), key=lambda o: o.name):
        types = {p.name: p.type for p in op.parameters}
        for lit in sorted(op.literals(), key=lambda x: x.sort_key()):
            if lit.predicate == EQUALITY or lit.predicate in domain.predicates:
                continue
            params = tuple(
                TypedName(f"?x{k}", types.get(a, domain.constants.get(a, OBJECT)))
                for k, a in enumerate(lit.args)
            )
            domain.predicates[lit.predicate] = Predicate(lit.predicate, params, lit.pos)
            notes.append(
                _warn(
                    "undeclared-predicate",
                    f"predicate '{lit.predicate}' used in action '{op.name}' but not declared; "
                    f"declared with arity {len(params)}",
                    lit.pos,
                )
            )
    return notes


def complete_requirements(domain: Domain) -> None:
    """The requirements the domain's constructs need (typing, negative preconditions, =)."""
    reqs = set(domain.requirements) | {":strips"}
    if domain.types or any(
        p.type != OBJECT for op in domain.operators.values() for p in op.parameters
    ):
        reqs.add(":typing")
    if any(not lit.positive for op in domain.operators.values() for lit in op.precondition):
        reqs.add(":negative-preconditions")
    if any(lit.predicate == EQUALITY for op in domain.operators.values() for lit in op.literals()):
        reqs.add(":equality")
    domain.requirements = frozenset(reqs)


def repair_domain(domain: Domain) -> list[Diagnostic]:
    """Every deterministic repair, in place; the warnings say what changed."""
    notes = declare_used_predicates(domain)
    notes += declare_used_variables(domain)
    notes += declare_used_types(domain)
    complete_requirements(domain)
    return notes
