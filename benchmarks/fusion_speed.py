"""`unidomain fuse data/atomic/* -o DIR` (smoke test on): this code against an earlier commit.

Both run as fresh processes, alternately, on the same inputs and machine; the earlier code is
taken from git (`git archive BASE src`) into a temporary folder and run with PYTHONPATH. Prints
the median wall-clock and CPU time (user + system, children included) of each, their ratios,
and whether the outputs agree: ours byte for byte with `data/meta/`, and the meta-domain
(`domain.pddl`, `domain.meta.json`) of both the same.

    python benchmarks/fusion_speed.py [--base b3b6738] [--repeat 3]
"""

from __future__ import annotations

import argparse
import filecmp
import os
import resource
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# The last commit before smoke-test reuse, parallel leaf tests and the embedder warm-up.
DEFAULT_BASE = "b3b6738"


def _export(base: str, into: Path) -> Path:
    into.mkdir(parents=True, exist_ok=True)
    archive = into / "base.tar"
    with archive.open("wb") as fh:
        subprocess.run(["git", "archive", base, "src"], cwd=ROOT, stdout=fh, check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(into, filter="data")
    return into / "src"


def _run(pythonpath: Path, out: Path) -> tuple[float, float]:
    env = {**os.environ, "PYTHONPATH": str(pythonpath)}
    env.pop("UNIDOMAIN_CACHE_DIR", None)
    inputs = sorted(str(p) for p in (ROOT / "data" / "atomic").iterdir() if p.is_dir())
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "unidomain", "fuse", *inputs, "-o", str(out)],
        env=env,
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def _same_tree(a: Path, b: Path) -> bool:
    cmp = filecmp.dircmp(a, b)
    if cmp.left_only or cmp.right_only or cmp.funny_files:
        return False
    _, mismatch, errors = filecmp.cmpfiles(a, b, cmp.common_files, shallow=False)
    return not mismatch and not errors and all(_same_tree(a / d, b / d) for d in cmp.common_dirs)


def main() -> None:
    """Run both code paths `--repeat` times and print the comparison."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--base", default=DEFAULT_BASE, help="git revision of the earlier code")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        base_src = _export(args.base, tmp / "base")
        ours_src = ROOT / "src"
        times: dict[str, list[tuple[float, float]]] = {"base": [], "ours": []}
        for i in range(args.repeat):
            for label, src in (("base", base_src), ("ours", ours_src)):
                out = tmp / f"{label}-{i}"
                times[label].append(_run(src, out))
                print(f"run {i + 1} {label}: {times[label][-1][0]:.1f} s wall", flush=True)
        ours_out, base_out = tmp / "ours-0", tmp / "base-0"
        identical = _same_tree(ours_out, ROOT / "data" / "meta")
        same_meta = all(
            filecmp.cmp(ours_out / f, base_out / f, shallow=False)
            for f in ("domain.pddl", "domain.meta.json")
        )
        med = {
            k: (statistics.median(w for w, _ in v), statistics.median(c for _, c in v))
            for k, v in times.items()
        }
    print()
    print(
        f"fuse data/atomic/* (40 domains, smoke test on), median of {args.repeat}, "
        f"{os.cpu_count()} cores"
    )
    print(f"{'':>14} {'wall s':>8} {'cpu s':>8}")
    for label, name in (("base", f"base {args.base}"), ("ours", "ours")):
        print(f"{name:>14} {med[label][0]:8.2f} {med[label][1]:8.2f}")
    print(
        f"{'ratio base/ours':>14} {med['base'][0] / med['ours'][0]:8.2f} "
        f"{med['base'][1] / med['ours'][1]:8.2f}"
    )
    print(f"ours byte-identical to data/meta: {identical}")
    print(f"same meta-domain (domain.pddl, domain.meta.json) as base: {same_meta}")


if __name__ == "__main__":
    main()
