"""The JSON grounding form: schema from a domain, and answers (with repairs) back to problems."""

from __future__ import annotations

import dataclasses
import json

from unidomain.pddl.diagnostics import has_errors
from unidomain.pddl.jsonforms import problem_from_json, problem_schema, problem_to_json
from unidomain.pddl.reader import parse_domain
from unidomain.pddl.writer import write_problem

DOMAIN = """
(define (domain shelf)
  (:requirements :strips :typing :negative-preconditions)
  (:types block drawer - object cup - block)
  (:predicates (on ?a - block ?b - block) (clear ?b - block) (hand_free)
               (in_drawer ?b - block ?d - drawer) (open ?d - drawer))
  (:action stack :parameters (?a - block ?b - block)
    :precondition (and (clear ?b) (hand_free)) :effect (and (on ?a ?b) (not (clear ?b))))
  (:action close :parameters (?d - drawer)
    :precondition (open ?d) :effect (not (open ?d))))
"""


def _domain():
    result = parse_domain(DOMAIN, "shelf.pddl")
    assert result.ok, result.diagnostics
    return result.model


def _branches(schema, section):
    items = schema["properties"][section]["items"]
    return {b["properties"]["predicate"]["enum"][0]: b for b in items["anyOf"]}


def test_schema_enumerates_types_and_fixes_each_predicates_arity():
    schema = problem_schema(_domain())
    obj = schema["properties"]["objects"]["items"]
    assert obj["properties"]["type"]["enum"] == ["block", "cup", "drawer"]
    init = _branches(schema, "init")
    assert sorted(init) == ["clear", "hand_free", "in_drawer", "on", "open"]
    assert init["on"]["properties"]["args"]["minItems"] == 2
    assert init["on"]["properties"]["args"]["maxItems"] == 2
    assert init["hand_free"]["properties"]["args"]["maxItems"] == 0
    assert "negated" not in init["on"]["properties"]
    goal = _branches(schema, "goal")
    assert goal["open"]["required"] == ["predicate", "args", "negated"]
    assert schema["properties"]["goal"]["minItems"] == 1
    json.dumps(schema)  # serialisable as sent


def test_loose_schema_is_one_predicate_enum():
    schema = problem_schema(_domain(), per_predicate=False, max_objects=5)
    atom = schema["properties"]["init"]["items"]
    assert atom["properties"]["predicate"]["enum"] == [
        "clear",
        "hand_free",
        "in_drawer",
        "on",
        "open",
    ]
    assert "minItems" not in atom["properties"]["args"]
    assert schema["properties"]["objects"]["maxItems"] == 5


def test_clean_answer_gives_the_problem_and_no_diagnostic():
    answer = {
        "objects": [{"name": "a", "type": "block"}, {"name": "b", "type": "block"}],
        "init": [{"predicate": "clear", "args": ["b"]}, {"predicate": "hand_free", "args": []}],
        "goal": [{"predicate": "on", "args": ["a", "b"], "negated": False}],
    }
    problem, diags = problem_from_json(json.dumps(answer), _domain(), "task 1")
    assert diags == []
    assert problem is not None and problem.name == "task_1" and problem.domain_name == "shelf"
    assert problem_to_json(problem) == answer
    assert "(:goal (and\n    (on a b)))" in write_problem(problem)


def test_deterministic_repairs_are_warnings_that_say_what_changed():
    answer = {
        "objects": [
            {"name": "block", "type": "object"},  # a type name, used nowhere
            {"name": "red_cup", "type": "object"},  # typed from its name within block
            {"name": "b2", "type": "object"},  # typed from (clear b2)
        ],
        "init": [
            {"predicate": "Clears", "args": ["b2"]},  # case + plural
            {"predicate": "hand-free", "args": []},  # - for _
            {"predicate": "in_drawer", "args": ["red_cup", "right_drawer"]},  # undeclared
        ],
        "goal": [{"predicate": "on", "args": ["red_cup", "b2"], "negated": False}],
    }
    problem, diags = problem_from_json(answer, _domain(), "t")
    assert not has_errors(diags), [str(d) for d in diags]
    codes = sorted(d.code for d in diags)
    assert codes.count("repair-predicate-name") == 2
    assert "repair-drop-type-object" in codes
    assert "repair-declare-object" in codes
    assert problem is not None
    assert problem.objects == {"b2": "block", "red_cup": "cup", "right_drawer": "drawer"}
    assert {str(a) for a in problem.init} == {
        "(clear b2)",
        "(hand_free)",
        "(in_drawer red_cup right_drawer)",
    }
    msgs = " ".join(d.message for d in diags)
    assert "'right_drawer'" in msgs and "type 'drawer'" in msgs


