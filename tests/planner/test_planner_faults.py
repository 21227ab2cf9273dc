"""Fault suite for child processes: signals to `unidomain solve` and to its planner.

Each test runs the CLI (or a script) with TMPDIR pointing at a folder the test owns, on a task
that keeps blind A* busy for a minute, and checks after the fault: the documented exit code, a
one-line message, no process whose command line names the temporary folder, and nothing left
in it. SIGKILL of the parent cannot be forwarded: the watchdog of `unidomain.processes` must
still kill the planner and remove the folder.
"""

from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from unidomain import processes
from unidomain.pddl.reader import read_domain, read_problem
from unidomain.planner import Limits, PlanStatus, solve_many

ROOT = Path(__file__).resolve().parents[2]
BLOCKS = ROOT / "data" / "examples" / "blocks"

pytestmark = pytest.mark.skipif(
    not sys.platform.startswith("linux"), reason="reads /proc and uses process groups"
)


def tower(n: int = 14) -> str:
    """Reverse an n-block tower: blind A* needs far longer than these tests wait."""
    blocks = [f"b{i}" for i in range(n)]
    on = " ".join(f"(on {a} {b})" for a, b in itertools.pairwise(blocks))
    goal = " ".join(f"(on {b} {a})" for a, b in itertools.pairwise(blocks))
    return (
        f"(define (problem tower) (:domain blocks) (:objects {' '.join(blocks)} - block)"
        f" (:init (handempty) (clear b0) (ontable {blocks[-1]}) {on})"
        f" (:goal (and {goal})))"
    )


def naming(folder: Path) -> dict[int, str]:
    """Live processes whose command line names `folder` (zombies have none)."""
    mark = str(folder) + os.sep
    found: dict[int, str] = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if mark in cmdline:
            found[int(entry.name)] = cmdline
    return found


