"""Turn the grounding runs of benchmarks/real_model.py into replay fixtures for the tests.

Reads a run's work folder (`runs/<domain>/<form>/<task>/`: each call's answer file and
summary.json) and writes tests/fixtures/real-runs/<name>.json: per task and answer form, the
model's answers by prompt id, the status the run ended with, its calls and whether its problem
is equivalent to the gold one. tests/online/test_recorded_llmp_runs.py replays them. Runs that
needed a continuation, were cut off or ended in a planner failure (a time limit, which a
loaded machine may not reproduce) are left out.

    python benchmarks/real_model_fixtures.py WORK DOMAIN MODEL OUT.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from unidomain.bench.grounding_accuracy import compare_problems
from unidomain.pddl import read_domain, read_problem

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "llm-plus-p" / "domains"


def runs(work: Path, domain: str) -> list[dict[str, object]]:
    """Every usable run of `domain` under `work`, sorted by form and task."""
    out: list[dict[str, object]] = []
    gold_domain = read_domain(DATA / domain / "domain.pddl")
    for folder in sorted((work / "runs" / domain).glob("*/p*")):
        if not (folder / "summary.json").is_file():
            continue  # cut off before it ended
        summary = json.loads((folder / "summary.json").read_text())
        passes = summary["passes"]
        if summary["status"] == "planner_failed" or any(
            p.get("finish_reason") != "stop" for p in passes
        ):
            continue
        answers = {p["prompt_id"]: (folder / f"{p['pass']}.answer.txt").read_text() for p in passes}
        equivalent = False
        if (folder / "problem.pddl").is_file() and summary["status"] != "invalid_problem":
            gold = read_problem(DATA / domain / f"{folder.name}.pddl")
            problem = read_problem(folder / "problem.pddl")
            equivalent = compare_problems(gold_domain, problem, gold).equivalent
        out.append(
            {
                "task": folder.name,
                "form": folder.parent.name,
                "answers": answers,
                "status": summary["status"],
                "llm_calls": len(passes),
                "equivalent": equivalent,
            }
        )
    return out


def main() -> None:
    """Write the fixture file."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("work", type=Path)
    ap.add_argument("domain")
    ap.add_argument("model")
    ap.add_argument("out", type=Path)
    ap.add_argument("--note", default="")
    args = ap.parse_args()
    data = {
        "domain": args.domain,
        "model": args.model,
        "note": args.note,
        "runs": runs(args.work, args.domain),
        "source": "llm-plus-p",
    }
    args.out.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    print(f"{args.out}: {len(data['runs'])} runs")


if __name__ == "__main__":
    main()
