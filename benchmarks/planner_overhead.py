"""Overhead of `unidomain.planner.solve_files` over calling the Fast Downward driver directly.

Side by side in one process, on the same tasks with the same configuration and limits:
  direct   subprocess: the `up_fast_downward` driver on the original PDDL files, in a fresh
           temporary folder (created outside the timed region), plan file read back
  ours     `solve_files`: read + check both files, write the canonical task to a temporary
           folder, run the same driver, read the plan file, validate the plan
Python start-up of this process is excluded (everything is imported before timing); both
sides start the driver, which is a Python program, so that start-up counts on both sides.
Each task runs once untimed (warm file cache), then `--repeats` times per side in alternating
order; the medians are compared. Target: total ratio <= 1.10.

    python benchmarks/planner_overhead.py [--repeats 9] [--json FILE]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from unidomain.pddl import parse_plan
from unidomain.planner import (
    DEFAULT_OPTIMAL,
    DEFAULT_SATISFICING,
    Limits,
    PlannerConfig,
    get_config,
    solve_files,
)
from unidomain.planner.fast_downward import FastDownward

TARGET = 1.10
ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / ".." / "shared" / "data"
EXAMPLES = ROOT / "data" / "examples"


@dataclass(frozen=True)
class Task:
    """A benchmark task: files and the planner configuration."""

    name: str
    domain: Path
    problem: Path
    config: str


def tasks() -> list[Task]:
    """The shipped examples, plus corpus tasks from ../shared/data when it is there."""
    out = [
        Task(
            "examples/three-blocks",
            EXAMPLES / "blocks/domain.pddl",
            EXAMPLES / "blocks/three-blocks.pddl",
            DEFAULT_OPTIMAL,
        ),
        Task(
            "examples/eight-blocks",
            EXAMPLES / "blocks/domain.pddl",
            EXAMPLES / "blocks/eight-blocks.pddl",
            DEFAULT_OPTIMAL,
        ),
    ]
    corpus = [
        (
            "ipc/blocks-6-0",
            "ipc-downward-benchmarks/blocks",
            "probBLOCKS-6-0.pddl",
            DEFAULT_OPTIMAL,
        ),
        ("ipc/gripper-01", "ipc-downward-benchmarks/gripper", "prob01.pddl", DEFAULT_OPTIMAL),
        (
            "ipc/logistics-5-0",
            "ipc-downward-benchmarks/logistics00",
            "probLOGISTICS-5-0.pddl",
            DEFAULT_OPTIMAL,
        ),
        ("ipc/depot-01", "ipc-downward-benchmarks/depot", "p01.pddl", DEFAULT_OPTIMAL),
        (
            "ipc/sokoban-01",
            "ipc-downward-benchmarks/sokoban-opt08-strips",
            "p01.pddl",
            DEFAULT_OPTIMAL,
        ),
        (
            "ipc/barman-01",
            "ipc-downward-benchmarks/barman-opt11-strips",
            "pfile01-001.pddl",
            DEFAULT_SATISFICING,
        ),
        (
            "ipc/parking-03",
            "ipc-downward-benchmarks/parking-opt11-strips",
            "pfile03-011.pddl",
            DEFAULT_SATISFICING,
        ),
        # LLM+P tyreworld is left out: the driver rejects its original files (an action names
        # an object that is no :constant), which solve_files handles.
    ]
    for name, folder, problem, config in corpus:
        path = DATA / folder
        if (path / problem).is_file():
            out.append(Task(name, path / "domain.pddl", path / problem, config))
    return out


def run_direct(
    task: Task, cfg: PlannerConfig, limits: Limits, planner: FastDownward
) -> tuple[float, int | None]:
    """Wall time of one direct driver call, and the cost of its plan."""
    with tempfile.TemporaryDirectory(prefix="bench-fd-") as tmp:
        work = Path(tmp)
        cmd = planner.command(task.domain, task.problem, cfg, limits, work)
        start = time.perf_counter()
        proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True, check=False)
        plan_text = (
            (work / "sas_plan").read_text(encoding="utf-8") if (work / "sas_plan").is_file() else ""
        )
        elapsed = time.perf_counter() - start
    if proc.returncode != 0 or not plan_text:
        raise SystemExit(f"{task.name}: the driver exited {proc.returncode} without a plan")
    return elapsed, parse_plan(plan_text).cost


def run_ours(task: Task, cfg: PlannerConfig, limits: Limits) -> tuple[float, int | None, float]:
    """Wall time of one `solve_files` call, the cost of its plan, and the time spent outside
    the planner subprocess (our own overhead)."""
    start = time.perf_counter()
    result = solve_files(task.domain, task.problem, cfg, limits)
    elapsed = time.perf_counter() - start
    if not result.status.solved:
        raise SystemExit(f"{task.name}: {result.status.value}: {result.reason}")
    return elapsed, result.cost, elapsed - result.time_s


def main() -> int:
    """Run the benchmark and print the table; exit 1 when the target is missed."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9, help="timed runs per task and side")
    parser.add_argument("--json", type=Path, help="also write the results here")
    args = parser.parse_args()
    limits = Limits(time_s=60, memory_mb=2048)
    planner = FastDownward()
    rows: list[dict[str, Any]] = []
    print(f"Fast Downward {planner.version}, {args.repeats} timed runs per task and side\n")
    print(
        f"{'task':22} {'config':12} {'direct s':>9} {'ours s':>9} {'ratio':>7} {'our own ms':>11}"
    )
    for task in tasks():
        cfg = get_config(task.config)
        _, direct_cost = run_direct(task, cfg, limits, planner)  # warm-up, untimed
        _, our_cost, _ = run_ours(task, cfg, limits)
        if direct_cost != our_cost:
            raise SystemExit(f"{task.name}: plan costs differ ({direct_cost} vs {our_cost})")
        direct: list[float] = []
        ours: list[float] = []
        own: list[float] = []
        for k in range(args.repeats):
            # Alternate the order so that drift (caches, CPU frequency) hits both sides.
            for side in ("direct", "ours") if k % 2 == 0 else ("ours", "direct"):
                if side == "direct":
                    direct.append(run_direct(task, cfg, limits, planner)[0])
                else:
                    t, _, o = run_ours(task, cfg, limits)
                    ours.append(t)
                    own.append(o)
        d, o = statistics.median(direct), statistics.median(ours)
        row = {
            "task": task.name,
            "config": task.config,
            "cost": our_cost,
            "direct_s": d,
            "ours_s": o,
            "ratio": o / d,
            "own_ms": 1000 * statistics.median(own),
        }
        rows.append(row)
        print(
            f"{task.name:22} {task.config:12} {d:9.3f} {o:9.3f} {o / d:7.3f} {row['own_ms']:11.1f}"
        )
    total_direct = sum(r["direct_s"] for r in rows)
    total_ours = sum(r["ours_s"] for r in rows)
    ratio = total_ours / total_direct
    geo = statistics.geometric_mean([r["ratio"] for r in rows])
    print(f"\ntotal (sum of medians): direct {total_direct:.3f} s, ours {total_ours:.3f} s")
    print(
        f"ratio ours/direct: {ratio:.3f} (geometric mean per task {geo:.3f}); "
        f"target <= {TARGET:.2f}: {'met' if ratio <= TARGET else 'MISSED'}"
    )
    if args.json:
        from unidomain.files import atomic_write_json

        atomic_write_json(
            args.json,
            {
                "rows": rows,
                "ratio": ratio,
                "geometric_mean": geo,
                "target": TARGET,
                "repeats": args.repeats,
            },
        )
    return 0 if ratio <= TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
