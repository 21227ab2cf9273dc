"""Subtree-per-worker fusion: each worker process reads its own leaves and fuses whole subtrees.

The leaves are cut into one contiguous range per worker, at multiples of a power of two, so that
the cuts follow the tree's pairing and few nodes straddle them. A worker reads the atomic
domains of its range, fuses the largest subtrees inside it level by level with the same
per-node code as a one-process run (resume from disk, checks, content hashes), and sends back
only their roots; the main process fuses the few nodes above. Every leaf text is embedded in
the main process in one batch, as a one-process run does, and a worker asks the main process
for any other text, so no worker loads a model and the output is byte-identical to one process.
"""

from __future__ import annotations

import itertools
import multiprocessing
import sys
import traceback
from bisect import bisect_right
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from unidomain.console import ProgressCallback
from unidomain.errors import UnidomainError
from unidomain.fusion.judges import Judge
from unidomain.fusion.nodes import leaf_id
from unidomain.fusion.tree import (
    Frontier,
    FusionError,
    Leaf,
    SpoolPart,
    TreeConfig,
    TreeNode,
    _RecordSpool,
    _TreeRun,
    by_depth,
    input_sizes,
    leaf_name,
    leaf_texts,
    read_leaf,
    subtree,
)
from unidomain.fusion.verify import PlanKey, TestSet
from unidomain.pddl.model import Plan
from unidomain.processes import GRACE_S, Interrupted, forward_signals


class WorkerError(RuntimeError):
    """A worker process failed on a bug (not on its input); the message has its traceback."""


CUTS_PER_WORKER = 8  # cuts land on multiples of a power of two at most 1/8 of a worker's share


@dataclass
class Split:
    """Which subtrees each worker fuses, and the inner nodes above them (the main process's)."""

    ranges: list[tuple[int, int]]  # per worker: its leaves (positions in leaf order)
    units: list[list[TreeNode]]  # per worker: the roots of its subtrees, in leaf order
    top: list[TreeNode]


def worker_ranges(leaves: int, workers: int) -> list[tuple[int, int]]:
    """Contiguous leaf ranges, one per worker (fewer for tiny trees), cut at multiples of the
    largest power of two that still leaves CUTS_PER_WORKER of them to every worker's share."""
    step = 1
    while leaves // (2 * step) >= CUTS_PER_WORKER * workers:
        step *= 2
    cuts = {min(leaves, round(leaves * w / workers / step) * step) for w in range(1, workers)}
    bounds = sorted(cuts | {0, leaves})
    return [(lo, hi) for lo, hi in itertools.pairwise(bounds) if lo < hi]


def _span(node: TreeNode) -> tuple[int, int]:
    """The positions of the leaves below `node`."""
    first = last = node
    while first.children is not None:
        first = first.children[0]
    while last.children is not None:
        last = last.children[1]
    return first.index, last.index + 1


def split(levels: list[list[TreeNode]], workers: int) -> Split | None:
    """The work of `workers` processes on this tree; None: one process does it all."""
    ranges = worker_ranges(len(levels[0]), workers) if workers > 1 else []
    if len(ranges) < 2:
        return None
    starts = [lo for lo, _ in ranges]
    units: list[list[TreeNode]] = [[] for _ in ranges]
    top: list[TreeNode] = []
    stack = [levels[-1][0]]
    while stack:  # depth first, left first: every worker's units come in leaf order
        node = stack.pop()
        lo, hi = _span(node)
        owner = bisect_right(starts, lo) - 1
        if hi <= ranges[owner][1]:
            units[owner].append(node)
        else:
            assert node.children is not None  # a leaf is inside its range
            top.append(node)
            stack.extend(reversed(node.children))
    return Split(ranges, units, top)


@dataclass
class _Job:
    """What one worker is given: its subtrees, its leaves and this run's settings."""

    number: int
    units: list[TreeNode]
    leaves: list[Leaf]  # in leaf order
    nodes_dir: Path
    spool_dir: Path
    judge: Judge
    config: TreeConfig
    tests: TestSet | None
    plans: dict[str, dict[PlanKey, Plan]]  # leaf plans of the smoke test, by atomic id


@dataclass
class _AskingEmbedder:
    """A worker's embedder: the main process's vectors, and for a text it has none for, the
    main process is asked (the same numbers as there, no model loaded here)."""

    model_id: str
    vectors: dict[str, np.ndarray]
    dim: int
    conn: Connection

    def embed(self, texts: Sequence[str]) -> np.ndarray:
        """One row per text."""
        missing = sorted({t for t in texts if t not in self.vectors})
        if missing:
            self.conn.send(("embed", missing))
            self.vectors.update(zip(missing, self.conn.recv()))
        if not texts:
            return np.zeros((0, self.dim), dtype=np.float32)
        return np.stack([self.vectors[t] for t in texts])


