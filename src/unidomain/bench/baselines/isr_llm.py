"""ISR-LLM: an LLM-written PDDL problem, an LLM planner, and validator feedback to revise it.

The model first translates the task into a PDDL problem in the meta-domain's vocabulary (the
knowledge our own method plans with, so its problems are scored for grounding accuracy like
ours; the reference world stays hidden); the checker's errors go back for one fix. The model
then plans on that domain and problem, writing skill calls; the validator (the task's
reference-world simulation) names the first failing step and its false precondition, or the
unmet goal, and the model revises the plan, at most `max_iterations` times. Every call counts.
"""

from __future__ import annotations

from typing import Any

from unidomain.bench.baselines import STAGE_PREFIX, plan_section
from unidomain.bench.evaluate import Evaluation, PlanReadError, evaluate_calls, read_calls
from unidomain.bench.protocol import MethodPlan, MethodSettings
from unidomain.bench.suite import Task
from unidomain.domains import read_domain_folder
from unidomain.errors import InputError
from unidomain.llm.errors import ExtractionError
from unidomain.llm.messages import Message, assistant, image_from_file, system, user
from unidomain.llm.structured import extract_pddl
from unidomain.pddl.checks import check_problem
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.reader import parse_problem
from unidomain.pddl.writer import write_domain, write_problem
from unidomain.prompts import load_prompt

_TOLERATED = {"domain-name-mismatch"}  # a problem naming its domain differently still reads


def read_problem_answer(text: str, domain: Domain) -> tuple[Problem | None, list[str]]:
    """The answer's PDDL problem checked against the domain: (problem, []) or (None, errors)."""
    try:
        block = extract_pddl(text, "problem")
    except ExtractionError as exc:
        return None, [str(exc)]
    res = parse_problem(block, "<answer problem>", lenient=True)
    diags = list(res.diagnostics)
    if isinstance(res.model, Problem):
        diags += check_problem(domain, res.model)
    errors = [str(d) for d in diags if d.is_error and d.code not in _TOLERATED]
    if not isinstance(res.model, Problem) or errors:
        return None, errors or ["no problem in the answer"]
    return res.model, []


def verbalise(evaluation: Evaluation) -> str:
    """The validator's verdict in words: the failing step and why, or the unmet goal."""
    failure = evaluation.failure
    if failure is None:
        return "Every step executed and the goal is reached."
    if failure.cls == "goal_unmet":
        unmet = failure.reason.removeprefix("goal not met: ")
        return f"Every step executed, but these goal facts do not hold at the end: {unmet}."
    if failure.step is not None:
        done = failure.step - 1
        ok = f"Steps 1-{done} executed. " if done > 1 else "Step 1 executed. " if done else ""
        return f"{ok}Step {failure.step} failed ({failure.cls}): {failure.reason}."
    return f"The plan could not be used ({failure.cls}): {failure.reason}."


class IsrLlm:
    """ISR-LLM: problem translation, LLM planning, validator feedback, bounded revisions."""

    name = "isr-llm"
    uses_llm = True
    max_iterations = 3  # plan revisions after validator feedback
    problem_fixes = 1  # calls that quote the checker's errors in the written problem

    def __init__(self, settings: MethodSettings) -> None:
        if settings.client is None:
            raise InputError(f"the {self.name} baseline needs a configured model")
        self.client: Any = settings.client
        self.domain = read_domain_folder(settings.meta_dir).domain
        self.latency = 0.0
        self.calls = 0

    def _ask(self, messages: list[Message], task: Task, what: str) -> str:
        resp = self.client.complete(
            messages, stage=f"{STAGE_PREFIX}.isr_llm", prompt_id=f"{task.id}/{self.name}/{what}"
        )
        self.calls += 1
        self.latency += float(resp.latency_s)
        return str(resp.text)

    def _problem(self, task: Task) -> tuple[Problem | None, list[str]]:
        text = load_prompt("bench_isr_problem").format(
            instruction=task.instruction.strip(),
            scene=task.scene_text.strip() or "(no description)",
            domain=write_domain(self.domain).strip(),
        )
        ask = user(text) if task.image is None else user(text, image_from_file(task.image))
        messages = [system(load_prompt("bench_system").strip()), ask]
        errors: list[str] = []
        for attempt in range(self.problem_fixes + 1):
            answer = self._ask(messages, task, "problem" if attempt == 0 else f"problem-{attempt}")
            problem, errors = read_problem_answer(answer, self.domain)
            if problem is not None:
                return problem, []
            fix = load_prompt("bench_isr_problem_fix").format(errors="\n".join(errors))
            messages = [*messages, assistant(answer), user(fix)]
        return None, errors

    def plan(self, task: Task) -> MethodPlan:
        """The last plan the model wrote: validated, or the one left when the budget ends."""
        self.latency, self.calls = 0.0, 0
        problem, errors = self._problem(task)
        if problem is None:
            why = f"unusable PDDL problem: {errors[0]}"
            return MethodPlan(None, None, why, self.latency, self.calls, "parse_error")
        ask = load_prompt("bench_isr_plan").format(
            instruction=task.instruction.strip(),
            domain=write_domain(self.domain).strip(),
            problem=write_problem(problem).strip(),
        )
        messages = [system(load_prompt("bench_system").strip()), user(ask)]
        plan = ""
        for turn in range(self.max_iterations + 1):
            answer = self._ask(messages, task, f"plan/{turn:02d}")
            plan = plan_section(answer)
            evaluation = self._validate(task, plan)
            if evaluation.success or turn == self.max_iterations:
                break
            feedback = load_prompt("bench_isr_feedback").format(feedback=verbalise(evaluation))
            messages = [*messages, assistant(answer), user(feedback)]
        return MethodPlan(plan, None, "", self.latency, self.calls, problem=problem)

    @staticmethod
    def _validate(task: Task, plan: str) -> Evaluation:
        try:
            calls = read_calls(plan, dict(task.problem.objects))
        except PlanReadError as exc:
            return Evaluation(
                task.id, task.cls, False, None, task.optimal_cost, failure=exc.failure
            )
        return evaluate_calls(task, calls)
