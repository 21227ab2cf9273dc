"""Checked planning: check the task, run the planner, re-validate every plan it returns."""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path
from typing import Protocol

from unidomain.errors import InputError, PDDLError
from unidomain.pddl.checks import check_domain, check_problem
from unidomain.pddl.diagnostics import Diagnostic, has_errors, sort_diagnostics
from unidomain.pddl.model import Atom, Domain, Problem
from unidomain.pddl.reader import parse_domain, parse_problem, read_text
from unidomain.pddl.simulate import parse_plan, validate_plan
from unidomain.pddl.writer import write_domain, write_problem
from unidomain.planner.configs import DEFAULT_OPTIMAL, PlannerConfig, get_config
from unidomain.planner.fast_downward import FastDownward, RawRun, status_for_exit
from unidomain.planner.result import Limits, PlanResult, PlanStatus


class Planner(Protocol):
    """What a planner backend provides."""

    name: str

    @property
    def version(self) -> str:
        """Backend version."""
        ...

    def run_text(
        self, domain_text: str, problem_text: str, config: PlannerConfig, limits: Limits
    ) -> RawRun:
        """Run on PDDL text and return the raw outcome."""
        ...


_DEFAULT_PLANNER: FastDownward | None = None


def _default_planner() -> FastDownward:
    global _DEFAULT_PLANNER
    if _DEFAULT_PLANNER is None:
        _DEFAULT_PLANNER = FastDownward()
    return _DEFAULT_PLANNER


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
    raw = backend.run_text(write_domain(pdom), write_problem(pprob), cfg, limits)
    elapsed = time.perf_counter() - start
    result = PlanResult(
        PlanStatus.ERROR,
        planner=info,
        time_s=elapsed,
        diagnostics=diags,
        exit_code=raw.exit_code,
        translator_log=raw.translator_log,
        search_log=raw.search_log,
    )
    if raw.killed_by_us:
        result.status = PlanStatus.TIMEOUT
        # The driver limits CPU time; on a busy machine wall-clock time runs ahead of it.
        result.reason = (
            f"the planner ran {elapsed:.0f} s wall-clock, over {limits.time_s:g} s + 60 s, "
            "and was killed (Fast Downward limits CPU time, not wall-clock time)"
        )
        return result
    status, reason = status_for_exit(raw.exit_code, bool(raw.plans), cfg.optimal)
    result.status, result.reason = status, reason
    if not status.solved:
        return result
    plan = parse_plan(raw.plans[-1], "sas_plan")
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
