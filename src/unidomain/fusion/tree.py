"""Binary-tree fusion: pair domains level by level, write and check every node, resume.

Leaves are sorted by atomic domain id and paired (0,1), (2,3), ... at every level; an odd one
out moves up unchanged. Nodes are content-addressed: a node's id is a hash of its children's
content hashes and the settings that decide merges (never the check settings), and its content
hash is a hash of what it holds (domain, metadata, leaves, renames). A rerun, a resumed run or a
run with shuffled inputs builds the same tree and the same bytes; a run after a change reuses
every node whose inputs and merge settings are unchanged (re-running only its checks when the
check settings changed). A node is complete once its `node.json` exists (written last,
atomically).
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import shutil
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from unidomain import __version__
from unidomain.console import ProgressCallback
from unidomain.domains.meta import META_FILENAME, read_meta, write_meta
from unidomain.errors import InputError, UnidomainError
from unidomain.files import atomic_write_json, atomic_write_text
from unidomain.fusion.atomic import AtomicDomain
from unidomain.fusion.embeddings import Embedder, operator_text, predicate_text
from unidomain.fusion.judges import Judge
from unidomain.fusion.merge import FusedDomain, FusionConfig, NodeReport, fuse_pair
from unidomain.fusion.predicates import Rename
from unidomain.fusion.verify import (
    SMOKE_LIMITS,
    SMOKE_PLANNER,
    LeafTests,
    NodeCheck,
    PlanKey,
    TestSet,
    check_node,
    solve_all,
    used_predicates,
)
from unidomain.pddl.model import Plan, PlanStep
from unidomain.pddl.reader import read_domain
from unidomain.pddl.writer import write_domain

NODE_FILE = "node.json"
TREE_FILE = "tree.json"
NODES_DIR = "nodes"
SMOKE_AUTO_MAX_LEAVES = 64
# 2: smoke-test setting and planner in node ids; reused plans recorded.
# 3: the package version in node ids (a resumed run after an upgrade recomputes its nodes);
#    decisions record their evidence.
# 4: content-addressed node ids (children's content hashes and the merge settings only); the
#    check settings, the content hash and the plans found are stored in node.json; smoke tests
#    judge each leaf's view (preconditions a leaf could not have stated are left out).
FORMAT_VERSION = 4
# How a node of this run was obtained.
COMPUTED, RECHECKED, REUSED = "computed", "rechecked", "reused"
NODE_STATUSES = (COMPUTED, RECHECKED, REUSED)


class FusionError(UnidomainError):
    """A node could not be fused into a consistent domain, even without merges."""


@dataclass(frozen=True)
class TreeConfig:
    """Settings of a fusion run: merge settings go into node ids, check settings into checks."""

    fusion: FusionConfig = field(default_factory=FusionConfig)
    judge: str = "structural"
    embedder: str = "hash"
    smoke_test: bool | None = None  # None: on for trees of at most SMOKE_AUTO_MAX_LEAVES leaves
    planner: str = SMOKE_PLANNER
    name: str = "meta"  # only the root's name: not part of node ids

    def smoke_for(self, leaves: int) -> bool:
        """Whether the planner smoke test runs after every node."""
        return self.smoke_test if self.smoke_test is not None else leaves <= SMOKE_AUTO_MAX_LEAVES

    def merge_settings(self) -> dict[str, Any]:
        """The settings that decide what a fusion attempt produces: part of every node id."""
        return {
            "fusion": self.fusion.to_json(),
            "judge": self.judge,
            "embedder": self.embedder,
            "format": FORMAT_VERSION,
            "code": __version__,
        }

    def fingerprint(self, leaves: int) -> dict[str, Any]:
        """Every setting that decides a node's content (checks included) in a tree of `leaves`."""
        return {
            **self.merge_settings(),
            "smoke_test": self.smoke_for(leaves),
            "planner": self.planner,
        }


def check_settings(tests: TestSet | None, planner: str, tests_key: str) -> dict[str, Any]:
    """What a node's checks ran with: the smoke test, and with it the planner and a hash of the
    test problems below the node (`tests_key`)."""
    if tests is None:
        return {"smoke_test": False}
    return {"smoke_test": True, "planner": planner, "tests": tests_key}


