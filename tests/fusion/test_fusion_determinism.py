"""Fusion is a function of its inputs: the same demonstrations give the same bytes in any
process, whatever Python's string-hash seed (which orders the literals of an operator)."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

_CARRY = """(define (domain c) (:requirements :strips :typing) (:types hand cup shelf)
  (:predicates (holds ?a ?b - object) (free ?h - hand))
  (:action carry :parameters (?h - hand ?c - cup ?s - shelf)
    :precondition (and (holds ?h ?c) (free ?h))
    :effect (and (not (holds ?h ?c)) (holds ?s ?c))))"""


_FUSE = """
import hashlib, sys
from pathlib import Path
from unidomain.domains.atomic import load_all
from unidomain.embeddings import HashEmbedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import TreeConfig, fuse_tree

src, out = Path(sys.argv[1]), Path(sys.argv[2])
leaves = load_all([str(p) for p in sorted(src.iterdir()) if p.is_dir()])
cfg = TreeConfig(FusionConfig(), judge="structural",
                 embedder="hash", smoke_test=False, name="d")
fuse_tree(leaves, out, StructuralJudge(), HashEmbedder(), cfg)
for name in ("domain.pddl", "tree.json"):
    print(name, hashlib.sha256((out / name).read_bytes()).hexdigest())
"""


def test_fusion_does_not_depend_on_the_hash_seed(shared_data: Path, tmp_path: Path) -> None:
    """Generated bag-barman demonstrations (seed 6 of the structure tune set: their mirrored
    operator shapes once varied with the hash seed) fuse to identical bytes in processes
    with different PYTHONHASHSEED."""
    from unidomain.bench.fusion_sets import generate_structure_tune

    generate_structure_tune(shared_data, tmp_path / "s", 6, ["ipc-bag-barman"])
    digests = []
    for seed in ("0", "2"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        p = subprocess.run(
            [
                sys.executable,
                "-c",
                _FUSE,
                str(tmp_path / "s" / "ipc-bag-barman"),
                str(tmp_path / seed),
            ],
            capture_output=True,
            text=True,
            env=env,
            check=False,
        )
        assert p.returncode == 0, p.stderr[-2000:]
        digests.append(p.stdout)
    assert digests[0] == digests[1]
    assert "domain.pddl" in digests[0]
    assert hashlib.sha256(b"").hexdigest() not in digests[0]
