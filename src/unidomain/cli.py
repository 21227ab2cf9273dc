"""The `unidomain` command line: one typer sub-command per pipeline stage."""

from __future__ import annotations

import importlib
import os
import sys
from collections.abc import Iterator, Mapping, MutableMapping
from typing import Any, NoReturn

import click
import typer
import typer.main
from typer.core import TyperGroup

from unidomain.console import EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_USAGE
from unidomain.errors import UnidomainError

# Every command: name -> (the module whose `register(app)` adds it, its one line in
# `unidomain --help`). The top-level help is printed from this table alone, so it imports no
# stage: a command's module (and its libraries) is imported only when the command runs or
# shows its own help. Adding a stage means adding its lines here (a test checks that each line
# matches its command's own help).
COMMANDS: dict[str, tuple[str, str]] = {
    "check": (
        "unidomain.pddl.commands",
        "Parse and check a domain, optionally a problem, and validate a plan.",
    ),
    "fmt": (
        "unidomain.pddl.commands",
        "Print PDDL in canonical form (sorted, stable indentation), or rewrite it in place.",
    ),
    "graph": (
        "unidomain.pddl.commands",
        "Knowledge-graph counts: predicates, operators, causal edges, components.",
    ),
    "solve": (
        "unidomain.planner.commands",
        "Solve a task with a planner; the plan is re-validated before it is reported.",
    ),
    "doctor": (
        "unidomain.doctor",
        "Report what is installed and configured (never prints API keys).",
    ),
    "llm": (
        "unidomain.llm.commands",
        "Talk to the configured language/vision model (cache, retries and ledger included).",
    ),
    "keyframes": (
        "unidomain.keyframes.commands",
        "Extract keyframes from demonstrations (energy extrema in an adaptive window).",
    ),
    "fuse": (
        "unidomain.fusion.commands",
        "Fuse atomic domains into one meta-domain by binary-tree merging.",
    ),
    "retrieve": (
        "unidomain.fusion.commands",
        "Choose the atomic domains a task class needs; prints their folders (one a line).",
    ),
    "plan": (
        "unidomain.online.commands",
        "Plan a task on a meta-domain: grounding (LLM, or --problem), filtering, optimal plan, "
        "skills.",
    ),
    "plan-batch": (
        "unidomain.online.commands",
        "Plan every task of a manifest; rerunning skips the tasks already finished (status.jsonl).",
    ),
    "demo": (
        "unidomain.online.commands",
        "The paper's overview task on the shipped meta-domain: plan, skills, validation, report.",
    ),
    "pretrain": (
        "unidomain.pretrain.commands",
        "Learn one atomic domain per demonstration of a manifest, in a closed loop.",
    ),
    "unify": (
        "unidomain.pretrain.commands",
        "Unify the passing atomic domains of FOLDER into one domain.",
    ),
    "evaluate": (
        "unidomain.bench.commands",
        "Simulate a plan in a task's reference world: success, cost, c*, steps, failure.",
    ),
    "eval": (
        "unidomain.bench.commands",
        "Score a method or a folder of plans on a suite: SR, SPL, OR(K), per task and per class.",
    ),
    "report": (
        "unidomain.bench.commands",
        "Compare results folders: SR, SPL and OR at K = 2, 1, 0 per method and class.",
    ),
    "explore": (
        "unidomain.viz.commands",
        "Write one self-contained offline HTML page exploring a domain or a stage's output.",
    ),
}
COMMAND_MODULES: list[str] = list(dict.fromkeys(module for module, _ in COMMANDS.values()))

_loaded: dict[str, dict[str, click.Command]] = {}


def _no_options() -> None:
    """A group callback that takes nothing."""


def load_module_commands(module: str) -> dict[str, click.Command]:
    """The click commands that `module.register` adds, imported once per process."""
    if module not in _loaded:
        scratch = typer.Typer(add_completion=False, rich_markup_mode=None)
        scratch.callback()(_no_options)  # a group even when the module adds one command
        importlib.import_module(module).register(scratch)
        group = typer.main.get_command(scratch)
        assert isinstance(group, click.Group)
        _loaded[module] = dict(group.commands)
    return _loaded[module]


class _LazyCommands(MutableMapping[str, click.Command]):
    """The group's commands: names from `COMMANDS`, each command built on first access."""

    def __init__(self, extra: Mapping[str, click.Command]) -> None:
        self._extra = dict(extra)

    def __getitem__(self, name: str) -> click.Command:
        if name in self._extra:
            return self._extra[name]
        if name not in COMMANDS:
            raise KeyError(name)
        return load_module_commands(COMMANDS[name][0])[name]

    def __setitem__(self, name: str, cmd: click.Command) -> None:
        self._extra[name] = cmd

    def __delitem__(self, name: str) -> None:
        del self._extra[name]

    def __iter__(self) -> Iterator[str]:
        return iter(dict.fromkeys([*COMMANDS, *self._extra]))

    def __len__(self) -> int:
        return len(set(COMMANDS) | set(self._extra))


class LazyGroup(TyperGroup):
    """A typer group whose commands are imported when used, listed from `COMMANDS`."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.commands = _LazyCommands(self.commands)

    def list_commands(self, ctx: click.Context) -> list[str]:  # noqa: ARG002
        """Command names in table order."""
        return list(self.commands)

    def format_commands(
        self,
        ctx: click.Context,  # noqa: ARG002
        formatter: click.HelpFormatter,
    ) -> None:
        """The command list from the table's one-liners, without importing any command."""
        rows = [(name, help_) for name, (_, help_) in COMMANDS.items()]
        with formatter.section("Commands"):
            formatter.write_dl(rows)


app = typer.Typer(
    name="unidomain",
    help="Learn, fuse and plan with unified PDDL domains from robot demonstrations.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    # Plain click help: typer's rich help costs 0.25 s of imports before anything is printed.
    rich_markup_mode=None,
    cls=LazyGroup,
)


@app.callback()
def _root() -> None:
    """Learn, fuse and plan with unified PDDL domains from robot demonstrations."""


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
        from unidomain.llm.redact import redact

        typer.echo(f"error: {redact(str(exc))}", err=True)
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
        from unidomain.llm.redact import redact

        typer.echo(
            f"internal error: {type(exc).__name__}: {redact(str(exc))} (a bug in unidomain; "
            "rerun with UNIDOMAIN_DEBUG=1 for the traceback)",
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