@dataclass
class TreeNode:
    """One node of the fusion tree (an inner node's ids are set once its children are done)."""

    id: str
    level: int
    index: int
    left: str | None = None
    right: str | None = None
    atomic: str | None = None  # leaves only
    children: tuple[TreeNode, TreeNode] | None = field(default=None, repr=False, compare=False)

    @property
    def folder_name(self) -> str:
        """`L01-00003-<id>`: position for reading, id for identity."""
        return f"L{self.level:02d}-{self.index:05d}-{self.id}"


@dataclass
class TreeResult:
    """The root domain and how the run went (tree.json is read back only when asked for)."""

    root: FusedDomain
    nodes: list[TreeNode]
    by_level: list[dict[str, int]]  # per inner level: {"level", "computed", "rechecked", "reused"}
    summary: dict[str, Any]
    tree_path: Path

    def _total(self, status: str) -> int:
        return sum(level[status] for level in self.by_level)

    @property
    def computed(self) -> int:
        """Nodes fused in this run."""
        return self._total(COMPUTED)

    @property
    def rechecked(self) -> int:
        """Nodes read from disk whose checks were re-run under changed check settings."""
        return self._total(RECHECKED)

    @property
    def reused(self) -> int:
        """Nodes read from disk as they were."""
        return self._total(REUSED)

    @property
    def resumed(self) -> int:
        """Nodes read from disk (reused or rechecked)."""
        return self.reused + self.rechecked

    @property
    def tree(self) -> dict[str, Any]:
        """The whole tree.json (every node's record: large for big trees)."""
        data: dict[str, Any] = json.loads(self.tree_path.read_text(encoding="utf-8"))
        return data


_NODES_PLACEHOLDER = "@@unidomain-tree-nodes@@"


class _RecordSpool:
    """Node records streamed to a file as they are made, in tree.json's own layout, with the
    counts the summary needs; memory stays flat however many nodes the tree has."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._file = path.open("w", encoding="utf-8")
        self.count = 0
        self.counts: dict[str, int] = dict.fromkeys(
            (
                "predicate_questions",
                "predicate_merges",
                "operator_questions",
                "operator_merges",
                "certain_decisions",
                "rejected_unions",
                "fallback_nodes",
            ),
            0,
        )
        self.by_judge: dict[str, int] = {}

    def add(self, record: dict[str, Any], text: str | None = None) -> None:
        """Append one record (as json.dumps(indent=2) nests it under "nodes"); `text`: the
        record as `record_text` encodes it, when a worker process did that already."""
        text = record_text(record) if text is None else text
        self._file.write((",\n" if self.count else "") + "    " + text.replace("\n", "\n    "))
        self.count += 1
        rep = record["report"]
        decisions = rep["predicate_decisions"] + rep["operator_decisions"]
        self.counts["predicate_questions"] += len(rep["predicate_decisions"])
        self.counts["operator_questions"] += len(rep["operator_decisions"])
        self.counts["predicate_merges"] += rep["merged_predicates"]
        self.counts["operator_merges"] += rep["merged_operators"]
        self.counts["certain_decisions"] += sum(1 for d in decisions if d["certain"])
        self.counts["rejected_unions"] += len(rep["rejected_unions"])
        self.counts["fallback_nodes"] += record["mode"] != "full"
        for d in decisions:
            self.by_judge[d["judge"]] = self.by_judge.get(d["judge"], 0) + 1

    def write_tree(self, target: Path, head: dict[str, Any]) -> None:
        """Write tree.json (head with the records under "nodes") atomically, streaming."""
        self._file.close()
        text = json.dumps(
            {**head, "nodes": _NODES_PLACEHOLDER}, indent=2, sort_keys=True, ensure_ascii=False
        )
        before, after = text.split(f'"{_NODES_PLACEHOLDER}"')
        tmp = target.with_name(f".{target.name}.tmp")
        with tmp.open("w", encoding="utf-8") as out, self.path.open(encoding="utf-8") as spool:
            out.write(before)
            if self.count:
                out.write("[\n")
                shutil.copyfileobj(spool, out)
                out.write("\n  ]")
            else:
                out.write("[]")
            out.write(after + "\n")
        tmp.replace(target)
        self.path.unlink()


def record_text(record: dict[str, Any]) -> str:
    """A node record as tree.json holds it (before nesting)."""
    return json.dumps(record, indent=2, sort_keys=True, ensure_ascii=False)


def _hash(*parts: str) -> str:
    return hashlib.sha256("\0".join(parts).encode()).hexdigest()[:16]


def leaf_of(atomic: AtomicDomain) -> FusedDomain:
    """An atomic domain as a tree leaf."""
    dom = atomic.domain
    used = used_predicates(dom)
    renames = {atomic.id: {n: Rename.identity(n, p.arity) for n, p in dom.predicates.items()}}
    used_sources = frozenset(
        s for n in used if n in atomic.meta.predicates for s in atomic.meta.predicates[n].sources
    )
    return FusedDomain(dom, atomic.meta, (atomic.id,), renames, used_sources)


def plan_tree(atomics: list[AtomicDomain]) -> list[list[TreeNode]]:
    """The shape of the tree: leaves sorted by id, then pairs of pairs up to one root.

    Leaf ids are known at once; an inner node's id depends on its children's content, so
    `node_id` sets it while the tree is fused, level by level.
    """
    ordered = sorted(atomics, key=lambda a: a.id)
    level = [
        TreeNode(_hash("leaf", a.id, a.digest), 0, i, atomic=a.id) for i, a in enumerate(ordered)
    ]
    levels = [level]
    while len(level) > 1:
        nxt: list[TreeNode] = []
        for i in range(0, len(level) - 1, 2):
            nxt.append(TreeNode("", len(levels), len(nxt), children=(level[i], level[i + 1])))
        if len(level) % 2:
            nxt.append(level[-1])
        level = nxt
        levels.append(level)
    return levels


def node_id(left_content: str, right_content: str, merge_settings: str) -> str:
    """An inner node's id: its children's content hashes and the merge settings (as JSON)."""
    return _hash("node", left_content, right_content, merge_settings)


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
    return _hash("content", text, meta, carried)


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


def _write_node_json(
    folder: Path, fd: FusedDomain, record: dict[str, Any], plans: dict[PlanKey, Plan]
) -> None:
    data = {**record, **_carried_json(fd), "plans": _plans_json(plans)}
    atomic_write_json(folder / NODE_FILE, data)


def _save_node(
    folder: Path, fd: FusedDomain, record: dict[str, Any], plans: dict[PlanKey, Plan]
) -> dict[str, Any]:
    """Write a node's files (node.json last); returns its record with the content hash."""
    text = write_domain(fd.domain)
    atomic_write_text(folder / "domain.pddl", text)
    write_meta(folder / META_FILENAME, fd.meta)
    record = {**record, "content": content_hash(fd, text)}
    _write_node_json(folder, fd, record, plans)
    return record


