"""Learn one atomic domain from one demonstration in a closed loop (DESIGN.md §1, §7).

proposal per keyframe transition -> revision -> static checks -> test problems -> planner ->
verification -> refinement, at most L rounds. Every model call and every stage is a trace line.
"""

from __future__ import annotations

import hashlib
import json
import re
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from enum import Enum
from functools import cache
from pathlib import Path
from string import Template
from typing import Any, Generic, TypeVar

from unidomain.domains import write_domain_folder
from unidomain.files import atomic_write_json, atomic_write_text
from unidomain.llm.client import LLMClient
from unidomain.llm.config import JSONMode
from unidomain.llm.errors import LLMError
from unidomain.llm.messages import (
    Message,
    assistant,
    image_from_file,
    system,
    to_openai,
    user,
)
from unidomain.llm.structured import with_instructions
from unidomain.pddl.checks import check_domain
from unidomain.pddl.diagnostics import Diagnostic, Severity, has_errors, sort_diagnostics
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.names import pddl_name
from unidomain.pddl.reader import parse_domain
from unidomain.pddl.writer import write_domain, write_problem
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.failures import (
    NOT_THE_DOMAIN,
    FailureMode,
    add_counts,
    count_modes,
    diagnostic_mode,
)
from unidomain.pretrain.jsonforms import domain_schema, verdict_schema
from unidomain.pretrain.proposal import Draft, domain_text_from_answer, json_domain
from unidomain.pretrain.repairs import repair_domain
from unidomain.pretrain.tests import (
    TestOutcome,
    TestProblem,
    hardest_solved,
    problems_schema,
    read_tests,
    run_test,
)
from unidomain.pretrain.verification import Verdict, read_verdict
from unidomain.prompts import load_prompt

TRACE_FILE = "trace.jsonl"
RESULT_FILE = "result.json"
RAW_DOMAIN_FILE = "domain.txt"
T = TypeVar("T")  # a failed item's last domain text, as the model wrote it


class Status(str, Enum):
    """How learning one demonstration ended."""

    PASSED = "passed"
    FAILED = "failed"
    ERROR = "error"


@dataclass
class Demonstration:
    """One demonstration: its id, instruction and keyframe images in order."""

    id: str
    instruction: str
    keyframes: list[Path] = field(default_factory=list)


@dataclass
class RoundReport:
    """One round: what the checks, tests and verification found."""

    round: int
    passed: bool = False
    modes: list[FailureMode] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    outcomes: list[TestOutcome] = field(default_factory=list)
    score: float | None = None
    verdict: Verdict | None = None
    too_few_tests: bool = False

    @property
    def domain_at_fault(self) -> bool:
        """Whether a refinement of the domain can fix what failed (not only tests or verdict)."""
        return any(m not in NOT_THE_DOMAIN for m in self.modes)

    @property
    def valid_tests(self) -> int:
        """Tests that could be used."""
        return sum(1 for o in self.outcomes if o.test.valid)

    @property
    def invalid_tests(self) -> int:
        """Tests that were invalid (or missing from the answer)."""
        return sum(1 for o in self.outcomes if not o.test.valid)

    @property
    def solved(self) -> int:
        """Valid tests the planner solved."""
        return sum(1 for o in self.outcomes if o.solved)

    def to_json(self) -> dict[str, Any]:
        """The round as a trace record."""
        return {
            "kind": "round",
            "round": self.round,
            "passed": self.passed,
            "failure_modes": count_modes(self.modes),
            "score": self.score,
            "valid_tests": self.valid_tests,
            "invalid_tests": self.invalid_tests,
            "solved": self.solved,
            "violations": list(self.verdict.violations) if self.verdict else [],
        }


