"""Merge judges: the Judge protocol, the offline structural judge, the LLM judge and a cascade.

Embedding similarity only proposes candidates (antonyms often score higher than synonyms);
the structural judge decides from arity and types, the predicates' roles in operators,
negation words and antonyms, and normalized names. Decisions it is certain of never reach the
LLM judge, which otherwise answers one question per candidate pair, as in the paper.
"""

from __future__ import annotations

import enum
import hashlib
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Protocol, TypeVar, runtime_checkable

from pydantic import BaseModel, Field, ValidationError, model_validator

from unidomain.fusion.identifiers import identifiers_differ
from unidomain.fusion.lineups import orders_where
from unidomain.fusion.normalize import ANTONYMS, NameKey, Relation, name_key, relation
from unidomain.fusion.operators import Alignment
from unidomain.fusion.roles import (
    ADD,
    DEL,
    PRE,
    PRE_NOT,
    PredicateRoles,
    position_similarity,
    role_agreement,
    role_conflicts,
)
from unidomain.fusion.skills import verb_class
from unidomain.llm.errors import LLMAuthError, LLMCallError, StructuredOutputError
from unidomain.pddl.model import Operator, Predicate
from unidomain.pddl.writer import operator_text, predicate_text
from unidomain.prompts import load_prompt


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
    link: str | None = None  # how a thesaurus makes the names say the same (`lorry ~ truck`)
    apart: str | None = None  # how a thesaurus tells the names apart (`truck / airplane`)
    kinds: bool = False  # the words told apart name kinds of things (nouns: truck, airplane)
    opposed: str | None = None  # antonyms a thesaurus finds between the names (`slack / tight`)
    # the kinds of things the longer of two names adds (`in_city` / `in`: city), per a thesaurus
    refined_by: str | None = None
    # the state words WordNet opposes that the longer of two names adds (`shaker_bare_level`)
    refined_state: str | None = None
    # structural mode: a refinement that adds a type or state word needs agreeing roles
    strict_refinements: bool = False
    contrast: str | None = None  # how a demonstration tells the names apart (soil / rock)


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
    # structural mode: why their structure is no evidence (look-alikes, such as move up /
    # move down, whose names leave open which is which); names or a model must decide
    lookalike: str | None = None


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


def _effect_conflict(q: PredicateQuestion) -> bool:
    """Whether the two predicates' only role conflict is one verb adding one and deleting
    the other (see `role_conflicts`)."""
    found = role_conflicts(q.left_roles, q.right_roles)
    return len(found) == 1 and found[0][1] in (ADD, DEL)


def _static(roles: PredicateRoles) -> bool:
    """Whether no operator changes the predicate (only required, or unused)."""
    return all(role in (PRE, PRE_NOT) for _, role in roles.profile)


def order_guessed(q: PredicateQuestion) -> str | None:
    """Why the argument line-up of two static relations is a guess, or None: several orders
    fit the types, and their operators' company cannot tell (moving up and moving down use
    one `above` either way round, so roles read off mirrored actions point both ways)."""
    if len(q.orders) < 2 or not (_static(q.left_roles) and _static(q.right_roles)):
        return None
    return f"argument order a guess ({len(q.orders)} orders fit the types of static relations)"


# Concepts with an opposite: a word for one of them states a state (empty, clean, up).
_STATE_CONCEPTS = frozenset(c for pair in ANTONYMS for c in pair)


