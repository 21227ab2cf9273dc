"""The Ray executor (`--executor ray`): a batch's items on a Ray cluster, through Ray actors.

Workers are Ray actors (one CPU each; I/O-bound work runs several items per actor in its
threads). Ray restarts an actor that dies and runs its unfinished items again
(`max_restarts`, `max_task_retries`); an item whose actor died every time is `WorkerLost`.

Shared by every worker of the cluster:
- the model budget: one `ModelBudget` in a threaded actor, so the concurrency and rate limit
  and any `Retry-After` pause hold cluster-wide;
- the LLM cache. On a cluster of one machine every worker opens the SQLite file itself
  (WAL mode: safe across processes of one host; a lookup and store costs about 1 ms). On
  several machines one `ResponseCache` lives in an actor pinned to the driver's node: not
  the SQLite file on a shared folder, because WAL needs shared memory on one host and
  SQLite's locks are unreliable on network file systems, so workers elsewhere could corrupt
  or miss entries. The actor costs Ray round trips per call (`benchmarks/scale_out.py`
  prints both: 0.3-0.9 ms for the file, 14-130 ms for the actor on this loaded 2-core
  machine), a
  price paid only where the file cannot be shared.
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import threading
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, TypeVar
from urllib.parse import urlparse

from unidomain.errors import ConfigError
from unidomain.executors.base import (
    MAX_ATTEMPTS,
    Done,
    ExecutorOptions,
    Work,
    WorkerContext,
    WorkerLost,
    split_workers,
)
from unidomain.llm.limits import ModelBudget

ray: Any  # the module, typed loosely: its stubs do not describe actor options
try:
    import ray as _ray
    from ray.exceptions import RayActorError, RayTaskError
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    ray = _ray
except ImportError:  # pragma: no cover - the optional extra is missing
    ray = None

T = TypeVar("T")
R = TypeVar("R")

POLL_S = 0.2
CONNECT_TIMEOUT_S = 5.0
INSTALL_HINT = "Ray is not installed: pip install 'unidomain[ray]'"


# A local instance that `auto` starts (if none runs here). Ray runs its workers at nice 15 by
# default, so on a machine that does anything else they get a few percent of a core; the local
# pool's workers run at the user's priority, and a batch must not slow down 10x for choosing
# Ray (measured: benchmarks/scale_out.py beside a busy process).
LOCAL_INSTANCE: dict[str, Any] = {
    "include_dashboard": False,
    "_system_config": {"worker_niceness": 0},
}


def check_reachable(address: str) -> None:
    """A cluster address that cannot be reached is a configuration error now, before any work
    (Ray itself retries for minutes)."""
    url = urlparse(address if "://" in address else f"tcp://{address}")
    if not url.hostname or url.port is None:
        raise ConfigError(f"--address {address!r}: expected HOST:PORT, ray://HOST:PORT or auto")
    try:
        with socket.create_connection((url.hostname, url.port), timeout=CONNECT_TIMEOUT_S):
            pass
    except OSError as exc:
        raise ConfigError(
            f"--address {address}: cannot reach the Ray cluster ({exc.strerror or exc})"
        ) from None


def connect(address: str | None) -> None:
    """Join the Ray cluster at `address`; `auto` (or none): the one this process already
    joined, the one `ray start` runs on this machine, or a new local instance."""
    if ray is None:
        raise ConfigError(INSTALL_HINT)
    if ray.is_initialized():
        return
    options: dict[str, Any] = {"log_to_driver": False, "configure_logging": False}
    if address and address != "auto":
        check_reachable(address)
        options["address"] = address
    else:
        options.update(LOCAL_INSTANCE)
    # Ray installs its own SIGTERM/SIGINT handlers in the driver; ours stop the batch cleanly.
    handlers = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        ray.init(**options)
    except (ConnectionError, RuntimeError, ValueError) as exc:
        raise ConfigError(f"cannot join the Ray cluster at {address or 'auto'}: {exc}") from None
    finally:
        if threading.current_thread() is threading.main_thread():
            for signum, handler in handlers.items():
                if handler is not None:
                    signal.signal(signum, handler)


class RayBudget:
    """The cluster's ModelBudget actor, with the budget's blocking methods."""

    def __init__(self, actor: Any) -> None:
        self.actor = actor

    def acquire(self, lease_s: float = 900.0) -> int:
        """Wait for a slot (see ModelBudget.acquire)."""
        return int(ray.get(self.actor.acquire.remote(lease_s)))

    def release(self, token: int) -> None:
        """Give a slot back."""
        self.actor.release.remote(token)

    def pause(self, seconds: float) -> None:
        """Pause every worker of the cluster."""
        ray.get(self.actor.pause.remote(seconds))

    def stats(self) -> dict[str, int]:
        """The budget's counters."""
        return dict(ray.get(self.actor.stats.remote()))


