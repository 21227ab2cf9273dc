"""Canonical PDDL writer: sorted sections, stable indentation, byte-identical on rewrite."""

from __future__ import annotations

from collections.abc import Iterable

from unidomain.pddl.model import (
    OBJECT,
    TOTAL_COST,
    Atom,
    Cost,
    Domain,
    Literal,
    Operator,
    Plan,
    Predicate,
    Problem,
    TypedName,
)

INDENT = "  "


def typed_names(names: Iterable[TypedName], typed: bool = True) -> str:
    """`?a ?b - t ?c` with consecutive equal types grouped.

    A trailing `object` group is left implicit; one in the middle is written out, since
    untyped names before a `- t` would otherwise take type `t`.
    """
    groups: list[tuple[str, list[str]]] = []
    for tn in names:
        tp = tn.type if typed else OBJECT
        if groups and groups[-1][0] == tp:
            groups[-1][1].append(tn.name)
        else:
            groups.append((tp, [tn.name]))
    parts: list[str] = []
    for k, (tp, group) in enumerate(groups):
        parts.extend(group)
        if tp != OBJECT or k < len(groups) - 1:
            parts.extend(["-", tp])
    return " ".join(parts)


def _grouped_by_type(mapping: dict[str, str], typed: bool) -> list[str]:
    """Lines `a b - t`, one per type, types and names sorted; untyped names come last."""
    by_type: dict[str, list[str]] = {}
    for name, tp in mapping.items():
        by_type.setdefault(tp if typed else OBJECT, []).append(name)
    lines = []
    for tp in sorted(by_type, key=lambda t: (t == OBJECT, t)):
        names = " ".join(sorted(by_type[tp]))
        lines.append(names if tp == OBJECT else f"{names} - {tp}")
    return lines


def atom_text(atom: Atom) -> str:
    """`(p a b)`."""
    return str(atom)


def literal_text(lit: Literal) -> str:
    """`(p a)` or `(not (p a))`."""
    return str(lit)


def sorted_literals(lits: Iterable[Literal]) -> list[Literal]:
    """Literals in canonical order."""
    return sorted(lits, key=Literal.sort_key)


def cost_text(cost: Cost) -> str:
    """The `(increase (total-cost) ...)` effect for an action cost."""
    amount = str(cost) if isinstance(cost, int) else atom_text(cost)
    return f"(increase ({TOTAL_COST}) {amount})"


def _conjunction(lines: list[str], depth: int) -> str:
    if not lines:
        return "(and)"
    pad = INDENT * (depth + 1)
    return "(and\n" + "\n".join(pad + line for line in lines) + ")"


def predicate_text(pred: Predicate, typed: bool) -> str:
    """`(name ?x - t)`."""
    params = typed_names(pred.params, typed)
    return f"({pred.name}{' ' + params if params else ''})"


def operator_text(op: Operator, typed: bool = True) -> str:
    """One `(:action ...)` block, canonical."""
    lines = [f"{INDENT}(:action {op.name}"]
    lines.append(f"{INDENT * 2}:parameters ({typed_names(op.parameters, typed)})")
    if op.precondition:
        pre = [literal_text(x) for x in sorted_literals(op.precondition)]
        lines.append(f"{INDENT * 2}:precondition {_conjunction(pre, 2)}")
    eff = [literal_text(x) for x in sorted_literals(op.effect)]
    if op.cost is not None:
        eff.append(cost_text(op.cost))
    lines.append(f"{INDENT * 2}:effect {_conjunction(eff, 2)})")
    return "\n".join(lines)


def _section(name: str, lines: list[str]) -> str:
    if not lines:
        return f"{INDENT}({name})"
    body = "\n".join(INDENT * 2 + line for line in lines)
    return f"{INDENT}({name}\n{body})"


def write_domain(domain: Domain) -> str:
    """The canonical text of a domain (ends with a newline)."""
    typed = domain.typed
    out = [f"(define (domain {domain.name})"]
    if domain.requirements:
        out.append(f"{INDENT}(:requirements {' '.join(sorted(domain.requirements))})")
    if typed and domain.types:
        out.append(_section(":types", _grouped_by_type(domain.types, True)))
    if domain.constants:
        out.append(_section(":constants", _grouped_by_type(domain.constants, typed)))
    preds = [predicate_text(domain.predicates[n], typed) for n in sorted(domain.predicates)]
    out.append(_section(":predicates", preds))
    if domain.functions:
        fns = [
            predicate_text(domain.functions[n], typed) + " - number"
            for n in sorted(domain.functions)
        ]
        out.append(_section(":functions", fns))
    for name in sorted(domain.operators):
        out.append(operator_text(domain.operators[name], typed))
    return "\n".join(out) + ")\n"


def write_problem(problem: Problem, typed: bool = True) -> str:
    """The canonical text of a problem (ends with a newline)."""
    out = [f"(define (problem {problem.name})", f"{INDENT}(:domain {problem.domain_name})"]
    if problem.requirements:
        out.append(f"{INDENT}(:requirements {' '.join(sorted(problem.requirements))})")
    if problem.objects:
        out.append(_section(":objects", _grouped_by_type(problem.objects, typed)))
    init = [
        f"(= {atom_text(fn)} {val})"
        for fn, val in sorted(problem.function_values.items(), key=lambda kv: kv[0].sort_key())
    ]
    init += [atom_text(a) for a in sorted(problem.init, key=Atom.sort_key)]
    out.append(_section(":init", init))
    goal = [literal_text(x) for x in sorted_literals(problem.goal)]
    out.append(f"{INDENT}(:goal {_conjunction(goal, 1)})")
    if problem.metric:
        out.append(f"{INDENT}(:metric {problem.metric})")
    return "\n".join(out) + ")\n"


def write_plan(plan: Plan) -> str:
    """A plan in the sas_plan format: one `(op args)` per line and a cost comment."""
    lines = plan.lines()
    cost = plan.cost if plan.cost is not None else len(lines)
    lines.append(f"; cost = {cost}")
    return "\n".join(lines) + "\n"
