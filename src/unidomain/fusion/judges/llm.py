"""The LLM judge: one model answer per candidate pair (or per batch), memoized and counted."""

from __future__ import annotations

import hashlib
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, TypeVar

from pydantic import BaseModel, Field, ValidationError, model_validator

from unidomain.fusion.judges.question import (
    Decision,
    Judge,
    OperatorQuestion,
    PredicateQuestion,
    Verdict,
    pick_name,
)
from unidomain.fusion.roles import PredicateRoles, position_similarity
from unidomain.llm.errors import LLMAuthError, LLMCallError, StructuredOutputError
from unidomain.llm.structured import StructuredLLM
from unidomain.pddl.writer import operator_text, predicate_text
from unidomain.prompts import load_prompt


class PredicateAnswer(BaseModel):
    """The LLM's answer about two predicates."""

    merge: bool
    name: str = Field(default="", description="merged predicate name when merge is true")
    argument_order: list[int] | None = Field(
        default=None,
        description="for each argument of the first predicate, the index of the "
        "matching argument of the second",
    )
    comment: str = ""


class OperatorAnswer(BaseModel):
    """The LLM's answer about two operators."""

    merge: bool
    name: str = ""
    comment: str = ""


_AnswerT = TypeVar("_AnswerT", PredicateAnswer, OperatorAnswer)
_QuestionT = TypeVar("_QuestionT", PredicateQuestion, OperatorQuestion)

_IDENT = re.compile(r"^[A-Za-z][A-Za-z0-9_\-]*$")


def _roles_text(roles: PredicateRoles) -> str:
    if not roles.profile:
        return "not used by any action"
    return ", ".join(f"{role} by {verb}" for verb, role in sorted(roles.profile))


@dataclass
class JudgeStats:
    """How many questions a judge answered and how many reached the model."""

    predicate_questions: int = 0
    operator_questions: int = 0
    llm_calls: int = 0
    memo_hits: int = 0
    invalid_answers: int = 0
    batch_calls: int = 0  # calls that asked about several pairs at once (part of llm_calls)
    batched_pairs: int = 0  # pairs sent in batch calls
    batch_unusable: int = 0  # pairs a batch answer missed or answered invalidly
    failed_calls: int = 0  # calls that failed (server error, no usable answer): structure decided

    def to_json(self) -> dict[str, int]:
        """Counts as JSON."""
        return dict(sorted(self.__dict__.items()))


class BatchAnswer(BaseModel):
    """The LLM's answers about a batch of pairs: one object per pair, keyed by "pair"."""

    answers: list[Any]

    @model_validator(mode="before")
    @classmethod
    def _bare_list(cls, value: Any) -> Any:
        """A bare JSON list is the list of answers."""
        return {"answers": value} if isinstance(value, list) else value


def _pair_index(item: Any) -> int | None:
    """The 1-based pair number an answer item names ("pair", "index" or "id"), or None."""
    if not isinstance(item, dict):
        return None
    for key in ("pair", "index", "id"):
        value = item.get(key)
        if isinstance(value, bool):
            continue
        if isinstance(value, int):
            return value
        if isinstance(value, str) and value.strip().isdigit():
            return int(value.strip())
    return None


def _answers_by_pair(answers: list[Any], count: int) -> dict[int, dict[str, Any]]:
    """Answer items by pair number 1..count; the first item for a number wins."""
    out: dict[int, dict[str, Any]] = {}
    for item in answers:
        i = _pair_index(item)
        if i is not None and 1 <= i <= count and i not in out:
            out[i] = item
    return out


def _validation_problem(exc: ValidationError) -> str:
    first = exc.errors()[0]
    where = ".".join(str(p) for p in first["loc"]) or "answer"
    return f"{where}: {first['msg']}"


# Pairs per `fusion_judge` call in the `--judge llm` cascade.
BATCH_SIZE = 8


