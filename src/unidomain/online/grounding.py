"""Grounding calls: the prompts of pass 1, pass 2 and the repair, and reading their answers."""

from __future__ import annotations

import dataclasses
import json
import re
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
from unidomain.llm.structured import extract_json, extract_pddl, extract_pddl_blocks
from unidomain.pddl.diagnostics import Diagnostic, Severity
from unidomain.pddl.jsonforms import (
    problem_from_json,
    problem_schema,
    problem_to_json,
    statement_keys,
    statement_schema,
)
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.problem_repair import repair_problem
from unidomain.pddl.reader import parse_problem
from unidomain.pddl.writer import operator_text, predicate_text, typed_names, write_problem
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
    recorded_latency_s: float = 0.0  # the model's time when the answer was first recorded
    form: str = "pddl"  # pddl (free text) or json (the structured form)
    finish_reason: str = "stop"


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


def operators_text(domain: Domain, compact: bool = False) -> str:
    """Every action of the domain as canonical PDDL (`compact`: one line each, no bodies)."""
    if compact:
        return "\n".join(
            f"{n}({typed_names(domain.operators[n].parameters, domain.typed)})"
            for n in sorted(domain.operators)
        )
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


_SENTENCE_END = re.compile(r"(?<=[.!?])\s+|\s*\n\s*")


def split_statements(*texts: str | None) -> list[str]:
    """The sentences of the instruction and the scene text, in order (a line break or a
    sentence's final punctuation ends one)."""
    out: list[str] = []
    for text in texts:
        if text:
            out += [p.strip() for p in _SENTENCE_END.split(text.strip()) if p.strip()]
    return out


@dataclass(frozen=True)
class Form:
    """How a grounding request asks for its answer, and how much of the domain it shows."""

    json: bool = False  # the JSON object of the schema (else a (define (problem ...)) form)
    compact_listing: bool = False  # actions as one-line signatures (a small context window)
    # The statement form (JSON only): the facts keyed by these numbered statements.
    statements: tuple[str, ...] = ()

    def prompt(self, name: str) -> str:
        """The prompt file of this form."""
        if self.json and self.statements:
            return load_prompt(f"{name}_stated")
        return load_prompt(f"{name}_json" if self.json else name)

    def schema(self, domain: Domain) -> dict[str, object]:
        """The JSON schema an answer of this form follows."""
        if self.statements:
            return statement_schema(domain, list(self.statements))
        return problem_schema(domain)

    def statements_text(self) -> str:
        """The numbered statements, one a line (the keys of the answer)."""
        return "\n".join(self.statements)


def statement_form(form: Form, instruction: str, scene_text: str | None) -> Form:
    """`form` answering by statement: keyed by the scene text's and the instruction's
    sentences."""
    keys = statement_keys(split_statements(scene_text, instruction))
    return dataclasses.replace(form, json=True, statements=tuple(keys))


def _fill(
    name: str, domain: Domain, meta: DomainMeta | None, grouping: bool, form: Form, **extra: str
) -> str:
    return form.prompt(name).format(
        domain=domain.name,
        types=_types_text(domain),
        predicates=predicates_text(domain, meta, grouping),
        grouping_note=" (grouped)" if grouping and meta is not None else "",
        operators=operators_text(domain, form.compact_listing),
        statements=form.statements_text(),
        **extra,
    )


def pass1_messages(
    instruction: str,
    scene: Scene,
    domain: Domain,
    meta: DomainMeta | None,
    grouping: bool,
    form: Form | None = None,
) -> list[Message]:
    """The pass-1 request: instruction, scene, (grouped) predicates and every operator."""
    form = form or Form()
    text = _fill(
        "grounding_pass1",
        domain,
        meta,
        grouping,
        form,
        instruction=instruction.strip(),
        scene=scene.prompt_text(),
    )
    return [system(form.prompt("grounding_system").strip()), scene.user_message(text)]


def pass2_messages(
    instruction: str,
    scene: Scene,
    compact: Domain,
    meta: DomainMeta | None,
    grouping: bool,
    draft: Problem | None,
    draft_text: str,
    form: Form | None = None,
) -> list[Message]:
    """The pass-2 request: the compact domain and the pass-1 draft."""
    form = form or Form()
    if draft is None:
        shown = draft_text.strip()
    elif form.json:
        shown = json.dumps(problem_to_json(draft), sort_keys=False)
    else:
        shown = write_problem(draft, compact.typed)
    text = _fill(
        "grounding_pass2",
        compact,
        meta,
        grouping,
        form,
        instruction=instruction.strip(),
        scene=scene.prompt_text(),
        draft=shown,
    )
    return [system(form.prompt("grounding_system").strip()), scene.user_message(text)]


def repair_messages(
    previous: list[Message],
    answer: str,
    domain: Domain,
    what: str,
    details: list[str],
    form: Form | None = None,
) -> list[Message]:
    """The conversation so far plus one turn quoting exactly what was wrong."""
    form = form or Form()
    text = form.prompt("grounding_repair").format(
        what=what, details="\n".join(f"- {d}" for d in details), domain=domain.name
    )
    return [*previous, assistant(answer), user(text)]


def _json_value(text: str, finish_reason: str | None) -> object | None:
    """The JSON object an answer holds (fences and chatter skipped), or None."""
    if "{" not in text:
        return None
    try:
        value = extract_json(text, finish_reason)
    except (ExtractionError, ValueError):
        return None
    keys = ("init", "goal", "facts")
    return value if isinstance(value, dict) and any(k in value for k in keys) else None


def read_answer(
    text: str,
    label: str,
    finish_reason: str | None = "stop",
    domain: Domain | None = None,
) -> tuple[Problem | None, list[Diagnostic]]:
    """The problem in an answer, JSON form or PDDL text (lenient), with repairs and errors.

    With `domain`, the deterministic repairs (`repair_problem`) run on the problem read, each a
    warning; a JSON answer needs the domain to be read at all.
    """
    file = f"{label} answer"
    if finish_reason == "length":
        return None, [
            Diagnostic(
                Severity.ERROR,
                "cut-off",
                "the answer was cut off at the output token limit and is incomplete; "
                "write a shorter answer (only the objects and facts the task needs)",
                file,
            )
        ]
    value = _json_value(text, finish_reason) if domain is not None else None
    if value is not None and domain is not None:
        return problem_from_json(value, domain, label, file=file, check=False)
    problem, diags = _read_pddl(text, file, finish_reason)
    if problem is not None and domain is not None:
        problem = dataclasses.replace(problem, domain_name=problem.domain_name or domain.name)
        problem, repairs = repair_problem(domain, problem)
        diags += repairs
    return problem, diags


def _read_pddl(
    text: str, file: str, finish_reason: str | None
) -> tuple[Problem | None, list[Diagnostic]]:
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


def ask(
    client: LLMClient,
    messages: list[Message],
    label: str,
    prompt_id: str,
    domain: Domain | None = None,
    form: Form | None = None,
) -> Answer:
    """One grounding call (a JSON form under the domain's schema if asked) and its answer read."""
    form = form or Form()
    fmt = None
    if form.json and domain is not None:
        fmt = client.response_format(STAGE, form.schema(domain), "problem")
    resp = client.complete_whole(messages, stage=STAGE, prompt_id=prompt_id, response_format=fmt)
    problem, diags = read_answer(resp.text, label, resp.finish_reason, domain)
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
        resp.recorded_latency_s,
        "json" if _json_value(resp.text, resp.finish_reason) is not None else "pddl",
        resp.finish_reason,
    )
