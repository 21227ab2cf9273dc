"""Resumed fusion runs after a change: exactly the changed nodes are recomputed or rechecked,
the others reused, and the output is byte-identical to a fresh run with the new setting."""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path

import pytest
from fusion_testutil import SHIPPED_ATOMIC, atomic

from unidomain.domains.atomic import AtomicDomain
from unidomain.embeddings import HashEmbedder
from unidomain.fusion import tree
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.tree import TreeConfig, TreeResult, fuse_tree
from unidomain.fusion.verify import NodeCheck
from unidomain.planner import DEFAULT_OPTIMAL

PICK = """(define (domain d{i}) (:requirements :strips)
  (:predicates (holding ?o) (hand_free) (on_table ?o){extra})
  (:action pick_up{i} :parameters (?o) :precondition (and (hand_free) (on_table ?o))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o)))))"""
PLACE = """(define (domain d{i}) (:requirements :strips)
  (:predicates (holding ?o) (hand_free) (on_rack ?o){extra})
  (:action put_on_rack{i} :parameters (?o) :precondition (holding ?o)
    :effect (and (on_rack ?o) (hand_free) (not (holding ?o)))))"""
PICK_TEST = """(define (problem p) (:domain d{i}) (:objects b{n})
  (:init (hand_free) (on_table b{n})) (:goal (holding b{n})))"""
PLACE_TEST = """(define (problem p) (:domain d{i}) (:objects b{n})
  (:init (holding b{n})) (:goal (and (on_rack b{n}) (hand_free))))"""


def _atomic(i: int, extra: str = "", n: int = 0) -> AtomicDomain:
    """Domain i: pick-ups for even i, put-downs for odd i, each with one test problem."""
    dom, test = (PICK, PICK_TEST) if i % 2 == 0 else (PLACE, PLACE_TEST)
    return atomic(f"a{i}", dom.format(i=i, extra=extra), [test.format(i=i, n=n)])


def _atomics(count: int) -> list[AtomicDomain]:
    return [_atomic(i) for i in range(count)]


def _files(root: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()
    }


def _cfg(**changes: object) -> TreeConfig:
    return replace(TreeConfig(embedder=HashEmbedder().model_id, smoke_test=False), **changes)


def _fuse(
    atomics: list[AtomicDomain], out: Path, cfg: TreeConfig, workers: int = 1
) -> tuple[TreeResult, dict[tuple[int, int], str]]:
    """Fuse; returns the result and each inner node's status by (level, index)."""
    statuses: dict[tuple[int, int], str] = {}

    def seen(node: tree.TreeNode, status: str) -> None:
        statuses[(node.level, node.index)] = status

    res = fuse_tree(atomics, out, StructuralJudge(), HashEmbedder(), cfg, seen, workers=workers)
    return res, statuses


def _fresh(atomics: list[AtomicDomain], tmp: Path, cfg: TreeConfig) -> dict[str, bytes]:
    out = tmp / "fresh"
    shutil.rmtree(out, ignore_errors=True)
    res, statuses = _fuse(atomics, out, cfg)
    assert set(statuses.values()) == {"computed"} and res.resumed == 0
    return _files(out)


def test_smoke_and_planner_changes_recheck_every_node_and_recompute_none(tmp_path: Path) -> None:
    atomics, out = _atomics(5), tmp_path / "run"
    first, _ = _fuse(atomics, out, _cfg())
    assert first.computed == 4 and first.by_level[0] == {
        "level": 1,
        "computed": 2,
        "rechecked": 0,
        "reused": 0,
    }
    for cfg in (_cfg(smoke_test=True), _cfg(smoke_test=True, planner=DEFAULT_OPTIMAL), _cfg()):
        res, statuses = _fuse(atomics, out, cfg)
        assert res.computed == 0 and res.rechecked == 4 and res.reused == 0, cfg
        assert set(statuses) == {(1, 0), (1, 1), (2, 0), (3, 0)}
        assert _files(out) == _fresh(atomics, tmp_path, cfg), cfg
    again, statuses = _fuse(atomics, out, _cfg())  # nothing changed: every node as it was
    assert set(statuses.values()) == {"reused"} and again.reused == 4


def test_changing_the_planner_without_the_smoke_test_changes_nothing(tmp_path: Path) -> None:
    atomics, out = _atomics(4), tmp_path / "run"
    _fuse(atomics, out, _cfg())
    res, _ = _fuse(atomics, out, _cfg(planner=DEFAULT_OPTIMAL))
    assert res.reused == 3 and res.computed == res.rechecked == 0


def _fail_operator_merges(monkeypatch: pytest.MonkeyPatch) -> None:
    """A smoke test that fails every node whose operators were merged (a planner stand-in)."""
    real = tree.check_node

    def check(fused, children, tests, *args, **kwargs) -> NodeCheck:  # type: ignore[no-untyped-def]
        out: NodeCheck = real(fused, children, tests, *args, **kwargs)
        merged = len(fused.domain.operators) < sum(len(c.domain.operators) for c in children)
        if tests is not None and out.ok and merged:
            out.problems.append("test no longer solves: operators were merged")
        return out

    monkeypatch.setattr(tree, "check_node", check)


