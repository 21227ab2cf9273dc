"""Registries: `Registry[T]`, a named table of replaceable parts beside each Protocol.

A registry maps names to parts (factories, configurations) in registration order. `lookup`
fails with an error that names the option and every choice; `help` is the CLI's `--help`
text (each name with the first line of its part's docstring or description). Adding a part
is one `register` call (or one line in the table the registry starts from).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, MutableMapping
from typing import Generic, TypeVar

from unidomain.errors import InputError

T = TypeVar("T")


def summary(factory: object) -> str:
    """The first line of a part's `description` or docstring (a text part is its own
    description): its text in `--help`."""
    text = factory if isinstance(factory, str) else getattr(factory, "description", None)
    if not isinstance(text, str) or not text.strip():
        text = getattr(factory, "__doc__", None) or ""
    return text.strip().splitlines()[0].rstrip(".") if text.strip() else ""


def choices_help(registry: Mapping[str, object], intro: str = "") -> str:
    """`intro` followed by each name and its summary, in registry order."""
    parts = [f"{name} ({summary(f)})" if summary(f) else name for name, f in registry.items()]
    return (intro + " " if intro else "") + "; ".join(parts) + "."


class Registry(MutableMapping[str, T], Generic[T]):
    """Parts of one kind by name, in registration order (`what` names them in errors)."""

    def __init__(
        self,
        what: str,
        entries: Mapping[str, T] | None = None,
        error: type[Exception] = InputError,
    ) -> None:
        self.what = what
        self.error = error
        self._items: dict[str, T] = dict(entries or {})

    def register(self, name: str, part: T) -> T:
        """Add `part` under `name` (a name already taken is an error); returns the part."""
        if name in self._items:
            raise ValueError(f"{self.what} '{name}' is registered already")
        self._items[name] = part
        return part

    def lookup(self, name: str, option: str = "") -> T:
        """The part named `name`, or the registry's error listing every choice (prefixed by
        the CLI `option` that gave the name, when there is one)."""
        try:
            return self._items[name]
        except KeyError:
            choices = ", ".join(self._items) or "none registered"
            where = f"{option}: " if option else ""
            msg = f"{where}unknown {self.what} '{name}' (choose one of: {choices})"
            raise self.error(msg) from None

    def names(self) -> list[str]:
        """The names, in registration order."""
        return list(self._items)

    def help(self, intro: str = "") -> str:
        """CLI help: `intro`, then each name with its summary, in registration order."""
        return choices_help(self._items, intro)

    def __getitem__(self, name: str) -> T:
        return self._items[name]

    def __setitem__(self, name: str, part: T) -> None:
        self._items[name] = part

    def __delitem__(self, name: str) -> None:
        del self._items[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __repr__(self) -> str:
        return f"Registry({self.what!r}, {self.names()})"
