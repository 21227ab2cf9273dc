"""Binary-tree fusion: pair domains level by level, write and check every node, resume.

Leaves are sorted by atomic domain id and paired (0,1), (2,3), ... at every level; an odd one
out moves up unchanged. Nodes are content-addressed: a node's id is a hash of its children's
content hashes, the settings that decide merges (never the check settings, nor the similarity
thresholds) and a digest of the fusion code, and its content hash is a hash of what it holds
(domain, metadata, leaves, renames). A rerun, a resumed run or a run with shuffled inputs builds
the same tree and the same bytes; a run after a change reuses every node whose inputs, merge
settings and code are unchanged (re-running only its checks when the check settings changed).
The thresholds τp and τo only decide which pairs are candidates: a node records the range of
each under which every candidate list of its fusion (every attempt) comes out the same, and is
reused under any threshold inside its ranges, recomputed under one outside. A node is complete
once its `node.json` exists (written last, atomically).
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from unidomain import __version__
from unidomain.console import ProgressCallback
from unidomain.domains.atomic import AtomicDomain, load_atomic
from unidomain.domains.fused import FusedDomain, Rename
from unidomain.domains.meta import META_FILENAME, write_meta
from unidomain.embeddings import Embedder, operator_text, predicate_text
from unidomain.errors import InputError, UnidomainError
from unidomain.files import atomic_write_text, read_json
from unidomain.fusion.behaviour import behaviour_digest
from unidomain.fusion.judges import Judge
from unidomain.fusion.nodes import (
    TAU_SETTINGS,
    Stored,
    digest_of,
    leaf_id,
    load_node,
    node_id,
    save_node,
    tau_admits,
    write_node_json,
)
from unidomain.fusion.pair import fuse_pair
from unidomain.fusion.predicates import TauRange
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.verify import (
    SMOKE_LIMITS,
    SMOKE_PLANNER,
    LeafTests,
    NodeCheck,
    PlanKey,
    TestSet,
    check_node,
    solve_all,
)
from unidomain.pddl.model import Plan
from unidomain.pddl.writer import write_domain

TREE_FILE = "tree.json"
NODES_DIR = "nodes"
SPOOL_DIR = f".{TREE_FILE}.records"  # node records while the run lasts
SMOKE_AUTO_MAX_LEAVES = 64
# 2: smoke-test setting and planner in node ids; reused plans recorded.
# 3: the package version in node ids (a resumed run after an upgrade recomputes its nodes);
#    decisions record their evidence.
# 4: content-addressed node ids (children's content hashes and the merge settings only); the
#    check settings, the content hash and the plans found are stored in node.json; smoke tests
#    judge each leaf's view (preconditions a leaf could not have stated are left out).
# 5: the similarity thresholds left out of node ids; node.json records the threshold ranges
#    under which its candidate pairs stay the same (`tau_ranges`).
# 6: a digest of the fusion code in node ids (`behaviour`): a resumed run after any code change
#    recomputes its nodes, not only after a release.
FORMAT_VERSION = 6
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
        """The settings that decide what a fusion attempt produces, but the similarity
        thresholds (a node records the ranges it holds under): part of every node id."""
        fusion = {k: v for k, v in self.fusion.to_json().items() if k not in TAU_SETTINGS.values()}
        return {
            "fusion": fusion,
            "judge": self.judge,
            "embedder": self.embedder,
            "format": FORMAT_VERSION,
            "code": __version__,
            "behaviour": behaviour_digest(),
        }

    def fingerprint(self, leaves: int) -> dict[str, Any]:
        """Every setting that decides a node's content (checks and thresholds included) in a
        tree of `leaves`."""
        return {
            **self.merge_settings(),
            "fusion": self.fusion.to_json(),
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
        data: dict[str, Any] = read_json(self.tree_path)
        return data


_NODES_PLACEHOLDER = "@@unidomain-tree-nodes@@"
_COUNTED = (
    "predicate_questions",
    "predicate_merges",
    "operator_questions",
    "operator_merges",
    "certain_decisions",
    "rejected_unions",
    "fallback_nodes",
)


@dataclass
class SpoolSegment:
    """Records of consecutive nodes of one level, in one file of the spool folder."""

    level: int
    first: int  # index of the first node
    path: Path
    count: int = 0


@dataclass
class SpoolPart:
    """What one process spooled: its segments and the counts the summary needs."""

    segments: list[SpoolSegment]
    counts: dict[str, int]
    by_judge: dict[str, int]


class _RecordSpool:
    """Node records streamed to files as they are made, in tree.json's own layout, with the
    counts the summary needs; memory stays flat however many nodes the tree has.

    Each process (the main one and every worker) writes its own segments into one folder;
    tree.json takes them in (level, index) order, the order a one-process run makes them in.
    """

    def __init__(self, folder: Path, tag: str) -> None:
        self.folder = folder
        self.tag = tag
        self._file: Any = None
        self._current: SpoolSegment | None = None  # the segment being written
        self.part = SpoolPart([], dict.fromkeys(_COUNTED, 0), {})

    def add(self, record: dict[str, Any], text: str | None = None) -> None:
        """Append one record (as json.dumps(indent=2) nests it under "nodes"); `text`: the
        record as `record_text` encodes it, when that was done already."""
        text = record_text(record) if text is None else text
        level, index = record["level"], record["index"]
        seg = self._current
        if seg is None or seg.level != level or seg.first + seg.count != index:
            self.close()
            seg = SpoolSegment(level, index, self.folder / f"{self.tag}-{level:02d}-{index:05d}")
            self.part.segments.append(seg)
            self._file, self._current = seg.path.open("w", encoding="utf-8"), seg
        self._file.write((",\n" if seg.count else "") + "    " + text.replace("\n", "\n    "))
        seg.count += 1
        self._count(record)

    def _count(self, record: dict[str, Any]) -> None:
        counts, rep = self.part.counts, record["report"]
        decisions = rep["predicate_decisions"] + rep["operator_decisions"]
        counts["predicate_questions"] += len(rep["predicate_decisions"])
        counts["operator_questions"] += len(rep["operator_decisions"])
        counts["predicate_merges"] += rep["merged_predicates"]
        counts["operator_merges"] += rep["merged_operators"]
        counts["certain_decisions"] += sum(1 for d in decisions if d["certain"])
        counts["rejected_unions"] += len(rep["rejected_unions"])
        counts["fallback_nodes"] += record["mode"] != "full"
        for d in decisions:
            self.part.by_judge[d["judge"]] = self.part.by_judge.get(d["judge"], 0) + 1

    def close(self) -> None:
        """Close the segment being written."""
        if self._file is not None:
            self._file.close()
            self._file = self._current = None

    def absorb(self, other: SpoolPart) -> None:
        """Take over what another process spooled into the same folder."""
        self.part.segments.extend(other.segments)
        for key, value in other.counts.items():
            self.part.counts[key] += value
        for judge, value in other.by_judge.items():
            self.part.by_judge[judge] = self.part.by_judge.get(judge, 0) + value

    @property
    def count(self) -> int:
        """Records spooled (by every process absorbed)."""
        return sum(seg.count for seg in self.part.segments)

    def write_tree(self, target: Path, head: dict[str, Any]) -> None:
        """Write tree.json (head with the records under "nodes") atomically, streaming."""
        self.close()
        text = json.dumps(
            {**head, "nodes": _NODES_PLACEHOLDER}, indent=2, sort_keys=True, ensure_ascii=False
        )
        before, after = text.split(f'"{_NODES_PLACEHOLDER}"')
        tmp = target.with_name(f".{target.name}.tmp")
        segments = sorted(self.part.segments, key=lambda seg: (seg.level, seg.first))
        with tmp.open("w", encoding="utf-8") as out:
            out.write(before)
            out.write("[\n" if segments else "[]")
            for k, seg in enumerate(segments):
                out.write(",\n" if k else "")
                with seg.path.open(encoding="utf-8") as spool:
                    shutil.copyfileobj(spool, out)
            out.write(("\n  ]" if segments else "") + after + "\n")
        tmp.replace(target)
        shutil.rmtree(self.folder, ignore_errors=True)


def _fresh_folder(path: Path) -> Path:
    """An empty folder at `path` (what a crashed run left there is removed)."""
    if path.is_dir():
        shutil.rmtree(path)
    else:
        path.unlink(missing_ok=True)
    path.mkdir(parents=True)
    return path


def record_text(record: dict[str, Any]) -> str:
    """A node record as tree.json holds it (before nesting)."""
    return json.dumps(record, indent=2, sort_keys=True, ensure_ascii=False)


def leaf_of(atomic: AtomicDomain) -> FusedDomain:
    """An atomic domain as a tree leaf."""
    dom = atomic.domain
    used = dom.used_predicates()
    renames = {atomic.id: {n: Rename.identity(n, p.arity) for n, p in dom.predicates.items()}}
    used_sources = frozenset(
        s for n in used if n in atomic.meta.predicates for s in atomic.meta.predicates[n].sources
    )
    return FusedDomain(dom, atomic.meta, (atomic.id,), renames, used_sources)


def plan_tree(atomics: Sequence[AtomicDomain]) -> list[list[TreeNode]]:
    """The shape of the tree: leaves sorted by id, then pairs of pairs up to one root.

    Leaf ids are known at once; an inner node's id depends on its children's content, so
    `node_id` sets it while the tree is fused, level by level.
    """
    ordered = sorted(atomics, key=lambda a: a.id)
    return plan_levels([TreeNode(leaf_id(a), 0, i, atomic=a.id) for i, a in enumerate(ordered)])


def plan_levels(leaves: list[TreeNode]) -> list[list[TreeNode]]:
    """The levels above these leaves (in order): (0,1), (2,3), ...; an odd one out moves up."""
    level = leaves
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


def by_depth(nodes: Iterable[TreeNode]) -> list[list[TreeNode]]:
    """Inner nodes grouped by level, lowest first, each level in index order."""
    levels: dict[int, dict[int, TreeNode]] = {}
    for node in nodes:  # a node carried up is listed at several levels: taken once
        if node.children is not None:
            levels.setdefault(node.level, {})[node.index] = node
    return [[levels[d][i] for i in sorted(levels[d])] for d in sorted(levels)]


def subtree(root: TreeNode) -> Iterator[TreeNode]:
    """Every node below `root`, `root` included."""
    stack = [root]
    while stack:
        node = stack.pop()
        yield node
        if node.children is not None:
            stack.extend(node.children)


def _fuse_checked(
    node: TreeNode,
    left: FusedDomain,
    right: FusedDomain,
    judge: Judge,
    embedder: Embedder,
    config: TreeConfig,
    tests: TestSet | None,
    known: dict[PlanKey, Plan],
    checked_with: dict[str, Any],
) -> Stored:
    """Fuse and check; on a failed check retry without operator merges, then without merges.

    Returns the fused domain, its record (without the content hash) and the plans found;
    `known`: the plans found below, reused where they still solve.
    """
    attempts = [
        ("full", config.fusion),
        ("no_operator_merges", replace(config.fusion, merge_operators=False)),
        ("no_merges", replace(config.fusion, merge_operators=False, merge_predicates=False)),
    ]
    failures: list[dict[str, Any]] = []
    # Named by the atomic domains below, not by the id: equal content wherever it comes from.
    name = f"node-{digest_of('leaves', *left.leaves, *right.leaves)}"
    ranges = dict.fromkeys(TAU_SETTINGS, TauRange())  # over every attempt made
    for label, fcfg in attempts:
        fused, report = fuse_pair(left, right, judge, embedder, fcfg, name)
        ranges = {k: r.meet(getattr(report, TAU_SETTINGS[k])) for k, r in ranges.items()}
        found: dict[PlanKey, Plan] = {}
        check: NodeCheck = check_node(fused, [left, right], tests, config.planner, known, found)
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
                "tau_ranges": {
                    k: r.to_json(getattr(config.fusion, TAU_SETTINGS[k])) for k, r in ranges.items()
                },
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
                "report": {
                    "merged_predicates": report.merged_predicates,
                    "merged_operators": report.merged_operators,
                },
            }
        )
    raise FusionError(
        f"node {node.folder_name}: cannot fuse {node.left} and {node.right} "
        f"consistently: {'; '.join(failures[-1]['problems'][:3])}"
    )


def _recheck(
    stored: Stored,
    node: TreeNode,
    children: Callable[[], list[FusedDomain]],
    config: TreeConfig,
    tests: TestSet | None,
    known: dict[PlanKey, Plan],
    wanted: dict[str, Any],
) -> tuple[Stored, str] | None:
    """A stored node as this run would make it, and whether it was rechecked; None: refuse.

    Its merges are this run's (same children's content, same merge settings) if this run's
    thresholds lie in its recorded ranges (every candidate list the same). Checked with
    other settings, it is what a fresh run makes only if its failed attempts failed the
    structural checks (which no check setting changes) and its own attempt passes the checks
    under this run's settings; then only the checks are re-run.
    """
    fd, record, node_plans = stored
    if not tau_admits(record, config.fusion):
        return None
    record = {**record, "left": node.left, "right": node.right}  # a child may have a new id
    if record["checked_with"] == wanted:
        return (fd, record, node_plans), REUSED
    if any(f["stage"] != "structure" for f in record["failed_attempts"]):
        return None
    found: dict[PlanKey, Plan] = {}
    check = check_node(fd, children(), tests, config.planner, known, found)
    if not check.ok:
        return None
    record = {**record, "checks": check.to_json(), "checked_with": wanted}
    return (fd, record, found), RECHECKED


def leaf_texts(atomics: Iterable[AtomicDomain]) -> list[str]:
    """Every predicate and operator text of these domains, sorted: the tree's one batch."""
    return sorted(
        {predicate_text(p) for a in atomics for p in a.domain.predicates.values()}
        | {operator_text(o) for a in atomics for o in a.domain.operators.values()}
    )