_Stored = tuple[FusedDomain, dict[str, Any], dict[PlanKey, Plan]]


def _load_node(folder: Path, node_id: str) -> _Stored | None:
    """A finished node from disk whose files still hash to its recorded content, else None."""
    path = folder / NODE_FILE
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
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


def _known_plans(node: TreeNode, plans: dict[str, dict[PlanKey, Plan]]) -> dict[PlanKey, Plan]:
    return {**plans.get(node.left or "", {}), **plans.get(node.right or "", {})}


def _fuse_checked(
    node: TreeNode,
    left: FusedDomain,
    right: FusedDomain,
    judge: Judge,
    embedder: Embedder,
    config: TreeConfig,
    tests: TestSet | None,
    plans: dict[str, dict[PlanKey, Plan]],
    checked_with: dict[str, Any],
) -> _Stored:
    """Fuse and check; on a failed check retry without operator merges, then without merges.

    Returns the fused domain, its record (without the content hash) and the plans found.
    """
    attempts = [
        ("full", config.fusion),
        ("no_operator_merges", replace(config.fusion, merge_operators=False)),
        ("no_merges", replace(config.fusion, merge_operators=False, merge_predicates=False)),
    ]
    failures: list[dict[str, Any]] = []
    # Named by the atomic domains below, not by the id: equal content wherever it comes from.
    name = f"node-{_hash('leaves', *left.leaves, *right.leaves)}"
    for label, fcfg in attempts:
        fused, report = fuse_pair(left, right, judge, embedder, fcfg, name)
        found: dict[PlanKey, Plan] = {}
        check: NodeCheck = check_node(
            fused, [left, right], tests, config.planner, _known_plans(node, plans), found
        )
        if check.ok:
            record = {
                "id": node.id,
                "level": node.level,
                "index": node.index,
                "left": node.left,
                "right": node.right,
                "status": "ok",
                "mode": label,
                "failed_attempts": failures,
                "report": report.to_json(),
                "checks": check.to_json(),
                "checked_with": checked_with,
                "predicates": len(fused.domain.predicates),
                "operators": len(fused.domain.operators),
            }
            return fused, record, found
        failures.append(
            {
                "mode": label,
                "stage": check.failed_stage,
                "problems": check.problems,
                "report": _brief(report),
            }
        )
    raise FusionError(
        f"node {node.folder_name}: cannot fuse {node.left} and {node.right} "
        f"consistently: {'; '.join(failures[-1]['problems'][:3])}"
    )


