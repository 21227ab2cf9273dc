"""The shipped example PDDL files are canonical (`unidomain fmt --check` passes on them)."""

from __future__ import annotations

from pathlib import Path

import pytest

from unidomain.pddl.api import format_file, format_text, leading_comments

EXAMPLES = Path(__file__).resolve().parents[2] / "data" / "examples"
# Intentionally broken or LLM-style: kept as a model wrote them (the *.llm.txt are not .pddl).
AS_WRITTEN = {"llm/unbalanced-domain.pddl"}


def _shipped() -> list[str]:
    found = sorted(p.relative_to(EXAMPLES).as_posix() for p in EXAMPLES.rglob("*.pddl"))
    return [rel for rel in found if rel not in AS_WRITTEN]


@pytest.mark.parametrize("rel", _shipped())
def test_shipped_example_is_canonical(rel: str) -> None:
    result = format_file(EXAMPLES / rel, lenient=False)
    assert not result.changed, f"run: unidomain fmt -i data/examples/{rel}"


def test_the_broken_examples_stay_broken() -> None:
    for rel in AS_WRITTEN:
        with pytest.raises(Exception, match="never closed"):
            format_file(EXAMPLES / rel)


def test_fmt_keeps_the_comments_at_the_top() -> None:
    text = (
        "\ufeff; A header.\n\n;   second line   \n"
        "(define (problem p) (:domain d) ; no\n(:init) (:goal (and)))"
    )
    assert leading_comments(text) == "; A header.\n\n;   second line\n"
    out = format_text(text)
    assert out.startswith("; A header.\n\n;   second line\n(define (problem p)\n")
    assert "; no" not in out
    assert format_text(out, lenient=False) == out  # canonical text is a fixed point