class CacheHost:
    """A ResponseCache served by an actor (on the node that holds the cache file)."""

    def __init__(self, path: str, mode: str) -> None:
        from unidomain.llm.cache import ResponseCache
        from unidomain.llm.config import CacheMode

        self.cache = ResponseCache(Path(path), CacheMode(mode))

    def state(self) -> tuple[bool, bool]:
        """(readable, writable)."""
        return self.cache.readable, self.cache.writable

    def get(self, key: str) -> Any:
        """The answer stored for `key`, or None."""
        return self.cache.get(key)

    def put(self, key: str, answer: Any, stage: str, prompt_id: str, summary: Any) -> None:
        """Store an answer."""
        self.cache.put(key, answer, stage=stage, prompt_id=prompt_id, request_summary=summary)


class RemoteCache:
    """What the LLM client needs of a ResponseCache, answered by the cache actor."""

    def __init__(self, actor: Any, path: str, mode: Any) -> None:
        self.actor = actor
        self.path = Path(path)
        self.mode = mode
        self.readable, self.writable = ray.get(actor.state.remote())

    def get(self, key: str) -> Any:
        """The stored answer for `key`, or None."""
        return ray.get(self.actor.get.remote(key)) if self.readable else None

    def put(
        self, key: str, answer: Any, *, stage: str, prompt_id: str, request_summary: Any
    ) -> None:
        """Store an answer (not waited for: the actor runs calls in order, so a later lookup
        of any worker finds it)."""
        if self.writable:
            self.actor.put.remote(key, answer, stage, prompt_id, request_summary)

    def close(self) -> None:
        """Nothing to close here: the actor owns the file."""


class ItemWorker:
    """A Ray actor that runs items; several at once (in threads) for I/O-bound work."""

    def __init__(self, budget: Any, cache: Any, cache_path: str, cache_mode: Any) -> None:
        remote_cache = RemoteCache(cache, cache_path, cache_mode) if cache is not None else None
        shared = RayBudget(budget) if budget is not None else None
        self.context = WorkerContext(budget=shared, cache=remote_cache)

    def run(self, work: Any, item: Any) -> Any:
        """Run one item."""
        return work(item, self.context)

    def pid(self) -> int:
        """This worker's process id (fault tests kill it)."""
        return os.getpid()


