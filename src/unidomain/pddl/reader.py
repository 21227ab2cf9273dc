"""PDDL reader: s-expressions to the typed model, strict or lenient, with diagnostics.

We write our own reader because none of the available ones reports source positions, and the
lenient repairs of LLM-written text (recorded as diagnostics) need them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from unidomain.errors import PDDLError
from unidomain.files import read_text_limited
from unidomain.pddl.diagnostics import Diagnostic, Severity, has_errors, sort_diagnostics
from unidomain.pddl.model import (
    EQUALITY,
    OBJECT,
    TOTAL_COST,
    Atom,
    Cost,
    Domain,
    Literal,
    Operator,
    Predicate,
    Problem,
    SourcePos,
    TypedName,
)
from unidomain.pddl.sexpr import SExpr, SList, Symbol, parse_define

SUPPORTED_REQUIREMENTS = frozenset(
    {":strips", ":typing", ":negative-preconditions", ":equality", ":action-costs"}
)
PLANNER_REQUIREMENTS = frozenset(
    {
        ":strips",
        ":adl",
        ":typing",
        ":negation",
        ":equality",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":existential-preconditions",
        ":universal-preconditions",
        ":quantified-preconditions",
        ":conditional-effects",
        ":derived-predicates",
        ":action-costs",
    }
)
"""The requirements Fast Downward's translator accepts; any other is refused by it (strict
reading reports an error, lenient reading drops it with a warning)."""
KNOWN_REQUIREMENTS = SUPPORTED_REQUIREMENTS | {
    ":negation",
    ":disjunctive-preconditions",
    ":existential-preconditions",
    ":universal-preconditions",
    ":quantified-preconditions",
    ":conditional-effects",
    ":fluents",
    ":numeric-fluents",
    ":object-fluents",
    ":adl",
    ":durative-actions",
    ":duration-inequalities",
    ":continuous-effects",
    ":derived-predicates",
    ":timed-initial-literals",
    ":preferences",
    ":constraints",
}
_UNSUPPORTED_GD = {
    "or": "disjunctive precondition (or)",
    "imply": "implication (imply)",
    "exists": "existential quantifier (exists)",
    "forall": "universal quantifier (forall)",
    "when": "conditional effect (when)",
    "<": "numeric comparison (<)",
    ">": "numeric comparison (>)",
    "<=": "numeric comparison (<=)",
    ">=": "numeric comparison (>=)",
    "preference": "preference",
}
_NUMERIC_EFFECTS = {"assign", "scale-up", "scale-down", "decrease", "increase"}
_UNSUPPORTED_SECTIONS = {
    ":derived": "derived predicate (:derived)",
    ":durative-action": "durative action (:durative-action)",
    ":constraints": "constraints (:constraints)",
}


_ACTION_SECTIONS = (":action", ":derived", ":durative-action")
_PROBLEM_ORDER = (":domain", ":requirements", ":objects", ":init", ":goal", ":metric")
RESERVED_TYPES = frozenset({"number"})
"""Type names a domain may not declare (Fast Downward refuses them)."""


_KEYWORDS = frozenset({"define", "domain", "problem", "and", "not", "either", "-", "number"})


@dataclass
class ReadResult:
    """A model (None when the text is unusable) and everything found while reading it."""

    model: Domain | Problem | None
    diagnostics: list[Diagnostic] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Whether a model was built and no error was found."""
        return self.model is not None and not has_errors(self.diagnostics)


