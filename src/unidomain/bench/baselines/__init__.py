"""LLM-only baselines with our own prompts: VLM-CoT, Code-as-Policies and ReAct.

Each reads the same instruction, scene image and words, and skill list (prompt
`bench_system`). VLM-CoT reasons step by step and writes skill calls after `PLAN:`;
Code-as-Policies writes a Python program that the sandboxed `ast` interpreter runs (never
exec or eval) to collect its skill calls; ReAct alternates thought and action, each action
tried in the reference world and its outcome sent back as the observation, for at most twice
the optimal number of turns; VLM-PDDL writes a domain (actions named after the skills) and a
problem, and Fast Downward plans. Every call is cached like any other.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from unidomain.bench.baselines.interpreter import SandboxError, run_policy
from unidomain.bench.evaluate import PlanReadError, WorldSession, read_calls
from unidomain.bench.protocol import MethodPlan, MethodSettings
from unidomain.bench.suite import Task
from unidomain.domains import SKILLS, DomainFolder, DomainMeta, OperatorInfo, Skill
from unidomain.errors import InputError
from unidomain.llm.errors import ExtractionError
from unidomain.llm.messages import Message, assistant, image_from_file, system, user
from unidomain.llm.structured import extract_pddl
from unidomain.pddl.diagnostics import has_errors
from unidomain.pddl.reader import parse_domain, parse_problem
from unidomain.planner import DEFAULT_OPTIMAL, Limits, solve
from unidomain.prompts import load_prompt

STAGE_PREFIX = "baselines"
_PLAN_MARK = re.compile(r"^\s*[#*]*\s*plan\s*[:：]\s*[*]*\s*(.*)$", re.IGNORECASE | re.MULTILINE)
_ACTION = re.compile(r"^\s*[*]*action[*]*\s*[:：]\s*(.+?)\s*$", re.IGNORECASE | re.MULTILINE)
_DONE = re.compile(r"^(?:done|finish(?:ed)?|stop|complete)\W*$", re.IGNORECASE)
REACT_BUDGET_FACTOR = 2  # turns allowed: this many times the task's optimal plan length
_FENCE = re.compile(r"```[a-zA-Z0-9_-]*\s*\n(.*?)```", re.DOTALL)


def task_messages(task: Task, prompt: str) -> list[Message]:
    """The system prompt with the skills, and the task prompt with the scene image if any."""
    text = load_prompt(prompt).format(
        instruction=task.instruction.strip(),
        scene=task.scene_text.strip() or "(no description)",
    )
    head = system(load_prompt("bench_system").strip())
    if task.image is None:
        return [head, user(text)]
    return [head, user(text, image_from_file(task.image))]


def plan_section(answer: str) -> str:
    """The lines after the last `PLAN:` line (fences dropped), or the whole answer."""
    marks = list(_PLAN_MARK.finditer(answer))
    body = answer
    if marks:
        last = marks[-1]
        body = (last.group(1) + "\n" + answer[last.end() :]).strip()
    lines = [ln for ln in body.splitlines() if not ln.strip().startswith("```")]
    return "\n".join(ln for ln in lines if ln.strip()) + "\n"


def python_code(answer: str) -> str:
    """The first fenced code block of an answer, or the whole answer."""
    m = _FENCE.search(answer)
    return m.group(1) if m else answer


class _LLMBaseline:
    name = "baseline"
    uses_llm = True
    prompt = ""

    def __init__(self, settings: MethodSettings) -> None:
        if settings.client is None:
            raise InputError(f"the {self.name} baseline needs a configured model")
        self.client: Any = settings.client

    def ask(self, task: Task) -> tuple[str, float]:
        stage = f"{STAGE_PREFIX}.{self.name.replace('-', '_')}"
        resp = self.client.complete(
            task_messages(task, self.prompt), stage=stage, prompt_id=f"{task.id}/{self.name}"
        )
        return resp.text, float(resp.latency_s)


class VlmCot(_LLMBaseline):
    """VLM-CoT: step-by-step reasoning, then a list of skill calls."""

    name = "vlm-cot"
    prompt = "bench_vlm_cot"

    def plan(self, task: Task) -> MethodPlan:
        """One call; the skill calls after `PLAN:` are the plan."""
        text, latency = self.ask(task)
        return MethodPlan(plan_section(text), None, "", latency, 1)


class CodeAsPolicies(_LLMBaseline):
    """Code-as-Policies: a Python program of skill calls, run by the sandboxed interpreter."""

    name = "code-as-policies"
    prompt = "bench_cap"

    def plan(self, task: Task) -> MethodPlan:
        """One call; the skill calls the program makes are the plan."""
        text, latency = self.ask(task)
        try:
            calls = run_policy(python_code(text), set(task.problem.objects))
        except SandboxError as exc:
            return MethodPlan(None, None, f"program refused: {exc}", latency, 1, "parse_error")
        lines = [f"{v}({', '.join(a for a in (o, t) if a)})" for v, o, t in calls]
        return MethodPlan("\n".join(lines) + "\n", None, "", latency, 1)


class ReAct(_LLMBaseline):
    """ReAct: thought, action, observation from the reference world; budget 2x the optimum."""

    name = "react"
    prompt = "bench_react"

    def plan(self, task: Task) -> MethodPlan:
        """Turns until the model says done or the budget ends; the executed calls are the plan."""
        session = WorldSession(task)
        messages = task_messages(task, self.prompt)
        executed: list[str] = []
        latency, calls = 0.0, 0
        for turn in range(max(1, REACT_BUDGET_FACTOR * task.optimal_cost)):
            resp = self.client.complete(
                messages, stage=f"{STAGE_PREFIX}.react", prompt_id=f"{task.id}/react/{turn:02d}"
            )
            calls += 1
            latency += float(resp.latency_s)
            actions = _ACTION.findall(resp.text)
            if actions and _DONE.match(actions[-1].strip("` ")):
                break
            observation = self._act(session, task, actions[-1] if actions else None, executed)
            messages = [*messages, assistant(resp.text), user(observation)]
        if not executed:
            return MethodPlan(None, None, "no action was executed", latency, calls)
        return MethodPlan("\n".join(executed) + "\n", None, "", latency, calls)

    @staticmethod
    def _act(session: WorldSession, task: Task, action: str | None, executed: list[str]) -> str:
        if action is None:
            return 'Observation: no "Action:" line found; write one skill call after "Action:".'
        try:
            found = read_calls(action.strip("` "), dict(task.problem.objects))
        except PlanReadError as exc:
            return f"Observation: could not read the action ({exc.failure.reason})."
        if not found:
            return "Observation: the action is empty."
        call = found[0]
        step, why = session.try_call(call)
        if step is None:
            return f"Observation: {call} failed: {why}."
        executed.append(str(call))
        return f"Observation: {call} done."


def skill_of_action(name: str, params: tuple[str, ...]) -> Skill | None:
    """The skill an action named after it means: the longest skill name the name starts with."""
    words = name.lower().replace("-", "_")
    for verb in sorted(SKILLS, key=len, reverse=True):
        if words == verb or words.startswith(verb + "_"):
            return Skill(
                verb, params[0] if params else None, params[1] if len(params) > 1 else None
            )
    return None


def _read(text: str, kind: str) -> tuple[Any, str]:
    try:
        block = extract_pddl(text, kind)  # type: ignore[arg-type]
    except ExtractionError as exc:
        return None, str(exc)
    reader = parse_domain if kind == "domain" else parse_problem
    res = reader(block, f"<vlm-pddl {kind}>", lenient=True)
    if res.model is None or has_errors(res.diagnostics):
        first = next((d for d in res.diagnostics if d.is_error), None)
        return None, str(first) if first else f"no {kind}"
    return res.model, ""


class VlmPddl(_LLMBaseline):
    """VLM-PDDL: the model writes a domain and a problem; Fast Downward plans."""

    name = "vlm-pddl"
    prompt = "bench_vlm_pddl"
    search = DEFAULT_OPTIMAL
    time_limit_s = 60.0

    def plan(self, task: Task) -> MethodPlan:
        """One call; the planner's plan, read through the skills the action names say."""
        text, latency = self.ask(task)
        domain, why = _read(text, "domain")
        problem, why_p = _read(text, "problem") if domain is not None else (None, "")
        if domain is None or problem is None:
            return MethodPlan(
                None, None, f"unreadable PDDL: {why or why_p}", latency, 1, "parse_error"
            )
        meta = DomainMeta()
        for name, op in domain.operators.items():
            meta.operators[name] = OperatorInfo(skill_of_action(name, op.parameter_names))
        result = solve(domain, problem, self.search, Limits(time_s=self.time_limit_s))
        if not result.status.solved or result.plan is None:
            return MethodPlan(None, None, f"planner: {result.status.value}", latency, 1)
        folder = DomainFolder(Path("<vlm-pddl>"), domain, meta)
        return MethodPlan("\n".join(result.plan.lines()) + "\n", folder, "", latency, 1)


__all__ = [
    "CodeAsPolicies",
    "ReAct",
    "SandboxError",
    "VlmCot",
    "VlmPddl",
    "plan_section",
    "python_code",
    "run_policy",
]
