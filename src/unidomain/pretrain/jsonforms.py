"""Pretraining's structured answers: the domain shape and the verdict shape (DESIGN.md §7).

`domain_schema()` is the JSON Schema a proposal, revision or refinement answer follows;
`domain_from_json` turns such an answer into a Domain (we write the PDDL, so the model cannot
make a syntax error). Reading is lenient the way small models need: literals or parameters
written as PDDL strings, a missing `?`, a Lisp-style `on?` name, aliases of the field names.
Everything changed is recorded; items that are placeholders (`...`, `NAME`) are dropped and
said so.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from unidomain.pddl.model import OBJECT, Atom, Domain, Literal, Operator, Predicate, TypedName
from unidomain.pddl.names import pddl_name

NAME_PATTERN = "^[a-z][a-z0-9_-]*$"
VARIABLE_PATTERN = "^[?][a-z][a-z0-9_-]*$"
TERM_PATTERN = "^[?]?[a-z][a-z0-9_-]*$"
# Words that stand for a name in a template, never a name a domain means.
PLACEHOLDER_NAMES = frozenset({"name", "action_name", "predicate_name", "type_name", "todo"})
_ELLIPSIS = re.compile(r"\.\.\.|…")


def _object(properties: dict[str, Any]) -> dict[str, Any]:
    return {
        "type": "object",
        "properties": properties,
        "required": list(properties),
        "additionalProperties": False,
    }


def _array(items: dict[str, Any]) -> dict[str, Any]:
    return {"type": "array", "items": items}


def literal_schema() -> dict[str, Any]:
    """`{"predicate", "args", "negated"}`."""
    return _object(
        {
            "predicate": {"type": "string", "pattern": NAME_PATTERN},
            "args": _array({"type": "string", "pattern": TERM_PATTERN}),
            "negated": {"type": "boolean"},
        }
    )


def domain_schema() -> dict[str, Any]:
    """The JSON Schema of a domain answer: types, predicates and actions."""
    name = {"type": "string", "pattern": NAME_PATTERN}
    param = _object({"name": {"type": "string", "pattern": VARIABLE_PATTERN}, "type": name})
    literal = literal_schema()
    return _object(
        {
            "types": _array(_object({"name": name, "parent": name})),
            "predicates": _array(_object({"name": name, "params": _array(param)})),
            "actions": _array(
                _object(
                    {
                        "name": name,
                        "params": _array(param),
                        "precondition": _array(literal),
                        "effect": _array(literal),
                    }
                )
            ),
        }
    )


def verdict_schema() -> dict[str, Any]:
    """The JSON Schema of a verification answer."""
    return _object({"valid": {"type": "boolean"}, "violations": _array({"type": "string"})})


@dataclass
class DomainReading:
    """A domain read from a JSON answer, what was repaired, and what was dropped (and why)."""

    domain: Domain | None
    repairs: list[str] = field(default_factory=list)
    dropped: list[str] = field(default_factory=list)

    @property
    def actions(self) -> int:
        """How many actions were read."""
        return len(self.domain.operators) if self.domain else 0


def _field(item: dict[str, Any], *names: str) -> Any:
    lowered = {str(k).lower(): v for k, v in item.items()}
    for name in names:
        if name in lowered:
            return lowered[name]
    return None


def is_placeholder(text: str) -> bool:
    """Whether a name is a template's placeholder (`...`, `NAME`, `action_name`)."""
    stripped = text.strip().strip("?").strip()
    return (
        not stripped
        or _ELLIPSIS.search(text) is not None
        or stripped.lower() in (PLACEHOLDER_NAMES)
    )


