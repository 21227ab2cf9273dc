"""Node ids carry the package version and a digest of the fusion code: a resumed run after an
upgrade, or after any code change between releases, recomputes its nodes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fusion_testutil import atomic

from unidomain.embeddings import make_embedder
from unidomain.fusion import behaviour, tree
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.nodes import node_id
from unidomain.fusion.tree import TreeConfig, fuse_tree, plan_tree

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


CODE = '''"""A module."""

def merge(a, b):
    """Merge."""
    # the rule
    return a + b
'''


@pytest.mark.parametrize(
    ("edited", "same"),
    [
        (CODE.replace("# the rule", "# a reworded comment"), True),
        (CODE.replace('"""Merge."""', '"""Merge two things."""'), True),
        (CODE.replace("return a + b", "return  (a + b)"), True),
        (CODE.replace("return a + b", "return b + a"), False),
        (CODE.replace('"""Merge."""\n', ""), True),
        (CODE + "\nLIMIT = 3\n", False),
    ],
)
def test_the_code_digest_sees_code_not_comments(edited: str, same: bool) -> None:
    before = behaviour.source_digest([("fusion/m.py", CODE), ("pddl/x.py", "X = 1\n")])
    after = behaviour.source_digest([("fusion/m.py", edited), ("pddl/x.py", "X = 1\n")])
    assert (before == after) is same


def test_the_code_digest_covers_every_fusion_module() -> None:
    digest = behaviour.behaviour_digest()
    assert len(digest) == 16 and TreeConfig().merge_settings()["behaviour"] == digest
    root = Path(tree.__file__).parents[1]
    files = [
        (p.relative_to(root).as_posix(), p.read_text())
        for pkg in behaviour.BEHAVIOUR_PACKAGES
        for pattern in ("*.py", "*.toml")
        for p in (root / pkg).rglob(pattern)
        if p.relative_to(root).as_posix() not in behaviour.NOT_BEHAVIOUR
    ]
    assert {"fusion/pair.py", "pddl/writer.py"} <= {rel for rel, _ in files}
    assert "domains/words/spatial_concepts.toml" in {rel for rel, _ in files}
    assert behaviour.source_digest(files) == digest
    edited = [(r, t + "\nX_ = 1\n" if r == "fusion/pair.py" else t) for r, t in files]
    assert behaviour.source_digest(edited) != digest


def test_resume_after_a_code_change_recomputes(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    emb, judge = make_embedder("hash"), StructuralJudge()
    cfg = TreeConfig(embedder=emb.model_id, smoke_test=False)
    first = fuse_tree(_atomics(), tmp_path, judge, emb, cfg)
    monkeypatch.setattr(tree, "behaviour_digest", lambda: "0123456789abcdef")
    changed = fuse_tree(_atomics(), tmp_path, judge, emb, cfg)
    assert changed.computed == 2 and changed.resumed == 0
    assert {n.id for n in first.nodes if n.left}.isdisjoint(n.id for n in changed.nodes)
