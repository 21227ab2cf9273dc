"""Name normalization: one key for every spelling of a name, opposites told apart."""

from __future__ import annotations

import re

import pytest

from unidomain.domains.normalize import Relation, name_key, relation, segment, stem, tokens

SAME = [
    ("on_table", "ontable"),
    ("on_table", "on-table"),
    ("on_table", "is_on_table"),
    ("on_table", "OnTable"),
    ("hand_free", "handempty"),
    ("hand_free", "gripper_empty"),
    ("hand_free", "arm-empty"),
    ("holding", "grasping"),
    ("holding", "robot_holding"),
    ("is_open", "opened"),
    ("is_closed", "shut"),
    ("clear", "nothing_on"),
    ("clear", "nothing_above"),
    ("on", "on_top_of"),
    ("scrunched", "crumpled"),
    ("dirty", "stained"),
    ("shaken", "shaked"),  # a past participle in -en
    ("unshaken", "unshaked"),
    ("above", "over"),  # heights: floors, levels
    ("above", "higher"),
]
APART = [
    ("is_open", "is_closed", Relation.ANTONYM),
    ("locked", "unlocked", Relation.NEGATED),
    ("open", "not_open", Relation.NEGATED),
    ("clean", "dirty", Relation.ANTONYM),
    ("on_table", "on_rack", Relation.OVERLAP),
    ("turned_on", "turned_off", Relation.ANTONYM),
    ("on", "below", Relation.CONVERSE),
    ("over", "under", Relation.ANTONYM),
    ("on", "over", Relation.DISJOINT),
    ("unfolded", "flat", Relation.COMPLEMENT),
    ("in_drawer", "inside", Relation.SUBSET),
    ("holding", "on_table", Relation.DISJOINT),
    # "nothing held" is not holding: the antonym of a free hand, negated, is that hand
    ("nothing_held", "hand_empty", Relation.COMPLEMENT),
    ("nothingheld", "handempty", Relation.COMPLEMENT),
    # "not full" cancels against "empty"; the objects named still differ
    ("shaker_unfilled", "blender_empty", Relation.OVERLAP),
    ("not_open", "closed", Relation.COMPLEMENT),
    # "other than" negates what follows: at other than two hours is not at two hours
    ("counter_at_other_than_two_hours", "counter-at-two-hours", Relation.NEGATED),
    # a number written onto a word tells two parts apart (a `_2` suffix does not: tokens test)
    ("cocktail_part1", "cocktailPart2", Relation.OVERLAP),
    # one word each side besides the negation: nearly the same name, negated
    ("not_sealed_cb1", "closed_cb1", Relation.NEGATED),
    ("not_holding", "holding_block_with_left_hand", Relation.NEGATED),
    # two or more words each side: different names, one negated; nothing certain
    ("ball_lte_total", "orb_not_above_total", Relation.OVERLAP),
]


@pytest.mark.parametrize(("a", "b"), SAME)
def test_spellings_share_a_key(a: str, b: str) -> None:
    assert name_key(a) == name_key(b)
    assert relation(name_key(a), name_key(b)) is Relation.EQUAL


@pytest.mark.parametrize(("a", "b", "rel"), APART)
def test_relations(a: str, b: str, rel: Relation) -> None:
    assert relation(name_key(a), name_key(b)) is rel
    assert name_key(a) != name_key(b)


def test_tokens_and_compounds() -> None:
    assert tokens("robotHandEmpty") == ["robot", "hand", "empty"]
    assert tokens("on-table_2") == ["on", "table"]
    assert tokens("cocktailPart1") == ["cocktail", "part", "1"]
    assert segment("ontable") == ["on", "table"]
    assert segment("handempty") == ["hand", "empty"]
    assert segment("xqzt") == ["xqzt"]
    # A domain's own separated words help split its run-together names.
    assert segment("sinkbasin", {"sink", "basin"}) == ["sink", "basin"]


@pytest.mark.parametrize(
    ("word", "stemmed"),
    [("leftward", "left"), ("upwards", "up"), ("backward", "back"), ("forward", "forward"),
     ("toward", "toward"), ("reward", "reward"), ("steward", "steward")],
)  # fmt: skip
def test_a_direction_with_ward_is_the_direction(word: str, stemmed: str) -> None:
    """`move_leftward` is `move_left`; words that only end in -ward keep it."""
    assert stem(word) == stemmed


def test_loosen_and_tighten_are_antonyms() -> None:
    """Mirrored operators (tyreworld's loosen / tighten) fit each other with the predicates
    swapped; only the antonym names keep them two."""
    assert relation(name_key("loosen"), name_key("tighten")) is Relation.ANTONYM
    assert relation(name_key("nut_loose"), name_key("nut-tight")) is Relation.ANTONYM


def test_every_word_of_the_word_tables_is_one_the_tokenizer_can_produce() -> None:
    """A table entry with `_`, a space or a capital can never match a token: it would be dead."""
    from importlib import resources

    from unidomain.domains.words import table

    folder = resources.files("unidomain.domains.words")
    names = sorted(
        p.name.removesuffix(".toml") for p in folder.iterdir() if p.name.endswith(".toml")
    )
    assert len(names) >= 10
    bad: list[str] = []
    for name in names:
        data = table(name)
        entries: list[str] = list(data.get("words", []))
        entries += [w for pair in data.get("pairs", []) for w in pair]
        entries += [w for ws in data.get("concepts", {}).values() for w in ws]
        entries += [w for phrase in data.get("phrases", {}) for w in phrase.split()]
        entries += [w for row in data.get("skills", []) for p in row["phrases"] for w in p.split()]
        assert entries, f"{name}.toml has no entry this test reads"
        bad += [f"{name}: {w!r}" for w in entries if not re.fullmatch(r"[a-z0-9]+", w)]
    assert bad == []
