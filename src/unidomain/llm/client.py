"""LLMClient: every model call of every stage goes through here (cache, retries, limits, ledger)."""

from __future__ import annotations

import json
import logging
import random
import re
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
    JSONMode,
    LLMConfig,
    StageSettings,
    load_config,
)
from unidomain.llm.errors import (
    ContextOverflowError,
    LLMAuthError,
    LLMCallError,
    ReplayMissError,
    TransportError,
)
from unidomain.llm.ledger import CacheUse, CallRecord, Ledger, Outcome
from unidomain.llm.limits import Limiter, RequestLimiter
from unidomain.llm.messages import (
    IMAGE_TOKENS,
    Message,
    as_messages,
    assistant,
    estimate_tokens,
    summarize_payload,
    to_openai,
    user,
)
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


@dataclass
class _Sending:
    """What the attempts of one call share: its backend, attempt count, start and deadline."""

    backend: Any
    attempts: Attempts
    started: float
    deadline: float | None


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

    def downgraded(self, below: int) -> _Call:
        """This call with its response_format weakened to a level under `below` (or none)."""
        call = self
        while format_level(call.payload.get("response_format")) >= below:
            weaker = weaker_format(call.payload["response_format"])
            if weaker is None:
                return call.without_response_format()
            payload = {**call.payload, "response_format": weaker}
            call = replace(call, payload=payload, key=request_key(payload, call.sample))
        return call


def format_level(fmt: dict[str, Any] | None) -> int:
    """How much a response_format asks: 3 json_schema, 2 json_object + schema, 1 json_object."""
    if not isinstance(fmt, dict):
        return 0
    if fmt.get("type") == "json_schema":
        return 3
    return 2 if "schema" in fmt else 1


def weaker_format(fmt: dict[str, Any]) -> dict[str, Any] | None:
    """The next weaker form of a response_format (None after plain json_object)."""
    level = format_level(fmt)
    if level == 3:
        schema = (fmt.get("json_schema") or {}).get("schema")
        return {"type": "json_object", "schema": schema} if schema else {"type": "json_object"}
    if level == 2:
        return {"type": "json_object"}
    return None


# A 5xx that names the response format is the server refusing it (llama.cpp answers a
# json_schema format with HTTP 500 "Input should be 'text' or 'json_object'"), not an outage.
_FORMAT_WORDS = re.compile(r"response_format|json_schema|json_object|'text'|schema|grammar", re.I)


def _is_format_refusal(error: TransportError, payload: dict[str, Any]) -> bool:
    if "response_format" not in payload or error.status is None:
        return False
    if error.status in (400, 422):
        return True
    return error.status >= 500 and bool(_FORMAT_WORDS.search(error.reason))


