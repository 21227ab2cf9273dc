"""The JSON form of a grounded problem: a schema built from a domain, and JSON back to a Problem.

Shape (DESIGN.md §7): `{"objects": [{"name", "type"}], "init": [{"predicate", "args"}],
"goal": [{"predicate", "args", "negated"}]}`. Types and predicates are enums of the domain's
names; in the per-predicate form each atom is one `anyOf` branch per predicate that fixes the
number of arguments (minItems = maxItems = arity). A model answering under this schema cannot
write a syntax error, an undeclared type or predicate, or the wrong number of arguments; we write
the PDDL ourselves.

The statement form keys the facts by the task's own statements, `{"objects": [...], "facts":
{"1. The cup is on the table.": {"says": "true now", "atoms": [...]}, ...}}`: the schema makes
the model write each statement (in order), then say what kind of statement it is (a fact of
the scene now, something to make true, or neither), then its atoms, so none is skipped and
each is classified before it is written; the atoms of the facts are the init, those of the
statements to make true the goal.
"""

from __future__ import annotations

import json
from typing import Any

from unidomain.pddl.checks import check_problem
from unidomain.pddl.diagnostics import Diagnostic, Severity, sort_diagnostics
from unidomain.pddl.model import OBJECT, Atom, Domain, Literal, Problem
from unidomain.pddl.names import is_pddl_name, pddl_name
from unidomain.pddl.problem_repair import repair_problem

NAME_PATTERN = "^[a-z][a-z0-9_]*$"
"""What an object name must look like (llama.cpp's grammar and OpenAI strict enforce it)."""

_NAME = {"type": "string", "pattern": NAME_PATTERN}


def object_types(domain: Domain) -> list[str]:
    """Types an object may be declared with: the domain's types, and `object` when the domain
    is untyped or a predicate or action takes plain objects (`?o - object`: a thing of none of
    the declared types, such as a ball beside rooms, robots and grippers)."""
    types = set(domain.types) | {p for p in domain.types.values() if p != OBJECT}
    params = [p for pred in domain.predicates.values() for p in pred.params]
    params += [p for op in domain.operators.values() for p in op.parameters]
    if not types or any(p.type == OBJECT for p in params):
        types.add(OBJECT)
    return sorted(types)


def _args_schema(arity: int | None) -> dict[str, Any]:
    schema: dict[str, Any] = {"type": "array", "items": dict(_NAME)}
    if arity is not None:
        schema["minItems"] = arity
        schema["maxItems"] = arity
    return schema


def _atom_schema(predicate: dict[str, Any], arity: int | None, negated: bool) -> dict[str, Any]:
    props: dict[str, Any] = {"predicate": predicate, "args": _args_schema(arity)}
    if negated:
        props["negated"] = {"type": "boolean"}
    return {
        "type": "object",
        "properties": props,
        "required": list(props),
        "additionalProperties": False,
    }


def atom_schema(domain: Domain, *, negated: bool, per_predicate: bool = True) -> dict[str, Any]:
    """One init (or, with `negated`, goal) atom over the domain's predicates."""
    names = sorted(domain.predicates)
    if not names:
        return _atom_schema({"type": "string"}, None, negated)
    if not per_predicate:
        return _atom_schema({"type": "string", "enum": names}, None, negated)
    branches = [
        _atom_schema({"type": "string", "enum": [n]}, domain.predicates[n].arity, negated)
        for n in names
    ]
    return branches[0] if len(branches) == 1 else {"anyOf": branches}


def problem_schema(
    domain: Domain,
    *,
    per_predicate: bool = True,
    max_objects: int | None = None,
    max_atoms: int | None = None,
) -> dict[str, Any]:
    """The JSON schema of a grounding answer for `domain` (§7's shape, names as enums).

    `per_predicate` gives each predicate its own atom branch with its arity; without it an atom
    is a predicate enum and a free-length argument list (smaller, for servers that limit schema
    size; `problem_from_json` checks the arity either way). `max_objects` / `max_atoms` bound
    the arrays, which keeps a small model from looping on one list.
    """
    obj = {
        "type": "object",
        "properties": {
            "name": dict(_NAME),
            "type": {"type": "string", "enum": object_types(domain)},
        },
        "required": ["name", "type"],
        "additionalProperties": False,
    }

    def array(items: dict[str, Any], bound: int | None, min_items: int = 0) -> dict[str, Any]:
        out: dict[str, Any] = {"type": "array", "items": items}
        if min_items:
            out["minItems"] = min_items
        if bound is not None:
            out["maxItems"] = bound
        return out

    return {
        "type": "object",
        "properties": {
            "objects": array(obj, max_objects),
            "init": array(
                atom_schema(domain, negated=False, per_predicate=per_predicate), max_atoms
            ),
            "goal": array(
                atom_schema(domain, negated=True, per_predicate=per_predicate), max_atoms, 1
            ),
        },
        "required": ["objects", "init", "goal"],
        "additionalProperties": False,
    }


