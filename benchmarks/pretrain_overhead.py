"""Pretraining overhead: everything except waiting for the model is our cost.

A batch of N demonstrations (default 200) runs against the fake OpenAI-compatible server,
which answers every call after a fixed latency. With C concurrent calls, the batch cannot be
faster than (sum of latencies) / C; we print the measured wall-clock time against that bound as
a ratio (target <= 1.3), and our own CPU time per demonstration (this process plus the planner
subprocesses; target <= 2 s with K = 5, L = 5).

Each demonstration has 3 keyframes, so it makes 5 calls when it passes in round 1 (2 proposals,
revision, test problems, verification) and solves K = 5 test problems with Fast Downward.

    python benchmarks/pretrain_overhead.py [--items 200] [--latency 1.0] [--concurrency 8]
"""

from __future__ import annotations

import argparse
import json
import resource
import tempfile
import time
from pathlib import Path

from PIL import Image

from unidomain.pretrain.batch import pretrain_batch
from unidomain.pretrain.config import PretrainConfig
from unidomain.testing.fakeserver import client_for, fake_openai_server

PROPOSAL = """Here is the action for this step:
```pddl
(:types robot item)
(:predicates (on_table ?o - item) (on_rack ?o - item) (holding ?r - robot ?o - item)
             (hand_free ?r - robot))
(:action pick_up :parameters (?r - robot ?o - item)
  :precondition (and (on_table ?o) (hand_free?r))
  :effect (and (holding?r ?o) (not (on_table ?o)) (not (hand_free ?r))))
```"""

DOMAIN = """Revised domain:
```pddl
(define (domain kitchen)
  (:types robot item)
  (:predicates (on_table ?o - item) (on_rack ?o - item) (holding ?r - robot ?o - item)
               (hand_free ?r - robot))
  (:action pick_up :parameters (?r - robot ?o - item)
    :precondition (and (on_table ?o) (hand_free?r))
    :effect (and (holding ?r ?o) (not (on_table ?o)) (not (hand_free ?r))))
  (:action place_on_rack :parameters (?r - robot ?o - item)
    :precondition (and (holding ?r ?o))
    :effect (and (on_rack ?o) (hand_free ?r) (not (holding ?r ?o)))))
```"""


def _problem(n: int, items: list[str]) -> str:
    goal = " ".join(f"(on_rack {i})" for i in items)
    init = " ".join(f"(on_table {i})" for i in items)
    return (
        f"```pddl\n(define (problem test_{n}) (:domain kitchen)\n"
        f"  (:objects r1 - robot {' '.join(items)} - item)\n"
        f"  (:init (hand_free r1) {init})\n  (:goal (and {goal})))\n```"
    )


TESTS = "Five tests, easy to hard:\n\n" + "\n\n".join(
    _problem(n, [f"o{i}" for i in range(n)]) for n in range(1, 6)
)
VERDICT = '```json\n{"valid": true, "violations": []}\n```'


def _manifest(root: Path, items: int) -> Path:
    frames = root / "keyframes"
    frames.mkdir(parents=True)
    for i in range(3):
        Image.new("RGB", (64, 64), (60 * i, 100, 200 - 50 * i)).save(frames / f"{i:06d}.png")
    rows = [
        {"id": f"demo_{k:04d}", "instruction": f"Put object {k} on the rack.", "path": "keyframes"}
        for k in range(items)
    ]
    path = root / "manifest.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return path


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def main() -> None:
    """Run the batch and print the ratio and our CPU time per demonstration."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--items", type=int, default=200)
    parser.add_argument("--latency", type=float, default=1.0, help="seconds per model call")
    parser.add_argument("--concurrency", type=int, default=8, help="LLM calls at once")
    parser.add_argument("--workers", type=int, default=0, help="items at once (0: 2 x C)")
    parser.add_argument("--tests", type=int, default=5)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    workers = args.workers or 2 * args.concurrency
    config = PretrainConfig(rounds=args.rounds, tests=args.tests, planner_time_s=5.0)
    with tempfile.TemporaryDirectory() as tmp, fake_openai_server(latency_s=args.latency) as srv:
        root = Path(tmp)
        srv.add(PROPOSAL, stage="proposal", repeat_last=True)
        srv.add(DOMAIN, stage="revision", repeat_last=True)
        srv.add(TESTS, stage="test_problems", repeat_last=True)
        srv.add(VERDICT, stage="verification", repeat_last=True)
        client = client_for(srv, root / "cache", max_concurrency=args.concurrency, timeout=60.0)
        manifest = _manifest(root, args.items)
        cpu0, wall0 = _cpu(), time.perf_counter()
        summary = pretrain_batch(manifest, root / "out", config, client, workers=workers)
        wall = time.perf_counter() - wall0
        cpu = _cpu() - cpu0
        calls = len(srv.chat_requests)
        peak = srv.max_in_flight
        client.close()
    bound = calls * args.latency / args.concurrency
    print(
        f"demonstrations: {args.items} (passed {summary.passed}), model calls: {calls}, "
        f"latency {args.latency:.2f} s, concurrency {args.concurrency} (peak in flight {peak}), "
        f"workers {workers}"
    )
    print(f"total time           {wall:8.2f} s")
    print(f"latency sum / C      {bound:8.2f} s")
    print(f"ratio                {wall / bound:8.3f}   (target <= 1.3)")
    print(f"our CPU per demo     {cpu / args.items:8.3f} s (this process + planner subprocesses)")


if __name__ == "__main__":
    main()