@dataclass
class PretrainResult:
    """The outcome of learning one demonstration; `to_json` is result.json."""

    id: str
    instruction: str
    status: Status
    domain_text: str = ""
    domain: Domain | None = None
    tests: list[tuple[str, Problem]] = field(default_factory=list)
    rounds: list[RoundReport] = field(default_factory=list)
    llm_calls: int = 0
    tokens_in: int = 0
    tokens_out: int = 0
    error: str | None = None
    trace: list[dict[str, Any]] = field(default_factory=list)

    @property
    def score(self) -> float | None:
        """S of the last round (None without the solvability check)."""
        return self.rounds[-1].score if self.rounds else None

    @property
    def failure_modes(self) -> dict[str, int]:
        """Failure modes summed over all rounds."""
        total: dict[str, int] = {}
        for r in self.rounds:
            total = add_counts(total, count_modes(r.modes))
        return total

    def to_json(self) -> dict[str, Any]:
        """result.json: status, score, rounds, failure modes, invalid tests, calls, tokens."""
        out: dict[str, Any] = {
            "status": self.status.value,
            "score": None if self.score is None else round(self.score, 4),
            "rounds": len(self.rounds),
            "failure_modes": self.failure_modes,
            "invalid_tests": self.rounds[-1].invalid_tests if self.rounds else 0,
            "llm_calls": self.llm_calls,
            "tokens": {
                "input": self.tokens_in,
                "output": self.tokens_out,
                "total": self.tokens_in + self.tokens_out,
            },
        }
        if self.error is not None:
            out["error"] = self.error
        return out


def _prompt(template: str, **values: Any) -> str:
    return Template(load_prompt(template)).substitute({k: str(v) for k, v in values.items()})


def thin_keyframes(frames: list[Path], limit: int | None) -> list[Path]:
    """At most `limit` frames (None: all), evenly spaced, first and last kept."""
    if limit is None or len(frames) <= limit:
        return list(frames)
    step = (len(frames) - 1) / (limit - 1)
    return [frames[round(i * step)] for i in range(limit)]


@dataclass
class DomainCheck:
    """The static checks of one domain text: the model, diagnostics and failure modes."""

    domain: Domain | None
    diagnostics: list[Diagnostic]
    modes: list[FailureMode]

    @property
    def ok(self) -> bool:
        """Whether the domain may go to the planner."""
        return self.domain is not None and not self.modes


def static_check(text: str, name: str) -> DomainCheck:
    """Our reader and checks, before any planner call: syntax, predicates, conflicts."""
    res = parse_domain(text, "domain.pddl", lenient=True)
    diags = list(res.diagnostics)
    model = res.model if isinstance(res.model, Domain) else None
    if model is not None:
        model.name = name
        if not has_errors(diags):
            diags += repair_domain(model)
            diags += check_domain(model)
    diags = sort_diagnostics(diags)
    modes = [m for m in (diagnostic_mode(d) for d in diags) if m is not None]
    if model is None and not modes:
        modes = [FailureMode.SYNTAX_ERROR]
    if model is not None and not model.operators and not modes:
        diags.append(
            Diagnostic(Severity.ERROR, "no-operator", "the domain has no action", "domain.pddl")
        )
        modes = [FailureMode.MISSING_OPERATOR]
    return DomainCheck(model, diags, modes)


@dataclass
class Reading(Generic[T]):
    """What a stage read from one answer: the value, whether it can be used, and if not,
    what to tell the model in a follow-up turn (`score` ranks partial answers)."""

    value: T
    usable: bool
    feedback: str = ""
    score: float = 0.0
    form: str = "pddl"


def _fingerprint(stage: str, messages: list[Message], fmt: dict[str, Any] | None) -> str:
    data = json.dumps([stage, to_openai(messages), fmt], sort_keys=True, default=str)
    return hashlib.sha256(data.encode()).hexdigest()


