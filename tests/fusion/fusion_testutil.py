"""Builders shared by the fusion tests: in-memory atomic domains from PDDL text."""

from __future__ import annotations

import hashlib
from pathlib import Path

from unidomain.fusion.atomic import AtomicDomain, default_meta
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.reader import parse_domain, parse_problem

ROOT = Path(__file__).resolve().parents[2]
SHIPPED_ATOMIC = ROOT / "data" / "atomic"
SHIPPED_META = ROOT / "data" / "meta"


def domain(text: str) -> Domain:
    """Parse a domain that must be error-free."""
    res = parse_domain(text)
    assert isinstance(res.model, Domain) and res.ok, res.diagnostics
    return res.model


def problem(text: str) -> Problem:
    """Parse a problem that must be error-free."""
    res = parse_problem(text)
    assert isinstance(res.model, Problem) and res.ok, res.diagnostics
    return res.model


def atomic(ident: str, text: str, tests: list[str] = ()) -> AtomicDomain:  # type: ignore[assignment]
    """An atomic domain held in memory (its metadata from the heuristics)."""
    dom = domain(text)
    probs = [(f"t{i}.pddl", problem(t)) for i, t in enumerate(tests)]
    digest = hashlib.sha256((text + "".join(tests)).encode()).hexdigest()
    return AtomicDomain(ident, Path(ident), dom, default_meta(ident, dom), "", probs, digest)
