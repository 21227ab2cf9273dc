"""ISR-LLM, BoN-iVML and the w/o-fusion ablation end to end: scripted answers on the fake server."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from bench_testutil import META, ROOT, eval_on_server

from unidomain.bench.methods import MethodSettings, get_method
from unidomain.bench.runner import run_eval
from unidomain.errors import InputError
from unidomain.testing.fakeserver import FakeOpenAIServer, client_for, fake_openai_server

ATOMIC = ROOT / "data" / "atomic"


@pytest.fixture
def server() -> Iterator[FakeOpenAIServer]:
    with fake_openai_server() as s:
        yield s


UNION_PEN = """Sure! Using the domain's predicates, the scene becomes:

```pddl
(define (problem pen_task)
  (:domain union)
  (:objects pen stapler - item green_drawer - drawer)
  (:init (drawer_is_shut green_drawer) (hand_free)
         (in_drawer pen green_drawer))
  (:goal (and (on_table pen))))
```
Let me know if anything should change."""


def test_no_fusion_refuses_oracle_grounding() -> None:
    with pytest.raises(InputError, match="oracle grounding is not possible"):
        get_method("unidomain-no-fusion", MethodSettings(meta_dir=META))


def test_no_fusion_plans_on_the_union(
    small_suite: Path, server: FakeOpenAIServer, tmp_path: Path
) -> None:
    server.add(UNION_PEN, stage="grounding", repeat_last=True)
    options = {"atomic_dirs": [ATOMIC]}
    with client_for(server, tmp_path / "cache") as client:
        settings = MethodSettings(grounding="llm", meta_dir=META, client=client, options=options)
        report = run_eval(
            small_suite, method="unidomain-no-fusion", settings=settings, only=["desktop_01"]
        )
    (result,) = report.tasks
    assert result.evaluation.success and result.evaluation.cost == 3, result.evaluation
    calls = [s["call"] for s in result.evaluation.steps]
    assert calls == ["open(green_drawer)", "pick_up(pen, green_drawer)", "put_down(pen)"]
    assert result.llm_calls == 2
    assert result.grounding is None  # the union's vocabulary is not the gold problem's
    seen = server.chat_requests
    assert [r.prompt_id for r in seen] == ["desktop_01/pass1", "desktop_01/pass2"]
    assert "drawer_is_shut" in seen[0].text  # the prompt shows the union's vocabulary
    assert "drawer_is_shut" not in (META / "domain.pddl").read_text()  # not the meta-domain
    assert report.label == "unidomain-no-fusion (llm grounding)"


ISR_PROBLEM_WRONG = """Let me map the scene onto the domain.

- The pen is in the green drawer, which is closed.
- The hand is empty.

```lisp
(define (problem take-pen)
  (:domain robot)
  (:objects pen stapler - item green_drawer - drawer desk - surface)
  (:init (inside pen green_drawer) (closed green_drawer) (hand_free) (on_table stapler))
  (:goal (on_table pen)))
```"""

ISR_PROBLEM_FIXED = """You're right, sorry. Corrected:
```pddl
(define (problem take-pen)
  (:domain meta)
  (:objects pen stapler - item green_drawer - drawer desk - surface)
  (:init (inside pen green_drawer) (drawer_closed green_drawer) (hand_free)
         (on_table stapler) (clean desk))
  (:goal (on_table pen)))
```"""

ISR_PLAN_FIRST = """The pen is inside the drawer, so I take it out and put it on the desk.

PLAN:
1. pick_up(pen, green_drawer)
2. put_down(pen, desk)
"""

ISR_PLAN_REVISED = """I see, the drawer has to be opened first.

