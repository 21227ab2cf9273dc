"""Retrieval of the atomic domains a task class needs: manual (instructions) and automatic
(an LLM lists the needed actions -> exact top-K operators by embedding -> their domains)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel

from unidomain.console import ProgressCallback
from unidomain.domains.atomic import AtomicDomain
from unidomain.domains.normalize import humanize
from unidomain.embeddings import Embedder, operator_text, similarity
from unidomain.errors import InputError
from unidomain.llm.structured import StructuredLLM
from unidomain.prompts import load_prompt
from unidomain.registry import Registry


def top_k(scores: np.ndarray, k: int) -> np.ndarray:
    """Indices of the k largest scores per row, best first (exact; ties by index)."""
    n = scores.shape[1]
    k = max(0, min(k, n))
    if k == 0:
        return np.zeros((scores.shape[0], 0), dtype=np.int64)
    if k < n:
        part = np.argpartition(-scores, k - 1, axis=1)[:, :k]
    else:
        part = np.tile(np.arange(n), (scores.shape[0], 1))
    rows = np.arange(scores.shape[0])[:, None]
    # Sort the chosen k by (-score, index) for a deterministic order.
    order = np.lexsort((part, -scores[rows, part]), axis=1)
    return np.asarray(part[rows, order])


@dataclass
class OperatorIndex:
    """Every operator of the unified domain (atomic id, name) with its embedding."""

    rows: list[tuple[str, str]]
    texts: list[str]
    matrix: np.ndarray

    @classmethod
    def build(cls, atomics: Sequence[AtomicDomain], embedder: Embedder) -> OperatorIndex:
        """Embed every operator once (humanized name and parameter types)."""
        rows: list[tuple[str, str]] = []
        texts: list[str] = []
        for a in sorted(atomics, key=lambda x: x.id):
            for name in sorted(a.domain.operators):
                rows.append((a.id, name))
                texts.append(operator_text(a.domain.operators[name]))
        return cls(rows, texts, embedder.embed(texts))

    def search(
        self, queries: Sequence[str], embedder: Embedder, k: int
    ) -> list[list[tuple[str, str, float]]]:
        """For each query, the k most similar operators as (atomic id, operator, score)."""
        if not queries:
            return []
        scores = similarity(embedder.embed(list(queries)), self.matrix)
        best = top_k(scores, k)
        out: list[list[tuple[str, str, float]]] = []
        for i in range(len(queries)):
            hits = []
            for j in best[i]:
                aid, name = self.rows[j]
                hits.append((aid, name, round(float(scores[i, j]), 4)))
            out.append(hits)
        return out


@dataclass
class Retrieval:
    """The atomic domains chosen for a task class and why."""

    task_class: str
    method: str
    domains: list[str]
    evidence: list[dict[str, Any]] = field(default_factory=list)
    actions: list[str] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        """JSON form."""
        return {
            "task_class": self.task_class,
            "method": self.method,
            "domains": self.domains,
            "actions": self.actions,
            "evidence": self.evidence,
        }


AUTO_TOP_K = 3  # operators per action in automatic retrieval
MANUAL_THRESHOLD = 0.5  # instruction similarity in manual retrieval


def manual(
    atomics: Sequence[AtomicDomain],
    task_class: str,
    embedder: Embedder,
    threshold: float = MANUAL_THRESHOLD,
    k: int | None = None,
) -> Retrieval:
    """Atomic domains whose instructions match the task-class description."""
    ordered = sorted(atomics, key=lambda x: x.id)
    texts = [a.instruction or humanize(a.id) for a in ordered]
    scores = similarity(embedder.embed([task_class]), embedder.embed(texts))[0]
    ranked = sorted(range(len(ordered)), key=lambda i: (-round(float(scores[i]), 6), ordered[i].id))
    chosen = [i for i in ranked if scores[i] >= threshold]
    if k is not None:
        chosen = ranked[:k] if not chosen else chosen[:k]
    evidence = [
        {"domain": ordered[i].id, "instruction": texts[i], "score": round(float(scores[i]), 4)}
        for i in chosen
    ]
    return Retrieval(task_class, "manual", sorted(ordered[i].id for i in chosen), evidence)


class ActionList(BaseModel):
    """The LLM's list of actions a task class needs."""

    actions: list[str]


