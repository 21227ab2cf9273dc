"""Fault tests of batch executors: a worker killed, the driver killed, SIGTERM to the driver.

Each run counts outputs: every item exactly once in the status ledger, and the item folders
byte-identical to a run with no fault (timings and cache use in traces aside). The local
pool always; Ray when it is installed (a local cluster of 2 CPUs).
"""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

import pytest
from exec_testutil import (
    ITEMS,
    TESTS,
    cli,
    env_for,
    finished,
    kill,
    make_manifest,
    outputs,
    pool_workers,
    script,
    start,
    status_counts,
    wait_for,
)

from unidomain.executors import ExecutorOptions
from unidomain.pretrain.batch import pretrain_batch
from unidomain.pretrain.config import PretrainConfig
from unidomain.status import load_status
from unidomain.testing.fakeserver import FakeOpenAIServer, client_for

CONFIG = PretrainConfig(tests=TESTS, planner_time_s=5.0)
LATENCY = 0.25  # seconds per model call: an item takes a few seconds


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, bytes], int]:
    """The outputs of a run with no fault, one item at a time, and the requests it made."""
    tmp = tmp_path_factory.mktemp("reference")
    manifest = make_manifest(tmp)
    with FakeOpenAIServer() as server:
        script(server)
        summary = pretrain_batch(manifest, tmp / "out", CONFIG, client_for(server, tmp / "cache"))
        requests = len(server.chat_requests)
    assert summary.passed == ITEMS
    return outputs(tmp / "out"), requests


@pytest.fixture(scope="module")
def ray_address() -> object:
    """A local Ray cluster of 2 CPUs for this module; its address."""
    ray = pytest.importorskip("ray", reason="Ray is not installed (pip install 'unidomain[ray]')")
    from unidomain.executors.ray_executor import LOCAL_INSTANCE

    if not ray.is_initialized():
        ray.init(num_cpus=2, log_to_driver=False, **LOCAL_INSTANCE)
    yield ray.get_runtime_context().gcs_address
    ray.shutdown()


def _executor(kind: str, address: str | None) -> ExecutorOptions:
    return ExecutorOptions(name=kind, workers=2, address=address)


def _ray_workers() -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                cmdline = (entry / "cmdline").read_bytes()
            except OSError:
                continue
            if cmdline.startswith(b"ray::ItemWorker"):
                found.append(int(entry.name))
    return found


def _check_complete(out: Path, reference: tuple[dict[str, bytes], int]) -> None:
    assert status_counts(out) == {f"d{i}": 1 for i in range(ITEMS)}  # every item exactly once
    assert outputs(out) == reference[0]  # byte-identical to the run with no fault


@pytest.mark.parametrize("kind", ["local", "ray"])
def test_a_worker_killed_mid_item_is_retried_without_duplicates(
    tmp_path: Path,
    kind: str,
    reference: tuple[dict[str, bytes], int],
    request: pytest.FixtureRequest,
) -> None:
    address = request.getfixturevalue("ray_address") if kind == "ray" else None
    manifest = make_manifest(tmp_path)
    out = tmp_path / "out"
    killed: list[int] = []
    with FakeOpenAIServer(latency_s=LATENCY) as server:
        script(server)

        def killer() -> None:
            wait_for(lambda: len(server.chat_requests) >= 3)  # items are under way
            pids = pool_workers(os.getpid()) if kind == "local" else _ray_workers()
            killed.extend(pids[:1])
            kill(killed)

        thread = threading.Thread(target=killer, daemon=True)
        thread.start()
        client = client_for(server, tmp_path / "cache")
        summary = pretrain_batch(
            manifest,
            out,
            CONFIG,
            client,
            executor=_executor(kind, address),  # type: ignore[arg-type]
        )
        thread.join(timeout=5)
        requests = len(server.chat_requests)
    assert killed, "no worker was found to kill"
    assert summary.passed == ITEMS and summary.errors == 0
    _check_complete(out, reference)
    # The killed item's answered calls come from the cache: at most the calls in flight at
    # the kill are paid twice.
    assert requests <= reference[1] + 2
    assert client.ledger.totals()["calls"] >= summary.llm_calls  # every worker's calls counted


