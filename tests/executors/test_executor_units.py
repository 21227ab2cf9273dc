"""Executors and batches: the shared model budget, errors that stop a batch, resume, ids."""

from __future__ import annotations

import json
import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from exec_testutil import ITEMS, TESTS, make_manifest, script, status_counts

from unidomain.errors import ConfigError
from unidomain.executors import EXECUTORS, ExecutorOptions, make_executor
from unidomain.llm.limits import BudgetLimiter, ModelBudget
from unidomain.pretrain.batch import pretrain_batch
from unidomain.pretrain.config import PretrainConfig
from unidomain.testing.fakeserver import FakeOpenAIServer, client_for
from unidomain.testing.scripted import Reply

CONFIG = PretrainConfig(tests=TESTS, planner_time_s=5.0)


def test_the_registry_lists_both_executors_and_refuses_others() -> None:
    assert list(EXECUTORS) == ["local", "ray"]
    msg = r"--executor: unknown executor 'slurm' \(choose one of: local, ray\)"
    with pytest.raises(Exception, match=msg):
        make_executor(ExecutorOptions(name="slurm"))


def test_a_budget_bounds_concurrency_and_a_pause_holds_everyone() -> None:
    budget = ModelBudget(2)
    limiter = BudgetLimiter(budget, lease_s=30)
    active, peak = [0], [0]
    lock = threading.Lock()

    def call() -> None:
        with limiter.slot():
            with lock:
                active[0] += 1
                peak[0] = max(peak[0], active[0])
            time.sleep(0.05)
            with lock:
                active[0] -= 1

    threads = [threading.Thread(target=call) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert peak[0] == 2 and budget.stats()["calls"] == 8
    budget.pause(0.3)
    started = time.monotonic()
    with limiter.slot():
        assert time.monotonic() - started >= 0.28  # Retry-After of one caller holds the next


def test_a_slot_of_a_dead_caller_comes_back_when_its_lease_ends() -> None:
    budget = ModelBudget(1)
    budget.acquire(lease_s=0.2)  # never released: its holder died
    started = time.monotonic()
    budget.release(budget.acquire(lease_s=5))
    assert 0.15 <= time.monotonic() - started < 2


def test_a_retry_after_pauses_every_worker_of_the_batch(tmp_path: Path) -> None:
    with FakeOpenAIServer() as server:
        server.add(Reply.error(429, retry_after=0.5), "ok", stage="ask")
        server.add("ok", stage="other", repeat_last=True)
        budget = ModelBudget(4)
        limiter = BudgetLimiter(budget)
        first = client_for(server, tmp_path / "c1")
        second = client_for(server, tmp_path / "c2")
        first.limiter = limiter
        second.limiter = limiter
        first.complete("hello", stage="ask")  # 429, Retry-After 0.5, then answered
        paused_at = server.chat_requests[0].at
        second.complete("other", stage="other")
        other = next(r for r in server.chat_requests if r.stage == "other")
    assert other.at - paused_at >= 0.45  # the other client waited for the pause too


def test_the_local_pool_keeps_the_whole_batch_under_one_budget(tmp_path: Path) -> None:
    manifest = make_manifest(tmp_path)
    with FakeOpenAIServer(latency_s=0.2) as server:
        script(server)
        # A long timeout: on a loaded machine a 5 s timeout could fire, and its retry would put
        # a second request in flight while the first is still being answered.
        client = client_for(
            server, tmp_path / "cache", run_dir=tmp_path / "out", max_concurrency=1, timeout=120.0
        )
        summary = pretrain_batch(manifest, tmp_path / "out", CONFIG, client, workers=3)
        assert server.max_in_flight == 1  # three worker processes, one model call at a time
        calls = len(server.chat_requests)
    assert summary.passed == ITEMS
    totals = client.ledger.totals()
    assert totals["calls"] == summary.llm_calls == calls  # every worker's calls, once
    assert totals["tokens_in"] == summary.tokens["input"]
    trace = (tmp_path / "out" / "trace.jsonl").read_text().splitlines()
    assert len(trace) == calls


def test_a_refused_key_stops_the_batch_with_a_configuration_error(tmp_path: Path) -> None:
    manifest = make_manifest(tmp_path)
    with FakeOpenAIServer(api_key="right") as server:
        script(server)
        client = client_for(server, tmp_path / "cache", api_key_env="EXEC_TEST_KEY")
        with pytest.MonkeyPatch.context() as mp:
            mp.setenv("EXEC_TEST_KEY", "wrong")
            with pytest.raises(ConfigError, match="401"):
                pretrain_batch(manifest, tmp_path / "out", CONFIG, client, workers=2)
        assert len(server.chat_requests) <= 2  # at most one per item in flight, then stop
    assert status_counts(tmp_path / "out") == {}  # nothing recorded: a rerun does them all


def test_resume_reruns_items_that_ended_in_error_not_those_that_failed(tmp_path: Path) -> None:
    manifest = make_manifest(tmp_path, 2)
    out = tmp_path / "out"
    with FakeOpenAIServer() as server:
        script(server, 2)
        server.add(Reply.error(500), stage="revision", match="item 0 ", repeat_last=True)
        server.script.rules.insert(0, server.script.rules.pop())  # before item 0's answers
        first = pretrain_batch(
            manifest, out, CONFIG, client_for(server, tmp_path / "c", max_attempts=1)
        )
        assert first.to_json()["status"] == {"d0": "error", "d1": "passed"}
    with FakeOpenAIServer() as server:
        script(server, 2)
        again = pretrain_batch(manifest, out, CONFIG, client_for(server, tmp_path / "c"))
        asked = {(r.prompt_id or "").split("/")[0] for r in server.chat_requests}
    assert again.retried == 1 and again.skipped == 1 and again.passed == 2
    assert asked == {"d0"}
    assert status_counts(out) == {"d0": 2, "d1": 1}


def test_ids_that_are_not_names_stay_distinct_and_keep_the_original(tmp_path: Path) -> None:
    ids = ["演示一", "演示二", "démo", "dèmo", "x" * 300]
    rows = []
    for i, raw in enumerate(ids):
        (tmp_path / f"k{i}" / "keyframes").mkdir(parents=True)
        rows.append({"id": raw, "instruction": f"Put item {i} on the rack.", "path": f"k{i}"})
    from pretrain_testutil import write_keyframes

    for i in range(len(ids)):
        write_keyframes(tmp_path / f"k{i}" / "keyframes")
    manifest = tmp_path / "m.jsonl"
    manifest.write_text("".join(json.dumps(r, ensure_ascii=False) + "\n" for r in rows))
    with FakeOpenAIServer() as server:
        script(server, len(ids))
        summary = pretrain_batch(manifest, tmp_path / "out", CONFIG, client_for(server, tmp_path))
    assert summary.passed == len(ids)
    lines = [json.loads(x) for x in (tmp_path / "out" / "status.jsonl").read_text().splitlines()]
    assert sorted(r["original_id"] for r in lines) == sorted(ids)
    folders = {r["id"] for r in lines}
    assert len(folders) == len(ids) and all(len(f) <= 80 for f in folders)
    for folder in folders:
        assert (tmp_path / "out" / "domains" / folder / "domain.pddl").is_file()


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_an_unreachable_cluster_is_a_configuration_error_before_any_work(tmp_path: Path) -> None:
    pytest.importorskip("ray", reason="Ray is not installed (pip install 'unidomain[ray]')")
    import ray

    if ray.is_initialized():
        pytest.skip("this process already joined a Ray cluster")
    manifest = make_manifest(tmp_path, 1)
    address = f"127.0.0.1:{_closed_port()}"
    started = time.monotonic()
    with FakeOpenAIServer() as server:
        script(server, 1)
        options = ExecutorOptions(name="ray", address=address)
        with pytest.raises(ConfigError, match="cannot reach the Ray cluster"):
            pretrain_batch(
                manifest, tmp_path / "out", CONFIG, client_for(server, tmp_path), executor=options
            )
        assert server.chat_requests == []
    assert time.monotonic() - started < 10
    assert not (tmp_path / "out" / "status.jsonl").exists()


def test_a_pretraining_batch_reads_its_manifest_as_it_goes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import unidomain.pretrain.batch as batch_module

    manifest = make_manifest(tmp_path, 4)
    read: list[str] = []
    read_when_done: list[int] = []
    original = batch_module.iter_items

    def counted(path: Path) -> Iterator[batch_module.ManifestItem]:
        for item in original(path):
            read.append(item.id)
            yield item

    monkeypatch.setattr(batch_module, "iter_items", counted)

    def progress(_label: str, done: int, _total: int) -> None:
        if done:
            read_when_done.append(len(read))

    with FakeOpenAIServer() as server:
        script(server, 4)
        client = client_for(server, tmp_path / "cache")
        summary = pretrain_batch(manifest, tmp_path / "out", CONFIG, client, progress=progress)
    assert summary.passed == 4
    # One checking pass (4 items), then the items one at a time: when the first item is done,
    # the running pass has read only that one.
    assert read[:4] == ["d0", "d1", "d2", "d3"] and len(read) == 8
    assert read_when_done[0] == 5
