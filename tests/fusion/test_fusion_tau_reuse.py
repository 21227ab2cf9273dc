"""Similarity thresholds are not in node ids: a node records the τ ranges under which its
candidate pairs stay the same, a rerun under another τ reuses the nodes whose ranges hold it
and recomputes the others, and the output is byte-identical to a fresh run with the new τ."""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fusion_testutil import SHIPPED_ATOMIC
from hypothesis import given, settings
from hypothesis import strategies as st

from unidomain.domains.atomic import AtomicDomain, load_all
from unidomain.embeddings import HashEmbedder
from unidomain.fusion import nodes, tree
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.predicates import (
    STORED_DIGITS,
    Candidate,
    TauRange,
    candidate_pairs,
)
from unidomain.fusion.report import FusionConfig, NodeReport
from unidomain.fusion.tree import TreeConfig, TreeResult, fuse_tree
from unidomain.fusion.verify import NodeCheck

Pos = tuple[int, int]
SHIPPED = sorted(p for p in SHIPPED_ATOMIC.iterdir() if p.is_dir())


def _files(root: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()
    }


def _cfg(tau_p: float | None = 0.3, tau_o: float | None = 0.3) -> TreeConfig:
    fusion = FusionConfig(tau_predicates=tau_p, tau_operators=tau_o)
    return TreeConfig(fusion, embedder=HashEmbedder().model_id, smoke_test=False)


def _fuse(
    atomics: list[AtomicDomain], out: Path, cfg: TreeConfig, workers: int = 1
) -> tuple[TreeResult, dict[Pos, str]]:
    """Fuse; returns the result and each inner node's status by (level, index)."""
    statuses: dict[Pos, str] = {}

    def seen(node: tree.TreeNode, status: str) -> None:
        statuses[(node.level, node.index)] = status

    res = fuse_tree(atomics, out, StructuralJudge(), HashEmbedder(), cfg, seen, workers=workers)
    return res, statuses


def _records(res: TreeResult) -> dict[Pos, dict[str, Any]]:
    return {(n["level"], n["index"]): n for n in res.tree["nodes"]}


def _fresh(atomics: list[AtomicDomain], out: Path, cfg: TreeConfig) -> TreeResult:
    shutil.rmtree(out, ignore_errors=True)
    res, statuses = _fuse(atomics, out, cfg)
    assert set(statuses.values()) == {"computed"}
    return res


def _ranges(res: TreeResult, kind: str) -> list[TauRange]:
    return [TauRange.from_json(n["tau_ranges"][kind]) for n in res.tree["nodes"]]


def _inside(ranges: list[TauRange]) -> float:
    """A threshold every range admits: midway in their intersection."""
    met = TauRange()
    for r in ranges:
        met = met.meet(r)
    assert met.below is not None and met.above is not None  # the test needs a bounded one
    tau = (met.below + met.above) / 2
    assert met.admits(tau) and all(r.admits(tau) for r in ranges)
    return tau


def test_a_threshold_inside_every_range_reuses_every_node(tmp_path: Path) -> None:
    atomics, out = load_all(SHIPPED[:8]), tmp_path / "run"
    first, _ = _fuse(atomics, out, _cfg())
    before = _files(out / "nodes")
    tau_p, tau_o = _inside(_ranges(first, "predicates")), _inside(_ranges(first, "operators"))
    assert (tau_p, tau_o) != (0.3, 0.3)
    cfg = _cfg(tau_p, tau_o)
    res, statuses = _fuse(atomics, out, cfg)
    assert len(statuses) == 7 and set(statuses.values()) == {"reused"}
    assert [lv["reused"] for lv in res.by_level] == [4, 2, 1] and res.computed == 0
    assert _files(out / "nodes") == before  # the very nodes, ranges and all
    assert _files(out) == _files(_fresh(atomics, tmp_path / "fresh", cfg).tree_path.parent)
    # The same node ids under the new thresholds: τ is not part of them.
    assert [n.id for n in res.nodes] == [n.id for n in first.nodes]


