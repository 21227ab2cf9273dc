"""Deterministic repairs of a grounded problem against its domain, each reported as a warning.

A model that grounds a task often gets the vocabulary slightly wrong in ways code can fix
without guessing: objects listed without types (the type follows from the predicates they
appear in), the domain's type names declared as objects and never used, names used in the
initial state but never declared, predicate names that differ from a declared one only in case,
`-`/`_` or a plural. `repair_problem` fixes exactly those, says what it changed, and leaves
everything else to the checks (and to a repair call).
"""

from __future__ import annotations

import dataclasses
import re

from unidomain.pddl.diagnostics import Diagnostic, Severity
from unidomain.pddl.model import EQUALITY, OBJECT, Atom, Domain, Literal, Problem

_TOKEN_SPLIT = re.compile(r"[^a-z]+")


def _singular(token: str) -> str:
    if len(token) > 4 and token.endswith(("ses", "xes", "zes", "ches", "shes")):
        return token[:-2]
    if len(token) > 3 and token.endswith("s") and not token.endswith("ss"):
        return token[:-1]
    return token


def name_key(name: str) -> tuple[str, ...]:
    """A name reduced to lower-case singular word tokens (`On-Blocks` -> `('on', 'block')`)."""
    return tuple(_singular(t) for t in _TOKEN_SPLIT.split(name.lower()) if t)


def near_miss(name: str, candidates: dict[str, int], arity: int | None) -> str | None:
    """The one candidate (name -> arity) that `name` differs from only in case, `-`/`_`, plural."""
    if name in candidates:
        return name
    key = name_key(name)
    found = [
        c
        for c in sorted(candidates)
        if name_key(c) == key and (arity is None or candidates[c] == arity)
    ]
    return found[0] if len(found) == 1 else None


def _warn(code: str, message: str, file: str | None) -> Diagnostic:
    return Diagnostic(Severity.WARNING, code, message, file)


def _map_predicates(
    domain: Domain, atoms: list[Atom], file: str | None, seen: dict[str, str]
) -> tuple[list[Atom], list[Diagnostic]]:
    arities = {n: p.arity for n, p in domain.predicates.items()}
    out, notes = [], []
    for atom in atoms:
        if atom.predicate in arities or atom.predicate == EQUALITY:
            out.append(atom)
            continue
        target = near_miss(atom.predicate, arities, len(atom.args))
        if target is None:
            out.append(atom)
            continue
        if atom.predicate not in seen:
            seen[atom.predicate] = target
            notes.append(
                _warn(
                    "repair-predicate-name",
                    f"predicate '{atom.predicate}' is not declared; read as the domain's "
                    f"'{target}'",
                    file,
                )
            )
        out.append(dataclasses.replace(atom, predicate=target))
    return out, notes


def object_uses(domain: Domain, atoms: list[Atom]) -> dict[str, list[tuple[str, str]]]:
    """For each name used in an atom: (type the predicate wants there, the atom text)."""
    uses: dict[str, list[tuple[str, str]]] = {}
    for atom in atoms:
        pred = domain.predicates.get(atom.predicate)
        for i, arg in enumerate(atom.args):
            want = pred.params[i].type if pred is not None and i < pred.arity else OBJECT
            uses.setdefault(arg, []).append((want, str(atom)))
    return uses


def _type_from_name(domain: Domain, name: str, within: str) -> str | None:
    """A declared subtype of `within` that the object's name spells (`red_drawer1` -> drawer)."""
    tokens = name_key(name)
    types = {name_key(t): t for t in domain.types}
    hits = []
    for width in range(len(tokens), 0, -1):
        for start in range(len(tokens) - width + 1):
            tp = types.get(tokens[start : start + width])
            if tp is not None and domain.is_subtype(tp, within):
                hits.append((start + width, width, tp))
    if not hits:
        return None
    return max(hits)[2]  # the last (then longest) type word of the name: `cup_on_plate` -> plate


def infer_type(domain: Domain, name: str, wants: list[str]) -> tuple[str | None, str]:
    """The type an object must have to fit every use, or None and why it is ambiguous."""
    constraints = sorted({w for w in wants if w != OBJECT})
    if not constraints:
        tp = _type_from_name(domain, name, OBJECT)
        if tp is not None:
            return tp, ""
        return None, "it appears only where any type fits"
    narrowest = [c for c in constraints if all(domain.is_subtype(c, o) for o in constraints)]
    if not narrowest:
        return None, "its uses want unrelated types " + ", ".join(constraints)
    base = narrowest[0]
    return _type_from_name(domain, name, base) or base, ""


Uses = dict[str, list[tuple[str, str]]]


def plain_objects(uses: Uses) -> set[str]:
    """Names used only where a predicate takes a plain object (`?o - object`): right untyped."""
    return {name for name, found in uses.items() if all(w == OBJECT for w, _ in found)}


