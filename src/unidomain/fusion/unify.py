"""The unified domain: the union of passing atomic domains, identical nodes merged; its stats."""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path
from typing import TYPE_CHECKING, Any

from unidomain.domains import write_domain_folder
from unidomain.domains.atomic import AtomicDomain, discover, load_atomic
from unidomain.domains.fused import FusedDomain
from unidomain.embeddings import HashEmbedder
from unidomain.errors import InputError
from unidomain.files import atomic_folder, atomic_write_json, read_json
from unidomain.fusion.judges import Decision, OperatorQuestion, PredicateQuestion, Verdict
from unidomain.fusion.pair import fuse_pair
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import leaf_of
from unidomain.pddl.model import Atom, Literal, Operator

if TYPE_CHECKING:
    import networkx as nx

STATS_FILE = "stats.json"
RESULT_FILE = "result.json"  # written by pretraining next to each atomic domain
PASSED = "passed"


def _canonical(op: Operator) -> tuple[Any, ...]:
    """An operator with its parameters renamed by position: equal up to parameter renaming."""
    names = {p.name: f"?p{i}" for i, p in enumerate(op.parameters)}

    def lit(x: Literal) -> tuple[str, tuple[str, ...], bool]:
        return (x.predicate, tuple(names.get(a, a) for a in x.args), x.positive)

    cost = op.cost
    if isinstance(cost, Atom):
        cost_key: Any = (cost.predicate, tuple(names.get(a, a) for a in cost.args))
    else:
        cost_key = cost
    return (
        tuple(p.type for p in op.parameters),
        frozenset(lit(x) for x in op.precondition),
        frozenset(lit(x) for x in op.effect),
        cost_key,
    )


class IdentityJudge:
    """Merges only identical nodes: same predicate name and types; same-name operators that
    are equal up to parameter renaming."""

    name = "identity"

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        """Merge two predicates only when name and argument types are the same."""
        if q.left.name == q.right.name and q.left.types == q.right.types:
            return Decision(
                Verdict.MERGE, True, self.name, "identical", q.left.name, tuple(range(q.left.arity))
            )
        return Decision(Verdict.SEPARATE, True, self.name, "not identical")

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        """Merge two same-name operators when they are one schema up to parameter names."""
        same = q.left.name == q.right.name and _canonical(q.left) == _canonical(q.right_aligned)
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
    # Candidates come from equal names alone: no similarity threshold.
    config = FusionConfig(tau_predicates=None, tau_operators=None)
    acc = leaf_of(ordered[0])
    for atomic in ordered[1:]:
        acc, _ = fuse_pair(acc, leaf_of(atomic), judge, embedder, config, name)
    acc.domain.name = name
    return acc


def knowledge_graph(unified: FusedDomain) -> tuple[nx.DiGraph, dict[str, Any]]:
    """The knowledge graph of a unified domain and its counts."""
    from unidomain.pddl.graph import build_graph, graph_stats  # networkx: loaded when needed

    g = build_graph(unified.domain)
    return g, graph_stats(g)


def operator_verb(name: str) -> str:
    """The verb of an operator name: its first word (`pick_up_from_rack` -> `pick`)."""
    words = [w for w in re.split(r"[_\-\s]+", name.lower()) if w]
    return words[0] if words else name


def _status_of(folder: Path) -> str:
    path = folder / RESULT_FILE
    if not path.is_file():
        return PASSED  # an atomic domain written by hand or shipped (data/atomic)
    try:
        data = read_json(path)
    except InputError as exc:
        raise InputError(f"unreadable result.json: {exc}") from None
    return str(data.get("status")) if isinstance(data, dict) else "error"


def passing_folders(folder: str | Path) -> tuple[list[Path], list[str]]:
    """Atomic domain folders to unify (a pretraining output's domains/, or the folder itself)
    and the ids left out because their result.json does not say passed."""
    root = Path(folder)
    if (root / "domains").is_dir():
        root = root / "domains"
    if not root.is_dir():
        raise InputError(f"{root}: not a folder")
    keep: list[Path] = []
    left_out: list[Path] = []
    for path in discover([root]):
        (keep if _status_of(path) == PASSED else left_out).append(path)
    if not keep:
        raise InputError(f"{root}: no passing atomic domain to unify")
    return keep, sorted(p.name for p in left_out)


# What a unified domain folder holds: a rerun may replace a folder holding only these.
UNIFY_FILES = frozenset({"domain.pddl", "domain.meta.json", STATS_FILE, "tests", "instruction.txt"})


def unify_folder(folder: str | Path, out: str | Path, name: str = "unified") -> dict[str, Any]:
    """Unify the passing atomic domains of `folder` into `out`; returns (and writes) stats."""
    paths, left_out = passing_folders(folder)
    atomics = [load_atomic(p) for p in paths]
    unified = unify(atomics, name)
    _, stats = knowledge_graph(unified)
    verbs = Counter(operator_verb(op) for op in unified.domain.operators)
    skills = Counter(
        (info.skill.verb if info.skill else "none") for info in unified.meta.operators.values()
    )
    result: dict[str, Any] = {
        **stats,
        "atomic_domains": len(atomics),
        "left_out": left_out,
        "input_predicates": sum(len(a.domain.predicates) for a in atomics),
        "input_operators": sum(len(a.domain.operators) for a in atomics),
        "verbs": {k: verbs[k] for k in sorted(verbs)},
        "skills": {k: skills[k] for k in sorted(skills)},
    }
    # One rename publishes the whole folder: a signal never leaves a domain without stats.
    with atomic_folder(out, UNIFY_FILES) as tmp:
        write_domain_folder(tmp, unified.domain, unified.meta)
        atomic_write_json(tmp / STATS_FILE, result)
    return result
