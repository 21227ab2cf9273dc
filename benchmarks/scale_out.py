"""Scale-out: the local pool against Ray on this machine, and a simulated 12,393-item run.

Prints, measured side by side in one run:
1. keyframes of N short synthetic videos through the local pool and through Ray (2 workers
   each): Ray's throughput / the pool's (target >= 0.9);
2. the LLM cache: one lookup + store through the SQLite file directly and through the
   cache actor (why the actor is affordable);
3. a simulated pretraining run of 12,393 demonstrations on Ray against the fake server
   (a separate process) at a fixed per-call latency, with a cluster-wide limit of 64
   concurrent calls: total time / (sum of latencies / 64) (target <= 1.2), peak driver
   memory (target < 500 MB), and the calls made against the calls needed (target equal).

    python benchmarks/scale_out.py [--videos 200] [--items 12393] [--calls 1] [--latency 1.5]
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from unidomain.executors import Done, ExecutorOptions, WorkerContext, make_executor
from unidomain.executors.llm import item_calls, worker_client
from unidomain.keyframes.batch import run_batch
from unidomain.keyframes.config import KeyframeConfig
from unidomain.keyframes.sources import discover
from unidomain.keyframes.synthetic import random_scene, write_video
from unidomain.llm.config import LLMConfig
from unidomain.llm.ledger import Ledger
from unidomain.status import append_status, load_status

STAGES = ("proposal", "revision", "test_problems", "verification", "refinement")


def _videos(folder: Path, count: int) -> None:
    rng = np.random.default_rng(7)
    for i in range(count):
        write_video(random_scene(rng, 48, width=128, height=96), folder / f"v{i:04d}.mp4")


def keyframes_ratio(tmp: Path, count: int) -> None:
    """Pool vs Ray on the same videos and the same 2 workers."""
    videos = tmp / "videos"
    started = time.monotonic()
    _videos(videos, count)
    print(f"{count} synthetic videos written in {time.monotonic() - started:.1f} s")
    config = KeyframeConfig(plot=False, decode_threads=1)
    seconds = {}
    for kind in ("local", "ray"):
        items = discover([videos], decode_threads=1)
        out = tmp / f"kf-{kind}"
        started = time.monotonic()
        results = run_batch(items, out, config, executor=ExecutorOptions(kind, workers=2))
        seconds[kind] = time.monotonic() - started
        done = sum(r.status.value == "done" for r in results)
        print(
            f"keyframes, {kind:5}: {done}/{count} done in {seconds[kind]:.2f} s "
            f"({count / seconds[kind]:.1f} videos/s)"
        )
    print(
        f"keyframes: Ray throughput / pool throughput = {seconds['local'] / seconds['ray']:.3f}"
        " (target >= 0.9)"
    )


def cache_costs(tmp: Path) -> None:
    """Per-call cost of the shared LLM cache: the SQLite file vs the cache actor."""
    import ray

    from unidomain.executors.ray_executor import CacheHost, RemoteCache
    from unidomain.llm.cache import CachedAnswer, ResponseCache
    from unidomain.llm.config import CacheMode

    n = 500
    answer = CachedAnswer("(define (domain d))", "stop", "m", 10, 10, 0.1)
    direct = ResponseCache(tmp / "direct.sqlite")
    started = time.monotonic()
    for i in range(n):
        direct.get(f"k{i}")
        direct.put(f"k{i}", answer, stage="s", prompt_id="p", request_summary={})
    file_ms = (time.monotonic() - started) / n * 1000
    direct.close()
    actor = ray.remote(num_cpus=0)(CacheHost).remote(str(tmp / "actor.sqlite"), "read-write")

    @ray.remote(num_cpus=0)
    def through_actor(handle: Any) -> float:
        cache = RemoteCache(handle, "actor.sqlite", CacheMode.READ_WRITE)
        t = time.monotonic()
        for i in range(n):
            cache.get(f"k{i}")
            cache.put(f"k{i}", answer, stage="s", prompt_id="p", request_summary={})
        return (time.monotonic() - t) / n * 1000

    actor_ms = ray.get(through_actor.remote(actor))
    ray.kill(actor)
    print(
        f"LLM cache, lookup + store per call: SQLite file {file_ms:.2f} ms, "
        f"cache actor {actor_ms:.2f} ms"
    )


@dataclass(frozen=True)
class SimulatedItem:
    """One demonstration's model calls (no planner): what the budget and the driver see."""

    out: Path
    llm_config: LLMConfig
    calls: int
    io_bound = True

    def __call__(self, row: dict[str, Any], context: WorkerContext) -> dict[str, Any]:
        client = worker_client(context, self.llm_config)
        assert client is not None
        with item_calls(client) as records:
            for n in range(self.calls):
                stage = STAGES[n % len(STAGES)]
                client.complete(
                    f"{row['instruction']} (call {n})", stage=stage, prompt_id=f"{row['id']}/{n}"
                )
        append_status(self.out / "status.jsonl", {"id": row["id"], "status": "passed"})
        return {"calls": records}


