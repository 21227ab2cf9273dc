"""Reader: strict and lenient reading, repairs as diagnostics with lines, unsupported constructs."""

from __future__ import annotations

from pathlib import Path

import pytest

from unidomain.errors import PDDLError
from unidomain.pddl.diagnostics import Severity
from unidomain.pddl.model import Atom, Domain, Literal, Problem
from unidomain.pddl.reader import parse_domain, parse_problem, read_domain

EXAMPLES = Path(__file__).resolve().parents[2] / "data" / "examples"

GLUED = """(define (domain rack)
  (:requirements :strips :typing :negative-preconditions)
  (:types robot obj rack)
  (:predicates (hand_free ?r - robot) (holding ?r - robot ?o - obj) (on_rack ?o - obj ?k - rack))
  (:action pick_from_rack
    :parameters (?r - robot ?o - obj ?rk - rack)
    :precondition (and (hand_free ?r) (on_rack ?o ?rk))
    :effect (and(not(on_rack ?o ?rk))(not (hand_free?r))(holding ?r?o))))
"""


def codes(result, severity=None):  # type: ignore[no-untyped-def]
    return [d.code for d in result.diagnostics if severity is None or d.severity is severity]


def test_glued_variables_split_leniently_with_line() -> None:
    res = parse_domain(GLUED, "g.pddl")
    assert res.ok
    assert isinstance(res.model, Domain)
    op = res.model.operators["pick_from_rack"]
    assert Literal(Atom("holding", ("?r", "?o"))) in op.effect
    assert Literal(Atom("hand_free", ("?r",)), False) in op.effect
    repairs = [d for d in res.diagnostics if d.code == "repair-whitespace"]
    assert [(d.line, d.severity) for d in repairs] == [(8, Severity.WARNING)] * 2
    assert "hand_free?r" in repairs[0].message and "?r?o" in repairs[1].message


def test_glued_variables_are_errors_in_strict_mode() -> None:
    res = parse_domain(GLUED, "g.pddl", lenient=False)
    assert not res.ok
    errs = [d for d in res.diagnostics if d.is_error]
    assert {d.line for d in errs} == {8}
    assert all(d.code == "whitespace" for d in errs)


QUESTION_NAMES = """(define (domain d) (:predicates (on? ?b ?p) (empty? ?p))
  (:action put :parameters (?b ?p)
    :precondition (and (empty??p) (not (on? ?b ?p)))
    :effect (on? ?b ?p)))"""


def test_a_question_mark_ending_a_name_is_dropped_not_split() -> None:
    # A real model wrote Lisp-style predicate names (`on?`); splitting them into `on ?` made
    # an action use the variable '?', which went back to the model as an error.
    res = parse_domain(QUESTION_NAMES, "q.pddl")
    assert res.ok, [str(d) for d in res.diagnostics]
    assert isinstance(res.model, Domain)
    assert sorted(res.model.predicates) == ["empty", "on"]
    op = res.model.operators["put"]
    assert Literal(Atom("empty", ("?p",))) in op.precondition
    assert op.effect == frozenset({Literal(Atom("on", ("?b", "?p")))})
    marks = [d for d in res.diagnostics if d.code == "repair-name-question-mark"]
    assert [d.line for d in marks] == [1, 1, 3, 4]
    assert "read 'on?' as 'on'" in marks[0].message
    strict = parse_domain(QUESTION_NAMES, "q.pddl", lenient=False)
    assert "name-question-mark" in codes(strict, Severity.ERROR)


def test_llm_answer_with_prose_and_fences_reads_with_warnings_only() -> None:
    text = (EXAMPLES / "llm" / "rack-domain.llm.txt").read_text()
    res = parse_domain(text, "answer.txt")
    assert res.ok, [str(d) for d in res.diagnostics]
    got = set(codes(res))
    assert {
        "repair-prose",
        "repair-fence",
        "repair-whitespace",
        "undeclared-predicate",
        "missing-requirements",
        "repair-typed-atom",
        "untyped-parameter",
    } <= got
    assert isinstance(res.model, Domain)
    dom = res.model
    # undeclared predicates are declared with the arity they are used with
    assert dom.predicates["on_table"].arity == 2
    assert dom.predicates["in-hand"].arity == 1
    assert dom.predicates["on_table"].types == ("object", "table")
    # the untyped parameter got the type its use implies
    params = {p.name: p.type for p in dom.operators["place_on_table"].parameters}
    assert params["?r"] == "robot"
    assert ":typing" in dom.requirements
    # every diagnostic has a line
    assert all(d.line is not None for d in res.diagnostics)
    strict = parse_domain(text, "answer.txt", lenient=False)
    assert not strict.ok