def llm_actions(client: StructuredLLM, task_class: str) -> list[str]:
    """Ask the LLM which actions a task class needs."""
    prompt = load_prompt("fusion_retrieve.txt").format(task_class=task_class)
    result = client.complete_json(
        prompt, ActionList, stage="fusion_judge", prompt_id="fusion_retrieve"
    )
    return [a.strip() for a in result.value.actions if a.strip()]


def automatic(
    atomics: Sequence[AtomicDomain],
    task_class: str,
    embedder: Embedder,
    actions: Sequence[str] | None = None,
    client: StructuredLLM | None = None,
    k: int = AUTO_TOP_K,
    index: OperatorIndex | None = None,
) -> Retrieval:
    """Actions (given, or listed by the LLM) -> top-K operators -> the domains holding them."""
    if actions is None:
        if client is None:
            raise ValueError("automatic retrieval needs actions or an LLM client")
        actions = llm_actions(client, task_class)
    index = index or OperatorIndex.build(atomics, embedder)
    hits = index.search(list(actions), embedder, k)
    chosen: set[str] = set()
    evidence = []
    for action, found in zip(actions, hits):
        chosen.update(dom for dom, _, _ in found)
        evidence.append(
            {
                "action": action,
                "operators": [{"domain": d, "operator": o, "score": s} for d, o, s in found],
            }
        )
    return Retrieval(task_class, "automatic", sorted(chosen), evidence, list(actions))


RETRIEVERS: Registry[str] = Registry(
    "retrieval method",
    {
        "manual": "match the task class against the atomic domains' instructions",
        "auto": "actions (given or listed by the LLM) -> top-K operators -> their domains",
    },
)
"""Retrieval methods by name (the values are their one-line descriptions)."""


def run_retrieval(
    inputs: Sequence[str | Path],
    task_class: str,
    method: str = "manual",
    *,
    actions: Sequence[str] = (),
    k: int | None = None,
    threshold: float = MANUAL_THRESHOLD,
    embedder: str = "auto",
    llm: str | None = None,
    llm_config_file: Path | None = None,
    progress: ProgressCallback | None = None,
) -> tuple[Retrieval, list[Path]]:
    """Retrieve the atomic domains among `inputs` that `task_class` needs, and their folders.

    `k` None means no limit (manual) or `AUTO_TOP_K` operators per action (auto). A needed
    LLM client is built, and its configuration checked, before any domain is read.
    """
    from unidomain.domains.atomic import discover, load_atomic
    from unidomain.embeddings import make_embedder

    RETRIEVERS.lookup(method, "--method")
    if llm_config_file is not None and not Path(llm_config_file).is_file():
        raise InputError(f"--config {llm_config_file}: no such file")
    if k is not None and k < 1:
        raise InputError("-k must be at least 1")
    client = None
    if method == "auto" and not actions:
        from unidomain.llm.client import LLMClient

        client = LLMClient.from_config(llm_config_file, spec=llm, run_dir=None)
        client.check_ready("fusion_judge")
    emb = make_embedder(embedder)
    warm = getattr(emb, "warm_up", None)
    if callable(warm):
        warm()
    folders = discover(list(inputs))
    atomics = []
    for i, folder in enumerate(folders):
        if progress is not None:
            progress("reading atomic domains", i, len(folders))
        atomics.append(load_atomic(folder))
    if progress is not None:
        progress("embedding", len(folders), len(folders))
    try:
        if method == "manual":
            res = manual(atomics, task_class, emb, threshold, k)
        else:
            res = automatic(
                atomics,
                task_class,
                emb,
                list(actions) or None,
                client,
                k if k is not None else AUTO_TOP_K,
            )
    finally:
        if client is not None:
            client.close()
    by_id = {p.name: p for p in folders}
    return res, [by_id[d] for d in res.domains]
