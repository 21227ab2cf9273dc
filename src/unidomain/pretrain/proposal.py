"""Reading domain text out of model answers: action fragments, predicates, types, whole domains.

Proposal answers add an operator (and maybe predicates) per keyframe transition; they are kept
as text fragments and assembled into the draft domain D0, so that a broken fragment still
reaches the revision call and our checks, which report it with its line.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from unidomain.llm.errors import ExtractionError
from unidomain.llm.structured import extract_json, extract_pddl
from unidomain.pddl.writer import write_domain
from unidomain.pretrain.jsonforms import (
    PLACEHOLDER_NAMES,
    DomainReading,
    domain_from_json,
    is_placeholder,
)

_FENCE_LINE = re.compile(r"^\s*```[^\n]*$", re.M)
_ACTION_NAME = re.compile(r"\(\s*:action\s+([^\s()]+)", re.I)
_DEFINE_DOMAIN = re.compile(r"\(\s*define\s*\(\s*domain\b", re.I)
_TOKEN = re.compile(r"[^\s()]+")
# `(define (action NAME) :parameters ...)`: a whole-file wrapper written around one action.
_DEFINE_ACTION = re.compile(r"\(\s*define\s*\(\s*(?:action|:action)\s+([^\s()]+)\s*\)", re.I)
_ELLIPSIS = re.compile(r"\.\.\.|…")


def _head_pattern(head: str) -> re.Pattern[str]:
    return re.compile(r"\(\s*" + re.escape(head) + r"(?=[\s()])", re.I)


def _strip_comments(text: str) -> str:
    return "\n".join(line.split(";", 1)[0] for line in text.splitlines())


def clean_answer(text: str) -> str:
    """An answer without markdown fence lines and `;` comments (positions of lines kept)."""
    return _strip_comments(_FENCE_LINE.sub("", text))


def unwrap_defined_actions(text: str) -> tuple[str, list[str]]:
    """`(define (action NAME) ...)` read as `(:action NAME ...)` (same parentheses balance)."""
    notes = [
        f"read (define (action {m.group(1)}) ...) as (:action {m.group(1)} ...)"
        for m in _DEFINE_ACTION.finditer(text)
    ]
    return _DEFINE_ACTION.sub(lambda m: f"(:action {m.group(1)}", text), notes


def placeholder_reason(form: str) -> str | None:
    """Why a form is a template's placeholder rather than something meant, or None."""
    match = _ACTION_NAME.match(form)
    if _ELLIPSIS.search(form):
        return "it has '...' where names belong"
    if match and match.group(1).lower() in PLACEHOLDER_NAMES:
        return f"'{match.group(1)}' is a placeholder, not an action name"
    return None


@dataclass(frozen=True)
class Form:
    """One `(head ...)` form found in an answer; `closed` says how many `)` we had to add."""

    text: str
    closed: int = 0


def find_forms(text: str, head: str) -> list[Form]:
    """Every `(head ...)` form in `text`, in order.

    A form left open is closed where the next form of the same head starts (or at the end of
    the text), with as many `)` as were missing; `Form.closed` records that repair.
    """
    pattern = _head_pattern(head)
    starts = [m.start() for m in pattern.finditer(text)]
    forms: list[Form] = []
    i = 0
    while i < len(starts):
        start = starts[i]
        limit = starts[i + 1] if i + 1 < len(starts) else len(text)
        depth, pos, end = 0, start, -1
        while pos < limit:
            ch = text[pos]
            if ch == "(":
                depth += 1
            elif ch == ")":
                depth -= 1
                if depth == 0:
                    end = pos + 1
                    break
            pos += 1
        if end < 0:
            body = text[start:limit].rstrip()
            forms.append(Form(body + ")" * max(depth, 0), max(depth, 0)))
        else:
            forms.append(Form(text[start:end]))
            # forms nested inside this one (none for actions) are skipped
            while i + 1 < len(starts) and starts[i + 1] < end:
                i += 1
        i += 1
    return forms


