"""Valid PDDL names from any text: check (`is_pddl_name`), sanitise (`pddl_name`), tell apart
(`unique_names`).

A name we write is lower-case ASCII, matches `[a-z][a-z0-9_-]*`, does not end in '-' or '_'
and is not a reserved word of PDDL (`RESERVED_WORDS`). Names given by users or models (a
`fuse --name`, an LLM's operator name) go through `pddl_name` before they reach a file.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterable

RESERVED_WORDS = frozenset(
    {
        "define",
        "domain",
        "problem",
        "and",
        "or",
        "not",
        "imply",
        "either",
        "exists",
        "forall",
        "when",
        "preference",
        "number",
        "object",
        "increase",
        "decrease",
        "assign",
        "scale-up",
        "scale-down",
        "minimize",
        "maximize",
    }
)
"""Words a name must not be: keywords of the PDDL syntax and the reserved types."""

_VALID = re.compile(r"[a-z][a-z0-9_-]*")
_INVALID_RUN = re.compile(r"[^a-z0-9-]+")
_SEPARATORS = re.compile(r"[-_]{2,}")
DEFAULT_NAME = "unnamed"


def is_pddl_name(text: str) -> bool:
    """Whether `text` is already a name `pddl_name` would keep as it is."""
    return (
        _VALID.fullmatch(text) is not None and text[-1] not in "-_" and text not in RESERVED_WORDS
    )


def pddl_name(text: str, fallback: str = DEFAULT_NAME) -> str:
    """A valid PDDL name made from `text` (deterministic; valid names are returned unchanged).

    Accents are dropped (`Café` -> `cafe`), letters lower-cased, every run of other characters
    becomes one `_` (a single `-` is kept), leading characters before the
    first letter or digit and trailing separators are removed; a name starting with a digit
    gets the prefix `n`. A reserved word gets the suffix `_name`.
    Text with no ASCII letter or digit gives `fallback` (`unnamed` unless it is valid itself).
    Examples: `"../../evil (x)"` -> `"evil_x"`, `"Pick Up"` -> `"pick_up"`, `"and"` ->
    `"and_name"`, `"3 blocks"` -> `"n3_blocks"`, `"🤖"` -> `"unnamed"`.
    """
    if is_pddl_name(text):
        return text
    ascii_text = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode("ascii")
    name = _INVALID_RUN.sub("_", ascii_text.lower())
    name = _SEPARATORS.sub("_", name)
    name = name.strip("_-")
    if not name:
        return fallback if is_pddl_name(fallback) else DEFAULT_NAME
    if not name[0].isalpha():
        name = "n" + name
    if name in RESERVED_WORDS:
        name += "_name"
    return name


def unique_names(
    wanted: Iterable[tuple[str, str]], taken: set[str] | None = None
) -> dict[str, str]:
    """Give each item (key, wanted name) a distinct final name: the wanted one, or `name_2`, ..."""
    used = set(taken or ())
    out: dict[str, str] = {}
    for key, name in wanted:
        final = name
        k = 2
        while final in used:
            final = f"{name}_{k}"
            k += 1
        used.add(final)
        out[key] = final
    return out
