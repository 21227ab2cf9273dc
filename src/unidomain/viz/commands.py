"""CLI command `explore`: one offline HTML page for a stage's output (imports happen inside)."""

from __future__ import annotations

from pathlib import Path

import typer


def explore(
    folder: Path = typer.Argument(
        ...,
        help="A domain folder, a folder of them, a fusion output, a pretraining output, an "
        "evaluation output or a planning run.",
    ),
    out: Path | None = typer.Option(None, "--out", "-o", help="Folder for index.html."),
    png: Path | None = typer.Option(
        None, "--png", help="Also write figures: verbs.png; levels.png for a fusion output."
    ),
    serve: bool = typer.Option(False, "--serve", help="Serve the page on 127.0.0.1."),
    port: int = typer.Option(0, "--port", min=0, max=65535, help="Port for --serve (0: any)."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
) -> None:
    """Write one self-contained offline HTML page exploring a domain or a stage's output.

    The page makes no request and uses no CDN. FOLDER: a domain folder, a folder of them, a
    fusion, pretraining or evaluation output, or a planning run.

    Views, as the folder has them: the knowledge graph (search, provenance, filters, plans
    with the state after each step), the fusion tree with each merge decision, pretraining
    (keyframes on the energy curve, rounds, tests, verdicts), evaluation (per task plan and
    first failing step; SR, SPL, OR per class).

    --serve serves the page at a printed http://127.0.0.1 URL until Ctrl-C or SIGTERM
    (without -o the page lives in a temporary folder removed on exit).

    Exit codes: 0 written; 2 bad input (not one of the folders above, unreadable files).
    """
    import tempfile

    from unidomain.console import fail, print_json
    from unidomain.errors import InputError
    from unidomain.inputs import In, Out, check_paths
    from unidomain.viz.explore import build_site

    if out is None and not serve:
        fail("give --out DIR (or --serve)")
    check_paths(
        [In(folder, "folder", "FOLDER")],
        [Out(out, "folder", "-o"), Out(png, "folder", "--png", apart=False)],
    )
    with tempfile.TemporaryDirectory(prefix="unidomain-explore-") as tmp:
        target = out if out is not None else Path(tmp)
        try:
            result = build_site(folder, target, png)
        except InputError as exc:
            fail(str(exc))
        report = {
            "kind": result.kind,
            "page": str(result.page),
            "bytes": result.bytes,
            "png": [str(p) for p in result.pngs],
            **{k: v for k, v in result.stats.items()},
        }
        if json_out:
            print_json(report)
        else:
            counts = "".join(f", {v} {k.replace('_', ' ')}" for k, v in result.stats.items())
            typer.echo(f"{result.kind}: {result.page} ({result.bytes / 1e6:.2f} MB){counts}")
            for p in result.pngs:
                typer.echo(f"figure: {p}")
        if serve:
            from unidomain.viz.serve import serve_folder

            serve_folder(
                result.page.parent, port, lambda url: typer.echo(f"serving {url} (Ctrl-C stops)")
            )


def register(app: typer.Typer) -> None:
    """Add `explore` to the CLI."""
    app.command("explore")(explore)