def _qualifier(q: PredicateQuestion) -> str | None:
    """What the longer name adds that changes the meaning, or None: a word naming one of its
    own argument types that the other's arguments lack (`cart_pos (?c - cart ...)` is about
    carts, `object_pos` is not, even where the types allow both), or a state word that has
    an opposite, in the lexicon or, given one, the thesaurus (`shaker_empty_level` is not
    `shaker_level`; `resting_on` is `on`)."""
    (small, skey), (large, lkey) = sorted(
        ((q.left, q.left_key), (q.right, q.right_key)), key=lambda side: len(side[1].concepts)
    )
    extra = lkey.concepts - skey.concepts

    def typed(p: Predicate) -> frozenset[str]:
        return frozenset(c for t in {x.type for x in p.params} for c in name_key(t).concepts)

    own_types = extra & (typed(large) - typed(small))
    if own_types:
        return f"a type of its own ({', '.join(sorted(own_types))})"
    if q.refined_by is not None:
        # untyped domains name their kinds in predicates (`in_city ?l ?c` is not `in ?p ?t`)
        return f"a kind of thing ({q.refined_by})"
    states = sorted(c for c in extra if c in _STATE_CONCEPTS)
    if states:
        return f"a state word ({', '.join(states)})"
    if q.refined_state is not None:
        return f"a state word the thesaurus opposes ({q.refined_state})"
    return None


def _pick_name(left: str, right: str, lw: int, rw: int) -> str:
    """The merged name: the one backed by more original nodes; left on a tie."""
    return right if rw > lw else left


MIN_SHARED_ROLES = 3
MIN_QUALIFIED_ROLES = 2  # roles that must agree for a refinement by a type or state word
MIN_POSITION_SIMILARITY = 0.3
SPATIAL_CONCEPTS = frozenset({"in", "on", "under", "at", "near", "inside"})