_Source = FusedDomain | tuple[Path, str]  # in memory, or (folder, id) of a node on disk


def _resolve(source: _Source) -> FusedDomain:
    """A child node's domain, read from its folder when it is not in memory."""
    if isinstance(source, FusedDomain):
        return source
    folder, ident = source
    stored = load_node(folder, ident)
    if stored is None:
        raise FusionError(f"node {folder}: changed on disk during the run")
    return stored[0]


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
class Frontier:
    """A finished node its parent will read: its domain (in memory or on disk), its content
    hash, a hash of the test problems below it, and the plans found for those."""

    source: _Source
    content: str
    tests_key: str
    plans: dict[PlanKey, Plan]


@dataclass
class _TreeRun:
    """The state of one process while it climbs (part of) the tree: the frontier's finished
    nodes, each dropped once its parent is done."""

    nodes_dir: Path
    judge: Judge
    embedder: Embedder
    config: TreeConfig
    tests: TestSet | None
    spool: _RecordSpool
    on_node: Callable[[TreeNode, str], None] | None
    frontier: dict[str, Frontier] = field(default_factory=dict)

    def add_leaf(self, node: TreeNode, atomic: AtomicDomain, plans: dict[PlanKey, Plan]) -> None:
        """A leaf: its domain, its content (its id already hashes its files), its tests."""
        own = (self.tests or {}).get(atomic.id)
        names = [name for name, _ in own.problems] if own is not None else []
        tests_key = digest_of("tests", atomic.digest, *names)
        self.frontier[node.id] = Frontier(leaf_of(atomic), node.id, tests_key, plans)

    def domain(self, ident: str) -> FusedDomain:
        """A frontier node's domain (read from disk when it is not in memory)."""
        return _resolve(self.frontier[ident].source)

    def climb(self, levels: list[list[TreeNode]]) -> None:
        """Fuse (or resume) these inner nodes, level by level, each level in index order."""
        merge = json.dumps(self.config.merge_settings(), sort_keys=True)
        for level in levels:
            for node in level:
                self.node(node, merge)

    def _resume(
        self, node: TreeNode, folder: Path, wanted: dict[str, Any], known: dict[PlanKey, Plan]
    ) -> tuple[Stored, str] | None:
        stored = load_node(folder, node.id)
        if stored is None:
            return None
        assert node.left is not None and node.right is not None
        left, right = node.left, node.right

        def children() -> list[FusedDomain]:
            return [self.domain(left), self.domain(right)]

        out = _recheck(stored, node, children, self.config, self.tests, known, wanted)
        if out is not None and (out[0][1], out[0][2]) != (stored[1], stored[2]):
            write_node_json(folder, *out[0])  # same domain, new checks or child ids
        return out

    def node(self, node: TreeNode, merge: str) -> None:
        """One inner node: from disk (as it is or rechecked), or fused here.

        Only a node fused here stays in memory; a node read from disk is read again from its
        folder if its parent is fused, so a resumed run holds no level in memory.
        """
        assert node.children is not None
        node.left, node.right = (c.id for c in node.children)
        lf, rf = self.frontier[node.left], self.frontier[node.right]
        node.id = node_id(lf.content, rf.content, merge)
        tests_key = digest_of("tests", lf.tests_key, rf.tests_key)
        wanted = check_settings(self.tests, self.config.planner, tests_key)
        known = {**lf.plans, **rf.plans}
        folder = self.nodes_dir / node.folder_name
        resumed = self._resume(node, folder, wanted, known)
        source: _Source = (folder, node.id)
        if resumed is not None:
            (_, record, found), status = resumed
        else:
            left, right = _resolve(lf.source), _resolve(rf.source)
            fused, record, found = _fuse_checked(
                node, left, right, self.judge, self.embedder, self.config, self.tests, known, wanted
            )
            record, status, source = save_node(folder, fused, record, found), COMPUTED, fused
        del self.frontier[node.left], self.frontier[node.right]  # needed no more
        self.frontier[node.id] = Frontier(source, record["content"], tests_key, found)
        self.spool.add(record)
        if self.on_node is not None:
            self.on_node(node, status)


