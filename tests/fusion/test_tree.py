"""Binary-tree fusion: deterministic, resumable, checked; the shipped meta-domain reproduces."""

from __future__ import annotations

import json
import random
import shutil
from dataclasses import replace
from pathlib import Path

import pytest
from fusion_testutil import SHIPPED_ATOMIC, SHIPPED_META

from unidomain.domains.atomic import load_all
from unidomain.domains.meta import GROUPS, SKILLS, meta_from_json
from unidomain.embeddings import Embedder, HashEmbedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import TreeConfig, fuse_tree, plan_tree
from unidomain.pddl.checks import check_domain
from unidomain.pddl.reader import read_domain

SUBSET = sorted(p for p in SHIPPED_ATOMIC.iterdir() if p.is_dir())[:9]  # odd: one is carried up


def _files(root: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()
    }


def _fuse(
    paths: list[Path], out: Path, embedder: Embedder | None = None, smoke: bool = False
) -> dict[str, bytes]:
    emb = embedder or HashEmbedder()
    cfg = TreeConfig(FusionConfig(), embedder=emb.model_id, smoke_test=smoke)
    fuse_tree(load_all(list(paths)), out, StructuralJudge(), emb, cfg)
    return _files(out)


def test_fuse_twice_resume_and_shuffle_give_the_same_bytes(tmp_path: Path) -> None:
    first = _fuse(SUBSET, tmp_path / "a")
    assert first == _fuse(SUBSET, tmp_path / "b")
    shuffled = list(SUBSET)
    random.Random(7).shuffle(shuffled)
    assert first == _fuse(shuffled, tmp_path / "c")
    # Resume: delete one inner node and damage another; both are recomputed identically.
    nodes = sorted((tmp_path / "a" / "nodes").iterdir())
    shutil.rmtree(nodes[1])
    (nodes[-1] / "node.json").write_text("{ truncated")
    assert _fuse(SUBSET, tmp_path / "a") == first


def test_node_ids_come_from_content_not_order(tmp_path: Path) -> None:
    atomics = load_all(list(SUBSET))
    levels = plan_tree(atomics)
    again = plan_tree(list(reversed(atomics)))
    assert [n.id for n in levels[0]] == [n.id for n in again[0]]
    assert len(levels[-1]) == 1 and len(levels[0]) == 9 and levels[-1][0].id == ""
    emb, judge = HashEmbedder(), StructuralJudge()
    cfg = TreeConfig(embedder=emb.model_id, smoke_test=False)
    first = fuse_tree(atomics, tmp_path / "a", judge, emb, cfg)
    shuffled = fuse_tree(list(reversed(atomics)), tmp_path / "b", judge, emb, cfg)
    assert [n.id for n in first.nodes] == [n.id for n in shuffled.nodes]
    other_cfg = replace(cfg, fusion=FusionConfig(merge_operators=False))
    other = fuse_tree(atomics, tmp_path / "c", judge, emb, other_cfg)
    inner = {n.id for n in first.nodes if n.left}
    assert inner and inner.isdisjoint(n.id for n in other.nodes)  # merge settings are in ids
    # The thresholds are not (a node records the ranges it holds under): the level-1 nodes,
    # whose children are the same leaves, keep their ids.
    tau_cfg = replace(cfg, fusion=FusionConfig(tau_predicates=0.5))
    tau = fuse_tree(atomics, tmp_path / "d", judge, emb, tau_cfg)
    assert [n.id for n in first.nodes if n.level == 1] == [n.id for n in tau.nodes if n.level == 1]


def test_every_node_is_checked_and_tests_still_solve(tmp_path: Path) -> None:
    small = [
        SHIPPED_ATOMIC / n
        for n in (
            "demo_01_pick_place_table",
            "demo_02_table_to_rack",
            "demo_10_store_in_drawer",
            "demo_27_drawer_shut",
        )
    ]
    _fuse(small, tmp_path, smoke=True)
    tree = json.loads((tmp_path / "tree.json").read_text())
    assert tree["summary"]["smoke_test"] is True
    for node in tree["nodes"]:
        assert node["checks"]["ok"] and node["mode"] == "full"
        assert all(t["status"].startswith("solved") for t in node["checks"]["tests"])
    root = tree["nodes"][-1]
    assert {t["leaf"] for t in root["checks"]["tests"]} == {p.name for p in small}
    # The drawer predicates of three spellings became one pair (open / closed).
    dom = read_domain(tmp_path / "domain.pddl")
    drawer_preds = [n for n, p in dom.predicates.items() if p.types == ("drawer",)]
    assert len(drawer_preds) == 2


def test_provenance_shape(tmp_path: Path) -> None:
    _fuse(SUBSET, tmp_path)
    raw = json.loads((tmp_path / "domain.meta.json").read_text())
    assert set(raw) == {"predicates", "operators"}
    meta = meta_from_json(raw)
    dom = read_domain(tmp_path / "domain.pddl")
    assert set(meta.predicates) == set(dom.predicates)
    assert set(meta.operators) == set(dom.operators)
    ids = {p.name for p in SUBSET}
    seen: list[str] = []
    for entry in [*raw["predicates"].values(), *raw["operators"].values()]:
        assert entry["sources"] == sorted(entry["sources"]) and entry["sources"]
        for src in entry["sources"]:
            atomic_id, _, name = src.partition("/")
            assert atomic_id in ids and name
        seen += entry["sources"]
    assert len(seen) == len(set(seen))  # every original node is in exactly one fused node
    for entry in raw["predicates"].values():
        assert set(entry) == {"group", "sources"} and entry["group"] in GROUPS
    for entry in raw["operators"].values():
        assert set(entry) == {"skill", "sources"}
        assert set(entry["skill"]) == {"verb", "object", "target"}
        assert entry["skill"]["verb"] in SKILLS


def test_shipped_meta_domain_is_reproduced_and_passes_checks(
    tmp_path: Path, minilm: Embedder
) -> None:
    tree = json.loads((SHIPPED_META / "tree.json").read_text())
    assert tree["summary"]["fallback_nodes"] == 0 and tree["config"]["smoke_test"] is True
    assert tree["config"]["embedder"] == minilm.model_id
    # Without the smoke test (60 s) the domain and its metadata must still be byte-identical;
    # the full byte-for-byte run of the README command is the slow test below.
    out = _fuse(sorted(SHIPPED_ATOMIC.iterdir()), tmp_path, minilm)
    for name in ("domain.pddl", "domain.meta.json"):
        assert out[name] == (SHIPPED_META / name).read_bytes(), name
    dom = read_domain(SHIPPED_META / "domain.pddl")
    assert not [d for d in check_domain(dom) if d.is_error]
    assert len(dom.operators) < 40 and len(dom.predicates) < 40  # 81 and 168 went in


@pytest.mark.slow
def test_readme_command_reproduces_shipped_data_byte_for_byte(tmp_path: Path) -> None:
    import subprocess
    import sys

    root = SHIPPED_ATOMIC.parents[1]
    args = [
        sys.executable,
        "-m",
        "unidomain",
        "fuse",
        *[str(p.relative_to(root)) for p in sorted(SHIPPED_ATOMIC.iterdir())],
        "-o",
        str(tmp_path / "out"),
    ]
    p = subprocess.run(args, cwd=root, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert _files(tmp_path / "out") == _files(SHIPPED_META)
