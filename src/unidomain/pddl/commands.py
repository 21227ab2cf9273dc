"""CLI commands of the PDDL core: `check`, `fmt` and `graph`."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import typer

from unidomain.pddl.checks import check_domain, check_problem
from unidomain.pddl.diagnostics import Diagnostic, has_errors, sort_diagnostics
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.reader import parse_domain, parse_problem, read_text

_KIND = re.compile(r"\(\s*define\s*\(\s*(domain|problem)\b", re.IGNORECASE)

STRICT_HELP = "Strict reading: no repairs of LLM-style text (lenient is the default)."


def detect_kind(text: str) -> str | None:
    """'domain' or 'problem' from the first `(define (...)` in `text`."""
    m = _KIND.search(text)
    return m.group(1).lower() if m else None


def _print_diagnostics(diags: list[Diagnostic]) -> None:
    for d in diags:
        typer.echo(str(d), err=False)


def register(app: typer.Typer) -> None:
    """Add `check`, `fmt` and `graph` to the CLI."""

    @app.command()
    def check(
        domain: Path = typer.Argument(..., help="Domain file."),
        problem: Path | None = typer.Argument(None, help="Problem file (optional)."),
        plan: Path | None = typer.Argument(None, help="Plan file to validate (optional)."),
        json_out: bool = typer.Option(False, "--json", help="Print one JSON object."),
        strict: bool = typer.Option(False, "--strict", help=STRICT_HELP),
    ) -> None:
        """Parse and check a domain, optionally a problem, and validate a plan.

        Exit 0 when there is no error, 1 when there are errors (including a failing plan).
        """
        from unidomain.console import print_json
        from unidomain.pddl.simulate import parse_plan, validate_plan

        lenient = not strict
        dres = parse_domain(read_text(domain), str(domain), lenient)
        diags = list(dres.diagnostics)
        dom = dres.model if isinstance(dres.model, Domain) else None
        if dom is not None and not has_errors(diags):
            diags += check_domain(dom)
        prob: Problem | None = None
        if problem is not None:
            pres = parse_problem(read_text(problem), str(problem), lenient)
            diags += pres.diagnostics
            prob = pres.model if isinstance(pres.model, Problem) else None
            if dom is not None and prob is not None and not has_errors(diags):
                diags += check_problem(dom, prob)
        diags = sort_diagnostics(diags)
        validation: dict[str, Any] | None = None
        plan_failed = False
        if plan is not None:
            if dom is None or prob is None or has_errors(diags):
                validation = {"valid": False, "message": "not validated: the task has errors"}
                plan_failed = True
            else:
                from unidomain.pddl.simulate import ValidationResult

                steps = parse_plan(read_text(plan), str(plan))
                res: ValidationResult = validate_plan(dom, prob, steps)
                validation = res.to_dict()
                plan_failed = not res.valid
        errors = has_errors(diags) or plan_failed
        if json_out:
            print_json(
                {
                    "ok": not errors,
                    "errors": sum(1 for d in diags if d.is_error),
                    "warnings": sum(1 for d in diags if not d.is_error),
                    "diagnostics": [d.to_dict() for d in diags],
                    "plan": validation,
                }
            )
        else:
            _print_diagnostics(diags)
            if validation is not None:
                typer.echo(f"{plan}: {validation['message']}")
            n_err = sum(1 for d in diags if d.is_error)
            n_warn = len(diags) - n_err
            typer.echo(f"{n_err} errors, {n_warn} warnings/notes")
        raise typer.Exit(1 if errors else 0)

    @app.command()
    def fmt(
        files: list[Path] = typer.Argument(..., help="PDDL domain or problem files."),
        in_place: bool = typer.Option(False, "--in-place", "-i", help="Rewrite the files."),
        check_only: bool = typer.Option(
            False, "--check", help="Exit 1 if a file is not in canonical form; write nothing."
        ),
        strict: bool = typer.Option(False, "--strict", help=STRICT_HELP),
    ) -> None:
        """Print PDDL in canonical form (sorted, stable indentation), or rewrite it in place."""
        from unidomain.console import fail
        from unidomain.files import atomic_write_text
        from unidomain.pddl.writer import write_domain, write_problem

        changed = []
        for path in files:
            text = read_text(path)
            kind = detect_kind(text)
            if kind is None:
                fail(f"{path}: no '(define (domain ...)' or '(define (problem ...)' found")
            res = (parse_domain if kind == "domain" else parse_problem)(text, str(path), not strict)
            if res.model is None or has_errors(res.diagnostics):
                first = next(d for d in res.diagnostics if d.is_error)
                fail(str(first), 1)
            assert res.model is not None
            out = (
                write_domain(res.model)
                if isinstance(res.model, Domain)
                else write_problem(res.model)
            )
            if out != text:
                changed.append(path)
            if check_only:
                continue
            if in_place:
                if out != text:
                    atomic_write_text(path, out)
            else:
                typer.echo(out, nl=False)
        if check_only:
            for path in changed:
                typer.echo(f"{path}: not canonical")
            raise typer.Exit(1 if changed else 0)

    @app.command()
    def graph(
        domains: list[Path] = typer.Argument(..., help="One or more domain files (merged)."),
        json_out: bool = typer.Option(False, "--json", help="Print counts as JSON."),
        html_out: Path | None = typer.Option(None, "--html", help="Write an HTML drawing."),
        graphml_out: Path | None = typer.Option(None, "--graphml", help="Write GraphML."),
        full_json: Path | None = typer.Option(
            None, "--export-json", help="Write every node and edge as JSON."
        ),
        strict: bool = typer.Option(False, "--strict", help=STRICT_HELP),
    ) -> None:
        """Knowledge-graph counts: predicates, operators, causal edges, components."""
        from unidomain.console import print_json
        from unidomain.pddl.graph import (
            build_graph,
            graph_stats,
            write_graphml,
            write_html,
            write_json,
        )
        from unidomain.pddl.reader import read_domain

        models = [read_domain(p, lenient=not strict) for p in domains]
        g = build_graph(models)
        stats = graph_stats(g)
        if html_out:
            write_html(g, html_out, title=", ".join(m.name for m in models))
        if graphml_out:
            write_graphml(g, graphml_out)
        if full_json:
            write_json(g, full_json)
        if json_out:
            print_json(stats)
        else:
            for key, value in stats.items():
                shown = ", ".join(value) if isinstance(value, list) else value
                typer.echo(f"{key}: {shown}")