class StructuralJudge:
    """Offline, deterministic judge from arity, types, roles, negation, antonyms and names."""

    name = "structural"

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        """Merge two predicates or keep them apart."""
        rel = relation(q.left_key, q.right_key)
        agree, conflicts = role_agreement(q.left_roles, q.right_roles)
        refusal = self.refusal(q)
        if refusal is not None:
            return Decision(Verdict.SEPARATE, True, self.name, refusal)
        identity = tuple(range(q.left.arity))
        # A converse name means swapped arguments; keep it only if the roles say so.
        orders = (
            tuple(o for o in q.orders if o != identity) if rel is Relation.CONVERSE else q.orders
        )
        order = max(
            orders,
            key=lambda o: (
                round(position_similarity(q.left_roles, q.right_roles, o), 6),
                -orders.index(o),
            ),
        )
        verdict, certain, why = self._verdict(q, rel, order, agree, conflicts)
        if verdict is Verdict.SEPARATE:
            return Decision(verdict, certain, self.name, why)
        name = _pick_name(q.left.name, q.right.name, q.left_weight, q.right_weight)
        note = f" (arguments reordered {list(order)})" if order != identity else ""
        return Decision(verdict, certain, self.name, why + note, name, order)

    @staticmethod
    def refusal(
        q: PredicateQuestion, shown_by_operators: bool = False, same_named: bool = False
    ) -> str | None:
        """Why two predicates certainly differ, or None when the evidence must be weighed.

        `shown_by_operators`: equivalent operators show the pair. Roles come from the verbs of
        operator names, and one verb often covers mirrored actions (moving a car to the curb
        adds `at_curb`, moving it off deletes it), so two demonstrations with one each look
        opposite; against operators that coincide, opposite roles do not refuse.
        `same_named`: operators of one name show the pair (slice needs a `station` here and a
        `workspace` there): the thesaurus's kinds do not refuse it, the action says which
        kind of place or thing it needs.
        """
        left, right = q.left, q.right
        rel = relation(q.left_key, q.right_key)
        agree, conflicts = role_agreement(q.left_roles, q.right_roles)
        if left.arity != right.arity:
            return f"arity {left.arity} vs {right.arity}"
        if not q.orders:
            return f"argument types {left.types} and {right.types} are incompatible"
        if (apart := identifiers_differ(left.name, right.name, nullary=not left.arity)) is not None:
            return f"names of different objects: {apart}"
        if rel is Relation.NEGATED:
            return f"one name negates the other ({q.left_key} vs {q.right_key})"
        if rel is Relation.ANTONYM:
            return f"antonyms ({q.left_key} vs {q.right_key})"
        if q.opposed is not None:
            return f"antonyms the thesaurus knows ({q.opposed})"
        if q.right_key in q.left_opposites or q.left_key in q.right_opposites:
            return "an operator adds one and deletes the other: opposites"
        if q.contrast is not None:
            return f"a demonstration tells the names apart ({q.contrast})"
        # one effect conflict is what one verb for mirrored actions makes (see above):
        # against names that say the same, it is no refusal
        alike = rel is Relation.EQUAL and _effect_conflict(q)
        if conflicts and not agree and not shown_by_operators and not alike:
            return f"opposite roles under the same skills ({conflicts} conflicts)"
        if (
            q.apart
            and q.kinds
            and not same_named
            and left.arity == 1
            and _static(q.left_roles)
            and _static(q.right_roles)
        ):
            # kinds (`(truck ?t)`, `(airplane ?a)`) play the same roles by design: only the
            # words tell them apart
            return f"kinds the thesaurus tells apart ({q.apart})"
        identity = tuple(range(left.arity))
        if rel is Relation.CONVERSE and all(o == identity for o in q.orders):
            return (
                f"converse names ({q.left_key} vs {q.right_key}) but no other "
                "argument order fits the types"
            )
        return None

    def _verdict(
        self,
        q: PredicateQuestion,
        rel: Relation,
        order: tuple[int, ...],
        agree: int,
        conflicts: int,
    ) -> tuple[Verdict, bool, str]:
        """(verdict, certain, reason) for two predicates no certain refusal separates."""
        keys = f"({q.left_key} vs {q.right_key})"
        if rel is Relation.EQUAL:
            certain = conflicts == 0
            why = "same normalized name" + ("" if certain else f" but {conflicts} role conflicts")
            return Verdict.MERGE, certain, why
        if rel is Relation.CONVERSE:
            identity = tuple(range(q.left.arity))
            if position_similarity(q.left_roles, q.right_roles, order) > position_similarity(
                q.left_roles, q.right_roles, identity
            ):
                why = f"converse names {keys} with swapped arguments, as their roles show"
                return Verdict.MERGE, False, why
            why = f"converse names {keys} and the roles do not show swapped arguments"
            return Verdict.SEPARATE, False, why
        qualifier = _qualifier(q) if q.strict_refinements and rel is Relation.SUBSET else None
        if qualifier is not None and agree < MIN_QUALIFIED_ROLES:
            why = f"one name refines the other by {qualifier} {keys}, roles agree ({agree})"
            return Verdict.SEPARATE, False, why
        if rel in (Relation.SUBSET, Relation.COMPLEMENT) and conflicts == 0:
            how = (
                "one name refines the other"
                if rel is Relation.SUBSET
                else "one name negates the other's antonym"
            )
            return Verdict.MERGE, False, f"{how} {keys}, roles agree ({agree})"
        kinds = _static(q.left_roles) and _static(q.right_roles)
        if (
            q.link
            and not conflicts
            and (agree or kinds)
            and rel in (Relation.OVERLAP, Relation.DISJOINT)
        ):
            return Verdict.MERGE, False, f"the thesaurus relates the names ({q.link})"
        if self._same_roles(q, order, conflicts):
            why = f"unrelated names {keys} but the same roles under the same skills ({agree})"
            return Verdict.MERGE, False, why
        return Verdict.SEPARATE, False, f"different concepts {keys}"

    @staticmethod
    def _same_roles(q: PredicateQuestion, order: tuple[int, ...], conflicts: int) -> bool:
        """Structural evidence that two differently named predicates are one concept.

        One's (skill, role) profile must lie inside the other's, with at least
        MIN_SHARED_ROLES roles and no conflict, and their arguments must keep similar
        company (position similarity at least MIN_POSITION_SIMILARITY). Names like `clear`
        and `free_top` share no word; their roles give them away.
        """
        a, b = q.left_roles.profile, q.right_roles.profile
        small, large = (a, b) if len(a) <= len(b) else (b, a)
        if conflicts or len(small) < MIN_SHARED_ROLES or not small <= large:
            return False
        # Relations the names state outright (in a pot vs on a pot) are not overruled by roles:
        # putting a lid on and putting food in play the same roles.
        lrel = q.left_key.concepts & SPATIAL_CONCEPTS
        rrel = q.right_key.concepts & SPATIAL_CONCEPTS
        if lrel and rrel and lrel != rrel:
            return False
        similarity = position_similarity(q.left_roles, q.right_roles, order)
        return similarity >= MIN_POSITION_SIMILARITY

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        """Merge two operators or keep them apart (the caller rejects contradictory unions)."""
        left, right = q.left, q.right_aligned
        vl, vr = verb_class(left.name), verb_class(q.right.name)
        eff_l, eff_r = left.effect, right.effect
        aligned_all = len(q.alignment.pairs) == len(q.right.parameters) == len(left.parameters)
        ltypes = {p.name: p.type for p in left.parameters}
        rtypes = {p.name: p.type for p in q.right.parameters}
        narrowed = [
            f"{r}-{rtypes[r]}/{lname}-{ltypes[lname]}"
            for r, lname in q.alignment.pairs
            if rtypes[r] != ltypes[lname]
        ]
        if narrowed:
            return Decision(
                Verdict.SEPARATE,
                False,
                self.name,
                "aligned parameters have different types (a union would narrow "
                f"them): {', '.join(narrowed)}",
            )
        if q.lookalike is not None:
            return Decision(Verdict.SEPARATE, False, self.name, q.lookalike)
        name = _pick_name(left.name, q.right.name, q.left_weight, q.right_weight)
        if eff_l == eff_r and aligned_all:
            if vl == vr:
                return Decision(
                    Verdict.MERGE, True, self.name, f"same skill ({vl}) and identical effects", name
                )
            return Decision(
                Verdict.MERGE, False, self.name, f"identical effects, skills {vl} vs {vr}", name
            )
        shared = eff_l & eff_r
        if vl == vr and shared and (eff_l <= eff_r or eff_r <= eff_l):
            return Decision(
                Verdict.MERGE,
                False,
                self.name,
                f"same skill ({vl}), one's effects contain the other's",
                name,
            )
        if not shared:
            return Decision(Verdict.SEPARATE, True, self.name, "no effect in common")
        return Decision(
            Verdict.SEPARATE,
            False,
            self.name,
            f"effects differ ({len(shared)} shared of {len(eff_l | eff_r)})",
        )


