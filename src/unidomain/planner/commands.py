"""CLI command `solve`: plan with a validated plan and the JSON of DESIGN.md §4."""

from __future__ import annotations

from pathlib import Path

import typer

from unidomain.console import EXIT_USAGE, fail, print_json
from unidomain.planner.configs import DEFAULT_OPTIMAL, DEFAULT_SATISFICING, SEARCHES, search_help
from unidomain.planner.result import DEFAULT_LIMITS, MIN_TIME_S, PlanResult
from unidomain.processes import Interrupted, forward_signals


def _print_text(result: PlanResult) -> None:
    for d in result.diagnostics:
        typer.echo(str(d), err=True)
    if result.plan is not None:
        for line in result.plan.lines():
            typer.echo(line)
        typer.echo(f"; cost = {result.cost}")
    summary = f"{result.status.value} in {result.time_s:.2f}s"
    if result.reason:
        summary += f": {result.reason}"
    typer.echo(summary, err=True)


def solve(
    domain: Path = typer.Argument(..., help="Domain file.", show_default=False),
    problem: Path = typer.Argument(..., help="Problem file.", show_default=False),
    optimal: bool = typer.Option(
        True,
        "--optimal/--satisficing",
        help=f"Optimal search ({DEFAULT_OPTIMAL}) or satisficing ({DEFAULT_SATISFICING}).",
    ),
    search: str | None = typer.Option(
        None,
        "--search",
        metavar="NAME",
        help=f"Search configuration, one of: {', '.join(SEARCHES)} ({search_help()}).",
        show_default=False,
    ),
    time_limit: float | None = typer.Option(
        None,
        "--time-limit",
        metavar="S",
        help=f"CPU seconds for translator and search together (default "
        f"{DEFAULT_LIMITS.time_s:g}; at least {MIN_TIME_S:g}).",
        show_default=False,
    ),
    memory_limit: int | None = typer.Option(
        None,
        "--memory-limit",
        metavar="MB",
        help=f"Memory limit in MB (default {DEFAULT_LIMITS.memory_mb}).",
        show_default=False,
    ),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
    strict: bool = typer.Option(False, "--strict", help="No lenient repairs of the input."),
    plan_out: Path | None = typer.Option(
        None, "--plan-out", metavar="FILE", help="Write the plan to this file.", show_default=False
    ),
    logs: Path | None = typer.Option(
        None,
        "--logs",
        metavar="DIR",
        help="Write the translator and search logs into this folder.",
        show_default=False,
    ),
) -> None:
    """Solve a task with a planner; the plan is re-validated before it is reported.

    The planner and its temporary folder never outlive the command.

    Exit codes:
    0 plan found;
    1 unsolvable, timeout, out of memory or no plan;
    2 input error (also an output path that cannot be written);
    130 interrupted (Ctrl-C); 143 terminated (SIGTERM).
    """
    from unidomain.inputs import In, Out, check_paths
    from unidomain.planner.outputs import solve_and_write

    check_paths(
        [In(domain, "file", "DOMAIN"), In(problem, "file", "PROBLEM")],
        [Out(plan_out, "file", "--plan-out"), Out(logs, "folder", "--logs", apart=False)],
    )
    with forward_signals():
        try:
            outcome = solve_and_write(
                domain,
                problem,
                search=search,
                optimal=optimal,
                time_s=time_limit,
                memory_mb=memory_limit,
                lenient=not strict,
                plan_out=plan_out,
                logs=logs,
            )
        except Interrupted as exc:
            fail(f"{exc}: the planner was stopped and its temporary folder removed", exc.exit_code)
    result = outcome.result
    if json_out:
        print_json(result.to_dict())
    else:
        _print_text(result)
    if outcome.write_errors:
        fail("; ".join(outcome.write_errors), EXIT_USAGE)
    raise typer.Exit(result.status.exit_code)


def register(app: typer.Typer) -> None:
    """Add `solve` to the CLI."""
    app.command("solve")(solve)
