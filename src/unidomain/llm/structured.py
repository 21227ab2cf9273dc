"""Structured answers: lenient JSON and PDDL extraction, schema validation, repair turns."""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum
from typing import Any, Generic, Literal, Protocol, TypeVar

from pydantic import TypeAdapter, ValidationError

from unidomain.errors import InputError
from unidomain.files import check_json_depth
from unidomain.llm.config import JSONMode
from unidomain.llm.errors import ExtractionError, StructuredOutputError
from unidomain.llm.messages import Message, TextPart, assistant, system, user

T = TypeVar("T")


class StructuredLLM(Protocol):
    """What a stage needs from a client: one validated JSON answer per prompt."""

    def complete_json(
        self, prompt: Any, schema: Any, *, stage: str = ..., prompt_id: str | None = ...
    ) -> Any:
        """An object whose `.value` is an instance of `schema`."""
        ...


JSON_INSTRUCTION = "Reply with one JSON value and nothing else: no explanation before or after it."
SCHEMA_INSTRUCTION = "The JSON must conform to this JSON Schema:"
REPAIR_PREFIX = "Your previous answer could not be used."
REPAIR_SUFFIX = "Send the complete corrected JSON again, with no other text."

_FENCE = re.compile(r"```[ \t]*([A-Za-z0-9_+-]*)[^\n]*\n(.*?)(?:\n[ \t]*```|\Z)", re.S)
_OPEN = {"{": "}", "[": "]"}
_BRACKET = re.compile(r"[\[{]")


# ---------------------------------------------------------------------------------------------
# Scanning helpers


def _line_col(text: str, index: int) -> tuple[int, int]:
    line = text.count("\n", 0, index) + 1
    col = index - (text.rfind("\n", 0, index) + 1) + 1
    return line, col


def _snippet(text: str, index: int, width: int = 30) -> str:
    start, end = max(0, index - width), min(len(text), index + width)
    piece = text[start:end].replace("\n", "\\n")
    return ("…" if start > 0 else "") + piece + ("…" if end < len(text) else "")


@dataclass(frozen=True)
class _Segment:
    """A bracketed region of text: closed, or still open when the text ended."""

    start: int
    end: int  # exclusive; len(text) when unclosed
    closed: bool
    unclosed: int  # brackets still open at the end of the text


def _json_segment(text: str, start: int) -> _Segment:
    """Scan from the bracket at `start` to its match, respecting JSON strings."""
    stack: list[str] = []
    in_string = escaped = False
    i = start
    while i < len(text):
        ch = text[i]
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in _OPEN:
            stack.append(_OPEN[ch])
        elif ch in "}]":
            if not stack or stack[-1] != ch:
                return _Segment(start, i + 1, True, 0)  # mismatched: let json.loads explain
            stack.pop()
            if not stack:
                return _Segment(start, i + 1, True, 0)
        i += 1
    return _Segment(start, len(text), False, len(stack) + (1 if in_string else 0))


def _string_end(text: str, start: int) -> int:
    """Index just past the JSON string that opens at `start` (the text's end if unclosed)."""
    i, n = start + 1, len(text)
    while i < n:
        if text[i] == "\\":
            i += 2
        elif text[i] == '"':
            return i + 1
        else:
            i += 1
    return n


def _closes_next(text: str, i: int) -> bool:
    """Whether the next non-blank character from `i` closes an object or array."""
    n = len(text)
    while i < n and text[i] in " \t\r\n":
        i += 1
    return i < n and text[i] in "}]"


def _clean_json(text: str) -> tuple[str, list[int]]:
    """Drop // and /* */ comments and trailing commas outside strings.

    Returns the cleaned text and, for each of its characters, the index it came from, so
    errors can quote the model's own text.
    """
    out: list[str] = []
    origin: list[int] = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch == '"':
            end = _string_end(text, i)
            out.extend(text[i:end])
            origin.extend(range(i, end))
            i = end
        elif text.startswith("//", i):
            newline = text.find("\n", i)
            i = n if newline < 0 else newline
        elif text.startswith("/*", i):
            close = text.find("*/", i + 2)
            i = n if close < 0 else close + 2
        elif ch == "," and _closes_next(text, i + 1):
            i += 1  # trailing comma: drop it
        else:
            out.append(ch)
            origin.append(i)
            i += 1
    return "".join(out), origin


def _candidates(text: str) -> list[tuple[int, str]]:
    """(offset, text) of places JSON may be: fenced blocks (json-labelled first), the whole."""
    labels = ("json", "jsonc", "json5")
    fenced = [(m.group(1).lower(), m.start(2), m.group(2)) for m in _FENCE.finditer(text)]
    ordered = [(at, body) for label, at, body in fenced if label in labels]
    ordered += [(at, body) for label, at, body in fenced if label not in labels]
    return [*ordered, (0, text)]


