"""The typed PDDL model: domains, problems and plans in the STRIPS + typing subset."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Union

OBJECT = "object"
EQUALITY = "="
TOTAL_COST = "total-cost"


@dataclass(frozen=True)
class SourcePos:
    """Where a construct starts in its source text (1-based line and column)."""

    file: str | None
    line: int
    column: int

    def __str__(self) -> str:
        where = self.file or "<text>"
        return f"{where}:{self.line}:{self.column}"


@dataclass(frozen=True)
class TypedName:
    """A parameter, constant or object with its type (`object` when untyped)."""

    name: str
    type: str = OBJECT
    pos: SourcePos | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Atom:
    """A predicate applied to terms; a term is a `?variable` or an object/constant name."""

    predicate: str
    args: tuple[str, ...] = ()
    pos: SourcePos | None = field(default=None, compare=False, hash=False, repr=False)

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate, *self.args)) + ")"

    def sort_key(self) -> tuple[str, tuple[str, ...]]:
        """Key for canonical ordering."""
        return (self.predicate, self.args)


@dataclass(frozen=True)
class Literal:
    """An atom or its negation."""

    atom: Atom
    positive: bool = True

    @property
    def predicate(self) -> str:
        """The predicate name of the atom."""
        return self.atom.predicate

    @property
    def args(self) -> tuple[str, ...]:
        """The arguments of the atom."""
        return self.atom.args

    @property
    def pos(self) -> SourcePos | None:
        """Where the literal starts in the source."""
        return self.atom.pos

    def negate(self) -> Literal:
        """The complementary literal."""
        return Literal(self.atom, not self.positive)

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"(not {self.atom})"

    def sort_key(self) -> tuple[str, tuple[str, ...], bool]:
        """Key for canonical ordering: by atom, positive before negative."""
        return (self.atom.predicate, self.atom.args, not self.positive)


@dataclass(frozen=True)
class Predicate:
    """A predicate declaration (or a function declaration, for action costs)."""

    name: str
    params: tuple[TypedName, ...] = ()
    pos: SourcePos | None = field(default=None, compare=False, hash=False, repr=False)

    @property
    def arity(self) -> int:
        """Number of parameters."""
        return len(self.params)

    @property
    def types(self) -> tuple[str, ...]:
        """Parameter types in order."""
        return tuple(p.type for p in self.params)


# An action cost: a constant, or a function term such as (road-length ?from ?to).
Cost = Union[int, Atom]  # noqa: UP007 (a runtime alias, must work on 3.10)


@dataclass(frozen=True)
class Operator:
    """A STRIPS action schema: conjunctive precondition, add/delete effects, optional cost."""

    name: str
    parameters: tuple[TypedName, ...] = ()
    precondition: frozenset[Literal] = frozenset()
    effect: frozenset[Literal] = frozenset()
    cost: Cost | None = None
    pos: SourcePos | None = field(default=None, compare=False, hash=False, repr=False)

    @property
    def add_effects(self) -> frozenset[Atom]:
        """Atoms made true."""
        return frozenset(lit.atom for lit in self.effect if lit.positive)

    @property
    def del_effects(self) -> frozenset[Atom]:
        """Atoms made false."""
        return frozenset(lit.atom for lit in self.effect if not lit.positive)

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """Parameter variable names in order."""
        return tuple(p.name for p in self.parameters)

    def literals(self) -> list[Literal]:
        """Every precondition and effect literal."""
        return [*self.precondition, *self.effect]

    def predicates(self) -> set[str]:
        """The predicates this operator mentions (equality left out)."""
        return {lit.predicate for lit in self.literals()} - {EQUALITY}


@dataclass
class Domain:
    """A PDDL domain. Collections are dicts keyed by name, so equality ignores order."""

    name: str
    requirements: frozenset[str] = frozenset()
    types: dict[str, str] = field(default_factory=dict)  # type -> parent type
    constants: dict[str, str] = field(default_factory=dict)  # name -> type
    predicates: dict[str, Predicate] = field(default_factory=dict)
    functions: dict[str, Predicate] = field(default_factory=dict)
    operators: dict[str, Operator] = field(default_factory=dict)
    pos: SourcePos | None = field(default=None, compare=False, repr=False)
    type_pos: dict[str, SourcePos] = field(default_factory=dict, compare=False, repr=False)
    constant_pos: dict[str, SourcePos] = field(default_factory=dict, compare=False, repr=False)

    @property
    def typed(self) -> bool:
        """Whether the domain declares types (and so writes parameter types)."""
        return ":typing" in self.requirements or bool(self.types)

    def used_predicates(self) -> set[str]:
        """The predicates some operator mentions (equality left out)."""
        return {name for op in self.operators.values() for name in op.predicates()}

    def all_types(self) -> set[str]:
        """Every declared type plus `object`."""
        return {OBJECT, *self.types, *self.types.values()}

    def takes_plain_objects(self) -> bool:
        """Whether an object of no declared type has a use: the domain is untyped, or a
        predicate or action takes a parameter of type `object` (a ball beside rooms, robots
        and grippers)."""
        if not self.types:
            return True
        params = [p for pred in self.predicates.values() for p in pred.params]
        params += [p for op in self.operators.values() for p in op.parameters]
        return any(p.type == OBJECT for p in params)

    def supertypes(self, name: str) -> list[str]:
        """`name` and its ancestors up to `object` (cycle-safe)."""
        chain = [name]
        seen = {name}
        while name in self.types:
            name = self.types[name]
            if name in seen:
                break
            chain.append(name)
            seen.add(name)
        if OBJECT not in seen:
            chain.append(OBJECT)
        return chain

    def is_subtype(self, sub: str, sup: str) -> bool:
        """Whether type `sub` is `sup` or descends from it."""
        return sup == OBJECT or sup in self.supertypes(sub)

    def copy(self, **changes: object) -> Domain:
        """A shallow copy with fresh collections and the given fields replaced."""
        new = replace(
            self,
            types=dict(self.types),
            constants=dict(self.constants),
            predicates=dict(self.predicates),
            functions=dict(self.functions),
            operators=dict(self.operators),
        )
        for key, value in changes.items():
            setattr(new, key, value)
        return new


@dataclass
class Problem:
    """A PDDL problem: objects, initial state, conjunctive goal and optional metric."""

    name: str
    domain_name: str
    requirements: frozenset[str] = frozenset()
    objects: dict[str, str] = field(default_factory=dict)  # name -> type
    init: frozenset[Atom] = frozenset()
    function_values: dict[Atom, int] = field(default_factory=dict)
    goal: frozenset[Literal] = frozenset()
    metric: str | None = None  # "minimize (total-cost)" is the only supported metric
    pos: SourcePos | None = field(default=None, compare=False, repr=False)
    object_pos: dict[str, SourcePos] = field(default_factory=dict, compare=False, repr=False)


@dataclass(frozen=True)
class PlanStep:
    """One ground action of a plan."""

    operator: str
    args: tuple[str, ...] = ()
    line: int | None = field(default=None, compare=False, hash=False)

    def __str__(self) -> str:
        return "(" + " ".join((self.operator, *self.args)) + ")"


@dataclass(frozen=True)
class Plan:
    """A sequential plan; `cost` is the cost the planner reported, if any."""

    steps: tuple[PlanStep, ...] = ()
    cost: int | None = None

    def __len__(self) -> int:
        return len(self.steps)

    def lines(self) -> list[str]:
        """The plan as `(op a b)` strings."""
        return [str(s) for s in self.steps]
