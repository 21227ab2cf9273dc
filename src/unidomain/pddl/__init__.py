"""PDDL: the typed model, reader (strict and lenient), writer, checks, simulator and graph."""

from unidomain.pddl.checks import check_domain, check_problem
from unidomain.pddl.diagnostics import Diagnostic, Severity, has_errors
from unidomain.pddl.model import (
    Atom,
    Domain,
    Literal,
    Operator,
    Plan,
    PlanStep,
    Predicate,
    Problem,
    SourcePos,
    TypedName,
)
from unidomain.pddl.names import is_pddl_name, pddl_name
from unidomain.pddl.reader import (
    ReadResult,
    parse_domain,
    parse_problem,
    read_domain,
    read_problem,
)
from unidomain.pddl.simulate import ValidationResult, parse_plan, validate_plan
from unidomain.pddl.writer import write_domain, write_plan, write_problem

__all__ = [
    "Atom",
    "Diagnostic",
    "Domain",
    "Literal",
    "Operator",
    "Plan",
    "PlanStep",
    "Predicate",
    "Problem",
    "ReadResult",
    "Severity",
    "SourcePos",
    "TypedName",
    "ValidationResult",
    "check_domain",
    "check_problem",
    "has_errors",
    "is_pddl_name",
    "parse_domain",
    "parse_plan",
    "parse_problem",
    "pddl_name",
    "read_domain",
    "read_problem",
    "validate_plan",
    "write_domain",
    "write_plan",
    "write_problem",
]