MAX_STATEMENTS = 40
"""Statements keyed at most (more are joined in groups, so the schema stays small)."""
MAX_STATEMENT_CHARS = 240


NOW, TO_MAKE_TRUE, NOTHING = "true now", "to make true", "nothing"
SAYS = (NOW, TO_MAKE_TRUE, NOTHING)
"""What a statement says: a fact of the scene now, something to make true, or neither."""


def statement_keys(statements: list[str]) -> list[str]:
    """The statements as numbered keys ("1. ..."), at most MAX_STATEMENTS of them, each cut to
    MAX_STATEMENT_CHARS."""
    items = [" ".join(s.split()) for s in statements if s.strip()]
    if len(items) > MAX_STATEMENTS:
        size = -(-len(items) // MAX_STATEMENTS)
        items = [" ".join(items[i : i + size]) for i in range(0, len(items), size)]
    keys = []
    for i, text in enumerate(items, start=1):
        key = f"{i}. {text}"
        keys.append(
            key if len(key) <= MAX_STATEMENT_CHARS else key[: MAX_STATEMENT_CHARS - 3] + "..."
        )
    return keys


def statement_schema(
    domain: Domain,
    keys: list[str],
    *,
    per_predicate: bool = True,
    max_objects: int | None = None,
    max_atoms: int | None = None,
) -> dict[str, Any]:
    """The schema of the statement form: objects, then per statement key its init and goal
    atoms (the atom shapes defined once, under `$defs`)."""
    flat = problem_schema(
        domain, per_predicate=per_predicate, max_objects=max_objects, max_atoms=max_atoms
    )
    atoms = dict(flat["properties"]["goal"], items={"$ref": "#/$defs/atom"})
    atoms.pop("minItems", None)  # a statement may express nothing
    slot = {
        "type": "object",
        "properties": {"says": {"type": "string", "enum": list(SAYS)}, "atoms": atoms},
        "required": ["says", "atoms"],
        "additionalProperties": False,
    }
    return {
        "type": "object",
        "$defs": {"atom": flat["properties"]["goal"]["items"], "statement": slot},
        "properties": {
            "objects": flat["properties"]["objects"],
            "facts": {
                "type": "object",
                "properties": {k: {"$ref": "#/$defs/statement"} for k in keys},
                "required": list(keys),
                "additionalProperties": False,
            },
        },
        "required": ["objects", "facts"],
        "additionalProperties": False,
    }


def flatten_statements(value: Any) -> Any:
    """A statement-form answer as the flat form: the atoms of statements saying what is true
    now are the init (a negated one is dropped: the init lists what is true), those of
    statements saying what to make true the goal; any other value as it is."""
    if not isinstance(value, dict) or not isinstance(value.get("facts"), dict):
        return value
    init: list[Any] = []
    goal: list[Any] = []
    for slot in value["facts"].values():
        if not isinstance(slot, dict) or not isinstance(slot.get("atoms"), list):
            continue
        if slot.get("says") == NOW:
            init += [
                {k: v for k, v in a.items() if k != "negated"} if isinstance(a, dict) else a
                for a in slot["atoms"]
                if not (isinstance(a, dict) and a.get("negated"))
            ]
        elif slot.get("says") == TO_MAKE_TRUE:
            goal += slot["atoms"]
    return {"objects": value.get("objects", []), "init": init, "goal": goal}


def _error(code: str, message: str, file: str | None) -> Diagnostic:
    return Diagnostic(Severity.ERROR, code, message, file)


def _name(raw: Any, what: str, file: str | None, notes: list[Diagnostic]) -> str | None:
    """A PDDL name from a JSON value (sanitised with a warning), or None with an error."""
    if not isinstance(raw, str) or not raw.strip():
        notes.append(_error("json-shape", f"{what} must be a non-empty string, got {raw!r}", file))
        return None
    text = raw.strip()
    if is_pddl_name(text):
        return text
    if text.lower() == OBJECT:
        return OBJECT
    name = pddl_name(text)
    notes.append(
        Diagnostic(Severity.WARNING, "repair-name", f"{what} '{text}' is written '{name}'", file)
    )
    return name


def _atoms(
    items: Any, section: str, goal: bool, file: str | None, notes: list[Diagnostic]
) -> list[Literal]:
    if not isinstance(items, list):
        notes.append(_error("json-shape", f"'{section}' must be a list of atoms", file))
        return []
    out = []
    for i, item in enumerate(items):
        where = f"{section}[{i}]"
        if not isinstance(item, dict):
            notes.append(
                _error("json-shape", f"{where} must be an object {{predicate, args}}", file)
            )
            continue
        pred = _name(item.get("predicate"), f"{where}.predicate", file, notes)
        raw_args = item.get("args", [])
        if not isinstance(raw_args, list):
            notes.append(_error("json-shape", f"{where}.args must be a list of names", file))
            continue
        args = [_name(a, f"{where}.args", file, notes) for a in raw_args]
        if pred is None or any(a is None for a in args):
            continue
        negated = item.get("negated", False)
        if negated not in (True, False):
            notes.append(_error("json-shape", f"{where}.negated must be true or false", file))
            continue
        if negated and not goal:
            notes.append(
                Diagnostic(
                    Severity.WARNING,
                    "repair-negated-init",
                    f"{where} is negated; the initial state lists only true facts, so it is "
                    "left out",
                    file,
                )
            )
            continue
        atom = Atom(pred, tuple(a for a in args if a is not None))
        out.append(Literal(atom, not negated))
    return out


def parse_json_answer(data: Any, file: str | None = None) -> tuple[Any, list[Diagnostic]]:
    """`data` itself, or the JSON value in a string (an error diagnostic when it is not JSON)."""
    if not isinstance(data, str):
        return data, []
    try:
        return json.loads(data), []
    except json.JSONDecodeError as exc:
        return None, [_error("json-syntax", f"not JSON: {exc.msg} at line {exc.lineno}", file)]


def problem_from_json(
    data: Any,
    domain: Domain,
    name: str,
    *,
    file: str | None = None,
    check: bool = True,
) -> tuple[Problem | None, list[Diagnostic]]:
    """The Problem a JSON grounding answer describes, after the deterministic repairs.

    `data` is the decoded JSON object (or its text). Diagnostics: shape errors, one warning per
    repair (what it changed), and with `check` the semantic checks of the repaired problem.
    None only when the answer is not an object of the expected shape at all.
    """
    value, notes = parse_json_answer(data, file)
    if value is None:
        return None, notes
    value = flatten_statements(value)
    if not isinstance(value, dict):
        return None, [
            *notes,
            _error(
                "json-shape",
                'the answer must be one object {"objects": [...], "init": [...], "goal": [...]}',
                file,
            ),
        ]
    missing = [k for k in ("objects", "init", "goal") if k not in value]
    if missing:
        notes.append(
            _error("json-shape", "the answer has no " + ", ".join(f"'{k}'" for k in missing), file)
        )
    objects: dict[str, str] = {}
    raw_objects = value.get("objects", [])
    if not isinstance(raw_objects, list):
        notes.append(_error("json-shape", "'objects' must be a list of {name, type}", file))
        raw_objects = []
    for i, item in enumerate(raw_objects):
        if isinstance(item, str):  # a bare name: typed later from its use
            item = {"name": item, "type": OBJECT}
        if not isinstance(item, dict):
            notes.append(_error("json-shape", f"objects[{i}] must be {{name, type}}", file))
            continue
        obj = _name(item.get("name"), f"objects[{i}].name", file, notes)
        raw_type = item.get("type")
        tp = OBJECT
        if raw_type not in (None, ""):
            tp = _name(raw_type, f"objects[{i}].type", file, notes) or OBJECT
        if obj is not None:
            objects.setdefault(obj, tp)
    init = _atoms(value.get("init", []), "init", False, file, notes)
    goal = _atoms(value.get("goal", []), "goal", True, file, notes)
    problem = Problem(
        name=pddl_name(name, "problem"),
        domain_name=domain.name,
        requirements=frozenset(),
        objects=objects,
        init=frozenset(lit.atom for lit in init),
        goal=frozenset(goal),
    )
    problem, repairs = repair_problem(domain, problem, file)
    notes += repairs
    if check:
        notes += check_problem(domain, problem)
    return problem, sort_diagnostics(notes)


def problem_to_json(problem: Problem) -> dict[str, Any]:
    """A Problem in the JSON form (sorted), e.g. for a prompt's worked example."""
    return {
        "objects": [{"name": n, "type": t} for n, t in sorted(problem.objects.items())],
        "init": [
            {"predicate": a.predicate, "args": list(a.args)}
            for a in sorted(problem.init, key=Atom.sort_key)
        ],
        "goal": [
            {"predicate": lit.predicate, "args": list(lit.args), "negated": not lit.positive}
            for lit in sorted(problem.goal, key=Literal.sort_key)
        ],
    }
