"""The `unidomain` command line: one typer sub-command per pipeline stage."""

from __future__ import annotations

import importlib
import os
import sys
from typing import NoReturn

import click
import typer

from unidomain.console import EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_USAGE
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
    "unidomain.online.commands",
    "unidomain.pretrain.commands",
    "unidomain.bench.commands",
    "unidomain.viz.commands",
]


def _register_all() -> None:
    for name in COMMAND_MODULES:
        module = importlib.import_module(name)
        module.register(app)


_register_all()


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the app; usage errors, our errors and bugs each end in one clear message."""
    from unidomain.processes import Interrupted, forward_signals

    try:
        # SIGTERM and Ctrl-C: every child process group is stopped, `finally` blocks run.
        with forward_signals() as caught:
            code = app(args=argv, standalone_mode=False)
    except Interrupted as exc:
        _interrupted(exc.signum)
    except click.exceptions.ClickException as exc:  # usage errors: usage line and one sentence
        exc.show()
        sys.exit(EXIT_USAGE)
    except UnidomainError as exc:
        typer.echo(f"error: {exc}", err=True)
        sys.exit(exc.exit_code)
    except (typer.Exit, click.exceptions.Exit) as exc:
        sys.exit(exc.exit_code)
    except (typer.Abort, click.exceptions.Abort, KeyboardInterrupt):
        typer.echo("interrupted", err=True)
        sys.exit(EXIT_INTERRUPTED)
    except BrokenPipeError:
        # `unidomain ... | head`: the reader went away; nothing more to say.
        sys.stderr.close()
        sys.exit(0)
    except Exception as exc:
        if os.environ.get("UNIDOMAIN_DEBUG"):
            raise
        typer.echo(
            f"internal error: {type(exc).__name__}: {exc} (a bug in unidomain; rerun with "
            "UNIDOMAIN_DEBUG=1 for the traceback)",
            err=True,
        )
        sys.exit(EXIT_INTERNAL)
    if caught.signum:  # typer turned the interrupt into exit code 130; say which signal it was
        _interrupted(caught.signum)
    sys.exit(code if isinstance(code, int) else 0)


def _interrupted(signum: int) -> NoReturn:
    """One line and exit 128 + signal: 130 for Ctrl-C, 143 for SIGTERM."""
    import signal as signals

    name = signals.Signals(signum).name
    typer.echo(f"interrupted by {name}: child processes stopped, temporary files removed", err=True)
    sys.exit(128 + signum)
