"""Human output of the main commands: words and tables, never a Python repr (None, dicts, lists)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from unidomain.cli import main

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data"
BLOCKS = DATA / "examples" / "blocks"
REPR = re.compile(r"\bNone\b|\{'|\[\{|\['|\bTrue\b|\bFalse\b")


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    out = capsys.readouterr()
    return int(exc.value.code or 0), out.out + out.err


def _commands(tmp: Path) -> list[tuple[list[str], int]]:
    two = [
        str(DATA / "atomic" / "demo_01_pick_place_table"),
        str(DATA / "atomic" / "demo_02_table_to_rack"),
    ]
    return [
        (
            [
                "check",
                str(BLOCKS / "domain.pddl"),
                str(BLOCKS / "three-blocks.pddl"),
                str(BLOCKS / "three-blocks-bad.plan"),
            ],
            1,
        ),
        (["check", str(DATA / "examples" / "llm" / "unbalanced-domain.pddl")], 1),
        (["solve", str(BLOCKS / "domain.pddl"), str(BLOCKS / "three-blocks.pddl")], 0),
        (["graph", str(BLOCKS / "domain.pddl")], 0),
        (["doctor"], 0),
        (["demo", "-o", str(tmp / "demo")], 0),
        (["fuse", *two, "-o", str(tmp / "meta"), "--embedder", "hash", "--no-png", "-q"], 0),
        (["retrieve", *two, "--task", "pick up a cup", "--embedder", "hash"], 0),
    ]


def test_no_python_repr_in_human_output(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("UNIDOMAIN_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    for argv, want in _commands(tmp_path):
        code, out = _run(argv, capsys)
        assert code == want, (argv, out)
        found = REPR.search(out)
        assert found is None, (argv[0], found.group(0) if found else "", out)


def test_fuse_prints_a_table_of_levels(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    atomic = sorted(str(p) for p in (DATA / "atomic").iterdir())[:4]
    code, out = _run(
        ["fuse", *atomic, "-o", str(tmp_path / "m"), "--embedder", "hash", "--no-png", "-q"],
        capsys,
    )
    assert code == 0
    assert re.search(r"^atomic domains\s+4$", out, re.M), out
    head = out.split("nodes by level:\n", 1)[1].splitlines()[0].split()
    assert head == ["level", "computed", "rechecked", "reused"]


def test_check_names_a_failing_plan_step_once(capsys: pytest.CaptureFixture[str]) -> None:
    plan = BLOCKS / "three-blocks-bad.plan"
    code, out = _run(
        ["check", str(BLOCKS / "domain.pddl"), str(BLOCKS / "three-blocks.pddl"), str(plan)],
        capsys,
    )
    assert code == 1 and out.count("step 2 (pick-up b)") == 1, out


def test_doctor_reports_one_state_per_component(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("UNIDOMAIN_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    monkeypatch.delenv("UNIDOMAIN_LLM", raising=False)
    code, out = _run(["doctor"], capsys)
    assert code == 0
    assert re.search(r"^llm: not ready \(no API key", out, re.M), out
    assert re.search(r"^planner: ok", out, re.M), out
    assert not re.search(r"│ (ok|ready) ", out), out  # the state is in the title, once
