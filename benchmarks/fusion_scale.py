"""Fusion at scale: 1,000 and 10,000 generated atomic domains, tree fusion vs naive all-pairs.

Atomic domains are generated from a vocabulary of household concepts, each spelled several
ways, two or three operators per domain. Ours: binary-tree fusion with the structural judge,
embeddings computed once per distinct text, similarities by matrix product. Naive: every pair
of predicate occurrences across all domains compared, embeddings recomputed per comparison
(as the official code does), each pair above tau judged. Every measurement runs in its own
subprocess (time and peak RSS); the naive run stops at a time cap and its total is then
extrapolated from the pairs it finished (marked as such).

With --cli the generated domains are written to disk as atomic domain folders and
`unidomain fuse` itself runs as a subprocess, once per worker count and then once more per
worker count as a resumed rerun of that output: wall time, the peak RSS of the largest process
(the fuse process or one of its workers), the load average around the run (other processes
share the cores), the speed-up and whether every output file is byte-identical.

    python benchmarks/fusion_scale.py [--sizes 1000 10000] [--naive-cap 120] [--cli]
"""

from __future__ import annotations

import argparse
import json
import os
import random
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from unidomain.domains.atomic import AtomicDomain, default_meta
from unidomain.pddl.model import Atom, Domain, Literal, Operator, Predicate, TypedName

CONCEPTS = {  # concept -> (spellings, argument types)
    "hand_free": (["hand_free", "handempty", "gripper_empty", "arm-empty"], ()),
    "holding": (["holding", "grasping", "in_hand", "robot_holding"], ("item",)),
}
PLACES = ["table", "rack", "shelf", "counter", "tray", "basket", "stove", "sink", "box", "plate"]
for place in PLACES:
    CONCEPTS[f"on_{place}"] = (
        [f"on_{place}", f"on{place}", f"is_on_{place}", f"on-{place}"],
        ("item",),
    )
STATES = [
    ("open", "closed"),
    ("clean", "dirty"),
    ("hot", "cold"),
    ("wet", "dry"),
    ("folded", "flat"),
]
for good, bad in STATES:
    CONCEPTS[good] = ([good, f"is_{good}", f"{good}-state"], ("thing",))
    CONCEPTS[bad] = ([bad, f"is_{bad}", f"{bad}-state"], ("thing",))


def _ops() -> list[tuple[str, list[str], list[tuple[str, str]], list[tuple[bool, str, str]]]]:
    """Operator templates: name spellings, params, precondition, effect."""
    out = []
    for place in PLACES:
        on = f"on_{place}"
        out.append(
            (
                f"pick_{place}",
                [f"pick_from_{place}", f"take_from_{place}", f"grasp_from_{place}"],
                [("?o", "item")],
                [(True, "hand_free", ""), (True, on, "?o")],
                [(True, "holding", "?o"), (False, "hand_free", ""), (False, on, "?o")],
            )
        )
        out.append(
            (
                f"place_{place}",
                [f"place_on_{place}", f"put_on_{place}", f"set_on_{place}"],
                [("?o", "item")],
                [(True, "holding", "?o")],
                [(True, on, "?o"), (True, "hand_free", ""), (False, "holding", "?o")],
            )
        )
    for good, bad in STATES:
        out.append(
            (
                f"make_{good}",
                [f"make_{good}", f"do_{good}", f"to_{good}"],
                [("?t", "thing")],
                [(True, "hand_free", ""), (True, bad, "?t")],
                [(True, good, "?t"), (False, bad, "?t")],
            )
        )
    return out  # type: ignore[return-value]


OPS = _ops()


def _lit(
    spell: dict[str, str], preds: dict[str, Predicate], positive: bool, c: str, arg: str
) -> Literal:
    """A literal of concept `c` in this domain's spelling (declaring the predicate)."""
    types = CONCEPTS[c][1]
    preds[spell[c]] = Predicate(
        spell[c], tuple(TypedName(f"?a{i}", t) for i, t in enumerate(types))
    )
    return Literal(Atom(spell[c], (arg,) if arg else ()), positive)


def generate(n: int, seed: int = 0) -> list[AtomicDomain]:
    """`n` atomic domains with random spellings."""
    rng = random.Random(seed)
    out = []
    for k in range(n):
        aid = f"gen_{k:05d}"
        chosen = rng.sample(OPS, rng.choice([2, 3]))
        spell = {c: rng.choice(CONCEPTS[c][0]) for c in CONCEPTS}
        preds: dict[str, Predicate] = {}
        ops: dict[str, Operator] = {}
        for _, names, params, pre, eff in chosen:
            name = rng.choice(names)
            while name in ops:
                name += "_x"

            ops[name] = Operator(
                name,
                tuple(TypedName(p, t) for p, t in params),
                frozenset(_lit(spell, preds, *x) for x in pre),
                frozenset(_lit(spell, preds, *x) for x in eff),
            )
        dom = Domain(
            aid,
            frozenset({":strips", ":typing"}),
            {"item": "thing", "thing": "object"},
            {},
            preds,
            {},
            ops,
        )
        out.append(AtomicDomain(aid, Path(aid), dom, default_meta(aid, dom), "", [], f"{seed}:{k}"))
    return out