def test_a_failing_recheck_recomputes_the_node_and_everything_above_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    _fail_operator_merges(monkeypatch)
    # a0+a1 (pick, put) share no operator; a2+a3 neither; a4 carried up; level 2 merges the
    # two pick-ups and the two put-downs, so only (2, 0) fails the smoke test.
    atomics, out = _atomics(5), tmp_path / "run"
    _fuse(atomics, out, _cfg())
    res, statuses = _fuse(atomics, out, _cfg(smoke_test=True))
    assert statuses == {(1, 0): "rechecked", (1, 1): "rechecked", (2, 0): "computed"} | {
        (3, 0): "computed"  # its child's content changed: a new id
    }
    assert res.tree["nodes"][2]["mode"] == "no_operator_merges"
    assert res.tree["nodes"][2]["failed_attempts"][0]["stage"] == "smoke"
    assert _files(out) == _fresh(atomics, tmp_path, _cfg(smoke_test=True))
    # Back without the smoke test: (2, 0) failed only the smoke test, so it is refused again.
    res, statuses = _fuse(atomics, out, _cfg())
    assert statuses == {(1, 0): "rechecked", (1, 1): "rechecked", (2, 0): "computed"} | {
        (3, 0): "computed"
    }
    assert res.tree["nodes"][2]["mode"] == "full"
    assert _files(out) == _fresh(atomics, tmp_path, _cfg())


def test_a_changed_atomic_domain_recomputes_only_its_path_to_the_root(tmp_path: Path) -> None:
    atomics, out = _atomics(8), tmp_path / "run"
    first, _ = _fuse(atomics, out, _cfg())
    atomics[5] = _atomic(5, extra=" (on_floor ?o)")
    res, statuses = _fuse(atomics, out, _cfg(), workers=2)
    path = {(1, 2), (2, 1), (3, 0)}  # leaf 5's ancestors
    assert {k for k, v in statuses.items() if v == "computed"} == path
    assert {k for k, v in statuses.items() if v == "reused"} == {(1, 0), (1, 1), (1, 3), (2, 0)}
    assert [lv["computed"] for lv in res.by_level] == [1, 1, 1]
    assert [lv["reused"] for lv in res.by_level] == [3, 1, 0]
    assert "on_floor" in res.root.domain.predicates
    kept = {n.id for n in first.nodes} & {n.id for n in res.nodes if n.left}
    assert len(kept) == 4
    assert _files(out) == _fresh(atomics, tmp_path, _cfg())


def test_an_edited_test_problem_recomputes_one_node_and_reuses_its_equal_content(
    tmp_path: Path,
) -> None:
    atomics, out = _atomics(8), tmp_path / "run"
    _fuse(atomics, out, _cfg())
    atomics[2] = _atomic(2, n=7)  # same domain, another test problem: a new leaf id
    res, statuses = _fuse(atomics, out, _cfg())
    # The parent of leaf 2 gets a new id but the same content, so every node above is reused
    # (its record now names the new child).
    assert statuses == {
        (1, 0): "reused",
        (1, 1): "computed",
        (1, 2): "reused",
        (1, 3): "reused",
        (2, 0): "reused",
        (2, 1): "reused",
        (3, 0): "reused",
    }
    assert res.computed == 1 and res.reused == 6
    assert _files(out) == _fresh(atomics, tmp_path, _cfg())
    # With the smoke test the test problems below a node are part of its checks: the same
    # edit then recomputes that one node and rechecks its ancestors.
    smoke = _cfg(smoke_test=True)
    _fuse(_atomics(8), out, smoke)
    _, statuses = _fuse(atomics, out, smoke)
    assert {k for k, v in statuses.items() if v != "reused"} == {(1, 1), (2, 0), (3, 0)}
    assert statuses[(1, 1)] == "computed" and statuses[(2, 0)] == statuses[(3, 0)] == "rechecked"
    assert _files(out) == _fresh(atomics, tmp_path, smoke)


def test_an_upgrade_recomputes_every_node(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    atomics, out = _atomics(5), tmp_path / "run"
    first, _ = _fuse(atomics, out, _cfg())
    monkeypatch.setattr(tree, "__version__", "999.0")
    res, statuses = _fuse(atomics, out, _cfg())
    assert set(statuses.values()) == {"computed"} and res.computed == 4
    assert {n.id for n in first.nodes if n.left}.isdisjoint(n.id for n in res.nodes)
    assert _files(out) == _fresh(atomics, tmp_path, _cfg())  # old nodes removed


def test_a_hand_edited_node_is_recomputed(tmp_path: Path) -> None:
    atomics, out = _atomics(4), tmp_path / "run"
    _fuse(atomics, out, _cfg())
    want = _files(out)
    first, second = sorted((out / "nodes").iterdir())[:2]
    node = first / "domain.pddl"
    node.write_text(node.read_text().replace("hand_free", "hand_frei"))
    record = json.loads((second / "node.json").read_text())
    del record["checked_with"]  # a node.json of another shape
    (second / "node.json").write_text(json.dumps(record))
    _, statuses = _fuse(atomics, out, _cfg())
    assert statuses == {(1, 0): "computed", (1, 1): "computed", (2, 0): "reused"}
    assert _files(out) == want


def test_fuse_summary_reports_nodes_by_level(tmp_path: Path) -> None:
    from unidomain.fusion.run import FuseConfig, run_fusion

    inputs = sorted(p for p in SHIPPED_ATOMIC.iterdir() if p.is_dir())[:3]
    cfg = FuseConfig(embedder="hash", png=False, smoke_test=False)
    first = run_fusion(inputs, tmp_path, cfg).summary
    assert first["nodes_computed"] == 2 and first["nodes_resumed"] == 0
    second = run_fusion(inputs, tmp_path, replace(cfg, smoke_test=True)).summary
    assert (second["nodes_computed"], second["nodes_rechecked"], second["nodes_resumed"]) == (
        0,
        2,
        2,
    )
    assert second["nodes_by_level"] == [
        {"level": 1, "computed": 0, "rechecked": 1, "reused": 0},
        {"level": 2, "computed": 0, "rechecked": 1, "reused": 0},
    ]
