"""Operator filtering (O' = O_pre ∪ O_eff): the planner on the compact domain vs the full one.

For each task: the gold problem (oracle grounding) gives the compact domain exactly as
`unidomain plan` builds it; both domains are solved with the same optimal search and limits,
once untimed, then `--repeats` times each in alternating order, and the medians of the
planner's wall time and its expanded-state count are compared. `PlanResult` does not expose
expanded states, so this script reads them from Fast Downward's search log ("Expanded N
state(s)."), here only; likewise the translator's ground-action count ("Translator operators").

Tasks: the shipped demo task (data/demo), every shipped benchmark task whose gold problem is in
the meta-domain's vocabulary (data/bench/*/*/gold/problem.pddl, when present), and synthetic
scale-ups of the demo (k copies of its objects, marked "synthetic").

    python benchmarks/online_filtering.py [--repeats 3] [--scale 2 3] [--search astar-lmcut]
"""

from __future__ import annotations

import argparse
import re
import statistics
import sys
from dataclasses import dataclass, replace
from pathlib import Path

from unidomain.domains import read_domain_folder
from unidomain.online.filtering import filter_domain
from unidomain.pddl import Atom, Literal, Problem, read_problem
from unidomain.pddl.model import Domain
from unidomain.planner import Limits, solve

ROOT = Path(__file__).resolve().parents[1]
META = ROOT / "data" / "meta"
_EXPANDED = re.compile(r"Expanded (\d+) state\(s\)\.")
_GROUND = re.compile(r"Translator operators: (\d+)")


@dataclass(frozen=True)
class Row:
    """One task's measurements."""

    task: str
    kept: int
    total: int
    cost_compact: int | None
    cost_full: int | None
    time_compact: float
    time_full: float
    expanded_compact: int | None
    expanded_full: int | None
    ground_compact: int | None
    ground_full: int | None


def scaled(problem: Problem, k: int) -> Problem:
    """The problem with every object copied k times (suffix _1.._k), init and goal likewise."""

    def rename(i: int, name: str) -> str:
        return f"{name}_{i}" if name in problem.objects else name

    objects = {rename(i, o): t for i in range(1, k + 1) for o, t in problem.objects.items()}
    init = frozenset(
        Atom(a.predicate, tuple(rename(i, x) for x in a.args))
        for i in range(1, k + 1)
        for a in problem.init
        if a.args or i == 1
    )
    goal = frozenset(
        Literal(Atom(g.predicate, tuple(rename(i, x) for x in g.args)), g.positive)
        for i in range(1, k + 1)
        for g in problem.goal
        if g.args or i == 1
    )
    return replace(problem, name=f"{problem.name}-x{k}", objects=objects, init=init, goal=goal)


def tasks(scales: list[int]) -> list[tuple[str, Problem]]:
    """The shipped tasks and the synthetic scale-ups of the demo."""
    demo = read_problem(ROOT / "data" / "demo" / "problem.pddl")
    found = [("demo", demo)]
    for gold in sorted((ROOT / "data" / "bench").glob("*/*/gold/problem.pddl")):
        found.append((f"{gold.parents[2].name}/{gold.parents[1].name}", read_problem(gold)))
    found += [(f"demo x{k} (synthetic)", scaled(demo, k)) for k in scales]
    return found


def expanded(log: str) -> int | None:
    """The last expanded-state count in a Fast Downward search log."""
    counts = _EXPANDED.findall(log)
    return int(counts[-1]) if counts else None


def ground_operators(log: str) -> int | None:
    """How many ground actions the translator kept (after its own relevance analysis)."""
    counts = _GROUND.findall(log)
    return int(counts[-1]) if counts else None


def measure(
    name: str, full: Domain, problem: Problem, search: str, limits: Limits, repeats: int
) -> Row:
    """Solve on the compact and the full domain, alternating, `repeats` times each."""
    compact, record = filter_domain(full, problem)
    times: dict[str, list[float]] = {"compact": [], "full": []}
    last = {}
    solve(full, problem, search, limits=limits)  # untimed warm-up (file cache, imports)
    for _ in range(repeats):
        for which, domain in (("compact", compact), ("full", full)):
            res = solve(domain, problem, search, limits=limits)
            times[which].append(res.time_s)
            last[which] = res
    return Row(
        name,
        len(record.kept),
        record.total,
        last["compact"].cost,
        last["full"].cost,
        statistics.median(times["compact"]),
        statistics.median(times["full"]),
        expanded(last["compact"].search_log),
        expanded(last["full"].search_log),
        ground_operators(last["compact"].translator_log),
        ground_operators(last["full"].translator_log),
    )


def _ratio(a: float | None, b: float | None) -> str:
    if a is None or b is None or b == 0:
        return "-"
    return f"{a / b:.2f}"


def main(argv: list[str] | None = None) -> int:
    """Run and print the table (ratios are compact / full: below 1 means filtering helps)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--scale", type=int, nargs="*", default=[2, 3])
    parser.add_argument("--search", default="astar-lmcut")
    parser.add_argument("--time-limit", type=float, default=120.0)
    args = parser.parse_args(argv)
    full = read_domain_folder(META).domain
    limits = Limits(args.time_limit, 2048)
    head = (
        f"{'task':<26} {'ops kept':>9} {'cost c/f':>9} {'time c (s)':>11} {'time f (s)':>11} "
        f"{'ratio':>6} {'exp c':>9} {'exp f':>9} {'ratio':>6} {'ground c/f':>11}"
    )
    print(f"search {args.search}, medians of {args.repeats} runs; ratio = compact / full")
    print(head)
    print("-" * len(head))
    rows = []
    for name, problem in tasks(args.scale):
        row = measure(name, full, problem, args.search, limits, args.repeats)
        rows.append(row)
        print(
            f"{row.task:<26} {f'{row.kept}/{row.total}':>9} "
            f"{f'{row.cost_compact}/{row.cost_full}':>9} {row.time_compact:>11.3f} "
            f"{row.time_full:>11.3f} {_ratio(row.time_compact, row.time_full):>6} "
            f"{row.expanded_compact!s:>9} {row.expanded_full!s:>9} "
            f"{_ratio(row.expanded_compact, row.expanded_full):>6} "
            f"{f'{row.ground_compact}/{row.ground_full}':>11}",
            flush=True,
        )
    t_c = sum(r.time_compact for r in rows)
    t_f = sum(r.time_full for r in rows)
    print("-" * len(head))
    print(f"{'total':<26} {'':>9} {'':>9} {t_c:>11.3f} {t_f:>11.3f} {_ratio(t_c, t_f):>6}")
    same = all(r.cost_compact == r.cost_full for r in rows)
    print(f"optimal costs equal on both domains: {'yes' if same else 'NO'}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
