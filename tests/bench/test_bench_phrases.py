"""The phrase parser of the 16 skills on paraphrases, with object-name matching."""

from __future__ import annotations

import pytest

from unidomain.bench.phrases import ObjectIndex, PhraseCall, PhraseError, parse_line

OBJECTS = {
    "spoon": "utensil",
    "green_drawer": "drawer",
    "table": "table",
    "towel": "cloth",
    "corn": "food",
    "pot": "pot",
    "lid": "lid",
    "orange_bowl": "bowl",
    "red_block": "block",
    "blue_block": "block",
    "crate": "box",
    "left_corner": "spot",
    "middle_spot": "spot",
    "bookend": "support",
    "book": "book",
    "lamp": "appliance",
    "printer_button": "button",
    "milk_cup": "cup",
}
INDEX = ObjectIndex(OBJECTS)


@pytest.mark.parametrize(
    ("text", "call"),
    [
        ("take the spoon out of the green drawer", ("pick_up", "spoon", "green_drawer")),
        ("Pick up the spoon from the drawer.", ("pick_up", "spoon", "green_drawer")),
        ("grab the spoon", ("pick_up", "spoon", None)),
        ("Step 2: retrieve the spoon from the green_drawer", ("pick_up", "spoon", "green_drawer")),
        ("remove the lid from the pot", ("pick_up", "lid", "pot")),
        ("unstack the red block from the blue block", ("pick_up", "red_block", "blue_block")),
        ("put the corn into the orange bowl", ("put_down", "corn", "orange_bowl")),
        ("place the corn in the bowl", ("put_down", "corn", "orange_bowl")),
        ("set the lid down", ("put_down", "lid", None)),
        ("stack the red block on top of the blue block", ("put_down", "red_block", "blue_block")),
        ("cover the pot with the lid", ("put_down", "lid", "pot")),
        ("open the green drawer", ("open", "green_drawer", None)),
        ("pull open the drawer", ("open", "green_drawer", None)),
        ("shut the drawer", ("close", "green_drawer", None)),
        ("fold the towel", ("fold", "towel", None)),
        ("crumple the towel", ("scrunch", "towel", None)),
        ("wipe the table with the towel", ("wipe", "towel", "table")),
        ("clean the table using the towel", ("wipe", "towel", "table")),
        ("stir the orange bowl with the spoon", ("stir", "spoon", "orange_bowl")),
        (
            "push the crate from the left corner to the middle spot",
            ("push", "crate", "middle_spot"),
        ),
        ("slide the crate to the middle spot", ("slide", "crate", "middle_spot")),
        ("drag the crate to the left corner", ("pull", "crate", "left_corner")),
        ("press the printer button", ("press", "printer_button", None)),
        ("switch on the lamp", ("turn_on", "lamp", None)),
        ("turn the lamp off", ("turn_off", "lamp", None)),
        ("pour the milk cup into the orange bowl", ("pour", "milk_cup", "orange_bowl")),
        ("lean the book against the bookend", ("lean", "book", "bookend")),
    ],
)
def test_paraphrases(text: str, call: tuple[str, str, str | None]) -> None:
    assert parse_line(text, INDEX) == [PhraseCall(*call)]


def test_several_actions_on_a_line_and_it() -> None:
    calls = parse_line("open the drawer, take out the towel and wipe the table with it", INDEX)
    assert calls == [
        PhraseCall("open", "green_drawer", None),
        PhraseCall("pick_up", "towel", None),
        PhraseCall("wipe", "towel", "table"),
    ]


@pytest.mark.parametrize(
    ("text", "kind"),
    [
        ("dance with the towel", "parse_error"),
        ("pick up the banana", "unknown_object"),
        ("pick up the block", "unknown_object"),  # two blocks: ambiguous
    ],
)
def test_errors(text: str, kind: str) -> None:
    with pytest.raises(PhraseError) as exc:
        parse_line(text, INDEX)
    assert exc.value.kind == kind


ROLES = {
    "pick_up": ("spoon", "green_drawer"),
    "put_down": ("corn", "orange_bowl"),
    "open": ("green_drawer", None),
    "close": ("green_drawer", None),
    "fold": ("towel", None),
    "wipe": ("towel", "table"),
    "scrunch": ("towel", None),
    "stir": ("spoon", "orange_bowl"),
    "push": ("crate", "middle_spot"),
    "slide": ("crate", "left_corner"),
    "press": ("printer_button", None),
    "turn_on": ("lamp", None),
    "turn_off": ("lamp", None),
    "pull": ("crate", "left_corner"),
    "pour": ("milk_cup", "orange_bowl"),
    "lean": ("book", "bookend"),
}


@pytest.mark.parametrize("verb", sorted(ROLES))
def test_reads_back_the_words_online_planning_gives(verb: str) -> None:
    from unidomain.domains import SKILLS
    from unidomain.online.skills import phrase

    assert set(ROLES) == set(SKILLS)
    obj, target = ROLES[verb]
    words = phrase(verb, obj, target, OBJECTS.get(target or ""))
    assert parse_line(words, INDEX) == [PhraseCall(verb, obj, target)], words
