"""Limits shared by every call of one client: concurrent requests and requests per minute."""

from __future__ import annotations

import asyncio
import threading
import time
import weakref
from collections.abc import AsyncIterator, Iterator
from contextlib import asynccontextmanager, contextmanager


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

    def _reserve(self) -> float:
        """Book the next start time under the rate limit; return how long to wait for it."""
        if not self.rpm:
            return 0.0
        interval = 60.0 / self.rpm
        with self._lock:
            now = time.monotonic()
            start = max(now, self._next_start)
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
