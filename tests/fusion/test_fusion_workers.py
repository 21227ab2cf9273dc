"""Subtree-per-worker fusion: byte-identical to one process for any worker count, resumable
after a crash or a signal, and a worker's failure is an error in the main process, not a hang."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from fusion_testutil import domain, problem

from unidomain.domains import write_domain_folder
from unidomain.domains.atomic import default_meta
from unidomain.embeddings import HashEmbedder
from unidomain.errors import InputError
from unidomain.fusion import subtrees
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.tree import (
    FusionError,
    TreeConfig,
    TreeNode,
    TreeResult,
    fuse_tree,
    plan_levels,
)

# Spellings of one concept each; domain i picks one of each by i, so merges are needed.
HAND = ["hand_free", "handempty", "gripper_empty"]
HOLD = ["holding", "grasping", "in_hand"]
PLACES = ["table", "rack", "shelf", "tray"]
PICK = """(define (domain d{i}) (:requirements :strips)
  (:predicates ({hold} ?o) ({hand}) (on_{place} ?o))
  (:action pick_{place}{i} :parameters (?o) :precondition (and ({hand}) (on_{place} ?o))
    :effect (and ({hold} ?o) (not ({hand})) (not (on_{place} ?o)))))"""
PLACE = """(define (domain d{i}) (:requirements :strips)
  (:predicates ({hold} ?o) ({hand}) (on_{place} ?o))
  (:action put_{place}{i} :parameters (?o) :precondition ({hold} ?o)
    :effect (and (on_{place} ?o) ({hand}) (not ({hold} ?o)))))"""
PICK_TEST = """(define (problem p) (:domain d{i}) (:objects b)
  (:init ({hand}) (on_{place} b)) (:goal ({hold} b)))"""


def _write_inputs(folder: Path, count: int, tests: bool = False) -> list[Path]:
    """`count` atomic domain folders (pick-ups and put-downs in varied spellings)."""
    paths = []
    for i in range(count):
        words = {
            "i": i,
            "hand": HAND[i % 3],
            "hold": HOLD[(i // 3) % 3],
            "place": PLACES[(i // 2) % len(PLACES)],
        }
        dom = domain((PICK if i % 2 == 0 else PLACE).format(**words))
        probs = [("t0.pddl", problem(PICK_TEST.format(**words)))] if tests and i % 2 == 0 else []
        path = folder / f"a{i:04d}"
        write_domain_folder(path, dom, default_meta(path.name, dom), tests=probs)
        paths.append(path)
    return paths


def _files(root: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()
    }


def _cfg(smoke: bool = False) -> TreeConfig:
    return TreeConfig(embedder=HashEmbedder().model_id, smoke_test=smoke)


def _fuse(
    paths: list[Path], out: Path, workers: int, smoke: bool = False, judge: Any = None
) -> tuple[TreeResult, dict[tuple[int, int], str]]:
    """Fuse from folders; the result and every inner node's status by (level, index)."""
    seen: dict[tuple[int, int], str] = {}

    def on_node(node: TreeNode, status: str) -> None:
        assert (node.level, node.index) not in seen
        seen[(node.level, node.index)] = status

    res = fuse_tree(
        list(paths),
        out,
        judge or StructuralJudge(),
        HashEmbedder(),
        _cfg(smoke),
        on_node,
        workers=workers,
    )
    return res, seen


def _within(seconds: float, work: Callable[[], object]) -> BaseException | None:
    """Run `work` in a thread; the exception it raised (None: none). Fails on a hang."""
    caught: list[BaseException] = []

    def target() -> None:
        try:
            work()
        except BaseException as exc:
            caught.append(exc)

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(seconds)
    assert not thread.is_alive(), f"still running after {seconds} s"
    return caught[0] if caught else None


def test_the_split_follows_the_pairing_and_covers_every_leaf() -> None:
    for leaves in (2, 3, 7, 13, 100, 1000, 10000):
        for workers in (2, 3, 4):
            levels = plan_levels([TreeNode(f"l{i}", 0, i, atomic=f"a{i}") for i in range(leaves)])
            plan = subtrees.split(levels, workers)
            assert plan is not None
            below: list[int] = []
            for (lo, hi), units in zip(plan.ranges, plan.units):
                for unit in units:
                    first, last = subtrees._span(unit)
                    assert lo <= first < last <= hi
                    below.extend(range(first, last))
            assert below == list(range(leaves))  # every leaf once, in order
            sizes = [hi - lo for lo, hi in plan.ranges]
            if leaves >= 100:
                assert len(sizes) == workers and max(sizes) <= 1.2 * leaves / workers
                assert len(plan.top) <= 6 * workers  # few nodes are left to the main process


