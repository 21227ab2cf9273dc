"""LLMClient: every model call of every stage goes through here (cache, retries, limits, ledger)."""

from __future__ import annotations

import logging
import random
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, TypeVar

from unidomain.errors import ConfigError, InputError
from unidomain.llm.backend import Backend, OffBackend, RawCompletion, make_backend
from unidomain.llm.cache import (
    KIND_REJECTED,
    CachedAnswer,
    ResponseCache,
    check_cache,
    request_key,
)
from unidomain.llm.config import (
    BackendKind,
    CacheMode,
    LLMConfig,
    StageSettings,
    load_config,
)
from unidomain.llm.errors import (
    LLMAuthError,
    LLMCallError,
    ReplayMissError,
    TransportError,
)
from unidomain.llm.ledger import CacheUse, CallRecord, Ledger, Outcome
from unidomain.llm.limits import Limiter, RequestLimiter
from unidomain.llm.messages import Message, as_messages, summarize_payload, to_openai
from unidomain.llm.redact import redact, redact_secrets_only
from unidomain.llm.retry import Attempts, RetryPolicy, acall_with_retry, call_with_retry
from unidomain.llm.structured import JSONConversation, StructuredResult

__all__ = ["LLMClient", "LLMResponse", "check_ready", "redact"]

T = TypeVar("T")
log = logging.getLogger("unidomain.llm")
Prompt = str | Message | Sequence[Message]


def _as_stages(stage: str | Sequence[str]) -> list[str]:
    return [stage] if isinstance(stage, str) else list(stage)


def _check_backend(backend: Backend, stages: Sequence[str]) -> None:
    check = getattr(backend, "check", None)
    if callable(check):
        for name in stages:
            check(name)


def check_ready(
    config: LLMConfig | None = None, *, stage: str | Sequence[str] = "ask"
) -> LLMConfig:
    """Fail fast, before any work, if calls of `stage` (one or several) could not be made.

    Resolves the configuration when none is given (`load_config()`), then checks what needs
    no request and writes nothing: the backend is registered and builds (a scripted file
    parses, a replay cache exists), the cache can be used in its mode (not a folder that
    cannot be created, a read-only file to write to, or a file that is not a cache), and
    every stage's endpoint has its API key (local endpoints need none).
    Raises ConfigError (exit 2) with a message naming the problem; returns the config.
    """
    config = config if config is not None else load_config()
    stages = _as_stages(stage)
    try:
        check_cache(config.resolved_cache_path, config.cache_mode)
        backend = make_backend(config)
    except ConfigError:
        raise
    except InputError as exc:
        raise ConfigError(str(exc)) from None
    try:
        _check_backend(backend, stages)
    finally:
        backend.close()
    return config


@dataclass(frozen=True)
class LLMResponse:
    """One answer and how it was obtained."""

    text: str
    finish_reason: str
    model: str
    stage: str
    prompt_id: str
    cache_key: str
    tokens_in: int
    tokens_out: int
    latency_s: float
    recorded_latency_s: float
    cached: bool
    requests: int

    @property
    def truncated(self) -> bool:
        """Whether the answer stopped at the output token limit."""
        return self.finish_reason == "length"


@dataclass(frozen=True)
class _Call:
    """A prepared request."""

    stage: str
    prompt_id: str
    settings: StageSettings
    payload: dict[str, Any]
    sample: int
    key: str

    def without_response_format(self) -> _Call:
        payload = {k: v for k, v in self.payload.items() if k != "response_format"}
        return replace(self, payload=payload, key=request_key(payload, self.sample))


class _RejectedFormat(Exception):
    """The server refused response_format: retry the call with the prompt instructions only."""


def _attempt_timeout(timeout: float, deadline: float | None) -> float:
    """An attempt's wall-clock limit: the stage's timeout, cut to what the call has left."""
    if deadline is None:
        return timeout
    return max(0.05, min(timeout, deadline - time.monotonic()))


