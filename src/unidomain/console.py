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


def cell(value: Any) -> str:
    """A value as a person reads it: `-` for nothing, numbers plainly, lists joined, no reprs."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.3f}".rstrip("0").rstrip(".") if value != int(value) else str(int(value))
    if isinstance(value, dict):
        return ", ".join(f"{k} {cell(v)}" for k, v in value.items()) or "none"
    if isinstance(value, list | tuple):
        return ", ".join(cell(v) for v in value) or "none"
    return str(value)


def table(headers: list[str], rows: list[list[Any]]) -> str:
    """Rows as aligned plain-text columns under `headers` (numbers right-aligned)."""
    texts = [[cell(v) for v in row] for row in rows]
    widths = [max([len(h)] + [len(r[i]) for r in texts]) for i, h in enumerate(headers)]
    numeric = [
        all(isinstance(row[i], int | float) and not isinstance(row[i], bool) for row in rows)
        and bool(rows)
        for i in range(len(headers))
    ]

    def line(values: list[str]) -> str:
        parts = [v.rjust(w) if num else v.ljust(w) for v, w, num in zip(values, widths, numeric)]
        return "  ".join(parts).rstrip()

    return "\n".join([line(headers), line(["-" * w for w in widths]), *map(line, texts)])


def summary_text(summary: dict[str, Any]) -> str:
    """A run summary for people: scalars as `name  value` lines, lists of records as tables."""
    scalars: list[list[Any]] = []
    tables: list[str] = []
    for key, value in summary.items():
        label = key.replace("_", " ")
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            headers = list(dict.fromkeys(k for v in value for k in v))
            rows = [[v.get(h) for h in headers] for v in value]
            tables.append(f"{label}:\n{table(headers, rows)}")
        else:
            scalars.append([label, cell(value)])
    width = max((len(k) for k, _ in scalars), default=0)
    lines = [f"{k.ljust(width)}  {v}" for k, v in scalars]
    return "\n\n".join(["\n".join(lines), *tables]) if tables else "\n".join(lines)
