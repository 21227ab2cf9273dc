"""Tokenizer and s-expression parser with source positions and lenient text extraction."""

from __future__ import annotations

import itertools
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Union

from unidomain.pddl.diagnostics import Diagnostic, Severity
from unidomain.pddl.model import SourcePos

# Keywords that only make sense directly inside a top-level section list.
SECTION_HEADS = frozenset(
    {
        ":requirements",
        ":types",
        ":constants",
        ":predicates",
        ":functions",
        ":action",
        ":durative-action",
        ":derived",
        ":domain",
        ":objects",
        ":init",
        ":goal",
        ":metric",
        ":constraints",
    }
)
ACTION_KEYS = frozenset(
    {":parameters", ":precondition", ":effect", ":duration", ":condition", ":vars"}
)
BOM = "\ufeff"
MAX_DEPTH = 200
"""Deepest list nesting read (`(define` is level 1). Real PDDL needs fewer than 20 levels;
deeper text is refused with a `nesting-too-deep` error at the list that goes past the limit,
so no input can exhaust the stack of the recursive readers downstream."""
_FENCE = re.compile(r"^[ \t]*(```|~~~)[^\n]*$", re.MULTILINE)
_DEFINE = re.compile(r"\(\s*define\b", re.IGNORECASE)
_NAME_CHARS = re.compile(r"[^\s();]+")


@dataclass(frozen=True)
class Symbol:
    """An atom of the s-expression: a name, variable, keyword or number (lower-cased)."""

    text: str
    raw: str
    pos: SourcePos

    def __str__(self) -> str:
        return self.text


@dataclass
class SList:
    """A parenthesised list; `pos` is its opening parenthesis, `end` its closing one."""

    items: list[SExpr]
    pos: SourcePos
    end: SourcePos | None = None

    @property
    def head(self) -> str | None:
        """The lower-cased first symbol, if the list starts with one."""
        if self.items and isinstance(self.items[0], Symbol):
            return self.items[0].text
        return None


SExpr = Union[Symbol, SList]  # noqa: UP007 (a runtime alias)


@dataclass
class ParsedText:
    """The result of parsing one `(define ...)` form out of a text."""

    form: SList | None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    case_variants: dict[str, dict[str, SourcePos]] = field(default_factory=dict)


