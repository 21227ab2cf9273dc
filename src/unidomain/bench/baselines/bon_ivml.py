"""BoN-iVML: best of N model-written domains, verbalised feedback, then the problem and a planner.

N domains are sampled for the task; each is read and checked (`unidomain.pddl` checks, and
whether its actions are named after the skills), and the findings are put into words. The
domain with the fewest findings is chosen and, if it has any, sent back with them for one
revision (kept if it is no worse). The model then writes the problem for that domain and Fast
Downward plans; when the planner finds no plan, its verdict goes back for one more revision of
the domain. Skills are read from the action names, as for VLM-PDDL. Every call counts.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from unidomain.bench.baselines import STAGE_PREFIX, skill_of_action, task_messages
from unidomain.bench.baselines.isr_llm import read_problem_answer
from unidomain.bench.protocol import MethodPlan, MethodSettings
from unidomain.bench.suite import Task
from unidomain.domains import SKILLS, DomainFolder, DomainMeta, OperatorInfo
from unidomain.errors import InputError
from unidomain.llm.errors import ExtractionError
from unidomain.llm.messages import Message, assistant, user
from unidomain.llm.structured import extract_pddl
from unidomain.pddl.checks import check_domain
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.reader import parse_domain
from unidomain.pddl.writer import write_problem
from unidomain.planner import DEFAULT_OPTIMAL, Limits, solve
from unidomain.prompts import load_prompt


@dataclass
class Candidate:
    """One model-written domain: its text, the domain if readable, and the findings in words."""

    text: str
    domain: Domain | None
    errors: list[str] = field(default_factory=list)
    remarks: list[str] = field(default_factory=list)  # warnings and unnamed actions

    def score(self) -> tuple[int, int, int]:
        """Lower is better: unreadable last, then by errors, then by remarks."""
        return (self.domain is None, len(self.errors), len(self.remarks))

    def feedback(self) -> str:
        """The findings as a list of sentences."""
        return "\n".join(f"- {line}" for line in self.errors + self.remarks)


def judge_domain(text: str) -> Candidate:
    """Read and check an answer's domain; every finding verbalised."""
    try:
        block = extract_pddl(text, "domain")
    except ExtractionError as exc:
        return Candidate(text, None, [f"no complete PDDL domain could be read: {exc}"])
    res = parse_domain(block, "<domain>", lenient=True)
    diags = list(res.diagnostics)
    domain = res.model if isinstance(res.model, Domain) else None
    if domain is not None:
        diags += check_domain(domain)
    errors = [str(d) for d in diags if d.is_error]
    remarks = [str(d) for d in diags if not d.is_error]
    if domain is None or errors:
        return Candidate(block, None, errors or ["the domain could not be read"], remarks)
    for name in sorted(domain.operators):
        if skill_of_action(name, domain.operators[name].parameter_names) is None:
            remarks.append(
                f"action '{name}' is not named after a skill; start its name with one of "
                + ", ".join(sorted(SKILLS))
            )
    return Candidate(block, domain, [], remarks)


class BonIvml:
    """BoN-iVML: N sampled domains, the best by verbalised checks, revised; problem; planner."""

    name = "bon-ivml"
    uses_llm = True
    samples = 3  # N: domains sampled
    search = DEFAULT_OPTIMAL
    time_limit_s = 60.0

    def __init__(self, settings: MethodSettings) -> None:
        if settings.client is None:
            raise InputError(f"the {self.name} baseline needs a configured model")
        self.client: Any = settings.client
        self.latency = 0.0
        self.calls = 0

    def _ask(self, messages: list[Message], task: Task, what: str, sample: int = 0) -> str:
        resp = self.client.complete(
            messages,
            stage=f"{STAGE_PREFIX}.bon_ivml",
            prompt_id=f"{task.id}/{self.name}/{what}",
            sample=sample,
        )
        self.calls += 1
        self.latency += float(resp.latency_s)
        return str(resp.text)

    def _revise(
        self, base: list[Message], task: Task, best: Candidate, feedback: str, what: str
    ) -> Candidate:
        """One revision with the feedback; the revised domain if it is no worse."""
        ask = load_prompt("bench_bon_feedback").format(domain=best.text.strip(), feedback=feedback)
        answer = self._ask([*base, assistant(best.text), user(ask)], task, f"revise-{what}")
        revised = judge_domain(answer)
        return revised if revised.score() <= best.score() else best

    def plan(self, task: Task) -> MethodPlan:
        """The planner's plan on the chosen domain and the model's problem."""
        self.latency, self.calls = 0.0, 0
        base = task_messages(task, "bench_bon_domain")
        candidates = [
            judge_domain(self._ask(base, task, f"domain/{i}", sample=i))
            for i in range(self.samples)
        ]
        best = min(candidates, key=Candidate.score)  # the first among equals
        if best.errors or best.remarks:
            best = self._revise(base, task, best, best.feedback(), "checks")
        if best.domain is None:
            why = f"no usable domain among {self.samples}: {best.errors[0]}"
            return MethodPlan(None, None, why, self.latency, self.calls, "parse_error")
        problem, errors = self._problem(base, task, best)
        if problem is None:
            why = f"unusable PDDL problem: {errors[0]}"
            return MethodPlan(None, None, why, self.latency, self.calls, "parse_error")
        lines, verdict = self._solve(best.domain, problem)
        if lines is None:
            feedback = (
                f"- with this problem:\n{write_problem(problem).strip()}\n"
                f"  the planner found no plan ({verdict}); the goal must be reachable"
            )
            revised = self._revise(base, task, best, feedback, "planner")
            if revised is not best and revised.domain is not None:
                best = revised
                lines, verdict = self._solve(revised.domain, problem)
        if lines is None:
            return MethodPlan(None, None, f"planner: {verdict}", self.latency, self.calls)
        assert best.domain is not None
        folder = DomainFolder(Path("<bon-ivml>"), best.domain, _skill_meta(best.domain))
        return MethodPlan("\n".join(lines) + "\n", folder, "", self.latency, self.calls)

    def _problem(
        self, base: list[Message], task: Task, best: Candidate
    ) -> tuple[Problem | None, list[str]]:
        assert best.domain is not None
        ask = load_prompt("bench_bon_problem").strip()
        answer = self._ask([*base, assistant(best.text), user(ask)], task, "problem")
        return read_problem_answer(answer, best.domain)

    def _solve(self, domain: Domain, problem: Problem) -> tuple[list[str] | None, str]:
        result = solve(domain, problem, self.search, Limits(time_s=self.time_limit_s))
        if not result.status.solved or result.plan is None:
            return None, result.status.value
        return list(result.plan.lines()), ""


def _skill_meta(domain: Domain) -> DomainMeta:
    """Skill annotations read from the action names."""
    meta = DomainMeta()
    for name, op in domain.operators.items():
        meta.operators[name] = OperatorInfo(skill_of_action(name, op.parameter_names))
    return meta