def test_what_code_cannot_fix_stays_an_error():
    answer = {
        "objects": [{"name": "x", "type": "object"}],
        "init": [
            {"predicate": "on", "args": ["x", "y", "z"]},  # wrong arity: no near-miss either
            {"predicate": "in_drawer", "args": ["x", "x"]},  # x is block and drawer at once
        ],
        "goal": [{"predicate": "flying", "args": ["x"], "negated": True}],
    }
    problem, diags = problem_from_json(answer, _domain(), "t")
    assert problem is not None
    codes = {d.code for d in diags if d.is_error}
    assert {"undefined-predicate", "arity-mismatch", "untyped-object"} <= codes
    untyped = next(d for d in diags if d.code == "untyped-object")
    assert "unrelated types block, drawer" in untyped.message


def test_not_an_object_is_a_shape_error():
    problem, diags = problem_from_json("[1, 2]", _domain(), "t")
    assert problem is None and diags[0].code == "json-shape"
    problem, diags = problem_from_json("{not json", _domain(), "t")
    assert problem is None and diags[0].code == "json-syntax"
    problem, diags = problem_from_json({"objects": [], "init": "x"}, _domain(), "t")
    assert problem is not None
    assert sorted(d.code for d in diags if d.is_error)[:2] == ["json-shape", "json-shape"]


def test_types_in_an_untyped_domain_are_read_untyped():
    result = parse_domain(
        "(define (domain bw) (:predicates (clear ?x) (on ?x ?y))"
        " (:action a :parameters (?x) :precondition (clear ?x) :effect (not (clear ?x))))",
        "bw.pddl",
    )
    answer = {
        "objects": [{"name": "b1", "type": "block"}],
        "init": [{"predicate": "clear", "args": ["b1"]}],
        "goal": [{"predicate": "on", "args": ["b1", "b2"], "negated": False}],
    }
    problem, diags = problem_from_json(answer, result.model, "t")
    assert not has_errors(diags), [str(d) for d in diags]
    assert problem is not None and problem.objects == {"b1": "object", "b2": "object"}
    assert "declares no types" in " ".join(d.message for d in diags)


def test_statement_keys_number_join_and_cut_the_statements() -> None:
    from unidomain.pddl.jsonforms import (
        MAX_STATEMENT_CHARS,
        MAX_STATEMENTS,
        flatten_statements,
        statement_keys,
    )

    assert statement_keys(["The cup  is\nred.", " ", "Open it."]) == [
        "1. The cup is red.",
        "2. Open it.",
    ]
    many = statement_keys([f"Fact {i}." for i in range(2 * MAX_STATEMENTS + 1)])
    assert len(many) <= MAX_STATEMENTS and many[0] == "1. Fact 0. Fact 1. Fact 2."
    assert len(statement_keys(["x" * 1000])[0]) == MAX_STATEMENT_CHARS
    # Statements true now give the init (a negated atom dropped), those to make true the goal;
    # "nothing" and a bad slot give nothing.
    p = {"predicate": "p", "args": ["a"], "negated": False}
    answer = {
        "objects": [{"name": "a", "type": "block"}],
        "facts": {
            "1. A.": {"says": "true now", "atoms": [p, {**p, "args": ["b"], "negated": True}]},
            "2. B.": "not an object",
            "3. C.": {
                "says": "to make true",
                "atoms": [{"predicate": "q", "args": [], "negated": False}],
            },
            "4. D.": {"says": "nothing", "atoms": [p]},
        },
    }
    assert flatten_statements(answer) == {
        "objects": [{"name": "a", "type": "block"}],
        "init": [{"predicate": "p", "args": ["a"]}],
        "goal": [{"predicate": "q", "args": [], "negated": False}],
    }
    assert flatten_statements({"init": []}) == {"init": []}