class _Scanner:
    """Turns text into symbols and parentheses, keeping line and column."""

    def __init__(self, text: str, file: str | None, lenient: bool, diags: list[Diagnostic]):
        self.text = text
        self.file = file
        self.lenient = lenient
        self.diags = diags
        self.case_variants: dict[str, dict[str, SourcePos]] = {}
        self._line_starts = [0]
        for m in re.finditer("\n", text):
            self._line_starts.append(m.end())

    def position(self, offset: int) -> SourcePos:
        """Line and column of a character offset."""
        lo, hi = 0, len(self._line_starts) - 1
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if self._line_starts[mid] <= offset:
                lo = mid
            else:
                hi = mid - 1
        return SourcePos(self.file, lo + 1, offset - self._line_starts[lo] + 1)

    def tokens(self, start: int) -> list[tuple[str, int]]:
        """(token, offset) pairs from `start`; comments dropped, `?` gluing handled."""
        out: list[tuple[str, int]] = []
        text = self.text
        i, n = start, len(text)
        while i < n:
            c = text[i]
            if c in "()":
                out.append((c, i))
                i += 1
            elif c == ";":
                j = text.find("\n", i)
                i = n if j < 0 else j
            elif c.isspace():
                if not c.isascii() and not self.lenient:
                    self.diags.append(
                        Diagnostic.at(
                            Severity.ERROR,
                            "non-ascii",
                            f"non-ASCII white space U+{ord(c):04X}; PDDL text must be ASCII "
                            "outside comments",
                            self.position(i),
                        )
                    )
                i += 1
            else:
                m = _NAME_CHARS.match(text, i)
                assert m is not None
                for piece, off in self._split_glued(m.group(0), i):
                    out.append((piece, off))
                i = m.end()
        return out

    def _split_glued(self, token: str, offset: int) -> list[tuple[str, int]]:
        # `hand_free?r` and `?r?o`: a '?' inside a token starts a new variable. A '?' that
        # ends a token (`on?`, Lisp's predicate style) starts nothing: it is dropped.
        stem = token.rstrip("?")
        if stem not in ("", "?") and stem != token and "?" not in stem[1:]:
            pos = self.position(offset)
            if not self.lenient:
                self.diags.append(
                    Diagnostic.at(
                        Severity.ERROR,
                        "name-question-mark",
                        f"'{token}' ends in '?', which no PDDL name may contain",
                        pos,
                    )
                )
                return [(token, offset)]
            self.diags.append(
                Diagnostic.at(
                    Severity.WARNING,
                    "repair-name-question-mark",
                    f"read '{token}' as '{stem}' (a PDDL name cannot contain '?')",
                    pos,
                )
            )
            return [(stem, offset)]
        cut = [k for k in range(1, len(token)) if token[k] == "?" and token[k - 1] != "?"]
        cut = [k for k in cut if k + 1 < len(token)]
        if not cut:
            return [(token, offset)]
        pos = self.position(offset)
        if not self.lenient:
            self.diags.append(
                Diagnostic.at(
                    Severity.ERROR,
                    "whitespace",
                    f"missing whitespace before '?' in '{token}'",
                    pos,
                )
            )
            return [(token, offset)]
        pieces = []
        bounds = [0, *cut, len(token)]
        for a, b in itertools.pairwise(bounds):
            piece = token[a:b]
            if piece.startswith("??"):  # `empty??b`: one variable, not an empty name
                piece = "?" + piece.lstrip("?")
            pieces.append((piece, offset + a))
        self.diags.append(
            Diagnostic.at(
                Severity.WARNING,
                "repair-whitespace",
                f"split '{token}' into {' '.join(p for p, _ in pieces)} (missing whitespace)",
                pos,
            )
        )
        return pieces

    def symbol(self, raw: str, offset: int) -> Symbol:
        """A lower-cased symbol; remembers spellings so case differences can be reported."""
        low = raw.lower()
        pos = self.position(offset)
        if not raw.isascii() and low not in self.case_variants:
            self.diags.append(
                Diagnostic.at(
                    Severity.ERROR,
                    "non-ascii",
                    f"name '{raw}' has non-ASCII characters; PDDL names must be ASCII "
                    "(Fast Downward refuses any non-ASCII character outside comments)",
                    pos,
                )
            )
        self.case_variants.setdefault(low, {}).setdefault(raw, pos)
        return Symbol(low, raw, pos)


def _blank_fences(text: str, diags: list[Diagnostic], position: Callable[[int], SourcePos]) -> str:
    def repl(m: re.Match[str]) -> str:
        diags.append(
            Diagnostic.at(
                Severity.WARNING,
                "repair-fence",
                "ignored a markdown code fence",
                position(m.start(1)),
            )
        )
        return " " * len(m.group(0))

    return _FENCE.sub(repl, text)


def find_defines(text: str) -> list[int]:
    """Offsets of every `(define` in `text`."""
    return [m.start() for m in _DEFINE.finditer(text)]