def run_ours(n: int, workers: int = 1) -> dict[str, object]:
    """Tree fusion of n generated domains (structural judge, hashing embedder)."""
    import hashlib

    from unidomain.embeddings import HashEmbedder
    from unidomain.fusion.judges import StructuralJudge
    from unidomain.fusion.tree import TreeConfig, fuse_tree

    atomics = generate(n)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        emb = HashEmbedder()
        res = fuse_tree(
            atomics,
            Path(tmp),
            StructuralJudge(),
            emb,
            TreeConfig(embedder=emb.model_id, smoke_test=False),
            workers=workers,
        )
        digest = hashlib.sha256(
            (Path(tmp) / "domain.pddl").read_bytes() + (Path(tmp) / "domain.meta.json").read_bytes()
        ).hexdigest()[:16]
    return {
        "workers": workers,
        "output_sha256": digest,
        "time_s": round(time.perf_counter() - t0, 2),
        "predicates": len(res.root.domain.predicates),
        "operators": len(res.root.domain.operators),
        "nodes": res.computed,
    }


def run_naive(n: int, cap_s: float) -> dict[str, object]:
    """All pairs of predicate occurrences, embeddings recomputed per pair, until the cap."""
    from unidomain.embeddings import HashEmbedder, predicate_text

    atomics = generate(n)
    nodes = [(a.id, p) for a in atomics for p in a.domain.predicates.values()]
    total = len(nodes) * (len(nodes) - 1) // 2
    done = candidates = 0
    t0 = time.perf_counter()
    stopped = False
    for i in range(len(nodes)):
        for j in range(i + 1, len(nodes)):
            if nodes[i][0] == nodes[j][0]:
                done += 1
                continue
            emb = HashEmbedder()  # no cache: a fresh embedding for every comparison
            va, vb = emb.embed([predicate_text(nodes[i][1]), predicate_text(nodes[j][1])])
            if float(va @ vb) >= 0.3:
                candidates += 1
            done += 1
        if time.perf_counter() - t0 > cap_s:
            stopped = True
            break
    elapsed = time.perf_counter() - t0
    est = elapsed * total / max(1, done)
    return {
        "time_s": round(est if stopped else elapsed, 2),
        "extrapolated": stopped,
        "pairs_done": done,
        "pairs_total": total,
        "candidates_seen": candidates,
    }


def write_inputs(n: int, folder: Path) -> None:
    """The `n` generated domains as atomic domain folders under `folder`."""
    from unidomain.domains import write_domain_folder

    for a in generate(n):
        write_domain_folder(folder / a.id, a.domain, a.meta)


def _tree_digest(root: Path) -> str:
    """A hash of every file's path and bytes under `root`."""
    import hashlib

    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        if p.is_file():
            h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def run_cli(inputs: Path, out: Path, workers: int) -> dict[str, object]:
    """`unidomain fuse` on the folders in `inputs` as a subprocess; its summary and digest."""
    args = [sys.executable, "-m", "unidomain", "fuse", str(inputs), "-o", str(out)]
    args += ["--workers", str(workers), "--embedder", "hash", "--no-png", "--json", "-q"]
    load_before = os.getloadavg()[0]
    t0 = time.perf_counter()
    p = subprocess.run(args, capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    load_after = os.getloadavg()[0]
    if p.returncode != 0:
        raise SystemExit(f"unidomain fuse exited {p.returncode}: {p.stderr[-2000:]}")
    summary = json.loads(p.stdout)
    return {
        "workers": workers,
        "time_s": round(elapsed, 2),
        "output_sha256": _tree_digest(out),
        "predicates": summary["predicates"],
        "operators": summary["operators"],
        "nodes_computed": summary["nodes_computed"],
        "nodes_reused": summary["nodes_resumed"] - summary["nodes_rechecked"],
        "nodes_rechecked": summary["nodes_rechecked"],
        # other processes share the cores: the 1-minute load average before and after
        "load_1m": [round(load_before, 2), round(load_after, 2)],
    }


def _child(kind: str, n: int, cap: float, folder: str | None = None) -> dict[str, object]:
    if kind.startswith("cli"):  # cli:W (fresh) or cli-resume:W, in folder/out-W
        assert folder is not None
        w = int(kind.split(":")[1])
        out = run_cli(Path(folder) / "in", Path(folder) / f"out-{w}", w)
        # the fuse process and, through it, its workers: the largest of them, and their CPU
        # time in total (equal for 1 and 2 workers when the work is split without overhead)
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        out["peak_rss_mb"] = round(usage.ru_maxrss / 1024, 1)
        out["cpu_s"] = round(usage.ru_utime + usage.ru_stime, 1)
        return out
    if kind.startswith("ours"):
        out = run_ours(n, int(kind.split(":")[1]) if ":" in kind else 1)
    else:
        out = run_naive(n, cap)
    out["peak_rss_mb"] = round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)
    # largest single worker process (spawned workers are children of this one)
    out["peak_rss_worker_mb"] = round(
        resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024, 1
    )
    return out


