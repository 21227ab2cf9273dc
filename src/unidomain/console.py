"""Shared helpers of the command line (errors, JSON, progress); a leaf: it imports no stage."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, NoReturn

import typer

# Exit codes shared by every command (documented in each command's --help).
EXIT_OK = 0
EXIT_FAILED = 1  # the work ran and its answer is negative (errors found, no plan, call failed)
EXIT_USAGE = 2  # bad arguments, unreadable input, configuration
EXIT_INTERNAL = 3  # a bug in unidomain: reported in one line, traceback with UNIDOMAIN_DEBUG=1
EXIT_INTERRUPTED = 130

ProgressCallback = Callable[[str, int, int], None]
"""`callback(label, done, total)`: how library code reports progress; only the CLI draws it."""


def fail(message: str, code: int = EXIT_USAGE) -> NoReturn:
    """Print a one-line error to stderr and exit with `code` (2: input error)."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


def dumps(obj: Any) -> str:
    """`obj` as indented, key-sorted JSON (the one JSON style of every command)."""
    return json.dumps(obj, indent=2, sort_keys=True, ensure_ascii=False)


def print_json(obj: Any) -> None:
    """Print `obj` as indented, key-sorted JSON on stdout."""
    typer.echo(dumps(obj))


def plain(text: object) -> str:
    """`text` as a string that rich prints as it is: `[x]` is never read as markup."""
    from rich.markup import escape

    return escape(str(text))


def print_table(
    rows: Sequence[Sequence[object]],
    *,
    header: Sequence[str] = (),
    title: str | None = None,
) -> None:
    """Print a rich table on stdout; every cell and the title are printed as they are."""
    from rich.console import Console
    from rich.table import Table

    table = Table(
        *(plain(h) for h in header),
        title=plain(title) if title is not None else None,
        show_header=bool(header),
        title_justify="left",
    )
    for row in rows:
        table.add_row(*(plain(cell) for cell in row))
    Console().print(table)


def print_rich(text: object) -> None:
    """Print one line through rich (styles and width) with no markup read in `text`."""
    from rich.console import Console

    Console().print(plain(text))


@contextmanager
def progress(description: str, *, enabled: bool = True) -> Iterator[ProgressCallback]:
    """A progress callback: a rich bar on a terminal, one line per step on stderr otherwise."""
    if not enabled:
        yield lambda _label, _done, _total: None
        return
    if sys.stderr.isatty():
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
        )

        with Progress(
            TextColumn("{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            transient=True,
        ) as bar:
            task = bar.add_task(plain(description), total=None)

            def update(label: str, done: int, total: int) -> None:
                bar.update(
                    task,
                    description=plain(f"{description}: {label}"),
                    completed=done,
                    total=total or None,
                )

            yield update
        return

    last = [""]

    def line(label: str, done: int, total: int) -> None:
        # Not a terminal (a log, CI): one line per stage, not one per step.
        if label != last[0] or (total and done == total):
            last[0] = label
            typer.echo(
                f"{description}: {label} ({done}/{total})" if total else f"{description}: {label}",
                err=True,
            )

    yield line
