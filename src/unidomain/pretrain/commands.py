"""CLI commands of pretraining: `unidomain pretrain` and `unidomain unify`."""

from __future__ import annotations

from pathlib import Path

import typer

from unidomain.executors.options import ADDRESS_OPTION, EXECUTOR_OPTION, WORKERS_HELP
from unidomain.files import read_json
from unidomain.llm.options import CONFIG_OPTION, LLM_OPTION, client_for
from unidomain.planner.configs import SEARCHES
from unidomain.pretrain.config import PretrainConfig

_DEFAULTS = PretrainConfig()
VISION = {"on": True, "off": False}


def _paragraphs(text: str) -> str:
    """Help text with each paragraph on one line (the terminal wraps it)."""
    return "\n\n".join(" ".join(p.split()) for p in text.strip().split("\n\n"))


PRETRAIN_HELP = """Learn one atomic domain per demonstration of a manifest, in a closed loop.

MANIFEST is JSON or JSONL of {id, instruction, path}; a path (relative to the manifest) is a
video, a GIF, a frame folder, a LeRobot episode, or a folder of keyframes already extracted.

Writes DIR/domains/<id>/ for each passed demonstration (domain.pddl, domain.meta.json,
instruction.txt, tests/, trace.jsonl, result.json; `unidomain fuse DIR/domains/*` reads it),
DIR/failed/<id>/ for the others, DIR/status.jsonl, DIR/summary.json and DIR/config.json.
A rerun skips finished items without any model request and runs again the items that
ended in error (not those that failed on their merits). Items run in the driver
(--workers 1), in a local process pool, or on a Ray cluster (--executor ray); every worker
shares one model budget. SIGINT/SIGTERM start no new item, stop the running ones within
seconds and keep the finished ones.

Exit codes: 0 every item passed; 1 some item failed or had an error; 2 bad input or
configuration (an API key refused with 401/403 stops the batch at once); 130/143
interrupted.
"""

UNIFY_HELP = """Unify the passing atomic domains of FOLDER into one domain.

FOLDER is a pretraining output folder (its domains/) or any folder of atomic domain folders
(e.g. data/atomic); folders whose result.json says failed or error are left out. Identical
nodes are merged (same name, arity and types; operators equal up to parameter renaming) and
provenance is kept. Writes OUT/domain.pddl, OUT/domain.meta.json and OUT/stats.json: the
knowledge-graph statistics of `unidomain graph` plus the distribution of operator verbs.

Exit codes: 0 done; 2 bad input (no atomic domain, unreadable domain).
"""


