"""What a judge is asked and answers: the questions, the decision, the Judge protocols."""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from unidomain.domains.normalize import NameKey
from unidomain.fusion.lineups import orders_where
from unidomain.fusion.operators import Alignment
from unidomain.fusion.roles import PredicateRoles
from unidomain.pddl.model import Operator, Predicate


class Verdict(str, enum.Enum):
    """A judge's answer about a candidate pair."""

    MERGE = "merge"
    SEPARATE = "separate"


@dataclass(frozen=True)
class Decision:
    """One decision: merge or not, how sure, by which judge, why, and the merged name."""

    verdict: Verdict
    certain: bool
    judge: str
    reason: str
    name: str | None = None
    order: tuple[int, ...] | None = None  # predicates: merged argument i = right argument order[i]

    @property
    def merge(self) -> bool:
        """Whether the pair is merged."""
        return self.verdict is Verdict.MERGE

    def to_json(self) -> dict[str, Any]:
        """JSON form for tree.json."""
        out: dict[str, Any] = {
            "verdict": self.verdict.value,
            "certain": self.certain,
            "judge": self.judge,
            "reason": self.reason,
        }
        if self.name is not None:
            out["name"] = self.name
        if self.order is not None:
            out["order"] = list(self.order)
        return out


@dataclass(frozen=True)
class PredicateQuestion:
    """Everything a judge may use to decide whether two predicates are one."""

    left: Predicate
    right: Predicate
    left_key: NameKey
    right_key: NameKey
    left_roles: PredicateRoles
    right_roles: PredicateRoles
    left_opposites: frozenset[NameKey]
    right_opposites: frozenset[NameKey]
    orders: tuple[tuple[int, ...], ...]  # type-compatible argument orders, identity first
    similarity: float
    left_weight: int = 1
    right_weight: int = 1


@dataclass(frozen=True)
class OperatorQuestion:
    """Two operators (right already rewritten and aligned to left), their union and its flaws."""

    left: Operator
    right: Operator
    right_aligned: Operator
    alignment: Alignment
    merged: Operator
    contradictions: tuple[str, ...]
    similarity: float
    left_weight: int = 1
    right_weight: int = 1


class Judge(Protocol):
    """Decides candidate pairs of predicates and of operators."""

    name: str

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        """Merge two predicates or keep them apart."""
        ...

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        """Merge two operators or keep them apart."""
        ...


def type_orders(left: Predicate, right: Predicate, compatible: Any) -> tuple[tuple[int, ...], ...]:
    """Argument orders of `right` whose types are compatible with `left`'s, identity first."""
    n = left.arity
    if n != right.arity:
        return ()
    return tuple(
        orders_where(n, lambda i, j: compatible(left.params[i].type, right.params[j].type))
    )


def pick_name(left: str, right: str, lw: int, rw: int) -> str:
    """The merged name: the one backed by more original nodes; left on a tie."""
    return right if rw > lw else left


@runtime_checkable
class BatchingJudge(Protocol):
    """A judge that can answer the candidate pairs of a step in batches before they are read."""

    def prefetch_predicates(self, qs: Sequence[PredicateQuestion]) -> None:
        """Ask about these predicate pairs now; `judge_predicates` reads the answers later."""
        ...

    def prefetch_operators(self, qs: Sequence[OperatorQuestion]) -> None:
        """Ask about these operator pairs now; `judge_operators` reads the answers later."""
        ...


class LLMSource(Protocol):
    """Where a judge gets its LLM client from (built on first use, configuration checked then)."""

    def client(self) -> Any:
        """The LLM client of the run."""
        ...
