"""Bad inputs get one-line errors naming the file; `fuse` and `retrieve` on shipped data."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from fusion_testutil import ROOT, SHIPPED_ATOMIC

from unidomain.domains.atomic import load_all, load_atomic
from unidomain.embeddings import HashEmbedder
from unidomain.errors import InputError
from unidomain.fusion.retrieval import automatic, manual, top_k

DEMO = SHIPPED_ATOMIC / "demo_10_store_in_drawer"


def _copy(tmp_path: Path) -> Path:
    dst = tmp_path / DEMO.name
    shutil.copytree(DEMO, dst)
    return dst


def test_bad_meta_is_reported_with_file_and_entry(tmp_path: Path) -> None:
    folder = _copy(tmp_path)
    meta = json.loads((folder / "domain.meta.json").read_text())
    meta["operators"]["grasp"]["skill"]["verb"] = "teleport"
    (folder / "domain.meta.json").write_text(json.dumps(meta))
    with pytest.raises(InputError, match=r"domain\.meta\.json: operators\.grasp: unknown skill"):
        load_atomic(folder)
    (folder / "domain.meta.json").write_text('{"predicates": {},')
    with pytest.raises(InputError, match=r"domain\.meta\.json: line 1: invalid JSON"):
        load_atomic(folder)


def test_meta_naming_an_undeclared_predicate(tmp_path: Path) -> None:
    folder = _copy(tmp_path)
    meta = json.loads((folder / "domain.meta.json").read_text())
    meta["predicates"]["levitating"] = {"group": "state", "sources": ["x/levitating"]}
    (folder / "domain.meta.json").write_text(json.dumps(meta))
    with pytest.raises(InputError, match="levitating"):
        load_atomic(folder)


def test_broken_domain_names_file_and_line(tmp_path: Path) -> None:
    folder = _copy(tmp_path)
    text = (folder / "domain.pddl").read_text().replace("(opened ?y)))", "(opened ?y))", 1)
    (folder / "domain.pddl").write_text(text)
    with pytest.raises(InputError, match=r"domain\.pddl:\d+"):
        load_atomic(folder)


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "unidomain", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_cli_fuse_errors_are_one_line_exit_2(tmp_path: Path) -> None:
    p = _cli("fuse", str(tmp_path / "missing"), "-o", str(tmp_path / "o"))
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert "missing: no such file or folder" in p.stderr
    (tmp_path / "empty").mkdir()
    p = _cli("fuse", str(tmp_path / "empty"), "-o", str(tmp_path / "o"))
    assert p.returncode == 2 and "holds no atomic domain folder" in p.stderr


def test_cli_fuse_and_graph_on_shipped_data(tmp_path: Path) -> None:
    demos = [
        str(SHIPPED_ATOMIC / n)
        for n in ("demo_08_open_drawer", "demo_09_close_drawer", "demo_28_drawer_open_closed")
    ]
    p = _cli("fuse", *demos, "-o", str(tmp_path / "o"), "--embedder", "hash", "--json")
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout)
    assert summary["predicates"] == 3 and summary["operators"] == 2  # hand, open, closed
    assert (tmp_path / "o" / "tree.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    p = _cli("graph", "--json", str(tmp_path / "o" / "domain.pddl"))
    assert json.loads(p.stdout)["operators"] == 2


def test_retrieval_manual_and_automatic() -> None:
    atomics = load_all([SHIPPED_ATOMIC])
    emb = HashEmbedder()
    res = manual(atomics, "open the drawer", emb, threshold=0.0, k=3)
    assert "demo_08_open_drawer" in res.domains and len(res.domains) == 3
    res = automatic(atomics, "drawer tasks", emb, actions=["open drawer", "close drawer"], k=2)
    assert res.domains and all("drawer" in d for d in res.domains)
    scores = emb.embed(["a", "b", "c"]) @ emb.embed(["a", "b", "c", "d"]).T
    assert top_k(scores, 2)[0][0] == 0 and top_k(scores, 10).shape == (3, 4)
