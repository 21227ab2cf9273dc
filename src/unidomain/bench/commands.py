"""CLI commands of evaluation: `unidomain evaluate` (one plan) and `unidomain eval` (a suite)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

if TYPE_CHECKING:
    from unidomain.bench.evaluate import Evaluation

from unidomain.bench.methods import DEFAULT_META_DIR, GROUNDINGS, METHODS
from unidomain.llm.options import CONFIG_OPTION, LLM_OPTION, client_for


def evaluate(
    task_dir: Path = typer.Argument(..., help="Task folder (task.json, world/, gold/)."),
    plan: Path = typer.Argument(
        ..., help="Plan file: PDDL steps, skill calls verb(object[, target]) or words."
    ),
    domain: Path | None = typer.Option(
        None,
        "--domain",
        help="Domain folder of the plan's PDDL steps (with skill annotations); "
        "default: the task's reference world.",
    ),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
) -> None:
    """Simulate a plan in a task's reference world: success, cost, c*, steps, failure.

    Exit codes: 0 the plan succeeds, 1 it fails (parse error, unknown object or skill,
    inapplicable step, goal not met), 2 bad input (unreadable task, plan or domain).
    """
    from unidomain.bench.evaluate import evaluate_path
    from unidomain.console import print_json
    from unidomain.inputs import In, check_paths

    check_paths(
        [
            In(task_dir, "folder", "TASK_DIR"),
            In(plan, "file", "PLAN"),
            In(domain, "folder", "--domain"),
        ]
    )
    result = evaluate_path(task_dir, plan, domain)
    if json_out:
        print_json(result.to_json())
    else:
        for step in result.steps:
            typer.echo(f"  {step['step']:2d}. {step['call']:<40} {step['action'] or '-'}")
        typer.echo(outcome_text(result))
    raise typer.Exit(0 if result.success else 1)


def outcome_text(e: Evaluation) -> str:
    """One task's outcome for people: cost against c* for a success, the reason for a failure."""
    if e.success:
        return f"ok, cost {e.cost} (optimal {e.optimal_cost})"
    failure = e.failure
    if failure is None or failure.cls == "no_plan":
        why = f": {failure.reason}" if failure is not None and failure.reason else ""
        return f"FAIL (no plan{why})"
    where = f" at step {failure.step}" if failure.step is not None else ""
    return f"FAIL ({failure.cls.replace('_', ' ')}{where}: {failure.reason})"


def eval_suite(
    suite: Path = typer.Option(..., "--suite", help="Suite folder (<class>/<task id>/...)."),
    method: str | None = typer.Option(
        None, "--method", help=f"Method to run, one of: {', '.join(METHODS)}."
    ),
    plans: Path | None = typer.Option(
        None, "--plans", help="Folder of <task id>.plan files to score instead of a method."
    ),
    grounding: str = typer.Option(
        "oracle",
        "--grounding",
        help=f"Grounding of the unidomain method, one of: {', '.join(GROUNDINGS)}.",
    ),
    meta: Path = typer.Option(DEFAULT_META_DIR, "--meta", help="Meta-domain folder (methods)."),
    domain: Path | None = typer.Option(
        None, "--domain", help="Domain folder of PDDL steps in --plans files."
    ),
    out: Path | None = typer.Option(
        None, "-o", "--out", help="Results folder: results.json and results.md."
    ),
    only: list[str] | None = typer.Option(None, "--only", help="Evaluate only this task id."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
    llm: str | None = LLM_OPTION,
    config_file: Path | None = CONFIG_OPTION,
) -> None:
    """Score a method or a folder of plans on a suite: SR, SPL, OR(K), per task and per class.

    Exit codes: 0 evaluated (whatever the scores), 2 bad input (suite, plans folder, method,
    grounding, configuration).
    """
    from unidomain.bench.methods import MethodSettings, needs_client
    from unidomain.bench.runner import run_eval
    from unidomain.console import print_json, progress

    if (method is None) == (plans is None):
        raise typer.BadParameter("give exactly one of --method and --plans", param_hint="--method")
    if method is not None and method not in METHODS:
        raise typer.BadParameter(f"one of: {', '.join(METHODS)}", param_hint="--method")
    if grounding not in GROUNDINGS:
        raise typer.BadParameter(f"one of: {', '.join(GROUNDINGS)}", param_hint="--grounding")
    from unidomain.inputs import In, Out, check_paths

    check_paths(
        [
            In(suite, "any", "--suite"),
            In(plans, "folder", "--plans"),
            In(meta if method is not None else None, "folder", "--meta"),
            In(domain, "folder", "--domain"),
            In(config_file, "file", "--config"),
        ],
        [Out(out)],
    )
    client = (
        client_for(llm, config_file, out) if method and needs_client(method, grounding) else None
    )
    try:
        settings = MethodSettings(grounding, meta, client)
        with progress("evaluating", enabled=not json_out) as callback:
            report = run_eval(
                suite,
                method=method,
                plans=plans,
                settings=settings,
                plan_domain=domain,
                out_dir=out,
                only=only or None,
                progress=callback,
            )
    finally:
        if client is not None:
            client.close()
    if json_out:
        data = report.to_json()
        print_json({**data["aggregate"], "per_class": data["per_class"], "tasks": data["tasks"]})
    else:
        for t in report.tasks:
            typer.echo(f"{t.evaluation.task_id}: {outcome_text(t.evaluation)}")
        typer.echo(report.markdown())
        if out is not None:
            typer.echo(f"results: {out}")


def report(
    results: list[Path] = typer.Argument(..., help="Results folders of `eval -o` runs."),
    png: Path | None = typer.Option(None, "--png", help="Also draw bar charts to this PNG."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
) -> None:
    """Compare results folders: SR, SPL and OR at K = 2, 1, 0 per method and class.

    Exit codes: 0 compared, 2 a folder without a readable results.json.
    """
    from unidomain.bench.report import compare_results
    from unidomain.console import print_json
    from unidomain.inputs import In, Out, check_paths

    check_paths([In(r, "any", "RESULTS") for r in results], [Out(png, "file", "--png")])
    comparison = compare_results(results, png)
    if json_out:
        print_json(comparison.to_json())
    else:
        typer.echo(comparison.markdown())


def register(app: typer.Typer) -> None:
    """Add `evaluate`, `eval` and `report` to the CLI."""
    app.command("evaluate")(evaluate)
    app.command("eval")(eval_suite)
    app.command("report")(report)
