"""Object identifiers in names (`closed-sd1`, `updatedcb2`): different ones, different facts."""

from __future__ import annotations

import re
from functools import lru_cache

from unidomain.domains.normalize import base_word, segment
from unidomain.fusion.judges.structural.thesaurus import load_thesaurus

_SPLIT = re.compile(r"[^A-Za-z0-9]+")
# letters written onto a number: the identifier's code, with whatever word was run into it
_CODED = re.compile(r"([A-Za-z]*)([0-9]+)")
# the shortest common tail two run-together codes must share (`closedsd` / `sealedsd`)
_SHARED_TAIL = 2


def is_word(token: str) -> bool:
    """Whether a token is a word (the normalizer's robot vocabulary or WordNet), not a code."""
    return base_word(token) or load_thesaurus().known(token)


@lru_cache(maxsize=8192)
def identifiers(name: str) -> tuple[tuple[str, str], ...]:
    """(code, digits) of each number written onto a code in `name`, sorted: `sd1` in
    `not_closed_sd1`, (`closedsd`, `2`) in `closedsd2`. A number on a word (`part1`, `done0`
    for `done_0`, `cocktailpart1`) or after a separator (`on_table_2`) is an ordinal or a
    uniqueness suffix, no object."""
    found = set()
    for chunk in _SPLIT.split(name.lstrip("?")):
        for m in _CODED.finditer(chunk):
            code = m.group(1).lower()
            if code and not is_word(code) and not _words(code):
                found.add((code, m.group(2).lstrip("0") or "0"))
    return tuple(sorted(found))


def _words(letters: str) -> bool:
    """Whether run-together letters are words only (`cocktailpart`), no code. WordNet
    splits codes too (`sealsd`: sea, lsd), so the last piece must be a word the normalizer
    knows or one of four letters or more: codes are short."""
    pieces = segment(letters)
    if len(pieces) == 1:
        pieces = list(load_thesaurus().pieces(letters))
    return bool(pieces) and (base_word(pieces[-1]) or len(pieces[-1]) >= 4)


def _tail(a: str, b: str) -> int:
    """How many trailing letters two strings share."""
    n = 0
    while n < min(len(a), len(b)) and a[-1 - n] == b[-1 - n]:
        n += 1
    return n


def _same_code(a: str, b: str) -> bool:
    """Whether two codes can name one object: one ends the other (`sd` in `closedsd`), or,
    both run together with words, they share a tail (`closedsd` / `sealedsd`)."""
    if a.endswith(b) or b.endswith(a):
        return True
    return min(len(a), len(b)) > _SHARED_TAIL and _tail(a, b) >= _SHARED_TAIL


def identifiers_differ(a: str, b: str, nullary: bool = False) -> str | None:
    """Why two names speak of different objects (`closed_sd1` / `shut_sd2`, `sd1` / `cb1`),
    or None. Grounded domains write the object into the name, and such names are otherwise
    alike, so their roles and structure cannot tell them apart. `nullary`: two propositions,
    where an identifier on one side only also says they differ (`updated_cb1` is about cb1,
    `do_normal` about no object)."""
    ia, ib = identifiers(a), identifiers(b)
    if not ia and not ib:
        return None
    if not ia or not ib:
        if not nullary:
            return None
        return f"only one names an object ({'/'.join(c + d for c, d in ia or ib)})"
    for xs, ys, x, y in ((ia, ib, a, b), (ib, ia, b, a)):
        for cx, d in xs:
            if not any(d == e and _same_code(cx, cy) for cy, e in ys):
                return f"different objects ({cx}{d} in {x}, none in {y})"
    return None
