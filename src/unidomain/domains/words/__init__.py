"""Word tables (general English) that name handling reads: one TOML file per table."""

from __future__ import annotations

from functools import cache
from importlib import resources
from typing import Any

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10: the same parser as the tomli package
    import tomli as tomllib


@cache
def table(name: str) -> dict[str, Any]:
    """The parsed table `<name>.toml` of this package."""
    text = resources.files(__package__).joinpath(f"{name}.toml").read_text("utf-8")
    return tomllib.loads(text)


def words(name: str) -> frozenset[str]:
    """The `words` list of the table `<name>.toml`."""
    return frozenset(table(name)["words"])


def pairs(name: str) -> frozenset[frozenset[str]]:
    """The `pairs` list of the table `<name>.toml`, each pair order-free."""
    return frozenset(frozenset(p) for p in table(name)["pairs"])


# Concept words that state where a thing is relative to another (in a pot, on a pot).
SPATIAL_CONCEPTS = words("spatial_concepts")