def _drop_type_objects(
    domain: Domain, objects: dict[str, str], uses: Uses, file: str | None
) -> list[Diagnostic]:
    """Drop declared objects no fact uses that are the domain's own words or have no type.

    Small models list the domain's type, predicate and action names as objects; an object no
    fact mentions changes nothing in the problem except, untyped, making it invalid.
    """
    vocabulary = {**{t: "type" for t in domain.types}}
    vocabulary.update({p: "predicate" for p in domain.predicates})
    vocabulary.update({o: "action" for o in domain.operators})
    notes = []
    for name in sorted(objects):
        if name in uses:
            continue
        kind = vocabulary.get(name)
        if kind is None and (objects[name] != OBJECT or not domain.types):
            continue
        del objects[name]
        why = f"is a {kind} of the domain, not an object," if kind else "has no type and"
        code = "repair-drop-type-object" if kind == "type" else "repair-drop-unused-object"
        notes.append(
            _warn(code, f"'{name}' {why} no fact uses it; it is not declared as an object", file)
        )
    return notes


def _type_objects(
    domain: Domain,
    objects: dict[str, str],
    uses: dict[str, list[tuple[str, str]]],
    file: str | None,
) -> list[Diagnostic]:
    """Give untyped (or wrongly typed) objects the type their use implies, or say why not."""
    notes = []
    declared_types = domain.all_types()
    plain = plain_objects(uses)
    for name in sorted(objects):
        tp = objects[name]
        if not domain.types and tp != OBJECT:
            objects[name] = OBJECT
            notes.append(
                _warn(
                    "repair-object-type",
                    f"object '{name}' had type '{tp}', but the domain declares no types; "
                    "read untyped",
                    file,
                )
            )
            continue
        if not domain.types or (tp != OBJECT and tp in declared_types):
            continue
        wants = [w for w, _ in uses.get(name, [])]
        new, why = infer_type(domain, name, wants)
        if new is None and name in domain.types:
            new = name
        if new is None and tp == OBJECT and name in plain:
            continue  # a plain object, used only where the domain takes plain objects
        if new is None:
            notes.append(
                Diagnostic(
                    Severity.ERROR,
                    "untyped-object",
                    f"object '{name}' has no type and none follows from its use ({why}); "
                    f"declare it as one of: {', '.join(sorted(domain.types))}",
                    file,
                )
            )
            continue
        objects[name] = new
        was = "no type" if tp == OBJECT else f"undeclared type '{tp}'"
        source = "the facts it appears in" if any(w != OBJECT for w in wants) else "its name"
        notes.append(
            _warn(
                "repair-object-type",
                f"object '{name}' had {was}; typed '{new}' from {source}",
                file,
            )
        )
    return notes


def _declare_used(
    domain: Domain,
    objects: dict[str, str],
    uses: dict[str, list[tuple[str, str]]],
    file: str | None,
) -> list[Diagnostic]:
    notes = []
    for name in sorted(uses):
        if name.startswith("?") or name in objects or name in domain.constants:
            continue
        tp: str | None = OBJECT
        if domain.types:
            tp, _why = infer_type(domain, name, [w for w, _ in uses[name]])
        if tp is None:
            continue  # check_problem reports it as undeclared
        objects[name] = tp
        notes.append(
            _warn(
                "repair-declare-object",
                f"'{name}' is used in {uses[name][0][1]} but not declared; declared as an "
                f"object of type '{tp}'",
                file,
            )
        )
    return notes


def repair_problem(
    domain: Domain, problem: Problem, file: str | None = None
) -> tuple[Problem, list[Diagnostic]]:
    """The problem with the deterministic repairs applied, and one warning per change.

    What cannot be repaired but is known here (an object whose type nothing implies) is an
    error diagnostic that names the root cause.
    """
    if not domain.types and not domain.predicates:
        return problem, []
    file = file or (problem.pos.file if problem.pos else None)
    mapped: dict[str, str] = {}
    init, notes = _map_predicates(domain, sorted(problem.init, key=Atom.sort_key), file, mapped)
    goal_lits = sorted(problem.goal, key=Literal.sort_key)
    goal_atoms, more = _map_predicates(domain, [lit.atom for lit in goal_lits], file, mapped)
    notes += more
    goal = [Literal(a, lit.positive) for a, lit in zip(goal_atoms, goal_lits)]
    uses = object_uses(domain, [*init, *goal_atoms])
    objects = dict(problem.objects)
    notes += _drop_type_objects(domain, objects, uses, file)
    notes += _type_objects(domain, objects, uses, file)
    notes += _declare_used(domain, objects, uses, file)
    if all(d.is_error for d in notes):
        return problem, notes
    fixed = dataclasses.replace(
        problem, objects=objects, init=frozenset(init), goal=frozenset(goal)
    )
    return fixed, notes