class _Learner:
    """The state of learning one demonstration: the client, counters and the trace."""

    def __init__(self, demo: Demonstration, client: LLMClient, config: PretrainConfig) -> None:
        self.demo = demo
        self.client = client
        self.config = config
        self.name = pddl_name(demo.id, "demo")
        self.result = PretrainResult(demo.id, demo.instruction, Status.FAILED)
        self.json = _wants_json(config.answer_format, client)
        self.system = system(load_prompt("pretrain_system").strip())
        # Requests sent for this item, by content: an identical request is never sent again.
        self.sent: dict[str, tuple[str, str, str]] = {}
        self.new_calls = 0
        self.test_notes = ""  # what was wrong with the last tests, for the next request

    # -- model calls -----------------------------------------------------------------------
    def ask(
        self, stage: str, suffix: str, messages: list[Message], schema: dict[str, Any] | None
    ) -> tuple[str, str]:
        """One model call (text, finish reason); counted and traced.

        With a schema (structured answers) the request carries it as the server accepts it
        (or in the system prompt when it accepts none). A request identical to one sent
        before for this item is not sent again: its earlier answer is used.
        """
        prompt_id = f"{self.demo.id}/{suffix}"
        full = [self.system, *messages]
        fmt = None
        if schema is not None:
            fmt = self.client.response_format(stage, schema, f"pretrain_{stage}")
            if fmt is None:
                full = with_instructions(full, schema)
        key = _fingerprint(stage, full, fmt)
        if key in self.sent:
            earlier, text, finish = self.sent[key]
            self.stage(stage, prompt_id=prompt_id, reused=earlier, note="identical request")
            return text, finish
        record: dict[str, Any] = {"kind": "llm_call", "stage": stage, "prompt_id": prompt_id}
        try:
            resp = self.client.complete_whole(
                full, stage=stage, prompt_id=prompt_id, response_format=fmt
            )
        except LLMError as exc:
            self.result.trace.append({**record, "outcome": "error", "error": str(exc)})
            raise
        self.result.llm_calls += 1
        self.new_calls += 1
        self.result.tokens_in += resp.tokens_in
        self.result.tokens_out += resp.tokens_out
        record.update(
            cache_key=resp.cache_key,
            cached=resp.cached,
            tokens_in=resp.tokens_in,
            tokens_out=resp.tokens_out,
            latency_s=round(resp.latency_s, 4),
            recorded_latency_s=round(resp.recorded_latency_s, 4),
            finish_reason=resp.finish_reason,
            structured=schema is not None,
            outcome="ok",
        )
        self.result.trace.append(record)
        self.sent[key] = (prompt_id, resp.text, resp.finish_reason)
        return resp.text, resp.finish_reason

    def converse(
        self,
        stage: str,
        suffix: str,
        message: Message,
        schema: dict[str, Any] | None,
        read: Callable[[str, str], Reading[T]],
    ) -> Reading[T]:
        """Ask, read, and while the answer cannot be used, follow up saying exactly why.

        At most `config.followups` follow-up turns; the best reading is returned.
        """
        messages = [message]
        best: Reading[T] | None = None
        for turn in range(self.config.followups + 1):
            text, finish = self.ask(
                stage, suffix if turn == 0 else f"{suffix}#fix{turn}", messages, schema
            )
            reading = read(text, finish)
            if best is None or (reading.usable, reading.score) > (best.usable, best.score):
                best = reading
            if reading.usable or turn == self.config.followups:
                break
            self.stage(
                stage,
                prompt_id=f"{self.demo.id}/{suffix}",
                followup=turn + 1,
                reason=reading.feedback,
            )
            closing = load_prompt(
                "pretrain_followup_json" if schema is not None else "pretrain_followup_pddl"
            ).strip()
            messages = [*messages, assistant(text), user(f"{reading.feedback}\n\n{closing}")]
        assert best is not None
        return best

    def stage(self, stage: str, **info: Any) -> None:
        """A trace line for one of our own stages."""
        self.result.trace.append({"kind": "stage", "stage": stage, **info})

    def _format(self, kind: str) -> str:
        """The answer-format section of a prompt (with its worked example)."""
        return load_prompt(f"pretrain_format_{kind}_{'json' if self.json else 'pddl'}").strip()

    # -- stages ----------------------------------------------------------------------------
    def _read_proposal(self, draft: Draft, where: str) -> Callable[[str, str], Reading[int]]:
        def read(text: str, finish: str) -> Reading[int]:
            rejected = len(draft.rejected)
            parsed = json_domain(text, self.name, finish)
            if parsed is not None and parsed.domain is not None:
                found = draft.add_answer(write_domain(parsed.domain), where)
                form = "json"
            else:
                found = draft.add_answer(text, where)
                form = "pddl"
            if found:
                return Reading(found, True, score=found, form=form)
            why = "; ".join(draft.rejected[rejected:]) or _no_action_reason(text, finish)
            return Reading(
                0, False, feedback=f"Your answer has no usable action: {why}.", form=form
            )

        return read

    def propose(self) -> str:
        """The draft D0: one proposal per keyframe transition (one in all without images)."""
        frames = thin_keyframes(self.demo.keyframes, self.config.max_keyframes)
        steps = len(frames) - 1
        draft = Draft(
            self.name,
            example_actions=frozenset(_example_actions()),
            instruction=self.demo.instruction,
        )
        schema = domain_schema() if self.json else None
        max_side = self.client.config.image_max_side
        # Without images every step would send the same thing: one call for all the steps.
        calls = range(1, steps + 1) if self.config.vision else [0]
        for step in calls:
            values = {
                "instruction": self.demo.instruction,
                "step": step,
                "steps": steps,
                "draft": draft.text(),
                "format": self._format("domain"),
            }
            if step:
                text = _prompt("pretrain_proposal", **values)
                before = image_from_file(frames[step - 1], max_side)
                after = image_from_file(frames[step], max_side)
                message = user(text, before, after)
                suffix, where = f"proposal/{step:02d}", f"proposal {step}"
            else:
                message = user(_prompt("pretrain_proposal_text", **values))
                suffix, where = "proposal/all", "proposal"
            reading = self.converse(
                "proposal", suffix, message, schema, self._read_proposal(draft, where)
            )
            self.stage(
                "proposal",
                step=step or "all",
                actions_found=reading.value,
                form=reading.form,
                **({} if reading.usable else {"problem": reading.feedback}),
            )
        self.stage(
            "draft", actions=sorted(draft.actions), repairs=draft.repairs, rejected=draft.rejected
        )
        return draft.text()

    def _read_domain(self, text: str, finish: str) -> Reading[tuple[str, list[str]]]:
        """A domain answer is usable when it holds a domain at all: whether that domain is
        right is for the round's checks, which report errors with their lines."""
        domain_text, repairs, form = domain_text_from_answer(text, self.name, finish)
        found = "(:action" in domain_text.lower()
        if found and finish != "length":
            return Reading((domain_text, repairs), True, score=1, form=form)
        if finish == "length":
            why = "it was cut off by the output token limit; write a shorter domain"
        elif repairs and "no (define (domain" in repairs[-1]:
            why = "it holds no domain and no action"
        else:
            why = "the domain in it has no action"
        return Reading(
            (domain_text, repairs),
            False,
            feedback=f"Your answer has no usable domain: {why}.",
            score=0.5 if found else 0,
            form=form,
        )

    def revise(self, draft: str) -> str:
        """The revision call over D0 as a whole."""
        message = user(
            _prompt(
                "pretrain_revision",
                instruction=self.demo.instruction,
                draft=draft,
                name=self.name,
                format=self._format("domain"),
            )
        )
        schema = domain_schema() if self.json else None
        reading = self.converse("revision", "revision", message, schema, self._read_domain)
        text, repairs = reading.value
        self.stage("revision", repairs=repairs, form=reading.form)
        return text

    def _read_tests(self, domain: Domain) -> Callable[[str, str], Reading[list[TestProblem]]]:
        need = self.config.required_valid_tests

        def read(text: str, finish: str) -> Reading[list[TestProblem]]:
            tests = read_tests(text, domain, self.config.tests, finish)
            valid = sum(1 for t in tests if t.valid)
            form = "json" if tests and tests[0].text.startswith("{") else "pddl"
            if valid >= need:
                return Reading(tests, True, score=valid, form=form)
            return Reading(
                tests, False, feedback=test_feedback(tests, need), score=valid, form=form
            )

        return read

    def test_problems(self, domain: Domain, round_no: int) -> list[TestOutcome]:
        """Ask for K tests (predicates only), validate them, solve the valid ones.

        The request carries what was wrong with the tests of the round before, if anything:
        the same request again would get the same answer.
        """
        message = user(
            _prompt(
                "pretrain_test_problems",
                instruction=self.demo.instruction,
                vocabulary=_vocabulary(domain),
                k=self.config.tests,
                name=self.name,
                format=self._format("problems"),
                feedback=self.test_notes,
            )
        )
        schema = problems_schema(domain, self.config.tests) if self.json else None
        reading = self.converse(
            "test_problems", f"test_problems/r{round_no}", message, schema, self._read_tests(domain)
        )
        tests = reading.value
        self.test_notes = (
            ""
            if reading.usable
            else (
                "Tests written earlier for this task could not be used:\n"
                + test_feedback(tests, self.config.required_valid_tests)
                + "\n"
            )
        )
        outcomes = [run_test(t, domain, self.config) for t in tests]
        self.stage(
            "solve", round=round_no, form=reading.form, tests=[o.to_json() for o in outcomes]
        )
        return outcomes

    def verify(self, domain_text: str, outcome: TestOutcome, round_no: int) -> Verdict:
        """The commonsense check of the hardest solved test's plan (a follow-up turn when
        the verdict cannot be read)."""
        problem = outcome.test.problem
        assert problem is not None
        message = user(
            _prompt(
                "pretrain_verification",
                instruction=self.demo.instruction,
                domain=domain_text.strip(),
                problem=write_problem(problem).strip(),
                plan="\n".join(outcome.plan),
                format=load_prompt("pretrain_format_verdict").strip(),
            )
        )

        def read(text: str, finish: str) -> Reading[Verdict]:
            verdict = read_verdict(text, finish)
            why = verdict.note.removeprefix("unreadable verdict: ")
            feedback = "" if verdict.readable else f"Your verdict could not be read: {why}."
            return Reading(verdict, verdict.readable, feedback=feedback)

        schema = verdict_schema() if self.json else None
        verdict = self.converse(
            "verification", f"verification/r{round_no}", message, schema, read
        ).value
        self.stage(
            "verification",
            round=round_no,
            test=outcome.test.index,
            valid=verdict.valid,
            violations=verdict.violations,
            readable=verdict.readable,
            note=verdict.note,
        )
        return verdict

    def refine(self, domain_text: str, report: RoundReport) -> str:
        """The refinement call: what the domain got wrong; the answer is the next domain."""
        message = user(
            _prompt(
                "pretrain_refinement",
                instruction=self.demo.instruction,
                domain=domain_text.strip(),
                round=report.round,
                report=failure_report(report, self.config),
                name=self.name,
                format=self._format("domain"),
            )
        )
        schema = domain_schema() if self.json else None
        reading = self.converse(
            "refinement", f"refinement/r{report.round}", message, schema, self._read_domain
        )
        text, repairs = reading.value
        self.stage("refinement", round=report.round, repairs=repairs, form=reading.form)
        return text

    # -- one round ---------------------------------------------------------------------------
    def run_round(self, text: str, round_no: int) -> tuple[RoundReport, DomainCheck]:
        """Static checks, then (when they pass) tests and verification."""
        report = RoundReport(round_no)
        check = static_check(text, self.name)
        report.diagnostics = check.diagnostics
        report.modes.extend(check.modes)
        self.stage(
            "static_checks",
            round=round_no,
            ok=check.ok,
            diagnostics=[d.to_dict() for d in check.diagnostics],
        )
        if not check.ok or check.domain is None:
            return report, check
        domain = check.domain
        if self.config.solvability:
            report.outcomes = self.test_problems(domain, round_no)
            report.modes.extend(m for m in (o.mode for o in report.outcomes) if m is not None)
            valid = report.valid_tests
            report.score = report.solved / valid if valid else 0.0
            report.too_few_tests = valid < self.config.required_valid_tests
            if report.too_few_tests or report.score < self.config.theta:
                return report, check
        best = hardest_solved(report.outcomes)
        if self.config.verification and best is not None:
            report.verdict = self.verify(write_domain(domain), best, round_no)
            if not report.verdict.readable:
                report.modes.append(FailureMode.UNREADABLE_VERIFICATION)
                return report, check
            if not report.verdict.valid:
                report.modes.extend(
                    [FailureMode.COMMONSENSE_VIOLATION] * max(1, len(report.verdict.violations))
                )
                return report, check
        report.passed = True
        return report, check

    def run(self) -> PretrainResult:
        """The whole loop for the demonstration.

        A failed round goes to the stage that can fix it: the domain's own failures to the
        refinement call; too few usable tests to a new test request that says what was wrong
        (the domain is kept). A round that could send nothing new ends the loop.
        """
        res = self.result
        if len(self.demo.keyframes) < 2:
            res.status = Status.ERROR
            res.error = (
                f"{self.demo.id}: needs at least 2 keyframes, got {len(self.demo.keyframes)}"
            )
            return res
        self.test_notes = ""
        text = self.propose()
        if self.config.revision:
            text = self.revise(text)
        last = self.config.effective_rounds
        for round_no in range(1, last + 1):
            self.new_calls = 0
            report, check = self.run_round(text, round_no)
            res.rounds.append(report)
            res.trace.append(report.to_json())
            res.domain_text = text
            res.domain = check.domain
            res.tests = [
                (o.test.filename, o.test.problem)
                for o in report.outcomes
                if o.test.valid and o.test.problem is not None
            ]
            if report.passed:
                res.status = Status.PASSED
                return res
            if round_no == last:
                break
            if report.domain_at_fault:
                self.stage("route", round=round_no, to="refinement")
                text = self.refine(
                    write_domain(check.domain) if check.ok and check.domain else text, report
                )
            elif self.new_calls:
                self.stage(
                    "route",
                    round=round_no,
                    to="test_problems",
                    note="the domain is kept; only the tests or the verdict failed",
                )
            if self.new_calls == 0:
                self.stage(
                    "route",
                    round=round_no,
                    to="stop",
                    note="nothing new was asked: the same requests would get the same answers",
                )
                break
        res.status = Status.FAILED
        return res