@pytest.mark.parametrize("kind", ["local", "ray"])
def test_the_driver_killed_mid_run_resumes_with_none_lost_and_none_redone(
    tmp_path: Path,
    kind: str,
    reference: tuple[dict[str, bytes], int],
    request: pytest.FixtureRequest,
) -> None:
    address = request.getfixturevalue("ray_address") if kind == "ray" else None
    manifest = make_manifest(tmp_path)
    out = tmp_path / "out"
    extra = ["--workers", "2", "--executor", kind] + (["--address", address] if address else [])
    with FakeOpenAIServer(latency_s=LATENCY) as server:
        script(server)
        proc = start(cli(manifest, out, *extra), env_for(server, tmp_path))
        wait_for(lambda: finished(out) >= 1 or proc.poll() is not None)
        assert proc.poll() is None, proc.communicate()[1]
        os.kill(proc.pid, signal.SIGKILL)
        proc.communicate(timeout=30)
        before = load_status(out / "status.jsonl")
        assert 1 <= len(before) < ITEMS
        time.sleep(1.0)
        assert len(load_status(out / "status.jsonl")) == len(before)  # no orphan goes on
        summary = pretrain_batch(
            manifest,
            out,
            CONFIG,
            client_for(server, tmp_path / "cache"),
            executor=_executor(kind, address),  # type: ignore[arg-type]
        )
    assert summary.skipped == len(before) and summary.passed == ITEMS
    _check_complete(out, reference)


@pytest.mark.parametrize("kind", ["local", "ray"])
def test_sigterm_stops_the_driver_within_seconds_and_keeps_what_finished(
    tmp_path: Path,
    kind: str,
    reference: tuple[dict[str, bytes], int],
    request: pytest.FixtureRequest,
) -> None:
    address = request.getfixturevalue("ray_address") if kind == "ray" else None
    manifest = make_manifest(tmp_path)
    out = tmp_path / "out"
    extra = ["--workers", "2", "--executor", kind] + (["--address", address] if address else [])
    with FakeOpenAIServer(latency_s=LATENCY) as server:
        script(server)
        proc = start(cli(manifest, out, *extra), env_for(server, tmp_path))
        wait_for(lambda: finished(out) >= 1 or proc.poll() is not None)
        assert proc.poll() is None, proc.communicate()[1]
        asked = len(server.chat_requests)
        signalled = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=30)
        elapsed = time.monotonic() - signalled
        time.sleep(LATENCY * 2)
        after = len(server.chat_requests) - asked
        assert proc.returncode == 143, err
        assert "interrupted by SIGTERM" in err and "Traceback" not in err
        assert elapsed <= 5.0
        assert after <= 2  # at most one request per item in flight
        recorded = load_status(out / "status.jsonl")
        assert 1 <= len(recorded) < ITEMS
        for record in recorded.values():
            assert (out / record["folder"] / "result.json").is_file()
        summary = pretrain_batch(
            manifest,
            out,
            CONFIG,
            client_for(server, tmp_path / "cache"),
            executor=_executor(kind, address),  # type: ignore[arg-type]
        )
    assert summary.skipped == len(recorded) and summary.passed == ITEMS
    _check_complete(out, reference)


class _Niceness:
    """A work unit that reports the scheduling priority of the process it runs in."""

    io_bound = False

    def __call__(self, _item: int, _context: object) -> int:
        return os.nice(0)


def test_ray_workers_run_at_the_drivers_priority(request: pytest.FixtureRequest) -> None:
    # Ray's default (nice 15) would starve them beside any busy process, where the local
    # pool's workers keep the user's priority.
    address = request.getfixturevalue("ray_address")
    import sys

    from ray import cloudpickle

    from unidomain.executors import Done, make_executor

    cloudpickle.register_pickle_by_value(sys.modules[__name__])  # workers cannot import tests

    seen: list[int] = []
    executor = make_executor(ExecutorOptions("ray", workers=2, address=address))
    try:

        def done(d: Done[int, int]) -> None:
            assert d.error is None, d.error
            assert d.result is not None
            seen.append(d.result)

        executor.run(_Niceness(), range(4), done)
    finally:
        executor.close()
    assert seen == [os.nice(0)] * 4