def parse_define(
    text: str,
    file: str | None = None,
    lenient: bool = True,
    kind: str | None = None,
) -> ParsedText:
    """Parse the `(define ...)` form of `kind` ('domain' or 'problem') out of `text`.

    Strict mode accepts only comments and whitespace around the form. Lenient mode ignores
    markdown fences and prose around it (recording each repair) and picks the form of the
    requested kind when the text holds several.
    """
    diags: list[Diagnostic] = []
    text = _strip_bom(text, file, lenient, diags)
    scanner = _Scanner(text, file, lenient, diags)
    if lenient:
        text = _blank_fences(text, diags, scanner.position)
        scanner.text = text
    starts = find_defines(text)
    if not starts:
        diags.append(Diagnostic(Severity.ERROR, "syntax", "no '(define' form found", file, 1, 1))
        return ParsedText(None, diags)
    start = starts[0]
    if kind is not None and len(starts) > 1:
        pattern = re.compile(r"\(\s*define\s*\(\s*" + kind + r"\b", re.IGNORECASE)
        for s in starts:
            if pattern.match(text, s):
                start = s
                break
    before = _strip_comments(text[:start])
    if before.strip():
        sev = Severity.WARNING if lenient else Severity.ERROR
        code = "repair-prose" if lenient else "syntax"
        first = len(before) - len(before.lstrip())
        msg = "ignored text before '(define'" if lenient else "unexpected text before '(define'"
        diags.append(Diagnostic.at(sev, code, msg, scanner.position(first)))
    form, end = _parse_form(scanner, start, diags)
    if form is None or end is None:
        return ParsedText(form, diags, scanner.case_variants)
    # Text after the form, up to the next (define ...) form if the text holds several.
    later = [s for s in starts if s >= end]
    stop = later[0] if later else len(text)
    if _strip_comments(text[end:stop]).strip():
        _report_tail(scanner, end, text[:stop], lenient, diags)
    if later:
        sev = Severity.WARNING if lenient else Severity.ERROR
        diags.append(
            Diagnostic.at(
                sev,
                "repair-prose" if lenient else "syntax",
                f"ignored another (define ...) form; only the {kind or 'first'} form is read",
                scanner.position(later[0]),
            )
        )
    return ParsedText(form, diags, scanner.case_variants)


def _strip_bom(text: str, file: str | None, lenient: bool, diags: list[Diagnostic]) -> str:
    """A UTF-8 byte-order mark at the start: lenient reading ignores it with a warning
    (`repair-bom`); strict reading reports an error (`bom`, line 1), since Fast Downward refuses
    the file. It is replaced by a space, so columns stay as they are."""
    if not text.startswith(BOM):
        return text
    if lenient:
        diags.append(
            Diagnostic(
                Severity.WARNING, "repair-bom", "ignored a UTF-8 byte-order mark", file, 1, 1
            )
        )
    else:
        diags.append(
            Diagnostic(
                Severity.ERROR,
                "bom",
                "the file starts with a UTF-8 byte-order mark (not ASCII PDDL)",
                file,
                1,
                1,
            )
        )
    return " " + text[1:]


def _strip_comments(text: str) -> str:
    return re.sub(r";[^\n]*", lambda m: " " * len(m.group(0)), text)


def _report_tail(
    scanner: _Scanner, end: int, text: str, lenient: bool, diags: list[Diagnostic]
) -> None:
    tokens = [(t, off) for t, off in scanner.tokens(end) if off < len(text)]
    tail_keywords = [(t, off) for t, off in tokens if t.lower() in SECTION_HEADS | ACTION_KEYS]
    close_pos = scanner.position(end - 1)
    if tail_keywords:
        kw, off = tail_keywords[0]
        diags.append(
            Diagnostic.at(
                Severity.ERROR,
                "unbalanced-parens",
                f"'{kw}' at line {scanner.position(off).line} is outside the (define ...) "
                f"form, which a ')' at line {close_pos.line} already closed: "
                "there is an extra ')' before that point",
                close_pos,
            )
        )
        return
    first_off = tokens[0][1] if tokens else end
    if lenient:
        diags.append(
            Diagnostic.at(
                Severity.WARNING,
                "repair-prose",
                "ignored text after the (define ...) form",
                scanner.position(first_off),
            )
        )
    else:
        diags.append(
            Diagnostic.at(
                Severity.ERROR,
                "syntax",
                "unexpected text after the (define ...) form",
                scanner.position(first_off),
            )
        )


def _describe(lst: SList) -> str:
    head = lst.head
    if head in (":precondition", ":effect"):
        return head[1:]
    return f"'{head}'" if head else "list"