def _expected_recomputed(
    old: dict[Pos, dict[str, Any]], fresh: dict[Pos, dict[str, Any]], fusion: FusionConfig
) -> tuple[set[Pos], set[Pos]]:
    """The nodes whose stored ranges refuse `fusion`'s thresholds, and the nodes a fresh run
    under them gives another id (a child's content changed)."""
    refused = {pos for pos, rec in old.items() if not nodes.tau_admits(rec, fusion)}
    return refused, {pos for pos in old if fresh[pos]["id"] != old[pos]["id"]}


def test_a_threshold_outside_some_ranges_recomputes_those_nodes_and_changed_ancestors(
    tmp_path: Path,
) -> None:
    # With these 8 domains τo = 0.4 drops an operator pair at one level-1 node, which then
    # fuses differently, so both of its ancestors get new ids.
    atomics, out = load_all(SHIPPED[8:16]), tmp_path / "run"
    first, _ = _fuse(atomics, out, _cfg())
    old = _records(first)
    new_cfg = _cfg(0.3, 0.4)
    fresh = _records(_fresh(atomics, tmp_path / "fresh", new_cfg))
    want = _files(tmp_path / "fresh")
    refused, new_ids = _expected_recomputed(old, fresh, new_cfg.fusion)
    assert refused and new_ids  # some ranges refuse τo = 0.4, some contents change
    res, statuses = _fuse(atomics, out, new_cfg, workers=2)  # workers: the same per-node code
    recomputed = {pos for pos, s in statuses.items() if s == "computed"}
    assert recomputed == refused | new_ids
    assert {pos for pos, s in statuses.items() if s == "reused"} == set(old) - recomputed
    assert len(statuses) == len(old) and res.rechecked == 0 and 0 < res.reused < len(old)
    assert _files(out) == want
    # Again: the nodes recomputed under τo = 0.4 now hold their new ranges.
    _, statuses = _fuse(atomics, out, new_cfg)
    assert set(statuses.values()) == {"reused"}


def test_no_threshold_is_a_value_of_its_own(tmp_path: Path) -> None:
    atomics, out = load_all(SHIPPED[:8]), tmp_path / "run"
    fresh_out = tmp_path / "fresh"
    previous, _ = _fuse(atomics, out, _cfg())
    # None (no pair by similarity), then back to 0.3: under None a node is reused only if no
    # pair was taken by similarity; a node fused under None only under a τ above every
    # similarity it left out.
    for cfg in (_cfg(None, None), _cfg()):
        old = _records(previous)
        fresh = _fresh(atomics, fresh_out, cfg)
        refused, new_ids = _expected_recomputed(old, _records(fresh), cfg.fusion)
        assert refused and refused != set(old)
        res, statuses = _fuse(atomics, out, cfg)
        assert {pos for pos, s in statuses.items() if s == "computed"} == refused | new_ids
        assert {pos for pos, s in statuses.items() if s == "reused"} == set(old) - (
            refused | new_ids
        )
        assert _files(out) == _files(fresh_out)
        previous = res


