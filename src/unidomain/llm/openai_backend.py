"""The HTTP backend: any OpenAI-compatible endpoint through the official `openai` package.

Each request has a wall-clock deadline (`timeout`, from connecting to the last byte of the
body), enforced by cancelling it, so a server that trickles bytes cannot hold a call past it;
the body is read in chunks and cut off past `max_response_bytes`. Blocking calls run on one
event loop in a background thread of the backend, so both kinds share that code path.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import os
import threading
import weakref
from collections.abc import Awaitable, Coroutine
from typing import TYPE_CHECKING, Any, TypeVar

import openai

from unidomain.errors import ConfigError
from unidomain.llm.backend import PROMPT_HEADER, STAGE_HEADER, RawCompletion, parse_retry_after
from unidomain.llm.config import DEFAULT_MAX_RESPONSE_BYTES, LOCAL_DUMMY_KEY, is_local_url
from unidomain.llm.errors import TransportError
from unidomain.llm.redact import register_secret

if TYPE_CHECKING:
    from unidomain.llm.config import LLMConfig

T = TypeVar("T")


def _retry_after(exc: openai.APIStatusError) -> float | None:
    headers = exc.response.headers
    ms = headers.get("retry-after-ms")
    if ms:
        try:
            return max(0.0, float(ms) / 1000.0)
        except ValueError:
            pass
    return parse_retry_after(headers.get("retry-after"))


def _status_message(exc: openai.APIStatusError) -> str:
    body = exc.body
    if isinstance(body, dict):
        inner = body.get("error", body)
        if isinstance(inner, dict) and isinstance(inner.get("message"), str):
            return inner["message"]
        if isinstance(inner, str):
            return inner
    return exc.message


def _causes(exc: BaseException) -> list[BaseException]:
    seen: list[BaseException] = []
    cur: BaseException | None = exc
    while cur is not None and cur not in seen:
        seen.append(cur)
        cur = cur.__cause__ or cur.__context__
    return seen


def _connection_error(exc: openai.APIConnectionError, base_url: str) -> TransportError:
    chain = _causes(exc)
    if any(isinstance(c, ConnectionRefusedError) for c in chain) or any(
        "refused" in str(c).lower() or "all connection attempts failed" in str(c).lower()
        for c in chain[1:]
    ):
        return TransportError(
            f"cannot connect to {base_url}: connection refused; is the server running?",
            retryable=True,
            refused=True,
        )
    detail = next((str(c) for c in chain[1:] if str(c)), "")
    kind = type(chain[1]).__name__ if len(chain) > 1 else "connection error"
    if any(isinstance(c, ConnectionResetError) for c in chain):
        detail = "connection reset by the server"
    return TransportError(
        f"connection error talking to {base_url}: {detail or kind}", retryable=True
    )


def translate_error(exc: Exception, base_url: str = "the server") -> TransportError:
    """Map an `openai` exception onto the retry policy's terms."""
    if isinstance(exc, openai.APITimeoutError):
        return TransportError("request timed out", retryable=True)
    if isinstance(exc, openai.APIConnectionError):
        return _connection_error(exc, base_url)
    if isinstance(exc, openai.APIStatusError):
        status = exc.status_code
        message = f"HTTP {status}: {_status_message(exc)}"
        if status == 429 or status >= 500:
            return TransportError(
                message, retryable=True, status=status, retry_after=_retry_after(exc)
            )
        # 408 is the server reporting a timeout; every other 4xx is the request's fault.
        return TransportError(message, retryable=status == 408, status=status)
    if isinstance(exc, openai.APIResponseValidationError):
        return TransportError(
            "the server's answer did not have the chat completion shape", retryable=True
        )
    if isinstance(exc, ValueError):  # a body that is not JSON at all
        return TransportError(f"unreadable response body ({type(exc).__name__})", retryable=True)
    raise exc


def _content(message: dict[str, Any]) -> str:
    content = message.get("content")
    if isinstance(content, list):  # content parts, as some servers answer
        texts = [p.get("text") for p in content if isinstance(p, dict)]
        content = "".join(t for t in texts if isinstance(t, str))
    if isinstance(content, str):
        return content
    refusal = message.get("refusal")
    if isinstance(refusal, str) and refusal.strip():
        raise TransportError(f"the model refused to answer: {refusal.strip()}", retryable=False)
    if content is None:
        raise TransportError(
            "the server's answer has no text (message content is null)", retryable=True
        )
    raise TransportError(
        f"the server's answer content is a {type(content).__name__}, not text", retryable=True
    )


