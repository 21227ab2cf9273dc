"""The cascade judge: the structural judge first, a second judge for the pairs it leaves open."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TypeVar

from unidomain.fusion.judges.llm import LLMJudge
from unidomain.fusion.judges.question import (
    Decision,
    Judge,
    OperatorQuestion,
    PredicateQuestion,
)
from unidomain.fusion.judges.structural import (
    Signals,
    operator_signals,
    order_guessed,
    predicate_signals,
)

_QuestionT = TypeVar("_QuestionT", PredicateQuestion, OperatorQuestion)


@dataclass
class CascadeJudge:
    """The structural judge first; the second judge only for pairs it is not certain about.

    With `mixed_only` (the `--judge llm` cascade) an uncertain pair reaches the second judge
    only when its structural evidence is mixed: a signal for merging and one against (a
    structural "separate" despite signals for counts as one against). Otherwise the structural
    decision stands, noted in its reason: "separate" with no signal for merging, "merge" with
    nothing against it.
    """

    first: Judge
    second: Judge
    name: str = "cascade"
    mixed_only: bool = False
    decided_first: int = 0  # structural decisions that were certain
    one_sided: int = 0  # uncertain, but evidence on one side only: not asked
    passed_on: int = 0  # asked of the second judge
    fallbacks: int = 0  # asked, but the batch answer was unusable: structural decision kept

    def counts(self) -> dict[str, int]:
        """How the pairs were decided: structurally, one-sided without a call, asked."""
        return {
            "decided_structurally": self.decided_first,
            "skipped_one_sided": self.one_sided,
            "asked": self.passed_on,
            "unusable_answers": self.fallbacks,
        }

    def _asks(self, d: Decision, signals: Callable[[], Signals]) -> tuple[bool, str]:
        """(whether the second judge is asked, the one-sided evidence when it is not)."""
        if d.certain:
            return False, ""
        if self.mixed_only:
            pro, con = signals()
            # A "separate" that overrules signals for merging is itself a signal against.
            if not pro or (not con and d.merge):
                return False, f"for: {', '.join(pro)}" if pro else f"against: {', '.join(con)}"
        return True, ""

    def _route(self, d: Decision, signals: Callable[[], Signals]) -> Decision | None:
        """The first judge's decision when it stands (certain or one-sided), else None."""
        asks, side = self._asks(d, signals)
        if asks:
            self.passed_on += 1
            return None
        if d.certain:
            self.decided_first += 1
            return d
        self.one_sided += 1
        return replace(d, reason=f"{d.reason} [one-sided evidence, not asked; {side}]")

    def _unusable(self, d: Decision, why: str | None) -> Decision | None:
        """The first judge's decision when the second's batch answer was unusable, else None."""
        if why is None:
            return None
        self.fallbacks += 1
        return replace(d, reason=f"{d.reason} [LLM answer unusable: {why}; structural decision]")

    def _to_ask(
        self, qs: Sequence[_QuestionT], route: Callable[[_QuestionT], tuple[Decision, bool]]
    ) -> list[_QuestionT]:
        """The questions, in the caller's best-first order, that will reach the second judge.

        Merges the first judge settles for good (certain or one-sided) take their two names,
        as the one-to-one loop will, so later pairs with those names are not asked.
        """
        taken_l: set[str] = set()
        taken_r: set[str] = set()
        asked: list[_QuestionT] = []
        for q in qs:
            if q.left.name in taken_l or q.right.name in taken_r:
                continue
            d, asks = route(q)
            if asks:
                asked.append(q)
            elif d.merge:
                taken_l.add(q.left.name)
                taken_r.add(q.right.name)
        return asked

    def _first_predicates(self, q: PredicateQuestion) -> Decision:
        """The first judge's decision; with `mixed_only`, a merge whose argument line-up is a
        guess (see `order_guessed`) is not certain: the second judge can read the line-up off
        the two declarations and their operators."""
        d = self.first.judge_predicates(q)
        if self.mixed_only and d.merge and d.certain and order_guessed(q) is not None:
            return replace(d, certain=False)
        return d

    def _predicate_route(self, q: PredicateQuestion) -> tuple[Decision, bool]:
        d = self._first_predicates(q)
        return d, self._asks(d, lambda: predicate_signals(q))[0]

    def _operator_route(self, q: OperatorQuestion) -> tuple[Decision, bool]:
        d = self.first.judge_operators(q)
        return d, self._asks(d, lambda: operator_signals(q))[0]

    def prefetch_predicates(self, qs: Sequence[PredicateQuestion]) -> None:
        """Batch the questions the second judge will be asked (the first decides the rest)."""
        if isinstance(self.second, LLMJudge):
            self.second.prefetch_predicates(self._to_ask(qs, self._predicate_route))

    def prefetch_operators(self, qs: Sequence[OperatorQuestion]) -> None:
        """Batch the questions the second judge will be asked (the first decides the rest)."""
        if isinstance(self.second, LLMJudge):
            self.second.prefetch_operators(self._to_ask(qs, self._operator_route))

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        """Merge two predicates or keep them apart."""
        first = self._first_predicates(q)
        d = self._route(first, lambda: predicate_signals(q))
        if d is None and isinstance(self.second, LLMJudge):
            d = self._unusable(first, self.second.predicates_unusable(q))
        return d if d is not None else self.second.judge_predicates(q)

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        """Merge two operators or keep them apart (a contradictory union is never merged)."""
        first = self.first.judge_operators(q)
        d = self._route(first, lambda: operator_signals(q))
        if d is None and isinstance(self.second, LLMJudge):
            d = self._unusable(first, self.second.operators_unusable(q))
        return d if d is not None else self.second.judge_operators(q)
