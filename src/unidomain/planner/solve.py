"""Checked planning: check the task, run the planner, re-validate every plan it returns."""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Iterable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path

from unidomain import processes
from unidomain.errors import InputError, PDDLError
from unidomain.pddl.checks import check_domain, check_problem
from unidomain.pddl.diagnostics import Diagnostic, has_errors, sort_diagnostics
from unidomain.pddl.model import Atom, Domain, Problem
from unidomain.pddl.reader import parse_domain, parse_problem, read_text
from unidomain.pddl.simulate import parse_plan, validate_plan
from unidomain.pddl.writer import write_domain, write_problem
from unidomain.planner.base import DEFAULT_PLANNER, Planner, get_planner
from unidomain.planner.configs import DEFAULT_OPTIMAL, PlannerConfig, get_config
from unidomain.planner.result import Limits, PlanResult, PlanStatus

_DEFAULT_BACKENDS: dict[str, Planner] = {}
_DEFAULT_LOCK = threading.Lock()


def _default_planner() -> Planner:
    """The default backend, made once (it is stateless, so threads share it)."""
    with _DEFAULT_LOCK:
        if DEFAULT_PLANNER not in _DEFAULT_BACKENDS:
            _DEFAULT_BACKENDS[DEFAULT_PLANNER] = get_planner(DEFAULT_PLANNER)
        return _DEFAULT_BACKENDS[DEFAULT_PLANNER]


def solve(
    domain: Domain,
    problem: Problem,
    config: PlannerConfig | str = DEFAULT_OPTIMAL,
    limits: Limits | None = None,
    planner: Planner | None = None,
    diagnostics: list[Diagnostic] | None = None,
) -> PlanResult:
    """Solve a task; a plan is reported only after our simulator validated it."""
    cfg = get_config(config) if isinstance(config, str) else config
    limits = limits or Limits()
    backend = planner or _default_planner()
    info = _planner_info(backend, cfg)
    diags = list(diagnostics or [])
    diags += check_domain(domain) + check_problem(domain, problem)
    diags = sort_diagnostics(diags)
    if has_errors(diags):
        first = next(d for d in diags if d.is_error)
        return PlanResult(
            PlanStatus.INPUT_ERROR, planner=info, diagnostics=diags, reason=str(first)
        )
    return _run(domain, problem, cfg, limits, backend, info, diags)


def _planner_info(backend: Planner, cfg: PlannerConfig) -> dict[str, str]:
    return {
        "name": backend.name,
        "version": backend.version,
        "search": cfg.label,
        "config": cfg.name,
    }


def _planner_task(domain: Domain, problem: Problem) -> tuple[Domain, Problem]:
    """The task as the planner must see it: objects of the problem that actions name are
    declared as domain constants (Fast Downward rejects action terms that are not
    :constants; check_domain only warns, since every problem may declare them)."""
    named = {
        arg
        for op in domain.operators.values()
        for atom in [
            *(lit.atom for lit in op.literals()),
            *([op.cost] if isinstance(op.cost, Atom) else []),
        ]
        for arg in atom.args
        if not arg.startswith("?") and arg not in domain.constants and arg in problem.objects
    }
    if not named:
        return domain, problem
    constants = {**domain.constants, **{n: problem.objects[n] for n in named}}
    objects = {n: t for n, t in problem.objects.items() if n not in named}
    return domain.copy(constants=constants), replace(problem, objects=objects)