class _Builder:
    """Builds a model from a parsed `(define ...)` form, collecting diagnostics."""

    def __init__(self, file: str | None, lenient: bool, diags: list[Diagnostic]):
        self.file = file
        self.lenient = lenient
        self.diags = diags
        self.used_negative = False
        self.used_equality = False
        self.used_costs = False
        self.used_types = False
        self.reading = Domain(name="")  # the domain being read (its :types so far)

    # -- diagnostics ---------------------------------------------------------------------
    def error(self, code: str, message: str, pos: SourcePos | None) -> None:
        self.diags.append(Diagnostic.at(Severity.ERROR, code, message, pos, self.file))

    def warn(self, code: str, message: str, pos: SourcePos | None) -> None:
        self.diags.append(Diagnostic.at(Severity.WARNING, code, message, pos, self.file))

    def repair(self, code: str, problem: str, fix: str, pos: SourcePos | None) -> None:
        """Lenient mode repairs (a warning saying what was done); strict mode reports an error."""
        if self.lenient:
            self.warn(code, f"{problem}; {fix}", pos)
        else:
            self.error(code.replace("repair-", ""), problem, pos)

    def unsupported(self, construct: str, pos: SourcePos | None) -> None:
        self.error(
            "unsupported",
            f"{construct} is outside the supported subset "
            "(STRIPS, typing, negative preconditions, equality, action costs)",
            pos,
        )

    # -- shared pieces -------------------------------------------------------------------
    def typed_list(
        self, items: list[SExpr], what: str, variables: bool | None, either: bool = False
    ) -> list[TypedName]:
        """Parse `a b - t c` into typed names; `variables` True/False demands ?-names; with
        `either`, an `(either t1 t2)` type is read as the types' common supertype."""
        out: list[TypedName] = []
        pending: list[Symbol] = []
        items = self._split_dash_types(items, what)
        i = 0
        while i < len(items):
            item = items[i]
            if isinstance(item, SList):
                if item.head == "either":
                    self.unsupported("'either' type", item.pos)
                else:
                    self.error("syntax", f"unexpected list in {what}", item.pos)
                i += 1
                continue
            if item.text == "-":
                if i + 1 >= len(items):
                    self.error("syntax", f"'-' without a type in {what}", item.pos)
                    break
                tp = items[i + 1]
                if isinstance(tp, SList):
                    if tp.head == "either" and either:
                        tname = self.either_type(tp, what)
                    elif tp.head == "either":
                        self.unsupported("'either' type", tp.pos)
                        tname = OBJECT
                    else:
                        self.error("syntax", f"bad type in {what}", tp.pos)
                        tname = OBJECT
                else:
                    tname = tp.text
                if not pending:
                    self.error("syntax", f"type '{tname}' without names in {what}", item.pos)
                self.used_types = True
                out.extend(TypedName(s.text, tname, s.pos) for s in pending)
                pending = []
                i += 2
                continue
            if variables is True and not item.text.startswith("?"):
                self.error("syntax", f"expected a ?variable in {what}, got '{item.raw}'", item.pos)
            elif variables is False and item.text.startswith("?"):
                self.error("syntax", f"unexpected variable '{item.raw}' in {what}", item.pos)
            pending.append(item)
            i += 1
        out.extend(TypedName(s.text, OBJECT, s.pos) for s in pending)
        return out

    def either_type(self, tp: SList, what: str) -> str:
        """The closest common supertype of `(either t1 t2 ...)`, with a warning.

        Only where types restrict which facts are well typed (a predicate's arguments): the
        planner grounds actions by their parameters' types, so widening there changes nothing
        a plan can do. An action parameter's `either` stays unsupported.
        """
        members = [m.text for m in tp.items[1:] if isinstance(m, Symbol)]
        if not members:
            self.error("syntax", f"(either) names no type in {what}", tp.pos)
            return OBJECT
        chains = [self.reading.supertypes(m) for m in members]
        common = next((t for t in chains[0] if all(t in c for c in chains[1:])), OBJECT)
        self.warn(
            "either-type",
            f"in {what}, (either {' '.join(members)}) is read as their common supertype '{common}'",
            tp.pos,
        )
        return common

    def _split_dash_types(self, items: list[SExpr], what: str) -> list[SExpr]:
        """`?x -ball` written for `?x - ball`: split; warning when lenient, error when strict."""
        out: list[SExpr] = []
        for item in items:
            if (
                isinstance(item, Symbol)
                and len(item.text) > 1
                and item.text[0] == "-"
                and item.text[1].isalpha()
            ):
                self.repair(
                    "repair-whitespace",
                    f"missing whitespace in '{item.raw}' in {what}",
                    f"read as '- {item.raw[1:]}'",
                    item.pos,
                )
                # Split in strict mode too (the error is recorded): otherwise the one defect
                # is reported a second time as "expected a ?variable, got '-ball'".
                out.append(Symbol("-", "-", item.pos))
                out.append(Symbol(item.text[1:], item.raw[1:], item.pos))
                continue
            out.append(item)
        return out

    def atom(self, lst: SList, context: str) -> Atom | None:
        """An atom `(p t1 t2)`; lenient mode drops `- type` written inside it."""
        if not lst.items:
            self.error("syntax", f"empty atom in {context}", lst.pos)
            return None
        head = lst.items[0]
        if not isinstance(head, Symbol):
            self.error("syntax", f"expected a predicate name in {context}", lst.pos)
            return None
        if head.text[0] in "?:" or head.text == "-":
            self.error(
                "syntax", f"expected a predicate name in {context}, got '{head.raw}'", head.pos
            )
            return None
        args: list[str] = []
        items = lst.items[1:]
        i = 0
        while i < len(items):
            item = items[i]
            if isinstance(item, SList):
                self.error("syntax", f"nested list inside atom '{head.raw}' in {context}", item.pos)
                return None
            if item.text == "-" and args:
                tp = items[i + 1] if i + 1 < len(items) else None
                tname = str(tp) if isinstance(tp, Symbol) else "?"
                self.repair(
                    "repair-typed-atom",
                    f"type '- {tname}' written inside atom '{head.raw}'",
                    "removed",
                    item.pos,
                )
                i += 2
                continue
            args.append(item.text)
            i += 1
        return Atom(head.text, tuple(args), lst.pos)

    def condition(self, expr: SExpr, out: list[Literal], context: str, goal: bool = False) -> None:
        """Flatten a conjunctive condition into literals; report unsupported constructs.

        Iterative (a work list, not recursion), in the order of the text."""
        # `()` is the empty condition of an action; Fast Downward refuses it as a goal and
        # inside a conjunction (lenient reading drops it there).
        todo: list[tuple[SExpr, bool]] = [(expr, goal)]
        while todo:
            part, nested = todo.pop()
            if nested and isinstance(part, SList) and not part.items:
                self._empty_list(part, context)
                continue
            subs = self._condition_part(part, out, context)
            todo.extend((sub, True) for sub in reversed(subs))

    def _empty_list(self, lst: SList, context: str) -> None:
        where = "as the goal" if context == "goal" else f"inside a conjunction in {context}"
        self.repair("repair-empty-list", f"empty list '()' {where}", "ignored", lst.pos)

    def _condition_part(self, expr: SExpr, out: list[Literal], context: str) -> list[SExpr]:
        """Read one part of a condition; returns the parts of a conjunction to read next."""
        if isinstance(expr, Symbol):
            self.error("syntax", f"expected a condition in {context}, got '{expr.raw}'", expr.pos)
            return []
        head = expr.head
        if head is None:
            if expr.items:
                self.error("syntax", f"expected a condition in {context}", expr.pos)
            return []
        if head == "and":
            return expr.items[1:]
        if head == "not":
            self._negated_condition(expr, out, context)
        elif head in _UNSUPPORTED_GD:
            self.unsupported(_UNSUPPORTED_GD[head], expr.pos)
        elif head == EQUALITY and any(isinstance(x, SList) for x in expr.items[1:]):
            self.unsupported("numeric comparison (=)", expr.pos)
        else:
            atom = self.atom(expr, context)
            if atom is not None:
                self._note_atom(atom, negative=False)
                out.append(Literal(atom, True))
        return []

    def _negated_condition(self, expr: SList, out: list[Literal], context: str) -> None:
        if len(expr.items) != 2 or not isinstance(expr.items[1], SList):
            self.error("syntax", f"'not' takes one atom in {context}", expr.pos)
            return
        inner = expr.items[1]
        if inner.head in _UNSUPPORTED_GD or inner.head in ("and", "not"):
            self.unsupported(f"negated '{inner.head}'", inner.pos)
            return
        atom = self.atom(inner, context)
        if atom is not None:
            self._note_atom(atom, negative=True)
            out.append(Literal(atom, False))

    def _note_atom(self, atom: Atom, negative: bool) -> None:
        if atom.predicate == EQUALITY:
            self.used_equality = True
        if negative:
            self.used_negative = True

    def effect(self, expr: SExpr, out: list[Literal], costs: list[Cost], context: str) -> None:
        """Flatten a conjunctive effect into literals and action-cost increments (iterative)."""
        todo: list[tuple[SExpr, bool]] = [(expr, False)]
        while todo:
            part, nested = todo.pop()
            if nested and isinstance(part, SList) and not part.items:
                self._empty_list(part, context)
                continue
            subs = self._effect_part(part, out, costs, context)
            todo.extend((sub, True) for sub in reversed(subs))

    def _effect_part(
        self, expr: SExpr, out: list[Literal], costs: list[Cost], context: str
    ) -> list[SExpr]:
        """Read one part of an effect; returns the parts of a conjunction to read next."""
        if isinstance(expr, Symbol):
            self.error("syntax", f"expected an effect in {context}, got '{expr.raw}'", expr.pos)
            return []
        head = expr.head
        if head is None:
            if expr.items:
                self.error("syntax", f"expected an effect in {context}", expr.pos)
            return []
        if head == "and":
            return expr.items[1:]
        if head in ("forall", "when"):
            self.unsupported(_UNSUPPORTED_GD[head], expr.pos)
        elif head in ("probabilistic", "oneof"):
            self.unsupported(f"non-deterministic effect ({head})", expr.pos)
        elif head in _NUMERIC_EFFECTS:
            cost = self._cost(expr) if head == "increase" else None
            if cost is None:
                self.unsupported(f"numeric effect ({head})", expr.pos)
            else:
                costs.append(cost)
        elif head == "not":
            self._negated_effect(expr, out, context)
        else:
            atom = self.atom(expr, context)
            if atom is not None:
                out.append(Literal(atom, True))
        return []

    def _negated_effect(self, expr: SList, out: list[Literal], context: str) -> None:
        if len(expr.items) != 2 or not isinstance(expr.items[1], SList):
            self.error("syntax", f"'not' takes one atom in {context}", expr.pos)
            return
        atom = self.atom(expr.items[1], context)
        if atom is not None:
            out.append(Literal(atom, False))

    def _cost(self, expr: SList) -> Cost | None:
        # (increase (total-cost) 5) or (increase (total-cost) (f ?a ?b))
        if len(expr.items) != 3:
            return None
        target, amount = expr.items[1], expr.items[2]
        if not (isinstance(target, SList) and target.head == TOTAL_COST and len(target.items) == 1):
            return None
        self.used_costs = True
        if isinstance(amount, Symbol):
            try:
                value = int(amount.text)
            except ValueError:
                try:
                    fvalue = float(amount.text)
                except ValueError:
                    return None
                if fvalue != int(fvalue):
                    return None
                value = int(fvalue)
            if value < 0:
                self.error("syntax", "negative action cost", amount.pos)
            return value
        fn = self.atom(amount, "action cost")
        return fn

    def requirements(self, lst: SList) -> set[str]:
        reqs: set[str] = set()
        for item in lst.items[1:]:
            if not isinstance(item, Symbol) or not item.text.startswith(":"):
                self.error("syntax", "expected a :requirement keyword", item.pos)
                continue
            if item.text not in KNOWN_REQUIREMENTS:
                self.repair(
                    "repair-unknown-requirement",
                    f"unknown requirement '{item.raw}'",
                    "dropped",
                    item.pos,
                )
                continue
            if item.text not in PLANNER_REQUIREMENTS:
                self.repair(
                    "repair-requirement-refused",
                    f"requirement '{item.raw}' is refused by the planner (Fast Downward)",
                    "dropped",
                    item.pos,
                )
                continue
            if item.text not in SUPPORTED_REQUIREMENTS:
                self.warn(
                    "requirement-outside-subset",
                    f"requirement '{item.raw}' is declared; only constructs outside the "
                    "supported subset that are actually used are errors",
                    item.pos,
                )
            reqs.add(item.text)
        return reqs

    def complete_requirements(self, declared: set[str], pos: SourcePos | None) -> frozenset[str]:
        needed = {":strips"}
        if self.used_types:
            needed.add(":typing")
        if self.used_negative:
            needed.add(":negative-preconditions")
        if self.used_equality:
            needed.add(":equality")
        if self.used_costs:
            needed.add(":action-costs")
        implied = set(declared)
        if ":adl" in declared:
            implied |= {":strips", ":typing", ":negative-preconditions", ":equality"}
        missing = sorted(needed - implied - ({":strips"} if declared else set()))
        if not declared:
            self.warn(
                "missing-requirements",
                "no :requirements section; added " + " ".join(sorted(needed)),
                pos,
            )
            return frozenset(needed)
        if missing:
            self.warn(
                "missing-requirements",
                "requirements used but not declared: " + " ".join(missing) + " (added)",
                pos,
            )
        return frozenset(declared | set(missing))

    def header(self, form: SList, kind: str) -> str | None:
        """Check `(define (kind NAME) ...)` and return NAME."""
        if form.head != "define" or len(form.items) < 2 or not isinstance(form.items[1], SList):
            self.error("syntax", f"expected (define ({kind} NAME) ...)", form.pos)
            return None
        hdr = form.items[1]
        if hdr.head != kind or len(hdr.items) != 2 or not isinstance(hdr.items[1], Symbol):
            found = hdr.head or "?"
            self.error("syntax", f"expected ({kind} NAME), found ({found} ...)", hdr.pos)
            return None
        return hdr.items[1].text

    def sections(self, form: SList) -> list[SList]:
        out = []
        for item in form.items[2:]:
            if not isinstance(item, SList) or not (item.head or "").startswith(":"):
                self.error("syntax", "expected a (:section ...) here", item.pos)
                continue
            out.append(item)
        return out

    # -- domain ----------------------------------------------------------------------------
    def domain(self, form: SList) -> Domain | None:
        name = self.header(form, "domain")
        if name is None:
            return None
        dom = Domain(name=name, pos=form.pos)
        self.reading = dom
        declared_reqs: set[str] = set()
        seen_sections: dict[str, SourcePos] = {}
        raw_predicates: list[Predicate] = []
        handlers: dict[str, Callable[[SList, Domain], None]] = {
            ":types": self.types,
            ":constants": self.constants,
            ":functions": self.functions,
            ":action": self.add_action,
        }
        for sec in self.sections(form):
            head = sec.head or ""
            self._note_section(
                head, sec, seen_sections, (":action", ":derived", ":durative-action")
            )
            if head == ":requirements":
                declared_reqs |= self.requirements(sec)
            elif head == ":predicates":
                raw_predicates += self.predicates(sec)
            elif head in _UNSUPPORTED_SECTIONS:
                self.unsupported(_UNSUPPORTED_SECTIONS[head], sec.pos)
            elif head in handlers:
                handlers[head](sec, dom)
            else:
                self.error("syntax", f"unknown domain section '{head}'", sec.pos)
        self.add_predicates(dom, raw_predicates)
        if not self.lenient:
            self.domain_layout(seen_sections)
        if ":typing" in declared_reqs:
            self.used_types = True
        if self.lenient:
            self.declare_parent_types(dom)
        dom.requirements = self.complete_requirements(declared_reqs, form.pos)
        if self.lenient:
            self.declare_used_predicates(dom)
            self.infer_parameter_types(dom)
        return dom

    def domain_layout(self, seen: dict[str, SourcePos]) -> None:
        """Strict: declarations (requirements, types, constants, predicates, functions) come
        before the first action, as Fast Downward reads them."""
        actions = [pos for head, pos in seen.items() if head in _ACTION_SECTIONS]
        if not actions:
            return
        first = min(actions, key=lambda p: (p.line, p.column))
        for head, pos in seen.items():
            if head not in _ACTION_SECTIONS and (pos.line, pos.column) > (first.line, first.column):
                self.error(
                    "section-order",
                    f"({head} ...) must come before the first action (line {first.line})",
                    pos,
                )

    def _note_section(
        self,
        head: str,
        sec: SList,
        seen: dict[str, SourcePos],
        repeatable: tuple[str, ...] = (),
    ) -> None:
        """Report a section given twice (a repair: its contents are merged)."""
        if head not in repeatable and head in seen:
            self.repair(
                "repair-duplicate-section",
                f"section '{head}' appears again (first at line {seen[head].line})",
                "merged",
                sec.pos,
            )
        seen.setdefault(head, sec.pos)

    def types(self, sec: SList, dom: Domain) -> None:
        for t in self.typed_list(sec.items[1:], ":types", variables=False):
            if t.name in RESERVED_TYPES:
                self.error(
                    "reserved-name",
                    f"'{t.name}' is a reserved type (of numeric fluents) and cannot be declared",
                    t.pos,
                )
                continue
            if t.name in dom.types and dom.types[t.name] != t.type:
                self.warn(
                    "duplicate-type",
                    f"type '{t.name}' declared twice, with parents "
                    f"'{dom.types[t.name]}' and '{t.type}'; the last is kept",
                    t.pos,
                )
            if t.name != OBJECT:
                dom.types[t.name] = t.type
                if t.pos:
                    dom.type_pos.setdefault(t.name, t.pos)
        self.used_types = True

    def constants(self, sec: SList, dom: Domain) -> None:
        self.names(sec, "constant", dom.constants, dom.constant_pos)

    def names(
        self, sec: SList, kind: str, table: dict[str, str], positions: dict[str, SourcePos]
    ) -> None:
        """Typed names of (:constants ...) or (:objects ...); a name given twice is a repair
        (the last type is kept, the position of the first)."""
        for tn in self.typed_list(sec.items[1:], f":{kind}s", variables=False):
            if tn.name in table:
                self.repair(
                    f"repair-duplicate-{kind}",
                    f"{kind} '{tn.name}' declared twice",
                    "the last type is kept",
                    tn.pos,
                )
            table[tn.name] = tn.type
            if tn.pos:
                positions.setdefault(tn.name, tn.pos)

    def predicates(self, sec: SList) -> list[Predicate]:
        out = []
        for item in sec.items[1:]:
            pred = self.predicate_decl(item, ":predicates")
            if pred is not None:
                out.append(pred)
        return out

    def add_predicates(self, dom: Domain, raw_predicates: list[Predicate]) -> None:
        for pred in raw_predicates:
            old = dom.predicates.get(pred.name)
            if old is None:
                dom.predicates[pred.name] = pred
            elif old.arity != pred.arity:
                self.error(
                    "duplicate-predicate",
                    f"predicate '{pred.name}' declared with arity {old.arity} and {pred.arity}",
                    pred.pos,
                )
            else:
                self.warn(
                    "duplicate-predicate", f"predicate '{pred.name}' declared twice", pred.pos
                )

    def add_action(self, sec: SList, dom: Domain) -> None:
        op = self.action(sec)
        if op is None:
            return
        if op.name in dom.operators:
            first = dom.operators[op.name].pos
            self.repair(
                "repair-duplicate-action",
                f"action '{op.name}' defined again (first at line {first.line if first else '?'})",
                "the last definition is kept",
                op.pos,
            )
            del dom.operators[op.name]
        dom.operators[op.name] = op

    def declare_parent_types(self, dom: Domain) -> None:
        """Lenient: a parent type that is never declared itself becomes a subtype of object."""
        for name, parent in sorted(dom.types.items()):
            if parent == OBJECT or parent in dom.types:
                continue
            dom.types[parent] = OBJECT
            pos = dom.type_pos.get(name)
            if pos is not None:
                dom.type_pos.setdefault(parent, pos)
            self.warn(
                "undeclared-type",
                f"type '{name}' has parent '{parent}', which is not declared itself; "
                f"declared '{parent} - object'",
                pos,
            )

    def predicate_decl(self, item: SExpr, where: str) -> Predicate | None:
        if not isinstance(item, SList) or item.head is None:
            self.error("syntax", f"expected (name ?param ...) in {where}", item.pos)
            return None
        params = self.typed_list(
            item.items[1:], f"predicate '{item.head}'", variables=None, either=True
        )
        for p in params:
            if not p.name.startswith("?"):
                self.repair(
                    "repair-parameter-name",
                    f"parameter '{p.name}' of predicate '{item.head}' lacks '?'",
                    f"read as '?{p.name}'",
                    p.pos,
                )
        params = [
            TypedName(p.name if p.name.startswith("?") else "?" + p.name, p.type, p.pos)
            for p in params
        ]
        return Predicate(item.head, tuple(params), item.pos)

    def functions(self, sec: SList, dom: Domain) -> None:
        items = sec.items[1:]
        i = 0
        while i < len(items):
            item = items[i]
            if isinstance(item, Symbol) and item.text == "-":
                tp = items[i + 1] if i + 1 < len(items) else None
                if not (isinstance(tp, Symbol) and tp.text == "number"):
                    self.unsupported("object fluent (non-number function)", item.pos)
                i += 2
                continue
            fn = self.predicate_decl(item, ":functions")
            if fn is not None:
                dom.functions[fn.name] = fn
            i += 1

    def action(self, sec: SList) -> Operator | None:
        items = sec.items[1:]
        if not items or not isinstance(items[0], Symbol):
            self.error("syntax", "action without a name", sec.pos)
            return None
        name = items[0].text
        fields = self.action_fields(items, name)
        params: list[TypedName] = []
        if ":parameters" in fields:
            plist = fields[":parameters"]
            if isinstance(plist, SList):
                params = self.typed_list(plist.items, f"parameters of '{name}'", variables=True)
            else:
                self.error("syntax", f"parameters of '{name}' must be a list", plist.pos)
        pre: list[Literal] = []
        if ":precondition" in fields:
            self.condition(fields[":precondition"], pre, f"precondition of '{name}'")
        eff: list[Literal] = []
        costs: list[Cost] = []
        if ":effect" in fields:
            self.effect(fields[":effect"], eff, costs, f"effect of '{name}'")
        cost: Cost | None = None
        if len(costs) > 1:
            self.unsupported("several total-cost increases in one action", sec.pos)
        elif costs:
            cost = costs[0]
        return Operator(name, tuple(params), frozenset(pre), frozenset(eff), cost, sec.pos)

    def action_fields(self, items: list[SExpr], name: str) -> dict[str, SExpr]:
        """`:key value` pairs after the action's name (the last of a repeated key is kept)."""
        fields: dict[str, SExpr] = {}
        i = 1
        while i < len(items):
            key = items[i]
            if not isinstance(key, Symbol) or not key.text.startswith(":"):
                self.error(
                    "syntax",
                    f"expected :parameters, :precondition or :effect in action '{name}'",
                    key.pos,
                )
                i += 1
                continue
            if i + 1 >= len(items):
                self.error("syntax", f"'{key.raw}' without a value in action '{name}'", key.pos)
                break
            if key.text in fields:
                self.repair(
                    "repair-duplicate-section",
                    f"'{key.text}' given twice in action '{name}'",
                    "the last is kept",
                    key.pos,
                )
            if key.text == ":vars":
                self.unsupported("action variables (:vars)", key.pos)
            elif key.text not in (":parameters", ":precondition", ":effect"):
                self.error("syntax", f"unknown action field '{key.raw}' in '{name}'", key.pos)
            fields[key.text] = items[i + 1]
            i += 2
        return fields

    def declare_used_predicates(self, dom: Domain) -> None:
        """Lenient: declare predicates used but never declared, with the used arity."""
        for op in dom.operators.values():
            types = {p.name: p.type for p in op.parameters}
            for lit in sorted(op.literals(), key=lambda x: x.pos.line if x.pos else 0):
                pred = lit.predicate
                if pred == EQUALITY or pred in dom.predicates:
                    continue
                params = tuple(
                    TypedName(f"?x{k}", types.get(a, dom.constants.get(a, OBJECT)))
                    for k, a in enumerate(lit.args)
                )
                dom.predicates[pred] = Predicate(pred, params, lit.pos)
                self.warn(
                    "undeclared-predicate",
                    f"predicate '{pred}' used in action '{op.name}' but not declared; "
                    f"declared with arity {len(params)}",
                    lit.pos,
                )

    def infer_parameter_types(self, dom: Domain) -> None:
        """Lenient: give untyped parameters of a typed domain the type their uses imply."""
        if not dom.types:
            return
        for name, op in list(dom.operators.items()):
            new_params = []
            changed = False
            for p in op.parameters:
                if p.type != OBJECT:
                    new_params.append(p)
                    continue
                seen: set[str] = set()
                for lit in op.literals():
                    pred = dom.predicates.get(lit.predicate)
                    if pred is None or pred.arity != len(lit.args):
                        continue
                    for arg, tp in zip(lit.args, pred.types):
                        if arg == p.name and tp != OBJECT:
                            seen.add(tp)
                if len(seen) == 1:
                    tp = seen.pop()
                    self.warn(
                        "untyped-parameter",
                        f"parameter '{p.name}' of '{name}' has no type; typed '{tp}' from its use",
                        p.pos,
                    )
                    new_params.append(TypedName(p.name, tp, p.pos))
                    changed = True
                else:
                    new_params.append(p)
            if changed:
                dom.operators[name] = Operator(
                    op.name, tuple(new_params), op.precondition, op.effect, op.cost, op.pos
                )

    # -- problem ---------------------------------------------------------------------------
    def problem(self, form: SList) -> Problem | None:
        name = self.header(form, "problem")
        if name is None:
            return None
        prob = Problem(name=name, domain_name="", pos=form.pos)
        declared_reqs: set[str] = set()
        seen: dict[str, SourcePos] = {}
        init: list[Atom] = []
        goal: list[Literal] = []
        for sec in self.sections(form):
            head = sec.head or ""
            self._note_section(head, sec, seen)
            if head == ":domain":
                prob.domain_name = self.domain_ref(sec) or prob.domain_name
            elif head == ":requirements":
                declared_reqs |= self.requirements(sec)
            elif head == ":objects":
                self.objects(sec, prob)
            elif head == ":init":
                self.init(sec, init, prob)
            elif head == ":goal":
                self.goal(sec, goal)
            elif head == ":metric":
                prob.metric = self.metric(sec)
            elif head == ":constraints":
                self.unsupported("constraints (:constraints)", sec.pos)
            else:
                self.error("syntax", f"unknown problem section '{head}'", sec.pos)
        if not prob.domain_name and ":domain" not in seen:
            # Lenient: the caller knows the domain and addresses the problem to it.
            self.repair(
                "repair-missing-domain",
                "problem has no (:domain NAME)",
                "read as a problem of the domain it is given with",
                form.pos,
            )
        self.problem_layout(form, list(seen.items()))
        prob.init = frozenset(init)
        prob.goal = frozenset(goal)
        prob.requirements = frozenset(declared_reqs)
        return prob

    def problem_layout(self, form: SList, sections: list[tuple[str, SourcePos]]) -> None:
        """The sections Fast Downward needs, in the order it reads them: (:domain) first,
        then optional (:requirements) and (:objects), then (:init) and (:goal), then an optional
        (:metric). Strict reading reports a missing or misplaced section; lenient reading
        warns about a missing (:init)/(:goal) (read as empty; the canonical text has them)."""
        heads = [h for h, _ in sections]
        for needed in (":init", ":goal"):
            if needed not in heads:
                self.repair(
                    f"repair-missing-{needed[1:]}",
                    f"problem has no ({needed} ...)",
                    "read as empty",
                    form.pos,
                )
        if self.lenient:
            return
        rank = {h: k for k, h in enumerate(_PROBLEM_ORDER)}
        last = -1
        for head, pos in sections:
            if head not in rank:
                continue
            if rank[head] < last:
                after = _PROBLEM_ORDER[last]
                self.error(
                    "section-order",
                    f"({head} ...) must come before ({after} ...) (the order of PDDL problems)",
                    pos,
                )
            last = max(last, rank[head])

    def domain_ref(self, sec: SList) -> str | None:
        """The NAME of `(:domain NAME)`."""
        if len(sec.items) == 2 and isinstance(sec.items[1], Symbol):
            return sec.items[1].text
        self.error("syntax", "expected (:domain NAME)", sec.pos)
        return None

    def goal(self, sec: SList, out: list[Literal]) -> None:
        if len(sec.items) > 2:
            self.repair(
                "repair-goal-and",
                f"(:goal ...) takes one condition, it has {len(sec.items) - 1}",
                "read as their conjunction (and ...)",
                sec.pos,
            )
        elif len(sec.items) != 2:
            self.error(
                "syntax", "(:goal ...) takes one condition, e.g. (:goal (and (on a b)))", sec.pos
            )
        for item in sec.items[1:]:
            self.condition(item, out, "goal", goal=True)

    def objects(self, sec: SList, prob: Problem) -> None:
        self.names(sec, "object", prob.objects, prob.object_pos)

    def init(self, sec: SList, out: list[Atom], prob: Problem) -> None:
        negated: list[SList] = []
        self._init_facts(sec, out, prob, negated)
        facts = set(out)
        for lst in negated:
            atom = self.atom(lst, ":init")
            if atom is not None and atom in facts:
                self.error("contradictory-init", f"{atom} is both true and false in :init", lst.pos)

    def _init_facts(self, sec: SList, out: list[Atom], prob: Problem, negated: list[SList]) -> None:
        for item in sec.items[1:]:
            if not isinstance(item, SList):
                self.error("syntax", f"expected a fact in :init, got '{item.raw}'", item.pos)
                continue
            if item.head == EQUALITY and len(item.items) == 3 and isinstance(item.items[1], SList):
                fn = self.atom(item.items[1], ":init")
                val = item.items[2]
                if fn is None or not isinstance(val, Symbol):
                    self.error("syntax", "expected (= (function args) number)", item.pos)
                    continue
                try:
                    fval = float(val.text)
                except ValueError:
                    self.error("syntax", f"'{val.raw}' is not a number", val.pos)
                    continue
                if fval != int(fval):
                    self.unsupported("non-integer function value", val.pos)
                    continue
                prob.function_values[fn] = int(fval)
                continue
            if item.head == "not":
                self.warn(
                    "negative-init", "negative fact in :init ignored (closed world)", item.pos
                )
                if not self.lenient and len(item.items) == 2 and isinstance(item.items[1], SList):
                    negated.append(item.items[1])
                continue
            if item.head in ("and", "forall", "when"):
                self.unsupported(f"'{item.head}' in :init", item.pos)
                continue
            atom = self.atom(item, ":init")
            if atom is not None:
                out.append(atom)

    def metric(self, sec: SList) -> str | None:
        parts = sec.items[1:]
        if (
            len(parts) == 2
            and isinstance(parts[0], Symbol)
            and parts[0].text == "minimize"
            and isinstance(parts[1], SList)
            and parts[1].head == TOTAL_COST
            and len(parts[1].items) == 1
        ):
            return "minimize (total-cost)"
        self.unsupported("metric other than (minimize (total-cost))", sec.pos)
        return None


