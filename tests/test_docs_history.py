"""User docs say what the tool does, not how it got there: no development history in README or docs.

Development history (which session or round changed what, an issue's targets, tuning logs)
belongs in commit messages and in `benchmarks/NOTES.md`, never in `README.md` or `docs/`. The
patterns below catch the phrasings such history takes; each has a planted example that it must
catch, and legitimate sentences that none may catch. The pretraining loop's rounds are written
in words ("its second round"), so that no pattern needs an exception for them.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# (what it catches, pattern, a planted example it must catch); matched case-insensitively.
HISTORY: tuple[tuple[str, str, str], ...] = (
    (
        "numbered development session",
        r"(?<![-\w])sessions?\s+(?:\d+|N)\b",
        "Session 14 made fusion deterministic; sessions 10 and 11 moved recall.",
    ),
    (
        "numbered round",
        r"(?<![-\w])rounds?\s+\d+\b",
        "The rules of round 3 raised operator recall.",
    ),
    (
        "session or round relative to others",
        r"\b(?:last|previous|this|earlier|later|next|end of)\s+(?:sessions?|rounds? of "
        r"(?:work|tuning|development))\b",
        "Rerun in the previous session, when this machine was slower.",
    ),
    (
        "an issue by number",
        r"\bissues?\s*#?\d+\b|(?<![\w&])#\d+\b",
        "As issue 12 asked (see #12), the output is a table.",
    ),
    (
        "an issue's target",
        r"\bthe issue'?s\b|\b(?:issue|our)\s+targets?\b|\btargets?\b[^.\n]{0,30}\b(?:not )?met\b",
        "The issue's target (0.95 recall) is not met.",
    ),
    (
        "tuning-log phrasing",
        r"\btun(?:e|ed|ing)\s+(?:sets?|halves|half|rounds?|logs?|sessions?)\b"
        r"|\btried and dropped\b|\bread once after the last change\b",
        "On the tune set, tried and dropped: refusing look-alikes.",
    ),
)
_COMPILED = [(what, re.compile(pattern, re.I)) for what, pattern, _ in HISTORY]

# Sentences a user doc may well contain: no pattern may catch them.
LEGITIMATE = (
    "One demonstration passes in its second round after the refinement.",
    "At most L rounds (--rounds, default 5); --no-closed-loop runs one round.",
    "unidomain pretrain manifest.jsonl -o out --rounds 3",
    "A plan file names the target of each skill call.",
    "The goal is met when every goal fact holds at the end.",
    "An issue with the input is reported with its file and line.",
    "Each session of the server keeps its own cache.",
    "The sources are split into two halves, printed as tune and holdout.",
    "Use --extra-tune to add 19 more generated sources.",
    "A heading anchor such as formats.md#plan is a link, not an issue.",
)


def user_docs() -> list[Path]:
    """README.md and every page under docs/."""
    return [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def findings(text: str) -> list[tuple[int, str, str]]:
    """(line, what, matched text) for every history phrase in `text`."""
    out = []
    for number, line in enumerate(text.splitlines(), 1):
        for what, rx in _COMPILED:
            for m in rx.finditer(line):
                out.append((number, what, m.group(0)))
    return out


def test_readme_and_docs_name_no_development_history() -> None:
    problems = [
        f"{path.relative_to(ROOT)}:{line}: {what}: {found!r}"
        for path in user_docs()
        for line, what, found in findings(path.read_text(encoding="utf-8"))
    ]
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize(("what", "pattern", "example"), HISTORY, ids=[h[0] for h in HISTORY])
def test_each_pattern_catches_its_planted_example(what: str, pattern: str, example: str) -> None:
    assert re.search(pattern, example, re.I), what
    assert any(w == what for _, w, _ in findings(example))


@pytest.mark.parametrize("sentence", LEGITIMATE)
def test_no_pattern_catches_legitimate_text(sentence: str) -> None:
    assert findings(sentence) == []


def test_a_planted_history_line_in_a_page_is_reported_with_its_line() -> None:
    page = "# Fusion\n\nMerges predicates.\nSession 13 moved operator recall from 0.85.\n"
    assert findings(page) == [(4, "numbered development session", "Session 13")]


def test_readme_is_at_most_350_lines() -> None:
    lines = (ROOT / "README.md").read_text(encoding="utf-8").count("\n")
    assert lines <= 350, f"README.md has {lines} lines (at most 350)"