def _inner_items(form: str) -> list[str]:
    """The parenthesised items directly inside `form` (after its head)."""
    items: list[str] = []
    depth = 0
    start = -1
    for pos, ch in enumerate(form):
        if ch == "(":
            depth += 1
            if depth == 2:
                start = pos
        elif ch == ")":
            if depth == 2 and start >= 0:
                items.append(form[start : pos + 1])
                start = -1
            depth -= 1
    return items


def _type_pairs(form: str) -> list[tuple[str, str | None]]:
    """(type, parent) pairs of a `(:types ...)` form; parent None when not given."""
    tokens = _TOKEN.findall(form)[1:]  # drop ':types'
    pairs: list[tuple[str, str | None]] = []
    pending: list[str] = []
    k = 0
    while k < len(tokens):
        tok = tokens[k]
        if tok == "-" and k + 1 < len(tokens):
            pairs.extend((name, tokens[k + 1]) for name in pending)
            pending = []
            k += 2
            continue
        pending.append(tok)
        k += 1
    pairs.extend((name, None) for name in pending)
    return pairs


@dataclass
class Draft:
    """The domain as proposed so far: types, predicate declarations and actions, as text."""

    name: str
    types: dict[str, str | None] = field(default_factory=dict)
    predicates: dict[str, str] = field(default_factory=dict)
    actions: dict[str, str] = field(default_factory=dict)
    repairs: list[str] = field(default_factory=list)
    rejected: list[str] = field(default_factory=list)  # forms left out, and why
    # Names of the prompt's worked example: an action of one of these names that the
    # instruction does not mention is a copy of the example, not part of this demonstration.
    example_actions: frozenset[str] = frozenset()
    instruction: str = ""

    def _echoes_example(self, name: str) -> bool:
        if name not in self.example_actions:
            return False
        words = set(re.findall(r"[a-z]+", self.instruction.lower()))
        return not any(w in words for w in re.split(r"[-_]", name) if len(w) > 2)

    def _add_types(self, text: str, where: str) -> None:
        for form in find_forms(text, ":types"):
            for name, parent in _type_pairs(form.text):
                key = name.lower()
                if is_placeholder(key) or (parent is not None and is_placeholder(parent)):
                    self.rejected.append(f"{where}: type '{name}' is a placeholder; left out")
                    continue
                if key not in self.types or (self.types[key] is None and parent):
                    self.types[key] = parent.lower() if parent else None

    def _add_predicates(self, text: str, where: str) -> None:
        for form in find_forms(text, ":predicates"):
            for item in _inner_items(form.text):
                tokens = _TOKEN.findall(item)
                if not tokens:
                    continue
                if _ELLIPSIS.search(item) or tokens[0].lower() in PLACEHOLDER_NAMES:
                    self.rejected.append(f"{where}: predicate {item} is a placeholder; left out")
                    continue
                self.predicates.setdefault(tokens[0].lower(), " ".join(item.split()))

    def add_answer(self, answer: str, where: str) -> int:
        """Add the types, predicates and actions of one answer; returns the actions found.

        Existing predicates and types are kept (the answer reuses them); an action of an
        existing name replaces it. Forms that repeat the prompt's template (`...`, `NAME`)
        or copy its worked example are left out and listed in `rejected`.
        """
        text, notes = unwrap_defined_actions(clean_answer(answer))
        self.repairs.extend(f"{where}: {n}" for n in notes)
        self._add_types(text, where)
        self._add_predicates(text, where)
        found = 0
        for form in find_forms(text, ":action"):
            match = _ACTION_NAME.match(form.text)
            if match is None:
                continue
            reason = placeholder_reason(form.text)
            if reason is None and self._echoes_example(match.group(1).lower()):
                reason = "it copies the worked example of the prompt"
            if reason is not None:
                head = " ".join(form.text.split())[:60]
                self.rejected.append(f"{where}: {head} repeats the prompt ({reason}); left out")
                continue
            if form.closed:
                self.repairs.append(
                    f"{where}: action '{match.group(1)}' was not closed; "
                    f"added {form.closed} ')' where it ends"
                )
            self.actions[match.group(1).lower()] = form.text.strip()
            found += 1
        return found

    def text(self) -> str:
        """The draft as one PDDL domain (its parts as the model wrote them)."""
        lines = [f"(define (domain {self.name})"]
        reqs = ":strips :negative-preconditions" + (" :typing" if self.types else "")
        lines.append(f"  (:requirements {reqs})")
        if self.types:
            parts = [f"{t} - {p}" if p else t for t, p in self.types.items()]
            lines.append("  (:types " + " ".join(parts) + ")")
        if self.predicates:
            lines.append("  (:predicates")
            lines.extend(f"    {decl}" for decl in self.predicates.values())
            lines.append("  )")
        for action in self.actions.values():
            lines.append("  " + action.replace("\n", "\n  "))
        lines.append(")")
        return "\n".join(lines) + "\n"


