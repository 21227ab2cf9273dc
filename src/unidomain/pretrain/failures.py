"""Named failure modes of a pretraining round (the paper's appendix F), and how they are found."""

from __future__ import annotations

from collections import Counter
from enum import Enum

from unidomain.pddl.diagnostics import Diagnostic


class FailureMode(str, Enum):
    """Why a round of the loop did not pass (invalid tests are counted but do not fail it)."""

    SYNTAX_ERROR = "syntax_error"
    UNDEFINED_PREDICATE = "undefined_predicate"
    MISSING_OPERATOR = "missing_operator"
    LOGICAL_CONFLICT = "logical_conflict"
    INVALID_TEST = "invalid_test"
    UNSOLVABLE_TEST = "unsolvable_test"
    PLANNER_TIMEOUT = "planner_timeout"
    COMMONSENSE_VIOLATION = "commonsense_violation"
    UNREADABLE_VERIFICATION = "unreadable_verification"


# Modes that are not the domain's fault: a refinement of the domain cannot fix them.
NOT_THE_DOMAIN = frozenset({FailureMode.INVALID_TEST, FailureMode.UNREADABLE_VERIFICATION})


# Diagnostic codes of our reader and checks that make a domain unusable, by failure mode.
# Repairs the lenient reader made (warnings) are passed on to refinement but fail nothing.
_UNDEFINED_CODES = frozenset({"undefined-predicate", "arity-mismatch", "undefined-function"})
_CONFLICT_CODES = frozenset(
    {"contradictory-precondition", "add-delete-conflict", "never-applicable", "type-cycle"}
)


def diagnostic_mode(diag: Diagnostic) -> FailureMode | None:
    """The failure mode a diagnostic of a domain stands for, or None when it fails nothing."""
    if diag.code in _CONFLICT_CODES:
        return FailureMode.LOGICAL_CONFLICT
    if not diag.is_error:
        return None
    if diag.code in _UNDEFINED_CODES:
        return FailureMode.UNDEFINED_PREDICATE
    return FailureMode.SYNTAX_ERROR


def count_modes(modes: list[FailureMode]) -> dict[str, int]:
    """Counts by mode value, keys sorted (only modes that occurred)."""
    counts = Counter(m.value for m in modes)
    return {k: counts[k] for k in sorted(counts)}


def add_counts(total: dict[str, int], more: dict[str, int]) -> dict[str, int]:
    """`total` plus `more`, keys sorted."""
    merged = Counter(total)
    merged.update(more)
    return {k: merged[k] for k in sorted(merged)}
