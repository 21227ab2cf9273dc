"""Node ids carry the package version: a resumed run after an upgrade recomputes its nodes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fusion_testutil import atomic

from unidomain.fusion import tree
from unidomain.fusion.embeddings import make_embedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.tree import TreeConfig, fuse_tree, node_id, plan_tree

DOM = """(define (domain d{i}) (:requirements :strips)
  (:predicates (holding ?o) (hand_free) (on_table ?o))
  (:action pick_up{i} :parameters (?o) :precondition (and (hand_free) (on_table ?o))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o)))))"""


def _atomics() -> list:  # type: ignore[type-arg]
    return [atomic(f"a{i}", DOM.format(i=i)) for i in range(3)]


def test_node_ids_change_with_the_package_version(monkeypatch: pytest.MonkeyPatch) -> None:
    cfg = TreeConfig(smoke_test=False)
    merge = json.dumps(cfg.merge_settings(), sort_keys=True)
    before = node_id("a", "b", merge)
    monkeypatch.setattr(tree, "__version__", "999.0")
    after = node_id("a", "b", json.dumps(cfg.merge_settings(), sort_keys=True))
    assert before != after
    leaves = [n.id for n in plan_tree(_atomics())[0]]
    assert leaves == [n.id for n in plan_tree(list(reversed(_atomics())))[0]]


def test_resume_after_upgrade_recomputes(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = TreeConfig(embedder=emb.model_id, smoke_test=False)
    first = fuse_tree(_atomics(), tmp_path, judge, emb, cfg)
    again = fuse_tree(_atomics(), tmp_path, judge, emb, cfg)
    assert first.computed == 2 and again.resumed == 2 and again.computed == 0
    monkeypatch.setattr(tree, "__version__", "999.0")
    upgraded = fuse_tree(_atomics(), tmp_path, judge, emb, cfg)
    assert upgraded.computed == 2 and upgraded.resumed == 0
    assert upgraded.root.domain == first.root.domain  # same content, fresh nodes


def test_two_workers_write_the_same_bytes(tmp_path: Path) -> None:
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = TreeConfig(embedder=emb.model_id, smoke_test=False)
    atomics = [atomic(f"a{i}", DOM.format(i=i)) for i in range(5)]
    fuse_tree(atomics, tmp_path / "one", judge, emb, cfg)
    two = fuse_tree(atomics, tmp_path / "two", judge, emb, cfg, workers=2)
    assert two.computed == 4
    files = sorted(p.relative_to(tmp_path / "one") for p in (tmp_path / "one").rglob("*.*"))
    assert files
    for rel in files:
        assert (tmp_path / "one" / rel).read_bytes() == (tmp_path / "two" / rel).read_bytes()


def test_workers_setting_is_checked_before_any_work(tmp_path: Path) -> None:
    from unidomain.errors import InputError
    from unidomain.fusion.run import FuseConfig, run_fusion

    with pytest.raises(InputError, match="--workers 0"):
        run_fusion([tmp_path], tmp_path / "o", FuseConfig(workers=0))
    with pytest.raises(InputError, match="needs --judge structural"):
        run_fusion([tmp_path], tmp_path / "o", FuseConfig(workers=2, judge="llm"))
    assert not (tmp_path / "o").exists()