**PLAN:**
```
open(green_drawer)
pick_up(pen, green_drawer)
put_down(pen, desk)
```"""


def test_isr_llm_revises_with_validator_feedback(
    small_suite: Path, server: FakeOpenAIServer, tmp_path: Path
) -> None:
    server.add(
        ISR_PROBLEM_WRONG,
        ISR_PROBLEM_FIXED,
        ISR_PLAN_FIRST,
        ISR_PLAN_REVISED,
        stage="baselines.isr_llm",
    )
    report = eval_on_server(
        small_suite, server, tmp_path / "cache", "isr-llm", ["desktop_01"], meta_dir=META
    )
    (result,) = report.tasks
    assert result.evaluation.success and result.evaluation.cost == 3, result.evaluation
    assert result.llm_calls == 4
    assert result.grounding is not None and result.grounding.exact  # meta vocabulary, as gold
    seen = server.chat_requests
    assert server.shape_errors == []
    assert [r.prompt_id for r in seen] == [
        "desktop_01/isr-llm/problem",
        "desktop_01/isr-llm/problem-1",
        "desktop_01/isr-llm/plan/00",
        "desktop_01/isr-llm/plan/01",
    ]
    assert "(:action" in seen[0].text and "pick_up(object" in seen[0].text
    assert any(p.get("type") == "image_url" for p in seen[0].messages[-1]["content"])
    assert "'closed'" in seen[1].text  # the checker's error quoted back
    assert "(drawer_closed green_drawer)" in seen[2].text  # the planner gets the problem
    feedback = seen[3].text
    assert "Step 1 failed (inapplicable)" in feedback
    assert "pick_up(pen, green_drawer)" in feedback and "(drawer_open green_drawer)" in feedback


def test_isr_llm_iterations_are_bounded(
    small_suite: Path, server: FakeOpenAIServer, tmp_path: Path
) -> None:
    server.add(ISR_PROBLEM_FIXED, stage="baselines.isr_llm")
    server.add("PLAN:\nopen(green_drawer)\n", stage="baselines.isr_llm", repeat_last=True)
    report = eval_on_server(
        small_suite, server, tmp_path / "cache", "isr-llm", ["desktop_01"], meta_dir=META
    )
    (result,) = report.tasks
    assert result.llm_calls == 1 + 1 + 3  # the problem, the plan and 3 revisions
    failure = result.evaluation.failure
    assert failure is not None and failure.cls == "goal_unmet"
    last = server.chat_requests[-1].text
    assert "Every step executed, but these goal facts do not hold at the end: (" in last


BON_DOMAIN = """(define (domain desk)
  (:requirements :strips :typing)
  (:types thing drawer)
  (:predicates (in ?o - thing ?d - drawer) (shut ?d - drawer) (opened ?d - drawer)
               (free) (held ?o - thing) (on_desk ?o - thing))
  (:action open
    :parameters (?d - drawer)
    :precondition (and (shut ?d) (free))
    :effect (and (opened ?d) (not (shut ?d))))
  (:action pick_up_from_drawer
    :parameters (?o - thing ?d - drawer)
    :precondition (and (in ?o ?d) (opened ?d) (free))
    :effect (and (held ?o) (not (in ?o ?d)) (not (free))))
  (:action put_down
    :parameters (?o - thing)
    :precondition (held ?o)
    :effect (and (on_desk ?o) (free) (not (held ?o)))))"""

BON_TRUNCATED = "Here is the domain:\n```pddl\n" + BON_DOMAIN[:300] + "\n"
BON_ARITY = "```pddl\n" + BON_DOMAIN.replace("(in ?o ?d) (opened", "(in ?o) (opened") + "\n```"
BON_UNNAMED = "Domain:\n```pddl\n" + BON_DOMAIN.replace("pick_up_from_drawer", "grab") + "\n```"
BON_REVISED = "Renamed the action as asked.\n```pddl\n" + BON_DOMAIN + "\n```\nDone."
BON_PROBLEM = """```pddl
(define (problem pen) (:domain desk)
  (:objects pen stapler - thing green_drawer - drawer)
  (:init (in pen green_drawer) (shut green_drawer) (free) (on_desk stapler))
  (:goal (on_desk pen)))
```"""


def test_bon_ivml_best_of_n_with_feedback(
    small_suite: Path, server: FakeOpenAIServer, tmp_path: Path
) -> None:
    from unidomain.bench.baselines.bon_ivml import judge_domain

    assert judge_domain(BON_TRUNCATED).domain is None
    assert judge_domain(BON_ARITY).errors and judge_domain(BON_UNNAMED).errors == []
    server.add(
        BON_TRUNCATED,
        BON_ARITY,
        BON_UNNAMED,
        BON_REVISED,
        BON_PROBLEM,
        stage="baselines.bon_ivml",
    )
    report = eval_on_server(small_suite, server, tmp_path / "cache", "bon-ivml", ["desktop_01"])
    (result,) = report.tasks
    pen = result.evaluation
    assert pen.success and pen.cost == 3, pen
    assert [s["call"] for s in pen.steps] == [
        "open(green_drawer)",
        "pick_up(pen, green_drawer)",
        "put_down(pen)",
    ]
    assert result.llm_calls == 5
    seen = server.chat_requests
    assert server.shape_errors == []
    assert [r.prompt_id for r in seen] == [
        "desktop_01/bon-ivml/domain/0",
        "desktop_01/bon-ivml/domain/1",
        "desktop_01/bon-ivml/domain/2",
        "desktop_01/bon-ivml/revise-checks",
        "desktop_01/bon-ivml/problem",
    ]
    revise = seen[3].text
    assert "action 'grab' is not named after a skill" in revise  # the best of the three
    assert "(:action grab" in revise and "(in ?o)" not in revise
    assert "(:action pick_up_from_drawer" in seen[4].text  # the problem is for the revision


def test_bon_ivml_planner_verdict_goes_back(
    small_suite: Path, server: FakeOpenAIServer, tmp_path: Path
) -> None:
    never_opens = BON_DOMAIN.replace(
        ":precondition (and (shut ?d) (free))", ":precondition (and (shut ?d) (free) (opened ?d))"
    )
    server.add(
        *["```pddl\n" + never_opens + "\n```"] * 3,
        BON_PROBLEM,
        BON_REVISED,
        stage="baselines.bon_ivml",
    )
    report = eval_on_server(small_suite, server, tmp_path / "cache", "bon-ivml", ["desktop_01"])
    (result,) = report.tasks
    assert result.evaluation.success and result.evaluation.cost == 3, result.evaluation
    assert result.llm_calls == 5
    seen = server.chat_requests
    assert seen[-1].prompt_id == "desktop_01/bon-ivml/revise-planner"
    assert "the planner found no plan" in seen[-1].text
