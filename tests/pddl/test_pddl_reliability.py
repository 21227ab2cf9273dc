"""Regressions of issue 9 (hostile inputs) for the PDDL core, each from its reproduction."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest

from unidomain.cli import main
from unidomain.pddl import (
    Domain,
    Problem,
    check_domain,
    check_problem,
    has_errors,
    parse_domain,
    parse_plan,
    parse_problem,
    write_domain,
    write_problem,
)
from unidomain.pddl.sexpr import MAX_DEPTH

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "data" / "examples"


def cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    """Run `unidomain ARGS` in process: (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as exc:
        main(list(args))
    out, err = capsys.readouterr()
    code = exc.value.code
    return (code if isinstance(code, int) else 0), out, err


def assert_clean_failure(code: int, err: str, expected: int = 2) -> None:
    """A one-line error, the expected exit code, no traceback."""
    assert code == expected, err
    assert "Traceback" not in err and "internal error" not in err, err


# --- item 4: unbounded reads -----------------------------------------------------------------


def test_check_dev_zero_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = cli(capsys, "check", "/dev/zero")
    assert_clean_failure(code, err)
    assert "/dev/zero: cannot read: is a device" in err


def test_check_fifo_and_directory_are_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    fifo = tmp_path / "domain.pddl"
    os.mkfifo(fifo)
    code, _, err = cli(capsys, "check", str(fifo))
    assert_clean_failure(code, err)
    assert "is a pipe" in err
    code, _, err = cli(capsys, "check", str(tmp_path))
    assert_clean_failure(code, err)
    assert "is a directory" in err


def test_check_refuses_a_file_past_the_limit(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    big = tmp_path / "big.pddl"
    big.write_text("(define (domain d)\n" + " " * 5000 + ")\n")
    monkeypatch.setenv("UNIDOMAIN_MAX_INPUT_MB", "0.001")
    code, _, err = cli(capsys, "check", str(big))
    assert_clean_failure(code, err)
    assert "big.pddl: cannot read: larger than the input limit" in err
    monkeypatch.setenv("UNIDOMAIN_MAX_INPUT_MB", "1")
    code, out, _ = cli(capsys, "check", "--json", str(big))
    assert code == 0 and json.loads(out)["ok"]


# --- item 1: deep nesting --------------------------------------------------------------------


def _nested_domain(depth: int, where: str = "precondition") -> str:
    cond = "(and " * depth + "(p)" + ")" * depth
    pre = cond if where == "precondition" else "(p)"
    eff = cond if where == "effect" else "(not (p))"
    return (
        "(define (domain d)\n  (:predicates (p))\n  (:action a :parameters ()\n"
        f"    :precondition {pre}\n    :effect {eff}))\n"
    )


@pytest.mark.parametrize("where", ["precondition", "effect"])
def test_thousand_nested_ands_are_refused_with_a_line(where: str) -> None:
    for lenient in (True, False):
        res = parse_domain(_nested_domain(1000, where), "deep.pddl", lenient)
        errors = [d for d in res.diagnostics if d.is_error]
        assert [(d.code, d.file, d.line) for d in errors] == [
            ("nesting-too-deep", "deep.pddl", 4 if where == "precondition" else 5)
        ]
        assert f"more than {MAX_DEPTH} levels" in errors[0].message


def test_nesting_up_to_the_limit_reads() -> None:
    # define (1) > :action (2) > the conjunctions: the innermost (p) is at level depth + 3.
    ok = parse_domain(_nested_domain(MAX_DEPTH - 3), "d.pddl", lenient=False)
    assert ok.ok, [str(d) for d in ok.diagnostics]
    too_deep = parse_domain(_nested_domain(MAX_DEPTH - 2), "d.pddl", lenient=False)
    assert [d.code for d in too_deep.diagnostics if d.is_error] == ["nesting-too-deep"]


def test_deep_goal_and_deep_garbage(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """A deep goal, and a text of nothing but '(': diagnostics, exit 1, `solve --json` prints."""
    prob = tmp_path / "p.pddl"
    prob.write_text("(define (problem q) (:domain d) (:init) (:goal " + "(and " * 5000 + "))")
    dom = tmp_path / "d.pddl"
    dom.write_text(_nested_domain(1))
    code, out, err = cli(capsys, "check", "--json", str(dom), str(prob))
    assert code == 1 and "Traceback" not in err
    assert [d["code"] for d in json.loads(out)["diagnostics"] if d["severity"] == "error"] == [
        "nesting-too-deep"
    ]
    code, out, err = cli(capsys, "solve", "--json", str(dom), str(prob))
    assert code == 2 and json.loads(out)["status"] == "input_error", err
    garbage = parse_problem("(" * 100_000, "g.pddl", lenient=True)
    assert garbage.model is None and has_errors(garbage.diagnostics)


# --- item 2: what the Fast Downward translator refuses ---------------------------------------

_ROBOT_DOMAIN = """(define (domain robots)
  (:requirements :strips :typing)
  (:types hand_🤖 - object)
  (:predicates (free ?h - hand_🤖))
  (:action grab :parameters (?h - hand_🤖) :precondition (free ?h) :effect (not (free ?h))))
"""
_NUMBER_DOMAIN = """(define (domain numbers)
  (:requirements :strips :typing)
  (:types
    number - object)
  (:predicates (big ?n - number))
  (:action shrink :parameters (?n - number) :precondition (big ?n) :effect (not (big ?n))))
"""


@pytest.mark.parametrize("lenient", [True, False])
def test_non_ascii_name_is_an_error_at_its_line(lenient: bool) -> None:
    res = parse_domain(_ROBOT_DOMAIN, "robots.pddl", lenient)
    errors = [(d.code, d.line) for d in res.diagnostics if d.is_error]
    assert errors == [("non-ascii", 3)], errors  # reported once, where the name first occurs
    assert "hand_🤖" in next(d.message for d in res.diagnostics if d.is_error)


@pytest.mark.parametrize("lenient", [True, False])
def test_type_named_number_is_reserved(lenient: bool) -> None:
    res = parse_domain(_NUMBER_DOMAIN, "numbers.pddl", lenient)
    assert [(d.code, d.line) for d in res.diagnostics if d.is_error] == [("reserved-name", 4)]


def test_the_translator_refuses_them_too(translator: Any) -> None:
    """The oracle: each of these is refused by Fast Downward, and by `check`."""
    empty = "(define (problem e) (:domain {}) (:init) (:goal (and)))"
    for text, name in ((_ROBOT_DOMAIN, "robots"), (_NUMBER_DOMAIN, "numbers")):
        assert not translator(text, empty.format(name)).accepted
    assert translator(_ROBOT_DOMAIN.replace("🤖", "r"), empty.format("robots")).accepted


def test_problem_level_refusals_are_errors() -> None:
    """Duplicate objects (also an object that is a constant), a wrong domain name, a fact both
    true and false in strict :init: the translator refuses each, `check` reports each."""
    dom = parse_domain(
        "(define (domain d) (:constants c) (:predicates (p ?x)))", "d.pddl", lenient=False
    ).model
    assert isinstance(dom, Domain)

    def errors(text: str, lenient: bool) -> list[tuple[str, int | None]]:
        res = parse_problem(text, "p.pddl", lenient)
        diags = list(res.diagnostics)
        if isinstance(res.model, Problem) and res.ok:
            diags += check_problem(dom, res.model)
        return [(d.code, d.line) for d in diags if d.is_error]

    shadow = "(define (problem q) (:domain d)\n (:objects c) (:init) (:goal (and)))"
    assert errors(shadow, True) == [("duplicate-object", 2)]
    other = "(define (problem q)\n (:domain other) (:init) (:goal (and)))"
    assert errors(other, True) == [("domain-name-mismatch", 1)]
    twice = "(define (problem q) (:domain d)\n (:objects o o) (:init) (:goal (and)))"
    assert errors(twice, False) == [("duplicate-object", 2)]
    assert errors(twice, True) == []  # lenient: one object (a repair warning)
    contra = (
        "(define (problem q) (:domain d) (:objects o)\n (:init (p o) (not (p o))) (:goal (and)))"
    )
    assert errors(contra, False) == [("contradictory-init", 2)]


def test_non_ascii_name_via_cli(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    dom = tmp_path / "robots.pddl"
    dom.write_text(_ROBOT_DOMAIN, encoding="utf-8")
    for flags in ([], ["--strict"]):
        code, out, _ = cli(capsys, "check", "--json", *flags, str(dom))
        found = json.loads(out)["diagnostics"]
        assert code == 1
        assert [(d["code"], d["line"]) for d in found if d["severity"] == "error"] == [
            ("non-ascii", 3)
        ]


# --- item 3: an undeclared parent type -------------------------------------------------------

_SURFACE_DOMAIN = """(define (domain d)
  (:requirements :strips :typing)
  (:types table - surface block)
  (:predicates (on ?b - block ?s - surface) (clear ?b - block))
  (:action put :parameters (?b - block ?s - surface) :precondition (clear ?b) :effect (on ?b ?s)))
"""
_SURFACE_PROBLEM = """(define (problem p) (:domain d)
  (:objects t1 - table s1 - surface b1 - block)
  (:init (clear b1)) (:goal (and (on b1 t1) (on b1 s1))))
"""


def test_lenient_reading_declares_an_undeclared_parent(translator: Any) -> None:
    res = parse_domain(_SURFACE_DOMAIN, "d.pddl", lenient=True)
    assert res.ok and isinstance(res.model, Domain)
    assert res.model.types["surface"] == "object"
    assert [(d.code, d.line) for d in res.diagnostics if d.code == "undeclared-type"] == [
        ("undeclared-type", 3)
    ]
    prob = parse_problem(_SURFACE_PROBLEM, "p.pddl").model
    assert isinstance(prob, Problem)
    assert check_domain(res.model) == [] and check_problem(res.model, prob) == []
    written = write_domain(res.model)
    assert "block surface)" in written  # declared (as an object)
    # What the planner receives is valid; the raw text is what crashed it.
    assert translator(written, write_problem(prob)).accepted
    assert not translator(_SURFACE_DOMAIN, _SURFACE_PROBLEM).accepted


def test_strict_reading_reports_an_object_of_an_undeclared_parent() -> None:
    dom = parse_domain(_SURFACE_DOMAIN, "d.pddl", lenient=False).model
    prob = parse_problem(_SURFACE_PROBLEM, "p.pddl", lenient=False).model
    assert isinstance(dom, Domain) and isinstance(prob, Problem)
    assert "surface" not in dom.types
    errors = [d for d in check_problem(dom, prob) if d.is_error]
    assert [(d.code, d.line) for d in errors] == [("undefined-type", 2)]
    assert "'s1'" in errors[0].message


# --- a UTF-8 byte-order mark -----------------------------------------------------------------


def test_bom_lenient_warns_strict_errs() -> None:
    text = "\ufeff(define (domain d) (:requirements :strips) (:predicates (p)))\n"
    lenient = parse_domain(text, "bom.pddl", lenient=True)
    assert lenient.ok
    assert [(d.code, d.line, d.column) for d in lenient.diagnostics] == [("repair-bom", 1, 1)]
    strict = parse_domain(text, "bom.pddl", lenient=False)
    assert [(d.code, d.line) for d in strict.diagnostics if d.is_error] == [("bom", 1)]
    assert strict.model is not None  # the rest of the file still reads


# --- item 15: unwritable outputs -------------------------------------------------------------

_BLOCKS = str(EX / "blocks" / "domain.pddl")


def test_graph_html_to_a_directory_or_unwritable_path(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    code, out, err = cli(capsys, "graph", "--html", str(tmp_path), _BLOCKS)
    assert_clean_failure(code, err)
    assert f"{tmp_path}: is a directory" in err and out == ""
    blocker = tmp_path / "file"
    blocker.write_text("x")
    for target in (blocker / "g.html", Path("/proc/unidomain-graph.html")):
        code, out, err = cli(capsys, "graph", "--json", "--html", str(target), _BLOCKS)
        assert_clean_failure(code, err)
        assert str(target) in err and out == ""  # refused before the work


def test_graph_outputs_are_written_atomically(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out_dir = tmp_path / "new" / "folder"
    args = ["--html", "g.html", "--graphml", "g.graphml", "--export-json", "g.json"]
    paths = [str(out_dir / a) if not a.startswith("--") else a for a in args]
    code, _, err = cli(capsys, "graph", *paths, _BLOCKS)
    assert code == 0, err
    assert sorted(p.name for p in out_dir.iterdir()) == ["g.graphml", "g.html", "g.json"]
    assert json.loads((out_dir / "g.json").read_text())["stats"]["operators"] == 4


def test_fmt_in_place_on_a_read_only_file(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """Refused before anything is written: the writable file is not rewritten either."""
    writable, readonly = tmp_path / "a.pddl", tmp_path / "b.pddl"
    text = (EX / "llm" / "rack-problem.pddl").read_text()
    ugly = text.replace("\n", "\n\n")
    writable.write_text(ugly)
    readonly.write_text(ugly)
    readonly.chmod(0o444)
    code, _, err = cli(capsys, "fmt", "-i", str(writable), str(readonly))
    assert_clean_failure(code, err)
    assert f"{readonly}: is read-only" in err
    assert writable.read_text() == ugly and readonly.read_text() == ugly
    readonly.chmod(0o644)
    code, _, err = cli(capsys, "fmt", "-i", str(writable), str(readonly))
    assert code == 0, err
    assert writable.read_text() == readonly.read_text() != ugly
    code, _, err = cli(capsys, "fmt", "-i", str(tmp_path))
    assert_clean_failure(code, err)


# --- issue 8: the summary names the failing step; `check --json` with an unreadable plan -----


def test_check_summary_names_the_failing_step(capsys: pytest.CaptureFixture[str]) -> None:
    b = EX / "blocks"
    args = [str(b / "domain.pddl"), str(b / "three-blocks.pddl"), str(b / "three-blocks-bad.plan")]
    code, out, _ = cli(capsys, "check", *args)
    assert code == 1
    summary = out.strip().splitlines()[-1]
    assert summary.startswith("0 errors, 0 warnings/notes; plan invalid: step 2 (pick-up b)")
    assert "false preconditions (handempty)" in summary
    code, out, _ = cli(capsys, "check", "--json", *args)
    assert code == 1 and json.loads(out)["summary"] == summary


def test_check_json_with_an_unreadable_plan(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    b = EX / "blocks"
    task = [str(b / "domain.pddl"), str(b / "three-blocks.pddl")]
    missing = tmp_path / "missing.plan"
    code, out, err = cli(capsys, "check", "--json", *task, str(missing))
    assert_clean_failure(code, err)
    obj = json.loads(out)
    assert obj["ok"] is False and obj["plan"]["valid"] is False
    assert [(d["code"], d["file"]) for d in obj["diagnostics"]] == [("unreadable", str(missing))]
    bad = tmp_path / "bad.plan"
    bad.write_text("(unstack c a)\nnot a step\n")
    code, out, err = cli(capsys, "check", "--json", *task, str(bad))
    assert code == 1, err
    diags = json.loads(out)["diagnostics"]
    assert [(d["code"], d["line"]) for d in diags] == [("plan-syntax", 2)]
    code, out, err = cli(capsys, "check", *task, "/dev/zero")
    assert_clean_failure(code, err)
    assert "/dev/zero: cannot read: is a device" in err
    assert "plan not validated" in out.splitlines()[-1]


# --- found by the fuzzing suite (tests/pddl/test_pddl_fuzz.py), each refused by the translator


def _errors_of(text: str, kind: str, lenient: bool) -> list[tuple[str, int | None]]:
    res = (parse_domain if kind == "domain" else parse_problem)(text, "f.pddl", lenient)
    return [(d.code, d.line) for d in res.diagnostics if d.is_error]


def test_a_variable_is_no_predicate_name() -> None:
    text = "(define (domain d) (:predicates (p ?x))\n (:action a :parameters (?x) :effect (?x)))"
    for lenient in (True, False):
        assert _errors_of(text, "domain", lenient) == [("syntax", 2)]


def test_empty_list_inside_a_conjunction_or_as_the_goal(translator: Any) -> None:
    dom = "(define (domain d) (:predicates (p))\n (:action a :parameters () :effect (and () (p))))"
    prob = "(define (problem q) (:domain d) (:init)\n (:goal ()))"
    assert _errors_of(dom, "domain", False) == [("empty-list", 2)]
    assert _errors_of(prob, "problem", False) == [("empty-list", 2)]
    assert _errors_of(dom, "domain", True) == _errors_of(prob, "problem", True) == []
    assert not translator(dom, prob.replace("()", "(p)")).accepted
    assert not translator(dom.replace("()", ""), prob).accepted
    # At the top of an action, () is the empty condition or effect: legal for both.
    legal = "(define (domain d) (:predicates (p)) (:action a :parameters () :precondition ()"
    legal += " :effect (p)))"
    assert _errors_of(legal, "domain", False) == []
    assert translator(legal, prob.replace("()", "(p)")).accepted


def test_problem_sections_in_the_translator_s_order(translator: Any) -> None:
    dom = "(define (domain d) (:predicates (p ?x)))"
    no_goal = "(define (problem q) (:domain d) (:objects a)\n (:init (p a)))"
    late_objects = "(define (problem q) (:domain d) (:init)\n (:objects a) (:goal (and)))"
    assert _errors_of(no_goal, "problem", False) == [("missing-goal", 1)]
    assert _errors_of(late_objects, "problem", False) == [("section-order", 2)]
    for text in (no_goal, late_objects):
        assert _errors_of(text, "problem", True) == []  # the canonical text is in order
        assert not translator(dom, text).accepted
    late_predicates = (
        "(define (domain d) (:action a :parameters () :effect (p))\n (:predicates (p)))"
    )
    assert _errors_of(late_predicates, "domain", False) == [("section-order", 2)]
    assert _errors_of(late_predicates, "domain", True) == []


def test_a_plan_with_a_byte_order_mark_reads() -> None:
    plan = parse_plan("\ufeff(unstack c a)\n(put-down c)\n", "bom.plan")
    assert [str(s) for s in plan.steps] == ["(unstack c a)", "(put-down c)"]
