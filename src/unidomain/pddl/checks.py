"""Semantic checks of domains and problems, reported as structured diagnostics."""

from __future__ import annotations

from unidomain.pddl.diagnostics import Diagnostic, Severity, sort_diagnostics
from unidomain.pddl.model import (
    EQUALITY,
    OBJECT,
    Atom,
    Domain,
    Literal,
    Operator,
    Predicate,
    Problem,
    SourcePos,
)


class _Report:
    def __init__(self, file: str | None):
        self.file = file
        self.items: list[Diagnostic] = []

    def add(self, severity: Severity, code: str, message: str, pos: SourcePos | None) -> None:
        self.items.append(Diagnostic.at(severity, code, message, pos, self.file))

    def error(self, code: str, message: str, pos: SourcePos | None) -> None:
        self.add(Severity.ERROR, code, message, pos)

    def warn(self, code: str, message: str, pos: SourcePos | None) -> None:
        self.add(Severity.WARNING, code, message, pos)


def _file_of(pos: SourcePos | None) -> str | None:
    return pos.file if pos else None


def check_domain(domain: Domain) -> list[Diagnostic]:
    """Every problem we can find in a domain, without a problem file."""
    rep = _Report(_file_of(domain.pos))
    for tp, parent in sorted(domain.types.items()):
        if parent != OBJECT and parent not in domain.types:
            rep.warn(
                "implicit-type",
                f"type '{tp}' has parent '{parent}', which is not declared itself",
                domain.type_pos.get(tp),
            )
        cur, seen = tp, set()
        while cur in domain.types and cur not in seen:
            seen.add(cur)
            cur = domain.types[cur]
        if cur in seen and cur == tp:
            rep.error("type-cycle", f"type '{tp}' is its own ancestor", domain.type_pos.get(tp))
    declared = domain.all_types()
    for name, tp in sorted(domain.constants.items()):
        if tp not in declared:
            rep.error(
                "undefined-type",
                f"constant '{name}' has undeclared type '{tp}'",
                domain.constant_pos.get(name),
            )
    for pred in domain.predicates.values():
        for p in pred.params:
            if p.type not in declared:
                rep.error(
                    "undefined-type",
                    f"predicate '{pred.name}' parameter '{p.name}' has undeclared type '{p.type}'",
                    p.pos or pred.pos,
                )
    for op in domain.operators.values():
        _check_operator(domain, op, rep, declared)
    return sort_diagnostics(rep.items)


def _check_operator(domain: Domain, op: Operator, rep: _Report, declared: set[str]) -> None:
    params = {p.name: p.type for p in op.parameters}
    seen: set[str] = set()
    for p in op.parameters:
        if p.name in seen:
            rep.error("duplicate-parameter", f"parameter '{p.name}' of '{op.name}' repeated", p.pos)
        seen.add(p.name)
        if p.type not in declared:
            rep.error(
                "undefined-type",
                f"parameter '{p.name}' of '{op.name}' has undeclared type '{p.type}'",
                p.pos or op.pos,
            )
    used: set[str] = set()
    for lit in sorted(op.literals(), key=_lit_order):
        used.update(lit.args)
        _check_atom_terms(domain, op, lit.atom, params, rep)
    used |= _check_cost(domain, op, params, rep)
    for p in op.parameters:
        if p.name not in used:
            rep.warn(
                "unused-parameter",
                f"parameter '{p.name}' of '{op.name}' is never used",
                p.pos or op.pos,
            )
    _check_conflicts(op, rep)
    reason = _never_fires(domain, op, params)
    if reason:
        rep.warn("never-applicable", f"action '{op.name}' can never fire: {reason}", op.pos)


def _check_conflicts(op: Operator, rep: _Report) -> None:
    """A literal required both true and false, an atom both added and deleted."""
    pre_pos = {lit.atom for lit in op.precondition if lit.positive}
    pre_neg = {lit.atom for lit in op.precondition if not lit.positive}
    for atom in sorted(pre_pos & pre_neg, key=Atom.sort_key):
        rep.warn(
            "contradictory-precondition",
            f"precondition of '{op.name}' requires both {atom} and (not {atom}): "
            "the action can never fire",
            atom.pos or op.pos,
        )
    adds, dels = op.add_effects, op.del_effects
    for atom in sorted(adds & dels, key=Atom.sort_key):
        rep.warn(
            "add-delete-conflict",
            f"effect of '{op.name}' both adds and deletes {atom} (the add wins)",
            atom.pos or op.pos,
        )