def _shipped(unit: TreeNode, entry: Frontier, nodes_dir: Path) -> Frontier:
    """A subtree root as the main process gets it: an inner node by its folder (it is saved
    there), a leaf as it is."""
    if unit.children is None or isinstance(entry.source, tuple):
        return entry
    return replace(entry, source=(nodes_dir / unit.folder_name, unit.id))


def _work(job: _Job, conn: Connection) -> None:
    """A worker: read the leaves, report their ids and texts, get the vectors, fuse, report."""
    atomics = [read_leaf(leaf) for leaf in job.leaves]
    texts = leaf_texts(atomics)
    conn.send(("loaded", {a.id: leaf_id(a) for a in atomics}, texts, input_sizes(atomics)))
    model_id, rows = conn.recv()
    embedder = _AskingEmbedder(model_id, dict(zip(texts, rows)), int(rows.shape[1]), conn)

    def notify(node: TreeNode, status: str) -> None:
        conn.send(("node", node.level, node.index, node.id, status))

    spool = _RecordSpool(job.spool_dir, f"w{job.number}")
    run = _TreeRun(job.nodes_dir, job.judge, embedder, job.config, job.tests, spool, notify)
    by_name = {a.id: a for a in atomics}
    nodes = [node for unit in job.units for node in subtree(unit)]
    for node in nodes:
        if node.atomic is not None:
            node.id = leaf_id(by_name[node.atomic])
            run.add_leaf(node, by_name[node.atomic], job.plans.get(node.atomic, {}))
    del atomics, by_name
    run.climb(by_depth(nodes))
    spool.close()
    roots = [
        (u.level, u.index, u.id, _shipped(u, run.frontier[u.id], job.nodes_dir)) for u in job.units
    ]
    conn.send(("done", roots, spool.part))


def worker_main(job: _Job, conn: Connection) -> None:
    """A worker process's entry point: errors go to the main process, a signal ends it."""
    try:
        with forward_signals():  # SIGTERM: planner runs of the smoke test are stopped too
            _work(job, conn)
    except KeyboardInterrupt as exc:  # Interrupted too: the main process stops us
        sys.exit(exc.exit_code if isinstance(exc, Interrupted) else 130)
    except (BrokenPipeError, EOFError, ConnectionResetError):
        sys.exit(1)  # the main process is gone
    except BaseException as exc:
        text = traceback.format_exc()
        try:
            conn.send(("error", exc, text))
        except Exception:  # an exception that cannot be pickled: its traceback
            conn.send(("error", None, text))
        sys.exit(1)


@dataclass
class _Worker:
    """One worker process, its end of the pipe and what it has reported."""

    job: _Job
    process: BaseProcess
    conn: Connection
    texts: list[str] = field(default_factory=list)
    done: bool = False

    def name(self, ranges: list[tuple[int, int]]) -> str:
        """`fusion worker 1 (leaves 0-4999)`."""
        lo, hi = ranges[self.job.number]
        return f"fusion worker {self.job.number} (leaves {lo}-{hi - 1})"


class _Workers:
    """The worker processes of one run: started, listened to, stopped on every way out."""

    def __init__(self, jobs: list[_Job], ranges: list[tuple[int, int]]) -> None:
        self.ranges = ranges
        self.all: list[_Worker] = []
        ctx = multiprocessing.get_context("spawn")  # nothing inherited from the main process
        for job in jobs:
            mine, theirs = ctx.Pipe()
            proc = ctx.Process(target=worker_main, args=(job, theirs), daemon=True)
            proc.start()
            theirs.close()
            self.all.append(_Worker(job, proc, mine))

    def messages(self) -> Iterator[tuple[_Worker, tuple[Any, ...]]]:
        """Messages as they arrive, until every worker is done; a worker that ends without
        being done raises (its error, or how it ended)."""
        while not all(w.done for w in self.all):
            live = [w for w in self.all if not w.done]
            ready = wait([w.conn for w in live] + [w.process.sentinel for w in live])
            for w in live:
                while not w.done and w.conn in ready and w.conn.poll():
                    yield w, self._receive(w)
                if not w.done and w.process.sentinel in ready and not w.conn.poll():
                    self._ended(w)

    def _receive(self, w: _Worker) -> tuple[Any, ...]:
        try:
            msg: tuple[Any, ...] = w.conn.recv()
        except (EOFError, OSError):
            self._ended(w)
        except Exception as exc:  # e.g. an exception class that cannot be rebuilt here
            raise WorkerError(f"{w.name(self.ranges)} sent what cannot be read: {exc}") from exc
        if msg[0] == "error":
            self._raise(w, msg[1], msg[2])
        return msg

    def _ended(self, w: _Worker) -> NoReturn:
        w.process.join(GRACE_S)
        code = w.process.exitcode
        if code in (130, 143):
            raise Interrupted(code - 128)
        how = f"was killed by signal {-code}" if code is not None and code < 0 else f"exited {code}"
        raise FusionError(f"{w.name(self.ranges)} {how} before it was done")

    def _raise(self, w: _Worker, exc: BaseException | None, text: str) -> NoReturn:
        if isinstance(exc, UnidomainError):
            raise exc  # a bad input or a node that cannot be fused: its own message says it
        what = "" if exc is None else f": {type(exc).__name__}: {exc}"
        raise WorkerError(f"{w.name(self.ranges)} failed{what}\n{text}")

    def stop(self) -> None:
        """Every worker ended: a done one exits by itself; the others get SIGTERM, then
        SIGKILL after GRACE_S."""
        for w in self.all:
            if w.done:
                w.process.join(GRACE_S)
            if w.process.is_alive():
                w.process.terminate()
        for w in self.all:
            w.process.join(GRACE_S)
            if w.process.is_alive():
                w.process.kill()
                w.process.join()
            w.conn.close()