def _with_stray_actions(block: str, rest: str) -> tuple[str, list[str]]:
    """`block` with the actions (and types, predicates) written after its end moved inside.

    Small models close the domain early with one `)` too many after an action, or right after
    `(:requirements ...)`; the forms that follow are then outside the `(define ...)` form,
    and would be lost.
    """
    known = {m.group(1).lower() for m in _ACTION_NAME.finditer(block)}
    stray: dict[str, str] = {}
    cleaned, _ = unwrap_defined_actions(clean_answer(rest))
    for form in find_forms(cleaned, ":action"):
        match = _ACTION_NAME.match(form.text)
        if match is None or placeholder_reason(form.text) is not None:
            continue
        if match.group(1).lower() not in known | set(stray):
            stray[match.group(1).lower()] = form.text.strip()
    sections: list[str] = []
    for head in (":types", ":predicates"):
        if _head_pattern(head).search(block) is None:
            sections += [
                f.text.strip() for f in find_forms(cleaned, head) if not _ELLIPSIS.search(f.text)
            ]
    if not stray and not sections:
        return block, []
    end = block.rstrip().rfind(")")
    moved = [*sections, *stray.values()]
    fixed = block[:end].rstrip() + "\n  " + "\n  ".join(moved) + ")\n"
    names = ", ".join([*(s.split()[0].lstrip("(") for s in sections), *stray])
    return fixed, [f"forms after the end of the domain form moved inside it: {names}"]


def domain_from_answer(answer: str, name: str) -> tuple[str, list[str]]:
    """The domain text of a revision or refinement answer, and the repairs made to find it.

    A whole `(define (domain ...))` form is taken as written; one left open is passed on
    from its start so that our reader reports where it breaks; an answer with only
    `(:action ...)` forms is assembled into a domain.
    """
    try:
        block = extract_pddl(answer, "domain")
    except ExtractionError:
        pass
    else:
        return _with_stray_actions(block, answer[answer.find(block) + len(block) :])
    text, _ = unwrap_defined_actions(clean_answer(answer))
    match = _DEFINE_DOMAIN.search(text)
    if match is not None:
        return text[match.start() :].strip() + "\n", []
    draft = Draft(name)
    found = draft.add_answer(answer, "answer")
    if not found:
        return answer, ["the answer has no (define (domain ...)) form and no (:action ...)"]
    return draft.text(), [*draft.repairs, "the answer had no (define (domain ...)); assembled"]


def domain_text_from_answer(
    answer: str, name: str, finish_reason: str | None = "stop"
) -> tuple[str, list[str], str]:
    """The domain of a revision or refinement answer in either form, as PDDL text.

    Returns the text, the repairs made to find it, and the form read (`json` or `pddl`).
    """
    reading = json_domain(answer, name, finish_reason)
    if reading is not None and reading.domain is not None:
        notes = [*reading.repairs, *(f"left out: {d}" for d in reading.dropped)]
        return write_domain(reading.domain), notes, "json"
    text, repairs = domain_from_answer(answer, name)
    return text, repairs, "pddl"


def json_domain(answer: str, name: str, finish_reason: str | None = "stop") -> DomainReading | None:
    """The domain shape of a JSON answer, or None when the answer holds no JSON object."""
    start = answer.find("{")
    paren = answer.find("(")
    if start < 0 or (0 <= paren < start and "(:action" in answer):
        return None
    try:
        data = extract_json(answer, finish_reason)
    except ExtractionError:
        return None
    if isinstance(data, list) and data and isinstance(data[0], dict):
        data = {"actions": data}
    if not isinstance(data, dict):
        return None
    return domain_from_json(data, name)
