"""Skill commands of every shipped operator, and each check between the grounding passes."""

from __future__ import annotations

import dataclasses

import pytest
from online_testutil import DEMO, META

from unidomain.domains import SKILLS, read_domain_folder
from unidomain.online.problem_checks import check_grounded, hand_predicates
from unidomain.online.skills import plan_skills, spoken
from unidomain.pddl import Atom, Literal, PlanStep, read_problem


def test_skill_commands_of_every_operator_of_the_shipped_meta_domain() -> None:
    folder = read_domain_folder(META)
    assert folder.meta is not None
    for name, op in sorted(folder.domain.operators.items()):
        args = tuple(f"the_{p.name[1:]}_{i}" for i, p in enumerate(op.parameters))
        (cmd,) = plan_skills(folder.domain, folder.meta, (PlanStep(name, args),))
        skill = folder.meta.operators[name].skill
        assert skill is not None, name
        binding = dict(zip(op.parameter_names, args))
        assert cmd.verb == skill.verb and cmd.verb in SKILLS
        assert cmd.object == binding[skill.object]  # type: ignore[index]
        assert cmd.target == (binding[skill.target] if skill.target else None)
        assert spoken(cmd.object) in cmd.words, (name, cmd.words)  # type: ignore[arg-type]
        if cmd.target:
            assert spoken(cmd.target) in cmd.words, (name, cmd.words)
        assert cmd.action == f"({name} {' '.join(args)})"


def test_unannotated_operator_keeps_its_name() -> None:
    folder = read_domain_folder(META)
    (cmd,) = plan_skills(folder.domain, None, (PlanStep("open", ("yellow_drawer",)),))
    assert cmd.verb is None and cmd.words == "open yellow drawer"


def _demo():  # type: ignore[no-untyped-def]
    return read_domain_folder(META).domain, read_problem(DEMO / "problem.pddl")


def codes(domain, problem) -> list[str]:  # type: ignore[no-untyped-def]
    return [d.code for d in check_grounded(domain, problem) if d.is_error]


def test_the_gold_problem_passes_every_check() -> None:
    domain, problem = _demo()
    assert codes(domain, problem) == []
    assert hand_predicates(domain) == ["hand_free"]


def test_goal_already_true() -> None:
    domain, problem = _demo()
    done = dataclasses.replace(problem, goal=frozenset(Literal(a) for a in problem.init))
    assert codes(domain, done) == ["goal-already-true"]


def test_goal_no_operator_of_the_compact_domain_reaches() -> None:
    domain, problem = _demo()
    compact = domain.copy(
        operators={n: o for n, o in domain.operators.items() if n != "wipe_surface"}
    )
    assert codes(compact, problem) == ["goal-unreachable"]
    # Reachability respects types: no action puts a drawer into a bowl.
    odd = dataclasses.replace(
        problem, goal=frozenset({Literal(Atom("in_bowl", ("yellow_drawer", "orange_bowl")))})
    )
    assert "goal-unreachable" in codes(domain, odd)


@pytest.mark.parametrize(
    ("edit", "code"),
    [
        (lambda p: dataclasses.replace(p, init=p.init - {Atom("hand_free")}), "no-free-hand"),
        (
            lambda p: dataclasses.replace(p, objects={**p.objects, "corn": "object"}),
            "untyped-object",
        ),
        (
            lambda p: dataclasses.replace(p, init=p.init | {Atom("on_table", ("corn", "table"))}),
            "arity-mismatch",
        ),
        (
            lambda p: dataclasses.replace(p, init=p.init | {Atom("wet", ("towel",))}),
            "undefined-predicate",
        ),
        (
            lambda p: dataclasses.replace(p, init=p.init | {Atom("on_table", ("spoon",))}),
            "undefined-object",
        ),
    ],
)
def test_each_check_fires(edit, code) -> None:  # type: ignore[no-untyped-def]
    domain, problem = _demo()
    assert code in codes(domain, edit(problem))


def test_holding_something_counts_as_a_hand_fact() -> None:
    domain, problem = _demo()
    holding = dataclasses.replace(
        problem, init=(problem.init - {Atom("hand_free")}) | {Atom("holding", ("corn",))}
    )
    assert "no-free-hand" not in codes(domain, holding)