class _Tally:
    """Nodes of this run by level and status; passes every node on to the caller."""

    def __init__(self, depth: int, on_node: Callable[[TreeNode, str], None] | None) -> None:
        self.by_level = [
            {"level": d, **dict.fromkeys(NODE_STATUSES, 0)} for d in range(1, depth + 1)
        ]
        self.on_node = on_node

    def add(self, node: TreeNode, status: str) -> None:
        """Count one finished inner node."""
        self.by_level[node.level - 1][status] += 1
        if self.on_node is not None:
            self.on_node(node, status)


Leaf = AtomicDomain | Path  # an atomic domain read already, or its folder


def leaf_name(leaf: Leaf) -> str:
    """A leaf's atomic domain id (a folder's name is the id of the domain in it)."""
    return leaf.id if isinstance(leaf, AtomicDomain) else leaf.name


def read_leaf(leaf: Leaf) -> AtomicDomain:
    """A leaf's atomic domain, read from its folder if need be."""
    return leaf if isinstance(leaf, AtomicDomain) else load_atomic(leaf)


def input_sizes(atomics: Iterable[AtomicDomain]) -> tuple[int, int]:
    """Predicates and operators of these atomic domains, in total."""
    sizes = [(len(a.domain.predicates), len(a.domain.operators)) for a in atomics]
    return sum(p for p, _ in sizes), sum(o for _, o in sizes)


