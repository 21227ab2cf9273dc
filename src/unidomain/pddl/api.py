"""What `unidomain check`, `fmt` and `graph` do, as library calls (the commands only print).

- `check_files(domain, problem, plan)`: read, check and validate; a `CheckReport` with the
  diagnostics, the plan's validation, the summary line and the exit code. Unreadable files are
  diagnostics too (code `unreadable`, exit code 2), so `--json` always prints one object.
- `format_file(path)`: the canonical text of a domain or problem file (`FormatResult`), with
  the comment lines at its top kept;
  `format_files(paths, in_place=True)` rewrites them atomically, checking first that every
  file can be written.
- `graph_files(domains, html=..., graphml=..., export_json=...)`: the knowledge-graph counts;
  every output path is checked before the work and written atomically.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from unidomain.console import EXIT_FAILED, EXIT_OK, EXIT_USAGE
from unidomain.errors import InputError, PDDLError
from unidomain.files import atomic_write_text, check_writable_file
from unidomain.pddl.checks import check_domain, check_problem
from unidomain.pddl.diagnostics import Diagnostic, Severity, has_errors, sort_diagnostics
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.reader import parse_domain, parse_problem, read_domain, read_text
from unidomain.pddl.simulate import PlanSyntaxError, ValidationResult, parse_plan, validate_plan
from unidomain.pddl.writer import write_domain, write_problem

_KIND = re.compile(r"\(\s*define\s*\(\s*(domain|problem)\b", re.IGNORECASE)


def detect_kind(text: str) -> str | None:
    """'domain' or 'problem' from the first `(define (...)` in `text`."""
    m = _KIND.search(text)
    return m.group(1).lower() if m else None


def _unreadable(path: Path, exc: InputError) -> Diagnostic:
    """An unreadable input as a diagnostic (the message without the leading file name)."""
    message = str(exc)
    prefix = f"{path}: "
    if message.startswith(prefix):
        message = message[len(prefix) :]
    return Diagnostic(Severity.ERROR, "unreadable", f"cannot read: {message}", str(path))


@dataclass
class CheckReport:
    """The outcome of `check_files`: diagnostics, the plan's validation and the verdict."""

    diagnostics: list[Diagnostic] = field(default_factory=list)
    validation: ValidationResult | None = None
    plan_note: str | None = None  # why a given plan was not validated
    input_error: bool = False  # a file could not be read at all

    @property
    def plan_given(self) -> bool:
        """Whether a plan was part of the check."""
        return self.validation is not None or self.plan_note is not None

    @property
    def ok(self) -> bool:
        """No error, and the plan (if any) is valid."""
        if has_errors(self.diagnostics) or self.input_error:
            return False
        return not self.plan_given or (self.validation is not None and self.validation.valid)

    @property
    def exit_code(self) -> int:
        """0 when ok, 2 when an input could not be read, 1 otherwise."""
        if self.input_error:
            return EXIT_USAGE
        return EXIT_OK if self.ok else EXIT_FAILED

    @property
    def plan_message(self) -> str | None:
        """One line about the plan: valid, the failing step and its false preconditions, ..."""
        if self.validation is not None:
            return self.validation.message
        return self.plan_note

    def summary(self) -> str:
        """The last line `check` prints: counts, then the plan's verdict (naming a failing
        step, its action and the preconditions that are false)."""
        n_err = sum(1 for d in self.diagnostics if d.is_error)
        line = f"{n_err} errors, {len(self.diagnostics) - n_err} warnings/notes"
        if self.validation is not None:
            verdict = "plan valid" if self.validation.valid else "plan invalid"
            detail = self.validation.message.removeprefix("plan valid: ")
            line += f"; {verdict}: {detail}"
        elif self.plan_note is not None:
            line += f"; plan {self.plan_note}"
        return line

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of `check --json`."""
        plan: dict[str, Any] | None = None
        if self.validation is not None:
            plan = self.validation.to_dict()
        elif self.plan_note is not None:
            plan = {"valid": False, "message": self.plan_note}
        return {
            "ok": self.ok,
            "errors": sum(1 for d in self.diagnostics if d.is_error),
            "warnings": sum(1 for d in self.diagnostics if not d.is_error),
            "diagnostics": [d.to_dict() for d in self.diagnostics],
            "plan": plan,
            "summary": self.summary(),
        }


def _read_model(
    path: Path, kind: str, lenient: bool, diags: list[Diagnostic]
) -> Domain | Problem | None:
    """Parse `path`; append its diagnostics; None when unreadable (reported) or unusable."""
    try:
        text = read_text(path)
    except InputError as exc:
        diags.append(_unreadable(path, exc))
        return None
    res = (parse_domain if kind == "domain" else parse_problem)(text, str(path), lenient)
    diags += res.diagnostics
    return res.model


def _validate(report: CheckReport, plan: Path, dom: Domain | None, prob: Problem | None) -> None:
    try:
        steps = parse_plan(read_text(plan), str(plan))
    except PlanSyntaxError as exc:
        report.diagnostics.append(
            Diagnostic(Severity.ERROR, "plan-syntax", exc.detail, str(plan), exc.line)
        )
        report.plan_note = "not validated: the plan file has a syntax error"
        return
    except InputError as exc:
        report.diagnostics.append(_unreadable(plan, exc))
        report.input_error = True
        report.plan_note = "not validated: the plan file cannot be read"
        return
    if dom is None or prob is None or has_errors(report.diagnostics):
        report.plan_note = "not validated: the task has errors"
        return
    report.validation = validate_plan(dom, prob, steps)


def check_files(
    domain: str | Path,
    problem: str | Path | None = None,
    plan: str | Path | None = None,
    lenient: bool = True,
) -> CheckReport:
    """Read and check a domain, optionally a problem, and validate a plan; never raises for
    bad input (unreadable files become `unreadable` diagnostics)."""
    diags: list[Diagnostic] = []
    model = _read_model(Path(domain), "domain", lenient, diags)
    report = CheckReport()
    report.input_error = any(d.code == "unreadable" for d in diags)
    dom = model if isinstance(model, Domain) else None
    if dom is not None and not has_errors(diags):
        diags += check_domain(dom)
    prob: Problem | None = None
    if problem is not None:
        pmodel = _read_model(Path(problem), "problem", lenient, diags)
        report.input_error = any(d.code == "unreadable" for d in diags)
        prob = pmodel if isinstance(pmodel, Problem) else None
        if dom is not None and prob is not None and not has_errors(diags):
            diags += check_problem(dom, prob)
    report.diagnostics = sort_diagnostics(diags)
    if plan is not None:
        _validate(report, Path(plan), dom, prob)
        report.diagnostics = sort_diagnostics(report.diagnostics)
    return report


@dataclass(frozen=True)
class FormatResult:
    """A file's text and its canonical form."""

    path: Path
    original: str
    canonical: str

    @property
    def changed(self) -> bool:
        """Whether the file is not in canonical form."""
        return self.original != self.canonical


