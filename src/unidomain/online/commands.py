"""CLI commands of online planning: `unidomain plan`, `unidomain plan-batch`, `unidomain demo`."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from unidomain.executors.options import ADDRESS_OPTION, EXECUTOR_OPTION, WORKERS_HELP
from unidomain.llm.options import CONFIG_OPTION, LLM_OPTION, client_for
from unidomain.online.pipeline import PlanConfig, planner_searches

_DEFAULTS = PlanConfig()
# Options that `plan` and `plan-batch` share (typer reads them afresh for each command).
_NO_GROUPING = typer.Option(
    False, "--no-grouping", help="Ablation: predicates not grouped in the prompts."
)
_NO_FILTERING = typer.Option(False, "--no-filtering", help="Ablation: keep every operator.")
_SINGLE_PASS = typer.Option(False, "--single-pass", help="Ablation: no second grounding pass.")
_MAX_REPAIRS = typer.Option(_DEFAULTS.max_repairs, "--max-repairs", help="Repair calls per task.")
_ANSWER_FORMAT = typer.Option(
    _DEFAULTS.answer_format,
    "--answer-format",
    help="How the model answers: json (the JSON object under the domain's schema), stated "
    "(that object with the facts of each sentence of the instruction and scene text under "
    "it; json when an image is sent), pddl (a problem form), or auto (json when the endpoint "
    "enforces a schema).",
)
_SEARCH = typer.Option(
    _DEFAULTS.planner, "--search", help=f"Planner search, one of: {', '.join(planner_searches())}."
)
_TIME_LIMIT = typer.Option(
    _DEFAULTS.time_limit_s, "--time-limit", help="Planner time limit per call (s)."
)


def _config(
    no_grouping: bool,
    no_filtering: bool,
    single_pass: bool,
    search: str,
    time_limit: float,
    max_repairs: int,
    answer_format: str = "auto",
) -> PlanConfig:
    return PlanConfig(
        answer_format=answer_format,
        grouping=not no_grouping,
        filtering=not no_filtering,
        two_pass=not single_pass,
        planner=search,
        time_limit_s=time_limit,
        max_repairs=max_repairs,
    )


def _print_plan(result: Any) -> None:
    typer.echo(f"status: {result.status.value} (grounding: {result.grounding})")
    if result.reason:
        typer.echo(f"note: {result.reason}")
    typer.echo(
        f"operators kept: {result.operators_kept} of {result.operators_total}; LLM calls: "
        f"{result.llm_calls} ({len(result.repairs)} repair); planner {result.planner_time_s:.2f} s"
    )
    if result.llm_calls:
        typer.echo(
            f"thinking time: {result.thinking_time_s:.2f} s (the model's, as recorded: "
            f"{result.recorded_thinking_time_s:.2f} s)"
        )
    if not result.plan:
        for line in [d for d in result.diagnostics if d.is_error][:10]:
            typer.echo(f"  {line}")
        return
    typer.echo(f"plan (cost {result.cost}):")
    for skill in result.skills:
        verb = (
            f"{skill.verb}({skill.object}{', ' + skill.target if skill.target else ''})"
            if skill.verb
            else "(no skill annotation)"
        )
        typer.echo(f"  {skill.step:2d}. {skill.action:<45} {verb:<36} {skill.words}")


def _warn_annotations(meta_dir: Path) -> None:
    """Say on stderr which plan steps will have no skill call (no or broken annotations)."""
    from unidomain.domains import read_domain_folder
    from unidomain.online.skills import annotation_problems

    folder = read_domain_folder(meta_dir)
    for problem in annotation_problems(folder.domain, folder.meta, str(meta_dir)):
        typer.echo(f"warning: {problem}", err=True)


def _exit_code(result: Any) -> int:
    if result.status.solved:
        return 0
    # A gold problem with errors is bad input; a model's problem with errors is a failed run.
    invalid = result.status.value == "invalid_problem"
    return 2 if invalid and result.grounding == "oracle" else 1


def plan(
    meta_dir: Path = typer.Argument(
        ..., help="Meta-domain folder (domain.pddl + domain.meta.json)."
    ),
    instruction: str = typer.Option(..., "--instruction", help="The task in words."),
    image: Path | None = typer.Option(None, "--image", help="Scene image (PNG or JPEG)."),
    scene_text: Path | None = typer.Option(
        None, "--scene-text", help="Text file describing the scene (for text-only models)."
    ),
    problem: Path | None = typer.Option(
        None, "--problem", help="Oracle grounding: plan from this problem file, no model call."
    ),
    out: Path = typer.Option(..., "-o", "--out", help="Output folder."),
    json_out: bool = typer.Option(
        False, "--json", help="Print one JSON object (status, plan, cost, skills, ...)."
    ),
    task_id: str = typer.Option("task", "--id", help="Task id: the prefix of every prompt id."),
    no_grouping: bool = _NO_GROUPING,
    no_filtering: bool = _NO_FILTERING,
    single_pass: bool = _SINGLE_PASS,
    max_repairs: int = _MAX_REPAIRS,
    answer_format: str = _ANSWER_FORMAT,
    search: str = _SEARCH,
    time_limit: float = _TIME_LIMIT,
    llm: str | None = LLM_OPTION,
    config_file: Path | None = CONFIG_OPTION,
) -> None:
    """Plan a task on a meta-domain: grounding (LLM, or --problem), filtering, optimal plan, skills.

    Exit codes: 0 plan found, 1 no plan (unsolvable, invalid problem, planner failed), 2 bad input.
    """
    from unidomain.console import print_json
    from unidomain.files import read_text_limited
    from unidomain.inputs import In, Out, check_name, check_paths, check_text
    from unidomain.online.pipeline import TaskInput, plan_task

    check_paths(
        [
            In(meta_dir, "folder", "META_DIR"),
            In(image, "file", "--image"),
            In(scene_text, "file", "--scene-text"),
            In(problem, "file", "--problem"),
            In(config_file, "file", "--config"),
        ],
        [Out(out)],
    )
    check_name(task_id, "--id")
    instruction = check_text(instruction, "--instruction")
    text = None
    if scene_text is not None:
        text = check_text(read_text_limited(scene_text), str(scene_text), allow_empty=True)
    if image is not None:
        from unidomain.images import open_image

        open_image(image)  # size limit and readability, before any model call
    config = _config(
        no_grouping, no_filtering, single_pass, search, time_limit, max_repairs, answer_format
    )
    _warn_annotations(meta_dir)
    task = TaskInput(meta_dir, instruction, image, text, problem, task_id)
    client = None if problem is not None else client_for(llm, config_file, out)
    try:
        result = plan_task(task, config, client=client, out_dir=out)
    finally:
        if client is not None:
            client.close()
    if json_out:
        print_json(result.to_json())
    else:
        _print_plan(result)
        typer.echo(f"output: {out}")
    raise typer.Exit(_exit_code(result))


def plan_batch(
    manifest: Path = typer.Argument(
        ..., help="Manifest (JSON list or JSONL) of {id, instruction, path}."
    ),
    meta_dir: Path = typer.Argument(..., help="Meta-domain folder."),
    out: Path = typer.Option(
        ..., "-o", "--out", help="Output folder: one subfolder per task, status.jsonl."
    ),
    oracle: bool = typer.Option(
        False, "--oracle", help="Oracle grounding: each task's gold problem, no model call."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON list, a record per task."),
    workers: int | None = typer.Option(None, "--workers", "-j", min=1, help=WORKERS_HELP),
    executor: str = EXECUTOR_OPTION,
    address: str | None = ADDRESS_OPTION,
    no_grouping: bool = _NO_GROUPING,
    no_filtering: bool = _NO_FILTERING,
    single_pass: bool = _SINGLE_PASS,
    max_repairs: int = _MAX_REPAIRS,
    answer_format: str = _ANSWER_FORMAT,
    search: str = _SEARCH,
    time_limit: float = _TIME_LIMIT,
    llm: str | None = LLM_OPTION,
    config_file: Path | None = CONFIG_OPTION,
) -> None:
    """Plan every task of a manifest; rerunning skips the tasks already finished (status.jsonl).

    Tasks run one at a time, in a local process pool (--workers N) or on a Ray cluster
    (--executor ray); SIGINT/SIGTERM stop the batch within seconds, finished tasks kept.

    Exit codes: 0 every task has a plan, 1 some task has none, 2 input or configuration error
    (an API key refused with 401/403 stops the batch at once), 130/143 interrupted.
    """
    from unidomain.console import print_json, progress
    from unidomain.executors.options import cli_options
    from unidomain.inputs import In, Out, check_overlap, check_paths
    from unidomain.online.batch import plan_batch as run_batch
    from unidomain.online.batch import read_manifest

    check_paths(
        [
            In(manifest, "file", "MANIFEST"),
            In(meta_dir, "folder", "META_DIR"),
            In(config_file, "file", "--config"),
        ],
        [Out(out)],
    )
    items = read_manifest(manifest)
    check_overlap([Out(out)], [i.path for i in items], inputs_label="task folder")
    _warn_annotations(meta_dir)
    config = _config(
        no_grouping, no_filtering, single_pass, search, time_limit, max_repairs, answer_format
    )
    options = cli_options(executor, address, workers)
    client = None if oracle else client_for(llm, config_file, out)
    try:
        with progress("planning", enabled=not json_out) as callback:
            records = run_batch(
                manifest,
                meta_dir,
                out,
                config,
                client=client,
                progress=callback,
                executor=options,
            )
    finally:
        if client is not None:
            client.write_summary(out / "summary.json")
            client.close()
    if json_out:
        print_json(records)
    else:
        for r in records:
            extra = " (finished before, skipped)" if r.get("skipped") else ""
            typer.echo(f"{r['id']}: {r['status']} cost {r.get('cost')}{extra}")
    solved = all(r["status"] in ("solved", "solved_full_domain") for r in records)
    raise typer.Exit(0 if solved else 1)


def demo(
    out: Path = typer.Option(Path("out/demo"), "-o", "--out", help="Output folder (report.html)."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
    oracle: bool = typer.Option(
        False, "--oracle", help="Oracle grounding even when an LLM is configured."
    ),
    scene_text: bool = typer.Option(
        False,
        "--scene-text",
        help="Give the scene in words only, no image (for text-only models).",
    ),
    max_repairs: int = _MAX_REPAIRS,
    answer_format: str = _ANSWER_FORMAT,
    llm: str | None = LLM_OPTION,
    config_file: Path | None = CONFIG_OPTION,
) -> None:
    """The paper's overview task on the shipped meta-domain: plan, skills, validation, report.

    With an LLM configured the full pipeline runs; without one, oracle grounding (the gold problem).

    Exit codes: 0 a valid plan, 1 no valid plan, 2 input error.
    """
    from unidomain.console import print_json
    from unidomain.inputs import In, Out, check_paths
    from unidomain.llm.config import load_config
    from unidomain.online.demo import DEMO_META, DEMO_TASK, llm_configured, run_demo

    check_paths(
        [
            In(DEMO_TASK, "folder", "demo task"),
            In(DEMO_META, "folder", "demo meta-domain"),
            In(config_file, "file", "--config"),
        ],
        [Out(out)],
    )
    client = None
    if not oracle:
        settings = load_config(config_file, spec=llm)
        if llm_configured(settings):
            from unidomain.llm.client import LLMClient

            client = LLMClient(settings, run_dir=out)
    try:
        config = PlanConfig(max_repairs=max_repairs, answer_format=answer_format)
        demo_result = run_demo(out, client=client, config=config, text_only=scene_text)
    finally:
        if client is not None:
            client.close()
    result = demo_result.result
    if json_out:
        print_json(
            {
                **result.to_json(),
                "mode": demo_result.mode,
                "valid": demo_result.valid,
                "report": str(demo_result.report),
            }
        )
    else:
        for note in demo_result.notes:
            typer.echo(note)
        _print_plan(result)
        typer.echo(demo_result.validation)
        typer.echo(f"report: {demo_result.report}")
    raise typer.Exit(0 if demo_result.valid else 1)


def register(app: typer.Typer) -> None:
    """Add `plan`, `plan-batch` and `demo` to the CLI."""
    app.command("plan")(plan)
    app.command("plan-batch")(plan_batch)
    app.command("demo")(demo)
