"""Grounding calls: the prompts of pass 1, pass 2 and the repair, and reading their answers."""

from __future__ import annotations

import dataclasses
import textwrap
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from unidomain.domains import GROUPS, DomainMeta
from unidomain.llm.errors import ExtractionError
from unidomain.llm.messages import (
    DEFAULT_MAX_SIDE,
    Message,
    assistant,
    image_from_file,
    system,
    user,
)
from unidomain.llm.structured import extract_pddl, extract_pddl_blocks
from unidomain.pddl.diagnostics import Diagnostic, Severity
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.reader import parse_problem
from unidomain.pddl.writer import operator_text, predicate_text, write_problem
from unidomain.prompts import load_prompt

STAGE = "grounding"

if TYPE_CHECKING:
    from unidomain.llm.client import LLMClient


@dataclass
class Answer:
    """One grounding answer: its text, the problem read from it and what reading it found."""

    label: str  # pass1, pass2, repair
    prompt_id: str
    text: str
    problem: Problem | None
    read_diagnostics: list[Diagnostic] = field(default_factory=list)
    latency_s: float = 0.0
    cached: bool = False
    model: str = ""
    requests: int = 0  # HTTP requests made (0 when answered from the cache or a replay)


def _types_text(domain: Domain) -> str:
    if not domain.types:
        return "(untyped domain: objects have no types)"
    by_parent: dict[str, list[str]] = {}
    for name, parent in sorted(domain.types.items()):
        by_parent.setdefault(parent, []).append(name)
    return "\n".join(f"{' '.join(kids)} - {parent}" for parent, kids in sorted(by_parent.items()))


def predicates_text(domain: Domain, meta: DomainMeta | None, grouping: bool) -> str:
    """The predicates, one a line; grouped by category / state / spatial / affordance if asked."""
    typed = domain.typed
    names = sorted(domain.predicates)
    if not grouping or meta is None:
        return "\n".join(predicate_text(domain.predicates[n], typed) for n in names)
    groups: dict[str, list[str]] = {}
    for name in names:
        info = meta.predicates.get(name)
        group = info.group if info and info.group else "other"
        groups.setdefault(group, []).append(predicate_text(domain.predicates[name], typed))
    out = []
    for group in [*GROUPS, "other"]:
        if group in groups:
            out.append(f"{group}:")
            out += [f"  {line}" for line in groups[group]]
    return "\n".join(out)


def operators_text(domain: Domain) -> str:
    """Every action of the domain as canonical PDDL."""
    return "\n".join(
        textwrap.dedent(operator_text(domain.operators[n], domain.typed))
        for n in sorted(domain.operators)
    )


@dataclass(frozen=True)
class Scene:
    """What the model is shown of the scene: an image, a description in words, or both."""

    image: Path | None = None
    text: str | None = None
    image_max_side: int = DEFAULT_MAX_SIDE

    def prompt_text(self) -> str:
        """The scene paragraph of a prompt."""
        parts = []
        if self.image is not None:
            parts.append("The attached image shows the scene.")
        if self.text:
            parts.append(f"The scene in words:\n{self.text.strip()}")
        return "\n".join(parts) or "No picture of the scene is available."

    def user_message(self, text: str) -> Message:
        """A user message with the prompt text and the image, if any."""
        if self.image is None:
            return user(text)
        return user(text, image_from_file(self.image, self.image_max_side))


def _fill(name: str, domain: Domain, meta: DomainMeta | None, grouping: bool, **extra: str) -> str:
    return load_prompt(name).format(
        domain=domain.name,
        types=_types_text(domain),
        predicates=predicates_text(domain, meta, grouping),
        grouping_note=" (grouped)" if grouping and meta is not None else "",
        operators=operators_text(domain),
        **extra,
    )


def pass1_messages(
    instruction: str, scene: Scene, domain: Domain, meta: DomainMeta | None, grouping: bool
) -> list[Message]:
    """The pass-1 request: instruction, scene, (grouped) predicates and every operator."""
    text = _fill(
        "grounding_pass1",
        domain,
        meta,
        grouping,
        instruction=instruction.strip(),
        scene=scene.prompt_text(),
    )
    return [system(load_prompt("grounding_system").strip()), scene.user_message(text)]


def pass2_messages(
    instruction: str,
    scene: Scene,
    compact: Domain,
    meta: DomainMeta | None,
    grouping: bool,
    draft: Problem | None,
    draft_text: str,
) -> list[Message]:
    """The pass-2 request: the compact domain and the pass-1 draft."""
    shown = write_problem(draft, compact.typed) if draft is not None else draft_text.strip()
    text = _fill(
        "grounding_pass2",
        compact,
        meta,
        grouping,
        instruction=instruction.strip(),
        scene=scene.prompt_text(),
        draft=shown,
    )
    return [system(load_prompt("grounding_system").strip()), scene.user_message(text)]


def repair_messages(
    previous: list[Message], answer: str, domain: Domain, what: str, details: list[str]
) -> list[Message]:
    """The conversation so far plus one turn quoting exactly what was wrong."""
    text = load_prompt("grounding_repair").format(
        what=what, details="\n".join(f"- {d}" for d in details), domain=domain.name
    )
    return [*previous, assistant(answer), user(text)]


def read_answer(
    text: str, label: str, finish_reason: str | None = "stop"
) -> tuple[Problem | None, list[Diagnostic]]:
    """The problem in an answer (lenient), with the reader's repairs and errors."""
    file = f"{label} answer"
    try:
        block = extract_pddl(text, "problem", finish_reason)
        single = len(extract_pddl_blocks(text, finish_reason)) == 1
    except ExtractionError as exc:
        return None, [Diagnostic(Severity.ERROR, "no-problem", str(exc), file)]
    if single:
        # The whole answer (prose and fences are skipped): lines and columns as the model wrote.
        result = parse_problem(text, file, lenient=True)
        if isinstance(result.model, Problem):
            return result.model, list(result.diagnostics)
    result = parse_problem(block, file, lenient=True)
    problem = result.model if isinstance(result.model, Problem) else None
    offset = text[: max(text.find(block), 0)].count("\n")
    diags = [
        dataclasses.replace(d, line=d.line + offset) if d.line is not None else d
        for d in result.diagnostics
    ]
    return problem, diags


def ask(client: LLMClient, messages: list[Message], label: str, prompt_id: str) -> Answer:
    """One grounding call and its answer read."""
    resp = client.complete(messages, stage=STAGE, prompt_id=prompt_id)
    problem, diags = read_answer(resp.text, label, resp.finish_reason)
    return Answer(
        label,
        resp.prompt_id,
        resp.text,
        problem,
        diags,
        resp.latency_s,
        resp.cached,
        resp.model,
        resp.requests,
    )
