"""Limits and outputs of `solve` (issue 9 items 6, 7, 15; issue 8 registries and defaults)."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import typer

from unidomain.errors import InputError
from unidomain.planner import (
    DEFAULT_LIMITS,
    MIN_TIME_S,
    PLANNERS,
    SEARCHES,
    Limits,
    PlannerRun,
    PlanStatus,
    commands,
    get_planner,
    outputs,
    solve_files,
)
from unidomain.planner.fast_downward import RawRun, result_status, time_limit_args
from unidomain.planner.outputs import solve_and_write

ROOT = Path(__file__).resolve().parents[2]
BLOCKS = ROOT / "data" / "examples" / "blocks"
DOMAIN, EIGHT = BLOCKS / "domain.pddl", BLOCKS / "eight-blocks.pddl"


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "unidomain", "solve", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )


# --- item 6: memory exhaustion anywhere is memout -------------------------------------------


def test_tiny_memory_limit_is_memout_not_error() -> None:
    p = cli("--json", "--memory-limit", "16", str(DOMAIN), str(BLOCKS / "three-blocks.pddl"))
    out = json.loads(p.stdout)
    assert out["status"] == "memout" and p.returncode == 1, out
    assert "out of memory" in out["reason"] and "16 MB" in out["reason"]


@pytest.mark.parametrize(
    ("code", "log", "status"),
    [
        (30, "Traceback ...\nMemoryError\n", PlanStatus.MEMOUT),
        (35, "MemoryError\n", PlanStatus.MEMOUT),
        (32, "INFO     Running search\nterminate called: std::bad_alloc\n", PlanStatus.MEMOUT),
        (22, "INFO     Running search\n", PlanStatus.MEMOUT),
        (30, "Traceback ...\nKeyError: 'x'\n", PlanStatus.ERROR),
        (31, "translator input error\n", PlanStatus.INPUT_ERROR),
        (23, "INFO     Running search\n", PlanStatus.TIMEOUT),
    ],
)
def test_backend_maps_memory_exhaustion_from_the_log(
    code: int, log: str, status: PlanStatus
) -> None:
    got, reason = result_status(RawRun(code, [], log), optimal=True, limits=Limits(10, 64))
    assert got is status and reason


# --- item 7: small time limits ----------------------------------------------------------------


def test_one_second_limit_solves_a_quick_task() -> None:
    p = cli("--json", "--time-limit", "1", str(DOMAIN), str(EIGHT))
    out = json.loads(p.stdout)
    assert out["status"] == "solved_optimally" and out["cost"] == 24, out
    assert p.returncode == 0


@pytest.mark.parametrize("limit", [1, 1.5, 2, 300])
def test_each_component_gets_at_least_a_second(limit: float) -> None:
    args = time_limit_args(Limits(limit))
    values = {args[i]: int(args[i + 1].rstrip("s")) for i in range(0, len(args), 2)}
    # The driver rounds a component's share down to whole seconds: it must never reach 0.
    assert values["--translate-time-limit"] >= max(1, limit)
    assert values["--search-time-limit"] >= max(1, limit)
    assert values["--overall-time-limit"] > values["--translate-time-limit"]


@pytest.mark.parametrize("bad", [0, 0.5, -3, float("nan"), float("inf")])
def test_unusable_time_limit_is_an_input_error(bad: float) -> None:
    with pytest.raises(InputError, match="time limit"):
        Limits(bad)


def test_cli_limit_below_minimum_exits_2_with_the_reason() -> None:
    p = cli("--time-limit", "0", str(DOMAIN), str(EIGHT))
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert f"minimum of {MIN_TIME_S:g} s" in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_memory_limit_must_be_positive() -> None:
    with pytest.raises(InputError, match="memory limit"):
        Limits(10, 0)


# --- item 15: outputs checked before the work, result kept when a write fails ------------------


class _CountingPlanner:
    """The real backend, counting its calls (so a test sees whether the work started)."""

    name = "fast-downward"

    def __init__(self) -> None:
        self.inner = get_planner()
        self.calls = 0

    @property
    def version(self) -> str:
        return self.inner.version

    def run(self, domain_text, problem_text, config, limits):  # type: ignore[no-untyped-def]
        self.calls += 1
        return self.inner.run(domain_text, problem_text, config, limits)


def test_plan_out_naming_a_folder_fails_before_the_planner(tmp_path: Path) -> None:
    backend = _CountingPlanner()
    with pytest.raises(InputError, match="is a folder"):
        solve_and_write(DOMAIN, EIGHT, plan_out=tmp_path, planner=backend)
    assert backend.calls == 0
    p = cli("--plan-out", str(tmp_path), str(DOMAIN), str(EIGHT))
    assert p.returncode == 2 and p.stdout == "" and "is a directory" in p.stderr
    assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_logs_naming_a_file_fails_before_the_planner(tmp_path: Path) -> None:
    target = tmp_path / "logs.txt"
    target.write_text("x")
    p = cli("--logs", str(target), str(DOMAIN), str(EIGHT))
    assert p.returncode == 2 and p.stdout == "" and "is a file" in p.stderr
    assert target.read_text() == "x"


def _unwritable_folder(tmp_path: Path) -> Path:
    """A folder no file can be created in: /proc as root (modes do not stop root)."""
    if os.geteuid() == 0:
        return Path("/proc")
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    return folder


def test_plan_out_in_unwritable_folder_fails_before_the_planner(tmp_path: Path) -> None:
    target = _unwritable_folder(tmp_path) / "sub" / "plan.txt"
    backend = _CountingPlanner()
    with pytest.raises(InputError, match="cannot write the plan"):
        solve_and_write(DOMAIN, EIGHT, plan_out=target, planner=backend)
    assert backend.calls == 0
    p = cli("--json", "--plan-out", str(target), str(DOMAIN), str(EIGHT))
    assert p.returncode == 2 and p.stdout == "" and "Traceback" not in p.stderr


def test_write_failure_after_the_plan_keeps_the_result(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def read_only(path: object, text: str) -> None:
        del path, text
        raise OSError(errno.EROFS, "Read-only file system")

    monkeypatch.setattr(outputs, "atomic_write_text", read_only)
    with pytest.raises(typer.Exit) as info:
        commands.solve(
            DOMAIN,
            EIGHT,
            optimal=True,
            search=None,
            time_limit=None,
            memory_limit=None,
            json_out=True,
            strict=False,
            plan_out=tmp_path / "plan.txt",
            logs=tmp_path / "logs",
        )
    assert info.value.exit_code == 2
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["status"] == "solved_optimally" and len(out["plan"]) == 24
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and "cannot write the plan" in err[0] and "Read-only" in err[0]
    assert "the translator log" in err[0]


def test_outputs_are_written(tmp_path: Path) -> None:
    outcome = solve_and_write(
        DOMAIN, EIGHT, plan_out=tmp_path / "a" / "plan.txt", logs=tmp_path / "logs"
    )
    assert outcome.write_errors == [] and outcome.result.cost == 24
    assert len((tmp_path / "a" / "plan.txt").read_text().splitlines()) >= 24
    assert "Running search" in (tmp_path / "logs" / outputs.SEARCH_LOG).read_text()


# --- issue 8: registries, one default each, --search -----------------------------------------


def test_search_registry_feeds_the_help() -> None:
    p = subprocess.run(
        [sys.executable, "-m", "unidomain", "solve", "--help"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
        env=dict(os.environ, COLUMNS="200"),
    )
    assert p.returncode == 0
    for name in SEARCHES:
        assert name in p.stdout
    for code in ("0 plan found", "1 unsolvable", "2 input error", "130 interrupted"):
        assert code in p.stdout
    assert "--search" in p.stdout and "--config" not in p.stdout
    assert f"default {DEFAULT_LIMITS.time_s:g}" in p.stdout


def test_unknown_search_is_an_input_error() -> None:
    p = cli("--search", "nope", str(DOMAIN), str(EIGHT))
    assert p.returncode == 2 and "astar-lmcut" in p.stderr


def test_planner_registry_and_a_new_backend_in_one_class() -> None:
    assert "fast-downward" in PLANNERS and get_planner().name == "fast-downward"
    with pytest.raises(InputError, match="fast-downward"):
        get_planner("nope")

    class Replay:
        """A backend that replays a stored plan: one class, no change to solve."""

        name = "replay"
        version = "1"

        def run(self, domain_text, problem_text, config, limits):  # type: ignore[no-untyped-def]
            del domain_text, problem_text, config, limits
            plan = (BLOCKS / "three-blocks.plan").read_text()
            return PlannerRun(PlanStatus.SOLVED_SATISFICING, plans=[plan])

    res = solve_files(DOMAIN, BLOCKS / "three-blocks.pddl", "lama-first", planner=Replay())
    assert res.status is PlanStatus.SOLVED_SATISFICING and res.planner["name"] == "replay"


def test_defaults_live_once() -> None:
    """300 s / 4096 MB and the default search names are written once in the planner."""
    src = ROOT / "src" / "unidomain" / "planner"
    text = "\n".join(p.read_text() for p in sorted(src.glob("*.py")))
    assert text.count("300.0") == 1 and text.count("4096") == 1
    assert text.count('"lama-first"') == 1 and text.count('"astar-lmcut"') == 1
