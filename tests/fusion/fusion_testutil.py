"""Builders shared by the fusion tests: in-memory atomic domains from PDDL text."""

from __future__ import annotations

import hashlib
from pathlib import Path

from unidomain.domains.atomic import AtomicDomain, default_meta
from unidomain.domains.normalize import name_key
from unidomain.fusion.judges import Decision, PredicateQuestion, StructuralJudge, type_orders
from unidomain.fusion.roles import domain_roles
from unidomain.fusion.typesystem import TypeSystem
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


def judge_pair(left: Domain, right: Domain, lname: str, rname: str) -> Decision:
    """The structural judge's decision on predicate `lname` of `left` vs `rname` of `right`."""
    ts = TypeSystem({**left.types, **right.types})
    lr, rr = domain_roles(left), domain_roles(right)
    lp, rp = left.predicates[lname], right.predicates[rname]
    q = PredicateQuestion(
        lp,
        rp,
        name_key(lname),
        name_key(rname),
        lr[lname],
        rr[rname],
        frozenset(name_key(o) for o in lr[lname].opposites),
        frozenset(name_key(o) for o in rr[rname].opposites),
        type_orders(lp, rp, ts.compatible),
        0.5,
    )
    return StructuralJudge().judge_predicates(q)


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