class _Reader:
    """State of reading one answer: the repairs and drops it needed."""

    def __init__(self) -> None:
        self.repairs: list[str] = []
        self.dropped: list[str] = []

    def name(self, raw: Any, what: str) -> str | None:
        if not isinstance(raw, str) or is_placeholder(raw):
            return None
        text = raw.strip().rstrip("?") if raw.strip() not in ("?",) else raw
        name = pddl_name(text, "")
        if not name or name == "unnamed":
            return None
        if name != raw:
            self.repairs.append(f"{what} '{raw}' written as '{name}'")
        return name

    def type_name(self, raw: str) -> str:
        """A type: `object` stays the root type (a reserved word, never renamed)."""
        if raw.strip().lower() == OBJECT:
            return OBJECT
        return self.name(raw, "type") or OBJECT

    def variable(self, raw: Any, what: str) -> str | None:
        if not isinstance(raw, str):
            return None
        text = raw.strip()
        bare = text.lstrip("?")
        if is_placeholder(bare):
            return None
        name = pddl_name(bare.rstrip("?"), "")
        if not name or name == "unnamed":
            return None
        if "?" + name != text:
            self.repairs.append(f"{what} '{raw}' written as '?{name}'")
        return "?" + name

    def typed(self, raw: Any, what: str) -> TypedName | None:
        """A parameter: `{"name", "type"}` or the string `?x - t`."""
        if isinstance(raw, str):
            parts = raw.replace(" - ", " ").split()
            raw = {"name": parts[0] if parts else "", "type": parts[1] if len(parts) > 1 else ""}
        if not isinstance(raw, dict):
            return None
        var = self.variable(_field(raw, "name", "variable", "param"), what)
        if var is None:
            return None
        tp_raw = _field(raw, "type")
        tp = OBJECT
        if isinstance(tp_raw, str) and tp_raw.strip() and not is_placeholder(tp_raw):
            tp = self.type_name(tp_raw)
        return TypedName(var, tp)

    def params(self, raw: Any, what: str) -> list[TypedName]:
        if isinstance(raw, str):
            raw = [p for p in re.split(r"\s+(?=\?)", raw.strip("() ")) if p]
        out: list[TypedName] = []
        for item in raw if isinstance(raw, list) else []:
            tn = self.typed(item, f"parameter of {what}")
            if tn is None:
                self.dropped.append(f"a parameter of {what} ({item!r}) is not a ?variable")
            elif tn.name not in {p.name for p in out}:
                out.append(tn)
        return out

    def literal(self, raw: Any, what: str, params: set[str]) -> Literal | None:
        """`{"predicate", "args", "negated"}`, or a PDDL string `(not (p ?x))`."""
        negated = False
        if isinstance(raw, str):
            text = raw.strip()
            match = re.fullmatch(r"\(\s*not\s*(\(.*\))\s*\)", text, re.S)
            if match:
                negated, text = True, match.group(1)
            tokens = text.strip("() ").split()
            raw = {"predicate": tokens[0] if tokens else "", "args": tokens[1:]}
        if not isinstance(raw, dict):
            return None
        pred = self.name(_field(raw, "predicate", "name"), f"predicate in {what}")
        if pred is None:
            return None
        args_raw = _field(raw, "args", "arguments", "params")
        if isinstance(args_raw, str):
            args_raw = args_raw.split()
        args: list[str] = []
        for arg in args_raw if isinstance(args_raw, list) else []:
            if not isinstance(arg, str) or is_placeholder(arg):
                return None
            text = arg.strip()
            if not text.startswith("?") and "?" + pddl_name(text, "") in params:
                self.repairs.append(f"argument '{text}' in {what} read as '?{pddl_name(text)}'")
                text = "?" + pddl_name(text)
            term = (
                self.variable(text, f"argument in {what}")
                if text.startswith("?")
                else (self.name(text, f"argument in {what}"))
            )
            if term is None:
                return None
            args.append(term)
        flag = _field(raw, "negated", "negative", "not")
        negated = negated or flag is True or (isinstance(flag, str) and flag.lower() == "true")
        return Literal(Atom(pred, tuple(args)), not negated)

    def literals(self, raw: Any, what: str, params: set[str]) -> list[Literal]:
        if isinstance(raw, (str, dict)):
            raw = [raw]
        out: list[Literal] = []
        for item in raw if isinstance(raw, list) else []:
            lit = self.literal(item, what, params)
            if lit is None:
                self.dropped.append(f"a literal of {what} ({item!r}) could not be read")
            else:
                out.append(lit)
        return out


