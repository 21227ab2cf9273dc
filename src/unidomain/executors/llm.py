"""LLM clients inside workers: one per worker, sharing the executor's model budget and cache.

A worker's client sends through the batch-wide budget (`BudgetLimiter`), so every worker of
a pool or a cluster stays under one concurrency and rate limit and one `Retry-After` pauses
them all; its ledger forwards each item's calls to the driver, whose ledger writes the
trace and the token and cost totals, so they count every worker's calls exactly once.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

from unidomain.executors.base import WorkerContext
from unidomain.llm.ledger import CallRecord, ForwardingLedger

if TYPE_CHECKING:
    from unidomain.llm.client import LLMClient
    from unidomain.llm.config import LLMConfig

LEASE_MARGIN_S = 60.0


def worker_client(context: WorkerContext, config: LLMConfig | None) -> LLMClient | None:
    """The client an item uses: the driver's (items run in the driver), else this worker's."""
    if context.client is not None or config is None:
        return context.client

    def build() -> LLMClient:
        from unidomain.llm.client import LLMClient
        from unidomain.llm.limits import BudgetLimiter

        limiter = None
        if context.budget is not None:
            # A slot is held for one HTTP attempt; one held by a killed worker comes back
            # after the longest an attempt can take.
            timeouts = [config.timeout] + [s.timeout for s in config.stages.values() if s.timeout]
            limiter = BudgetLimiter(context.budget, lease_s=max(timeouts) + LEASE_MARGIN_S)
        return LLMClient(
            config, cache=context.cache, ledger=ForwardingLedger(config.prices), limiter=limiter
        )

    client: LLMClient = context.memo("llm-client", build)
    return client


@contextmanager
def item_calls(client: LLMClient | None) -> Iterator[list[CallRecord]]:
    """The model calls one item makes in this thread, for the driver's ledger (empty when the
    client is the driver's own: its ledger has them already)."""
    ledger = client.ledger if client is not None else None
    if isinstance(ledger, ForwardingLedger):
        with ledger.capture() as calls:
            yield calls
    else:
        yield []