# ---------------------------------------------------------------------------------------------
# LLM judge


class StructuredLLM(Protocol):
    """What the LLM judge needs from a client: one validated JSON answer per prompt."""

    def complete_json(
        self, prompt: Any, schema: Any, *, stage: str = ..., prompt_id: str | None = ...
    ) -> Any:
        """An object whose `.value` is an instance of `schema`."""
        ...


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


@runtime_checkable
class BatchingJudge(Protocol):
    """A judge that can answer the candidate pairs of a step in batches before they are read."""

    def prefetch_predicates(self, qs: Sequence[PredicateQuestion]) -> None:
        """Ask about these predicate pairs now; `judge_predicates` reads the answers later."""
        ...

    def prefetch_operators(self, qs: Sequence[OperatorQuestion]) -> None:
        """Ask about these operator pairs now; `judge_operators` reads the answers later."""
        ...


@runtime_checkable
class LookalikeJudge(Protocol):
    """A judge with a second opinion on look-alike operators that structure cannot tell apart."""

    def lookalikes(self, qs: Sequence[OperatorQuestion]) -> list[Decision]:
        """One decision per operator pair, in order (merge: they are one action)."""
        ...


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
            name = _pick_name(q.left.name, q.right.name, q.left_weight, q.right_weight)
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

    @staticmethod
    def _lookalike_prompt(q: OperatorQuestion) -> str:
        return load_prompt("fusion_judge_lookalikes.txt").format(
            left=operator_text(q.left, True),
            right=operator_text(q.right_aligned, True),
        )

    def prefetch_lookalikes(self, qs: Sequence[OperatorQuestion]) -> None:
        """Ask about these look-alike operator pairs in batches; `judge_lookalike` reads them."""
        self._prefetch(
            "lookalikes",
            qs,
            self._lookalike_prompt,
            self._operator_item,
            self._operator_answer,
        )

    def lookalike_unusable(self, q: OperatorQuestion) -> str | None:
        """Why the batch answer about this look-alike pair could not be used, or None."""
        return self._unusable_answer("lookalikes", self._lookalike_prompt(q))

    def judge_lookalike(self, q: OperatorQuestion) -> Decision:
        """Ask the model whether two look-alike operators (structure fits, names leave it
        open) are one action (a batch answer, when there is one)."""
        self.stats.operator_questions += 1
        prompt = self._lookalike_prompt(q)
        return self._judge(
            "lookalikes",
            prompt,
            OperatorAnswer,
            lambda a: self._operator_decision(q, a),
            lambda _judge: Decision(Verdict.SEPARATE, False, "structure", str(q.lookalike)),
        )

    def _operator_answer(self, q: OperatorQuestion, raw: dict[str, Any]) -> Decision:
        return self._operator_decision(q, OperatorAnswer.model_validate(raw))

    def _operator_decision(self, q: OperatorQuestion, answer: OperatorAnswer) -> Decision:
        comment = answer.comment.strip() or "(no comment)"
        if not answer.merge:
            return Decision(Verdict.SEPARATE, False, self.name, comment)
        name = answer.name.strip()
        if not _IDENT.match(name):
            name = _pick_name(q.left.name, q.right.name, q.left_weight, q.right_weight)
        return Decision(Verdict.MERGE, False, self.name, comment, name)