def _strip_images(messages: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Messages with image parts removed (text parts joined), for a text-only model."""
    out = []
    for msg in messages:
        content = msg.get("content")
        if isinstance(content, list):
            texts = [p.get("text", "") for p in content if p.get("type") == "text"]
            msg = {**msg, "content": "\n".join(t for t in texts if t)}
        out.append(msg)
    return out


def _has_image(payload: dict[str, Any]) -> bool:
    return any(
        isinstance(m.get("content"), list)
        and any(p.get("type") == "image_url" for p in m["content"])
        for m in payload.get("messages", [])
    )


def _text_chars(payload: dict[str, Any]) -> int:
    total = 0
    for m in payload.get("messages", []):
        content = m.get("content")
        if isinstance(content, str):
            total += len(content)
        elif isinstance(content, list):
            total += sum(len(p.get("text", "")) for p in content if p.get("type") == "text")
    return total


PROBE_VALUE = "enforced_b7"
PROBE_SCHEMA: dict[str, Any] = {
    "type": "object",
    "properties": {"probe": {"type": "string", "enum": [PROBE_VALUE]}},
    "required": ["probe"],
    "additionalProperties": False,
}
PROBE_PROMPT = "Say hello in one short JSON object."
_PROBE_ORDER = (JSONMode.SCHEMA, JSONMode.OBJECT_SCHEMA, JSONMode.OBJECT)


def format_for(
    mode: JSONMode, schema: dict[str, Any] | None, name: str = "answer", *, strict: bool = False
) -> dict[str, Any] | None:
    """The response_format that asks for `schema` in `mode` (None: the prompt only)."""
    if mode in (JSONMode.PROMPT, JSONMode.AUTO):
        return None
    if schema is None or mode is JSONMode.OBJECT:
        return {"type": "json_object"}
    if mode is JSONMode.OBJECT_SCHEMA:
        return {"type": "json_object", "schema": schema}
    return {
        "type": "json_schema",
        "json_schema": {"name": name, "schema": schema, "strict": strict},
    }


@dataclass(frozen=True)
class ProbeResult:
    """What an endpoint does with each structured-output form, and the mode to use."""

    mode: JSONMode  # the strongest form it enforces; json_object or prompt when none
    tried: dict[str, str]  # form -> enforced | accepted, not enforced | refused | error ...

    def to_json(self) -> dict[str, Any]:
        """`{"mode", "tried"}`."""
        return {"mode": self.mode.value, "tried": dict(self.tried)}


def _get_json(url: str, timeout: float) -> Any:
    import urllib.request

    with urllib.request.urlopen(url, timeout=timeout) as resp:
        return json.loads(resp.read(1 << 20))


def server_context_length(base_url: str, model: str, timeout: float = 3.0) -> int | None:
    """The context length a llama.cpp-style server reports (`/props`, `/v1/models`), or None."""
    root = base_url.rstrip("/")
    root = root[: -len("/v1")] if root.endswith("/v1") else root
    try:
        props = _get_json(root + "/props", timeout)
        settings = props.get("default_generation_settings", {}) if isinstance(props, dict) else {}
        n_ctx = settings.get("n_ctx") or (props.get("n_ctx") if isinstance(props, dict) else None)
        if isinstance(n_ctx, int) and n_ctx > 0:
            return n_ctx
    except (OSError, ValueError, AttributeError):
        pass
    try:
        listing = _get_json(base_url.rstrip("/") + "/models", timeout)
        for entry in listing.get("data", []):
            meta = entry.get("meta") or {}
            if entry.get("id") == model and isinstance(meta.get("n_ctx_train"), int):
                return int(meta["n_ctx_train"])
    except (OSError, ValueError, AttributeError):
        pass
    return None


MIN_ANSWER_TOKENS = 256
"""Fewest answer tokens a request leaves room for; a longer prompt is not sent."""
PROMPT_MARGIN = 1.1
"""The prompt's token estimate grown by this factor (tokenizers differ; better safe)."""


CONTINUE_PROMPT = (
    "Your answer was cut off by the length limit. Continue it exactly where it stopped: "
    "write only the rest, do not repeat anything."
)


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
        # (base_url, model) -> the weakest response_format level the endpoint refused
        self._rejects_format: dict[tuple[str, str], int] = {}
        self._probed: dict[tuple[str, str], ProbeResult] = {}
        self._context: dict[tuple[str, str], int | None] = {}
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
        turns = as_messages(prompt)
        messages = to_openai(turns)
        if not self.config.vision:
            messages = _strip_images(messages)
        payload: dict[str, Any] = {
            "model": settings.model,
            "messages": messages,
            "temperature": settings.temperature,
            self.config.token_limit_param: settings.max_tokens,
        }
        if self.config.seed is not None:
            payload["seed"] = self.config.seed
        if response_format is not None:
            payload["response_format"] = response_format
        # The key is the request as asked, so a replay without the server's context length
        # finds it; the answer limit sent is fitted to the context below.
        key = request_key(payload, sample)
        call = _Call(stage, prompt_id or key[:12], settings, payload, sample, key)
        room = self._answer_room(call, turns)
        if room is not None and room < settings.max_tokens:
            payload[self.config.token_limit_param] = room
            call = replace(call, settings=replace(settings, max_tokens=room))
        return call

    def _answer_room(self, call: _Call, turns: tuple[Message, ...]) -> int | None:
        """Tokens left for the answer in the model's context (None when the context length is
        not known: neither set nor asked of the server yet); a prompt that leaves less than
        MIN_ANSWER_TOKENS is not sent."""
        length = self.known_context_length(call.stage)
        if length is None:
            return None
        images = 0 if self.config.vision else IMAGE_TOKENS * sum(len(t.images) for t in turns)
        prompt = int(estimate_tokens(turns) * PROMPT_MARGIN) - images
        room = length - prompt
        if room < MIN_ANSWER_TOKENS:
            raise ContextOverflowError(
                f"stage '{call.stage}', prompt '{call.prompt_id}': the prompt is about {prompt} "
                f"tokens and the model's context holds {length}, which leaves no room for an "
                f"answer (at least {MIN_ANSWER_TOKENS}); use a model with a longer context "
                "(context_length) or a smaller input",
                stage=call.stage,
                prompt_id=call.prompt_id,
                attempts=0,
            )
        return room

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
            self._note_rejected(call)
            self._record(
                call,
                Outcome.REJECTED_RESPONSE_FORMAT,
                CacheUse.HIT,
                requests=0,
                latency=time.monotonic() - started,
            )
            raise _RejectedFormat
        if hit.finish_reason == "content_filter":
            return None  # a failed attempt is never an answer (older caches may hold one)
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
        note = self._dropped_image_note(call, raw)
        if size > self.config.cache_max_answer_bytes:
            note = (note + "; " if note else "") + (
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
            note=note,
        )
        return self._response(call, answer, latency, cached=False, requests=attempts.count)

    def _dropped_image_note(self, call: _Call, raw: RawCompletion) -> str | None:
        """A warning when a request with an image came back counted as a tiny prompt."""
        if not _has_image(call.payload) or raw.tokens_in <= 0:
            return None
        expected = _text_chars(call.payload) // 4  # about 4 characters a token
        if raw.tokens_in >= max(16, expected // 2):
            return None
        note = (
            f"the server counted {raw.tokens_in} prompt tokens for a request with an image and "
            f"about {expected} tokens of text: it probably dropped the message (a text-only "
            "model?); set vision = false and give the scene as text"
        )
        log.warning("%s: %s", call.prompt_id, note)
        return note

    def _note_rejected(self, call: _Call) -> None:
        level = format_level(call.payload.get("response_format"))
        ident = (call.settings.base_url, call.settings.model)
        with self._lock:
            self._rejects_format[ident] = min(self._rejects_format.get(ident, 99), level)

    def _failed(
        self, call: _Call, error: TransportError, attempts: Attempts, started: float
    ) -> Exception:
        latency = time.monotonic() - started
        if _is_format_refusal(error, call.payload):
            self._note_rejected(call)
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
                refused = self._rejects_format.get((call.settings.base_url, call.settings.model))
            if refused is not None:
                return call.downgraded(refused)
        return call

    @staticmethod
    def _checked(raw: RawCompletion) -> RawCompletion:
        """`raw`, unless it is no answer: a content filter's stop is a failed attempt."""
        if raw.finish_reason == "content_filter":
            raise TransportError(
                "the server's content filter stopped the answer (finish_reason content_filter)",
                retryable=False,
            )
        return raw

    def _format_refusal(self, call: _Call, error: TransportError) -> TransportError:
        """A server error that refuses the response format is not retried: it is final."""
        if _is_format_refusal(error, call.payload) and error.retryable:
            return TransportError(error.reason, retryable=False, status=error.status)
        return error

    def _pause_for(self, error: TransportError) -> None:
        """A server's Retry-After holds back every caller sharing the limiter, not just this one."""
        wait = error.retry_after
        if wait is not None and 0 < wait <= self.policy.retry_after_max:
            self.limiter.pause(wait)

    # -- text calls --------------------------------------------------------------------------
    def _start(self, call: _Call) -> tuple[LLMResponse | None, _Sending]:
        """A cached answer, or what the attempts of a call share (its backend, clock, count)."""
        started = time.monotonic()
        sending = _Sending(
            self._backend_for(call), Attempts(), started, self.policy.deadline_from(started)
        )
        return self._lookup(call, started), sending

    def _attempt_kwargs(self, call: _Call, sending: _Sending) -> dict[str, Any]:
        return {
            "stage": call.stage,
            "prompt_id": call.prompt_id,
            "timeout": _attempt_timeout(call.settings.timeout, sending.deadline),
        }

    def _send_error(self, call: _Call, error: TransportError) -> TransportError:
        """What a failed attempt raises: the server's pause honoured, a refused format final."""
        self._pause_for(error)
        return self._format_refusal(call, error)

    def _run(self, call: _Call) -> LLMResponse:
        cached, sending = self._start(call)
        if cached is not None:
            return cached

        def send() -> RawCompletion:
            with self.limiter.slot():
                try:
                    raw = sending.backend.send(call.payload, **self._attempt_kwargs(call, sending))
                except TransportError as error:
                    raise self._send_error(call, error) from None
                return self._checked(raw)

        try:
            raw = call_with_retry(
                send, self.policy, sending.attempts, rng=self._rng, deadline=sending.deadline
            )
        except TransportError as error:
            raise self._failed(call, error, sending.attempts, sending.started) from None
        return self._store(call, raw, sending.attempts, sending.started)

    async def _arun(self, call: _Call) -> LLMResponse:
        cached, sending = self._start(call)
        if cached is not None:
            return cached

        async def send() -> RawCompletion:
            async with self.limiter.aslot():
                try:
                    kwargs = self._attempt_kwargs(call, sending)
                    raw = await sending.backend.asend(call.payload, **kwargs)
                except TransportError as error:
                    raise self._send_error(call, error) from None
                return self._checked(raw)

        try:
            raw = await acall_with_retry(
                send, self.policy, sending.attempts, rng=self._rng, deadline=sending.deadline
            )
        except TransportError as error:
            raise self._failed(call, error, sending.attempts, sending.started) from None
        return self._store(call, raw, sending.attempts, sending.started)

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
        while True:
            try:
                return self._run(call)
            except _RejectedFormat:
                call = call.downgraded(format_level(call.payload.get("response_format")))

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
        while True:
            try:
                return await self._arun(call)
            except _RejectedFormat:
                call = call.downgraded(format_level(call.payload.get("response_format")))

    def complete_whole(self, prompt: Prompt, **options: Any) -> LLMResponse:
        """`complete`, and when the answer stops at the token limit, one continuation turn.

        The continuation is asked without a response format (a grammar would start a new
        object) and appended; if it is cut off too, the result keeps finish_reason `length`
        so that readers fail clearly instead of reading a partial answer as complete.
        """
        first = self.complete(prompt, **options)
        if not first.truncated:
            return first
        messages = [*as_messages(prompt), assistant(first.text), user(CONTINUE_PROMPT)]
        rest_options = {k: v for k, v in options.items() if k != "response_format"}
        rest_options["prompt_id"] = f"{first.prompt_id}#continue"
        rest = self.complete(messages, **rest_options)
        return replace(
            first,
            text=first.text + rest.text,
            finish_reason=rest.finish_reason,
            tokens_in=first.tokens_in + rest.tokens_in,
            tokens_out=first.tokens_out + rest.tokens_out,
            latency_s=first.latency_s + rest.latency_s,
            recorded_latency_s=first.recorded_latency_s + rest.recorded_latency_s,
            cached=first.cached and rest.cached,
            requests=first.requests + rest.requests,
        )

    # -- structured output forms -------------------------------------------------------------
    def probe_structured(self, stage: str = "ask") -> ProbeResult:
        """Which structured-output forms `stage`'s endpoint refuses, accepts or enforces.

        Up to three tiny requests (json_schema, json_object + schema, json_object), each with a
        schema whose only allowed value no model writes unasked; they go through the cache,
        so the probe is made once per endpoint and model and replays offline.
        """
        settings = self.config.for_stage(stage)
        ident = (settings.base_url, settings.model)
        with self._lock:
            known = self._probed.get(ident)
        if known is not None:
            return known
        tried: dict[str, str] = {}
        best: JSONMode | None = None
        json_ok = False
        for mode in _PROBE_ORDER:
            fmt = format_for(mode, PROBE_SCHEMA, "probe", strict=True)
            call = self._prepare(
                PROBE_PROMPT, "probe", f"probe/{mode.value}", fmt, 0, settings.model, 0.0, 24
            )
            try:
                resp = self._run(call)
            except _RejectedFormat:
                tried[mode.value] = "refused"
                continue
            except LLMCallError as exc:
                tried[mode.value] = f"error: {exc}"
                continue
            try:
                value = json.loads(resp.text)
            except ValueError:
                tried[mode.value] = "accepted, answer not JSON"
                continue
            json_ok = True
            if value == {"probe": PROBE_VALUE}:
                tried[mode.value] = "enforced"
                best = best or mode
            else:
                tried[mode.value] = "accepted, not enforced"
        mode = best or (JSONMode.OBJECT if json_ok else JSONMode.PROMPT)
        result = ProbeResult(mode, tried)
        with self._lock:
            self._probed[ident] = result
        return result

    def known_context_length(self, stage: str = "ask") -> int | None:
        """The context window if known without a request: the setting, or what the server
        said when asked earlier (`context_length`)."""
        if self.config.context_length is not None:
            return self.config.context_length
        settings = self.config.for_stage(stage)
        with self._lock:
            return self._context.get((settings.base_url, settings.model))

    def context_length(self, stage: str = "ask") -> int | None:
        """The model's context window: the setting, else what the server says, else None.

        llama.cpp reports it at `/props` (`n_ctx`) and in `/v1/models` (`meta.n_ctx_train`);
        asked once per endpoint, with a short timeout, only for the HTTP backend.
        """
        if self.config.context_length is not None:
            return self.config.context_length
        if self.config.backend is not BackendKind.OPENAI:
            return None
        settings = self.config.for_stage(stage)
        ident = (settings.base_url, settings.model)
        with self._lock:
            if ident in self._context:
                return self._context[ident]
        found = server_context_length(settings.base_url, settings.model)
        with self._lock:
            self._context[ident] = found
        return found

    def json_mode(self, stage: str) -> JSONMode:
        """The structured-output mode for `stage`: the configured one, or the probe's."""
        mode = self.config.for_stage(stage).json_mode
        if mode is JSONMode.AUTO:
            if self.config.backend is not BackendKind.OPENAI and not self.cache.readable:
                return JSONMode.OBJECT_SCHEMA  # test doubles: nothing to probe
            return self.probe_structured(stage).mode
        return mode

    def response_format(
        self, stage: str, schema: dict[str, Any] | None, name: str = "answer"
    ) -> dict[str, Any] | None:
        """The response_format for `schema` in `stage`'s mode (None: ask in the prompt only)."""
        return format_for(self.json_mode(stage), schema, name, strict=True)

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
        fmt = conv.response_format(self.json_mode(stage))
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
        fmt = conv.response_format(self.json_mode(stage))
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
