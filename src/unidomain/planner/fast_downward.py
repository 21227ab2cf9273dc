"""Fast Downward backend: runs the driver of the `up-fast-downward` wheel as a subprocess."""

from __future__ import annotations

import importlib.util
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

from unidomain.errors import PlannerError
from unidomain.planner.configs import PlannerConfig
from unidomain.planner.result import Limits, PlanStatus

# Fast Downward's documented exit codes (driver/returncodes.py).
_EXIT_STATUS: dict[int, PlanStatus] = {
    10: PlanStatus.UNSOLVABLE,
    11: PlanStatus.UNSOLVABLE,
    12: PlanStatus.UNSOLVABLE,
    13: PlanStatus.UNSOLVABLE,
    20: PlanStatus.MEMOUT,
    21: PlanStatus.TIMEOUT,
    22: PlanStatus.MEMOUT,
    23: PlanStatus.TIMEOUT,
    24: PlanStatus.TIMEOUT,
    30: PlanStatus.ERROR,
    31: PlanStatus.INPUT_ERROR,
    32: PlanStatus.ERROR,
    33: PlanStatus.INPUT_ERROR,
    34: PlanStatus.INPUT_ERROR,
    35: PlanStatus.ERROR,
    36: PlanStatus.INPUT_ERROR,
    37: PlanStatus.INPUT_ERROR,
}
_EXIT_REASON: dict[int, str] = {
    1: "plan found, then out of memory",
    2: "plan found, then out of time",
    3: "plan found, then out of memory and time",
    10: "the translator proved the task unsolvable",
    11: "the search proved the task unsolvable",
    12: "the search space was exhausted without a plan (incomplete search)",
    13: "no plan within the cost bound",
    20: "translator out of memory",
    21: "translator out of time",
    22: "search out of memory",
    23: "search out of time",
    24: "search out of memory and time",
    30: "translator critical error",
    31: "translator input error",
    32: "search critical error",
    33: "search input error",
    34: "search configuration unsupported",
    35: "driver critical error",
    36: "driver input error",
    37: "driver unsupported",
}
_SEARCH_MARK = "INFO     Running search"


@cache
def driver_path() -> Path:
    """The `fast-downward.py` driver inside the installed `up_fast_downward` package."""
    # Locate the package without importing it: its __init__ imports unified-planning,
    # which we do not need.
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise PlannerError("Fast Downward is not installed: pip install up-fast-downward")
    base = Path(next(iter(spec.submodule_search_locations)))
    path = base / "downward" / "fast-downward.py"
    if not path.is_file():
        raise PlannerError(f"Fast Downward driver not found at {path}")
    return path


@cache
def planner_version() -> str:
    """The Fast Downward release, read from the driver's version file (no subprocess)."""
    version_file = driver_path().parent / "driver" / "version.py"
    try:
        m = re.search(r'__version__\s*=\s*"([^"]+)"', version_file.read_text())
    except OSError:
        m = None
    return m.group(1) if m else "unknown"


@dataclass
class RawRun:
    """What one driver call produced, before interpretation."""

    exit_code: int | None
    plans: list[str] = field(default_factory=list)  # plan file texts, best (last) at the end
    log: str = ""
    time_s: float = 0.0
    killed_by_us: bool = False

    @property
    def translator_log(self) -> str:
        """The part of the log before the search started."""
        return self.log.split(_SEARCH_MARK, 1)[0]

    @property
    def search_log(self) -> str:
        """The part of the log from the search on."""
        parts = self.log.split(_SEARCH_MARK, 1)
        return _SEARCH_MARK + parts[1] if len(parts) == 2 else ""