Signals = tuple[tuple[str, ...], tuple[str, ...]]


def predicate_signals(q: PredicateQuestion) -> Signals:
    """(for, against): the structural evidence on a predicate pair, each signal in words.

    For: related names (equal, subset, complement, converse, overlap) and shared roles.
    Against: names with nothing in common, role conflicts, and converse names whose roles
    do not show the swapped arguments the names promise.
    """
    rel = relation(q.left_key, q.right_key)
    agree, conflicts = role_agreement(q.left_roles, q.right_roles)
    pro: list[str] = []
    con: list[str] = []
    if rel is Relation.DISJOINT:
        con.append("names share no concept")
    elif rel not in (Relation.NEGATED, Relation.ANTONYM):
        pro.append(f"related names ({rel.value})")
    else:
        con.append(f"names are {rel.value}")
    if agree:
        pro.append(f"{agree} shared roles")
    if conflicts:
        con.append(f"{conflicts} role conflicts")
    guess = order_guessed(q)
    if guess is not None:
        con.append(guess)
    if rel is Relation.CONVERSE and q.orders:
        identity = tuple(range(q.left.arity))
        swapped = max(
            (position_similarity(q.left_roles, q.right_roles, o) for o in q.orders),
            default=0.0,
        )
        if swapped <= position_similarity(q.left_roles, q.right_roles, identity):
            con.append("roles do not show swapped arguments")
    return tuple(pro), tuple(con)


