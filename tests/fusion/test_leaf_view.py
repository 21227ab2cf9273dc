"""Smoke tests judge each leaf's view of a fused node: what the leaf could not state is left out."""

from __future__ import annotations

from dataclasses import replace

from fusion_testutil import SHIPPED_ATOMIC

from unidomain.domains.atomic import load_atomic
from unidomain.domains.fused import FusedDomain, rename_problem
from unidomain.embeddings import make_embedder
from unidomain.fusion.judges import StructuralJudge
from unidomain.fusion.pair import fuse_pair
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import leaf_of
from unidomain.fusion.verify import LeafTests, leaf_view, smoke_tests
from unidomain.pddl.model import Atom, Literal, Problem
from unidomain.planner import solve


def _fused(left_id: str, right_id: str) -> tuple[FusedDomain, dict[str, LeafTests]]:
    left, right = (load_atomic(SHIPPED_ATOMIC / i) for i in (left_id, right_id))
    fused, _ = fuse_pair(
        leaf_of(left), leaf_of(right), StructuralJudge(), make_embedder("hash"), FusionConfig(), "n"
    )
    tests = {a.id: LeafTests(a.domain, list(a.tests)) for a in (left, right)}
    return fused, tests


def _operator_by_source(fused: FusedDomain, source: str) -> str:
    return next(n for n, i in fused.meta.operators.items() if source in i.sources)


def test_a_stricter_merged_operator_is_judged_only_on_what_the_leaf_knew() -> None:
    # demo_07 takes food out of a pot that never had a lid; demo_41 needs the pot uncovered
    fused, tests = _fused("demo_07_pot_to_table", "demo_41_uncover_pot")
    take = _operator_by_source(fused, "demo_07_pot_to_table/take_out_of_pot")
    assert "demo_41_uncover_pot/take_out_of_pot" in fused.meta.operators[take].sources
    pre = {x.predicate for x in fused.domain.operators[take].precondition}
    assert "uncovered" in pre  # the union is the stricter operator
    view = leaf_view(fused, "demo_07_pot_to_table", tests["demo_07_pot_to_table"].domain)
    assert "uncovered" not in {x.predicate for x in view.operators[take].precondition}
    # demo_41 knew `uncovered`: its view keeps it
    own = leaf_view(fused, "demo_41_uncover_pot", tests["demo_41_uncover_pot"].domain)
    assert "uncovered" in {x.predicate for x in own.operators[take].precondition}
    # on the raw fused domain demo_07's test cannot be solved; on its view it is
    (_name, problem), *_ = tests["demo_07_pot_to_table"].problems
    renamed = replace(
        rename_problem(problem, fused.renames["demo_07_pot_to_table"]), domain_name="n"
    )
    assert not solve(fused.domain, renamed).status.solved
    problems, results = smoke_tests(fused, tests)
    assert problems == [], problems
    assert {r["leaf"] for r in results} == set(tests)


def test_a_type_the_leaf_gives_no_such_predicate_is_not_statable() -> None:
    # demo_04's bowls are not items, so it could not say that a bowl stands on the table
    fused, tests = _fused("demo_04_table_to_bowl", "demo_42_bowl_off_rack")
    put = _operator_by_source(fused, "demo_04_table_to_bowl/put_in_bowl")
    bowl_param = next(p.name for p in fused.domain.operators[put].parameters if p.type == "bowl")
    on_table = Literal(Atom("on_table", (bowl_param,)))
    assert on_table in fused.domain.operators[put].precondition
    mine = leaf_view(fused, "demo_04_table_to_bowl", tests["demo_04_table_to_bowl"].domain)
    theirs = leaf_view(fused, "demo_42_bowl_off_rack", tests["demo_42_bowl_off_rack"].domain)
    assert on_table not in mine.operators[put].precondition
    assert on_table in theirs.operators[put].precondition
    # the item's own (on_table ?o) side of pick_up stays: demo_04 could state it
    pick = _operator_by_source(fused, "demo_04_table_to_bowl/pick_up")
    assert any(x.predicate == "on_table" for x in mine.operators[pick].precondition)
    assert smoke_tests(fused, tests)[0] == []


def test_a_merge_that_breaks_what_the_leaf_said_still_fails_its_test() -> None:
    fused, tests = _fused("demo_07_pot_to_table", "demo_41_uncover_pot")
    take = _operator_by_source(fused, "demo_07_pot_to_table/take_out_of_pot")
    op = fused.domain.operators[take]
    # a bad merge: taking out of the pot now also needs the item on the table (a predicate
    # demo_07 has, about an item it can talk about), which its test never makes true
    obj = next(p.name for p in op.parameters if p.type == "item")
    broken = replace(op, precondition=op.precondition | {Literal(Atom("on_table", (obj,)))})
    ops = {**fused.domain.operators, take: broken}
    bad = replace(fused, domain=replace(fused.domain, operators=ops))
    problems, _ = smoke_tests(bad, tests)
    assert any("demo_07_pot_to_table" in p and "no longer solves" in p for p in problems)


def test_leaf_tests_carry_problems_in_file_order() -> None:
    atomic = load_atomic(SHIPPED_ATOMIC / "demo_41_uncover_pot")
    lt = LeafTests(atomic.domain, list(atomic.tests))
    assert [n for n, _ in lt.problems] == ["task_01.pddl"]
    assert isinstance(lt.problems[0][1], Problem)