class RayExecutor:
    """Ray cluster: `--address HOST:PORT` (or ray://...), or auto (default)."""

    name = "ray"

    def __init__(self, options: ExecutorOptions) -> None:
        connect(options.address)
        self.options = options
        self.cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
        self.workers = max(1, options.workers or self.cpus)
        here = ray.get_runtime_context().get_node_id()
        self._pin_here = NodeAffinitySchedulingStrategy(node_id=here, soft=False)
        self._budget_actor: Any = None
        self._caches: dict[tuple[str, str], Any] = {}
        self.actors: list[Any] = []

    @property
    def budget_actor(self) -> Any:
        """The cluster's model budget (an actor, started when a batch first needs it)."""
        if self._budget_actor is None:
            # Threads: each worker thread blocks in acquire at most once; releases need room.
            self._budget_actor = (
                ray.remote(num_cpus=0, max_concurrency=2 * self.workers + 16)(ModelBudget)
                .options(scheduling_strategy=self._pin_here)
                .remote(self.options.max_concurrency, self.options.rpm)
            )
        return self._budget_actor

    @property
    def budget(self) -> RayBudget:
        """The budget's blocking methods."""
        return RayBudget(self.budget_actor)

    def _cache_actor(self, config: Any) -> tuple[Any, str, Any]:
        if config is None or config.cache_mode.value == "off" or self._one_node():
            return None, "", None  # every worker opens the SQLite file itself
        path = str(Path(config.resolved_cache_path).resolve())
        key = (path, config.cache_mode.value)
        if key not in self._caches:
            self._caches[key] = (
                ray.remote(num_cpus=0, max_concurrency=8)(CacheHost)
                .options(scheduling_strategy=self._pin_here)
                .remote(path, config.cache_mode.value)
            )
        return self._caches[key], path, config.cache_mode

    @staticmethod
    def _one_node() -> bool:
        """Whether every worker runs on this machine (the file is then shared safely)."""
        return sum(1 for node in ray.nodes() if node.get("Alive")) <= 1

    def worker_pids(self) -> list[int]:
        """Process ids of the item workers running now (for fault tests)."""
        return [int(p) for p in ray.get([a.pid.remote() for a in self.actors])]

    def run(
        self,
        work: Work[T, R],
        items: Iterable[T],
        on_done: Callable[[Done[T, R]], None],
        *,
        client: Any = None,
    ) -> None:
        """Run every item on the cluster (see `Executor.run`)."""
        config = getattr(work, "llm_config", None) or (client.config if client else None)
        cache, cache_path, cache_mode = self._cache_actor(config)
        count, threads = split_workers(self.workers, self.cpus, work.io_bound)
        worker_cls = ray.remote(num_cpus=1, max_concurrency=threads, max_restarts=-1)(ItemWorker)
        budget = self.budget_actor if config is not None else None
        self.actors = [
            worker_cls.options(max_task_retries=MAX_ATTEMPTS - 1).remote(
                budget, cache, cache_path, cache_mode
            )
            for _ in range(count)
        ]
        load = dict.fromkeys(range(count), 0)
        work_ref = ray.put(work)
        pending: dict[Any, tuple[T, int]] = {}
        source = iter(items)
        exhausted = False
        try:
            while True:
                # One queued item per slot: a worker starts its next item without waiting
                # for the driver to see the last one.
                while not exhausted and len(pending) < 2 * count * threads:
                    try:
                        item = next(source)
                    except StopIteration:
                        exhausted = True
                        break
                    slot = min(load, key=load.__getitem__)
                    load[slot] += 1
                    pending[self.actors[slot].run.remote(work_ref, item)] = (item, slot)
                if not pending:
                    return
                ready, _ = ray.wait(list(pending), num_returns=1, timeout=POLL_S)
                if ready:
                    ready, _ = ray.wait(list(pending), num_returns=len(pending), timeout=0)
                for ref in ready:
                    item, slot = pending.pop(ref)
                    load[slot] -= 1
                    on_done(self._outcome(ref, item))
        except BaseException:
            self._report_finished(pending, on_done)
            self._kill_actors()
            raise
        finally:
            self._kill_actors()

    @staticmethod
    def _outcome(ref: Any, item: T) -> Done[T, Any]:
        try:
            return Done(item, ray.get(ref))
        except RayActorError:
            lost = WorkerLost(f"the worker died {MAX_ATTEMPTS} times running this item")
            return Done(item, error=lost, attempts=MAX_ATTEMPTS)
        except RayTaskError as exc:
            cause = exc.cause if isinstance(exc.cause, BaseException) else exc
            return Done(item, error=cause)

    def _report_finished(
        self, pending: dict[Any, tuple[T, int]], on_done: Callable[[Done[T, Any]], None]
    ) -> None:
        if not pending:
            return
        with contextlib.suppress(Exception):
            ready, _ = ray.wait(list(pending), num_returns=len(pending), timeout=0)
            for ref in ready:
                item, _slot = pending.pop(ref)
                done = self._outcome(ref, item)
                if done.error is None:
                    on_done(done)

    def _kill_actors(self) -> None:
        for actor in self.actors:
            with contextlib.suppress(Exception):
                ray.kill(actor, no_restart=True)
        self.actors = []

    def close(self) -> None:
        """Stop the cluster-wide actors (the cluster itself keeps running)."""
        self._kill_actors()
        for actor in [self._budget_actor, *(a for a in self._caches.values())]:
            if actor is None:
                continue
            with contextlib.suppress(Exception):
                ray.kill(actor, no_restart=True)
        self._caches = {}
        self._budget_actor = None