def _recheck(
    stored: _Stored,
    node: TreeNode,
    children: Callable[[], list[FusedDomain]],
    config: TreeConfig,
    tests: TestSet | None,
    plans: dict[str, dict[PlanKey, Plan]],
    wanted: dict[str, Any],
) -> tuple[_Stored, str] | None:
    """A stored node as this run would make it, and whether it was rechecked; None: refuse.

    Its merges are this run's (same children's content, same merge settings). Checked with
    other settings, it is what a fresh run makes only if its failed attempts failed the
    structural checks (which no check setting changes) and its own attempt passes the checks
    under this run's settings; then only the checks are re-run.
    """
    fd, record, node_plans = stored
    record = {**record, "left": node.left, "right": node.right}  # a child may have a new id
    if record["checked_with"] == wanted:
        return (fd, record, node_plans), REUSED
    if any(f["stage"] != "structure" for f in record["failed_attempts"]):
        return None
    found: dict[PlanKey, Plan] = {}
    known = _known_plans(node, plans)
    check = check_node(fd, children(), tests, config.planner, known, found)
    if not check.ok:
        return None
    record = {**record, "checks": check.to_json(), "checked_with": wanted}
    return (fd, record, found), RECHECKED


@dataclass
class FrozenEmbedder:
    """Vectors computed in the main process, for a worker: same numbers, no model to load."""

    model_id: str
    vectors: dict[str, np.ndarray]
    dim: int

    def embed(self, texts: Sequence[str]) -> np.ndarray:
        """One stored row per text."""
        if not texts:
            return np.zeros((0, self.dim), dtype=np.float32)
        return np.stack([self.vectors[t] for t in texts])


def _texts(fd: FusedDomain) -> frozenset[str]:
    """The predicate and operator texts a parent's fusion embeds."""
    return frozenset(
        {predicate_text(p) for p in fd.domain.predicates.values()}
        | {operator_text(o) for o in fd.domain.operators.values()}
    )


def _frozen(embedder: Embedder, *sides: frozenset[str]) -> FrozenEmbedder:
    """The vectors a node's fusion will ask for: its children's predicate and operator texts."""
    texts = sorted(frozenset().union(*sides))
    rows = embedder.embed(texts)
    return FrozenEmbedder(embedder.model_id, dict(zip(texts, rows)), int(rows.shape[1]))


_Source = FusedDomain | tuple[Path, str]  # in memory, or (folder, id) of a node on disk
_JobOut = tuple[dict[str, Any], dict[PlanKey, Plan], frozenset[str], str]


def _resolve(source: _Source) -> FusedDomain:
    """A child node's domain, read from its folder when it is not in memory."""
    if isinstance(source, FusedDomain):
        return source
    folder, ident = source
    stored = _load_node(folder, ident)
    if stored is None:
        raise FusionError(f"node {folder}: changed on disk during the run")
    return stored[0]


def _fuse_job(
    folder: Path,
    node: TreeNode,
    left: _Source,
    right: _Source,
    judge: Judge,
    embedder: FrozenEmbedder,
    config: TreeConfig,
    tests: TestSet | None,
    plans: dict[str, dict[PlanKey, Plan]],
    checked_with: dict[str, Any],
) -> _JobOut:
    """One node in a worker process, saved there: its record (and its text), plans and texts.

    Children on disk are read here, and the fused domain stays here: the main process keeps
    only what the next level's jobs need, however large the level.
    """
    fd, record, found = _fuse_checked(
        node, _resolve(left), _resolve(right), judge, embedder, config, tests, plans, checked_with
    )
    record = _save_node(folder, fd, record, found)
    return record, found, _texts(fd), record_text(record)


def _brief(report: NodeReport) -> dict[str, Any]:
    return {
        "merged_predicates": report.merged_predicates,
        "merged_operators": report.merged_operators,
    }