class FastDownward:
    """Runs Fast Downward on PDDL text, each call in a fresh temporary directory."""

    name = "fast-downward"

    def __init__(self, python: str | None = None, driver: Path | None = None):
        self.python = python or sys.executable
        self.driver = driver or driver_path()

    @property
    def version(self) -> str:
        """The planner's version string."""
        return planner_version()

    def command(
        self,
        domain_file: Path,
        problem_file: Path,
        config: PlannerConfig,
        limits: Limits,
        workdir: Path,
    ) -> list[str]:
        """The driver command line: driver options first, then the PDDL files, then search."""
        before, after = config.driver_args()
        time_limit = max(1, math.ceil(limits.time_s))
        return [
            self.python,
            str(self.driver),
            "--overall-time-limit",
            f"{time_limit}s",
            "--overall-memory-limit",
            f"{int(limits.memory_mb)}M",
            "--plan-file",
            str(workdir / "sas_plan"),
            "--sas-file",
            str(workdir / "output.sas"),
            *before,
            str(domain_file),
            str(problem_file),
            *after,
        ]

    def run_text(
        self, domain_text: str, problem_text: str, config: PlannerConfig, limits: Limits
    ) -> RawRun:
        """Write the texts to a temporary directory and run the driver there."""
        with tempfile.TemporaryDirectory(prefix="unidomain-fd-") as tmp:
            work = Path(tmp)
            dom, prob = work / "domain.pddl", work / "problem.pddl"
            dom.write_text(domain_text, encoding="utf-8")
            prob.write_text(problem_text, encoding="utf-8")
            return self.run_files(dom, prob, config, limits, work)

    def run_files(
        self,
        domain_file: Path,
        problem_file: Path,
        config: PlannerConfig,
        limits: Limits,
        workdir: Path,
    ) -> RawRun:
        """Run the driver with `workdir` as working directory; read its plan files."""
        cmd = self.command(domain_file, problem_file, config, limits, workdir)
        # The driver enforces the limits; ours is a backstop in case it hangs.
        backstop = limits.time_s + 60.0
        start = time.perf_counter()
        env = dict(os.environ)
        env.pop("PYTHONPATH", None)
        try:
            proc = subprocess.Popen(
                cmd,
                cwd=workdir,
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                text=True,
                env=env,
                start_new_session=True,
            )
        except OSError as exc:
            raise PlannerError(f"cannot start Fast Downward ({exc})") from None
        killed = False
        try:
            out, _ = proc.communicate(timeout=backstop)
        except subprocess.TimeoutExpired:
            killed = True
            os.killpg(proc.pid, signal.SIGKILL)
            out, _ = proc.communicate()
        elapsed = time.perf_counter() - start
        return RawRun(proc.returncode, _read_plans(workdir), out or "", elapsed, killed)


def _plan_index(path: Path) -> int:
    suffix = path.name.rsplit(".", 1)
    return int(suffix[1]) if len(suffix) == 2 and suffix[1].isdigit() else 0


def _read_plans(workdir: Path) -> list[str]:
    files = [
        p
        for p in workdir.iterdir()
        if p.name == "sas_plan" or re.fullmatch(r"sas_plan\.\d+", p.name)
    ]
    files.sort(key=_plan_index)
    return [p.read_text(encoding="utf-8") for p in files]


def status_for_exit(code: int | None, has_plan: bool, optimal: bool) -> tuple[PlanStatus, str]:
    """Map a driver exit code to a status and a reason. A plan must exist to be solved."""
    if code == 0:
        if not has_plan:
            return PlanStatus.ERROR, "the planner exited 0 but wrote no plan file"
        return (PlanStatus.SOLVED_OPTIMALLY if optimal else PlanStatus.SOLVED_SATISFICING), ""
    if code in (1, 2, 3) or (code in (22, 23, 24) and has_plan):
        # Anytime configurations stop on a limit after writing plans: the best one counts,
        # but it is not proven optimal.
        reason = _EXIT_REASON.get(code, "")
        if has_plan:
            return PlanStatus.SOLVED_SATISFICING, reason + "; the best plan found is reported"
    # A component killed by SIGXCPU hit the CPU-time limit the driver set; the driver passes
    # the signal on as a negative code or as 256 - signal.
    if code in (-signal.SIGXCPU, 256 - signal.SIGXCPU):
        return PlanStatus.TIMEOUT, "the CPU time limit was reached"
    if code is None or code < 0 or code > 128:
        sig = -code if code is not None and code < 0 else (code - 256 if code else 0)
        return PlanStatus.ERROR, f"planner killed by signal {abs(sig)}"
    if code in _EXIT_STATUS:
        return _EXIT_STATUS[code], _EXIT_REASON[code]
    return PlanStatus.ERROR, f"unexpected planner exit code {code}"
