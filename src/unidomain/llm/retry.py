"""Retry policy: exponential backoff with jitter; Retry-After honoured; only transient errors."""

from __future__ import annotations

import asyncio
import logging
import random
import time
from collections.abc import Awaitable, Callable
from dataclasses import dataclass
from typing import TypeVar

from unidomain.llm.errors import TransportError

T = TypeVar("T")
log = logging.getLogger("unidomain.llm")


@dataclass(frozen=True)
class RetryPolicy:
    """How often and how long to wait between attempts of one request."""

    max_attempts: int = 6
    base: float = 1.0
    max_delay: float = 60.0
    # Full jitter on this fraction of each delay, so a batch that failed together spreads out.
    jitter: float = 0.5
    # A Retry-After longer than this is not waited for: the call fails at once.
    retry_after_max: float = 300.0
    # A refused connection (nothing listens there) gets this many quick retries, no more.
    refused_retries: int = 1
    refused_delay: float = 0.25
    # Seconds for the whole call (attempts and waits); None: no limit beyond max_attempts.
    call_deadline: float | None = None

    def deadline_from(self, started: float) -> float | None:
        """The monotonic time by which a call started at `started` must end, if any."""
        return None if self.call_deadline is None else started + self.call_deadline

    def delay(self, attempt: int, error: TransportError, rng: random.Random) -> float:
        """Seconds to wait after failed attempt number `attempt` (1-based)."""
        backoff = min(self.max_delay, self.base * (2 ** (attempt - 1)))
        backoff *= 1.0 - self.jitter * rng.random()
        if error.refused:
            return min(backoff, self.refused_delay)
        if error.retry_after is not None and error.retry_after > 0:
            return error.retry_after  # the server said how long; wait exactly that
        return backoff

    def should_retry(self, attempt: int, error: TransportError, refusals: int = 0) -> bool:
        """Whether another attempt follows failed attempt `attempt` (`refusals` so far)."""
        if not error.retryable or attempt >= self.max_attempts:
            return False
        if error.refused and refusals > self.refused_retries:
            return False
        return error.retry_after is None or error.retry_after <= self.retry_after_max


@dataclass
class Attempts:
    """What happened across the attempts of one request."""

    count: int = 0
    waited_s: float = 0.0
    last_error: TransportError | None = None
    refusals: int = 0

    def failed(self, error: TransportError) -> None:
        """Note a failed attempt."""
        self.last_error = error
        self.refusals += error.refused


def _note(attempts: Attempts, error: TransportError, delay: float) -> None:
    attempts.waited_s += delay
    log.warning(
        "LLM request failed (%s); attempt %d, retrying in %.2f s",
        error.reason,
        attempts.count,
        delay,
    )


def _past(deadline: float | None, delay: float) -> bool:
    """Whether waiting `delay` would leave no time before `deadline`."""
    return deadline is not None and time.monotonic() + delay >= deadline


def call_with_retry(
    send: Callable[[], T],
    policy: RetryPolicy,
    attempts: Attempts,
    *,
    rng: random.Random | None = None,
    sleep: Callable[[float], None] = time.sleep,
    deadline: float | None = None,
) -> T:
    """Run `send` until it succeeds, a non-retryable error, the attempts run out, or no time
    is left before `deadline` (a monotonic time) for another attempt."""
    rng = rng or random.Random()
    while True:
        attempts.count += 1
        try:
            return send()
        except TransportError as error:
            attempts.failed(error)
            if not policy.should_retry(attempts.count, error, attempts.refusals):
                raise
            delay = policy.delay(attempts.count, error, rng)
            if _past(deadline, delay):
                raise
            _note(attempts, error, delay)
            sleep(delay)


async def acall_with_retry(
    send: Callable[[], Awaitable[T]],
    policy: RetryPolicy,
    attempts: Attempts,
    *,
    rng: random.Random | None = None,
    deadline: float | None = None,
) -> T:
    """Async `call_with_retry`."""
    rng = rng or random.Random()
    while True:
        attempts.count += 1
        try:
            return await send()
        except TransportError as error:
            attempts.failed(error)
            if not policy.should_retry(attempts.count, error, attempts.refusals):
                raise
            delay = policy.delay(attempts.count, error, rng)
            if _past(deadline, delay):
                raise
            _note(attempts, error, delay)
            await asyncio.sleep(delay)
