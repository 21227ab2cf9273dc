"""Turn a `real_model.py` run's LLM+P grounding answers into a small test fixture.

Reads WORK/runs/<domain>/<form>/<task>/ (the answers the model wrote, `summary.json`) and
writes one JSON file: per task and answer form, the model's answers by prompt id and what the
run made of them (status, well-formed, gold-equivalent). Model answers only; the domains and
gold problems stay in ../shared/data.

    python benchmarks/real_model_fixture.py WORK OUT.json --model M [--domain blocksworld]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from real_model import LLMP, _final_problem
from unidomain.bench.grounding_accuracy import compare_problems
from unidomain.pddl import read_domain, read_problem


def export(work: Path, domain: str, model: str) -> dict[str, object]:
    """The fixture of one domain's runs."""
    runs = []
    dom = read_domain(LLMP / domain / "domain.pddl")
    for form_dir in sorted((work / "runs" / domain).iterdir()):
        for run in sorted(form_dir.iterdir()):
            summary_path = run / "summary.json"
            if not summary_path.is_file():
                continue  # cut off before it finished
            summary = json.loads(summary_path.read_text())
            answers = {
                f"{run.name}/{p.name.removesuffix('.answer.txt')}": p.read_text()
                for p in sorted(run.glob("*.answer.txt"))
            }
            problem = _final_problem(run) if summary["status"] != "invalid_problem" else None
            gold = read_problem(LLMP / domain / f"{run.name}.pddl")
            equivalent = problem is not None and compare_problems(dom, problem, gold).equivalent
            runs.append(
                {
                    "task": run.name,
                    "form": form_dir.name,
                    "answers": answers,
                    "status": summary["status"],
                    "llm_calls": summary["llm_calls"],
                    "equivalent": equivalent,
                }
            )
    return {"model": model, "domain": domain, "source": "llm-plus-p", "runs": runs}


def main(argv: list[str] | None = None) -> int:
    """Write the fixture."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("work", type=Path)
    ap.add_argument("out", type=Path)
    ap.add_argument("--model", required=True)
    ap.add_argument("--domain", default="blocksworld")
    args = ap.parse_args(argv)
    data = export(args.work, args.domain, args.model)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    tmp.replace(args.out)
    print(f"{args.out}: {len(data['runs'])} runs")  # type: ignore[arg-type]
    return 0


if __name__ == "__main__":
    sys.exit(main())