def test_one_two_and_three_workers_write_the_same_bytes_on_an_odd_tree(tmp_path: Path) -> None:
    paths = _write_inputs(tmp_path / "in", 13)
    one, seen_one = _fuse(paths, tmp_path / "w1", 1)
    want = _files(tmp_path / "w1")
    assert one.computed == 12 and set(seen_one.values()) == {"computed"}
    assert any(name.startswith("nodes/") for name in want)
    for workers in (2, 3):
        out = tmp_path / f"w{workers}"
        res, seen = _fuse(paths, out, workers)
        assert seen == seen_one and res.by_level == one.by_level
        assert _files(out) == want, workers
    # A rerun with workers reuses every node and changes no byte.
    again, seen = _fuse(paths, tmp_path / "w3", 3)
    assert set(seen.values()) == {"reused"} and again.reused == 12 and again.computed == 0
    assert _files(tmp_path / "w3") == want


def test_workers_with_the_smoke_test_write_the_same_bytes(tmp_path: Path) -> None:
    paths = _write_inputs(tmp_path / "in", 6, tests=True)
    _fuse(paths, tmp_path / "w1", 1, smoke=True)
    res, _ = _fuse(paths, tmp_path / "w2", 2, smoke=True)
    assert res.summary["smoke_test"] and res.computed == 5
    assert _files(tmp_path / "w2") == _files(tmp_path / "w1")


class _BrokenJudge(StructuralJudge):
    """A judge that fails on its first question (in whichever process asks it)."""

    def judge_predicates(self, *_args: Any, **_kwargs: Any) -> Any:
        raise RuntimeError("the judge broke")


class _DyingJudge(StructuralJudge):
    """A judge whose process dies on its first question, as if killed."""

    def judge_predicates(self, *_args: Any, **_kwargs: Any) -> Any:
        os.kill(os.getpid(), signal.SIGKILL)


def test_a_worker_error_is_raised_in_the_main_process(tmp_path: Path) -> None:
    paths = _write_inputs(tmp_path / "in", 8)
    broken = paths[6] / "domain.pddl"
    broken.write_text("(define (domain oops) (:predicates (p ?x)")
    exc = _within(60, lambda: _fuse(paths, tmp_path / "bad-input", 2))
    assert isinstance(exc, InputError) and str(broken) in str(exc)  # a worker read it

    paths = _write_inputs(tmp_path / "in", 8)
    exc = _within(60, lambda: _fuse(paths, tmp_path / "bug", 2, judge=_BrokenJudge()))
    assert isinstance(exc, subtrees.WorkerError)
    assert "fusion worker" in str(exc) and "RuntimeError: the judge broke" in str(exc)

    exc = _within(60, lambda: _fuse(paths, tmp_path / "killed", 2, judge=_DyingJudge()))
    assert isinstance(exc, FusionError) and "killed by signal 9" in str(exc)


def _cli(inputs: Path, out: Path, workers: int, marker: Path) -> subprocess.Popen[str]:
    args = [sys.executable, "-m", "unidomain", "fuse", str(inputs), "-o", str(out)]
    args += ["--workers", str(workers), "--embedder", "hash", "--no-png", "--json", "-q"]
    env = {**os.environ, "UNIDOMAIN_TEST_MARKER": str(marker)}
    return subprocess.Popen(
        args, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def _marked(marker: Path) -> list[int]:
    """Live processes started with this marker in their environment (the run and its workers)."""
    found = []
    needle = f"UNIDOMAIN_TEST_MARKER={marker}\0".encode()
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and needle in (entry / "environ").read_bytes():
                stat = (entry / "stat").read_text()
                if stat.rsplit(")", 1)[1].split()[0] != "Z":
                    found.append(int(entry.name))
        except OSError:
            continue
    return found


def _stop_midway(inputs: Path, out: Path, marker: Path, sig: int) -> tuple[int, str]:
    """Start a 2-worker run and send `sig` once some nodes are finished, before the end."""
    proc = _cli(inputs, out, 2, marker)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(list(out.glob("nodes/*/node.json"))) < 20:
        time.sleep(0.01)
    assert proc.poll() is None, "the run ended before it could be stopped"
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    deadline = time.monotonic() + 15
    while _marked(marker) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert _marked(marker) == []  # no worker outlives the run
    return proc.returncode, err


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGKILL, -9), (signal.SIGTERM, 143)])
def test_a_run_stopped_midway_resumes_with_workers(tmp_path: Path, sig: int, code: int) -> None:
    paths = _write_inputs(tmp_path / "in", 240)
    marker, out = tmp_path / "marker", tmp_path / "out"
    returncode, err = _stop_midway(tmp_path / "in", out, marker, sig)
    assert returncode == code, err
    if sig == signal.SIGTERM:
        assert "interrupted by SIGTERM" in err and "Traceback" not in err
    finished = len(list(out.glob("nodes/*/node.json")))
    assert 20 <= finished < 239 and not (out / "tree.json").exists()
    resumed = _cli(tmp_path / "in", out, 2, marker)
    text, err = resumed.communicate(timeout=120)
    assert resumed.returncode == 0, err
    summary = json.loads(text)
    assert summary["nodes_resumed"] >= finished - 2  # a node being written may be redone
    assert summary["nodes_computed"] == 239 - summary["nodes_resumed"] > 0
    _fuse(paths, tmp_path / "fresh", 1)
    assert _files(out) == _files(tmp_path / "fresh")