@dataclass
class LLMJudge:
    """One LLM decision per candidate pair (merged name and comment), memoized and counted.

    With `batch_size` > 1, `prefetch_*` asks about up to that many pairs per call; a pair the
    batch answer misses or answers invalidly is remembered with the reason (`*_unusable`).
    """

    client: StructuredLLM
    name: str = "llm"
    stage: str = "fusion_judge"
    batch_size: int = 1
    # Decides a pair whose call fails for good (server error, null or unusable answer); None:
    # the failure propagates. A refused key (401/403) always propagates.
    fallback: Judge | None = None
    stats: JudgeStats = field(default_factory=JudgeStats)
    _memo: dict[str, Decision] = field(default_factory=dict)
    _batched: dict[str, Decision] = field(default_factory=dict)
    _unusable: dict[str, str] = field(default_factory=dict)

    def _memo_key(self, prompt_id: str, prompt: str) -> str:
        return hashlib.sha256((prompt_id + "\0" + prompt).encode()).hexdigest()

    def _ask(
        self,
        prompt_id: str,
        prompt: str,
        schema: type[_AnswerT],
        decide: Callable[[_AnswerT], Decision],
    ) -> Decision:
        """The memoized decision for this prompt, or one model call whose answer `decide` reads."""
        key = self._memo_key(prompt_id, prompt)
        hit = self._memo.get(key)
        if hit is not None:
            self.stats.memo_hits += 1
            return hit
        self.stats.llm_calls += 1
        answer: _AnswerT = self.client.complete_json(
            prompt, schema, stage=self.stage, prompt_id=prompt_id
        ).value
        decision = decide(answer)
        self._memo[key] = decision
        return decision

    def _prefetch(
        self,
        kind: str,
        qs: Sequence[_QuestionT],
        single: Callable[[_QuestionT], str],
        item: Callable[[int, _QuestionT], str],
        decide: Callable[[_QuestionT, dict[str, Any]], Decision],
    ) -> None:
        """Batch calls for the pairs of `qs` not answered yet, `batch_size` pairs per call."""
        if self.batch_size <= 1:
            return
        todo: dict[str, _QuestionT] = {}
        for q in qs:
            key = self._memo_key(f"fusion_judge.{kind}", single(q))
            if key not in self._memo and key not in self._batched and key not in self._unusable:
                todo.setdefault(key, q)
        pending = list(todo.items())
        for start in range(0, len(pending), self.batch_size):
            chunk = pending[start : start + self.batch_size]
            prompt = load_prompt(f"fusion_judge_{kind}_batch.txt").format(
                count=len(chunk),
                pairs="\n\n".join(item(i, q) for i, (_, q) in enumerate(chunk, 1)),
            )
            self.stats.llm_calls += 1
            self.stats.batch_calls += 1
            self.stats.batched_pairs += len(chunk)
            try:
                answer: BatchAnswer = self.client.complete_json(
                    prompt, BatchAnswer, stage=self.stage, prompt_id=f"fusion_judge.{kind}_batch"
                ).value
                by_pair = _answers_by_pair(answer.answers, len(chunk))
            except StructuredOutputError as exc:
                by_pair, whole = {}, f"no usable batch answer ({exc})"
            except LLMCallError as exc:
                if isinstance(exc, LLMAuthError) or self.fallback is None:
                    raise
                self.stats.failed_calls += 1
                by_pair, whole = {}, f"the call failed ({exc})"
            else:
                whole = ""
            for i, (key, q) in enumerate(chunk, 1):
                raw = by_pair.get(i)
                if raw is None:
                    self.stats.batch_unusable += 1
                    self._unusable[key] = whole or f"pair {i} missing from the batch answer"
                    continue
                try:
                    self._batched[key] = decide(q, raw)
                except ValidationError as exc:
                    self.stats.batch_unusable += 1
                    self._unusable[key] = (
                        f"pair {i} answered invalidly ({_validation_problem(exc)})"
                    )

    def _batched_decision(self, kind: str, prompt: str) -> Decision | None:
        return self._batched.get(self._memo_key(f"fusion_judge.{kind}", prompt))

    @staticmethod
    def _predicate_prompt(q: PredicateQuestion) -> str:
        return load_prompt("fusion_judge_predicates.txt").format(
            left=predicate_text(q.left, True),
            right=predicate_text(q.right, True),
            left_roles=_roles_text(q.left_roles),
            right_roles=_roles_text(q.right_roles),
        )

    @staticmethod
    def _predicate_item(i: int, q: PredicateQuestion) -> str:
        return (
            f"Pair {i}\n"
            f"  first predicate (model A): {predicate_text(q.left, True)}\n"
            f"    used in model A: {_roles_text(q.left_roles)}\n"
            f"  second predicate (model B): {predicate_text(q.right, True)}\n"
            f"    used in model B: {_roles_text(q.right_roles)}"
        )

    def prefetch_predicates(self, qs: Sequence[PredicateQuestion]) -> None:
        """Ask about these predicate pairs in batches; `judge_predicates` reads the answers."""
        self._prefetch(
            "predicates",
            qs,
            self._predicate_prompt,
            self._predicate_item,
            lambda q, raw: self._predicate_decision(q, PredicateAnswer.model_validate(raw)),
        )

    def _unusable_answer(self, kind: str, prompt: str) -> str | None:
        return self._unusable.get(self._memo_key(f"fusion_judge.{kind}", prompt))

    def _judge(
        self,
        kind: str,
        prompt: str,
        schema: type[_AnswerT],
        decide: Callable[[_AnswerT], Decision],
        fallback: Callable[[Judge], Decision],
    ) -> Decision:
        """The batch answer to this prompt when there is one, else one (memoized) call; when
        the call fails for good, the fallback judge's decision with the reason."""
        batched = self._batched_decision(kind, prompt)
        if batched is not None:
            return batched
        try:
            return self._ask(f"fusion_judge.{kind}", prompt, schema, decide)
        except (StructuredOutputError, LLMCallError) as exc:
            if isinstance(exc, LLMAuthError) or self.fallback is None:
                raise
            self.stats.failed_calls += 1
            d = fallback(self.fallback)
            return replace(d, reason=f"{d.reason} [LLM call failed: {exc}; structural decision]")

    def predicates_unusable(self, q: PredicateQuestion) -> str | None:
        """Why the batch answer about this predicate pair could not be used, or None."""
        return self._unusable_answer("predicates", self._predicate_prompt(q))

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        """Ask the model whether two predicates are one (a batch answer, when there is one)."""
        self.stats.predicate_questions += 1
        prompt = self._predicate_prompt(q)
        return self._judge(
            "predicates",
            prompt,
            PredicateAnswer,
            lambda a: self._predicate_decision(q, a),
            lambda judge: judge.judge_predicates(q),
        )

    def _predicate_decision(self, q: PredicateQuestion, answer: PredicateAnswer) -> Decision:
        comment = answer.comment.strip() or "(no comment)"
        if not answer.merge:
            return Decision(Verdict.SEPARATE, False, self.name, comment)
        if not q.orders:
            self.stats.invalid_answers += 1
            return Decision(
                Verdict.SEPARATE,
                False,
                self.name,
                f"{comment} [merge refused: arities or argument types differ]",
            )
        identity = tuple(range(q.left.arity))
        if answer.argument_order is not None:
            order = tuple(answer.argument_order)
        else:
            # no order given: the one the predicates' roles in their operators fit best
            order = max(
                q.orders,
                key=lambda o: (position_similarity(q.left_roles, q.right_roles, o), o == identity),
            )
        notes = []
        if order not in q.orders:
            self.stats.invalid_answers += 1
            notes.append(
                f"argument order {list(order)} does not fit the types; used {list(q.orders[0])}"
            )
            order = q.orders[0]
        name = answer.name.strip()
        if not _IDENT.match(name):
            if name:
                self.stats.invalid_answers += 1
                notes.append(f"name {name!r} is not a PDDL name")
            name = pick_name(q.left.name, q.right.name, q.left_weight, q.right_weight)
        reason = comment + (" [" + "; ".join(notes) + "]" if notes else "")
        return Decision(Verdict.MERGE, False, self.name, reason, name, order)

    @staticmethod
    def _operator_prompt(q: OperatorQuestion) -> str:
        return load_prompt("fusion_judge_operators.txt").format(
            left=operator_text(q.left, True),
            right=operator_text(q.right_aligned, True),
        )

    @staticmethod
    def _operator_item(i: int, q: OperatorQuestion) -> str:
        return (
            f"Pair {i}\n"
            f"Action from model A:\n{operator_text(q.left, True)}\n"
            f"Action from model B:\n{operator_text(q.right_aligned, True)}"
        )

    def prefetch_operators(self, qs: Sequence[OperatorQuestion]) -> None:
        """Ask about these operator pairs in batches; `judge_operators` reads the answers."""
        self._prefetch(
            "operators",
            qs,
            self._operator_prompt,
            self._operator_item,
            self._operator_answer,
        )

    def operators_unusable(self, q: OperatorQuestion) -> str | None:
        """Why the batch answer about this operator pair could not be used, or None."""
        return self._unusable_answer("operators", self._operator_prompt(q))

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        """Ask the model whether two operators are one (a batch answer, when there is one)."""
        self.stats.operator_questions += 1
        prompt = self._operator_prompt(q)
        return self._judge(
            "operators",
            prompt,
            OperatorAnswer,
            lambda a: self._operator_decision(q, a),
            lambda judge: judge.judge_operators(q),
        )

    def _operator_answer(self, q: OperatorQuestion, raw: dict[str, Any]) -> Decision:
        return self._operator_decision(q, OperatorAnswer.model_validate(raw))

    def _operator_decision(self, q: OperatorQuestion, answer: OperatorAnswer) -> Decision:
        comment = answer.comment.strip() or "(no comment)"
        if not answer.merge:
            return Decision(Verdict.SEPARATE, False, self.name, comment)
        name = answer.name.strip()
        if not _IDENT.match(name):
            name = pick_name(q.left.name, q.right.name, q.left_weight, q.right_weight)
        return Decision(Verdict.MERGE, False, self.name, comment, name)
