"""The fused-domain type and renames: what fusion hands on to planning and evaluation."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from unidomain.domains.meta import DomainMeta
from unidomain.pddl.model import Atom, Domain


@dataclass(frozen=True)
class Rename:
    """How an atom of an old predicate becomes an atom of a new one: new args[i] = old[order[i]]."""

    name: str
    order: tuple[int, ...] = ()

    @classmethod
    def identity(cls, name: str, arity: int) -> Rename:
        """Keep the arguments in place."""
        return cls(name, tuple(range(arity)))

    def apply(self, atom: Atom) -> Atom:
        """The renamed atom (position information kept)."""
        if len(self.order) != len(atom.args):
            raise ValueError(
                f"rename to '{self.name}' expects {len(self.order)} arguments, "
                f"{atom} has {len(atom.args)}"
            )
        return Atom(self.name, tuple(atom.args[i] for i in self.order), atom.pos)

    def then(self, other: Rename) -> Rename:
        """This rename followed by `other`."""
        return Rename(other.name, tuple(self.order[j] for j in other.order))

    def to_json(self) -> list[object]:
        """`[name, [order...]]`."""
        return [self.name, list(self.order)]

    @classmethod
    def from_json(cls, value: list[object]) -> Rename:
        """Inverse of `to_json`."""
        name, order = value
        assert isinstance(name, str) and isinstance(order, list)
        return cls(name, tuple(int(i) for i in order))


@dataclass
class FusedDomain:
    """A domain with its metadata and, for every atomic domain below it, how its predicates
    are now named (original name -> current name and argument order)."""

    domain: Domain
    meta: DomainMeta
    leaves: tuple[str, ...]
    renames: dict[str, dict[str, Rename]]
    used_sources: frozenset[str] = frozenset()  # predicate sources some operator used

    def weight(self, kind: str, name: str) -> int:
        """How many original nodes a predicate or operator stands for."""
        table: dict[str, Any] = self.meta.predicates if kind == "p" else self.meta.operators
        info = table.get(name)
        return max(1, len(info.sources)) if info else 1
