"""What pairwise fusion is told (FusionConfig) and what it reports (NodeReport, decisions)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from unidomain.domains.normalize import relation
from unidomain.fusion.judges import Decision, PredicateQuestion
from unidomain.fusion.predicates import TauRange
from unidomain.fusion.roles import role_agreement


@dataclass(frozen=True)
class FusionConfig:
    """Thresholds and switches of pairwise fusion."""

    tau_predicates: float | None = 0.3  # None: no candidates by similarity, only by name
    tau_operators: float | None = 0.3
    merge_predicates: bool = True
    merge_operators: bool = True

    def to_json(self) -> dict[str, Any]:
        """JSON form (recorded in tree.json; all but the thresholds are part of every node id)."""
        return asdict(self)


@dataclass
class NodeReport:
    """What happened while fusing two domains (written into tree.json)."""

    predicate_decisions: list[dict[str, Any]] = field(default_factory=list)
    operator_decisions: list[dict[str, Any]] = field(default_factory=list)
    rejected_unions: list[dict[str, Any]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    merged_predicates: int = 0
    merged_operators: int = 0
    candidate_pairs: int = 0  # pairs proposed (what a judge asked about every pair would see)
    # The thresholds that propose the same pairs at every step (not in to_json: tree.py keeps
    # them, met over a node's attempts, to reuse the node under another threshold).
    tau_predicates: TauRange = field(default_factory=TauRange)
    tau_operators: TauRange = field(default_factory=TauRange)

    def reject_union(self, left: str, right: str, contradictions: list[str], d: Decision) -> None:
        """Record a merge the judge made that the union refuses (it contradicts itself)."""
        self.rejected_unions.append(
            {
                "left": left,
                "right": right,
                "contradictions": contradictions,
                "judge": d.judge,
                "judge_reason": d.reason,
            }
        )

    def to_json(self) -> dict[str, Any]:
        """JSON form."""
        return {
            "predicate_decisions": self.predicate_decisions,
            "operator_decisions": self.operator_decisions,
            "rejected_unions": self.rejected_unions,
            "notes": self.notes,
            "merged_predicates": self.merged_predicates,
            "merged_operators": self.merged_operators,
            "candidate_pairs": self.candidate_pairs,
        }


def decision_json(left: str, right: str, sim: float, d: Decision) -> dict[str, Any]:
    """One decision as tree.json records it."""
    return {"left": left, "right": right, "similarity": round(sim, 4), **d.to_json()}


def predicate_evidence(q: PredicateQuestion) -> dict[str, Any]:
    """What a predicate decision could see: arity, types, names, roles (for tree.json)."""
    agree, conflicts = role_agreement(q.left_roles, q.right_roles)
    return {
        "arity": [q.left.arity, q.right.arity],
        "type_orders": len(q.orders),
        "names": [str(q.left_key), str(q.right_key), relation(q.left_key, q.right_key).value],
        "roles_agree": agree,
        "roles_conflict": conflicts,
        "opposites": q.right_key in q.left_opposites or q.left_key in q.right_opposites,
    }