def test_unbalanced_paren_points_at_the_unclosed_precondition() -> None:
    text = (EXAMPLES / "llm" / "unbalanced-domain.pddl").read_text()
    res = parse_domain(text, "u.pddl")
    errs = [d for d in res.diagnostics if d.is_error]
    assert len(errs) == 1
    err = errs[0]
    assert err.code == "unbalanced-parens"
    precondition_line = next(
        i for i, line in enumerate(text.splitlines(), 1) if ":precondition" in line
    )
    assert err.line == precondition_line != 1
    assert "precondition" in err.message and "open_drawer" in err.message
    assert "line 13" in err.message  # where :effect turned up


def test_unclosed_last_action_named() -> None:
    text = "(define (domain d)\n (:predicates (p))\n (:action a\n  :parameters ()\n  :effect (p))\n"
    res = parse_domain(text, "d.pddl")
    err = next(d for d in res.diagnostics if d.is_error)
    assert err.code == "unbalanced-parens"
    assert "action 'a'" in err.message or err.line in (1, 3)


def test_extra_closing_paren_reported_not_silently_dropping_actions() -> None:
    text = (
        "(define (domain d)\n (:predicates (p) (q))\n"
        " (:action a :parameters () :precondition (p) :effect (q))))\n"
        " (:action b :parameters () :precondition (q) :effect (p)))\n"
    )
    res = parse_domain(text, "d.pddl")
    assert not res.ok
    err = next(d for d in res.diagnostics if d.is_error)
    assert err.code == "unbalanced-parens"
    assert "line 4" in err.message


def test_typed_atom_inside_condition() -> None:
    text = """(define (domain d) (:requirements :strips :typing :negative-preconditions)
      (:predicates (in-hand ?x - object))
      (:action drop :parameters (?any - object)
        :precondition (in-hand ?any)
        :effect (not (in-hand ?any - object))))"""
    res = parse_domain(text)
    assert res.ok
    assert isinstance(res.model, Domain)
    assert res.model.operators["drop"].effect == frozenset(
        {Literal(Atom("in-hand", ("?any",)), False)}
    )
    assert codes(res, Severity.WARNING) == ["repair-typed-atom"]
    assert not parse_domain(text, lenient=False).ok


def test_duplicate_actions_and_sections() -> None:
    text = """(define (domain d)
      (:requirements :strips)
      (:predicates (p))
      (:predicates (q))
      (:action a :parameters () :precondition (p) :effect (q))
      (:action a :parameters () :precondition (q) :effect (p)))"""
    res = parse_domain(text)
    assert res.ok
    assert isinstance(res.model, Domain)
    assert set(res.model.predicates) == {"p", "q"}
    op = res.model.operators["a"]
    assert op.precondition == frozenset({Literal(Atom("q"))})  # the last definition
    assert {"repair-duplicate-section", "repair-duplicate-action"} <= set(codes(res))
    strict = parse_domain(text, lenient=False)
    assert {d.code for d in strict.diagnostics if d.is_error} == {
        "duplicate-section",
        "duplicate-action",
    }


def test_case_is_normalized_and_reported() -> None:
    text = """(define (domain D) (:predicates (On ?x ?y))
      (:action A :parameters (?x ?y) :precondition (on ?x ?y) :effect (not (ON ?x ?y))))"""
    res = parse_domain(text)
    assert res.ok
    assert isinstance(res.model, Domain)
    assert set(res.model.operators) == {"a"} and set(res.model.predicates) == {"on"}
    note = next(d for d in res.diagnostics if d.code == "case-normalized")
    assert "On" in note.message and note.line == 2


@pytest.mark.parametrize(
    ("snippet", "construct"),
    [
        ("(forall (?y) (p ?y))", "forall"),
        ("(exists (?y) (p ?y))", "exists"),
        ("(or (p ?x) (q ?x))", "or"),
        ("(imply (p ?x) (q ?x))", "imply"),
        ("(> (fuel ?x) 1)", "numeric comparison"),
    ],
)
def test_unsupported_preconditions_named_with_line(snippet: str, construct: str) -> None:
    text = f"""(define (domain d) (:requirements :adl)
  (:predicates (p ?x) (q ?x))
  (:action a :parameters (?x)
    :precondition {snippet}
    :effect (q ?x)))"""
    res = parse_domain(text, "d.pddl")
    errs = [d for d in res.diagnostics if d.is_error]
    assert [d.code for d in errs] == ["unsupported"]
    assert construct in errs[0].message and errs[0].line == 4


