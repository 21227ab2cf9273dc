"""CLI of the foundation: check, solve, graph, fmt, doctor — exit codes and JSON shapes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "data" / "examples"


def run(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "unidomain", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_solve_eight_blocks_json() -> None:
    p = run(
        "solve",
        "--optimal",
        "--json",
        str(EX / "blocks" / "domain.pddl"),
        str(EX / "blocks" / "eight-blocks.pddl"),
    )
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["status"] == "solved_optimally"
    assert len(out["plan"]) == 24 and out["cost"] == 24
    assert set(out) >= {"status", "plan", "cost", "planner", "time_s", "diagnostics"}
    assert set(out["planner"]) >= {"name", "version", "search"}
    assert all(step.startswith("(") and step.endswith(")") for step in out["plan"])


def test_llm_domain_checks_with_warnings_only_and_solves() -> None:
    dom, prob = EX / "llm" / "rack-domain.llm.txt", EX / "llm" / "rack-problem.pddl"
    p = run("check", "--json", str(dom), str(prob))
    assert p.returncode == 0, p.stdout
    out = json.loads(p.stdout)
    assert out["ok"] and out["errors"] == 0 and out["warnings"] > 5
    assert all(d["severity"] != "error" for d in out["diagnostics"])
    assert all(d["line"] for d in out["diagnostics"])
    s = run("solve", "--json", str(dom), str(prob))
    assert s.returncode == 0
    assert json.loads(s.stdout)["status"] == "solved_optimally"
    strict = run("solve", "--json", "--strict", str(dom), str(prob))
    assert strict.returncode == 2
    assert json.loads(strict.stdout)["status"] == "input_error"


def test_check_lists_each_repair_with_its_line() -> None:
    p = run("check", str(EX / "llm" / "rack-domain.llm.txt"))
    assert p.returncode == 0
    lines = [ln for ln in p.stdout.splitlines() if "repair-whitespace" in ln]
    assert len(lines) == 3
    assert all(":15:" in ln or ":16:" in ln for ln in lines)


def test_unbalanced_file_exits_1_and_names_the_precondition_line() -> None:
    p = run("check", "--json", str(EX / "llm" / "unbalanced-domain.pddl"))
    assert p.returncode == 1
    err = json.loads(p.stdout)["diagnostics"][0]
    assert err["code"] == "unbalanced-parens" and err["line"] == 11


def test_check_plan_failure_says_which_step_and_why() -> None:
    b = EX / "blocks"
    p = run(
        "check",
        "--json",
        str(b / "domain.pddl"),
        str(b / "three-blocks.pddl"),
        str(b / "three-blocks-bad.plan"),
    )
    assert p.returncode == 1
    plan = json.loads(p.stdout)["plan"]
    assert plan["failure"]["step"] == 2 and plan["failure"]["false_preconditions"] == [
        "(handempty)"
    ]
    ok = run(
        "check", str(b / "domain.pddl"), str(b / "three-blocks.pddl"), str(b / "three-blocks.plan")
    )
    assert ok.returncode == 0 and "plan valid" in ok.stdout


@pytest.mark.parametrize(
    "args",
    [
        ("check", "missing.pddl"),
        ("solve", "missing.pddl", "also-missing.pddl"),
        ("graph", "missing.pddl"),
        (
            "solve",
            "--search",
            "nope",
            "data/examples/blocks/domain.pddl",
            "data/examples/blocks/three-blocks.pddl",
        ),
    ],
)
def test_bad_input_is_one_line_exit_2(args: tuple[str, ...]) -> None:
    p = run(*args)
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert "Traceback" not in p.stderr
    assert p.stderr.strip().count("\n") <= 1 or p.stdout


def test_unsolvable_exit_1(tmp_path: Path) -> None:
    prob = tmp_path / "p.pddl"
    prob.write_text(
        "(define (problem p) (:domain blocks) (:objects a b - block)"
        " (:init (ontable a) (ontable b) (clear a) (clear b) (handempty))"
        " (:goal (and (on a b) (on b a))))"
    )
    p = run("solve", "--json", str(EX / "blocks" / "domain.pddl"), str(prob))
    assert p.returncode == 1
    assert json.loads(p.stdout)["status"] == "unsolvable"


def test_graph_json_and_html(tmp_path: Path) -> None:
    html = tmp_path / "g.html"
    p = run("graph", "--json", "--html", str(html), str(EX / "blocks" / "domain.pddl"))
    assert p.returncode == 0
    out = json.loads(p.stdout)
    assert out["predicates"] == 5 and out["operators"] == 4 and out["components"] == 1
    assert out["causal_edges"] > 0 and html.read_text().startswith("<!doctype html>")


def test_fmt_check_and_in_place(tmp_path: Path) -> None:
    src = tmp_path / "d.pddl"
    # The shipped example is canonical; indent it differently to have something to format.
    src.write_text((EX / "blocks" / "domain.pddl").read_text().replace("\n  ", "\n   "))
    assert run("fmt", "--check", str(src)).returncode == 1
    assert run("fmt", "-i", str(src)).returncode == 0
    assert run("fmt", "--check", str(src)).returncode == 0
    assert run("check", str(src)).returncode == 0


def test_doctor_json() -> None:
    p = run("doctor", "--json")
    assert p.returncode == 0
    out = json.loads(p.stdout)
    assert out["planner"]["ok"] is True and out["planner"]["fast_downward"]


def test_every_command_has_help() -> None:
    top = run("--help")
    assert top.returncode == 0
    for cmd in ("check", "solve", "graph", "fmt", "doctor"):
        p = run(cmd, "--help")
        assert p.returncode == 0 and "Usage" in p.stdout, cmd
