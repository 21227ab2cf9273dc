"""Parts of pretraining without a model: reading answers, validating tests, verdicts, unify."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from pretrain_testutil import (
    BROKEN_DOMAIN,
    FULL_DOMAIN,
    PROPOSAL_PICK,
    PROPOSAL_PLACE,
    problem,
)

from shared_data import unless_present
from unidomain.errors import InputError
from unidomain.pddl.model import Domain
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.failures import FailureMode
from unidomain.pretrain.loop import static_check
from unidomain.pretrain.proposal import Draft, domain_from_answer
from unidomain.pretrain.tests import read_tests
from unidomain.pretrain.unify import operator_verb, unify_folder
from unidomain.pretrain.verification import read_verdict

ROOT = Path(__file__).resolve().parents[2]


def _kitchen() -> Domain:
    check = static_check(domain_from_answer(FULL_DOMAIN, "kitchen")[0], "kitchen")
    assert check.ok and check.domain is not None
    return check.domain


def test_draft_collects_fragments_and_reuses_predicates() -> None:
    draft = Draft("demo")
    assert draft.add_answer(PROPOSAL_PICK, "proposal 1") == 1
    assert draft.add_answer(PROPOSAL_PLACE, "proposal 2") == 1
    assert list(draft.predicates) == ["on_table", "holding", "hand_free", "on_rack"]
    assert draft.types == {"robot": None, "item": None}
    # The second proposal left its action open: closed at the end, and said so.
    assert draft.repairs == [
        "proposal 2: action 'place_on_rack' was not closed; added 1 ')' where it ends"
    ]
    # An action proposed again under the same name replaces the earlier one.
    draft.add_answer("(:action pick_up :parameters (?o - item) :effect (holding ?o))", "p3")
    assert "(:action pick_up :parameters (?o - item)" in draft.text()
    assert draft.text().count("(:action") == 2


def test_answers_with_only_actions_are_assembled_into_a_domain() -> None:
    text, repairs = domain_from_answer("Sure:\n" + PROPOSAL_PICK, "demo")
    assert text.startswith("(define (domain demo)") and "assembled" in repairs[-1]
    check = static_check(text, "demo")
    assert check.ok and check.domain is not None
    assert list(check.domain.operators) == ["pick_up"]


def test_a_domain_left_open_is_passed_on_and_reported_with_its_line() -> None:
    text, _ = domain_from_answer(BROKEN_DOMAIN, "kitchen")
    check = static_check(text, "kitchen")
    assert not check.ok and FailureMode.SYNTAX_ERROR in check.modes
    first = next(d for d in check.diagnostics if d.is_error)
    assert first.line is not None and first.code == "unbalanced-parens"


def test_glued_variables_and_missing_requirements_are_repairs_not_failures() -> None:
    check = static_check(domain_from_answer(FULL_DOMAIN, "kitchen")[0], "kitchen")
    codes = {d.code for d in check.diagnostics}
    assert {"missing-requirements", "repair-whitespace"} <= codes and check.modes == []


def test_test_problems_are_validated_before_use() -> None:
    domain = _kitchen()
    answer = "\n".join(
        [
            problem(1, ["cup"], "(on_rack cup)"),
            problem(2, ["cup"], "(on_rack cup) (not (on_rack cup))"),
            problem(3, ["cup"], "(on_shelf cup)"),
            problem(4, ["cup"], "(holding r1)"),
            "(define (problem test_5) (:domain kitchen) (:objects cup - item) (:init",
        ]
    )
    tests = read_tests(answer, domain, 6)
    assert [t.valid for t in tests] == [True, False, False, False, False, False]
    assert "contradictory goal" in tests[1].invalid_reason
    assert "on_shelf" in tests[2].invalid_reason
    assert "takes 2 arguments" in tests[3].invalid_reason
    assert tests[4].invalid_reason == "the goal is empty"  # cut off: closed, then checked
    assert tests[4].repairs == ["the problem was not closed; added 2 ')'"]
    assert tests[5].invalid_reason == "missing: the answer has 5 problem(s)"


@pytest.mark.parametrize(
    ("answer", "valid", "violations"),
    [
        ('```json\n{"valid": true, "violations": []}\n```', True, []),
        ('Verdict: {"Valid": "false", "violations": ["cup inside closed drawer",]}', False, 1),
        ('[{"valid": false, "violations": "two objects held at once"}]', False, 1),
        ("The plan is fine. valid: yes", True, []),
        ('{"violations": ["lid still on the pot"]}', False, 1),
    ],
)
def test_verdicts_are_read_leniently(answer: str, valid: bool, violations: object) -> None:
    verdict = read_verdict(answer)
    assert verdict.valid is valid and verdict.readable
    if isinstance(violations, int):
        assert len(verdict.violations) == violations
    else:
        assert verdict.violations == violations


@pytest.mark.parametrize(
    ("answer", "why"),
    [
        ("I think the robot did a good job overall.", "no JSON"),
        ("", "empty"),
        ('{"verdict": "fine", "notes": []}', "no 'valid' field"),
        ('{"valid": true, "violations": []}' + " " * 30_000, "characters"),
    ],
)
def test_an_unreadable_verdict_is_never_a_pass(answer: str, why: str) -> None:
    verdict = read_verdict(answer)
    assert not verdict.valid and not verdict.readable
    assert "unreadable" in verdict.note and why in verdict.note


def test_config_rejects_bad_values() -> None:
    with pytest.raises(InputError, match="--theta"):
        PretrainConfig(theta=1.5)
    with pytest.raises(InputError, match="--rounds"):
        PretrainConfig(rounds=0)
    assert PretrainConfig(closed_loop=False).effective_rounds == 1
    assert PretrainConfig().fingerprint() != PretrainConfig(tests=4).fingerprint()


def test_unify_shipped_atomic_domains(tmp_path: Path) -> None:
    stats = unify_folder(ROOT / "data" / "atomic", tmp_path / "unified")
    assert stats["atomic_domains"] == 42
    assert (stats["input_predicates"], stats["input_operators"]) == (168, 81)
    assert stats["predicates"] < 168 and stats["operators"] < 81
    assert stats["causal_edges"] == stats["precondition_edges"] + stats["effect_edges"]
    assert sum(stats["verbs"].values()) == stats["operators"]
    assert stats["verbs"]["put"] >= 5 and stats["skills"]["pick_up"] >= 5
    written = json.loads((tmp_path / "unified" / "stats.json").read_text())
    assert written == stats
    assert (tmp_path / "unified" / "domain.pddl").is_file()


def test_unify_merges_operators_equal_up_to_renaming_and_skips_failed(tmp_path: Path) -> None:
    src = ROOT / "data" / "atomic" / "demo_08_open_drawer"
    a, b, bad = tmp_path / "in" / "a", tmp_path / "in" / "b", tmp_path / "in" / "c"
    shutil.copytree(src, a)
    shutil.copytree(src, bad)
    shutil.copytree(src, b)
    (b / "domain.meta.json").unlink()
    text = (b / "domain.pddl").read_text().replace("?d", "?drw")
    (b / "domain.pddl").write_text(text)
    (bad / "result.json").write_text('{"status": "failed"}')
    stats = unify_folder(tmp_path / "in", tmp_path / "out")
    assert stats["atomic_domains"] == 2 and stats["left_out"] == ["c"]
    assert stats["operators"] == 1 and stats["verbs"] == {"open": 1}
    meta = json.loads((tmp_path / "out" / "domain.meta.json").read_text())
    # a keeps the shipped provenance, b (no metadata) lists itself: both merged into one.
    sources = meta["operators"]["open_drawer"]["sources"]
    assert sources == ["b/open_drawer", "demo_08_open_drawer/open_drawer"]
    assert operator_verb("pick_up_from_rack") == "pick"


def test_keyframes_are_thinned_only_when_asked() -> None:
    from unidomain.pretrain.loop import thin_keyframes

    frames = [Path(f"{i}.png") for i in range(10)]
    assert thin_keyframes(frames, None) == frames
    assert thin_keyframes(frames, 4) == [Path("0.png"), Path("3.png"), Path("6.png"), Path("9.png")]
    with pytest.raises(InputError, match="max_keyframes"):
        PretrainConfig(max_keyframes=1)


ANSWERS = ROOT / ".." / "shared" / "data" / "local-model-answers"


@unless_present(ANSWERS)
def test_real_small_model_answers_are_read_or_reported() -> None:
    # Qwen2.5-Coder closes the domain after its first action with one ')' too many.
    guided = (ANSWERS / "q15-qa_domain_guided.txt").read_text()
    text, repairs = domain_from_answer(guided, "blocks")
    check = static_check(text, "blocks")
    assert check.ok and check.domain is not None
    assert sorted(check.domain.operators) == ["pick-up", "put-down", "stack", "unstack"]
    assert repairs == [
        "forms after the end of the domain form moved inside it: put-down, stack, unstack"
    ]
    # Every real answer is either usable or fails with a named mode and a located diagnostic.
    for path in sorted(ANSWERS.glob("q*qa_domain*.txt")):
        check = static_check(domain_from_answer(path.read_text(), "blocks")[0], "blocks")
        if not check.ok:
            assert check.modes, path.name
            assert any(d.is_error and d.line for d in check.diagnostics), path.name