def _wants_json(answer_format: str, client: LLMClient) -> bool:
    """Whether stages ask for JSON: as set, or (auto) when the endpoint enforces a schema."""
    if answer_format != "auto":
        return answer_format == "json"
    return client.json_mode("proposal") in (JSONMode.SCHEMA, JSONMode.OBJECT_SCHEMA)


def _no_action_reason(text: str, finish: str) -> str:
    if not text.strip():
        return "the answer is empty"
    if finish == "length":
        return "it was cut off by the output token limit"
    if "(:action" not in text.lower() and '"actions"' not in text:
        return 'it holds no (:action ...) form and no "actions" list'
    return "no action in it could be read"


def test_feedback(tests: list[TestProblem], need: int) -> str:
    """What was wrong with a set of tests, one line per unusable test."""
    valid = sum(1 for t in tests if t.valid)
    lines = [f"{valid} of {len(tests)} tests can be used; at least {need} are needed."]
    reasons = [(t.index, t.invalid_reason) for t in tests if not t.valid]
    if reasons and len({r for _, r in reasons}) == 1 and len(reasons) > 1:
        lines.append(f"- tests {', '.join(str(i) for i, _ in reasons)}: {reasons[0][1]}")
    else:
        lines.extend(f"- test {i}: {r}" for i, r in reasons)
    return "\n".join(lines)