def completion_from_json(data: Any) -> RawCompletion:
    """The answer of a chat completion body; TransportError when it has no usable text."""
    choices = data.get("choices") if isinstance(data, dict) else None
    if not isinstance(choices, list) or not choices or not isinstance(choices[0], dict):
        raise TransportError("the server's answer has no choices", retryable=True)
    choice = choices[0]
    message = choice.get("message")
    if not isinstance(message, dict):
        raise TransportError("the server's answer has no message", retryable=True)
    usage = data.get("usage") if isinstance(data.get("usage"), dict) else {}

    def count(name: str) -> int:
        value = usage.get(name)
        return value if isinstance(value, int) and not isinstance(value, bool) else 0

    model = data.get("model")
    reason = choice.get("finish_reason")
    return RawCompletion(
        text=_content(message),
        finish_reason=reason if isinstance(reason, str) and reason else "stop",
        model=model if isinstance(model, str) else "",
        tokens_in=count("prompt_tokens"),
        tokens_out=count("completion_tokens"),
    )


class _LoopThread:
    """An event loop in a daemon thread, for running blocking calls as coroutines."""

    def __init__(self) -> None:
        self.pid = os.getpid()
        self.loop = asyncio.new_event_loop()
        self.thread = threading.Thread(
            target=self.loop.run_forever, name="unidomain-llm-http", daemon=True
        )
        self.thread.start()

    def run(self, coro: Coroutine[Any, Any, T]) -> T:
        future = asyncio.run_coroutine_threadsafe(coro, self.loop)
        try:
            return future.result()
        except BaseException:
            future.cancel()  # Ctrl-C in the caller: stop the request too
            raise

    def stop(self) -> None:
        if self.pid == os.getpid() and self.thread.is_alive():
            self.loop.call_soon_threadsafe(self.loop.stop)
            self.thread.join(timeout=5.0)
        if not self.loop.is_running():
            self.loop.close()


class OpenAIBackend:
    """One OpenAI-compatible endpoint; the official client's own retries are off."""

    name = "openai"

    def __init__(
        self,
        base_url: str,
        api_key: str,
        timeout: float,
        *,
        max_response_bytes: int = DEFAULT_MAX_RESPONSE_BYTES,
    ) -> None:
        self.base_url = base_url
        register_secret(api_key)
        self._api_key = api_key
        self._timeout = timeout
        self.max_response_bytes = max_response_bytes
        self._clients: weakref.WeakKeyDictionary[asyncio.AbstractEventLoop, openai.AsyncOpenAI] = (
            weakref.WeakKeyDictionary()
        )
        self._runner: _LoopThread | None = None
        self._lock = threading.Lock()

    def _headers(self, stage: str, prompt_id: str) -> dict[str, str]:
        return {STAGE_HEADER: stage, PROMPT_HEADER: prompt_id}

    def _client(self) -> openai.AsyncOpenAI:
        # An async HTTP client belongs to the event loop it first ran on.
        loop = asyncio.get_running_loop()
        client = self._clients.get(loop)
        if client is None:
            # max_retries=0: our retry policy is the only one, so every attempt is counted.
            client = openai.AsyncOpenAI(
                base_url=self.base_url, api_key=self._api_key, timeout=self._timeout, max_retries=0
            )
            self._clients[loop] = client
        return client

    async def _body(self, payload: dict[str, Any], headers: dict[str, str], timeout: float) -> Any:
        chunks: list[bytes] = []
        size = 0
        create = self._client().chat.completions.with_streaming_response.create
        async with create(**payload, timeout=timeout, extra_headers=headers) as response:
            async for chunk in response.iter_bytes():
                size += len(chunk)
                if size > self.max_response_bytes:
                    raise TransportError(
                        f"the server's answer is larger than {self.max_response_bytes} bytes "
                        "(max_response_bytes); cut off",
                        retryable=False,
                    )
                chunks.append(chunk)
        return json.loads(b"".join(chunks))

    async def _within(self, coro: Awaitable[T], timeout: float) -> T:
        """`coro`'s result if it ends within `timeout` wall-clock seconds; else cancelled."""
        try:
            return await asyncio.wait_for(coro, timeout)
        except asyncio.TimeoutError:
            raise TransportError(
                f"request timed out: no complete answer within {timeout:g} s", retryable=True
            ) from None
        except (openai.OpenAIError, ValueError) as exc:
            raise translate_error(exc, self.base_url) from None

    async def _attempt(
        self, payload: dict[str, Any], headers: dict[str, str], timeout: float
    ) -> RawCompletion:
        data = await self._within(self._body(payload, headers, timeout), timeout)
        return completion_from_json(data)

    def send(
        self, payload: dict[str, Any], *, stage: str, prompt_id: str, timeout: float
    ) -> RawCompletion:
        """Blocking chat completion (run on the backend's own event loop)."""
        return self._runner_here().run(
            self._attempt(payload, self._headers(stage, prompt_id), timeout)
        )

    async def asend(
        self, payload: dict[str, Any], *, stage: str, prompt_id: str, timeout: float
    ) -> RawCompletion:
        """Async chat completion on the caller's event loop."""
        return await self._attempt(payload, self._headers(stage, prompt_id), timeout)

    async def _models(self, timeout: float) -> list[str]:
        page = await self._within(self._client().models.list(timeout=timeout), timeout)
        return sorted(m.id for m in page.data)

    def list_models(self, timeout: float) -> list[str]:
        """Model ids the endpoint offers (GET /models), within `timeout` wall-clock seconds."""
        return self._runner_here().run(self._models(timeout))

    def _runner_here(self) -> _LoopThread:
        with self._lock:
            if self._runner is None or self._runner.pid != os.getpid():
                self._runner = _LoopThread()  # also after a fork: threads do not survive it
            return self._runner

    def close(self) -> None:
        """Close the clients of the background loop and stop it."""
        with self._lock:
            runner, self._runner = self._runner, None
        if runner is None:
            return
        client = self._clients.pop(runner.loop, None)
        if client is not None and runner.pid == os.getpid():
            with contextlib.suppress(Exception):  # closing is best effort
                runner.run(asyncio.wait_for(client.close(), 5.0))
        runner.stop()


