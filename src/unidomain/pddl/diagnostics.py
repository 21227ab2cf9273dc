"""Structured diagnostics: severity, code, message and source position."""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

from unidomain.pddl.model import SourcePos


class Severity(str, enum.Enum):
    """How bad a diagnostic is; only errors make input unusable."""

    ERROR = "error"
    WARNING = "warning"
    INFO = "info"


@dataclass(frozen=True)
class Diagnostic:
    """One finding about PDDL text or a model, with where it is."""

    severity: Severity
    code: str
    message: str
    file: str | None = None
    line: int | None = None
    column: int | None = None

    @classmethod
    def at(
        cls,
        severity: Severity,
        code: str,
        message: str,
        pos: SourcePos | None,
        file: str | None = None,
    ) -> Diagnostic:
        """Build a diagnostic located at `pos` (or only in `file` when there is no position)."""
        if pos is None:
            return cls(severity, code, message, file)
        return cls(severity, code, message, pos.file or file, pos.line, pos.column)

    @property
    def is_error(self) -> bool:
        """Whether this diagnostic is an error."""
        return self.severity is Severity.ERROR

    def to_dict(self) -> dict[str, Any]:
        """The JSON shape of DESIGN.md §4."""
        return {
            "severity": self.severity.value,
            "code": self.code,
            "message": self.message,
            "file": self.file,
            "line": self.line,
            "column": self.column,
        }

    def __str__(self) -> str:
        where = self.file or "<text>"
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        return f"{where}: {self.severity.value}: {self.message} [{self.code}]"


def has_errors(diagnostics: list[Diagnostic]) -> bool:
    """Whether any diagnostic is an error."""
    return any(d.is_error for d in diagnostics)


def sort_diagnostics(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """Diagnostics in file/line order, errors first on a tie; duplicates removed."""
    order = {Severity.ERROR: 0, Severity.WARNING: 1, Severity.INFO: 2}
    unique = list(dict.fromkeys(diagnostics))
    return sorted(
        unique,
        key=lambda d: (d.file or "", d.line or 0, d.column or 0, order[d.severity], d.code),
    )