def _read_types(reader: _Reader, raw: Any, domain: Domain) -> None:
    for item in raw if isinstance(raw, list) else []:
        if isinstance(item, str):
            parts = item.replace(" - ", " ").split()
            item = {"name": parts[0] if parts else "", "parent": parts[1] if parts[1:] else ""}
        if not isinstance(item, dict):
            continue
        raw_name = _field(item, "name", "type")
        if isinstance(raw_name, str) and raw_name.strip().lower() == OBJECT:
            continue  # `object` is the root type: declared by PDDL itself
        tname = reader.name(raw_name, "type")
        if tname is None:
            reader.dropped.append(f"type {item!r} is a placeholder or has no name")
            continue
        if tname == OBJECT:
            continue
        parent_raw = _field(item, "parent", "supertype")
        parent = OBJECT
        if isinstance(parent_raw, str) and parent_raw.strip() and not is_placeholder(parent_raw):
            parent = reader.type_name(parent_raw)
        domain.types[tname] = parent if parent != tname else OBJECT


def _read_predicates(reader: _Reader, raw: Any, domain: Domain) -> None:
    for item in raw if isinstance(raw, list) else []:
        if isinstance(item, str):
            tokens = item.strip("() ").split(None, 1)
            item = {"name": tokens[0] if tokens else "", "params": tokens[1] if tokens[1:] else []}
        if not isinstance(item, dict):
            continue
        pname = reader.name(_field(item, "name", "predicate"), "predicate")
        if pname is None:
            reader.dropped.append(f"predicate {item!r} is a placeholder or has no name")
            continue
        params = reader.params(_field(item, "params", "parameters", "args"), f"'{pname}'")
        domain.predicates.setdefault(pname, Predicate(pname, tuple(params)))


def _read_actions(reader: _Reader, raw: Any, domain: Domain) -> None:
    for item in raw if isinstance(raw, list) else []:
        if not isinstance(item, dict):
            continue
        aname = reader.name(_field(item, "name", "action"), "action")
        if aname is None:
            given = str(_field(item, "name", "action"))
            reader.dropped.append(f"action {given!r} is a placeholder or has no name")
            continue
        what = f"action '{aname}'"
        params = reader.params(_field(item, "params", "parameters"), what)
        names = {p.name for p in params}
        pre = reader.literals(_field(item, "precondition", "preconditions"), what, names)
        eff = reader.literals(_field(item, "effect", "effects"), what, names)
        if not eff:
            reader.dropped.append(f"{what} has no effect")
            continue
        domain.operators[aname] = Operator(aname, tuple(params), frozenset(pre), frozenset(eff))


def domain_from_json(data: Any, name: str) -> DomainReading:
    """A domain from a JSON answer of the domain shape (no domain when it is not one)."""
    if isinstance(data, dict) and isinstance(_field(data, "domain"), dict):
        data = _field(data, "domain")
    if not isinstance(data, dict):
        return DomainReading(None, dropped=["the JSON is not an object"])
    actions = _field(data, "actions", "operators")
    if not isinstance(actions, list) and isinstance(_field(data, "name"), str):
        actions, data = [data], {}  # one action written alone
    reader = _Reader()
    domain = Domain(name)
    _read_types(reader, _field(data, "types"), domain)
    _read_predicates(reader, _field(data, "predicates"), domain)
    _read_actions(reader, actions, domain)
    if not domain.operators and not domain.predicates:
        return DomainReading(None, reader.repairs, reader.dropped or ["no action was given"])
    return DomainReading(domain, reader.repairs, reader.dropped)