def _rows(manifest: Path, finished: set[str]) -> Iterator[dict[str, Any]]:
    """The manifest read lazily, finished items skipped."""
    with manifest.open(encoding="utf-8") as fh:
        for line in fh:
            row = json.loads(line)
            if row["id"] not in finished:
                yield row


def simulated_pretraining(tmp: Path, items: int, calls: int, latency: float) -> None:
    """12,393 demonstrations on Ray, 64 calls at once cluster-wide, fixed latency."""
    manifest = tmp / "sim.jsonl"
    with manifest.open("w", encoding="utf-8") as fh:
        for i in range(items):
            row = {"id": f"demo_{i:05d}", "instruction": f"Do task {i}.", "path": f"d{i}"}
            fh.write(json.dumps(row) + "\n")
    server = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "unidomain.testing.fakeserver",
            "--reply",
            "ok",
            "--latency",
            str(latency),
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert server.stdout is not None
        base_url = server.stdout.readline().strip()
        out = tmp / "sim-out"
        out.mkdir()
        config = LLMConfig(
            base_url=base_url,
            model="fake-model",
            cache_dir=tmp / "cache",
            max_concurrency=64,
            timeout=60.0,
        )
        ledger = Ledger(None)
        executor = make_executor(ExecutorOptions("ray", workers=96, max_concurrency=64))
        work = SimulatedItem(out, config, calls)
        finished = set(load_status(out / "status.jsonl"))
        done_count = [0]

        def on_done(d: Done[dict[str, Any], dict[str, Any]]) -> None:
            if d.error is not None:
                raise d.error
            assert d.result is not None
            ledger.add(d.result["calls"])
            done_count[0] += 1

        started = time.monotonic()
        try:
            executor.run(work, _rows(manifest, finished), on_done)
            stats = executor.budget.stats()  # type: ignore[attr-defined]
        finally:
            executor.close()
        total = time.monotonic() - started
    finally:
        server.terminate()
        server.wait()
    needed = items * calls
    made = ledger.totals()["requests"]
    ideal = needed * latency / 64
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(
        f"simulated pretraining: {done_count[0]} demonstrations, {made} calls in {total:.1f} s"
        f" at {latency} s per call; most calls at once: {stats['max_in_use']} (limit 64)"
    )
    print(
        f"simulated pretraining: total time / (sum of latencies / 64) = {total / ideal:.3f}"
        " (target <= 1.2)"
    )
    print(f"simulated pretraining: peak driver memory {peak_mb:.0f} MB (target < 500 MB)")
    print(
        f"simulated pretraining: calls made {made}, calls needed {needed}"
        f" ({'equal' if made == needed else 'NOT equal'})"
    )


def main() -> None:
    """Run the three measurements."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--videos", type=int, default=200)
    parser.add_argument("--items", type=int, default=12393)
    parser.add_argument("--calls", type=int, default=1, help="model calls per demonstration")
    parser.add_argument("--latency", type=float, default=1.5, help="seconds per model call")
    args = parser.parse_args()
    import ray

    started = time.monotonic()
    from unidomain.executors.ray_executor import LOCAL_INSTANCE

    ray.init(num_cpus=2, log_to_driver=False, **LOCAL_INSTANCE)
    print(f"local Ray cluster of 2 CPUs started in {time.monotonic() - started:.1f} s")
    try:
        with tempfile.TemporaryDirectory(prefix="scale-out-") as tmp:
            root = Path(tmp)
            if args.videos:
                keyframes_ratio(root, args.videos)
                cache_costs(root)
            if args.items:
                simulated_pretraining(root, args.items, args.calls, args.latency)
    finally:
        ray.shutdown()


if __name__ == "__main__":
    main()