def leaf_tests(
    atomics: list[AtomicDomain],
    plans: dict[str, dict[PlanKey, Plan]] | None = None,
    progress: ProgressCallback | None = None,
) -> tuple[dict[str, LeafTests], list[dict[str, Any]]]:
    """The atomic domains' test problems that solve with their own domain, and the others.

    Every test of every leaf is solved in one parallel batch; the plans found go into `plans`
    (by leaf id), for the nodes above to reuse.
    """
    jobs = [(a, name, prob) for a in atomics for name, prob in a.tests]
    if progress is not None:
        progress("solving the atomic domains' tests", 0, len(jobs))
    results = solve_all([(a.domain, prob) for a, _, prob in jobs], SMOKE_PLANNER, SMOKE_LIMITS)
    good = {a.id: LeafTests(a.domain, []) for a in atomics}
    bad: list[dict[str, Any]] = []
    for (a, name, prob), res in zip(jobs, results):
        if res.status.solved:
            good[a.id].problems.append((name, prob))
            if plans is not None and res.plan is not None:
                plans.setdefault(a.id, {})[(a.id, name)] = res.plan
        else:
            bad.append({"leaf": a.id, "test": name, "status": res.status.value})
    if progress is not None:
        progress("solving the atomic domains' tests", len(jobs), len(jobs))
    return good, bad