def test_unsupported_effects_and_sections() -> None:
    text = """(define (domain d) (:requirements :adl :derived-predicates)
  (:predicates (p ?x) (q ?x))
  (:derived (q ?x) (p ?x))
  (:action a :parameters (?x)
    :precondition (p ?x)
    :effect (when (p ?x) (q ?x))))"""
    res = parse_domain(text, "d.pddl")
    errs = sorted((d.line, d.code) for d in res.diagnostics if d.is_error)
    assert errs == [(3, "unsupported"), (6, "unsupported")]


def test_action_costs_and_problem_functions() -> None:
    dom_text = """(define (domain c) (:requirements :strips :action-costs)
      (:predicates (at ?x)) (:functions (total-cost) - number (dist ?a ?b) - number)
      (:action go :parameters (?a ?b) :precondition (at ?a)
        :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (dist ?a ?b)))))"""
    prob_text = """(define (problem p) (:domain c) (:objects x y)
      (:init (at x) (= (total-cost) 0) (= (dist x y) 7) (= (dist y x) 7))
      (:goal (at y)) (:metric minimize (total-cost)))"""
    d = parse_domain(dom_text)
    p = parse_problem(prob_text)
    assert d.ok and p.ok
    assert isinstance(d.model, Domain) and isinstance(p.model, Problem)
    assert d.model.operators["go"].cost == Atom("dist", ("?a", "?b"))
    assert p.model.function_values[Atom("dist", ("x", "y"))] == 7
    assert p.model.metric == "minimize (total-cost)"


def test_read_domain_raises_with_diagnostics(tmp_path: Path) -> None:
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (domain d) (:predicates (p)) (:action a :parameters () :effect (p))")
    with pytest.raises(PDDLError) as info:
        read_domain(bad)
    assert "bad.pddl" in str(info.value)
    assert info.value.diagnostics and info.value.diagnostics[0].code == "unbalanced-parens"


def test_no_define_found() -> None:
    res = parse_domain("I could not write a domain for this task, sorry.", "x.txt")
    assert res.model is None
    assert res.diagnostics[0].code == "syntax" and res.diagnostics[0].line == 1


def test_picks_the_requested_form_from_a_combined_answer() -> None:
    text = """Problem first:
(define (problem p) (:domain d) (:objects a) (:init (p a)) (:goal (q a)))
and the domain:
(define (domain d) (:predicates (p ?x) (q ?x))
  (:action a :parameters (?x) :precondition (p ?x) :effect (q ?x)))"""
    d = parse_domain(text)
    p = parse_problem(text)
    assert isinstance(d.model, Domain) and d.model.name == "d"
    assert isinstance(p.model, Problem) and p.model.name == "p"
    assert d.ok and p.ok, [str(x) for x in d.diagnostics + p.diagnostics]
    assert "repair-prose" in codes(p)


def test_a_predicates_either_type_is_read_as_the_common_supertype() -> None:
    text = (
        "(define (domain store) (:requirements :typing)\n"
        " (:types area crate - surface depot - place storearea - area)\n"
        " (:predicates (in ?x - (either storearea crate) ?p - place) (loose ?x - (either crate)))\n"
        " (:action lift :parameters (?c - crate ?p - place)\n"
        "  :precondition (in ?c ?p) :effect (not (in ?c ?p))))"
    )
    for lenient in (True, False):
        res = parse_domain(text, "store.pddl", lenient=lenient)
        assert res.ok and isinstance(res.model, Domain)
        assert res.model.predicates["in"].types == ("surface", "place")
        assert res.model.predicates["loose"].types == ("crate",)
        (note, _) = [d for d in res.diagnostics if d.code == "either-type"]
        assert note.line == 3 and "'surface'" in note.message and not note.is_error
    # In an action's parameters a union would change which actions exist: still refused.
    odd = text.replace("(?c - crate ?p - place)", "(?c - (either crate area) ?p - place)")
    errors = [d for d in parse_domain(odd, "odd.pddl").diagnostics if d.is_error]
    assert [(d.code, d.line) for d in errors] == [("unsupported", 4)]