def format_text(text: str, file: str | None = None, lenient: bool = True) -> str:
    """The canonical text of a domain or problem; raises PDDLError when it has errors."""
    kind = detect_kind(text)
    if kind is None:
        raise InputError(
            f"{file or '<text>'}: no '(define (domain ...)' or '(define (problem ...)' found"
        )
    res = (parse_domain if kind == "domain" else parse_problem)(text, file, lenient)
    if res.model is None or has_errors(res.diagnostics):
        errors = [d for d in res.diagnostics if d.is_error]
        raise PDDLError(str(errors[0]) if errors else f"{file}: cannot read", res.diagnostics)
    body = write_domain(res.model) if isinstance(res.model, Domain) else write_problem(res.model)
    return leading_comments(text) + body


def leading_comments(text: str) -> str:
    """The comment lines at the top of `text` (before anything else), which `fmt` keeps;
    blank lines between them are kept, trailing white space and a BOM are not."""
    kept: list[str] = []
    for line in text.removeprefix("\ufeff").splitlines():
        stripped = line.strip()
        if stripped.startswith(";"):
            kept.append(stripped)
        elif stripped:
            break
        elif kept:
            kept.append("")
    while kept and not kept[-1]:
        kept.pop()
    return "".join(line + "\n" for line in kept)


def format_file(path: str | Path, lenient: bool = True) -> FormatResult:
    """Read `path` and compute its canonical form (InputError/PDDLError on bad input)."""
    p = Path(path)
    text = read_text(p)
    return FormatResult(p, text, format_text(text, str(p), lenient))


def format_files(
    paths: list[Path], lenient: bool = True, in_place: bool = False
) -> list[FormatResult]:
    """Canonical forms of every file; with `in_place`, rewrite those that changed (atomic).

    Every file is checked writable before anything is written, so one read-only file leaves
    all files as they were.
    """
    if in_place:
        for p in paths:
            check_writable_file(p)
    results = [format_file(p, lenient) for p in paths]
    if in_place:
        for r in results:
            if r.changed:
                _write(r.path, r.canonical)
    return results


def _write(path: Path, text: str) -> None:
    try:
        atomic_write_text(path, text)
    except OSError as exc:
        raise InputError(f"{path}: cannot write it ({exc.strerror or exc})") from None


def graph_files(
    domains: list[Path],
    lenient: bool = True,
    html: Path | None = None,
    graphml: Path | None = None,
    export_json: Path | None = None,
) -> dict[str, Any]:
    """The knowledge-graph counts of the merged domains; writes the requested drawings and
    exports (output paths checked before reading anything, files written atomically)."""
    from unidomain.pddl.graph import build_graph, graph_stats, write_graphml, write_html, write_json

    outputs = [p for p in (html, graphml, export_json) if p is not None]
    for p in outputs:
        check_writable_file(p)
    models = [read_domain(p, lenient=lenient) for p in domains]
    g = build_graph(models)
    try:
        if html is not None:
            write_html(g, html, title=", ".join(m.name for m in models))
        if graphml is not None:
            write_graphml(g, graphml)
        if export_json is not None:
            write_json(g, export_json)
    except OSError as exc:
        raise InputError(f"cannot write the graph output ({exc.strerror or exc})") from None
    return graph_stats(g)
