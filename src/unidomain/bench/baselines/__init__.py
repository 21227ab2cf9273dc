"""LLM-only baselines with our own prompts: VLM-CoT, Code-as-Policies and ReAct.

Each reads the same instruction, scene image and words, and skill list (prompt
`bench_system`). VLM-CoT reasons step by step and writes skill calls after `PLAN:`;
Code-as-Policies writes a Python program that the sandboxed `ast` interpreter runs (never
exec or eval) to collect its skill calls; ReAct alternates thought and action, each action
tried in the reference world and its outcome sent back as the observation, for at most twice
the optimal number of turns. Every call is cached like any other.
"""

from __future__ import annotations

import re
from typing import Any

from unidomain.bench.baselines.interpreter import SandboxError, run_policy
from unidomain.bench.evaluate import PlanReadError, WorldSession, read_calls
from unidomain.bench.protocol import MethodPlan, MethodSettings
from unidomain.bench.suite import Task
from unidomain.errors import InputError
from unidomain.llm.messages import Message, assistant, image_from_file, system, user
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


__all__ = [
    "CodeAsPolicies",
    "ReAct",
    "SandboxError",
    "VlmCot",
    "plan_section",
    "python_code",
    "run_policy",
]