def test_the_ranges_hold_for_every_attempt_a_node_made(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A node whose merges fail its checks is fused again without them; under another τ a
    failed attempt could pass, so a node's ranges are met over all its attempts."""
    real_check, real_fuse = tree.check_node, tree.fuse_pair

    def check(fused, children, *args, **kwargs) -> NodeCheck:  # type: ignore[no-untyped-def]
        out: NodeCheck = real_check(fused, children, *args, **kwargs)
        for kind in ("predicates", "operators"):
            if len(getattr(fused.domain, kind)) < sum(
                len(getattr(c.domain, kind)) for c in children
            ):
                out.problems.append(f"{kind} were merged")  # a structural check stand-in
        return out

    # Here every attempt of a node sees the same candidates (operator texts do not change
    # with the predicates' names), so the first attempt's range stands in for a narrower one.
    narrow = TauRange(0.29, 0.31)
    reports: list[NodeReport] = []

    def fuse(left, right, judge, embedder, fcfg, name):  # type: ignore[no-untyped-def]
        fused, report = real_fuse(left, right, judge, embedder, fcfg, name)
        if fcfg.merge_operators:
            report.tau_operators = report.tau_operators.meet(narrow)
        reports.append(report)
        return fused, report

    monkeypatch.setattr(tree, "check_node", check)
    monkeypatch.setattr(tree, "fuse_pair", fuse)
    atomics, out = load_all(SHIPPED[:8]), tmp_path / "run"
    first, _ = _fuse(atomics, out, _cfg())
    nodes = first.tree["nodes"]
    assert [n["mode"] for n in nodes] == ["no_merges"] * 7 and len(reports) == 3 * 7
    last_admits: set[Pos] = set()  # nodes whose last attempt alone would admit τo = 0.32
    for k, node in enumerate(nodes):
        attempts = reports[3 * k : 3 * k + 3]
        for kind in ("predicates", "operators"):
            ranges = [getattr(r, f"tau_{kind}") for r in attempts]
            met = ranges[0].meet(ranges[1]).meet(ranges[2])
            tau = getattr(FusionConfig(), f"tau_{kind}")
            assert node["tau_ranges"][kind] == met.to_json(tau)
        if attempts[2].tau_operators.admits(0.32):
            last_admits.add((node["level"], node["index"]))
    assert last_admits
    new_cfg = _cfg(0.3, 0.32)
    fresh = _records(_fresh(atomics, tmp_path / "fresh", new_cfg))
    refused, new_ids = _expected_recomputed(_records(first), fresh, new_cfg.fusion)
    assert last_admits <= refused
    _, statuses = _fuse(atomics, out, new_cfg)
    assert {p for p, s in statuses.items() if s == "computed"} == refused | new_ids
    assert _files(out) == _files(tmp_path / "fresh")


def test_the_fuse_summary_counts_nodes_reused_under_another_threshold(tmp_path: Path) -> None:
    from unidomain.fusion.run import FuseConfig, run_fusion

    inputs = SHIPPED[:4]
    cfg = FuseConfig(embedder="hash", png=False, smoke_test=False)
    first = run_fusion(inputs, tmp_path, cfg)
    tree_json = json.loads((tmp_path / "tree.json").read_text())
    ranges = [TauRange.from_json(n["tau_ranges"]["operators"]) for n in tree_json["nodes"]]
    tau_o = _inside(ranges)
    second = run_fusion(inputs, tmp_path, replace(cfg, fusion=FusionConfig(tau_operators=tau_o)))
    assert first.summary["nodes_computed"] == 3
    assert second.summary["nodes_computed"] == 0 and second.summary["nodes_resumed"] == 3
    assert second.summary["nodes_by_level"] == [
        {"level": 1, "computed": 0, "rechecked": 0, "reused": 2},
        {"level": 2, "computed": 0, "rechecked": 0, "reused": 1},
    ]
    recorded = json.loads((tmp_path / "tree.json").read_text())["config"]["fusion"]
    assert recorded["tau_operators"] == tau_o  # the run's own thresholds, not the nodes'


# Candidate pairs against their recorded range. Similarities on a coarse grid make ties (with
# each other and with thresholds), names and keys overlap, and NaN similarities occur.
NAMES = [f"p{i}" for i in range(6)]


@st.composite
def _calls(draw: st.DrawFn) -> tuple[list[str], list[str], np.ndarray, dict[str, int]]:
    left = draw(st.lists(st.sampled_from(NAMES), max_size=5, unique=True))
    right = draw(st.lists(st.sampled_from(NAMES), max_size=5, unique=True))
    cells = st.one_of(st.integers(-2, 10).map(lambda k: k / 10), st.just(float("nan")))
    values = draw(st.lists(cells, min_size=len(left) * len(right), max_size=len(left) * len(right)))
    sims = np.array(values, dtype=np.float32).reshape(len(left), len(right))
    keys = {n: draw(st.integers(0, 3)) for n in NAMES}  # equal keys: candidates whatever τ
    return left, right, sims, keys


def _probes(sims: np.ndarray, r: TauRange) -> list[float | None]:
    """Thresholds at, just around and between the similarities and the range's bounds."""
    values = [float(v) for v in sims.ravel() if not np.isnan(v)]
    values += [b for b in (r.below, r.above) if b is not None]
    out: list[float | None] = [None, -1.0, 0.0, 0.3, 1.0, 2.0]
    for v in values:
        f = np.float32(v)
        out += [
            v,
            v + 1e-12,  # rounds back to v as a float32: same as v in candidate_pairs
            v - 1e-12,
            float(np.nextafter(f, np.float32(np.inf))),
            float(np.nextafter(f, np.float32(-np.inf))),
            np.float64(v) + 1e-12,  # a float64 threshold is compared as one
        ]
    return out


def _key(cands: list[Candidate]) -> list[tuple[str, str, str, bool, bool]]:
    """A candidate list to compare (similarities by repr: NaN equals NaN)."""
    return [(c.left, c.right, repr(c.similarity), c.same_name, c.same_key) for c in cands]


@settings(max_examples=300, deadline=None)
@given(_calls(), _calls(), st.one_of(st.none(), st.integers(-1, 11).map(lambda k: k / 10)))
def test_the_range_is_exactly_the_thresholds_that_give_the_same_candidates(
    first: tuple[list[str], list[str], np.ndarray, dict[str, int]],
    second: tuple[list[str], list[str], np.ndarray, dict[str, int]],
    tau: float | None,
) -> None:
    met = TauRange()
    results = []
    for left, right, sims, keys in (first, second):
        r = candidate_pairs(left, right, sims, tau, keys, keys)[1]
        assert r.admits(tau)
        # stored: rounded inwards, never admitting more, and still admitting tau
        stored = TauRange.from_json(json.loads(json.dumps(r.to_json(tau))))
        assert stored.admits(tau)
        for mine, exact in ((stored.below, r.below), (stored.above, r.above)):
            assert (mine is None) == (exact is None)
            assert mine is None or exact is None or abs(mine - exact) <= 10**-STORED_DIGITS
        want = _key(candidate_pairs(left, right, sims, tau, keys, keys)[0])
        for probe in _probes(sims, r):
            same = _key(candidate_pairs(left, right, sims, probe, keys, keys)[0]) == want
            assert r.admits(probe) == same, (probe, r)
            assert not stored.admits(probe) or same, (probe, stored)
        if r.below is not None:  # just outside: the highest similarity left out comes in
            assert _key(candidate_pairs(left, right, sims, r.below, keys, keys)[0]) != want
        if r.above is not None:  # just outside: the lowest one taken drops out
            up = float(np.nextafter(np.float32(r.above), np.float32(np.inf)))
            assert _key(candidate_pairs(left, right, sims, up, keys, keys)[0]) != want
        met = met.meet(r)
        results.append((left, right, sims, keys, want))
    # Met over two calls (as over a node's attempts): both lists stay the same, or not.
    for probe in _probes(np.concatenate([first[2].ravel(), second[2].ravel()]), met):
        same = all(
            _key(candidate_pairs(left, right, sims, probe, keys, keys)[0]) == want
            for left, right, sims, keys, want in results
        )
        assert met.admits(probe) == same, (probe, met)


@pytest.mark.parametrize(
    ("below", "stored"), [(0.29969137907, 0.2997), (0.29969143867, 0.2997), (0.2412, 0.242)]
)
def test_a_bound_close_to_the_threshold_takes_more_decimals(below: float, stored: float) -> None:
    """0.29969 rounded up to 3 decimals is 0.3, which would shut out tau 0.3 itself; one
    more decimal keeps it admitted and stays the same when a release moves the 7th decimal."""
    r = TauRange(below, None)
    out = TauRange.from_json(r.to_json(0.3))
    assert out.below == stored and out.admits(0.3)
