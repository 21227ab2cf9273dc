"""Registries: `{name: factory}` tables beside each Protocol, feeding the CLI choices and help."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TypeVar

from unidomain.errors import InputError

F = TypeVar("F")


def summary(factory: object) -> str:
    """The first line of a factory's docstring: its one-line description in `--help`."""
    doc = getattr(factory, "__doc__", None) or ""
    return doc.strip().splitlines()[0].rstrip(".") if doc.strip() else ""


def choices_help(registry: Mapping[str, object], intro: str = "") -> str:
    """`intro` followed by each name and its summary, in registry order."""
    parts = [f"{name} ({summary(f)})" if summary(f) else name for name, f in registry.items()]
    return (intro + " " if intro else "") + "; ".join(parts) + "."


def lookup(registry: Mapping[str, F], name: str, what: str) -> F:
    """`registry[name]`, or an InputError naming the option and the known names."""
    try:
        return registry[name]
    except KeyError:
        raise InputError(f"{what}: unknown value '{name}' (use {', '.join(registry)})") from None
