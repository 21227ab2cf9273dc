"""Writer: canonical, deterministic output and faithful round trips."""

from __future__ import annotations

import random

from hypothesis import given, settings
from hypothesis import strategies as st

from unidomain.pddl.model import Atom, Domain, Literal, Operator, Predicate, Problem, TypedName
from unidomain.pddl.reader import parse_domain, parse_problem
from unidomain.pddl.writer import typed_names, write_domain, write_problem

DOMAIN = """(define (domain shuffle)
  (:requirements :typing :strips :negative-preconditions :equality)
  (:types cup bowl - container container - thing)
  (:predicates (in ?x - thing ?c - container) (empty ?c - container) (held ?x))
  (:action put :parameters (?x - thing ?c - container ?z)
    :precondition (and (held ?x) (empty ?c) (not (= ?x ?c)) (not (in ?x ?c)))
    :effect (and (in ?x ?c) (not (held ?x)) (not (empty ?c)) (held ?z)))
  (:action drop :parameters (?x) :precondition (held ?x) :effect (not (held ?x))))
"""


def test_round_trip_and_idempotent_bytes() -> None:
    first = parse_domain(DOMAIN, lenient=False)
    assert first.ok
    assert isinstance(first.model, Domain)
    text = write_domain(first.model)
    second = parse_domain(text, lenient=False)
    assert second.ok and second.model == first.model
    assert isinstance(second.model, Domain)
    assert write_domain(second.model) == text


def test_output_does_not_depend_on_declaration_order() -> None:
    base = parse_domain(DOMAIN).model
    assert isinstance(base, Domain)
    rng = random.Random(7)
    for _ in range(5):
        preds = list(base.predicates.items())
        ops = list(base.operators.items())
        rng.shuffle(preds)
        rng.shuffle(ops)
        other = base.copy(predicates=dict(preds), operators=dict(ops))
        assert write_domain(other) == write_domain(base)


def test_untyped_group_in_the_middle_keeps_its_type() -> None:
    params = (TypedName("?a"), TypedName("?b", "block"), TypedName("?c"))
    assert typed_names(params) == "?a - object ?b - block ?c"
    dom = Domain(
        "d",
        frozenset({":strips", ":typing"}),
        {"block": "object"},
        predicates={"p": Predicate("p", params)},
    )
    again = parse_domain(write_domain(dom)).model
    assert isinstance(again, Domain)
    assert again.predicates["p"].types == ("object", "block", "object")


def test_problem_round_trip_with_costs() -> None:
    text = """(define (problem p) (:domain d) (:objects b a - block c)
      (:init (= (total-cost) 0) (on a b) (clear a) (= (w a) 3))
      (:goal (and (on b a) (not (clear b)))) (:metric minimize (total-cost)))"""
    p1 = parse_problem(text).model
    assert isinstance(p1, Problem)
    out = write_problem(p1)
    p2 = parse_problem(out).model
    assert p2 == p1
    assert isinstance(p2, Problem)
    assert write_problem(p2) == out
    assert out.index("(= (total-cost) 0)") < out.index("(clear a)")


atoms = st.builds(
    lambda p, xs: Atom(p, tuple(xs)),
    st.sampled_from(["p", "q"]),
    st.lists(st.sampled_from(["?x", "?y"]), min_size=2, max_size=2),
)
literals = st.builds(Literal, atoms, st.booleans())


@settings(max_examples=60, deadline=None)
@given(
    pre=st.frozensets(literals, max_size=5),
    eff=st.frozensets(literals, max_size=5),
    cost=st.one_of(st.none(), st.integers(0, 9)),
)
def test_random_operators_round_trip(
    pre: frozenset[Literal], eff: frozenset[Literal], cost: int | None
) -> None:
    params = (TypedName("?x", "t"), TypedName("?y"))
    preds = {n: Predicate(n, (TypedName("?a"), TypedName("?b"))) for n in ("p", "q")}
    reqs = {":strips", ":typing", ":negative-preconditions"}
    if cost is not None:
        reqs.add(":action-costs")
    dom = Domain(
        "r",
        frozenset(reqs),
        {"t": "object"},
        predicates=preds,
        functions={"total-cost": Predicate("total-cost")} if cost is not None else {},
        operators={"o": Operator("o", params, pre, eff, cost)},
    )
    text = write_domain(dom)
    back = parse_domain(text, lenient=False)
    assert back.ok, [str(d) for d in back.diagnostics]
    assert back.model == dom
