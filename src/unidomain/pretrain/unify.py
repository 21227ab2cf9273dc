"""The unified domain: the union of atomic domains with identical nodes merged, and its graph."""

from __future__ import annotations

from typing import Any

import networkx as nx

from unidomain.fusion.atomic import AtomicDomain
from unidomain.fusion.embeddings import HashEmbedder
from unidomain.fusion.judges import Decision, OperatorQuestion, PredicateQuestion, Verdict
from unidomain.fusion.merge import FusedDomain, FusionConfig, fuse_pair
from unidomain.fusion.tree import leaf_of
from unidomain.pddl.graph import build_graph, graph_stats


class IdentityJudge:
    """Merges only exact equals: same predicate name and types, identical operators."""

    name = "identity"

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        """Merge two predicates only when name and argument types are the same."""
        if q.left.name == q.right.name and q.left.types == q.right.types:
            return Decision(
                Verdict.MERGE, True, self.name, "identical", q.left.name, tuple(range(q.left.arity))
            )
        return Decision(Verdict.SEPARATE, True, self.name, "not identical")

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        """Merge two operators only when they are the same action schema."""
        same = (
            q.left.name == q.right.name
            and q.left.parameters == q.right.parameters
            and q.left.precondition == q.right.precondition
            and q.left.effect == q.right.effect
        )
        if same:
            return Decision(Verdict.MERGE, True, self.name, "identical", q.left.name)
        return Decision(Verdict.SEPARATE, True, self.name, "not identical")


def unify(atomics: list[AtomicDomain], name: str = "unified") -> FusedDomain:
    """The union of all atomic domains (sorted by id); only identical nodes are merged."""
    ordered = sorted(atomics, key=lambda a: a.id)
    if not ordered:
        raise ValueError("no atomic domain to unify")
    judge = IdentityJudge()
    embedder = HashEmbedder()
    # Candidates come from equal names alone: a threshold above 1 disables similarity.
    config = FusionConfig(tau_predicates=2.0, tau_operators=2.0)
    acc = leaf_of(ordered[0])
    for atomic in ordered[1:]:
        acc, _ = fuse_pair(acc, leaf_of(atomic), judge, embedder, config, name)
    acc.domain.name = name
    return acc


def knowledge_graph(unified: FusedDomain) -> tuple[nx.DiGraph, dict[str, Any]]:
    """The knowledge graph of a unified domain and its counts."""
    g = build_graph(unified.domain)
    return g, graph_stats(g)
