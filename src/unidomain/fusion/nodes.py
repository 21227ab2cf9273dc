"""The node store: ids of leaves and nodes, content hashes, and each node's folder on disk.

A node's folder holds domain.pddl, domain.meta.json and node.json (its record, what a parent
reads besides the two files, and the plans found), node.json written last and atomically: a
folder without it, or whose files no longer hash to its recorded content, is no node. A
stored node is reused under any similarity threshold inside the ranges its record keeps.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from unidomain.domains.atomic import AtomicDomain
from unidomain.domains.fused import FusedDomain, Rename
from unidomain.domains.meta import META_FILENAME, read_meta, write_meta
from unidomain.errors import InputError
from unidomain.files import atomic_write_json, atomic_write_text, read_json
from unidomain.fusion.predicates import TauRange
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.verify import PlanKey
from unidomain.pddl.model import Plan, PlanStep
from unidomain.pddl.reader import read_domain
from unidomain.pddl.writer import write_domain

NODE_FILE = "node.json"


# Per kind of candidate pair, the FusionConfig threshold a node's recorded range constrains.
TAU_SETTINGS = {"predicates": "tau_predicates", "operators": "tau_operators"}


def digest_of(*parts: str) -> str:
    """A short hash of text parts (ids of leaves, nodes, contents and test sets)."""
    return hashlib.sha256("\0".join(parts).encode()).hexdigest()[:16]


def leaf_id(atomic: AtomicDomain) -> str:
    """A leaf's id: its atomic domain's id and a hash of its files."""
    return digest_of("leaf", atomic.id, atomic.digest)


def node_id(left_content: str, right_content: str, merge_settings: str) -> str:
    """An inner node's id: its children's content hashes and the merge settings (as JSON)."""
    return digest_of("node", left_content, right_content, merge_settings)


def _renames_json(fd: FusedDomain) -> dict[str, Any]:
    return {
        leaf: {orig: r.to_json() for orig, r in sorted(table.items())}
        for leaf, table in sorted(fd.renames.items())
    }


def _carried_json(fd: FusedDomain) -> dict[str, Any]:
    """What a node's parent reads besides the domain and metadata files."""
    return {
        "leaves": list(fd.leaves),
        "renames": _renames_json(fd),
        "used_sources": sorted(fd.used_sources),
    }


def content_hash(fd: FusedDomain, domain_text: str | None = None) -> str:
    """The hash of everything a parent node reads from this one (not how it was checked)."""
    carried = json.dumps(_carried_json(fd), sort_keys=True, ensure_ascii=False)
    meta = json.dumps(fd.meta.to_json(), sort_keys=True, ensure_ascii=False)
    text = write_domain(fd.domain) if domain_text is None else domain_text
    return digest_of("content", text, meta, carried)


def _plans_json(plans: dict[PlanKey, Plan]) -> list[dict[str, Any]]:
    return [
        {
            "leaf": leaf,
            "test": test,
            "steps": [[st.operator, *st.args] for st in plans[(leaf, test)].steps],
            "cost": plans[(leaf, test)].cost,
        }
        for leaf, test in sorted(plans)
    ]


def _plans_from_json(items: list[dict[str, Any]]) -> dict[PlanKey, Plan]:
    return {
        (p["leaf"], p["test"]): Plan(
            tuple(PlanStep(st[0], tuple(st[1:])) for st in p["steps"]), p["cost"]
        )
        for p in items
    }


_NOT_RECORDED = ("leaves", "renames", "used_sources", "plans")  # in node.json, not tree.json


def write_node_json(
    folder: Path, fd: FusedDomain, record: dict[str, Any], plans: dict[PlanKey, Plan]
) -> None:
    data = {**record, **_carried_json(fd), "plans": _plans_json(plans)}
    atomic_write_json(folder / NODE_FILE, data)


def save_node(
    folder: Path, fd: FusedDomain, record: dict[str, Any], plans: dict[PlanKey, Plan]
) -> dict[str, Any]:
    """Write a node's files (node.json last); returns its record with the content hash."""
    text = write_domain(fd.domain)
    atomic_write_text(folder / "domain.pddl", text)
    write_meta(folder / META_FILENAME, fd.meta)
    record = {**record, "content": content_hash(fd, text)}
    write_node_json(folder, fd, record, plans)
    return record


Stored = tuple[FusedDomain, dict[str, Any], dict[PlanKey, Plan]]


def load_node(folder: Path, node_id: str) -> Stored | None:
    """A finished node from disk whose files still hash to its recorded content, else None."""
    path = folder / NODE_FILE
    if not path.is_file():
        return None
    try:
        data = read_json(path)
        if data.get("id") != node_id or data.get("status") != "ok":
            return None
        domain = read_domain(folder / "domain.pddl")
        meta = read_meta(folder / META_FILENAME)
        renames = {
            leaf: {o: Rename.from_json(r) for o, r in table.items()}
            for leaf, table in data["renames"].items()
        }
        fd = FusedDomain(
            domain, meta, tuple(data["leaves"]), renames, frozenset(data["used_sources"])
        )
        plans = _plans_from_json(data["plans"])
        tau_ranges(data)  # a node.json without them is of another shape
        if not isinstance(data["checked_with"], dict) or any(
            f["stage"] not in ("structure", "smoke") for f in data["failed_attempts"]
        ):
            return None
        if content_hash(fd) != data["content"]:
            return None  # edited by hand or half-written: recomputed
    except (OSError, ValueError, KeyError, TypeError, IndexError, InputError):
        return None  # a damaged node is recomputed
    record = {k: v for k, v in data.items() if k not in _NOT_RECORDED}
    return fd, record, plans


def tau_ranges(record: dict[str, Any]) -> dict[str, TauRange]:
    """A node record's threshold ranges, by kind of candidate pair."""
    return {kind: TauRange.from_json(record["tau_ranges"][kind]) for kind in TAU_SETTINGS}


def tau_admits(record: dict[str, Any], fusion: FusionConfig) -> bool:
    """Whether a stored node's candidate pairs are the ones `fusion`'s thresholds propose."""
    ranges = tau_ranges(record)
    return all(ranges[kind].admits(getattr(fusion, attr)) for kind, attr in TAU_SETTINGS.items())
