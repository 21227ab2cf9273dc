"""Human output of `eval`, `evaluate` and `report`: outcomes in words, no Python reprs."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from bench_testutil import CORN_WORDS, PEN_EXTRA_STEP, WIPE_UNMET

from unidomain.cli import main

REPR = re.compile(r"\bNone\b|\{'|\[\{|\['|\bTrue\b|\bFalse\b")


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    out = capsys.readouterr()
    return int(exc.value.code or 0), out.out


def test_eval_says_no_plan_and_shows_cost_against_c_star_only_for_successes(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plans = tmp_path / "plans"
    plans.mkdir()
    (plans / "kitchen_01.plan").write_text(CORN_WORDS)
    (plans / "desktop_01.plan").write_text(PEN_EXTRA_STEP)
    (plans / "desktop_02.plan").write_text(WIPE_UNMET)
    code, out = _run(["eval", "--suite", str(small_suite), "--plans", str(plans)], capsys)
    assert code == 0 and not REPR.search(out), out
    lines = {line.split(":", 1)[0]: line for line in out.splitlines() if ": " in line}
    assert lines["kitchen_01"] == "kitchen_01: ok, cost 10 (optimal 10)"
    assert lines["desktop_01"] == "desktop_01: ok, cost 4 (optimal 3)"
    assert lines["kitchen_02"].startswith("kitchen_02: FAIL (no plan")
    assert lines["blocks_01"].startswith("blocks_01: FAIL (no plan")
    failed = lines["desktop_02"]
    assert failed.startswith("desktop_02: FAIL (") and "optimal" not in failed
    assert "no plan" not in failed and not re.search(r"\d+/\d+", failed)


def test_evaluate_shows_cost_for_a_success_and_the_reason_for_a_failure(
    small_suite: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    good, bad = tmp_path / "good.txt", tmp_path / "bad.txt"
    good.write_text(CORN_WORDS)
    bad.write_text(WIPE_UNMET)
    task = small_suite / "Kitchen" / "kitchen_01"
    code, out = _run(["evaluate", str(task), str(good)], capsys)
    assert code == 0 and out.splitlines()[-1] == "ok, cost 10 (optimal 10)"
    code, out = _run(["evaluate", str(task), str(bad)], capsys)
    assert code == 1 and out.splitlines()[-1].startswith("FAIL (")
    assert "optimal" not in out and not REPR.search(out), out