def main() -> int:
    """Measure both implementations side by side and print ratios."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000])
    ap.add_argument(
        "--naive-cap",
        type=float,
        default=120.0,
        help="seconds before the naive run stops and is extrapolated",
    )
    ap.add_argument(
        "--workers", type=int, nargs="+", default=[1, 2], help="worker counts of ours to compare"
    )
    ap.add_argument("--no-naive", action="store_true", help="only ours")
    ap.add_argument(
        "--cli", action="store_true", help="run `unidomain fuse` as a subprocess (no naive)"
    )
    ap.add_argument("--child", nargs="+", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        kind, n, cap, *folder = args.child
        print(json.dumps(_child(kind, int(n), float(cap), *folder)))
        return 0
    if args.cli:
        return _main_cli(args.sizes, args.workers)
    for n in args.sizes:
        results = {}
        kinds = [f"ours:{w}" for w in args.workers] + ([] if args.no_naive else ["naive"])
        for kind in kinds:
            p = subprocess.run(
                [sys.executable, __file__, "--child", kind, str(n), str(args.naive_cap)],
                capture_output=True,
                text=True,
            )
            if p.returncode != 0:
                print(p.stderr)
                return 1
            results[kind] = json.loads(p.stdout.strip().splitlines()[-1])
            print(f"n={n}: {kind} {json.dumps(results[kind])}", flush=True)
        ours = results[f"ours:{args.workers[0]}"]
        for w in args.workers[1:]:
            other = results[f"ours:{w}"]
            print(
                f"n={n}: {w} workers vs {args.workers[0]}: speed-up "
                f"{float(ours['time_s']) / float(other['time_s']):.2f}x, byte-identical output: "
                f"{other['output_sha256'] == ours['output_sha256']}"
            )
        if "naive" in results:
            naive = results["naive"]
            print(
                f"n={n}: time naive/ours = {float(naive['time_s']) / float(ours['time_s']):.1f}x"
                f"{' (naive extrapolated)' if naive['extrapolated'] else ''}, "
                f"peak RSS naive/ours = "
                f"{float(naive['peak_rss_mb']) / float(ours['peak_rss_mb']):.2f}x"
            )
    return 0


def _cli_child(kind: str, n: int, folder: Path) -> dict[str, object]:
    p = subprocess.run(
        [sys.executable, __file__, "--child", kind, str(n), "0", str(folder)],
        capture_output=True,
        text=True,
    )
    if p.returncode != 0:
        raise SystemExit(p.stderr[-2000:])
    out: dict[str, object] = json.loads(p.stdout.strip().splitlines()[-1])
    print(f"n={n}: {kind} {json.dumps(out)}", flush=True)
    return out


def _main_cli(sizes: list[int], workers: list[int]) -> int:
    """`unidomain fuse` per size and worker count, then a resumed rerun; prints the ratios."""
    for n in sizes:
        with tempfile.TemporaryDirectory() as tmp:
            folder = Path(tmp)
            t0 = time.perf_counter()
            write_inputs(n, folder / "in")
            print(f"n={n}: wrote inputs in {time.perf_counter() - t0:.1f} s", flush=True)
            results = {w: _cli_child(f"cli:{w}", n, folder) for w in workers}
            resumed = {w: _cli_child(f"cli-resume:{w}", n, folder) for w in workers}
            base = results[workers[0]]
            for w in workers[1:]:
                print(
                    f"n={n}: cli {w} workers vs {workers[0]}: speed-up "
                    f"{float(base['time_s']) / float(results[w]['time_s']):.2f}x, "
                    "byte-identical output (every file): "
                    f"{results[w]['output_sha256'] == base['output_sha256']}"
                )
            for w, again in resumed.items():
                print(
                    f"n={n}: resumed rerun with {w} workers: {again['nodes_reused']} nodes "
                    f"reused, {again['nodes_computed']} computed, {again['time_s']} s; output "
                    f"unchanged: {again['output_sha256'] == base['output_sha256']}",
                    flush=True,
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())
