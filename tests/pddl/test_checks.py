"""Checks: each diagnostic code fires on the construct it names, at its line."""

from __future__ import annotations

import pytest

from unidomain.pddl.checks import check_domain, check_problem
from unidomain.pddl.diagnostics import Diagnostic
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.reader import parse_domain, parse_problem

HEAD = """(define (domain k)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types robot thing room)
  (:predicates (at ?t - thing ?r - room) (free ?r - robot) (holding ?r - robot ?t - thing))
"""


def dom_diags(body: str) -> list[Diagnostic]:
    res = parse_domain(HEAD + body + ")", "k.pddl", lenient=False)
    assert isinstance(res.model, Domain), [str(d) for d in res.diagnostics]
    return check_domain(res.model)


def by_code(diags: list[Diagnostic], code: str) -> list[Diagnostic]:
    return [d for d in diags if d.code == code]


@pytest.mark.parametrize(
    ("body", "code", "severity", "line"),
    [
        (
            "(:action a :parameters (?r - robot) :precondition (busy ?r) :effect (free ?r))",
            "undefined-predicate",
            "error",
            5,
        ),
        (
            "(:action a :parameters (?r - robot) :precondition (free ?r ?r) :effect (free ?r))",
            "arity-mismatch",
            "error",
            5,
        ),
        (
            "(:action a :parameters (?r - robot) :precondition (free ?q) :effect (free ?r))",
            "undeclared-parameter",
            "error",
            5,
        ),
        (
            "(:action a :parameters (?r - robot ?x - thing) :precondition (free ?r) "
            ":effect (not (free ?r)))",
            "unused-parameter",
            "warning",
            5,
        ),
        (
            "(:action a :parameters (?r - robot) :precondition (and (free ?r) (not (free ?r))) "
            ":effect (free ?r))",
            "contradictory-precondition",
            "warning",
            5,
        ),
        (
            "(:action a :parameters (?r - robot) :precondition (free ?r) "
            ":effect (and (free ?r) (not (free ?r))))",
            "add-delete-conflict",
            "warning",
            5,
        ),
        (
            "(:action a :parameters (?r - robot) :precondition (and (free ?r) (not (= ?r ?r))) "
            ":effect (not (free ?r)))",
            "never-applicable",
            "warning",
            5,
        ),
        (
            "(:action a :parameters (?r - gadget) :precondition (free ?r) :effect (free ?r))",
            "undefined-type",
            "error",
            5,
        ),
        (
            "(:action a :parameters (?r - room) :precondition (free ?r) :effect (free ?r))",
            "type-mismatch",
            "warning",
            5,
        ),
        (
            "(:action a :parameters (?r - robot) :precondition (free ?r)\n"
            " :effect (holding ?r cup))",
            "undefined-constant",
            "warning",
            6,
        ),
    ],
)
def test_domain_check_codes(body: str, code: str, severity: str, line: int) -> None:
    diags = dom_diags(body)
    hits = by_code(diags, code)
    assert hits, [str(d) for d in diags]
    assert hits[0].severity.value == severity
    assert hits[0].line == line and hits[0].file == "k.pddl"


def test_clean_domain_has_no_diagnostics() -> None:
    body = """(:action pick :parameters (?r - robot ?t - thing ?m - room)
      :precondition (and (free ?r) (at ?t ?m))
      :effect (and (not (free ?r)) (not (at ?t ?m)) (holding ?r ?t)))"""
    assert dom_diags(body) == []


def test_problem_checks() -> None:
    dres = parse_domain(
        HEAD + "(:action pick :parameters (?r - robot) :precondition (free ?r)"
        " :effect (not (free ?r))))",
        "k.pddl",
    )
    assert isinstance(dres.model, Domain)
    text = """(define (problem p) (:domain other)
  (:objects arm - robot cup - thing kitchen - place)
  (:init (free arm) (at cup hall) (wet cup))
  (:goal (and (at cup kitchen) (holding arm))))"""
    pres = parse_problem(text, "p.pddl")
    assert isinstance(pres.model, Problem)
    diags = check_problem(dres.model, pres.model)
    got = {(d.code, d.line) for d in diags}
    assert ("domain-name-mismatch", 1) in got
    assert ("undefined-type", 2) in got  # kitchen - place
    assert ("undefined-object", 3) in got  # hall
    assert ("undefined-predicate", 3) in got  # wet
    assert ("arity-mismatch", 4) in got  # (holding arm)


def test_constants_used_by_actions_must_exist_in_problem() -> None:
    dres = parse_domain(
        HEAD + "(:action pick :parameters (?r - robot) :precondition (free ?r)"
        " :effect (holding ?r cup)))",
        "k.pddl",
    )
    assert isinstance(dres.model, Domain)
    ok = parse_problem(
        "(define (problem p) (:domain k) (:objects arm - robot cup - thing)"
        " (:init (free arm)) (:goal (holding arm cup)))"
    ).model
    bad = parse_problem(
        "(define (problem p) (:domain k) (:objects arm - robot)"
        " (:init (free arm)) (:goal (free arm)))"
    ).model
    assert isinstance(ok, Problem) and isinstance(bad, Problem)
    assert not [d for d in check_problem(dres.model, ok) if d.is_error]
    errs = [d for d in check_problem(dres.model, bad) if d.is_error]
    assert [d.code for d in errs] == ["undefined-object"] and "cup" in errs[0].message