def _check_cost(domain: Domain, op: Operator, params: dict[str, str], rep: _Report) -> set[str]:
    """Check a function-term action cost; returns the terms it uses."""
    cost_atom = op.cost if isinstance(op.cost, Atom) else None
    if cost_atom is None:
        return set()
    fn = domain.functions.get(cost_atom.predicate)
    if fn is None:
        rep.error(
            "undefined-function",
            f"cost function '{cost_atom.predicate}' of '{op.name}' is not declared",
            cost_atom.pos or op.pos,
        )
    elif fn.arity != len(cost_atom.args):
        rep.error(
            "arity-mismatch",
            f"cost function '{fn.name}' takes {fn.arity} arguments, '{op.name}' gives "
            f"{len(cost_atom.args)}",
            cost_atom.pos or op.pos,
        )
    for arg in cost_atom.args:
        if arg.startswith("?") and arg not in params:
            rep.error(
                "undeclared-parameter",
                f"'{arg}' in the cost of '{op.name}' is not a parameter",
                cost_atom.pos or op.pos,
            )
    return set(cost_atom.args)


def _lit_order(lit: Literal) -> tuple[int, int, tuple[str, tuple[str, ...], bool]]:
    pos = lit.pos
    return (pos.line if pos else 0, pos.column if pos else 0, lit.sort_key())


def _check_atom_terms(
    domain: Domain, op: Operator, atom: Atom, params: dict[str, str], rep: _Report
) -> None:
    pos = atom.pos or op.pos
    for arg in atom.args:
        if arg.startswith("?"):
            if arg not in params:
                rep.error(
                    "undeclared-parameter",
                    f"'{arg}' in {atom} of '{op.name}' is not a parameter of the action",
                    pos,
                )
        elif arg not in domain.constants:
            # Legal only if every problem declares it as an object; check_problem verifies that.
            rep.warn(
                "undefined-constant",
                f"'{arg}' in {atom} of '{op.name}' is neither a parameter nor a declared "
                "constant (each problem must declare it as an object)",
                pos,
            )
    if atom.predicate == EQUALITY:
        if len(atom.args) != 2:
            rep.error("arity-mismatch", f"'=' takes 2 arguments in '{op.name}'", pos)
        return
    pred = _declared(domain, atom, f"used in '{op.name}'", f"{atom} in '{op.name}'", pos, rep)
    if pred is None:
        return
    for arg, want in zip(atom.args, pred.types):
        have = params.get(arg) if arg.startswith("?") else domain.constants.get(arg)
        if have is None or want == OBJECT:
            continue
        if not (domain.is_subtype(have, want) or domain.is_subtype(want, have)):
            rep.warn(
                "type-mismatch",
                f"'{arg}' of type '{have}' cannot be a '{want}' as {pred.name} requires "
                f"(in {atom} of '{op.name}')",
                pos,
            )


def _declared(
    domain: Domain, atom: Atom, used: str, subject: str, pos: SourcePos | None, rep: _Report
) -> Predicate | None:
    """The declaration of `atom`'s predicate if it exists with the atom's arity; else report."""
    pred = domain.predicates.get(atom.predicate)
    if pred is None:
        rep.error(
            "undefined-predicate",
            f"predicate '{atom.predicate}' {used} is not declared in the domain",
            pos,
        )
        return None
    if pred.arity != len(atom.args):
        rep.error(
            "arity-mismatch",
            f"predicate '{pred.name}' takes {pred.arity} arguments, {subject} gives "
            f"{len(atom.args)}",
            pos,
        )
        return None
    return pred


def _never_fires(domain: Domain, op: Operator, params: dict[str, str]) -> str | None:
    """A reason why no grounding can satisfy the precondition, if there is an obvious one."""
    for lit in op.precondition:
        if lit.predicate != EQUALITY or len(lit.args) != 2:
            continue
        a, b = lit.args
        if lit.positive and a != b and not a.startswith("?") and not b.startswith("?"):
            return f"it requires distinct constants {a} and {b} to be equal"
        if not lit.positive and a == b:
            return f"it requires {a} to differ from itself"
        if lit.positive and a.startswith("?") and b.startswith("?"):
            ta, tb = params.get(a, OBJECT), params.get(b, OBJECT)
            if not (domain.is_subtype(ta, tb) or domain.is_subtype(tb, ta)):
                return f"it requires {a} - {ta} to equal {b} - {tb}, of unrelated types"
    pos = {lit.atom for lit in op.precondition if lit.positive}
    neg = {lit.atom for lit in op.precondition if not lit.positive}
    clash = pos & neg
    if clash:
        atom = min(clash, key=Atom.sort_key)
        return f"its precondition requires {atom} and its negation"
    return None