def extract_json(text: str, finish_reason: str | None = "stop") -> Any:
    """The first JSON value in a model answer, read leniently.

    Accepts code fences, prose before and after, comments and trailing commas. Raises
    ExtractionError saying exactly what is wrong, with `truncated` set when the answer was
    cut off (finish_reason "length" or brackets left open at the end).
    """
    cut_off = finish_reason == "length"
    first_problem: ExtractionError | None = None
    for offset, candidate in _candidates(text):
        pos = 0
        while (match := _BRACKET.search(candidate, pos)) is not None:
            seg = _json_segment(candidate, match.start())
            pos = seg.end  # never look inside a value that was tried as a whole
            body = candidate[seg.start : seg.end]
            if not seg.closed:
                line, col = _line_col(text, offset + seg.start)
                reason = (
                    "the answer was cut off by the output token limit before the JSON was complete"
                    if cut_off
                    else f"the JSON that starts at line {line}, column {col} is incomplete: the "
                    f"answer ends with {seg.unclosed} bracket(s) or string(s) still open"
                )
                first_problem = first_problem or ExtractionError(reason, truncated=True)
                break
            cleaned, origin = _clean_json(body)
            try:
                check_json_depth(cleaned, "the answer")
            except InputError as exc:
                first_problem = first_problem or ExtractionError(str(exc))
                continue
            try:
                return json.loads(cleaned)
            except json.JSONDecodeError as exc:
                # Prose like "{like this}" is skipped; only report what looks like JSON.
                if first_problem is None and len(body) > 2 and ('"' in body or ":" in body):
                    at = origin[exc.pos] if exc.pos < len(origin) else len(body)
                    line, col = _line_col(text, offset + seg.start + at)
                    first_problem = ExtractionError(
                        f"invalid JSON at line {line}, column {col} of the answer: "
                        f"{exc.msg}, near `{_snippet(body, at)}`"
                    )
    if first_problem is not None:
        raise first_problem
    if cut_off:
        raise ExtractionError(
            "the answer was cut off by the output token limit before any JSON appeared",
            truncated=True,
        )
    raise ExtractionError("the answer contains no JSON object or array")


def _loc(loc: Sequence[int | str]) -> str:
    path = ""
    for part in loc:
        path += f"[{part}]" if isinstance(part, int) else (f".{part}" if path else str(part))
    return path or "(top level)"


def format_validation_error(error: ValidationError, limit: int = 12) -> str:
    """Pydantic errors as one line per problem: where, what, and the value found."""
    lines = []
    for item in error.errors()[:limit]:
        got = repr(item.get("input"))
        got = got if len(got) <= 60 else got[:57] + "..."
        where = _loc(item.get("loc", ()))
        if item.get("type") == "missing":
            lines.append(f"- `{where}`: {item['msg']}")
        else:
            lines.append(f"- `{where}`: {item['msg']} (got {got})")
    more = error.error_count() - limit
    if more > 0:
        lines.append(f"- ... and {more} more")
    return "\n".join(lines)


def parse_structured(text: str, adapter: TypeAdapter[T], finish_reason: str | None = "stop") -> T:
    """Extract JSON from `text` and validate it; ExtractionError explains any failure."""
    data = extract_json(text, finish_reason)
    try:
        return adapter.validate_python(data)
    except ValidationError as exc:
        raise ExtractionError(
            "the JSON does not match the required schema:\n" + format_validation_error(exc)
        ) from None


# ---------------------------------------------------------------------------------------------
# Conversations with repair turns


class StructuredStatus(str, Enum):
    """Whether the first answer was usable or a repair turn was needed."""

    OK = "ok"
    REPAIRED = "repaired"


@dataclass(frozen=True)
class StructuredResult(Generic[T]):
    """A validated value, the answer it came from, and what was wrong before it."""

    value: T
    text: str
    status: StructuredStatus
    attempts: int
    problems: tuple[str, ...]
    prompt_id: str


def schema_name(schema: Any) -> str:
    """A name for a json_schema response_format (letters, digits, _ and -)."""
    raw = getattr(schema, "__name__", None) or "answer"
    return re.sub(r"[^A-Za-z0-9_-]", "_", str(raw))[:64] or "answer"


def json_schema_of(adapter: TypeAdapter[Any]) -> dict[str, Any]:
    """The JSON Schema of an adapter's type ({} for Any)."""
    try:
        return adapter.json_schema()
    except Exception:  # some types have no schema; the instruction then omits it
        return {}


def with_instructions(messages: Sequence[Message], schema: dict[str, Any]) -> list[Message]:
    """Add the reply-with-JSON instruction (and the schema) to the system message."""
    text = JSON_INSTRUCTION
    if schema:
        text += f"\n{SCHEMA_INSTRUCTION}\n```json\n{json.dumps(schema, sort_keys=True)}\n```"
    out = list(messages)
    if out and out[0].role == "system":
        first = out[0]
        out[0] = Message("system", (*first.parts, TextPart("\n\n" + text)))
    else:
        out.insert(0, system(text))
    return out


def repair_message(problem: str) -> Message:
    """The follow-up turn that tells the model exactly what was wrong."""
    return user(f"{REPAIR_PREFIX} Problem: {problem}\n{REPAIR_SUFFIX}")


