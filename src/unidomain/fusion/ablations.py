"""Fusion ablations (the paper's): no fusion, naive union, one-shot LLM merge."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol

from unidomain.domains.atomic import AtomicDomain, default_meta
from unidomain.domains.fused import FusedDomain
from unidomain.domains.meta import DomainMeta
from unidomain.embeddings import Embedder
from unidomain.errors import InputError
from unidomain.fusion.retrieval import manual
from unidomain.fusion.unify import unify
from unidomain.pddl.checks import check_domain
from unidomain.pddl.diagnostics import has_errors
from unidomain.pddl.model import Domain
from unidomain.pddl.reader import parse_domain
from unidomain.pddl.writer import write_domain
from unidomain.prompts import load_prompt


class TextLLM(Protocol):
    """What the one-shot merge needs from a client: one text completion."""

    def complete(self, prompt: Any, *, stage: str = ..., prompt_id: str | None = ...) -> Any:
        """An object whose `.text` is the answer."""
        ...


def no_fusion(atomics: Sequence[AtomicDomain], task_class: str, embedder: Embedder) -> AtomicDomain:
    """The single atomic domain whose instruction is closest to the task class (the first of
    manual retrieval's ranking, whatever its score)."""
    best = manual(atomics, task_class, embedder, threshold=-math.inf, k=1).domains[0]
    return next(a for a in atomics if a.id == best)


def naive_union(atomics: Sequence[AtomicDomain], name: str = "union") -> FusedDomain:
    """All atomic domains side by side; only identical nodes merged, clashing names suffixed."""
    return unify(list(atomics), name)


def one_shot(
    atomics: Sequence[AtomicDomain], client: TextLLM, name: str = "oneshot"
) -> tuple[Domain, DomainMeta]:
    """Ask the LLM to merge every atomic domain in one answer (the baseline the tree beats)."""
    from unidomain.llm.errors import ExtractionError
    from unidomain.llm.structured import extract_pddl

    ordered = sorted(atomics, key=lambda a: a.id)
    body = "\n\n".join(f"; {a.id}\n{write_domain(a.domain)}" for a in ordered)
    prompt = load_prompt("fusion_oneshot.txt").format(count=len(ordered), domains=body)
    answer = client.complete(prompt, stage="fusion_judge", prompt_id="fusion_oneshot")
    try:
        text = extract_pddl(answer.text, "domain")
    except ExtractionError as exc:
        raise InputError(f"the one-shot merge answer holds no usable domain: {exc}") from None
    res = parse_domain(text, "<one-shot answer>", lenient=True)
    diags = list(res.diagnostics)
    if isinstance(res.model, Domain) and not has_errors(diags):
        diags += check_domain(res.model)
    if not isinstance(res.model, Domain) or has_errors(diags):
        first = next((d for d in diags if d.is_error), None)
        raise InputError(f"the one-shot merge answer is not a usable domain: {first}")
    domain = res.model
    domain.name = name
    return domain, default_meta(name, domain)