def test_sentences_of_the_scene_and_instruction_become_statements() -> None:
    from unidomain.online.grounding import split_statements

    scene = "The b1 is on the b5.\nThe table is clean. The hand is free!"
    assert split_statements(scene, "Stack b1 on b2; then b2 on b3.") == [
        "The b1 is on the b5.",
        "The table is clean.",
        "The hand is free!",
        "Stack b1 on b2; then b2 on b3.",  # a semicolon joins clauses of one sentence
    ]
    assert split_statements(None, "  ") == []


def test_object_is_a_type_choice_only_where_the_domain_takes_plain_objects() -> None:
    from unidomain.pddl.jsonforms import object_types

    plain = parse_domain(
        "(define (domain carry) (:requirements :typing) (:types room robot hand)"
        " (:predicates (in ?o - object ?r - room) (robot_in ?b - robot ?r - room)"
        " (empty ?b - robot ?h - hand))"
        " (:action grab :parameters (?b - robot ?o - object ?r - room ?h - hand)"
        " :precondition (and (in ?o ?r) (robot_in ?b ?r) (empty ?b ?h))"
        " :effect (and (not (in ?o ?r)) (not (empty ?b ?h)))))"
    ).model
    typed = parse_domain(
        "(define (domain d) (:requirements :typing) (:types cup - item shelf)"
        " (:predicates (on ?c - cup ?s - shelf)))"
    ).model
    untyped = parse_domain("(define (domain u) (:predicates (on ?x ?y)))").model
    # A ball is none of room, robot, hand: the answer must be able to say `- object`.
    assert object_types(plain) == ["hand", "object", "robot", "room"]
    assert object_types(typed) == ["cup", "item", "shelf"]
    assert object_types(untyped) == ["object"]
    enum = problem_schema(plain)["properties"]["objects"]["items"]["properties"]["type"]["enum"]
    assert "object" in enum


def test_a_plain_object_where_the_domain_takes_one_is_no_error() -> None:
    from unidomain.online.problem_checks import check_grounded

    domain = parse_domain(
        "(define (domain carry) (:requirements :typing) (:types room robot)"
        " (:predicates (in ?o - object ?r - room) (robot_in ?b - robot ?r - room)"
        " (near ?b - robot ?c - robot)))"
    ).model
    answer = {
        "objects": [
            {"name": "ball", "type": "object"},
            {"name": "odd", "type": "object"},
            {"name": "hall", "type": "room"},
            {"name": "bot", "type": "robot"},
        ],
        "init": [
            {"predicate": "in", "args": ["ball", "hall"]},
            {"predicate": "robot_in", "args": ["bot", "hall"]},
            {"predicate": "in", "args": ["odd", "hall"]},
            {"predicate": "near", "args": ["odd", "bot"]},
        ],
        "goal": [{"predicate": "robot_in", "args": ["bot", "hall"], "negated": True}],
    }
    problem, notes = problem_from_json(answer, domain, "t")
    assert problem is not None
    assert problem.objects["ball"] == "object"  # kept: (in ?o - object ...) takes it
    # `odd` is also where a robot must be: it is typed from that use, not left plain.
    assert problem.objects["odd"] == "robot"
    assert "untyped-object" not in [d.code for d in check_grounded(domain, problem)]
    assert not has_errors(notes)
    # Written as PDDL, untyped `odd` in a robot's slot is refused by the checks alike.
    untyped = dataclasses.replace(problem, objects={**problem.objects, "odd": "object"})
    flagged = [d.message for d in check_grounded(domain, untyped) if d.code == "untyped-object"]
    assert [m.split("'")[1] for m in flagged] == ["odd"]
