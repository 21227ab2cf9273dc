"""Usage ledger: one trace line per LLM call, totals for the run's summary.json."""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from enum import Enum
from pathlib import Path
from typing import Any

from unidomain.files import atomic_write_text
from unidomain.llm.config import Price
from unidomain.llm.redact import redact


class CacheUse(str, Enum):
    """How the cache took part in a call."""

    HIT = "hit"
    MISS = "miss"
    OFF = "off"


class Outcome(str, Enum):
    """How a call ended."""

    OK = "ok"
    ERROR = "error"
    REPLAY_MISS = "replay_miss"
    REJECTED_RESPONSE_FORMAT = "rejected_response_format"


@dataclass(frozen=True)
class CallRecord:
    """One LLM call as the ledger sees it."""

    stage: str
    prompt_id: str
    cache_key: str
    model: str
    tokens_in: int
    tokens_out: int
    latency_s: float
    recorded_latency_s: float
    cost_usd: float | None
    cache: CacheUse
    outcome: Outcome
    requests: int
    finish_reason: str | None = None
    error: str | None = None
    # Something the reader of the trace should know, e.g. that the answer was not cached.
    note: str | None = None

    def to_json(self) -> dict[str, Any]:
        """JSON-able dict, enums as their values (`note` only when there is one)."""
        out = asdict(self)
        out["cache"] = self.cache.value
        out["outcome"] = self.outcome.value
        if out["note"] is None:
            del out["note"]
        return out


def _empty_totals() -> dict[str, Any]:
    return {
        "calls": 0,
        "cache_hits": 0,
        "cache_misses": 0,
        "errors": 0,
        "requests": 0,
        "tokens_in": 0,
        "tokens_out": 0,
        "cost_usd": 0.0,
        "unpriced_calls": 0,
        "latency_s": 0.0,
        "recorded_latency_s": 0.0,
    }


def _add(totals: dict[str, Any], rec: CallRecord) -> None:
    totals["calls"] += 1
    totals["cache_hits"] += rec.cache is CacheUse.HIT
    totals["cache_misses"] += rec.cache is CacheUse.MISS
    totals["errors"] += rec.outcome not in (Outcome.OK, Outcome.REJECTED_RESPONSE_FORMAT)
    totals["requests"] += rec.requests
    totals["tokens_in"] += rec.tokens_in
    totals["tokens_out"] += rec.tokens_out
    if rec.cost_usd is None:
        totals["unpriced_calls"] += 1
    else:
        totals["cost_usd"] += rec.cost_usd
    totals["latency_s"] += rec.latency_s
    totals["recorded_latency_s"] += rec.recorded_latency_s


def write_json_atomic(path: Path, obj: Any) -> None:
    """Write key-sorted JSON to `path` atomically, API keys masked."""
    text = json.dumps(obj, indent=2, sort_keys=True, ensure_ascii=False) + "\n"
    atomic_write_text(path, redact(text))


class Ledger:
    """Collects call records; appends each to `run_dir/trace.jsonl` when a run dir is given."""

    def __init__(self, run_dir: Path | None = None, prices: Mapping[str, Price] | None = None):
        self.run_dir = Path(run_dir) if run_dir is not None else None
        self.prices = dict(prices or {})
        self.records: list[CallRecord] = []
        self._lock = threading.Lock()

    @property
    def trace_path(self) -> Path | None:
        """The trace file, if this ledger writes one."""
        return self.run_dir / "trace.jsonl" if self.run_dir is not None else None

    def cost(self, model: str, tokens_in: int, tokens_out: int) -> float | None:
        """Cost from the price table; None for a model it does not list."""
        price = self.prices.get(model)
        return None if price is None else price.cost(tokens_in, tokens_out)

    def record(self, rec: CallRecord) -> None:
        """Keep `rec` and append it to the trace as one line."""
        line = redact(
            json.dumps(
                {"kind": "llm_call", "time": round(time.time(), 3), **rec.to_json()},
                sort_keys=True,
                ensure_ascii=False,
            )
        )
        with self._lock:
            self.records.append(rec)
            if self.trace_path is not None:
                self.trace_path.parent.mkdir(parents=True, exist_ok=True)
                # One write of one line in append mode: lines from several processes
                # sharing a run folder do not interleave.
                with self.trace_path.open("a", encoding="utf-8") as fh:
                    fh.write(line + "\n")

    def add(self, records: list[CallRecord]) -> None:
        """Record calls made elsewhere (a batch's worker processes): trace lines and totals."""
        for rec in records:
            self.record(rec)

    def totals(self) -> dict[str, Any]:
        """Totals over all calls, also split by stage and by model."""
        with self._lock:
            records = list(self.records)
        totals = _empty_totals()
        by_stage: dict[str, dict[str, Any]] = {}
        by_model: dict[str, dict[str, Any]] = {}
        for rec in records:
            _add(totals, rec)
            _add(by_stage.setdefault(rec.stage, _empty_totals()), rec)
            _add(by_model.setdefault(rec.model, _empty_totals()), rec)
        for group in (totals, *by_stage.values(), *by_model.values()):
            group["cost_usd"] = round(group["cost_usd"], 6)
            group["latency_s"] = round(group["latency_s"], 3)
            group["recorded_latency_s"] = round(group["recorded_latency_s"], 3)
        totals["by_stage"] = dict(sorted(by_stage.items()))
        totals["by_model"] = dict(sorted(by_model.items()))
        return totals

    def write_summary(self, path: Path | None = None) -> Path:
        """Put the totals under "llm" in summary.json (other keys kept), atomically."""
        if path is None:
            if self.run_dir is None:
                raise ValueError("no run folder: pass the summary path")
            path = self.run_dir / "summary.json"
        summary: dict[str, Any] = {}
        if path.exists():
            try:
                loaded = json.loads(path.read_text(encoding="utf-8"))
                if isinstance(loaded, dict):
                    summary = loaded
            except (OSError, json.JSONDecodeError):
                summary = {}
        summary["llm"] = self.totals()
        write_json_atomic(path, summary)
        return path


class ForwardingLedger(Ledger):
    """A worker's ledger: keeps nothing itself; `capture()` collects the calls of one item (in
    the calling thread) so the worker can hand them to the batch's driver, whose ledger writes
    the trace and the totals."""

    def __init__(self, prices: Mapping[str, Price] | None = None) -> None:
        super().__init__(None, prices)
        self._local = threading.local()

    def record(self, rec: CallRecord) -> None:
        """Add `rec` to the current thread's capture (dropped outside one)."""
        sink = getattr(self._local, "sink", None)
        if sink is not None:
            sink.append(rec)

    @contextmanager
    def capture(self) -> Iterator[list[CallRecord]]:
        """Inside: this thread's calls are appended to the yielded list."""
        sink: list[CallRecord] = []
        outer = getattr(self._local, "sink", None)
        self._local.sink = sink
        try:
            yield sink
        finally:
            self._local.sink = outer