def _case_diagnostics(
    variants: dict[str, dict[str, SourcePos]], file: str | None
) -> list[Diagnostic]:
    out = []
    for low, spellings in sorted(variants.items()):
        if len(spellings) > 1 and not low.startswith(":") and low not in _KEYWORDS:
            names = ", ".join(sorted(spellings))
            second = sorted(spellings.values(), key=lambda p: (p.line, p.column))[1]
            out.append(
                Diagnostic.at(
                    Severity.INFO,
                    "case-normalized",
                    f"'{low}' is written as {names}; PDDL names are case-insensitive",
                    second,
                    file,
                )
            )
    return out


def _read(text: str, kind: str, file: str | None, lenient: bool) -> ReadResult:
    parsed = parse_define(text, file=file, lenient=lenient, kind=kind)
    diags = list(parsed.diagnostics)
    model: Domain | Problem | None = None
    if parsed.form is not None:
        builder = _Builder(file, lenient, diags)
        model = builder.domain(parsed.form) if kind == "domain" else builder.problem(parsed.form)
    diags.extend(_case_diagnostics(parsed.case_variants, file))
    return ReadResult(model, sort_diagnostics(diags))


def parse_domain(text: str, file: str | None = None, lenient: bool = True) -> ReadResult:
    """Read domain text; never raises for bad content, reports it in the diagnostics."""
    return _read(text, "domain", file, lenient)


