"""The executor flags every batch command shares, and the options a batch runs with."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import typer

from unidomain.executors import EXECUTORS, ExecutorOptions, executor_help

# typer reads an option's settings afresh for each command, so one instance serves them all.
EXECUTOR_OPTION: Any = typer.Option("local", "--executor", help=executor_help())
ADDRESS_OPTION: Any = typer.Option(
    None,
    "--address",
    metavar="ADDR",
    help="Ray cluster to join: HOST:PORT of its head, ray://HOST:PORT, or auto (a cluster "
    "started on this machine with `ray start`, else a new local one; the default).",
)
WORKERS_HELP = "Items run at once (default: 1 locally; on Ray, the cluster's CPUs)."


def cli_options(executor: str, address: str | None, workers: int | None) -> ExecutorOptions:
    """ExecutorOptions from the command line (InputError for an unknown executor)."""
    EXECUTORS.lookup(executor, "--executor")
    return ExecutorOptions(name=executor, workers=workers, address=address)


def executor_options(
    options: ExecutorOptions | None, workers: int | None, client: Any = None
) -> ExecutorOptions:
    """The options a batch runs with: `options` (or the local executor with `workers`), the
    model budget taken from the client's configuration (concurrency, requests per minute)."""
    options = options or ExecutorOptions(workers=workers)
    if options.workers is None and options.name == "local":
        options = replace(options, workers=workers)
    if client is not None:
        cfg = client.config
        options = replace(options, max_concurrency=cfg.max_concurrency, rpm=cfg.requests_per_minute)
    return options
