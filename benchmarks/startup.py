"""Start-up time of the CLI: medians of `--help` runs beside `python -c pass` (the floor).

Also times importing every command module at once (what the CLI paid before commands were
imported lazily), so the saving is measured side by side in one run.

    python benchmarks/startup.py [--runs 10]
"""

from __future__ import annotations

import argparse
import os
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


def median_seconds(args: list[str], runs: int) -> float:
    """Median wall time of `python ARGS` over `runs` runs (after one warm-up run)."""
    times = []
    for i in range(runs + 1):
        start = time.perf_counter()
        subprocess.run([sys.executable, *args], capture_output=True, check=True)
        if i:  # the first run warms the file cache
            times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    """Print one line per case: median seconds and the ratio to `unidomain --help`."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10)
    args = parser.parse_args()
    results = [(label, median_seconds(argv, args.runs)) for label, argv in CASES]
    base = dict(results)["unidomain --help"]
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"median of {args.runs} runs each; load average {load} on {os.cpu_count()} cores")
    for label, seconds in results:
        print(f"{label:32s} {seconds:7.3f} s   {seconds / base:5.2f}x of --help")


if __name__ == "__main__":
    main()
