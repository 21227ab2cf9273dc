"""The local executor: items in the driver (one worker) or in a pool of worker processes.

The pool is `concurrent.futures.ProcessPoolExecutor` (spawn). The model budget of the whole
pool is one `ModelBudget` served from a thread of the driver by a `multiprocessing` manager
on a Unix socket; every worker's client sends through it. A worker that dies (killed, out of
memory) breaks the pool: the items that were in flight are run again in a fresh pool, up to
`MAX_ATTEMPTS` runs each. On SIGINT/SIGTERM the driver kills its workers at once, so no
request is sent after the signal, and reports the items that had finished.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from multiprocessing.managers import BaseManager
from typing import Any, TypeVar

from unidomain.executors.base import (
    MAX_ATTEMPTS,
    Done,
    ExecutorOptions,
    Work,
    WorkerContext,
    WorkerLost,
)
from unidomain.llm.limits import ModelBudget

T = TypeVar("T")
R = TypeVar("R")

POLL_S = 0.2  # how often the driver wakes up while waiting (signals are handled then)


class _BudgetManager(BaseManager):
    """Serves the pool's ModelBudget to the worker processes."""


_CONTEXT: WorkerContext | None = None  # a pool worker's context, set by _init_worker


def _die_with_parent() -> None:
    """Linux: the kernel kills this worker when the driver dies, even by SIGKILL, so no
    orphan goes on with an item (and its requests) that a rerun will run again."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return
    if os.getppid() == 1:  # the driver died before the call
        os._exit(1)


def _init_worker(address: Any, authkey: bytes) -> None:
    """In each pool worker: die with the driver, leave signals to it, join the budget."""
    global _CONTEXT
    _die_with_parent()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _BudgetManager.register("budget")
    manager = _BudgetManager(address=address, authkey=authkey)
    manager.connect()
    _CONTEXT = WorkerContext(budget=manager.budget())  # type: ignore[attr-defined]


def _run_in_worker(work: Work[T, R], item: T) -> R:
    assert _CONTEXT is not None, "pool worker not initialised"
    return work(item, _CONTEXT)


class _BudgetServer:
    """A ModelBudget served by a manager from a daemon thread of the driver.

    The manager's own `serve_forever` is not used: it resets `sys.stdout` when it stops.
    """

    def __init__(self, budget: ModelBudget) -> None:
        self.budget = budget
        self.authkey = os.urandom(16)
        manager_cls: Any = type("_PoolBudget", (BaseManager,), {})
        manager_cls.register("budget", callable=lambda: budget)
        self._server: Any = manager_cls(address=None, authkey=self.authkey).get_server()
        self._server.stop_event = threading.Event()
        self.address = self._server.address
        self._closed = False
        self._thread = threading.Thread(target=self._accept, name="model-budget", daemon=True)
        self._thread.start()

    def _accept(self) -> None:
        listener = self._server.listener
        while not self._closed:
            try:
                conn = listener.accept()
            except OSError:
                continue
            if self._closed:
                conn.close()
                return
            threading.Thread(
                target=self._server.handle_request,
                args=(conn,),
                daemon=True,
            ).start()

    def close(self) -> None:
        from multiprocessing.connection import Client

        self._closed = True
        self._server.stop_event.set()
        with contextlib.suppress(Exception):
            Client(self.address, authkey=self.authkey).close()  # wakes the accepting thread
        self._thread.join(timeout=2)
        with contextlib.suppress(OSError):
            self._server.listener.close()


def _kill_pool(pool: ProcessPoolExecutor) -> None:
    """Kill the pool's workers now (SIGKILL; their child processes die with their watchdog)."""
    processes = list(getattr(pool, "_processes", {}).values())
    for process in processes:
        with contextlib.suppress(Exception):
            process.kill()
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        with contextlib.suppress(Exception):
            process.join(timeout=5)


def _next(items: Iterator[T]) -> tuple[T, int] | None:
    """The next item of the batch as a first attempt, or None at the end."""
    for item in items:
        return item, 1
    return None


def _finish(
    future: Future[R],
    item: T,
    attempt: int,
    again: deque[tuple[T, int]],
    on_done: Callable[[Done[T, R]], None],
) -> bool:
    """Report one finished future; True when its worker died (the pool is broken)."""
    try:
        result = future.result()
    except BrokenProcessPool:
        if attempt < MAX_ATTEMPTS:
            again.append((item, attempt + 1))
        else:
            lost = WorkerLost(f"the worker died {attempt} times running this item")
            on_done(Done(item, error=lost, attempts=attempt))
        return True
    except Exception as exc:
        on_done(Done(item, error=exc, attempts=attempt))
    else:
        on_done(Done(item, result, attempts=attempt))
    return False


