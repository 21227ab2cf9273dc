"""The shipped suite: its shape, regeneration byte for byte, solvable reference problems with c*
confirmed by a second optimal search, and gold problems the meta-domain solves."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from bench_testutil import META, SUITE

from unidomain.bench.evaluate import evaluate_text
from unidomain.bench.generators import CLASSES, TASKS_PER_CLASS
from unidomain.bench.suite import DEFAULT_SEED, generate_suite, read_suite, read_task
from unidomain.bench.world import world_domain, world_meta
from unidomain.domains import SKILLS, read_domain_folder
from unidomain.pddl.reader import parse_problem, read_text
from unidomain.planner import PlanStatus, solve

SAMPLE = ["blocks_03", "desktop_07", "kitchen_01", "combo_12"]


def test_suite_shape() -> None:
    tasks = read_suite(SUITE)
    assert len(tasks) == len(CLASSES) * TASKS_PER_CLASS == 100
    for cls in CLASSES:
        assert sum(t.cls == cls for t in tasks) == TASKS_PER_CLASS
    for task in tasks:
        info = json.loads((task.path / "task.json").read_text())
        assert sorted(info) == ["class", "id", "instruction", "optimal_cost", "source"]
        assert task.path.name == task.id and task.path.parent.name == task.cls
        assert info["optimal_cost"] > 0
        assert (task.path / "scene.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert (task.path / "scene.txt").read_text().strip()
        assert (task.path / "gold" / "problem.pddl").is_file() != (
            task.path / "gold" / "gold_missing.txt"
        ).is_file()
    ids = {t.id: t for t in tasks}
    assert ids["blocks_01"].optimal_cost == 24  # the paper's 8-block task
    assert ids["kitchen_01"].source.startswith("paper")


def test_world_is_written_in_the_sixteen_skills() -> None:
    meta = world_meta()
    domain = world_domain()
    assert set(meta.operators) == set(domain.operators)
    verbs = set()
    for name, info in meta.operators.items():
        assert info.skill is not None and info.skill.verb in SKILLS
        params = set(domain.operators[name].parameter_names)
        assert info.skill.object in params
        assert info.skill.target is None or info.skill.target in params
        verbs.add(info.skill.verb)
    assert verbs == set(SKILLS)
    shipped = read_domain_folder(SUITE / "Kitchen" / "kitchen_01" / "world")
    assert shipped.domain == domain and shipped.meta is not None
    assert shipped.meta.to_json() == meta.to_json()


def test_regenerates_byte_for_byte(tmp_path: Path) -> None:
    only = ["blocks_01", "blocks_25", "desktop_05", "kitchen_04", "combo_09"]
    generate_suite(tmp_path, DEFAULT_SEED, only)
    written = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*") if p.is_file())
    assert len(written) == 5 * 7
    for rel in written:
        assert (tmp_path / rel).read_bytes() == (SUITE / rel).read_bytes(), rel


def _check_task(task_id: str, second: str) -> None:
    task = read_task(next(SUITE.glob(f"*/{task_id}")))
    res = solve(task.world, task.problem, second)
    assert res.status is PlanStatus.SOLVED_OPTIMALLY, (task_id, res.reason)
    assert res.cost == task.optimal_cost, task_id
    # the optimal plan succeeds in the evaluator, as PDDL steps and as skill calls
    assert res.plan is not None
    ev = evaluate_text(task, "\n".join(res.plan.lines()))
    assert ev.success and ev.cost == task.optimal_cost, (task_id, ev.failure)
    calls = "\n".join(s["call"] for s in ev.steps)
    again = evaluate_text(task, calls)
    assert again.success and [s["action"] for s in again.steps] == [s["action"] for s in ev.steps]
    if task.gold is not None:
        meta = read_domain_folder(META)
        gold = parse_problem(read_text(task.gold), str(task.gold)).model
        assert gold is not None
        assert solve(meta.domain, gold, "astar-lmcut").status.solved, task_id


@pytest.mark.parametrize("task_id", SAMPLE)
def test_sample_solvable_and_c_star_confirmed(task_id: str) -> None:
    _check_task(task_id, "astar-blind")


@pytest.mark.slow
@pytest.mark.parametrize(
    "task_id",
    [f"{p}_{i:02d}" for p in ("blocks", "desktop", "kitchen", "combo") for i in range(1, 26)],
)
def test_every_task_solvable_and_c_star_confirmed(task_id: str) -> None:
    _check_task(task_id, "astar-ms")