@cache
def _example_actions() -> tuple[str, ...]:
    """Action names of the worked examples in the proposal prompts (copies are echoes)."""
    text = load_prompt("pretrain_format_domain_pddl")  # the JSON example is the same domain
    return tuple(sorted({m.lower() for m in re.findall(r"\(:action\s+([^\s()]+)", text)}))


def _vocabulary(domain: Domain) -> str:
    """Types and predicate declarations of a domain (never its operators)."""
    lines = []
    if domain.types:
        lines.append(
            "(:types " + " ".join(f"{t} - {p}" for t, p in sorted(domain.types.items())) + ")"
        )
    lines.append("(:predicates")
    for pred in sorted(domain.predicates.values(), key=lambda p: p.name):
        params = " ".join(f"{p.name} - {p.type}" if domain.typed else p.name for p in pred.params)
        lines.append(f"  ({pred.name}{' ' + params if params else ''})")
    lines.append(")")
    return "\n".join(lines)


def _outcome_line(o: TestOutcome) -> str:
    head = f"- test {o.test.index}: "
    if o.status == "invalid":
        return head + f"invalid test (not counted against the domain): {o.reason}"
    if o.solved:
        return head + f"solved, plan of {len(o.plan)} step(s)"
    parts = [head + f"{o.status}" + (f": {o.reason}" if o.reason else "")]
    if o.translator_error:
        parts.append(f"  translator error: {o.translator_error}")
    if o.log_excerpt:
        parts.append("  planner log (end):\n" + _indent(o.log_excerpt, "    "))
    if o.test.problem is not None:
        parts.append("  the test:\n" + _indent(write_problem(o.test.problem).strip(), "    "))
    return "\n".join(parts)