class LLMClient:
    """The one entry point to language and vision models.

    `complete` / `acomplete` return text; `complete_json` / `acomplete_json` return a value
    validated against a pydantic model (or any type pydantic can validate), repairing bad
    answers with follow-up turns. All calls share the cache, the retry policy, the
    concurrency and rate limits and the ledger of this client.
    """

    def __init__(
        self,
        config: LLMConfig | None = None,
        *,
        run_dir: Path | None = None,
        backend: Backend | None = None,
        cache: ResponseCache | None = None,
        ledger: Ledger | None = None,
        seed: int | None = None,
        limiter: Limiter | None = None,
    ) -> None:
        self.config = config if config is not None else load_config()
        cfg = self.config
        self.cache = (
            cache if cache is not None else ResponseCache(cfg.resolved_cache_path, cfg.cache_mode)
        )
        self.ledger = ledger if ledger is not None else Ledger(run_dir, cfg.prices)
        self.policy = RetryPolicy(
            cfg.max_attempts,
            cfg.backoff_base,
            cfg.backoff_max,
            retry_after_max=cfg.retry_after_max,
            call_deadline=cfg.call_deadline,
        )
        # A batch on several processes or machines passes one shared budget (a BudgetLimiter).
        self.limiter: Limiter = (
            limiter
            if limiter is not None
            else RequestLimiter(cfg.max_concurrency, cfg.requests_per_minute)
        )
        self._rng = random.Random(seed)
        self._lock = threading.Lock()
        self._rejects_format: set[tuple[str, str]] = set()
        # Built now, so a bad spec or script file fails before any work (never a request).
        self._owns_backend = backend is None or cfg.backend is BackendKind.OFF
        if cfg.backend is BackendKind.OFF:
            self._backend: Backend = OffBackend(cfg)
        elif backend is not None:
            self._backend = backend
        else:
            try:
                self._backend = make_backend(cfg)
            except BaseException:
                self.cache.close()
                raise

    @property
    def backend(self) -> Backend:
        """Where this client's requests go."""
        return self._backend

    def check_ready(self, stage: str | Sequence[str] = "ask") -> None:
        """Raise ConfigError now if a call of `stage` could not be sent (e.g. no API key)."""
        _check_backend(self._backend, _as_stages(stage))

    @classmethod
    def from_config(
        cls,
        config_file: Path | None = None,
        *,
        spec: str | None = None,
        run_dir: Path | None = None,
        **overrides: Any,
    ) -> LLMClient:
        """Resolve the configuration (file < env < spec/overrides) and build a client."""
        return cls(load_config(config_file, spec=spec, overrides=overrides), run_dir=run_dir)

    # -- preparing ---------------------------------------------------------------------------
    def _prepare(
        self,
        prompt: Prompt,
        stage: str,
        prompt_id: str | None,
        response_format: dict[str, Any] | None,
        sample: int,
        model: str | None,
        temperature: float | None,
        max_tokens: int | None,
    ) -> _Call:
        settings = self.config.for_stage(stage)
        if model is not None:
            settings = replace(settings, model=model)
        if temperature is not None:
            settings = replace(settings, temperature=temperature)
        if max_tokens is not None:
            settings = replace(settings, max_tokens=max_tokens)
        payload: dict[str, Any] = {
            "model": settings.model,
            "messages": to_openai(as_messages(prompt)),
            "temperature": settings.temperature,
            self.config.token_limit_param: settings.max_tokens,
        }
        if self.config.seed is not None:
            payload["seed"] = self.config.seed
        if response_format is not None:
            payload["response_format"] = response_format
        key = request_key(payload, sample)
        return _Call(stage, prompt_id or key[:12], settings, payload, sample, key)

    def _backend_for(self, call: _Call) -> Backend:  # noqa: ARG002 - one backend per client
        return self._backend

    # -- cache and ledger --------------------------------------------------------------------
    def _replay_miss(self, call: _Call) -> ReplayMissError:
        return ReplayMissError(
            f"{self.cache.path}: replay has no recorded answer for stage '{call.stage}', "
            f"prompt '{call.prompt_id}' (key {call.key[:16]})",
            stage=call.stage,
            prompt_id=call.prompt_id,
            key=call.key,
        )

    def _record(
        self,
        call: _Call,
        outcome: Outcome,
        cache: CacheUse,
        *,
        requests: int,
        latency: float,
        answer: CachedAnswer | None = None,
        error: str | None = None,
        note: str | None = None,
    ) -> None:
        tokens_in = answer.tokens_in if answer else 0
        tokens_out = answer.tokens_out if answer else 0
        model = answer.model if answer and answer.model else call.settings.model
        cost: float | None
        if cache is CacheUse.HIT:
            cost = 0.0  # nothing was paid for this call
        else:
            cost = self.ledger.cost(call.settings.model, tokens_in, tokens_out)
        self.ledger.record(
            CallRecord(
                stage=call.stage,
                prompt_id=call.prompt_id,
                cache_key=call.key,
                model=model,
                tokens_in=tokens_in,
                tokens_out=tokens_out,
                latency_s=round(latency, 4),
                recorded_latency_s=round(answer.latency_s if answer else latency, 4),
                cost_usd=cost,
                cache=cache,
                outcome=outcome,
                requests=requests,
                finish_reason=answer.finish_reason if answer else None,
                error=redact(error) if error else None,
                note=note,
            )
        )

    def _lookup(self, call: _Call, started: float) -> LLMResponse | None:
        """A cached answer, or None; raises on a replay miss or a recorded rejection."""
        if not self.cache.readable:
            if self.config.cache_mode is CacheMode.REPLAY:
                raise self._replay_miss(call)
            return None
        hit = self.cache.get(call.key)
        if hit is None:
            if self.config.cache_mode is CacheMode.REPLAY:
                if "response_format" in call.payload:
                    # The recording may have skipped response_format after the server refused
                    # it for an earlier call; follow that path.
                    raise _RejectedFormat
                self._record(
                    call,
                    Outcome.REPLAY_MISS,
                    CacheUse.MISS,
                    requests=0,
                    latency=time.monotonic() - started,
                    error="not in replay cache",
                )
                raise self._replay_miss(call)
            return None
        if hit.kind == KIND_REJECTED:
            with self._lock:
                self._rejects_format.add((call.settings.base_url, call.settings.model))
            self._record(
                call,
                Outcome.REJECTED_RESPONSE_FORMAT,
                CacheUse.HIT,
                requests=0,
                latency=time.monotonic() - started,
            )
            raise _RejectedFormat
        latency = time.monotonic() - started
        self._record(call, Outcome.OK, CacheUse.HIT, requests=0, latency=latency, answer=hit)
        return self._response(call, hit, latency, cached=True, requests=0)

    def _response(
        self, call: _Call, answer: CachedAnswer, latency: float, *, cached: bool, requests: int
    ) -> LLMResponse:
        return LLMResponse(
            text=answer.text,
            finish_reason=answer.finish_reason,
            model=answer.model,
            stage=call.stage,
            prompt_id=call.prompt_id,
            cache_key=call.key,
            tokens_in=answer.tokens_in,
            tokens_out=answer.tokens_out,
            latency_s=latency,
            recorded_latency_s=answer.latency_s,
            cached=cached,
            requests=requests,
        )

    def _cache_use(self) -> CacheUse:
        return CacheUse.MISS if self.cache.readable else CacheUse.OFF

    def _store(
        self, call: _Call, raw: RawCompletion, attempts: Attempts, started: float
    ) -> LLMResponse:
        latency = time.monotonic() - started
        answer = CachedAnswer(
            redact_secrets_only(raw.text),  # a server that echoes the key keeps it to itself
            raw.finish_reason,
            raw.model or call.settings.model,
            raw.tokens_in,
            raw.tokens_out,
            round(latency, 4),
        )
        size = len(answer.text.encode("utf-8"))
        note = None
        if size > self.config.cache_max_answer_bytes:
            note = (
                f"answer of {size} bytes not cached (cache_max_answer_bytes = "
                f"{self.config.cache_max_answer_bytes})"
            )
            if self.cache.writable:
                log.info("%s: %s", call.prompt_id, note)
        else:
            self.cache.put(
                call.key,
                answer,
                stage=call.stage,
                prompt_id=call.prompt_id,
                request_summary=summarize_payload(call.payload),
            )
        self._record(
            call,
            Outcome.OK,
            self._cache_use(),
            requests=attempts.count,
            latency=latency,
            answer=answer,
            note=note if self.cache.writable else None,
        )
        return self._response(call, answer, latency, cached=False, requests=attempts.count)

    def _failed(
        self, call: _Call, error: TransportError, attempts: Attempts, started: float
    ) -> Exception:
        latency = time.monotonic() - started
        if "response_format" in call.payload and error.status in (400, 422):
            with self._lock:
                self._rejects_format.add((call.settings.base_url, call.settings.model))
            log.info(
                "server refused response_format (%s); asking via the prompt only",
                redact(error.reason),
            )
            self.cache.put(
                call.key,
                CachedAnswer("", "rejected", call.settings.model, 0, 0, 0.0, kind=KIND_REJECTED),
                stage=call.stage,
                prompt_id=call.prompt_id,
                request_summary=summarize_payload(call.payload),
            )
            self._record(
                call,
                Outcome.REJECTED_RESPONSE_FORMAT,
                self._cache_use(),
                requests=attempts.count,
                latency=latency,
                error=error.reason,
            )
            return _RejectedFormat()
        reason = redact(error.reason)
        self._record(
            call,
            Outcome.ERROR,
            self._cache_use(),
            requests=attempts.count,
            latency=latency,
            error=reason,
        )
        tried = f"after {attempts.count} attempt(s)" if error.retryable else "(not retried)"
        message = (
            f"LLM call failed for stage '{call.stage}', prompt '{call.prompt_id}' {tried}: {reason}"
        )
        kind = LLMAuthError if error.status in (401, 403) else LLMCallError
        return kind(
            message,
            stage=call.stage,
            prompt_id=call.prompt_id,
            attempts=attempts.count,
            status=error.status,
        )

    def _skip_format(self, call: _Call) -> _Call:
        if "response_format" in call.payload:
            with self._lock:
                known = (call.settings.base_url, call.settings.model) in self._rejects_format
            if known:
                return call.without_response_format()
        return call

    def _pause_for(self, error: TransportError) -> None:
        """A server's Retry-After holds back every caller sharing the limiter, not just this one."""
        wait = error.retry_after
        if wait is not None and 0 < wait <= self.policy.retry_after_max:
            self.limiter.pause(wait)

    # -- text calls --------------------------------------------------------------------------
    def _run(self, call: _Call) -> LLMResponse:
        started = time.monotonic()
        cached = self._lookup(call, started)
        if cached is not None:
            return cached
        backend = self._backend_for(call)
        attempts = Attempts()
        deadline = self.policy.deadline_from(started)

        def send() -> RawCompletion:
            with self.limiter.slot():
                try:
                    return backend.send(
                        call.payload,
                        stage=call.stage,
                        prompt_id=call.prompt_id,
                        timeout=_attempt_timeout(call.settings.timeout, deadline),
                    )
                except TransportError as error:
                    self._pause_for(error)
                    raise

        try:
            raw = call_with_retry(send, self.policy, attempts, rng=self._rng, deadline=deadline)
        except TransportError as error:
            raise self._failed(call, error, attempts, started) from None
        return self._store(call, raw, attempts, started)

    async def _arun(self, call: _Call) -> LLMResponse:
        started = time.monotonic()
        cached = self._lookup(call, started)
        if cached is not None:
            return cached
        backend = self._backend_for(call)
        attempts = Attempts()
        deadline = self.policy.deadline_from(started)

        async def send() -> RawCompletion:
            async with self.limiter.aslot():
                try:
                    return await backend.asend(
                        call.payload,
                        stage=call.stage,
                        prompt_id=call.prompt_id,
                        timeout=_attempt_timeout(call.settings.timeout, deadline),
                    )
                except TransportError as error:
                    self._pause_for(error)
                    raise

        try:
            raw = await acall_with_retry(
                send, self.policy, attempts, rng=self._rng, deadline=deadline
            )
        except TransportError as error:
            raise self._failed(call, error, attempts, started) from None
        return self._store(call, raw, attempts, started)

    def complete(
        self,
        prompt: Prompt,
        *,
        stage: str = "ask",
        prompt_id: str | None = None,
        response_format: dict[str, Any] | None = None,
        sample: int = 0,
        model: str | None = None,
        temperature: float | None = None,
        max_tokens: int | None = None,
    ) -> LLMResponse:
        """One chat completion (blocking). `sample` > 0 asks for a distinct repeat."""
        call = self._skip_format(
            self._prepare(
                prompt, stage, prompt_id, response_format, sample, model, temperature, max_tokens
            )
        )
        try:
            return self._run(call)
        except _RejectedFormat:
            return self._run(call.without_response_format())

    async def acomplete(
        self,
        prompt: Prompt,
        *,
        stage: str = "ask",
        prompt_id: str | None = None,
        response_format: dict[str, Any] | None = None,
        sample: int = 0,
        model: str | None = None,
        temperature: float | None = None,
        max_tokens: int | None = None,
    ) -> LLMResponse:
        """One chat completion (async); concurrent calls share the client's limits."""
        call = self._skip_format(
            self._prepare(
                prompt, stage, prompt_id, response_format, sample, model, temperature, max_tokens
            )
        )
        try:
            return await self._arun(call)
        except _RejectedFormat:
            return await self._arun(call.without_response_format())

    # -- structured calls --------------------------------------------------------------------
    def complete_json(
        self,
        prompt: Prompt,
        schema: type[T],
        *,
        stage: str = "ask",
        prompt_id: str | None = None,
        max_attempts: int | None = None,
        **options: Any,
    ) -> StructuredResult[T]:
        """A JSON answer validated as `schema`; bad answers get a follow-up turn saying why.

        Raises StructuredOutputError when `max_attempts` (config json_attempts) answers in a
        row could not be used. `options` are passed to `complete` (sample, model, ...).
        """
        conv = JSONConversation(
            as_messages(prompt),
            schema,
            stage=stage,
            max_attempts=max_attempts or self.config.json_attempts,
        )
        fmt = conv.response_format(self.config.for_stage(stage).json_mode)
        while True:
            resp = self.complete(
                conv.messages,
                stage=stage,
                prompt_id=conv.prompt_id(prompt_id),
                response_format=fmt,
                **options,
            )
            result = conv.feed(resp.text, resp.finish_reason, resp.prompt_id)
            if result is not None:
                return result

    async def acomplete_json(
        self,
        prompt: Prompt,
        schema: type[T],
        *,
        stage: str = "ask",
        prompt_id: str | None = None,
        max_attempts: int | None = None,
        **options: Any,
    ) -> StructuredResult[T]:
        """Async `complete_json`."""
        conv = JSONConversation(
            as_messages(prompt),
            schema,
            stage=stage,
            max_attempts=max_attempts or self.config.json_attempts,
        )
        fmt = conv.response_format(self.config.for_stage(stage).json_mode)
        while True:
            resp = await self.acomplete(
                conv.messages,
                stage=stage,
                prompt_id=conv.prompt_id(prompt_id),
                response_format=fmt,
                **options,
            )
            result = conv.feed(resp.text, resp.finish_reason, resp.prompt_id)
            if result is not None:
                return result

    # -- housekeeping ------------------------------------------------------------------------
    def write_summary(self, path: Path | None = None) -> Path:
        """Write the ledger totals into the run's summary.json (atomically)."""
        return self.ledger.write_summary(path)

    def close(self) -> None:
        """Close the backend (when this client built it) and the cache."""
        if self._owns_backend:
            self._backend.close()
        self.cache.close()

    def __enter__(self) -> LLMClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