@dataclass
class _Gather:
    """The main process's side of the conversation: leaf ids, vectors, nodes, subtree roots."""

    run: _TreeRun
    workers: _Workers
    nodes: dict[tuple[int, int], TreeNode]  # every node of the subtrees, by (level, index)
    leaves: dict[str, TreeNode]  # leaves by atomic id
    progress: ProgressCallback | None
    loaded: int = 0  # workers that have read their leaves
    read: int = 0  # leaves they read
    sizes: tuple[int, int] = (0, 0)

    def handle(self, w: _Worker, msg: tuple[Any, ...]) -> None:
        """One message from a worker."""
        kind = msg[0]
        if kind == "node":
            _, level, index, ident, status = msg
            node = self.nodes[(level, index)]
            node.id = ident
            assert self.run.on_node is not None
            self.run.on_node(node, status)
        elif kind == "embed":
            w.conn.send(self.run.embedder.embed(msg[1]))
        elif kind == "loaded":
            self._loaded(w, *msg[1:])
        elif kind == "done":
            self._done(w, msg[1], msg[2])

    def _loaded(
        self, w: _Worker, ids: dict[str, str], texts: list[str], sizes: tuple[int, int]
    ) -> None:
        for name, ident in ids.items():
            self.leaves[name].id = ident
        w.texts = texts
        self.sizes = (self.sizes[0] + sizes[0], self.sizes[1] + sizes[1])
        self.loaded += 1
        self.read += len(w.job.leaves)
        if self.progress is not None:
            self.progress("reading atomic domains", self.read, len(self.leaves))
        if self.loaded == len(self.workers.all):
            self._send_vectors()

    def _send_vectors(self) -> None:
        """Every leaf text in one batch, as a one-process run embeds them; each worker its own."""
        embedder = self.run.embedder
        texts = sorted({t for w in self.workers.all for t in w.texts})
        rows = dict(zip(texts, embedder.embed(texts)))
        dim = next(iter(rows.values())).shape[0] if rows else 0
        for w in self.workers.all:
            mine = np.stack([rows[t] for t in w.texts]) if w.texts else np.zeros((0, dim))
            w.conn.send((embedder.model_id, mine))

    def _done(
        self, w: _Worker, roots: list[tuple[int, int, str, Frontier]], part: SpoolPart
    ) -> None:
        for level, index, ident, entry in roots:
            self.nodes[(level, index)].id = ident
            self.run.frontier[ident] = entry
        self.run.spool.absorb(part)
        w.done = True


def fuse_subtrees(
    run: _TreeRun,
    levels: list[list[TreeNode]],
    plan: Split,
    leaves: list[Leaf],
    leaf_plans: dict[str, dict[PlanKey, Plan]],
    progress: ProgressCallback | None,
) -> tuple[int, int]:
    """Fuse every worker's subtrees in its own process; their roots join `run`'s frontier.

    Returns the inputs' predicates and operators in total.
    """
    jobs = []
    for number, ((lo, hi), units) in enumerate(zip(plan.ranges, plan.units)):
        mine = leaves[lo:hi]
        names = [leaf_name(leaf) for leaf in mine]
        tests = None if run.tests is None else {n: run.tests[n] for n in names if n in run.tests}
        plans = {n: leaf_plans[n] for n in names if n in leaf_plans}
        folder = run.spool.folder
        jobs.append(
            _Job(number, units, mine, run.nodes_dir, folder, run.judge, run.config, tests, plans)
        )
    nodes = {(n.level, n.index): n for units in plan.units for u in units for n in subtree(u)}
    by_name = {n.atomic: n for n in levels[0] if n.atomic is not None}
    if progress is not None:
        progress("reading atomic domains", 0, len(leaves))
    workers = _Workers(jobs, plan.ranges)
    try:
        gather = _Gather(run, workers, nodes, by_name, progress)
        for w, msg in workers.messages():
            gather.handle(w, msg)
    finally:
        workers.stop()
    return gather.sizes
