"""The `--llm SPEC` and `--config FILE` options every command that calls a model shares."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from unidomain.llm.backend import backend_help

CONFIG_HELP = "TOML settings file with an 'llm' table (default $UNIDOMAIN_CONFIG)."

# typer reads an option's settings afresh for each command, so one instance serves them all.
LLM_OPTION: Any = typer.Option(None, "--llm", metavar="SPEC", help=backend_help())
CONFIG_OPTION: Any = typer.Option(None, "--config", metavar="FILE", help=CONFIG_HELP)


def client_for(llm: str | None, config_file: Path | None, run_dir: Path | None) -> Any:
    """The LLM client of a command: settings file < environment < `--llm` spec."""
    from unidomain.llm.client import LLMClient

    return LLMClient.from_config(config_file, spec=llm, run_dir=run_dir)
