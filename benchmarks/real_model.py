"""A real model through unidomain: free text against constrained (JSON under a schema) answers.

Not run in CI: it needs an OpenAI-compatible server. Rows, each with both answer forms side by
side (free = a (define (problem ...)) form read leniently; constrained = the JSON object under
the domain's schema, passed the way the endpoint accepts it, found by the probe):

  grounding LLM+P  the even-numbered natural-language tasks p02..p20 of blocksworld, grippers
                   and storage (../shared/data/llm-plus-p), one pass on the given domain, up to
                   one repair call: share well-formed, valid against the domain, equivalent to
                   the gold problem up to renaming (bench.grounding_accuracy), solved (a plan
                   for the problem written), and gold-plan (that plan also solves the gold
                   problem);
  grounding ViLaIn the ViLaIn tasks (../shared/data/vilain-prodg), scene from the annotations
                   as text (object names, phrases and boxes);
  end to end       the shipped suite with LLM grounding, 2 tasks per class: SR, SPL, calls/task;
  pretraining      the shipped demonstrations (pretrain_batch): pass rate, rounds, failures.

Every call goes through the LLM cache (--cache), so a run cut off resumes where it stopped.
Model, server, settings and wall time are printed with the table.

    python benchmarks/real_model.py --base-url http://127.0.0.1:8088/v1 [--model M] [--limit N]
        [--only llmp-blocksworld,llmp-grippers,llmp-storage,vilain,e2e,pretrain]
        [--forms pddl,json,stated] [--per-class N] [--json]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from unidomain.bench.evaluate import evaluate_text
from unidomain.bench.grounding_accuracy import compare_problems
from unidomain.bench.suite import read_suite
from unidomain.domains import write_domain_folder
from unidomain.errors import PDDLError
from unidomain.llm.client import LLMClient
from unidomain.llm.config import CacheMode, LLMConfig
from unidomain.llm.errors import ReplayMissError
from unidomain.online.pipeline import PlanConfig, TaskInput, TaskStatus, plan_task
from unidomain.pddl import read_domain, read_problem
from unidomain.pddl.reader import parse_problem
from unidomain.pddl.simulate import parse_plan, validate_plan

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data"
LLMP = DATA / "llm-plus-p" / "domains"
VILAIN = DATA / "vilain-prodg" / "data"
SUITE = ROOT / "data" / "bench"
META = ROOT / "data" / "meta"
FORMS = ["pddl", "json"]  # free text, constrained (--forms adds stated)
FORM_LABEL = {"pddl": "free", "json": "constrained", "stated": "by statement"}
SECTIONS = ("llmp-blocksworld", "llmp-grippers", "llmp-storage", "vilain", "e2e", "pretrain")


@dataclass
class Row:
    """One table row: a group of tasks under one answer form."""

    group: str
    form: str
    n: int = 0
    well_formed: int = 0
    valid: int = 0
    equivalent: int = 0
    solved: int = 0
    gold_plans: int = 0  # grounding: a plan found, and it solves the gold problem too
    spl: float = 0.0
    calls: int = 0
    seconds: float = 0.0
    notes: list[str] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        """The row as numbers."""
        return {
            "group": self.group,
            "form": FORM_LABEL[self.form],
            "n": self.n,
            "well_formed": self.well_formed,
            "valid": self.valid,
            "equivalent": self.equivalent,
            "solved": self.solved,
            "gold_plans": self.gold_plans,
            "spl": round(self.spl, 3),
            "calls": self.calls,
            "seconds": round(self.seconds, 1),
        }


def _share(k: int, n: int) -> str:
    return f"{k}/{n} ({100 * k / n:.0f}%)" if n else "-"


def _domain_folder(domain_pddl: Path, work: Path) -> Path:
    folder = work / "domains" / domain_pddl.parent.name
    if not (folder / "domain.pddl").is_file():
        write_domain_folder(folder, read_domain(domain_pddl))
    return folder


def _final_problem(out: Path) -> Any:
    """The problem the run ended with (the solved one, else the last answer's)."""
    for name in ("problem.pddl", "problem_repair.pddl", "problem_pass1.pddl"):
        path = out / name
        if path.is_file():
            res = parse_problem(path.read_text(), str(path), lenient=True)
            return res.model
    return None


def ground_one(
    client: LLMClient,
    folder: Path,
    instruction: str,
    scene: str | None,
    gold: Path,
    task_id: str,
    form: str,
    out: Path,
    row: Row,
) -> None:
    """Ground one task in one form and score it against the gold problem."""
    config = PlanConfig(two_pass=False, max_repairs=1, answer_format=form, time_limit_s=60.0)
    started = time.monotonic()
    result = plan_task(
        TaskInput(folder, instruction, scene_text=scene, task_id=task_id),
        config,
        client=client,
        out_dir=out,
    )
    row.seconds += time.monotonic() - started
    row.n += 1
    row.calls += result.llm_calls
    first = result.passes[-1] if result.passes else {}
    reading = [e for e in first.get("errors", []) if "[syntax]" in e or "[json-" in e]
    parsed = bool(first.get("parsed")) and not reading
    row.well_formed += parsed
    valid = result.status is not TaskStatus.INVALID_PROBLEM
    row.valid += valid
    row.solved += result.status.solved
    if result.status.solved:
        plan = parse_plan("\n".join(result.plan) + "\n", "plan")
        gold_domain = read_domain(folder / "domain.pddl")
        row.gold_plans += validate_plan(gold_domain, read_problem(gold), plan).valid
    problem = _final_problem(out) if valid else None
    if problem is not None:
        match = compare_problems(read_domain(folder / "domain.pddl"), problem, read_problem(gold))
        row.equivalent += match.equivalent


class _Misses:
    """Under --replay, a request never recorded ends one form's tasks, not the section: the
    other forms still replay, and the first miss is raised when the section ends."""

    def __init__(self) -> None:
        self.first: ReplayMissError | None = None

    @contextmanager
    def form(self) -> Iterator[None]:
        """Run one form's tasks; a replay miss ends them."""
        try:
            yield
        except ReplayMissError as exc:
            self.first = self.first or exc

    def close(self) -> None:
        """Raise the first miss, if any."""
        if self.first is not None:
            raise self.first


def run_llmp(
    client: LLMClient, domain: str, limit: int | None, work: Path, table: list[Row]
) -> None:
    """Grounding rows on LLM+P's natural-language tasks of `domain`."""
    base = LLMP / domain
    folder = _domain_folder(base / "domain.pddl", work)
    rows = {f: Row(f"grounding LLM+P {domain}", f) for f in FORMS}
    table += rows.values()
    tasks = [f"p{k:02d}" for k in range(2, 21, 2)][:limit]
    # One form after the other: consecutive prompts then share the domain's listing, which a
    # server such as llama.cpp reuses instead of reading it again (a run cut off resumes
    # through the cache).
    misses = _Misses()
    for form in FORMS:
        with misses.form():
            for tid in tasks:
                text = (base / f"{tid}.nl").read_text().strip()
                out = work / "runs" / domain / form / tid
                gold = base / f"{tid}.pddl"
                ground_one(client, folder, text, None, gold, tid, form, out, rows[form])
                _progress(rows[form], tid)
    misses.close()


def _vilain_scene(boxes: Path) -> str:
    data = json.loads(boxes.read_text())
    lines = ["Objects seen (name: what it looks like, box x1 y1 x2 y2 in pixels, y grows down):"]
    for name, info in sorted(data.items()):
        box = " ".join(f"{v:.0f}" for v in info.get("bbox", []))
        lines.append(f"- {name}: {info.get('phrase', '')}, box {box}")
    return "\n".join(lines)


def run_vilain(client: LLMClient, limit: int | None, work: Path, table: list[Row]) -> None:
    """Grounding rows on ViLaIn's tasks, the scene from the annotations as text."""
    rows = {f: Row("grounding ViLaIn (scene as text)", f) for f in FORMS}
    table += rows.values()
    misses = _Misses()
    for domain in sorted(p.name for p in VILAIN.iterdir() if (p / "domain.pddl").is_file()):
        base = VILAIN / domain
        folder = _domain_folder(base / "domain.pddl", work)
        names = sorted(
            (p.stem for p in (base / "problems").glob("problem*.pddl")),
            key=lambda s: int(s.removeprefix("problem")),
        )[:limit]
        for form in FORMS:
            with misses.form():
                for name in names:
                    instruction = (base / "instructions" / f"{name}.txt").read_text().strip()
                    scene = _vilain_scene(base / "annotated_bboxes" / f"{name}.json")
                    out = work / "runs" / f"vilain-{domain}" / form / name
                    gold = base / "problems" / f"{name}.pddl"
                    tid = f"{domain}-{name}"
                    row = rows[form]
                    ground_one(client, folder, instruction, scene, gold, tid, form, out, row)
                    _progress(row, tid)
    misses.close()


def run_e2e(client: LLMClient, per_class: int, work: Path, table: list[Row]) -> None:
    """End to end on the shipped suite with LLM grounding (scene as text): SR, SPL, calls."""
    tasks = read_suite(SUITE)
    chosen: list[Any] = []
    for cls in sorted({t.cls for t in tasks}):
        chosen += [t for t in tasks if t.cls == cls][:per_class]
    rows = {f: Row(f"end to end, {len(chosen)} tasks", f) for f in FORMS}
    table += rows.values()
    try:
        _e2e_tasks(client, chosen, work, rows)
    finally:
        for row in rows.values():
            row.spl = row.spl / row.n if row.n else 0.0


def _e2e_tasks(client: LLMClient, chosen: list[Any], work: Path, rows: dict[str, Row]) -> None:
    misses = _Misses()
    for form in FORMS:
        with misses.form():
            _e2e_form(client, chosen, work, rows[form], form)
    misses.close()


def _e2e_form(client: LLMClient, chosen: list[Any], work: Path, row: Row, form: str) -> None:
    for task in chosen:
        scene_file = task.path / "scene.txt"
        scene = scene_file.read_text() if scene_file.is_file() else None
        started = time.monotonic()
        result = plan_task(
            TaskInput(META, task.instruction, scene_text=scene, task_id=task.id),
            PlanConfig(max_repairs=2, answer_format=form, time_limit_s=60.0),
            client=client,
            out_dir=work / "runs" / "e2e" / form / task.id,
        )
        row.seconds += time.monotonic() - started
        row.n += 1
        row.calls += result.llm_calls
        row.valid += result.status is not TaskStatus.INVALID_PROBLEM
        if result.status.solved:
            ev = evaluate_text(task, "\n".join(result.plan) + "\n", _meta_folder())
            if ev.success and ev.cost:
                row.solved += 1
                row.spl += task.optimal_cost / max(ev.cost, task.optimal_cost)
                row.notes.append(f"{task.cls}:{task.id}")
        _progress(row, task.id)


_META_FOLDER: Any = None


def _meta_folder() -> Any:
    global _META_FOLDER
    if _META_FOLDER is None:
        from unidomain.domains import read_domain_folder

        _META_FOLDER = read_domain_folder(META)
    return _META_FOLDER


def run_pretrain(client: LLMClient, limit: int | None, work: Path) -> list[Row]:
    """Pretraining on the shipped demonstrations through the public batch API."""
    from unidomain.pretrain.batch import pretrain_batch
    from unidomain.pretrain.config import PretrainConfig

    manifest = ROOT / "data" / "examples" / "pretrain" / "manifest.jsonl"
    lines = (
        manifest.read_text().splitlines()[:limit] if limit else manifest.read_text().splitlines()
    )
    small = work / "pretrain-manifest.jsonl"
    base = manifest.parent
    items = []
    for line in lines:
        if line.strip():
            item = json.loads(line)
            item["path"] = str((base / item["path"]).resolve())
            items.append(json.dumps(item))
    small.write_text("\n".join(items) + "\n")
    row = Row("pretraining (shipped demonstrations)", "pddl")
    started = time.monotonic()
    summary = pretrain_batch(small, work / "pretrain", PretrainConfig(), client)
    row.seconds = time.monotonic() - started
    row.n, row.solved, row.calls = summary.items, summary.passed, summary.llm_calls
    row.notes.append(f"rounds {summary.rounds}, failures {summary.failure_modes}")
    return [row]


class OutOfTime(Exception):
    """The --deadline passed: no new task is started."""


DEADLINE: list[float] = []


def _check_time() -> None:
    if DEADLINE and time.monotonic() > DEADLINE[0]:
        raise OutOfTime


def _progress(row: Row, tid: str) -> None:
    _check_time()
    print(
        f"  {row.group} [{FORM_LABEL[row.form]}] {tid}: n={row.n} wf={row.well_formed} "
        f"valid={row.valid} eq={row.equivalent} solved={row.solved} calls={row.calls}",
        file=sys.stderr,
        flush=True,
    )


def print_table(rows: list[Row]) -> None:
    """One table: per group, free and constrained side by side."""
    head = (
        f"{'group':40} {'answers':12} {'n':>3} {'well-formed':>13} {'valid':>13} "
        f"{'gold-equiv':>13} {'SR':>12} {'gold-plan':>12} {'SPL':>5} {'calls/task':>10}"
    )
    print(head)
    print("-" * len(head))
    for r in rows:
        per = f"{r.calls / r.n:.2f}" if r.n else "-"
        grounding = r.group.startswith("grounding")
        print(
            f"{r.group:40} {FORM_LABEL[r.form]:12} {r.n:>3} "
            f"{_share(r.well_formed, r.n) if grounding else '-':>13} "
            f"{_share(r.valid, r.n):>13} "
            f"{_share(r.equivalent, r.n) if grounding else '-':>13} "
            f"{_share(r.solved, r.n):>12} "
            f"{_share(r.gold_plans, r.n) if grounding else '-':>12} "
            f"{r.spl if not grounding else 0:>5.2f} {per:>10}"
        )


def _server_info(base_url: str) -> str:
    try:
        with urllib.request.urlopen(base_url.rstrip("/") + "/models", timeout=10) as resp:
            data = json.loads(resp.read())
        return ", ".join(m.get("id", "?") for m in data.get("data", []))
    except (OSError, ValueError) as exc:
        return f"unreachable ({exc})"


def run_sections(
    client: LLMClient, sections: list[str], args: argparse.Namespace, rows: list[Row]
) -> tuple[list[str], str]:
    """Run each section in turn (rows are added as they start); stop at the deadline."""
    done: list[str] = []
    cuts: list[str] = []
    for section in sections:
        try:
            if section.startswith("llmp-"):
                run_llmp(client, section.removeprefix("llmp-"), args.limit, args.work, rows)
            elif section == "vilain":
                run_vilain(client, args.limit, args.work, rows)
            elif section == "e2e":
                run_e2e(client, args.per_class, args.work, rows)
            elif section == "pretrain":
                rows += run_pretrain(client, args.limit, args.work)
            done.append(section)
        except OutOfTime:
            return done, "".join(cuts) + f"cut by --deadline in {section}; "
        except ReplayMissError as exc:  # --replay: the rest of this section was never recorded
            cuts.append(f"{section} ends where the recording ends ({exc.prompt_id}); ")
        except PDDLError as exc:  # a benchmark input we cannot read: say so, run the rest
            cuts.append(f"{section} not run: {str(exc).splitlines()[0]}; ")
    return done, "".join(cuts)


def main(argv: list[str] | None = None) -> int:
    """Run the sections asked for and print the table."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--base-url", required=True)
    ap.add_argument("--model", default=None, help="model id (default: the server's first)")
    ap.add_argument("--limit", type=int, default=None, help="tasks per group at most")
    ap.add_argument("--only", default=",".join(SECTIONS), help="sections, comma separated")
    ap.add_argument("--per-class", type=int, default=2, help="end-to-end tasks per class")
    ap.add_argument("--cache", type=Path, default=ROOT / "benchmarks" / "out" / "real-model.sqlite")
    ap.add_argument("--work", type=Path, default=ROOT / "benchmarks" / "out" / "real-model")
    ap.add_argument("--max-tokens", type=int, default=1200)
    ap.add_argument("--json", action="store_true", help="also print the rows as JSON")
    ap.add_argument(
        "--forms",
        default=",".join(FORMS),
        help="answer forms, comma separated: pddl (free), json (constrained), stated "
        "(constrained, facts keyed by the task's sentences)",
    )
    ap.add_argument(
        "--deadline", type=float, default=None, help="wall seconds after which no task starts"
    )
    ap.add_argument(
        "--replay",
        action="store_true",
        help="answer only from the cache: a group ends at its first request never recorded",
    )
    args = ap.parse_args(argv)
    sections = [s for s in args.only.split(",") if s]
    forms = [f for f in args.forms.split(",") if f]
    if not forms or set(forms) - set(FORM_LABEL):
        ap.error(f"--forms: use some of {', '.join(FORM_LABEL)}")
    FORMS[:] = forms
    unknown = set(sections) - set(SECTIONS)
    if unknown:
        ap.error(f"unknown sections {sorted(unknown)} (use {', '.join(SECTIONS)})")
    if any(s.startswith("llmp") or s == "vilain" for s in sections) and not DATA.is_dir():
        ap.error(f"{DATA}: third-party data not found")
    listed = _server_info(args.base_url)
    if args.model is None and listed.startswith("unreachable"):
        ap.error(f"{args.base_url}: the model list is {listed}; give --model")
    model = args.model or listed.split(", ")[0]
    config = LLMConfig(
        base_url=args.base_url,
        model=model,
        temperature=0.0,
        max_tokens=args.max_tokens,
        timeout=900.0,
        json_mode="auto",
        max_attempts=2,
        max_concurrency=1,
        vision=False,
        cache_path=args.cache,
        cache_mode=CacheMode.REPLAY if args.replay else CacheMode.READ_WRITE,
    )
    args.work.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    if args.deadline is not None:
        DEADLINE.append(started + args.deadline)
    rows: list[Row] = []
    with LLMClient(config, run_dir=args.work) as client:
        probe = client.probe_structured("grounding")
        print(f"model: {model}\nserver: {args.base_url} (lists: {listed})", flush=True)
        print(f"structured output probe: {json.dumps(probe.to_json(), sort_keys=True)}")
        print(
            f"settings: temperature 0, max_tokens {args.max_tokens}, vision off, "
            f"cache {args.cache}, grounding one pass + 1 repair, e2e two passes + 2 repairs",
            flush=True,
        )
        done, cut = run_sections(client, sections, args, rows)
        requests = sum(r.requests for r in client.ledger.records)
    wall = time.monotonic() - started
    print()
    print_table(rows)
    for r in rows:
        if r.notes:
            print(f"{r.group} [{FORM_LABEL[r.form]}]: {'; '.join(r.notes)}")
    not_run = [s for s in SECTIONS if s not in done]
    print(
        f"wall time {wall:.0f} s, HTTP requests {requests}; {cut}"
        f"not run or not finished: {', '.join(not_run) or '-'}"
    )
    if args.json:
        print(json.dumps([r.to_json() for r in rows], indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