def check_problem(domain: Domain, problem: Problem) -> list[Diagnostic]:
    """Problems of a problem file with respect to its domain."""
    rep = _Report(_file_of(problem.pos))
    if problem.domain_name and problem.domain_name != domain.name:
        rep.error(
            "domain-name-mismatch",
            f"problem is for domain '{problem.domain_name}', the domain is '{domain.name}'",
            problem.pos,
        )
    objects = _check_objects(domain, problem, rep)
    for op in sorted(domain.operators.values(), key=lambda o: o.name):
        params = set(op.parameter_names)
        missing = sorted(
            {
                a
                for lit in op.literals()
                for a in lit.args
                if not a.startswith("?") and a not in params and a not in objects
            }
        )
        for name in missing:
            rep.error(
                "undefined-object",
                f"action '{op.name}' uses '{name}', which is neither a constant of the domain "
                "nor an object of this problem",
                problem.pos,
            )
    for atom in sorted(problem.init, key=Atom.sort_key):
        _check_ground(domain, atom, objects, "init", rep)
    for lit in sorted(problem.goal, key=Literal.sort_key):
        _check_ground(domain, lit.atom, objects, "goal", rep)
    _check_function_values(domain, problem, objects, rep)
    return sort_diagnostics(rep.items)


def _check_function_values(
    domain: Domain, problem: Problem, objects: dict[str, str], rep: _Report
) -> None:
    for fn in sorted(problem.function_values, key=Atom.sort_key):
        decl = domain.functions.get(fn.predicate)
        if decl is None:
            rep.error("undefined-function", f"function '{fn.predicate}' is not declared", fn.pos)
        elif decl.arity != len(fn.args):
            rep.error(
                "arity-mismatch", f"function '{decl.name}' takes {decl.arity} arguments", fn.pos
            )
        for arg in fn.args:
            if arg not in objects:
                rep.error("undefined-object", f"'{arg}' in {fn} is not an object", fn.pos)


def _check_objects(domain: Domain, problem: Problem, rep: _Report) -> dict[str, str]:
    """Types of the problem's objects; every name (constants too) with its type."""
    declared = domain.all_types()
    objects = dict(domain.constants)
    for name, tp in sorted(problem.objects.items()):
        if tp not in declared:
            rep.error(
                "undefined-type",
                f"object '{name}' has unknown type '{tp}'",
                problem.object_pos.get(name),
            )
        elif tp != OBJECT and tp not in domain.types:
            # The planner knows only declared types: a parent named in (:types a - p) alone
            # is not one (lenient reading declares it).
            rep.error(
                "undefined-type",
                f"object '{name}' has type '{tp}', which the domain names only as a parent "
                "type and never declares",
                problem.object_pos.get(name),
            )
        if name in domain.constants:
            rep.error(
                "duplicate-object",
                f"object '{name}' is also a constant of the domain (the planner refuses "
                "duplicate objects)",
                problem.object_pos.get(name),
            )
        objects[name] = tp
    return objects


def _check_ground(
    domain: Domain, atom: Atom, objects: dict[str, str], where: str, rep: _Report
) -> None:
    for arg in atom.args:
        if arg.startswith("?"):
            rep.error("syntax", f"variable '{arg}' in {where} fact {atom}", atom.pos)
        elif arg not in objects:
            rep.error(
                "undefined-object",
                f"'{arg}' in {where} fact {atom} is neither an object nor a constant",
                atom.pos,
            )
    if atom.predicate == EQUALITY:
        return
    pred = _declared(domain, atom, f"in {where}", f"{where} fact {atom}", atom.pos, rep)
    if pred is None:
        return
    for arg, want in zip(atom.args, pred.types):
        have = objects.get(arg)
        if have is not None and want != OBJECT and not domain.is_subtype(have, want):
            rep.warn(
                "type-mismatch",
                f"'{arg}' of type '{have}' is not a '{want}' as {pred.name} requires "
                f"({where} fact {atom})",
                atom.pos,
            )
