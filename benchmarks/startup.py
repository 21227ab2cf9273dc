"""Start-up time of the CLI: medians of `--help` runs beside `python -c pass` (the floor).

Also times importing every command module at once (what the CLI paid before commands were
imported lazily), so the saving is measured side by side in one run.

    python benchmarks/startup.py [--runs 10]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time

CASES: list[tuple[str, list[str]]] = [
    ("python -c pass (floor)", ["-c", "pass"]),
    ("unidomain --help", ["-m", "unidomain", "--help"]),
    ("unidomain check --help", ["-m", "unidomain", "check", "--help"]),
    ("unidomain solve --help", ["-m", "unidomain", "solve", "--help"]),
    ("unidomain fuse --help", ["-m", "unidomain", "fuse", "--help"]),
    (
        "every command module imported",
        [
            "-c",
            "from unidomain.cli import COMMAND_MODULES, load_module_commands\n"
            "for m in COMMAND_MODULES:\n    load_module_commands(m)",
        ],
    ),
]


def median_seconds(args: list[str], runs: int) -> tuple[float, float]:
    """Median wall time and median CPU time (user + system) of `python ARGS` over `runs` runs,
    after one warm-up run. CPU time is what an idle machine's wall time would be; on a loaded
    one, wall time also counts the waiting."""
    walls, cpus = [], []
    for i in range(runs + 1):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run([sys.executable, *args], capture_output=True, check=True)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if i:  # the first run warms the file cache
            walls.append(wall)
            cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(walls), statistics.median(cpus)


def main() -> None:
    """Print one line per case: median wall and CPU seconds, wall time against `--help`."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10)
    args = parser.parse_args()
    results = [(label, *median_seconds(argv, args.runs)) for label, argv in CASES]
    base = results[1][1]
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"median of {args.runs} runs each; load average {load} on {os.cpu_count()} cores")
    print(f"{'':32s} {'wall':>9s} {'cpu':>9s}   wall vs --help")
    for label, wall, cpu in results:
        print(f"{label:32s} {wall:7.3f} s {cpu:7.3f} s   {wall / base:5.2f}x")


if __name__ == "__main__":
    main()
