"""The benchmark suite on disk (DESIGN.md §8): generate it from a seed, and read it back.

`python -m unidomain.bench.suite -o data/bench` regenerates the shipped suite byte for byte
(`--only ID` for some tasks). Each task folder holds task.json, scene.png, scene.txt, world/
(reference domain, its skill annotations, reference problem) and gold/problem.pddl (the task in
the shipped meta-domain's vocabulary) when the meta-domain can express it.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from unidomain.bench.generators import CLASSES, TaskSpec, make_task, task_ids
from unidomain.bench.scenes import describe, gold_problem, reference_problem, render
from unidomain.bench.world import world_domain, world_meta
from unidomain.domains import DomainMeta, read_domain_folder, write_domain_folder
from unidomain.errors import InputError
from unidomain.files import (
    atomic_write_bytes,
    atomic_write_json,
    atomic_write_text,
    read_json,
    read_text_limited,
)
from unidomain.inputs import check_name
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.reader import parse_problem, read_text
from unidomain.pddl.simulate import Simulator
from unidomain.pddl.writer import write_problem
from unidomain.planner import DEFAULT_OPTIMAL, PlanStatus, solve

DEFAULT_SEED = 13
"""The seed of the shipped suite (data/bench)."""
OPTIMAL_SEARCH = DEFAULT_OPTIMAL
GOLD_NOTE = "gold_missing.txt"


@dataclass
class Task:
    """One task read from the suite: its files and what task.json says."""

    id: str
    cls: str
    instruction: str
    optimal_cost: int
    source: str
    path: Path
    world: Domain
    world_meta: DomainMeta
    problem: Problem

    @property
    def gold(self) -> Path | None:
        """gold/problem.pddl, when the task has one."""
        p = self.path / "gold" / "problem.pddl"
        return p if p.is_file() else None

    @property
    def image(self) -> Path | None:
        """scene.png, when present."""
        p = self.path / "scene.png"
        return p if p.is_file() else None

    @property
    def scene_text(self) -> str:
        """scene.txt, or empty."""
        p = self.path / "scene.txt"
        return read_text_limited(p) if p.is_file() else ""


def optimal_cost(domain: Domain, problem: Problem, search: str = OPTIMAL_SEARCH) -> int:
    """c*: the cost of an optimal plan; InputError when the planner proves none or fails."""
    res = solve(domain, problem, search)
    if res.status is not PlanStatus.SOLVED_OPTIMALLY or res.cost is None:
        raise InputError(f"{problem.name}: no optimal plan ({res.status.value}: {res.reason})")
    return res.cost


def _problem_name(task_id: str) -> str:
    return task_id.replace("_", "-")


def write_task(root: Path, spec: TaskSpec) -> dict[str, Any]:
    """Solve and write one task folder under root/<class>/<id>; its task.json as a dict."""
    folder = root / spec.cls / spec.id
    domain = world_domain()
    problem = reference_problem(spec.scene, _problem_name(spec.id))
    cost = optimal_cost(domain, problem)
    if cost == 0:
        raise InputError(f"{spec.id}: the goal already holds in the initial state")
    write_domain_folder(folder / "world", domain, world_meta())
    atomic_write_text(folder / "world" / "problem.pddl", write_problem(problem))
    gold, why = gold_problem(spec.scene, _problem_name(spec.id))
    gold_dir = folder / "gold"
    if gold is not None:
        atomic_write_text(gold_dir / "problem.pddl", write_problem(gold))
        (gold_dir / GOLD_NOTE).unlink(missing_ok=True)
    else:
        atomic_write_text(gold_dir / GOLD_NOTE, why + "\n")
        (gold_dir / "problem.pddl").unlink(missing_ok=True)
    atomic_write_text(folder / "scene.txt", describe(spec.scene))
    atomic_write_bytes(folder / "scene.png", render(spec.scene))
    info = {
        "id": spec.id,
        "class": spec.cls,
        "instruction": spec.instruction,
        "optimal_cost": cost,
        "source": spec.source,
    }
    atomic_write_json(folder / "task.json", info)
    return info


def generate_suite(
    root: Path,
    seed: int = DEFAULT_SEED,
    only: list[str] | None = None,
    progress: Callable[[str, int, int], None] | None = None,
) -> list[dict[str, Any]]:
    """Write every task (or those in `only`) of the suite drawn from `seed`; their task.json."""
    todo = [(c, t) for c, t in task_ids() if not only or t in only]
    unknown = sorted(set(only or []) - {t for _, t in task_ids()})
    if unknown:
        raise InputError(f"unknown task id(s): {', '.join(unknown)}")
    out = []
    for done, (cls, task_id) in enumerate(todo, start=1):
        out.append(write_task(root, make_task(cls, task_id, seed)))
        if progress is not None:
            progress(task_id, done, len(todo))
    return out


# -- reading ---------------------------------------------------------------------------------
_KEYS = ("id", "class", "instruction", "optimal_cost", "source")


def read_task(folder: Path) -> Task:
    """Read one task folder; errors name the file and what is wrong."""
    path = folder / "task.json"
    if not path.exists():
        raise InputError(f"{folder}: not a task folder (no task.json)")
    info = read_json(path)
    if not isinstance(info, dict) or any(k not in info for k in _KEYS):
        raise InputError(f"{path}: expected an object with keys {', '.join(_KEYS)}")
    cost = info["optimal_cost"]
    if not isinstance(cost, int) or isinstance(cost, bool) or cost < 0:
        raise InputError(f"{path}: optimal_cost must be a non-negative integer")
    check_name(info["id"], f"{path}: id")
    world = read_domain_folder(folder / "world")
    if world.meta is None:
        raise InputError(f"{folder / 'world'}: no domain.meta.json (skill annotations)")
    prob_path = folder / "world" / "problem.pddl"
    res = parse_problem(read_text(prob_path), str(prob_path), lenient=True)
    if not isinstance(res.model, Problem) or not res.ok:
        first = next((d for d in res.diagnostics if d.is_error), None)
        raise InputError(str(first) if first else f"{prob_path}: not a PDDL problem")
    if cost == 0 and Simulator(world.domain, res.model).unmet_goals():
        raise InputError(
            f"{path}: optimal_cost is 0 but the goal of {prob_path} does not hold initially"
        )
    return Task(
        str(info["id"]),
        str(info["class"]),
        str(info["instruction"]),
        int(info["optimal_cost"]),
        str(info["source"]),
        folder,
        world.domain,
        world.meta,
        res.model,
    )


def read_suite(root: Path) -> list[Task]:
    """Every task under root (root/<class>/<id>/task.json, or root itself a task), sorted."""
    if (root / "task.json").is_file():
        return [read_task(root)]
    if not root.is_dir():
        raise InputError(f"{root}: suite folder not found")
    folders = sorted(
        {p.parent for p in root.glob("*/*/task.json")}
        | {p.parent for p in root.glob("*/task.json")}
    )
    if not folders:
        raise InputError(f"{root}: no task folders (expected <class>/<task id>/task.json)")
    tasks = [read_task(f) for f in folders]
    first: dict[str, Path] = {}
    for task in tasks:
        if task.id in first:
            raise InputError(
                f"task id {task.id!r} appears twice in the suite: {first[task.id]} and "
                f"{task.path} (each task.json needs its own id)"
            )
        first[task.id] = task.path
    order = {c: i for i, c in enumerate(CLASSES)}
    return sorted(tasks, key=lambda t: (order.get(t.cls, len(order)), t.cls, t.id))


def main(argv: list[str] | None = None) -> int:
    """`python -m unidomain.bench.suite -o DIR [--seed N] [--only ID ...]`."""
    parser = argparse.ArgumentParser(
        prog="python -m unidomain.bench.suite",
        description="Regenerate the benchmark suite (byte for byte for the same seed). "
        "Exit codes: 0 written, 2 bad arguments or a task without an optimal plan.",
    )
    parser.add_argument("-o", "--out", type=Path, required=True, help="suite folder")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED, help="suite seed")
    parser.add_argument("--only", nargs="*", default=None, help="task ids to write")
    args = parser.parse_args(argv)

    def line(label: str, done: int, total: int) -> None:
        print(f"[{done}/{total}] {label}", file=sys.stderr)

    try:
        infos = generate_suite(args.out, args.seed, args.only, line)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"{len(infos)} task(s) written to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
