"""Learn one atomic domain from one demonstration in a closed loop (DESIGN.md §1, §7).

proposal per keyframe transition -> revision -> static checks -> test problems -> planner ->
verification -> refinement, at most L rounds. Every model call and every stage is a trace line.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field, replace
from enum import Enum
from pathlib import Path
from string import Template
from typing import Any

from unidomain.domains import write_domain_folder
from unidomain.files import atomic_write_json, atomic_write_text
from unidomain.llm.client import LLMClient
from unidomain.llm.errors import LLMAuthError, LLMError
from unidomain.llm.messages import Message, image_from_file, system, user
from unidomain.pddl.checks import check_domain
from unidomain.pddl.diagnostics import Diagnostic, Severity, has_errors, sort_diagnostics
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.names import pddl_name
from unidomain.pddl.reader import parse_domain
from unidomain.pddl.writer import write_domain, write_problem
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.failures import FailureMode, add_counts, count_modes, diagnostic_mode
from unidomain.pretrain.proposal import Draft, domain_from_answer
from unidomain.pretrain.tests import TestOutcome, hardest_solved, read_tests, run_test
from unidomain.pretrain.verification import Verdict, read_verdict
from unidomain.prompts import load_prompt

TRACE_FILE = "trace.jsonl"
RESULT_FILE = "result.json"
RAW_DOMAIN_FILE = "domain.txt"  # a failed item's last domain text, as the model wrote it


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


class _Learner:
    """The state of learning one demonstration: the client, counters and the trace."""

    def __init__(self, demo: Demonstration, client: LLMClient, config: PretrainConfig) -> None:
        self.demo = demo
        self.client = client
        self.config = config
        self.name = pddl_name(demo.id, "demo")
        self.result = PretrainResult(demo.id, demo.instruction, Status.FAILED)
        self.system = system(load_prompt("pretrain_system").strip())

    # -- model calls -----------------------------------------------------------------------
    def ask(self, stage: str, suffix: str, message: Message, sample: int = 0) -> str:
        """One model call; counted, traced, and its text returned.

        `sample` > 0 asks again for a request sent before (fresh tests in a later round).
        """
        prompt_id = f"{self.demo.id}/{suffix}"
        record: dict[str, Any] = {"kind": "llm_call", "stage": stage, "prompt_id": prompt_id}
        try:
            resp = self.client.complete(
                [self.system, message], stage=stage, prompt_id=prompt_id, sample=sample
            )
        except LLMError as exc:
            self.result.trace.append({**record, "outcome": "error", "error": str(exc)})
            raise
        self.result.llm_calls += 1
        self.result.tokens_in += resp.tokens_in
        self.result.tokens_out += resp.tokens_out
        record.update(
            cache_key=resp.cache_key,
            cached=resp.cached,
            tokens_in=resp.tokens_in,
            tokens_out=resp.tokens_out,
            latency_s=round(resp.latency_s, 4),
            finish_reason=resp.finish_reason,
            outcome="ok",
        )
        self.result.trace.append(record)
        return resp.text

    def stage(self, stage: str, **info: Any) -> None:
        """A trace line for one of our own stages."""
        self.result.trace.append({"kind": "stage", "stage": stage, **info})

    # -- stages ----------------------------------------------------------------------------
    def propose(self) -> str:
        """One proposal call per keyframe transition; the assembled draft D0."""
        frames = thin_keyframes(self.demo.keyframes, self.config.max_keyframes)
        steps = len(frames) - 1
        draft = Draft(self.name)
        max_side = self.client.config.image_max_side
        for step in range(1, steps + 1):
            values = {
                "instruction": self.demo.instruction,
                "step": step,
                "steps": steps,
                "draft": draft.text(),
            }
            if self.config.vision:
                text = _prompt("pretrain_proposal", **values)
                before = image_from_file(frames[step - 1], max_side)
                after = image_from_file(frames[step], max_side)
                message = user(text, before, after)
            else:
                message = user(_prompt("pretrain_proposal_text", **values))
            answer = self.ask("proposal", f"proposal/{step:02d}", message)
            found = draft.add_answer(answer, f"proposal {step}")
            self.stage("proposal", step=step, actions_found=found)
        self.stage("draft", actions=sorted(draft.actions), repairs=draft.repairs)
        return draft.text()

    def revise(self, draft: str) -> str:
        """The revision call over D0 as a whole."""
        message = user(
            _prompt(
                "pretrain_revision", instruction=self.demo.instruction, draft=draft, name=self.name
            )
        )
        text, repairs = domain_from_answer(self.ask("revision", "revision", message), self.name)
        self.stage("revision", repairs=repairs)
        return text

    def test_problems(self, domain: Domain, round_no: int) -> list[TestOutcome]:
        """Ask for K tests (predicates only), validate them, solve the valid ones."""
        vocabulary = _vocabulary(domain)
        message = user(
            _prompt(
                "pretrain_test_problems",
                instruction=self.demo.instruction,
                vocabulary=vocabulary,
                k=self.config.tests,
                name=self.name,
            )
        )
        answer = self.ask(
            "test_problems", f"test_problems/r{round_no}", message, sample=round_no - 1
        )
        tests = read_tests(answer, domain, self.config.tests)
        outcomes = [run_test(t, domain, self.config) for t in tests]
        self.stage("solve", round=round_no, tests=[o.to_json() for o in outcomes])
        return outcomes

    def verify(self, domain_text: str, outcome: TestOutcome, round_no: int) -> Verdict:
        """The commonsense check of the hardest solved test's plan."""
        problem = outcome.test.problem
        assert problem is not None
        message = user(
            _prompt(
                "pretrain_verification",
                instruction=self.demo.instruction,
                domain=domain_text.strip(),
                problem=write_problem(problem).strip(),
                plan="\n".join(outcome.plan),
            )
        )
        verdict = read_verdict(self.ask("verification", f"verification/r{round_no}", message))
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
        """The refinement call: everything that went wrong; the answer is the next domain."""
        message = user(
            _prompt(
                "pretrain_refinement",
                instruction=self.demo.instruction,
                domain=domain_text.strip(),
                round=report.round,
                report=failure_report(report, self.config),
                name=self.name,
            )
        )
        answer = self.ask("refinement", f"refinement/r{report.round}", message)
        text, repairs = domain_from_answer(answer, self.name)
        self.stage("refinement", round=report.round, repairs=repairs)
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
            if valid < self.config.min_valid_tests or report.score < self.config.theta:
                return report, check
        best = hardest_solved(report.outcomes)
        if self.config.verification and best is not None:
            report.verdict = self.verify(write_domain(domain), best, round_no)
            if not report.verdict.valid:
                report.modes.extend(
                    [FailureMode.COMMONSENSE_VIOLATION] * max(1, len(report.verdict.violations))
                )
                return report, check
        report.passed = True
        return report, check

    def run(self) -> PretrainResult:
        """The whole loop for the demonstration."""
        res = self.result
        if len(self.demo.keyframes) < 2:
            res.status = Status.ERROR
            res.error = (
                f"{self.demo.id}: needs at least 2 keyframes, got {len(self.demo.keyframes)}"
            )
            return res
        text = self.propose()
        if self.config.revision:
            text = self.revise(text)
        last = self.config.effective_rounds
        for round_no in range(1, last + 1):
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
            if round_no < last:
                text = self.refine(
                    write_domain(check.domain) if check.ok and check.domain else text, report
                )
        res.status = Status.FAILED
        return res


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
    """What went wrong in a round, in words: diagnostics, each test's outcome, violations."""
    lines: list[str] = []
    shown = [d for d in report.diagnostics if d.is_error or diagnostic_mode(d) is not None]
    shown += [d for d in report.diagnostics if d not in shown][:10]
    if shown:
        lines.append("Our checks of the domain:")
        lines.extend(f"- {d}" for d in shown)
    if report.outcomes:
        score = f"{report.score:.2f}" if report.score is not None else "-"
        lines.append(
            f"Test problems: {report.valid_tests} valid of {len(report.outcomes)}, "
            f"{report.solved} solved (score {score}; the domain needs {config.theta:.2f} and "
            f"at least {config.min_valid_tests} valid tests):"
        )
        lines.extend(_outcome_line(o) for o in report.outcomes)
    if report.verdict is not None and report.verdict.violations:
        lines.append("The plan of the hardest solved test breaks common sense:")
        lines.extend(f"- {v}" for v in report.verdict.violations)
    counts = count_modes(report.modes)
    if counts:
        lines.append(
            "Failure modes of this round: " + ", ".join(f"{k} {v}" for k, v in counts.items())
        )
    return "\n".join(lines)


def learn_atomic_domain(
    demo: Demonstration, client: LLMClient, config: PretrainConfig | None = None
) -> PretrainResult:
    """Learn one atomic domain; model failures end in status `error`, never an exception,
    except a refused API key (LLMAuthError): that stops the whole batch."""
    learner = _Learner(demo, client, config or PretrainConfig())
    started = time.perf_counter()
    try:
        result = learner.run()
    except LLMAuthError:
        raise  # a bad key is the batch's configuration, not this demonstration's outcome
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
