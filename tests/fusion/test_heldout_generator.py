"""The held-out fusion set generator: seeded, and its truth names every original node."""

from __future__ import annotations

from pathlib import Path


def test_heldout_generator_is_seeded_and_truthful(tmp_path: Path) -> None:
    from shared_data import require
    from unidomain.bench.fusion_sets import HOLDOUT, TUNE, generate_heldout, half_of
    from unidomain.domains.atomic import load_all

    data = Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
    require(data)
    t1 = generate_heldout(data, tmp_path / "a", 3, ["ipc-gripper", "ipc-miconic"])
    t2 = generate_heldout(data, tmp_path / "b", 3, ["ipc-gripper", "ipc-miconic"])
    assert t1 == t2 and t1["seed"] == 3
    assert {half_of("ipc-gripper"), half_of("ipc-miconic")} <= {TUNE, HOLDOUT}
    atomics = load_all([str(tmp_path / "a" / "ipc-gripper"), str(tmp_path / "a" / "ipc-miconic")])
    refs = {
        s.lower()
        for a in atomics
        for t in (a.meta.predicates, a.meta.operators)
        for i in t.values()
        for s in i.sources
    }
    assert refs == {k.lower() for k in t1["nodes"]}
    ops = [(v["source"], v["original"]) for v in t1["nodes"].values() if v["kind"] == "o"]
    assert all(ops.count(o) >= 2 for o in ops)  # every operator is seen at least twice