def _indent(text: str, prefix: str) -> str:
    return "\n".join(prefix + line for line in text.splitlines())


def failure_report(report: RoundReport, config: PretrainConfig) -> str:
    """What the domain got wrong in a round, in words: diagnostics, the outcome of each valid
    test, violations (invalid tests are the test writer's fault and are left out)."""
    lines: list[str] = []
    shown = [d for d in report.diagnostics if d.is_error or diagnostic_mode(d) is not None]
    shown += [d for d in report.diagnostics if d not in shown][:10]
    if shown:
        lines.append("Our checks of the domain:")
        lines.extend(f"- {d}" for d in shown)
    valid = [o for o in report.outcomes if o.test.valid]
    if valid:
        lines.append(
            f"Test problems: {report.solved} of {len(valid)} solved (the domain must solve "
            f"{config.theta:.0%} of them):"
        )
        lines.extend(_outcome_line(o) for o in valid)
    if report.verdict is not None and report.verdict.violations:
        lines.append("The plan of the hardest solved test breaks common sense:")
        lines.extend(f"- {v}" for v in report.verdict.violations)
    counts = {k: v for k, v in count_modes(report.modes).items() if k != "invalid_test"}
    if counts:
        lines.append(
            "Failure modes of this round: " + ", ".join(f"{k} {v}" for k, v in counts.items())
        )
    return "\n".join(lines)


