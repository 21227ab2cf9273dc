"""Test problems of the solvability check: read from an answer, validated, solved, reported.

A test is checked before it is used (it parses, its objects and predicates are declared, its
goal is not already true and does not contradict itself); an invalid test is reported as such
and never blamed on the domain. Valid tests go to the planner with limits.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from typing import Any

from unidomain.pddl.checks import check_problem
from unidomain.pddl.diagnostics import Diagnostic
from unidomain.pddl.model import Atom, Domain, Problem
from unidomain.pddl.reader import parse_problem
from unidomain.planner import Limits, PlanResult, PlanStatus, solve
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.failures import FailureMode
from unidomain.pretrain.proposal import clean_answer, find_forms

_PROBLEM_FORM = re.compile(r"\(\s*define\s*\(\s*problem\b", re.I)
# Status of a test the planner was not asked about: no operator can make its goal true.
NO_PRODUCER = "no_operator_adds"
INVALID = "invalid"


@dataclass
class TestProblem:
    """One test problem as the model wrote it, and whether it can be used."""

    index: int  # 1-based position in the answer
    text: str
    problem: Problem | None = None
    invalid_reason: str = ""
    repairs: list[str] = field(default_factory=list)

    @property
    def valid(self) -> bool:
        """Whether the test may be used to judge the domain."""
        return self.problem is not None and not self.invalid_reason

    @property
    def filename(self) -> str:
        """The file name of the test in the atomic domain folder."""
        return f"task_{self.index:02d}.pddl"


@dataclass
class TestOutcome:
    """What came of one test problem: invalid, or the planner's verdict with its evidence."""

    test: TestProblem
    status: str  # "invalid", "no_operator_adds", or a PlanStatus value
    reason: str = ""
    plan: list[str] = field(default_factory=list)
    cost: int | None = None
    translator_error: str = ""
    log_excerpt: str = ""
    time_s: float = 0.0

    @property
    def solved(self) -> bool:
        """Whether a validated plan was found."""
        return self.status in (
            PlanStatus.SOLVED_OPTIMALLY.value,
            PlanStatus.SOLVED_SATISFICING.value,
        )

    @property
    def mode(self) -> FailureMode | None:
        """The failure mode this outcome counts as (None when solved)."""
        if self.status == INVALID:
            return FailureMode.INVALID_TEST
        if self.status == NO_PRODUCER:
            return FailureMode.MISSING_OPERATOR
        if self.status == PlanStatus.TIMEOUT.value:
            return FailureMode.PLANNER_TIMEOUT
        if self.solved:
            return None
        return FailureMode.UNSOLVABLE_TEST

    def to_json(self) -> dict[str, Any]:
        """The outcome as a trace record."""
        return {
            "test": self.test.index,
            "status": self.status,
            "reason": self.reason,
            "plan": list(self.plan),
            "cost": self.cost,
            "translator_error": self.translator_error,
            "time_s": round(self.time_s, 3),
        }


def read_tests(answer: str, domain: Domain, k: int) -> list[TestProblem]:
    """The first `k` problem forms of an answer, each validated; missing ones are invalid."""
    forms = [f for f in find_forms(clean_answer(answer), "define") if _PROBLEM_FORM.match(f.text)]
    tests: list[TestProblem] = []
    for i in range(1, k + 1):
        if i > len(forms):
            tests.append(
                TestProblem(
                    i, "", invalid_reason=f"missing: the answer has {len(forms)} problem(s)"
                )
            )
            continue
        form = forms[i - 1]
        test = TestProblem(i, form.text)
        if form.closed:
            test.repairs.append(f"the problem was not closed; added {form.closed} ')'")
        validate_test(test, domain)
        tests.append(test)
    return tests


def _first_error(diags: list[Diagnostic]) -> Diagnostic | None:
    return next((d for d in diags if d.is_error), None)


def validate_test(test: TestProblem, domain: Domain) -> None:
    """Parse and check one test against `domain`; sets `problem` or `invalid_reason`."""
    res = parse_problem(test.text, f"test_{test.index:02d}.pddl", lenient=True)
    err = _first_error(res.diagnostics)
    if not isinstance(res.model, Problem) or err is not None:
        test.invalid_reason = f"does not parse: {err.message if err else 'not a problem'}"
        return
    problem = replace(res.model, domain_name=domain.name)
    # Only facts, objects and goal are the test's business; an action that uses an
    # undeclared constant is a domain problem, reported by the domain checks.
    diags = [
        d
        for d in check_problem(domain, problem)
        if d.is_error and not d.message.startswith("action '")
    ]
    if diags:
        test.invalid_reason = diags[0].message
        return
    if not problem.goal:
        test.invalid_reason = "the goal is empty"
        return
    positive = {lit.atom for lit in problem.goal if lit.positive}
    negative = {lit.atom for lit in problem.goal if not lit.positive}
    clash = sorted(positive & negative, key=Atom.sort_key)
    if clash:
        test.invalid_reason = f"contradictory goal: it asks for {clash[0]} and (not {clash[0]})"
        return
    if positive <= problem.init and not (negative & problem.init):
        test.invalid_reason = "the goal already holds in the initial state"
        return
    test.problem = problem


def unproducible_goal(domain: Domain, problem: Problem) -> Atom | None:
    """A goal literal false at the start that no operator can make true (by predicate)."""
    adds = {a.predicate for op in domain.operators.values() for a in op.add_effects}
    dels = {a.predicate for op in domain.operators.values() for a in op.del_effects}
    for lit in sorted(problem.goal, key=lambda x: x.sort_key()):
        if lit.positive and lit.atom not in problem.init and lit.predicate not in adds:
            return lit.atom
        if not lit.positive and lit.atom in problem.init and lit.predicate not in dels:
            return lit.atom
    return None


def _translator_error(result: PlanResult) -> str:
    lines = [
        ln.strip()
        for ln in result.translator_log.splitlines()
        if re.search(r"error|exception|unsolvable|not supported", ln, re.I)
    ]
    return "\n".join(lines[-5:])


def run_test(test: TestProblem, domain: Domain, config: PretrainConfig) -> TestOutcome:
    """The outcome of one test: invalid, no operator for a goal, or the planner's result."""
    if not test.valid or test.problem is None:
        return TestOutcome(test, INVALID, test.invalid_reason)
    missing = unproducible_goal(domain, test.problem)
    if missing is not None:
        return TestOutcome(
            test,
            NO_PRODUCER,
            f"no operator makes the goal {missing} true"
            if missing not in test.problem.init
            else f"no operator makes {missing} false, as the goal asks",
        )
    limits = Limits(time_s=config.planner_time_s, memory_mb=config.planner_memory_mb)
    result = solve(domain, test.problem, config.planner, limits=limits)
    log = (result.search_log or result.translator_log).strip()
    return TestOutcome(
        test,
        result.status.value,
        result.reason,
        plan=result.plan.lines() if result.plan is not None and result.status.solved else [],
        cost=result.cost if result.status.solved else None,
        translator_error=_translator_error(result),
        log_excerpt=log[-config.log_excerpt_chars :] if not result.status.solved else "",
        time_s=result.time_s,
    )


def hardest_solved(outcomes: list[TestOutcome]) -> TestOutcome | None:
    """The solved test with the longest plan (the later one on a tie: tests grow harder)."""
    solved = [o for o in outcomes if o.solved]
    if not solved:
        return None
    return max(solved, key=lambda o: (o.cost if o.cost is not None else len(o.plan), o.test.index))
