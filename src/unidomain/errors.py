"""The package's exception hierarchy: every user-facing failure is a UnidomainError."""

from __future__ import annotations

from typing import Any


class UnidomainError(Exception):
    """Base class of every error the CLI reports as a one-line message with exit code 2."""

    exit_code: int = 2


class InputError(UnidomainError):
    """A file, argument or configuration given by the user cannot be used."""


class PDDLError(InputError):
    """PDDL text that cannot be read; carries the diagnostics that explain why."""

    def __init__(self, message: str, diagnostics: list[Any] | None = None) -> None:
        super().__init__(message)
        self.diagnostics = list(diagnostics or [])


class PlannerError(UnidomainError):
    """The planner could not be run at all (missing binary, broken installation)."""


class ConfigError(InputError):
    """A configuration file or value is invalid."""