class LocalExecutor:
    """Local process pool (the default; `--workers 1` runs items in the driver itself)."""

    name = "local"

    def __init__(self, options: ExecutorOptions) -> None:
        self.options = options
        self.workers = max(1, options.workers or 1)
        self.budget = ModelBudget(options.max_concurrency, options.rpm)
        self._server: _BudgetServer | None = None

    # -- running ---------------------------------------------------------------------------
    def run(
        self,
        work: Work[T, R],
        items: Iterable[T],
        on_done: Callable[[Done[T, R]], None],
        *,
        client: Any = None,
    ) -> None:
        """Run every item (see `Executor.run`)."""
        if self.workers == 1:
            self._run_inline(work, items, on_done, client)
        else:
            self._run_pool(work, iter(items), on_done)

    def _run_inline(
        self,
        work: Work[T, R],
        items: Iterable[T],
        on_done: Callable[[Done[T, R]], None],
        client: Any,
    ) -> None:
        context = WorkerContext(client=client)
        try:
            for item in items:
                try:
                    result = work(item, context)
                except Exception as exc:  # the item's outcome; the batch decides what it means
                    on_done(Done(item, error=exc))
                else:
                    on_done(Done(item, result))
        finally:
            context.close()

    def _pool(self) -> ProcessPoolExecutor:
        if self._server is None:
            self._server = _BudgetServer(self.budget)
        # spawn, not fork: the driver runs threads (the budget server, a progress bar).
        return ProcessPoolExecutor(
            max_workers=self.workers,
            mp_context=multiprocessing.get_context("spawn"),
            initializer=_init_worker,
            initargs=(self._server.address, self._server.authkey),
        )

    def _run_pool(
        self, work: Work[T, R], items: Iterator[T], on_done: Callable[[Done[T, R]], None]
    ) -> None:
        pool = self._pool()
        pending: dict[Future[R], tuple[T, int]] = {}
        again: deque[tuple[T, int]] = deque()  # items whose worker died, to run again
        limit = 2 * self.workers  # one queued item per worker keeps every worker busy
        try:
            while True:
                while len(pending) < limit:
                    job = again.popleft() if again else _next(items)
                    if job is None:
                        break
                    pending[pool.submit(_run_in_worker, work, job[0])] = job
                if not pending:
                    return
                done, _ = wait(pending, timeout=POLL_S, return_when=FIRST_COMPLETED)
                broken = False
                for future in done:
                    item, attempt = pending.pop(future)
                    broken |= _finish(future, item, attempt, again, on_done)
                if broken:
                    pool = self._renew(pool, pending, again)
        except BaseException:
            # A signal, or the batch stopped (on_done raised): report what has finished,
            # start nothing more, and kill the workers so no further request is sent.
            self._report_finished(pending, on_done)
            _kill_pool(pool)
            raise
        finally:
            pool.shutdown(wait=True, cancel_futures=True)

    def _renew(
        self,
        pool: ProcessPoolExecutor,
        pending: dict[Future[R], tuple[T, int]],
        again: deque[tuple[T, int]],
    ) -> ProcessPoolExecutor:
        """A worker died: every item still in the broken pool runs again in a new one."""
        for future, (item, attempt) in list(pending.items()):
            finished = future.done() and not future.cancelled() and future.exception() is None
            if not finished:
                again.append((item, attempt + 1 if attempt < MAX_ATTEMPTS else attempt))
                del pending[future]
        _kill_pool(pool)
        fresh = self._pool()
        return fresh

    @staticmethod
    def _report_finished(
        pending: dict[Future[R], tuple[T, int]], on_done: Callable[[Done[T, R]], None]
    ) -> None:
        for future, (item, attempt) in list(pending.items()):
            if future.done() and not future.cancelled() and future.exception() is None:
                del pending[future]
                with contextlib.suppress(Exception):
                    on_done(Done(item, future.result(), attempts=attempt))

    def close(self) -> None:
        """Stop serving the budget."""
        if self._server is not None:
            self._server.close()
            self._server = None
