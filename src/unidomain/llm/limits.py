"""Limits on model requests: concurrent requests, requests per minute, pauses (`Retry-After`).

`RequestLimiter` serves the calls of one process; `ModelBudget` is the same budget for many
processes or machines (hosted by a local pool's manager or a Ray actor), used through
`BudgetLimiter`. The client takes any `Limiter`.
"""

from __future__ import annotations

import asyncio
import threading
import time
import weakref
from collections.abc import AsyncIterator, Iterator
from contextlib import (
    AbstractAsyncContextManager,
    AbstractContextManager,
    asynccontextmanager,
    contextmanager,
)
from typing import Any, Protocol


class RequestLimiter:
    """At most `max_concurrency` requests in flight and at most `rpm` started per minute.

    Threads share one semaphore and each event loop gets its own asyncio semaphore of the
    same size (asyncio primitives cannot be shared across loops); the rate limit is one
    schedule for everyone, so a whole batch stays under it whichever way it runs.
    """

    def __init__(self, max_concurrency: int, rpm: float | None = None) -> None:
        self.max_concurrency = max_concurrency
        self.rpm = rpm
        self._threads = threading.BoundedSemaphore(max_concurrency)
        self._loops: weakref.WeakKeyDictionary[asyncio.AbstractEventLoop, asyncio.Semaphore] = (
            weakref.WeakKeyDictionary()
        )
        self._lock = threading.Lock()
        self._next_start = 0.0
        self._paused_until = 0.0

    def _reserve(self) -> float:
        """Book the next start time under the rate limit; return how long to wait for it."""
        interval = 60.0 / self.rpm if self.rpm else 0.0
        with self._lock:
            now = time.monotonic()
            start = max(now, self._next_start, self._paused_until)
            self._next_start = start + interval
        return start - now

    def _loop_semaphore(self) -> asyncio.Semaphore:
        loop = asyncio.get_running_loop()
        with self._lock:
            sem = self._loops.get(loop)
            if sem is None:
                sem = asyncio.Semaphore(self.max_concurrency)
                self._loops[loop] = sem
        return sem

    @contextmanager
    def slot(self) -> Iterator[None]:
        """Hold one request slot (blocking)."""
        with self._threads:
            wait = self._reserve()
            if wait > 0:
                time.sleep(wait)
            yield

    @asynccontextmanager
    async def aslot(self) -> AsyncIterator[None]:
        """Hold one request slot (async)."""
        async with self._loop_semaphore():
            wait = self._reserve()
            if wait > 0:
                await asyncio.sleep(wait)
            yield

    def pause(self, seconds: float) -> None:
        """Start no request for `seconds` from now (every caller of this limiter)."""
        with self._lock:
            self._paused_until = max(self._paused_until, time.monotonic() + seconds)


class Limiter(Protocol):
    """What the client needs of a limiter: a request slot (blocking or async) and a pause
    that every caller sharing the limiter honours (a server's `Retry-After`)."""

    def slot(self) -> AbstractContextManager[None]:
        """Hold one request slot (blocking)."""
        ...

    def aslot(self) -> AbstractAsyncContextManager[None]:
        """Hold one request slot (async)."""
        ...

    def pause(self, seconds: float) -> None:
        """Start no request for `seconds` (for everyone sharing this limiter)."""
        ...


class ModelBudget:
    """One model budget shared by many callers: concurrent calls, calls per minute, pauses.

    Blocking and thread-safe, so the same object serves threads of one process, the worker
    processes of a local pool (hosted by a `multiprocessing` manager) and the workers of a
    Ray cluster (hosted by a threaded actor). A slot is a lease: a caller that dies holding
    one (a killed worker) gives it back when `lease_s` runs out.
    """

    def __init__(self, max_concurrency: int, rpm: float | None = None) -> None:
        if max_concurrency < 1:
            raise ValueError("max_concurrency must be at least 1")
        self.max_concurrency = max_concurrency
        self.rpm = rpm
        self._cond = threading.Condition()
        self._leases: dict[int, float] = {}
        self._tokens = 0
        self._next_start = 0.0
        self._paused_until = 0.0
        self._stats = {"calls": 0, "max_in_use": 0, "pauses": 0}

    def _wait_s(self, now: float) -> float:
        """0 when a call may start now, else how long to wait before looking again."""
        for token, expiry in list(self._leases.items()):
            if expiry <= now:
                del self._leases[token]
        waits = [self._paused_until - now]
        if self.rpm:
            waits.append(self._next_start - now)
        if len(self._leases) >= self.max_concurrency:
            waits.append(max(0.001, min(self._leases.values()) - now))
        return max(0.0, *waits)

    def acquire(self, lease_s: float = 900.0) -> int:
        """Wait until a call may start; return the token to `release` when it ends."""
        with self._cond:
            while True:
                now = time.monotonic()
                wait = self._wait_s(now)
                if wait <= 0:
                    break
                self._cond.wait(wait)
            if self.rpm:
                self._next_start = max(now, self._next_start) + 60.0 / self.rpm
            self._tokens += 1
            self._leases[self._tokens] = now + lease_s
            self._stats["calls"] += 1
            self._stats["max_in_use"] = max(self._stats["max_in_use"], len(self._leases))
            return self._tokens

    def release(self, token: int) -> None:
        """Give a slot back."""
        with self._cond:
            self._leases.pop(token, None)
            self._cond.notify()

    def pause(self, seconds: float) -> None:
        """Start no call for `seconds` from now."""
        with self._cond:
            self._paused_until = max(self._paused_until, time.monotonic() + seconds)
            self._stats["pauses"] += 1

    def stats(self) -> dict[str, int]:
        """Calls started, the most slots held at once, pauses."""
        with self._cond:
            return {**self._stats, "in_use": len(self._leases)}


class BudgetLimiter:
    """A `Limiter` over a shared budget: a `ModelBudget` or anything with its
    acquire/release/pause methods (a manager proxy, a Ray actor wrapper)."""

    def __init__(self, budget: Any, lease_s: float = 900.0) -> None:
        self.budget = budget
        self.lease_s = lease_s

    @contextmanager
    def slot(self) -> Iterator[None]:
        """Hold one slot of the shared budget (blocking)."""
        token = self.budget.acquire(self.lease_s)
        try:
            yield
        finally:
            self.budget.release(token)

    @asynccontextmanager
    async def aslot(self) -> AsyncIterator[None]:
        """Hold one slot of the shared budget (async: the wait runs in a thread)."""
        token = await asyncio.to_thread(self.budget.acquire, self.lease_s)
        try:
            yield
        finally:
            await asyncio.to_thread(self.budget.release, token)

    def pause(self, seconds: float) -> None:
        """Pause every caller of the shared budget."""
        self.budget.pause(seconds)
