"""`unidomain evaluate` and `unidomain eval --plans / --method`: JSON shapes, exit codes, counts."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from bench_testutil import (
    BLOCKS_INAPPLICABLE,
    CORN_WORDS,
    META,
    PARSE_ERROR,
    PEN_EXTRA_STEP,
    SUITE,
    WIPE_UNMET,
)

from unidomain.cli import main


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    out = capsys.readouterr()
    return int(exc.value.code or 0), out.out


def test_evaluate_json_success_and_failure(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plan = tmp_path / "corn.txt"
    plan.write_text(CORN_WORDS)
    code, out = _run(
        ["evaluate", str(small_suite / "Kitchen" / "kitchen_01"), str(plan), "--json"], capsys
    )
    data = json.loads(out)
    assert code == 0
    assert sorted(data) == ["cost", "failure", "optimal_cost", "steps", "success"]
    assert (data["success"], data["cost"], data["optimal_cost"], data["failure"]) == (
        True,
        10,
        10,
        None,
    )
    plan.write_text(BLOCKS_INAPPLICABLE)
    code, out = _run(
        ["evaluate", str(small_suite / "BlockWorld" / "blocks_01"), str(plan), "--json"], capsys
    )
    data = json.loads(out)
    assert code == 1
    assert data["failure"]["class"] == "inapplicable" and data["failure"]["step"] == 1


def test_evaluate_a_meta_domain_plan_with_domain(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plan = tmp_path / "pen.plan"
    plan.write_text("(open green_drawer)\n(pick_from_drawer pen green_drawer)\n(put_down pen)\n")
    task = str(small_suite / "Desktop" / "desktop_01")
    code, out = _run(["evaluate", task, str(plan), "--domain", str(META), "--json"], capsys)
    data = json.loads(out)
    assert code == 0 and data["success"] and data["cost"] == 3
    assert [s["action"] for s in data["steps"]] == [
        "(open_drawer green_drawer)",
        "(pick_from_drawer pen green_drawer)",
        "(put_on_table pen desk)",
    ]
    # without --domain the steps are read as reference-world operators: unknown here
    code, out = _run(["evaluate", task, str(plan), "--json"], capsys)
    assert code == 1 and json.loads(out)["failure"]["class"] == "unknown_skill"


def test_evaluate_bad_input_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plan = tmp_path / "p.plan"
    plan.write_text("open(x)\n")
    code, _ = _run(["evaluate", str(tmp_path), str(plan), "--json"], capsys)
    assert code == 2


def test_eval_plans_folder_matches_a_hand_count(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plans = tmp_path / "plans"
    plans.mkdir()
    (plans / "kitchen_01.plan").write_text(CORN_WORDS)
    (plans / "desktop_01.plan").write_text(PEN_EXTRA_STEP)
    (plans / "blocks_01.plan").write_text(BLOCKS_INAPPLICABLE)
    (plans / "desktop_02.plan").write_text(WIPE_UNMET)
    (plans / "kitchen_02.plan").write_text(PARSE_ERROR)
    out_dir = tmp_path / "results"
    argv = [
        "eval",
        "--suite",
        str(small_suite),
        "--plans",
        str(plans),
        "-o",
        str(out_dir),
        "--json",
    ]
    code, out = _run(argv, capsys)
    data = json.loads(out)
    assert code == 0
    assert {k: data[k] for k in ("SR", "SPL", "OR0", "OR1", "OR2")} == {
        "SR": 0.4,
        "SPL": 0.35,
        "OR0": 0.2,
        "OR1": 0.4,
        "OR2": 0.4,
    }
    assert data["thinking_time_s"] == 0.0 and data["llm_calls"] == 0
    failures = {t["id"]: (t["failure"] or {}).get("class") for t in data["tasks"]}
    assert failures == {
        "blocks_01": "inapplicable",
        "desktop_01": None,
        "desktop_02": "goal_unmet",
        "kitchen_01": None,
        "kitchen_02": "parse_error",
    }
    assert data["per_class"]["Desktop"]["SPL"] == 0.375
    saved = json.loads((out_dir / "results.json").read_text())
    assert saved["aggregate"]["SR"] == 0.4
    table = (out_dir / "results.md").read_text()
    assert "| Kitchen | 2 | 0.50 ± 0.50 |" in table and "| overall | 5 |" in table
    # a missing plan file is a failure of that task, not an error
    (plans / "kitchen_02.plan").unlink()
    code, out = _run(["eval", "--suite", str(small_suite), "--plans", str(plans), "--json"], capsys)
    task = next(t for t in json.loads(out)["tasks"] if t["id"] == "kitchen_02")
    assert task["failure"]["class"] == "no_plan"


def test_eval_unidomain_oracle_on_shipped_tasks(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    only = ["--only", "desktop_02", "--only", "desktop_05", "--only", "kitchen_01"]
    only += ["--only", "kitchen_08"]
    argv = ["eval", "--suite", str(SUITE), "--method", "unidomain", "--grounding", "oracle"]
    argv += ["--meta", str(META), *only, "-o", str(tmp_path / "run"), "--json"]
    code, out = _run(argv, capsys)
    data = json.loads(out)
    assert code == 0
    tasks = {t["id"]: t for t in data["tasks"]}
    assert tasks["desktop_02"]["success"]  # the meta-domain plans it and the world agrees
    assert tasks["desktop_05"]["failure"]["class"] == "no_plan"  # the lean: no gold problem
    # the paper's corn task: the bowl comes off the rack, the lid off the pot, in 10 steps
    assert tasks["kitchen_01"]["success"] and tasks["kitchen_01"]["cost"] == 10
    # the meta-domain drops the onion into the pot without lifting the lid
    failure = tasks["kitchen_08"]["failure"]
    assert failure["class"] == "inapplicable" and "(uncovered red_pot)" in failure["reason"]
    assert data["SR"] == pytest.approx(2 / 4, abs=1e-6)
    # the plans it wrote score the same with eval --plans and the meta-domain's annotations
    plans = tmp_path / "run" / "plans"
    assert sorted(p.name for p in plans.iterdir()) == [
        "desktop_02.plan",
        "kitchen_01.plan",
        "kitchen_08.plan",
    ]
    argv = ["eval", "--suite", str(SUITE), "--plans", str(plans), "--domain", str(META), *only]
    code, out = _run([*argv, "--json"], capsys)
    again = json.loads(out)
    assert {k: again[k] for k in ("SR", "SPL", "OR0")} == {k: data[k] for k in ("SR", "SPL", "OR0")}


@pytest.mark.parametrize(
    "argv",
    [
        ["eval", "--suite", "data/bench"],
        ["eval", "--suite", "data/bench", "--method", "nope"],
        ["eval", "--suite", "data/bench", "--method", "unidomain", "--grounding", "magic"],
        ["eval", "--suite", "/no/such/suite", "--plans", "/tmp"],
    ],
)
def test_eval_usage_errors(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    code, _ = _run(argv, capsys)
    assert code == 2


@pytest.mark.parametrize("command", ["evaluate", "eval"])
def test_help_lists_exit_codes(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    code, out = _run([command, "--help"], capsys)
    assert code == 0 and "Exit codes" in out


def test_report_compares_results_folders(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plans = tmp_path / "plans"
    plans.mkdir()
    (plans / "kitchen_01.plan").write_text(CORN_WORDS)
    (plans / "desktop_01.plan").write_text(PEN_EXTRA_STEP)
    for name in ("a", "b"):
        argv = [
            "eval",
            "--suite",
            str(small_suite),
            "--plans",
            str(plans),
            "-o",
            str(tmp_path / name),
        ]
        assert _run([*argv, "--json"], capsys)[0] == 0
    png = tmp_path / "bars.png"
    code, out = _run(
        ["report", str(tmp_path / "a"), str(tmp_path / "b"), "--png", str(png)], capsys
    )
    assert code == 0
    # a small table per class (a row per method), then the usage table: no 26-column line
    tables: dict[str, str] = {}
    for part in ("\n" + out).split("\n**")[1:]:
        title, _, body = part.partition("**")
        tables[title] = body
    assert list(tables)[-1] == "LLM usage (overall)"
    assert {"BlockWorld", "Desktop", "Kitchen", "overall"} <= set(tables)
    assert max(line.count("|") for line in out.splitlines()) == 7  # method + 5 metrics
    # SR, SPL, OR2, OR1, OR0: BlockWorld none, Desktop one of two (4 for c* 3)
    rows = [line for line in tables["Desktop"].splitlines() if line.startswith("| plans:")]
    assert len(rows) == 2 and all(r.endswith("| 0.50 | 0.38 | 0.50 | 0.50 | 0.00 |") for r in rows)
    rows = [line for line in tables["BlockWorld"].splitlines() if line.startswith("| plans:")]
    assert all(r.endswith("| 0.00 | 0.00 | 0.00 | 0.00 | 0.00 |") for r in rows)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, _ = _run(["report", str(tmp_path / "nothing")], capsys)
    assert code == 2