@dataclass
class _TreeRun:
    """The state of one run while it climbs the tree: the frontier's domains, content hashes,
    test keys and plans (children are dropped once their parent is done), and what was reused."""

    nodes_dir: Path
    judge: Judge
    embedder: Embedder
    config: TreeConfig
    tests: TestSet | None
    spool: _RecordSpool
    on_node: Callable[[TreeNode, str], None] | None
    workers: int
    fused: dict[str, FusedDomain] = field(default_factory=dict)  # frontier nodes in memory
    # frontier nodes left on disk (from a worker or a folder): folder and texts to embed
    on_disk: dict[str, tuple[Path, frozenset[str]]] = field(default_factory=dict)
    content: dict[str, str] = field(default_factory=dict)
    tests_key: dict[str, str] = field(default_factory=dict)  # hash of the tests below a node
    plans: dict[str, dict[PlanKey, Plan]] = field(default_factory=dict)
    by_level: list[dict[str, int]] = field(default_factory=list)
    wanted: set[str] = field(default_factory=set)

    def add_leaf(self, node: TreeNode, atomic: AtomicDomain, plans: dict[PlanKey, Plan]) -> None:
        """A leaf: its domain, its content (its id already hashes its files), its tests."""
        self.fused[node.id] = leaf_of(atomic)
        self.plans[node.id] = plans
        self.content[node.id] = node.id
        own = (self.tests or {}).get(atomic.id)
        names = [name for name, _ in own.problems] if own is not None else []
        self.tests_key[node.id] = _hash("tests", atomic.digest, *names)

    def source(self, ident: str) -> _Source:
        """A frontier node: its domain in memory, or where it is on disk."""
        return self.fused[ident] if ident in self.fused else (self.on_disk[ident][0], ident)

    def domain(self, ident: str) -> FusedDomain:
        """A frontier node's domain (read from disk when it is not in memory)."""
        return _resolve(self.source(ident))

    def texts(self, ident: str) -> frozenset[str]:
        """A frontier node's predicate and operator texts."""
        return _texts(self.fused[ident]) if ident in self.fused else self.on_disk[ident][1]

    def checked_with(self, node: TreeNode) -> dict[str, Any]:
        """The check settings this run checks `node` with."""
        return check_settings(self.tests, self.config.planner, self.tests_key[node.id])

    def level(self, level: list[TreeNode], depth: int, pool: ProcessPoolExecutor | None) -> None:
        """Fuse (or resume) the nodes of one level; nodes carried up from below stay as they are."""
        todo = [n for n in level if n.level == depth]
        merge = json.dumps(self.config.merge_settings(), sort_keys=True)
        for node in todo:
            assert node.children is not None
            node.left, node.right = (c.id for c in node.children)
            node.id = node_id(self.content[node.left], self.content[node.right], merge)
            self.tests_key[node.id] = _hash(
                "tests", self.tests_key[node.left], self.tests_key[node.right]
            )
        self.by_level.append({"level": depth, **dict.fromkeys(NODE_STATUSES, 0)})
        jobs: dict[str, Future[_JobOut]] = {}
        window = JOBS_PER_WORKER * self.workers
        for k, node in enumerate(todo):
            if pool is not None and k % window == 0:
                # a window of jobs at a time: finished results wait in memory
                jobs = self._submit(pool, todo[k : k + window])
            self.node(node, jobs.get(node.id))

    def _submit(
        self, pool: ProcessPoolExecutor, window: list[TreeNode]
    ) -> dict[str, Future[_JobOut]]:
        """Start these nodes of a level that are not on disk yet in the pool."""
        jobs: dict[str, Future[_JobOut]] = {}
        if len(window) < 2:
            return jobs
        for node in window:
            assert node.left is not None and node.right is not None
            folder = self.nodes_dir / node.folder_name
            if (folder / NODE_FILE).is_file():
                continue  # probably finished: loaded (or recomputed) in order by the caller
            known = {k: self.plans[k] for k in (node.left, node.right) if k in self.plans}
            jobs[node.id] = pool.submit(
                _fuse_job,
                folder,
                replace(node, children=None),  # not the whole subtree
                self.source(node.left),
                self.source(node.right),
                self.judge,
                _frozen(self.embedder, self.texts(node.left), self.texts(node.right)),
                self.config,
                self.tests,
                known,
                self.checked_with(node),
            )
        return jobs

    def _resume(self, node: TreeNode, folder: Path) -> tuple[_Stored, str] | None:
        stored = _load_node(folder, node.id)
        if stored is None:
            return None
        assert node.left is not None and node.right is not None
        left, right = node.left, node.right

        def children() -> list[FusedDomain]:
            return [self.domain(left), self.domain(right)]

        wanted = self.checked_with(node)
        out = _recheck(stored, node, children, self.config, self.tests, self.plans, wanted)
        if out is not None and (out[0][1], out[0][2]) != (stored[1], stored[2]):
            _write_node_json(folder, *out[0])  # same domain, new checks or child ids
        return out

    def node(self, node: TreeNode, job: Future[_JobOut] | None) -> None:
        """One inner node: from a worker, from disk (as it is or rechecked), or fused here.

        Only a node fused here stays in memory; the others are read again from their folder
        if a parent is fused here, so a resumed or parallel run holds no level in memory.
        """
        assert node.left is not None and node.right is not None
        folder = self.nodes_dir / node.folder_name
        self.wanted.add(node.folder_name)
        resumed = None if job is not None else self._resume(node, folder)
        kept: FusedDomain | None = None
        text: str | None = None  # the record's JSON, when a worker encoded it
        if resumed is not None:
            (fd, record, found), status = resumed
            texts = _texts(fd)
        elif job is not None:
            (record, found, texts, text), status = job.result(), COMPUTED  # saved there
        else:
            left, right = self.domain(node.left), self.domain(node.right)
            kept, record, found = _fuse_checked(
                node,
                left,
                right,
                self.judge,
                self.embedder,
                self.config,
                self.tests,
                self.plans,
                self.checked_with(node),
            )
            record, status = _save_node(folder, kept, record, found), COMPUTED
        for child in (node.left, node.right):  # children are needed no more
            self.fused.pop(child, None)
            self.on_disk.pop(child, None)
            self.plans.pop(child, None)
            self.content.pop(child, None)
            self.tests_key.pop(child, None)
        if kept is not None:
            self.fused[node.id] = kept
        else:
            self.on_disk[node.id] = (folder, texts)
        self.plans[node.id] = found
        self.content[node.id] = record["content"]
        self.by_level[-1][status] += 1
        self.spool.add(record, text)
        if self.on_node is not None:
            self.on_node(node, status)


