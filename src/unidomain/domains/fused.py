"""The fused-domain type and renames: what fusion hands on to planning and evaluation.

A rename acts on parsed atoms — `Atom.predicate` compared as a whole name — so renaming `on`
can never touch `open_drawer`, and it can reorder arguments when two predicates list them
differently (`(under ?b ?a)` as `(on ?a ?b)`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from unidomain.domains.meta import DomainMeta
from unidomain.pddl.model import Atom, Domain, Literal, Operator, Problem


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


Renames = Mapping[str, Rename]


def rename_atom(atom: Atom, renames: Renames) -> Atom:
    """`atom` under `renames` (unchanged when its predicate is not renamed)."""
    r = renames.get(atom.predicate)
    return r.apply(atom) if r is not None else atom


def rename_literal(lit: Literal, renames: Renames) -> Literal:
    """`lit` under `renames`."""
    return Literal(rename_atom(lit.atom, renames), lit.positive)


def rename_operator(op: Operator, renames: Renames) -> Operator:
    """The operator with every predicate occurrence renamed by structure."""
    return replace(
        op,
        precondition=frozenset(rename_literal(x, renames) for x in op.precondition),
        effect=frozenset(rename_literal(x, renames) for x in op.effect),
    )


def rename_problem(problem: Problem, renames: Renames) -> Problem:
    """A problem's initial state and goal under `renames`."""
    return replace(
        problem,
        init=frozenset(rename_atom(a, renames) for a in problem.init),
        goal=frozenset(rename_literal(x, renames) for x in problem.goal),
    )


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
