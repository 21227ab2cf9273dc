"""The executor interface: how a batch runs its items (streaming, bounded, resumable, stoppable).

A batch hands an executor a `Work` (a picklable callable run once per item in a worker), a
lazy iterable of items and a callback. The executor keeps a bounded number of items in
flight, calls the callback in the driver for each item as it finishes (the batch writes its
status ledger there or in the work itself), and never holds the whole batch in memory.
On SIGINT/SIGTERM (`processes.Interrupted` in the driver) it starts no new item, stops the
running ones within seconds, reports the ones that had finished, and re-raises.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, Generic, Protocol, TypeVar

T = TypeVar("T")
R = TypeVar("R")
T_contra = TypeVar("T_contra", contravariant=True)
R_co = TypeVar("R_co", covariant=True)

MAX_ATTEMPTS = 3
"""Runs of one item whose worker died (killed, out of memory) before it is given up."""


class WorkerLost(RuntimeError):
    """The worker running an item died every time the item was tried."""


@dataclass
class Done(Generic[T, R]):
    """One finished item: its result, or the exception its work raised (or `WorkerLost`)."""

    item: T
    result: R | None = None
    error: BaseException | None = None
    attempts: int = 1


class WorkerContext:
    """What a work unit gets besides its item: the shared model budget and LLM cache of the
    executor (None: the worker's own), the driver's client when run in the driver, a memo."""

    def __init__(self, budget: Any = None, cache: Any = None, client: Any = None) -> None:
        self.budget = budget
        self.cache = cache
        self.client = client
        self._memo: dict[str, Any] = {}
        self._lock = threading.Lock()

    def memo(self, key: str, factory: Callable[[], Any]) -> Any:
        """`factory()` once per worker (per context), shared by the items it runs."""
        with self._lock:
            if key not in self._memo:
                self._memo[key] = factory()
            return self._memo[key]

    def close(self) -> None:
        """Close what the memo holds that can be closed (LLM clients)."""
        with self._lock:
            values, self._memo = list(self._memo.values()), {}
        for value in values:
            close = getattr(value, "close", None)
            if callable(close):
                close()


class Work(Protocol[T_contra, R_co]):
    """A unit of work: picklable, called as `work(item, context)` in a worker.

    `io_bound` work (waiting on model calls) may run several items per worker process;
    CPU-bound work runs one item per CPU.
    """

    @property
    def io_bound(self) -> bool:
        """Whether the work mostly waits (model calls) rather than computes."""
        ...

    def __call__(self, item: T_contra, context: WorkerContext, /) -> R_co:
        """Run one item."""
        ...


@dataclass(frozen=True)
class ExecutorOptions:
    """How to run a batch: executor name, items in flight, cluster address, model budget."""

    name: str = "local"
    workers: int | None = None  # items run at once (local default 1; Ray: the cluster's CPUs)
    address: str | None = None  # Ray: host:port, ray://host:port, or auto (default)
    max_concurrency: int = 4  # the model budget shared by every worker: calls at once
    rpm: float | None = None  # and calls started per minute


class Executor(Protocol):
    """Runs a batch's items; see the module docstring for the contract."""

    name: str

    def run(
        self,
        work: Work[T, R],
        items: Iterable[T],
        on_done: Callable[[Done[T, R]], None],
        *,
        client: Any = None,
    ) -> None:
        """Run `work` on every item; `on_done` in the driver as each finishes.

        `client` is the driver's LLM client, used when items run in the driver itself.
        An exception raised by `on_done` stops the batch (no new item) and propagates.
        """
        ...

    def close(self) -> None:
        """Release workers and cluster connections."""
        ...


def split_workers(workers: int, cpus: int, io_bound: bool) -> tuple[int, int]:
    """(worker processes, items per process) for `workers` items in flight on `cpus` CPUs."""
    if not io_bound:
        return max(1, min(workers, cpus)), 1
    processes = max(1, min(workers, cpus))
    return processes, math.ceil(workers / processes)