def fuse_tree(
    atomics: list[AtomicDomain],
    out_dir: Path,
    judge: Judge,
    embedder: Embedder,
    config: TreeConfig,
    on_node: Callable[[TreeNode, str], None] | None = None,
    progress: ProgressCallback | None = None,
    workers: int = 1,
) -> TreeResult:
    """Fuse atomic domains into one meta-domain in `out_dir`; resumes finished nodes.

    A node on disk with this run's id (same children's content, same merge settings) is
    reused; checked under other check settings (smoke test, planner, test problems), its
    checks are re-run first, and it is recomputed if that would change it. With `workers` > 1
    the nodes of a level, which are independent, are fused in that many worker processes; the
    output is byte-identical to a run with one worker (every worker gets the main process's
    embedding vectors, and results are taken in node order). `on_node(node, status)` is
    called after every inner node, `status` one of NODE_STATUSES.
    """
    if not atomics:
        raise InputError("nothing to fuse: no atomic domain given")
    out_dir.mkdir(parents=True, exist_ok=True)
    levels = plan_tree(atomics)
    by_id = {a.id: a for a in atomics}
    smoke = config.smoke_for(len(atomics))
    tests: TestSet | None = None
    excluded: list[dict[str, Any]] = []
    leaf_plans: dict[str, dict[PlanKey, Plan]] = {}
    if smoke:
        tests, excluded = leaf_tests(sorted(atomics, key=lambda a: a.id), leaf_plans, progress)
    # One batch for every name the tree will meet: a model call per node is mostly overhead.
    embedder.embed(
        sorted(
            {predicate_text(p) for a in atomics for p in a.domain.predicates.values()}
            | {operator_text(o) for a in atomics for o in a.domain.operators.values()}
        )
    )
    spool = _RecordSpool(out_dir / f".{TREE_FILE}.records")
    run = _TreeRun(out_dir / NODES_DIR, judge, embedder, config, tests, spool, on_node, workers)
    for node in levels[0]:
        assert node.atomic is not None
        run.add_leaf(node, by_id[node.atomic], leaf_plans.pop(node.atomic, {}))
    pool = _pool(workers)
    try:
        for depth, level in enumerate(levels[1:], start=1):
            run.level(level, depth, pool)
    finally:
        if pool is not None:
            pool.shutdown()
    root = run.domain(levels[-1][0].id)
    _remove_stale(run.nodes_dir, run.wanted)
    final = replace(root.domain, name=config.name)
    root = FusedDomain(final, root.meta, root.leaves, root.renames, root.used_sources)
    atomic_write_text(out_dir / "domain.pddl", write_domain(final))
    write_meta(out_dir / META_FILENAME, root.meta)
    head = _tree_json(levels, spool, config, atomics, root, smoke, excluded)
    spool.write_tree(out_dir / TREE_FILE, head)
    all_nodes = [n for level in levels for n in level]
    return TreeResult(
        root,
        list({n.id: n for n in all_nodes}.values()),
        run.by_level,
        head["summary"],
        out_dir / TREE_FILE,
    )


def _remove_stale(nodes_dir: Path, wanted: set[str]) -> None:
    """Remove node folders of earlier runs with other inputs: they would mislead a reader."""
    if nodes_dir.is_dir():
        for stale in sorted(nodes_dir.iterdir()):
            if stale.name not in wanted and stale.is_dir():
                shutil.rmtree(stale)


JOBS_PER_WORKER = 8  # jobs submitted per worker at a time


def _pool(workers: int) -> ProcessPoolExecutor | None:
    """Worker processes (spawned: no state inherited from threads of the main process)."""
    if workers <= 1:
        return None
    return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))


def _tree_json(
    levels: list[list[TreeNode]],
    spool: _RecordSpool,
    config: TreeConfig,
    atomics: list[AtomicDomain],
    root: FusedDomain,
    smoke: bool,
    excluded: list[dict[str, Any]],
) -> dict[str, Any]:
    """tree.json without its "nodes" (the spool holds those)."""
    c = spool.counts
    summary = {
        "atomic_domains": len(atomics),
        "input_predicates": sum(len(a.domain.predicates) for a in atomics),
        "input_operators": sum(len(a.domain.operators) for a in atomics),
        "predicates": len(root.domain.predicates),
        "operators": len(root.domain.operators),
        "predicate_questions": c["predicate_questions"],
        "predicate_merges": c["predicate_merges"],
        "operator_questions": c["operator_questions"],
        "operator_merges": c["operator_merges"],
        "certain_decisions": c["certain_decisions"],
        "decisions_by_judge": dict(sorted(spool.by_judge.items())),
        "rejected_unions": c["rejected_unions"],
        "fallback_nodes": c["fallback_nodes"],
        "smoke_test": smoke,
        "tests_excluded": excluded,
    }
    leaves = [{"id": n.id, "atomic": n.atomic} for n in levels[0]]
    return {
        "config": {
            **config.fingerprint(len(atomics)),
            "smoke_test": smoke,
            "planner": config.planner,
            "name": config.name,
        },
        "leaves": leaves,
        "levels": [[n.id for n in level] for level in levels],
        "root": levels[-1][0].id,
        "summary": summary,
    }
