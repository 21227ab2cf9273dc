"""Fast Downward backend: runs the `up-fast-downward` driver and maps its exit codes."""

from __future__ import annotations

import importlib.util
import math
import os
import re
import signal
import sys
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

from unidomain.errors import PlannerError
from unidomain.planner.base import PlannerRun
from unidomain.planner.configs import PlannerConfig
from unidomain.planner.result import Limits, PlanStatus
from unidomain.processes import run_child, temporary_folder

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


BACKSTOP_S = 60.0
"""Wall-clock seconds past the time limit after which we kill a driver that did not stop."""
DRIVER_SLACK_S = 1
"""CPU seconds added to the driver's overall limit: the driver rounds each component's share
down to whole seconds and counts its own start-up, which would leave the translator 0 s under
a 1 s limit."""


def time_limit_args(limits: Limits) -> list[str]:
    """The driver's time options for `limits`: translator and search each get at most the
    limit (rounded up to whole CPU seconds, at least one second each); the search gets what
    the translator left, within one second of slack for the driver's rounding."""
    budget = max(1, math.ceil(limits.time_s))
    return [
        "--overall-time-limit",
        f"{budget + DRIVER_SLACK_S}s",
        "--translate-time-limit",
        f"{budget}s",
        "--search-time-limit",
        f"{budget}s",
    ]


class FastDownward:
    """Runs Fast Downward on PDDL text, each call in a fresh temporary folder and its own
    process group (see `unidomain.processes`)."""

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
        before, after = driver_args(config)
        return [
            self.python,
            str(self.driver),
            *time_limit_args(limits),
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

    def run(
        self, domain_text: str, problem_text: str, config: PlannerConfig, limits: Limits
    ) -> PlannerRun:
        """Write the texts to a temporary folder, run the driver there, map its outcome."""
        raw = self.run_raw(domain_text, problem_text, config, limits)
        status, reason = result_status(raw, config.optimal, limits)
        return PlannerRun(
            status,
            reason,
            raw.plans,
            raw.exit_code,
            raw.time_s,
            raw.translator_log,
            raw.search_log,
        )

    def run_raw(
        self, domain_text: str, problem_text: str, config: PlannerConfig, limits: Limits
    ) -> RawRun:
        """The driver's raw outcome on PDDL text (plan files, log, exit code)."""
        with temporary_folder(prefix="unidomain-fd-") as work:
            dom, prob = work / "domain.pddl", work / "problem.pddl"
            dom.write_text(domain_text, encoding="utf-8")
            prob.write_text(problem_text, encoding="utf-8")
            cmd = self.command(dom, prob, config, limits, work)
            env = dict(os.environ)
            env.pop("PYTHONPATH", None)
            try:
                # The driver enforces the limits; ours is a backstop in case it hangs.
                done = run_child(cmd, cwd=work, env=env, timeout_s=limits.time_s + BACKSTOP_S)
            except OSError as exc:
                raise PlannerError(f"cannot start Fast Downward ({exc})") from None
            return RawRun(
                done.returncode, _read_plans(work), done.output, done.elapsed_s, done.timed_out
            )


def driver_args(config: PlannerConfig) -> tuple[list[str], list[str]]:
    """(driver options before the PDDL files, options after them) for a configuration."""
    if config.alias:
        return ["--alias", config.alias], []
    if config.search is None:
        raise PlannerError(f"search configuration '{config.name}' names no search or alias")
    return [], ["--search", config.search]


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
    if (code in (1, 2, 3) or code in (22, 23, 24)) and has_plan:
        # Anytime configurations stop on a limit after writing plans: the best one counts,
        # but it is not proven optimal.
        return (
            PlanStatus.SOLVED_SATISFICING,
            _EXIT_REASON.get(code, "") + "; the best plan found is reported",
        )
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


# How running out of memory shows in a log when the component could not say so by its exit
# code (e.g. Python's MemoryError while the translator starts, std::bad_alloc in the search).
_MEMORY_MARKS = re.compile(
    r"MemoryError|std::bad_alloc|Memory limit has been reached|Cannot allocate memory"
    r"|out of memory",
    re.IGNORECASE,
)


def _memory_exhausted(log: str) -> str | None:
    """Which component's log shows memory exhaustion, if any."""
    translate, _, search = log.partition(_SEARCH_MARK)
    if _MEMORY_MARKS.search(translate):
        return "translator"
    if _MEMORY_MARKS.search(search):
        return "search"
    return None


def result_status(raw: RawRun, optimal: bool, limits: Limits) -> tuple[PlanStatus, str]:
    """The neutral status of a driver run: exit code, backstop kill and memory exhaustion."""
    if raw.killed_by_us:
        if raw.plans:
            return PlanStatus.SOLVED_SATISFICING, (
                "the planner was killed on the wall-clock backstop; the best plan found is reported"
            )
        # The driver limits CPU time; on a busy machine wall-clock time runs ahead of it.
        return PlanStatus.TIMEOUT, (
            f"the planner ran {raw.time_s:.0f} s wall-clock, over {limits.time_s:g} s + "
            f"{BACKSTOP_S:g} s, and was killed (Fast Downward limits CPU time, not wall-clock "
            "time)"
        )
    status, reason = status_for_exit(raw.exit_code, bool(raw.plans), optimal)
    if status in (PlanStatus.ERROR, PlanStatus.INPUT_ERROR, PlanStatus.MEMOUT):
        where = _memory_exhausted(raw.log)
        if where is not None:
            return PlanStatus.MEMOUT, (
                f"{where} out of memory (memory limit {limits.memory_mb} MB; exit code "
                f"{raw.exit_code})"
            )
    return status, reason
