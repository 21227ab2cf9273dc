"""CLI commands of the PDDL core: `check`, `fmt` and `graph` (each calls one function of
`unidomain.pddl.api` and prints)."""

from __future__ import annotations

from pathlib import Path

import typer

from unidomain.console import EXIT_FAILED, fail, print_json
from unidomain.errors import PDDLError
from unidomain.pddl.api import check_files, format_files, graph_files

STRICT_HELP = (
    "Strict reading: no repairs of LLM-style text (lenient is the default). A UTF-8 "
    "byte-order mark is an error under --strict, a repair warning otherwise."
)


def check(
    domain: Path = typer.Argument(..., help="Domain file."),
    problem: Path | None = typer.Argument(None, help="Problem file (optional)."),
    plan: Path | None = typer.Argument(None, help="Plan file to validate (optional)."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
    strict: bool = typer.Option(False, "--strict", help=STRICT_HELP),
) -> None:
    """Parse and check a domain, optionally a problem, and validate a plan.

    Last line: the counts and, for a plan, its failing step (number, action, false preconditions).

    --json prints one object, also when a file cannot be read (diagnostic code 'unreadable').

    Exit codes:
    0 no error and the plan (if given) is valid;
    1 errors found, or the plan fails;
    2 a file cannot be read (missing, not a regular file, over $UNIDOMAIN_MAX_INPUT_MB: 16 MB).
    """
    report = check_files(domain, problem, plan, lenient=not strict)
    if json_out:
        print_json(report.to_dict())
    else:
        for d in report.diagnostics:
            if d.code == "unreadable":  # an input error: on stderr, like every command's
                typer.echo(f"error: {d.file}: {d.message}", err=True)
            else:
                typer.echo(str(d))
        typer.echo(report.summary())  # the plan's verdict, once
    raise typer.Exit(report.exit_code)


def fmt(
    files: list[Path] = typer.Argument(..., help="PDDL domain or problem files."),
    in_place: bool = typer.Option(False, "--in-place", "-i", help="Rewrite the files."),
    check_only: bool = typer.Option(
        False, "--check", help="Exit 1 if a file is not in canonical form; write nothing."
    ),
    strict: bool = typer.Option(False, "--strict", help=STRICT_HELP),
) -> None:
    """Print PDDL in canonical form (sorted, stable indentation), or rewrite it in place.

    With -i every file is checked writable before any is rewritten (atomically).

    Exit codes:
    0 done (with --check: every file is canonical);
    1 a file has PDDL errors, or (with --check) is not canonical;
    2 a file cannot be read or written, or bad arguments.
    """
    if in_place and check_only:
        fail("--in-place and --check exclude each other")
    try:
        results = format_files(files, lenient=not strict, in_place=in_place)
    except PDDLError as exc:  # the text has errors: the answer is negative, not a usage error
        fail(str(exc), EXIT_FAILED)
    if check_only:
        changed = [r.path for r in results if r.changed]
        for path in changed:
            typer.echo(f"{path}: not canonical")
        raise typer.Exit(EXIT_FAILED if changed else 0)
    if not in_place:
        for r in results:
            typer.echo(r.canonical, nl=False)


def graph(
    domains: list[Path] = typer.Argument(..., help="One or more domain files (merged)."),
    json_out: bool = typer.Option(False, "--json", help="Print counts as JSON."),
    html_out: Path | None = typer.Option(None, "--html", help="Write an HTML drawing (a file)."),
    graphml_out: Path | None = typer.Option(None, "--graphml", help="Write GraphML (a file)."),
    full_json: Path | None = typer.Option(
        None, "--export-json", help="Write every node and edge as JSON (a file)."
    ),
    strict: bool = typer.Option(False, "--strict", help=STRICT_HELP),
) -> None:
    """Knowledge-graph counts: predicates, operators, causal edges, components.

    Output paths are checked before the domains are read; files are written atomically.

    Exit codes:
    0 done;
    2 a domain cannot be read or has errors, or an output cannot be written.
    """
    from unidomain.inputs import In, Out, check_paths

    check_paths(
        [In(d, "any", "DOMAIN") for d in domains],
        [
            Out(html_out, "file", "--html"),
            Out(graphml_out, "file", "--graphml"),
            Out(full_json, "file", "--export-json"),
        ],
    )
    stats = graph_files(
        domains, lenient=not strict, html=html_out, graphml=graphml_out, export_json=full_json
    )
    if json_out:
        print_json(stats)
    else:
        for key, value in stats.items():
            shown = ", ".join(value) if isinstance(value, list) else value
            typer.echo(f"{key}: {shown}")


def register(app: typer.Typer) -> None:
    """Add `check`, `fmt` and `graph` to the CLI."""
    app.command("check")(check)
    app.command("fmt")(fmt)
    app.command("graph")(graph)