def fuse_tree(
    atomics: Sequence[Leaf],
    out_dir: Path,
    judge: Judge,
    embedder: Embedder,
    config: TreeConfig,
    on_node: Callable[[TreeNode, str], None] | None = None,
    progress: ProgressCallback | None = None,
    workers: int = 1,
) -> TreeResult:
    """Fuse atomic domains (read already, or their folders) into one meta-domain in `out_dir`;
    resumes finished nodes.

    A node on disk with this run's id (same children's content, same merge settings) is
    reused; checked under other check settings (smoke test, planner, test problems), its
    checks are re-run first, and it is recomputed if that would change it. With `workers` > 1
    each worker process reads its own leaves and fuses whole subtrees (see
    `unidomain.fusion.subtrees`); the output is byte-identical to a run with one worker.
    `on_node(node, status)` is called after every inner node, `status` one of NODE_STATUSES.
    """
    from unidomain.fusion import subtrees  # it builds on this module

    if not atomics:
        raise InputError("nothing to fuse: no atomic domain given")
    out_dir.mkdir(parents=True, exist_ok=True)
    leaves: list[Leaf] = sorted(atomics, key=leaf_name)
    levels = plan_levels([TreeNode("", 0, i, atomic=leaf_name(x)) for i, x in enumerate(leaves)])
    split = subtrees.split(levels, workers)
    smoke = config.smoke_for(len(leaves))
    read: list[AtomicDomain] = []
    if smoke or split is None:  # this process needs every domain
        read = [read_leaf(leaf) for leaf in leaves]
        leaves = list(read)
        for node, atomic in zip(levels[0], read):
            node.id = leaf_id(atomic)
    tests: TestSet | None = None
    excluded: list[dict[str, Any]] = []
    leaf_plans: dict[str, dict[PlanKey, Plan]] = {}
    if smoke:
        tests, excluded = leaf_tests(read, leaf_plans, progress)
    spool = _RecordSpool(_fresh_folder(out_dir / SPOOL_DIR), "main")
    tally = _Tally(len(levels) - 1, on_node)
    run = _TreeRun(out_dir / NODES_DIR, judge, embedder, config, tests, spool, tally.add)
    if split is None:
        # One batch for every name the tree will meet: a model call per node is mostly overhead.
        embedder.embed(leaf_texts(read))
        for node, atomic in zip(levels[0], read):
            run.add_leaf(node, atomic, leaf_plans.pop(atomic.id, {}))
        sizes = input_sizes(read)
        above = [node for level in levels[1:] for node in level]
    else:
        sizes = subtrees.fuse_subtrees(run, levels, split, leaves, leaf_plans, progress)
        above = split.top
    run.climb(by_depth(above))
    inner = [n for level in by_depth(n for level in levels for n in level) for n in level]
    for node in inner:  # the nodes a worker fused got their ids from its reports
        assert node.children is not None
        node.left, node.right = (c.id for c in node.children)
    root = run.domain(levels[-1][0].id)
    _remove_stale(run.nodes_dir, {n.folder_name for n in inner})
    final = replace(root.domain, name=config.name)
    root = FusedDomain(final, root.meta, root.leaves, root.renames, root.used_sources)
    atomic_write_text(out_dir / "domain.pddl", write_domain(final))
    write_meta(out_dir / META_FILENAME, root.meta)
    head = _tree_json(levels, spool, config, sizes, root, smoke, excluded)
    spool.write_tree(out_dir / TREE_FILE, head)
    all_nodes = [n for level in levels for n in level]
    return TreeResult(
        root,
        list({n.id: n for n in all_nodes}.values()),
        tally.by_level,
        head["summary"],
        out_dir / TREE_FILE,
    )