def learn_atomic_domain(
    demo: Demonstration, client: LLMClient, config: PretrainConfig | None = None
) -> PretrainResult:
    """Learn one atomic domain; model failures end in status `error`, never an exception."""
    learner = _Learner(demo, client, config or PretrainConfig())
    started = time.perf_counter()
    try:
        result = learner.run()
    except LLMError as exc:
        result = learner.result
        result.status = Status.ERROR
        result.error = str(exc)
    result.trace.append(
        {"kind": "result", **result.to_json(), "seconds": round(time.perf_counter() - started, 3)}
    )
    return result


def write_result(result: PretrainResult, folder: Path) -> Path:
    """Write the atomic domain folder of a result: the data/atomic format + trace + result."""
    from unidomain.fusion.atomic import default_meta

    folder.mkdir(parents=True, exist_ok=True)
    if result.domain is not None:
        domain = result.domain
        tests = [(name, _for_domain(p, domain.name)) for name, p in result.tests]
        write_domain_folder(
            folder,
            domain,
            default_meta(folder.name, domain),
            instruction=result.instruction,
            tests=tests,
        )
    else:
        atomic_write_text(folder / "instruction.txt", result.instruction.strip() + "\n")
    if result.status is not Status.PASSED and result.domain_text:
        # The last domain exactly as the model wrote it: our lines in the trace refer to it.
        atomic_write_text(folder / RAW_DOMAIN_FILE, result.domain_text)
    lines = "".join(_json_line(r) for r in result.trace)
    atomic_write_text(folder / TRACE_FILE, lines)
    atomic_write_json(folder / RESULT_FILE, result.to_json())
    return folder


def _for_domain(problem: Problem, name: str) -> Problem:
    return replace(problem, domain_name=name)


def _json_line(record: dict[str, Any]) -> str:
    return json.dumps(record, sort_keys=True, ensure_ascii=False) + "\n"
