"""A judge whose merges are checked against structure: a model's "merge" cannot undo a refusal.

A model may answer "merge" to every pair it is shown. Each merge is checked against the
structural judge's certain refusals (arity, argument types, negated or opposite names, names
of different objects, opposite roles; for operators: narrowed parameter types, a
contradictory union, no effect in common). A refused merge is vetoed: the pair stays apart,
and the decision's reason keeps the model's comment and the refusal. A merged name that
drops the meaning of both names is replaced by one of the two.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from unidomain.domains.normalize import name_key
from unidomain.fusion.judges.question import (
    BatchingJudge,
    Decision,
    Judge,
    OperatorQuestion,
    PredicateQuestion,
    Verdict,
    pick_name,
)
from unidomain.fusion.judges.structural import StructuralJudge


def vetoed(d: Decision, why: str) -> Decision:
    """`d` turned into a certain "separate" that records the refused merge and the reason."""
    return Decision(
        Verdict.SEPARATE, True, d.judge, f"{d.reason} [merge vetoed by structure: {why}]"
    )


def keeps_meaning(name: str, left: str, right: str) -> bool:
    """Whether a merged name says what one of the two names says (same normalized concepts)."""
    key = name_key(name)
    return key == name_key(left) or key == name_key(right)


@dataclass
class StructureChecked:
    """Another judge's decisions, each merge checked against the structural evidence."""

    inner: Judge
    name: str = ""  # the inner judge's: decisions are its own, vetoes marked in the reason
    vetoes: list[dict[str, str]] = field(default_factory=list)
    renamed: int = 0

    def __post_init__(self) -> None:
        self.name = self.name or self.inner.name

    @property
    def stats(self) -> object:
        """The inner judge's call counts, when it keeps any."""
        return getattr(self.inner, "stats", None)

    def counts(self) -> dict[str, int]:
        """How many merges structure vetoed and how many merged names it replaced."""
        return {"vetoed_merges": len(self.vetoes), "replaced_names": self.renamed}

    def _veto(self, kind: str, d: Decision, left: str, right: str, why: str) -> Decision:
        self.vetoes.append({"kind": kind, "left": left, "right": right, "reason": why})
        return vetoed(d, why)

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        """The inner judge's decision; a merge structure refuses is vetoed."""
        d = self.inner.judge_predicates(q)
        if not d.merge:
            return d
        why = StructuralJudge.refusal(q)
        if why is not None:
            return self._veto("predicate", d, q.left.name, q.right.name, why)
        if d.name is not None and not keeps_meaning(d.name, q.left.name, q.right.name):
            self.renamed += 1
            name = pick_name(q.left.name, q.right.name, q.left_weight, q.right_weight)
            return replace(d, name=name, reason=f"{d.reason} [name {d.name!r} says neither name]")
        return d

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        """The inner judge's decision; a merge structure refuses is vetoed."""
        d = self.inner.judge_operators(q)
        if not d.merge:
            return d
        why = StructuralJudge.operator_refusal(q)
        if why is not None:
            return self._veto("operator", d, q.left.name, q.right.name, why)
        return d

    def prefetch_predicates(self, qs: Sequence[PredicateQuestion]) -> None:
        """Pass batch questions on to the inner judge when it batches."""
        if isinstance(self.inner, BatchingJudge):
            self.inner.prefetch_predicates(qs)

    def prefetch_operators(self, qs: Sequence[OperatorQuestion]) -> None:
        """Pass batch questions on to the inner judge when it batches."""
        if isinstance(self.inner, BatchingJudge):
            self.inner.prefetch_operators(qs)
