"""Commonsense verification of a plan: `{"valid": bool, "violations": [str]}` read leniently."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from unidomain.llm.errors import ExtractionError
from unidomain.llm.structured import extract_json

_TRUE = {"true", "yes", "valid", "ok", "1"}
_FALSE = {"false", "no", "invalid", "0"}
MAX_VERDICT_CHARS = 20_000  # a verdict is a line or two; more is a runaway answer
_VALID_WORD = re.compile(r"\"?valid\"?\s*[:=]\s*\"?(true|false|yes|no)\b", re.I)


@dataclass(frozen=True)
class Verdict:
    """What the verification answer says; `readable` is False when it said nothing usable."""

    valid: bool
    violations: list[str] = field(default_factory=list)
    readable: bool = True
    note: str = ""


def _as_bool(value: Any) -> bool | None:
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, float)):
        return bool(value)
    if isinstance(value, str) and value.strip().lower() in _TRUE | _FALSE:
        return value.strip().lower() in _TRUE
    return None


def _violations(value: Any) -> list[str]:
    if value is None:
        return []
    if isinstance(value, str):
        return [value.strip()] if value.strip() else []
    if isinstance(value, list):
        out = []
        for item in value:
            if isinstance(item, str) and item.strip():
                out.append(item.strip())
            elif isinstance(item, dict) and item:
                out.append("; ".join(f"{k}: {v}" for k, v in item.items()))
        return out
    return [str(value)]


def _from_object(data: dict[str, Any]) -> Verdict | None:
    lowered = {str(k).lower(): v for k, v in data.items()}
    valid = _as_bool(lowered.get("valid"))
    violations = _violations(lowered.get("violations", lowered.get("violation")))
    if valid is None:
        if "violations" not in lowered:
            return None
        valid = not violations
    if not valid and not violations:
        violations = ["the plan was judged invalid without a reason"]
    return Verdict(valid, violations if not valid else [])


def read_verdict(text: str, finish_reason: str | None = "stop") -> Verdict:
    """The verdict of a verification answer: JSON leniently, else a `valid: ...` phrase.

    An answer that says nothing usable (empty, no verdict, cut off, a JSON object without
    `valid` or `violations`) is marked unreadable and is never a pass: the loop asks a
    follow-up turn, then counts it as the failure mode `unreadable_verification`.
    """
    if len(text) > MAX_VERDICT_CHARS:
        return Verdict(
            False,
            [],
            readable=False,
            note=f"unreadable verdict: the answer has {len(text)} characters, far more than a "
            "verdict needs",
        )
    try:
        data = extract_json(text, finish_reason)
    except ExtractionError as exc:
        data = None
        problem = str(exc)
    else:
        problem = "the JSON has no 'valid' field"
    if isinstance(data, list) and data and isinstance(data[0], dict):
        data = data[0]
    if isinstance(data, dict):
        verdict = _from_object(data)
        if verdict is not None:
            return verdict
    match = _VALID_WORD.search(text)
    if match is not None:
        valid = match.group(1).lower() in _TRUE
        reasons = [] if valid else ["the plan was judged invalid (no reasons could be read)"]
        return Verdict(valid, reasons, note="read from a 'valid: ...' phrase, not JSON")
    if not text.strip():
        problem = "the answer is empty"
    return Verdict(False, [], readable=False, note=f"unreadable verdict: {problem}")