def operator_signals(q: OperatorQuestion) -> Signals:
    """(for, against): the structural evidence on an operator pair, each signal in words.

    For: the same skill class, effects in common. Against: different skill classes,
    effects that differ, aligned parameters of different types, contradictions in the union.
    """
    left, right = q.left, q.right_aligned
    vl, vr = verb_class(left.name), verb_class(q.right.name)
    shared = left.effect & right.effect
    pro: list[str] = []
    con: list[str] = []
    if vl == vr:
        pro.append(f"same skill ({vl})")
    else:
        con.append(f"skills {vl} vs {vr}")
    if shared:
        pro.append(f"{len(shared)} shared effects")
    if left.effect != right.effect:
        con.append(f"{len(left.effect ^ right.effect)} effects not shared")
    rtypes = {p.name: p.type for p in q.right.parameters}
    ltypes = {p.name: p.type for p in left.parameters}
    if any(rtypes[r] != ltypes[lname] for r, lname in q.alignment.pairs):
        con.append("aligned parameters of different types")
    if q.contradictions:
        con.append(f"{len(q.contradictions)} contradictions in the union")
    if q.lookalike is not None:
        con.append("look-alike operators whose names do not say which is which")
    return tuple(pro), tuple(con)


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
    lookalikes_asked: int = 0  # look-alike operator pairs asked about as predicate evidence

    def counts(self) -> dict[str, int]:
        """How the pairs were decided: structurally, one-sided without a call, asked."""
        return {
            "decided_structurally": self.decided_first,
            "skipped_one_sided": self.one_sided,
            "asked": self.passed_on,
            "unusable_answers": self.fallbacks,
            "lookalikes_asked": self.lookalikes_asked,
        }

    def lookalikes(self, qs: Sequence[OperatorQuestion]) -> list[Decision]:
        """The second judge's decision on each look-alike operator pair (structure fits, the
        names do not say which is which), asked in batches: a merge makes their structure
        evidence that their predicates are one. An unusable answer keeps them apart."""
        self.lookalikes_asked += len(qs)
        if not isinstance(self.second, LLMJudge):
            return [self.second.judge_operators(q) for q in qs]
        self.second.prefetch_lookalikes(qs)
        out = []
        for q in qs:
            why = self.second.lookalike_unusable(q)
            if why is not None:
                self.fallbacks += 1
                reason = f"{q.lookalike} [LLM answer unusable: {why}]"
                out.append(Decision(Verdict.SEPARATE, False, "structure", reason))
            else:
                out.append(self.second.judge_lookalike(q))
        return out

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
            asked = self._to_ask(qs, self._operator_route)
            self.second.prefetch_operators([q for q in asked if q.lookalike is None])
            self.second.prefetch_lookalikes([q for q in asked if q.lookalike is not None])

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
        if isinstance(self.second, LLMJudge) and q.lookalike is not None:
            if d is None:
                d = self._unusable(first, self.second.lookalike_unusable(q))
            return d if d is not None else self.second.judge_lookalike(q)
        if d is None and isinstance(self.second, LLMJudge):
            d = self._unusable(first, self.second.operators_unusable(q))
        return d if d is not None else self.second.judge_operators(q)


class LLMSource(Protocol):
    """Where a judge gets its LLM client from (built on first use, configuration checked then)."""

    def client(self) -> Any:
        """The LLM client of the run."""
        ...


def _structural(_llm: LLMSource) -> Judge:
    """offline: arity, types, roles in operators, antonyms, name normalization"""
    return StructuralJudge()


def _cascade(llm: LLMSource) -> Judge:
    """structural first, the LLM only for uncertain pairs with mixed evidence, in batches"""
    second = LLMJudge(llm.client(), batch_size=BATCH_SIZE, fallback=StructuralJudge())
    return CascadeJudge(StructuralJudge(), second, mixed_only=True)


def _llm_only(llm: LLMSource) -> Judge:
    """one LLM call per candidate pair"""
    return LLMJudge(llm.client(), fallback=StructuralJudge())


JudgeFactory = Callable[[LLMSource], Judge]

# name -> factory; `fuse --judge` offers exactly these, in this order (help: the docstrings).
JUDGES: dict[str, JudgeFactory] = {
    "structural": _structural,
    "llm": _cascade,
    "llm-only": _llm_only,
}
