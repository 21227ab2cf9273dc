"""Lenient JSON and PDDL extraction from answers written the way models write them."""

from __future__ import annotations

import pytest
from pydantic import BaseModel, TypeAdapter

from unidomain.llm.errors import ExtractionError
from unidomain.llm.structured import (
    extract_json,
    extract_pddl,
    extract_pddl_blocks,
    parse_structured,
)


class Scene(BaseModel):
    objects: list[str]
    holding: str | None
    confidence: float


CHATTY = """Sure! Looking at the keyframe, I can see the following objects on the table.

```json
{
  "objects": ["red_block", "blue_bowl", "drawer",],  // the drawer is closed
  "holding": null,
  "confidence": 0.82,
}
```

Let me know if you'd like me to describe the spatial relations as well!"""


def test_fenced_json_with_chatter_comments_and_trailing_commas() -> None:
    data = extract_json(CHATTY)
    assert data == {
        "objects": ["red_block", "blue_bowl", "drawer"],
        "holding": None,
        "confidence": 0.82,
    }
    scene = parse_structured(CHATTY, TypeAdapter(Scene))
    assert scene.objects[1] == "blue_bowl"


def test_bare_json_in_prose_skips_brace_prose() -> None:
    text = (
        'I will use the format {like this} you asked for. Here it is: {"objects": ["cup"], '
        '"holding": "cup", "confidence": 1} -- hope this helps.'
    )
    assert extract_json(text)["holding"] == "cup"


def test_string_with_brackets_and_escapes() -> None:
    text = 'Answer: {"note": "the bowl [left] {near} \\"edge\\"", "n": [1, 2]}'
    assert extract_json(text) == {"note": 'the bowl [left] {near} "edge"', "n": [1, 2]}


def test_prefers_json_labelled_fence() -> None:
    text = (
        "Here is the PDDL fragment:\n```lisp\n(on a b)\n```\nand the answer:\n"
        '```json\n["pick", "place"]\n```'
    )
    assert extract_json(text) == ["pick", "place"]


def test_invalid_json_names_line_column_and_quotes_model_text() -> None:
    text = (
        '```json\n{\n  "objects": ["cup", "plate"]\n  "holding": null,\n  "confidence": 0.5\n}\n```'
    )
    with pytest.raises(ExtractionError) as info:
        extract_json(text)
    message = str(info.value)
    assert "line 4, column 3" in message
    assert "Expecting ',' delimiter" in message
    assert '"holding"' in message  # the snippet is the model's own text
    assert not info.value.truncated


def test_truncation_by_unbalanced_brackets_and_by_finish_reason() -> None:
    cut = 'Here you go:\n```json\n{"objects": ["red_block", "blue_b'
    with pytest.raises(ExtractionError, match="incomplete") as info:
        extract_json(cut)
    assert info.value.truncated
    with pytest.raises(ExtractionError, match="cut off by the output token limit") as info:
        extract_json(cut, finish_reason="length")
    assert info.value.truncated


def test_no_json_at_all() -> None:
    with pytest.raises(ExtractionError, match="contains no JSON"):
        extract_json("I'm sorry, but I can't see any objects in this image.")


def test_schema_problems_are_listed_by_field() -> None:
    text = '```json\n{"objects": ["cup", 3], "confidence": "high"}\n```'
    with pytest.raises(ExtractionError) as info:
        parse_structured(text, TypeAdapter(Scene))
    message = str(info.value)
    assert "does not match the required schema" in message
    assert "`objects[1]`: Input should be a valid string (got 3)" in message
    assert "`holding`: Field required" in message
    assert "`confidence`: Input should be a valid number" in message


DOMAIN_ANSWER = """Okay, here is the revised domain. I added a `hand_empty` precondition.

```pddl
(define (domain kitchen)  ; revised
  (:requirements :strips :typing)
  (:types block)
  (:predicates (on_table ?b - block) (holding ?b - block) (hand_empty))
  (:action pick_up
    :parameters (?b - block)
    :precondition (and (on_table ?b) (hand_empty))
    :effect (and (holding ?b) (not (on_table ?b)) (not (hand_empty)))))
```

And a problem to test it:

(define (problem test1) (:domain kitchen)
  (:objects a - block)
  (:init (on_table a) (hand_empty))
  (:goal (holding a)))

The `(define` keyword must come first; a comment like ; (define (domain fake)) is ignored.
"""


def test_pddl_blocks_from_prose_and_fences() -> None:
    blocks = extract_pddl_blocks(DOMAIN_ANSWER)
    assert len(blocks) == 2
    domain = extract_pddl(DOMAIN_ANSWER, "domain")
    assert domain.startswith("(define (domain kitchen)") and domain.endswith("(hand_empty)))))")
    assert "; revised" in domain  # comments inside are kept, parens in them ignored
    problem = extract_pddl(DOMAIN_ANSWER, "problem")
    assert problem.startswith("(define (problem test1)") and problem.endswith("(holding a)))")


def test_pddl_truncated_and_missing() -> None:
    cut = "```pddl\n(define (domain kitchen)\n  (:predicates (on ?a ?b)\n  (:action pick"
    with pytest.raises(ExtractionError, match="line 2 is not closed") as info:
        extract_pddl(cut, "domain")
    assert info.value.truncated
    with pytest.raises(ExtractionError, match="cut off by the output token limit"):
        extract_pddl(cut, "domain", finish_reason="length")
    with pytest.raises(ExtractionError, match="no PDDL"):
        extract_pddl("The domain looks fine to me.")
    only_problem = "(define (problem p) (:domain d) (:init) (:goal (and)))"
    with pytest.raises(ExtractionError, match=r"no \(define \(domain"):
        extract_pddl(only_problem, "domain")