def pretrain(
    manifest: Path = typer.Argument(..., help="JSON/JSONL manifest of {id, instruction, path}."),
    out: Path = typer.Option(..., "-o", "--out", help="Output folder DIR."),
    workers: int | None = typer.Option(None, "--workers", "-j", min=1, help=WORKERS_HELP),
    executor: str = EXECUTOR_OPTION,
    address: str | None = ADDRESS_OPTION,
    rounds: int = typer.Option(_DEFAULTS.rounds, "--rounds", "-L", min=1, help="Rounds L."),
    tests: int = typer.Option(_DEFAULTS.tests, "--tests", "-K", min=1, help="Tests K per round."),
    theta: float = typer.Option(_DEFAULTS.theta, "--theta", help="Pass threshold on S."),
    min_valid_tests: int | None = typer.Option(
        None,
        "--min-valid-tests",
        help="Valid tests a round needs (default: 3, or K when --tests is smaller); more "
        "than --tests is refused.",
    ),
    answer_format: str = typer.Option(
        _DEFAULTS.answer_format,
        "--answer-format",
        help="json: each stage asks for a JSON object under a schema and we write the PDDL; "
        "pddl: free-text PDDL read leniently; auto: json when the endpoint enforces a schema "
        "(json_mode json_schema or json_object_schema). Answers in either form are read.",
    ),
    vision: str = typer.Option(
        "on" if _DEFAULTS.vision else "off",
        "--vision",
        help="on: each proposal shows the two keyframes; off (text-only models): the "
        "instruction and the step index.",
    ),
    revision: bool = typer.Option(
        _DEFAULTS.revision, "--revision/--no-revision", help="Off: D0 is used as proposed."
    ),
    solvability: bool = typer.Option(
        _DEFAULTS.solvability,
        "--solvability/--no-solvability",
        help="Off: no test problems and no planner (nor verification).",
    ),
    verification: bool = typer.Option(
        _DEFAULTS.verification,
        "--verification/--no-verification",
        help="Off: no commonsense check of the hardest solved test's plan.",
    ),
    closed_loop: bool = typer.Option(
        _DEFAULTS.closed_loop,
        "--closed-loop/--no-closed-loop",
        help="Off: one round, no refinement.",
    ),
    planner: str = typer.Option(
        _DEFAULTS.planner, "--planner", help=f"Planner search, one of: {', '.join(SEARCHES)}."
    ),
    planner_time: float = typer.Option(
        _DEFAULTS.planner_time_s, "--planner-time", help="Planner CPU seconds per test."
    ),
    llm: str | None = LLM_OPTION,
    config_file: Path | None = CONFIG_OPTION,
    force: bool = typer.Option(False, "--force", help="Redo items finished earlier."),
    json_out: bool = typer.Option(False, "--json", help="Print summary.json."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress."),
) -> None:
    """Learn atomic domains from demonstrations (see the help text above)."""
    from unidomain.console import EXIT_FAILED, fail, print_json, progress
    from unidomain.executors.options import cli_options
    from unidomain.inputs import In, Out, check_overlap, check_paths
    from unidomain.manifest import iter_manifest
    from unidomain.pretrain.batch import pretrain_batch

    check_paths([In(manifest, "file", "MANIFEST"), In(config_file, "file", "--config")], [Out(out)])
    paths = (i.path for i in iter_manifest(manifest))
    check_overlap([Out(out)], paths, inputs_label="demonstration")
    if vision not in VISION:
        fail(f"--vision: expected one of {', '.join(VISION)}, got '{vision}'")
    config = PretrainConfig(
        rounds=rounds,
        tests=tests,
        theta=theta,
        min_valid_tests=min_valid_tests,
        answer_format=answer_format,
        vision=VISION[vision],
        revision=revision,
        solvability=solvability,
        verification=verification,
        closed_loop=closed_loop,
        planner=planner,
        planner_time_s=planner_time,
    )
    options = cli_options(executor, address, workers)
    client = client_for(llm, config_file, out)
    try:
        with progress("pretrain", enabled=not quiet) as callback:
            summary = pretrain_batch(
                manifest, out, config, client, force=force, progress=callback, executor=options
            )
        client.write_summary(out / "summary.json")
    finally:
        client.close()
    for item_id, result in sorted(summary.results.items()):
        if result.get("error"):
            typer.echo(f"error: {item_id}: {result['error']}", err=True)
    if json_out:  # summary.json as written: the batch's counts and the LLM ledger's totals
        print_json(read_json(out / "summary.json"))
    else:
        typer.echo(
            f"{summary.passed} passed, {summary.failed} failed, {summary.errors} errors "
            f"of {summary.items} ({summary.skipped} from an earlier run); {out}/domains"
        )
    if summary.retried:
        typer.echo(
            f"note: {summary.retried} item(s) that ended in error in an earlier run were run again",
            err=True,
        )
    if summary.passed != summary.items:
        raise typer.Exit(EXIT_FAILED)


def unify(
    folder: Path = typer.Argument(..., help="Pretraining output or a folder of atomic domains."),
    out: Path = typer.Option(..., "-o", "--out", help="Output folder of the unified domain."),
    name: str = typer.Option("unified", "--name", help="Name of the unified domain."),
    json_out: bool = typer.Option(False, "--json", help="Print the statistics as JSON."),
) -> None:
    """Unify passing atomic domains (see the help text above)."""
    from unidomain.console import print_json
    from unidomain.fusion.unify import unify_folder
    from unidomain.inputs import In, Out, check_paths

    check_paths([In(folder, "folder", "FOLDER")], [Out(out)])
    stats = unify_folder(folder, out, name)
    if json_out:
        print_json(stats)
    else:
        typer.echo(
            f"{stats['atomic_domains']} atomic domains -> {stats['predicates']} predicates, "
            f"{stats['operators']} operators, {stats['causal_edges']} causal edges; {out}"
        )


def register(app: typer.Typer) -> None:
    """Add `pretrain` and `unify` to the CLI."""
    app.command("pretrain", help=_paragraphs(PRETRAIN_HELP))(pretrain)
    app.command("unify", help=_paragraphs(UNIFY_HELP))(unify)