def wait_for(check: Callable[[], bool], timeout: float = 20.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if check():
            return True
        time.sleep(0.05)
    return check()


@pytest.fixture
def work(tmp_path: Path) -> tuple[Path, Path, dict[str, str]]:
    """(TMPDIR folder, tower problem file, environment with TMPDIR set)."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    problem = tmp_path / "tower.pddl"
    problem.write_text(tower())
    env = dict(os.environ, TMPDIR=str(tmp), PYTHONUNBUFFERED="1")
    return tmp, problem, env


def start_solve(problem: Path, env: dict[str, str], *extra: str) -> subprocess.Popen[str]:
    cmd = [sys.executable, "-m", "unidomain", "solve", "--search", "astar-blind"]
    cmd += ["--time-limit", "120", *extra, str(BLOCKS / "domain.pddl"), str(problem)]
    return subprocess.Popen(
        cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def search_running(tmp: Path) -> bool:
    """The search binary (started after the translator) runs in the temporary folder."""
    return any("--internal-plan-file" in c for c in naming(tmp).values())


def assert_clean(tmp: Path) -> None:
    assert wait_for(lambda: not naming(tmp)), f"orphan planner processes: {naming(tmp)}"
    assert wait_for(lambda: not any(tmp.iterdir())), f"left behind: {list(tmp.iterdir())}"


def run_until_search(problem: Path, env: dict[str, str], tmp: Path) -> subprocess.Popen[str]:
    proc = start_solve(problem, env)
    if not wait_for(lambda: search_running(tmp) or proc.poll() is not None, timeout=60):
        proc.kill()
        pytest.fail("the planner's search never started")
    assert proc.poll() is None, proc.communicate()
    return proc


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_signal_to_solve_stops_planner_and_removes_folder(
    work: tuple[Path, Path, dict[str, str]], sig: signal.Signals, code: int
) -> None:
    tmp, problem, env = work
    proc = run_until_search(problem, env, tmp)
    assert len(naming(tmp)) >= 2  # driver and search
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == code, (out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and f"interrupted by {sig.name}" in lines[0], err
    assert "Traceback" not in err and out == ""
    assert_clean(tmp)


def test_sigkill_of_solve_still_kills_planner_via_watchdog(
    work: tuple[Path, Path, dict[str, str]],
) -> None:
    tmp, problem, env = work
    proc = run_until_search(problem, env, tmp)
    planners = list(naming(tmp))
    proc.kill()
    proc.communicate(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    assert_clean(tmp)
    assert all(_gone(pid) for pid in planners)


@pytest.mark.parametrize("victim", ["driver", "search"])
def test_killed_planner_is_an_error_and_leaves_nothing(
    work: tuple[Path, Path, dict[str, str]], victim: str
) -> None:
    tmp, problem, env = work
    proc = start_solve(problem, env, "--json")
    assert wait_for(lambda: search_running(tmp) or proc.poll() is not None, timeout=60)
    mark = "fast-downward.py" if victim == "driver" else "--internal-plan-file"
    pid = next(p for p, c in naming(tmp).items() if mark in c)
    os.kill(pid, signal.SIGKILL)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 1, (out, err)
    result = json.loads(out)
    assert result["status"] == "error" and result["plan"] == []
    assert "signal 9" in result["reason"] or result["exit_code"] not in (0, None)
    assert_clean(tmp)


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, -15)])
def test_interrupted_solve_many_stops_every_planner(
    work: tuple[Path, Path, dict[str, str]], sig: signal.Signals, code: int
) -> None:
    """The library: Ctrl-C while `solve_many` runs planners in threads cleans up in `finally`;
    SIGTERM with Python's default action (no handler) leaves it to the watchdog."""
    tmp, problem, env = work
    script = textwrap.dedent(
        f"""
        import signal, sys
        # Ctrl-C as a terminal sends it, whatever this process inherited: a parent that ignores
        # or blocks SIGINT passes that on, and Python then installs no KeyboardInterrupt.
        print("inherited", signal.getsignal(signal.SIGINT), signal.pthread_sigmask(
            signal.SIG_BLOCK, []), flush=True)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {{signal.SIGINT}})
        from unidomain.pddl.reader import read_domain, read_problem
        from unidomain.planner import Limits, solve_many
        dom = read_domain({str(BLOCKS / "domain.pddl")!r})
        prob = read_problem({str(problem)!r})
        print("start", flush=True)
        try:
            solve_many([(dom, prob)] * 4, "astar-blind", Limits(120), workers=2)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(130)
        """
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", script], env=env, stdout=subprocess.PIPE, text=True
    )
    two = lambda: sum("--internal-plan-file" in c for c in naming(tmp).values()) >= 2  # noqa: E731
    assert wait_for(lambda: two() or proc.poll() is not None, timeout=60)
    proc.send_signal(sig)
    try:
        out, _ = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
        raise AssertionError(f"solve_many did not stop; its output: {out!r}") from None
    assert proc.returncode == code, out
    assert ("interrupted" in out) == (sig == signal.SIGINT)
    assert_clean(tmp)


def test_concurrent_solves_each_clean_up(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    dom = read_domain(BLOCKS / "domain.pddl")
    small = read_problem(BLOCKS / "three-blocks.pddl")
    eight = read_problem(BLOCKS / "eight-blocks.pddl")
    tasks = [(dom, eight), (dom, small), (dom, eight), (dom, small)]
    results = solve_many(tasks, "astar-lmcut", Limits(60), workers=3)
    assert [r.cost for r in results] == [24, 6, 24, 6]
    assert all(r.status is PlanStatus.SOLVED_OPTIMALLY for r in results)
    assert list(tmp_path.iterdir()) == [] and not naming(tmp_path)
    assert processes.live_groups() == []


def test_run_child_kills_what_the_child_left_in_its_group(tmp_path: Path) -> None:
    marker = tmp_path / "pid"
    done = processes.run_child(["sh", "-c", f"sleep 60 & echo $! > {marker}; echo started"])
    assert done.returncode == 0 and "started" in done.output
    pid = int(marker.read_text())
    assert wait_for(lambda: _gone(pid), timeout=5)


def _gone(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return True
    return state == "Z"


def test_run_child_timeout_kills_the_group() -> None:
    start = time.monotonic()
    done = processes.run_child(["sh", "-c", "sleep 60 & sleep 60"], timeout_s=0.5)
    assert done.timed_out and done.returncode == -signal.SIGKILL
    assert time.monotonic() - start < 10


def test_no_new_child_while_stopping() -> None:
    processes.stop_all(signal.SIGTERM)
    try:
        with pytest.raises(processes.Interrupted) as info:
            processes.run_child(["true"])
        assert info.value.exit_code == 143 and "SIGTERM" in str(info.value)
    finally:
        processes.clear_stop()
    assert processes.run_child(["true"]).returncode == 0