def parse_problem(text: str, file: str | None = None, lenient: bool = True) -> ReadResult:
    """Read problem text; never raises for bad content, reports it in the diagnostics."""
    return _read(text, "problem", file, lenient)


def read_text(path: str | Path) -> str:
    """Read a PDDL or plan file (size-limited, see `unidomain.files.read_text_limited`).

    Raises InputError naming the file when it is missing, not a regular file (directory, FIFO,
    device) or larger than the input limit (`UNIDOMAIN_MAX_INPUT_MB`, 16 MB by default).
    """
    return read_text_limited(path)


def _raise_on_errors(result: ReadResult, what: str) -> None:
    if result.model is None or has_errors(result.diagnostics):
        errors = [d for d in result.diagnostics if d.is_error]
        first = str(errors[0]) if errors else f"cannot read {what}"
        more = f" (and {len(errors) - 1} more errors)" if len(errors) > 1 else ""
        raise PDDLError(first + more, result.diagnostics)


def read_domain(path: str | Path, lenient: bool = True) -> Domain:
    """Read a domain file; raises PDDLError (with diagnostics) when it has errors."""
    result = parse_domain(read_text(path), str(path), lenient)
    _raise_on_errors(result, "domain")
    assert isinstance(result.model, Domain)
    return result.model


def read_problem(path: str | Path, lenient: bool = True) -> Problem:
    """Read a problem file; raises PDDLError (with diagnostics) when it has errors."""
    result = parse_problem(read_text(path), str(path), lenient)
    _raise_on_errors(result, "problem")
    assert isinstance(result.model, Problem)
    return result.model