def _parse_form(
    scanner: _Scanner, start: int, diags: list[Diagnostic]
) -> tuple[SList | None, int | None]:
    """Parse one balanced form starting at `start`; returns it and the offset after it."""
    stack: list[SList] = []
    # What each open list is part of: the keyword preceding it inside its parent (for messages).
    roles: list[str | None] = []
    root: SList | None = None
    reported_unbalanced = False
    for tok, off in scanner.tokens(start):
        if tok == "(":
            if len(stack) >= MAX_DEPTH:
                diags.append(
                    Diagnostic.at(
                        Severity.ERROR,
                        "nesting-too-deep",
                        f"lists nested more than {MAX_DEPTH} levels deep; the text is not read "
                        f"past this '(' (the form starts at line {stack[0].pos.line})",
                        scanner.position(off),
                    )
                )
                return None, None
            _open_list(stack, roles, scanner.position(off))
            continue
        if tok == ")":
            if not stack:
                diags.append(
                    Diagnostic.at(
                        Severity.ERROR,
                        "unbalanced-parens",
                        "unexpected ')'",
                        scanner.position(off),
                    )
                )
                return root, off + 1
            closed = stack.pop()
            roles.pop()
            closed.end = scanner.position(off)
            if not stack:
                return closed, off + 1
            continue
        sym = scanner.symbol(tok, off)
        if not stack:
            continue
        low = sym.text
        is_head = not stack[-1].items
        misplaced = (low in SECTION_HEADS and is_head and len(stack) > 2) or (
            low in ACTION_KEYS and len(stack) > 2
        )
        if misplaced and not reported_unbalanced:
            reported_unbalanced = True
            diags.append(_misplaced_keyword(stack, roles, sym, is_head))
        stack[-1].items.append(sym)
    if stack and not reported_unbalanced:
        diags.append(_never_closed(stack))
    # (when reported_unbalanced, the misplaced keyword already told where a ')' is missing)
    return None, None


def _open_list(stack: list[SList], roles: list[str | None], pos: SourcePos) -> None:
    """Push a new list; its role is the `:keyword` just before it in its parent, if any."""
    role = None
    if stack and stack[-1].items and isinstance(stack[-1].items[-1], Symbol):
        prev = stack[-1].items[-1].text
        if prev.startswith(":"):
            role = prev
    new = SList([], pos)
    if stack:
        stack[-1].items.append(new)
    stack.append(new)
    roles.append(role)


def _misplaced_keyword(
    stack: list[SList], roles: list[str | None], sym: Symbol, is_head: bool
) -> Diagnostic:
    """A section head or action key found too deep: the list that should have been closed."""
    low = sym.text
    # The list that should have been closed: for a section head, the one enclosing the new
    # list; for an action key, the deepest open list.
    culprit_idx = len(stack) - 2 if is_head and low in SECTION_HEADS else len(stack) - 1
    culprit = stack[culprit_idx]
    section_idx = 2 if culprit_idx >= 2 else culprit_idx
    section = stack[section_idx]
    role = roles[section_idx]
    context = ""
    if role in (":precondition", ":effect"):
        action = _action_name(stack[1]) if len(stack) > 1 else None
        context = (
            f" (inside the {role[1:]}"
            + (f" of action '{action}'" if action else "")
            + f" that starts at line {section.pos.line})"
        )
    return Diagnostic.at(
        Severity.ERROR,
        "unbalanced-parens",
        f"'(' opened at line {culprit.pos.line}, column {culprit.pos.column} is "
        f"never closed{context}: '{sym.raw}' at line {sym.pos.line} ends up "
        "inside it; a ')' is missing before that line",
        culprit.pos,
    )


def _never_closed(stack: list[SList]) -> Diagnostic:
    """The end of the text reached with lists still open: the innermost one, described."""
    innermost = stack[-1]
    what = _describe(innermost)
    if len(stack) >= 2 and stack[1].head in (":action", ":durative-action"):
        name = _action_name(stack[1])
        what = f"action '{name}'" if len(stack) == 2 else f"{what} in action '{name}'"
    return Diagnostic.at(
        Severity.ERROR,
        "unbalanced-parens",
        f"'(' of {what} opened at line {innermost.pos.line}, column "
        f"{innermost.pos.column} is never closed (end of file reached)",
        innermost.pos,
    )


def _action_name(lst: SList) -> str | None:
    if len(lst.items) > 1 and isinstance(lst.items[1], Symbol):
        return lst.items[1].text
    return None
