"""PDDL names from user and model text (issue 9, item 11: `fuse --name "../../evil (x)"`)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from unidomain.pddl import check_domain, is_pddl_name, parse_domain, pddl_name, write_domain
from unidomain.pddl.names import RESERVED_WORDS


@pytest.mark.parametrize(
    ("text", "name"),
    [
        ("../../evil (x)", "evil_x"),
        ("Pick Up", "pick_up"),
        ("put-down", "put-down"),
        ("Café Table", "cafe_table"),
        ("hand_🤖", "hand"),
        ("3 blocks", "n3_blocks"),
        ("and", "and_name"),
        ("number", "number_name"),
        ("a - b", "a_b"),
        ("🤖", "unnamed"),
        ("", "unnamed"),
        ("__--", "unnamed"),
    ],
)
def test_pddl_name_examples(text: str, name: str) -> None:
    assert pddl_name(text) == name
    assert is_pddl_name(name)


def test_fallback() -> None:
    assert pddl_name("???", fallback="meta") == "meta"
    assert pddl_name("???", fallback="bad name") == "unnamed"


@pytest.mark.parametrize("word", sorted(RESERVED_WORDS))
def test_reserved_words_are_not_names(word: str) -> None:
    assert not is_pddl_name(word)
    assert is_pddl_name(pddl_name(word))


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=40))
def test_any_text_becomes_a_name_that_reads_back(text: str) -> None:
    """The result is valid, stable, and a domain with that name (and an action and a
    predicate of that name) reads strictly and checks without an error."""
    name = pddl_name(text)
    assert is_pddl_name(name)
    assert pddl_name(name) == name
    src = (
        f"(define (domain {name}) (:requirements :strips) (:predicates ({name} ?x))\n"
        f"  (:action {name} :parameters (?x) :precondition ({name} ?x) :effect (not ({name} ?x))))"
    )
    res = parse_domain(src, "n.pddl", lenient=False)
    assert res.ok, [str(d) for d in res.diagnostics]
    assert res.model is not None and res.model.name == name
    assert not [d for d in check_domain(res.model) if d.is_error]
    assert write_domain(res.model).startswith(f"(define (domain {name})")