def _run(
    domain: Domain,
    problem: Problem,
    cfg: PlannerConfig,
    limits: Limits,
    backend: Planner,
    info: dict[str, str],
    diags: list[Diagnostic],
) -> PlanResult:
    start = time.perf_counter()
    pdom, pprob = _planner_task(domain, problem)
    run = backend.run(write_domain(pdom), write_problem(pprob), cfg, limits)
    elapsed = time.perf_counter() - start
    result = PlanResult(
        run.status,
        planner=info,
        time_s=elapsed,
        diagnostics=diags,
        reason=run.reason,
        exit_code=run.exit_code,
        translator_log=run.translator_log,
        search_log=run.search_log,
    )
    if not run.status.solved:
        return result
    if not run.plans:
        result.status = PlanStatus.ERROR
        result.reason = f"the planner reported {run.status.value} but returned no plan"
        return result
    plan = parse_plan(run.plans[-1], "sas_plan")
    check = validate_plan(domain, problem, plan)
    if not check.valid:
        result.status = PlanStatus.ERROR
        result.reason = f"the planner's plan failed validation: {check.message}"
        return result
    result.plan = plan
    result.cost = check.cost
    if plan.cost is not None and plan.cost != check.cost:
        result.status = PlanStatus.ERROR
        result.reason = f"the planner reported cost {plan.cost}, validation computed {check.cost}"
        result.plan = None
    return result


def load_task(
    domain_path: str | Path, problem_path: str | Path, lenient: bool = True
) -> tuple[Domain | None, Problem | None, list[Diagnostic]]:
    """Read both files; the models are None when they have errors."""
    dres = parse_domain(read_text(domain_path), str(domain_path), lenient)
    pres = parse_problem(read_text(problem_path), str(problem_path), lenient)
    diags = sort_diagnostics(dres.diagnostics + pres.diagnostics)
    dom = (
        dres.model if isinstance(dres.model, Domain) and not has_errors(dres.diagnostics) else None
    )
    prob = (
        pres.model if isinstance(pres.model, Problem) and not has_errors(pres.diagnostics) else None
    )
    return dom, prob, diags


def solve_files(
    domain_path: str | Path,
    problem_path: str | Path,
    config: PlannerConfig | str = DEFAULT_OPTIMAL,
    limits: Limits | None = None,
    lenient: bool = True,
    planner: Planner | None = None,
) -> PlanResult:
    """Read, check and solve a domain and problem file."""
    cfg = get_config(config) if isinstance(config, str) else config
    try:
        dom, prob, diags = load_task(domain_path, problem_path, lenient)
    except (InputError, PDDLError) as exc:
        return PlanResult(
            PlanStatus.INPUT_ERROR,
            reason=str(exc),
            planner=_planner_info(planner or _default_planner(), cfg),
        )
    if dom is None or prob is None:
        first = next(d for d in diags if d.is_error)
        backend = planner or _default_planner()
        return PlanResult(
            PlanStatus.INPUT_ERROR,
            diagnostics=diags,
            reason=str(first),
            planner=_planner_info(backend, cfg),
        )
    return solve(dom, prob, cfg, limits, planner, diags)


def solve_many(
    tasks: Iterable[tuple[Domain, Problem]],
    config: PlannerConfig | str = DEFAULT_OPTIMAL,
    limits: Limits | None = None,
    workers: int | None = None,
    planner: Planner | None = None,
) -> list[PlanResult]:
    """Solve several tasks in parallel threads (each solve is a planner subprocess with its
    own temporary folder and process group); results come back in input order.

    `workers` None means one per CPU. On an interrupt (KeyboardInterrupt, `Interrupted`)
    every running planner is stopped, queued tasks are dropped, and the interrupt is raised
    again once every child and temporary folder is gone.
    """
    jobs = list(tasks)
    cfg = get_config(config) if isinstance(config, str) else config
    backend = planner or _default_planner()
    count = max(1, min(workers or os.cpu_count() or 1, len(jobs) or 1))
    pool = ThreadPoolExecutor(max_workers=count, thread_name_prefix="unidomain-solve")
    try:
        futures = [pool.submit(solve, dom, prob, cfg, limits, backend) for dom, prob in jobs]
        return [f.result() for f in futures]
    except BaseException as exc:
        if not isinstance(exc, Exception):  # an interrupt: stop every child now
            processes.stop_all(getattr(exc, "signum", signal.SIGINT))
        pool.shutdown(wait=True, cancel_futures=True)
        if not isinstance(exc, Exception):
            processes.clear_stop()
        raise
    finally:
        pool.shutdown(wait=True)
