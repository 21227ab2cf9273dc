"""Test problems of the solvability check: read from an answer, validated, solved, reported.

A test is checked before it is used (it parses, its objects and predicates are declared, its
goal is not already true and does not contradict itself); an invalid test is reported as such
and never blamed on the domain. Valid tests go to the planner with limits.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field, replace
from typing import Any

from unidomain.llm.errors import ExtractionError
from unidomain.llm.structured import extract_json
from unidomain.pddl.checks import check_problem
from unidomain.pddl.diagnostics import Diagnostic
from unidomain.pddl.jsonforms import problem_from_json, problem_schema
from unidomain.pddl.model import OBJECT, Atom, Domain, Problem
from unidomain.pddl.problem_repair import repair_problem
from unidomain.pddl.reader import parse_problem
from unidomain.planner import Limits, PlanResult, PlanStatus, solve
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.failures import FailureMode
from unidomain.pretrain.proposal import clean_answer, find_forms

_PROBLEM_FORM = re.compile(r"\(\s*define\s*\(\s*problem\b", re.I)
# Status of a test the planner was not asked about: no operator can make its goal true.
NO_PRODUCER = "no_operator_adds"
INVALID = "invalid"
_PROSE_HEADINGS = re.compile(r"^\W*(objects|init|initial state|goal)\W*:", re.I | re.M)
_LOOSE_SECTION = re.compile(r"\(\s*:(objects|init|goal)\b", re.I)


def problems_schema(domain: Domain, k: int) -> dict[str, Any]:
    """The JSON Schema of a test-problems answer: `{"problems": [<grounding shape>, ...]}`."""
    one = problem_schema(domain, max_objects=12, max_atoms=24)
    return {
        "type": "object",
        # exactly K: a grammar-constrained model cannot stop after one test
        "properties": {"problems": {"type": "array", "items": one, "minItems": k, "maxItems": k}},
        "required": ["problems"],
        "additionalProperties": False,
    }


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


def _json_problems(answer: str) -> list[Any] | None:
    """The problem objects of a JSON answer, or None when it holds no JSON of that shape."""
    if answer.find("{") < 0:
        return None
    paren = answer.lower().find("(define")
    if 0 <= paren < answer.find("{"):
        return None
    try:
        data = extract_json(answer)
    except ExtractionError:
        return None
    if isinstance(data, dict):
        for key in ("problems", "tests", "test_problems"):
            if isinstance(data.get(key), list):
                return list(data[key])
        if "init" in data or "goal" in data:
            return [data]
        return None
    if isinstance(data, list) and all(isinstance(x, dict) for x in data):
        return list(data)
    return None


def read_tests(
    answer: str, domain: Domain, k: int, finish_reason: str | None = "stop"
) -> list[TestProblem]:
    """The first `k` problems of an answer (JSON objects or PDDL forms), each validated;
    missing ones are invalid, with the reason the answer held none when it held none."""
    items = _json_problems(answer)
    texts: list[tuple[str, int]] = []
    if items is None:
        forms = [
            f for f in find_forms(clean_answer(answer), "define") if _PROBLEM_FORM.match(f.text)
        ]
        texts = [(f.text, f.closed) for f in forms]
        found = len(forms)
    else:
        found = len(items)
    why = f"missing: the answer has {found} problem(s)"
    if found == 0:
        why = "missing: " + no_problem_diagnosis(answer)
    elif finish_reason == "length" and found < k:
        why += " (it was cut off by the output token limit; write shorter tests)"
    tests: list[TestProblem] = []
    for i in range(1, k + 1):
        if i > found:
            tests.append(TestProblem(i, "", invalid_reason=why))
            continue
        if items is not None:
            test = TestProblem(i, json.dumps(items[i - 1], sort_keys=True))
            validate_json_test(test, items[i - 1], domain)
        else:
            text, closed = texts[i - 1]
            test = TestProblem(i, text)
            if closed:
                test.repairs.append(f"the problem was not closed; added {closed} ')'")
            validate_test(test, domain)
        tests.append(test)
    return tests


def no_problem_diagnosis(answer: str) -> str:
    """Why an answer holds no test problem, concretely enough for the model to act on."""
    text = answer.strip()
    if not text:
        return "the answer is empty"
    headings = sorted({m.group(1).lower() for m in _PROSE_HEADINGS.finditer(text)})
    if headings:
        shown = ", ".join(f"'{h.capitalize()}:'" for h in headings)
        return (
            f"the tests are written as prose with headings ({shown}), which cannot be read; "
            "each test must be one problem in the answer format, with its objects, initial "
            "facts and goal facts"
        )
    if _LOOSE_SECTION.search(text) and "(define" not in text.lower():
        return "the (:objects ...), (:init ...) and (:goal ...) parts are not inside a problem form"
    if "{" in text:
        return "the JSON in the answer holds no list of problems under the key 'problems'"
    return "the answer holds no test problem"


def _first_error(diags: list[Diagnostic]) -> Diagnostic | None:
    return next((d for d in diags if d.is_error), None)


def _untyped(test: TestProblem, problem: Problem, domain: Domain) -> Problem:
    """In a domain without types every object is an `object`: other types are dropped."""
    if domain.types or all(t == OBJECT for t in problem.objects.values()):
        return problem
    dropped = sorted({t for t in problem.objects.values() if t != OBJECT})
    test.repairs.append(
        f"the domain declares no types: dropped the object type(s) {', '.join(dropped)}"
    )
    return replace(problem, objects=dict.fromkeys(problem.objects, OBJECT))


def validate_json_test(test: TestProblem, data: Any, domain: Domain) -> None:
    """Read and check one JSON test against `domain` (after the deterministic repairs)."""
    problem, notes = problem_from_json(data, domain, f"test_{test.index}", check=False)
    if problem is not None:
        problem = _untyped(test, problem, domain)
    err = _first_error(notes)
    test.repairs.extend(d.message for d in notes if not d.is_error)
    if problem is None or err is not None:
        test.invalid_reason = err.message if err else "not a problem object"
        return
    declared = data.get("objects") if isinstance(data, dict) else None
    names = {o.get("name") if isinstance(o, dict) else o for o in declared or []}
    original = replace(problem, objects={k: v for k, v in problem.objects.items() if k in names})
    if not _invented_in_goal(test, original, problem):
        check_test(test, problem, domain)


def validate_test(test: TestProblem, domain: Domain) -> None:
    """Parse and check one test against `domain`; sets `problem` or `invalid_reason`."""
    res = parse_problem(test.text, f"test_{test.index:02d}.pddl", lenient=True)
    err = _first_error(res.diagnostics)
    if not isinstance(res.model, Problem) or err is not None:
        test.invalid_reason = f"does not parse: {err.message if err else 'not a problem'}"
        return
    original = _untyped(test, replace(res.model, domain_name=domain.name), domain)
    problem, notes = repair_problem(domain, original)
    test.repairs.extend(d.message for d in notes)
    if not _invented_in_goal(test, original, problem):
        check_test(test, problem, domain)


def _invented_in_goal(test: TestProblem, original: Problem, repaired: Problem) -> bool:
    """Whether the repairs declared an object that only the goal names (then the test is
    invalid: nothing says where that object is, so no domain could reach the goal)."""
    in_init = {a for atom in repaired.init for a in atom.args}
    invented = sorted(set(repaired.objects) - set(original.objects) - in_init)
    if invented:
        test.invalid_reason = (
            f"'{invented[0]}' appears only in the goal: it is neither declared as an object "
            "nor in the initial state"
        )
    return bool(invented)


def check_test(test: TestProblem, problem: Problem, domain: Domain) -> None:
    """The checks every test passes before use: declared names, a goal not yet true."""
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