def _remove_stale(nodes_dir: Path, wanted: set[str]) -> None:
    """Remove node folders of earlier runs with other inputs: they would mislead a reader."""
    if nodes_dir.is_dir():
        for stale in sorted(nodes_dir.iterdir()):
            if stale.name not in wanted and stale.is_dir():
                shutil.rmtree(stale)


def _tree_json(
    levels: list[list[TreeNode]],
    spool: _RecordSpool,
    config: TreeConfig,
    sizes: tuple[int, int],
    root: FusedDomain,
    smoke: bool,
    excluded: list[dict[str, Any]],
) -> dict[str, Any]:
    """tree.json without its "nodes" (the spool holds those); `sizes`: the inputs'
    predicates and operators."""
    c = spool.part.counts
    leaf_count = len(levels[0])
    summary = {
        "atomic_domains": leaf_count,
        "input_predicates": sizes[0],
        "input_operators": sizes[1],
        "predicates": len(root.domain.predicates),
        "operators": len(root.domain.operators),
        "predicate_questions": c["predicate_questions"],
        "predicate_merges": c["predicate_merges"],
        "operator_questions": c["operator_questions"],
        "operator_merges": c["operator_merges"],
        "certain_decisions": c["certain_decisions"],
        "decisions_by_judge": dict(sorted(spool.part.by_judge.items())),
        "rejected_unions": c["rejected_unions"],
        "fallback_nodes": c["fallback_nodes"],
        "smoke_test": smoke,
        "tests_excluded": excluded,
    }
    leaves = [{"id": n.id, "atomic": n.atomic} for n in levels[0]]
    return {
        "config": {
            **config.fingerprint(leaf_count),
            "smoke_test": smoke,
            "planner": config.planner,
            "name": config.name,
        },
        "leaves": leaves,
        "levels": [[n.id for n in level] for level in levels],
        "root": levels[-1][0].id,
        "summary": summary,
    }
