"""CLI command `solve`: plan with Fast Downward, validated, with the JSON of DESIGN.md §4."""

from __future__ import annotations

from pathlib import Path

import typer

from unidomain.planner.configs import CONFIGS, DEFAULT_OPTIMAL, DEFAULT_SATISFICING


def register(app: typer.Typer) -> None:
    """Add `solve` to the CLI."""

    @app.command()
    def solve(
        domain: Path = typer.Argument(..., help="Domain file."),
        problem: Path = typer.Argument(..., help="Problem file."),
        optimal: bool = typer.Option(
            True,
            "--optimal/--satisficing",
            help=f"Optimal search ({DEFAULT_OPTIMAL}) or satisficing ({DEFAULT_SATISFICING}).",
        ),
        config: str | None = typer.Option(
            None, "--config", help="Planner configuration: " + ", ".join(CONFIGS) + "."
        ),
        time_limit: float = typer.Option(300.0, "--time-limit", min=0.1, help="Seconds."),
        memory_limit: int = typer.Option(4096, "--memory-limit", min=16, help="Megabytes."),
        json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
        strict: bool = typer.Option(False, "--strict", help="No lenient repairs of the input."),
        plan_out: Path | None = typer.Option(None, "--plan-out", help="Write the plan here."),
        logs: Path | None = typer.Option(
            None, "--logs", help="Write the translator and search logs into this folder."
        ),
    ) -> None:
        """Solve a task; exit 0 with a validated plan, 1 unsolvable/no plan, 2 input error."""
        from unidomain.console import print_json
        from unidomain.files import atomic_write_text
        from unidomain.pddl.writer import write_plan
        from unidomain.planner.configs import get_config
        from unidomain.planner.result import Limits
        from unidomain.planner.solve import solve_files

        cfg = get_config(config or (DEFAULT_OPTIMAL if optimal else DEFAULT_SATISFICING))
        result = solve_files(
            domain, problem, cfg, Limits(time_limit, memory_limit), lenient=not strict
        )
        if plan_out is not None and result.plan is not None:
            atomic_write_text(plan_out, write_plan(result.plan))
        if logs is not None:
            atomic_write_text(logs / "translate.log", result.translator_log)
            atomic_write_text(logs / "search.log", result.search_log)
        if json_out:
            print_json(result.to_dict())
        else:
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
        raise typer.Exit(result.status.exit_code)