class OpenAIEndpoints:
    """The `openai` backend: routes each stage to its endpoint (base_url, key, timeout)."""

    name = "openai"

    def __init__(self, config: LLMConfig) -> None:
        self.config = config
        self._endpoints: dict[tuple[str, str], OpenAIBackend] = {}
        self._lock = threading.Lock()

    def api_key(self, stage: str) -> str:
        """The key for `stage`'s endpoint; ConfigError when a remote endpoint has none."""
        settings = self.config.for_stage(stage)
        key = os.environ.get(settings.api_key_env)
        if key:
            register_secret(key)
            return key
        if is_local_url(settings.base_url):
            return LOCAL_DUMMY_KEY
        raise ConfigError(
            f"no API key for {settings.base_url}: set ${settings.api_key_env} "
            "(or point api_key_env at the variable that holds it)"
        )

    def check(self, stage: str) -> None:
        """Raise ConfigError if a call of `stage` could not be sent (no key)."""
        self.api_key(stage)

    def endpoint(self, stage: str) -> OpenAIBackend:
        """The backend of `stage`'s endpoint (one per base URL and key variable)."""
        settings = self.config.for_stage(stage)
        ident = (settings.base_url, settings.api_key_env)
        with self._lock:
            backend = self._endpoints.get(ident)
            if backend is None:
                backend = OpenAIBackend(
                    settings.base_url,
                    self.api_key(stage),
                    settings.timeout,
                    max_response_bytes=self.config.max_response_bytes,
                )
                self._endpoints[ident] = backend
        return backend

    def send(
        self, payload: dict[str, Any], *, stage: str, prompt_id: str, timeout: float
    ) -> RawCompletion:
        """Blocking chat completion at `stage`'s endpoint."""
        return self.endpoint(stage).send(payload, stage=stage, prompt_id=prompt_id, timeout=timeout)

    async def asend(
        self, payload: dict[str, Any], *, stage: str, prompt_id: str, timeout: float
    ) -> RawCompletion:
        """Async chat completion at `stage`'s endpoint."""
        return await self.endpoint(stage).asend(
            payload, stage=stage, prompt_id=prompt_id, timeout=timeout
        )

    def close(self) -> None:
        """Close every endpoint's connections."""
        with self._lock:
            endpoints = list(self._endpoints.values())
            self._endpoints.clear()
        for backend in endpoints:
            backend.close()