class JSONConversation(Generic[T]):
    """State of one structured request: the messages to send next and the problems so far."""

    def __init__(
        self, messages: Sequence[Message], schema: type[T], *, max_attempts: int, stage: str
    ) -> None:
        self.adapter: TypeAdapter[T] = TypeAdapter(schema)
        self.schema = json_schema_of(self.adapter)
        self.name = schema_name(schema)
        self.messages: list[Message] = with_instructions(messages, self.schema)
        self.max_attempts = max_attempts
        self.stage = stage
        self.problems: list[str] = []
        self.attempts = 0
        self.base_prompt_id: str | None = None

    def response_format(self, mode: JSONMode) -> dict[str, Any] | None:
        """What to put in `response_format` for this server mode (None: prompt only)."""
        if mode in (JSONMode.PROMPT, JSONMode.AUTO):
            return None
        if mode is JSONMode.SCHEMA and self.schema:
            return {
                "type": "json_schema",
                "json_schema": {"name": self.name, "schema": self.schema, "strict": False},
            }
        if mode is JSONMode.OBJECT_SCHEMA and self.schema:
            return {"type": "json_object", "schema": self.schema}
        return {"type": "json_object"}

    def prompt_id(self, given: str | None) -> str | None:
        """The prompt id of the next turn: the caller's, then `<id>#repair<n>`."""
        base = given or self.base_prompt_id
        if base is None or self.attempts == 0:
            return given
        return f"{base}#repair{self.attempts}"

    def feed(
        self, text: str, finish_reason: str | None, prompt_id: str
    ) -> StructuredResult[T] | None:
        """Judge one answer: the result, None after queueing a repair turn, or raise when done."""
        self.attempts += 1
        if self.base_prompt_id is None:
            self.base_prompt_id = prompt_id
        try:
            value = parse_structured(text, self.adapter, finish_reason)
        except ExtractionError as exc:
            problem = str(exc)
            if exc.truncated:
                problem += ". Keep the answer shorter so that it fits."
            self.problems.append(problem)
            if self.attempts >= self.max_attempts:
                raise StructuredOutputError(
                    f"stage '{self.stage}', prompt '{self.base_prompt_id}': no usable JSON "
                    f"after {self.attempts} attempt(s); last problem: {problem}",
                    stage=self.stage,
                    prompt_id=self.base_prompt_id or "",
                    problems=self.problems,
                ) from None
            self.messages = [*self.messages, assistant(text), repair_message(problem)]
            return None
        status = StructuredStatus.REPAIRED if self.problems else StructuredStatus.OK
        return StructuredResult(
            value, text, status, self.attempts, tuple(self.problems), self.base_prompt_id
        )


# ---------------------------------------------------------------------------------------------
# PDDL


_DEFINE = re.compile(r"\(\s*define\s*\(", re.I)
_KIND = re.compile(r"\(\s*define\s*\(\s*(domain|problem)\b", re.I)


def _sexpr_end(text: str, start: int) -> tuple[int, int]:
    """(end index, unclosed count) of the s-expression at `start`, skipping ; comments."""
    depth = 0
    i = start
    while i < len(text):
        ch = text[i]
        if ch == ";":
            nl = text.find("\n", i)
            i = len(text) if nl < 0 else nl
            continue
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth == 0:
                return i + 1, 0
        i += 1
    return len(text), depth


def _in_comment(text: str, index: int) -> bool:
    line_start = text.rfind("\n", 0, index) + 1
    return ";" in text[line_start:index]


def extract_pddl_blocks(text: str, finish_reason: str | None = "stop") -> list[str]:
    """Every complete `(define ...)` form in an answer, in order (fences and prose ignored).

    Raises ExtractionError (truncated) when the last form is never closed.
    """
    blocks: list[str] = []
    pos = 0
    while True:
        match = _DEFINE.search(text, pos)
        if match is None:
            return blocks
        if _in_comment(text, match.start()):
            pos = match.end()
            continue
        end, unclosed = _sexpr_end(text, match.start())
        if unclosed:
            line, _ = _line_col(text, match.start())
            why = (
                "the answer was cut off by the output token limit"
                if finish_reason == "length"
                else "the answer ends"
            )
            raise ExtractionError(
                f"the PDDL (define ...) form that starts at line {line} is not closed: {why} "
                f"with {unclosed} parenthesis(es) still open",
                truncated=True,
            )
        blocks.append(text[match.start() : end])
        pos = end


def extract_pddl(
    text: str, kind: Literal["domain", "problem"] | None = None, finish_reason: str | None = "stop"
) -> str:
    """The first `(define (domain ...))` or `(define (problem ...))` in an answer."""
    blocks = extract_pddl_blocks(text, finish_reason)
    for block in blocks:
        found = _KIND.match(block)
        if kind is None or (found is not None and found.group(1).lower() == kind):
            return block
    what = f"(define ({kind} ...))" if kind else "(define ...)"
    if blocks:
        raise ExtractionError(f"the answer has PDDL but no {what} form")
    raise ExtractionError(f"the answer contains no PDDL {what} form")
