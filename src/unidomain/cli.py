"""The `unidomain` command line: one typer sub-command per pipeline stage."""

from __future__ import annotations

import importlib
import json
import sys
from typing import Any, NoReturn

import typer

from unidomain.errors import UnidomainError

app = typer.Typer(
    name="unidomain",
    help="Learn, fuse and plan with unified PDDL domains from robot demonstrations.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

# Each stage keeps its commands next to its code; a module here exposes `register(app)`.
# Adding a stage means adding its module path to this list, nothing else.
COMMAND_MODULES: list[str] = [
    "unidomain.pddl.commands",
    "unidomain.planner.commands",
    "unidomain.doctor",
    "unidomain.llm.commands",
    "unidomain.keyframes.commands",
    "unidomain.fusion.commands",
]


def fail(message: str, code: int = 2) -> NoReturn:
    """Print a one-line error to stderr and exit with `code` (2: input error)."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


def print_json(obj: Any) -> None:
    """Print `obj` as indented, key-sorted JSON on stdout."""
    typer.echo(json.dumps(obj, indent=2, sort_keys=True, ensure_ascii=False))


def _register_all() -> None:
    for name in COMMAND_MODULES:
        module = importlib.import_module(name)
        module.register(app)


_register_all()


def main() -> None:
    """Entry point: run the app and turn any UnidomainError into a one-line message."""
    try:
        code = app(standalone_mode=False)
    except UnidomainError as exc:
        typer.echo(f"error: {exc}", err=True)
        sys.exit(exc.exit_code)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except typer.Abort:
        typer.echo("aborted", err=True)
        sys.exit(130)
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        sys.exit(130)
    except Exception as exc:  # click usage errors and the like
        import click

        if isinstance(exc, click.exceptions.ClickException):
            exc.show()
            sys.exit(2)
        raise
    sys.exit(code if isinstance(code, int) else 0)
