"""Merge judges as plug-ins: the question type, the structural, LLM and cascade judges.

A judge answers `judge_predicates` and `judge_operators` (see `question.Judge`); the `JUDGES`
registry names the ones `fuse --judge` offers.
"""

from __future__ import annotations

from collections.abc import Callable

from unidomain.fusion.judges.cascade import CascadeJudge
from unidomain.fusion.judges.checked import StructureChecked
from unidomain.fusion.judges.llm import (
    BATCH_SIZE,
    BatchAnswer,
    JudgeStats,
    LLMJudge,
    OperatorAnswer,
    PredicateAnswer,
)
from unidomain.fusion.judges.question import (
    BatchingJudge,
    Decision,
    Judge,
    LLMSource,
    OperatorQuestion,
    PredicateQuestion,
    Verdict,
    pick_name,
    type_orders,
)
from unidomain.fusion.judges.structural import (
    SPATIAL_CONCEPTS,
    StructuralJudge,
    operator_signals,
    order_guessed,
    predicate_signals,
)
from unidomain.registry import Registry

__all__ = [
    "BATCH_SIZE",
    "JUDGES",
    "SPATIAL_CONCEPTS",
    "BatchAnswer",
    "BatchingJudge",
    "CascadeJudge",
    "Decision",
    "Judge",
    "JudgeStats",
    "LLMJudge",
    "LLMSource",
    "OperatorAnswer",
    "OperatorQuestion",
    "PredicateAnswer",
    "PredicateQuestion",
    "StructuralJudge",
    "StructureChecked",
    "Verdict",
    "operator_signals",
    "order_guessed",
    "pick_name",
    "predicate_signals",
    "type_orders",
]


def _structural(_llm: LLMSource) -> Judge:
    """offline: arity, types, roles in operators, antonyms, name normalization"""
    return StructuralJudge()


def _cascade(llm: LLMSource) -> Judge:
    """structural first, the LLM only for uncertain pairs with mixed evidence, in batches"""
    second = LLMJudge(llm.client(), batch_size=BATCH_SIZE, fallback=StructuralJudge())
    return CascadeJudge(StructuralJudge(), second, mixed_only=True)


def _llm_only(llm: LLMSource) -> Judge:
    """one LLM call per candidate pair, each merge checked against structure"""
    return StructureChecked(LLMJudge(llm.client(), fallback=StructuralJudge()))


JudgeFactory = Callable[[LLMSource], Judge]

# name -> factory; `fuse --judge` offers exactly these, in this order (help: the docstrings).
JUDGES: Registry[JudgeFactory] = Registry(
    "judge", {"structural": _structural, "llm": _cascade, "llm-only": _llm_only}
)
