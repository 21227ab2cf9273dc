"""Backends behind the client: the OpenAI-compatible HTTP one (official `openai` package)."""

from __future__ import annotations

import asyncio
import email.utils
import time
import weakref
from dataclasses import dataclass
from typing import Any, Protocol

import openai

from unidomain.llm.errors import TransportError

STAGE_HEADER = "X-Unidomain-Stage"
PROMPT_HEADER = "X-Unidomain-Prompt"


@dataclass(frozen=True)
class RawCompletion:
    """One answer as a backend returns it."""

    text: str
    finish_reason: str
    model: str
    tokens_in: int
    tokens_out: int


class Backend(Protocol):
    """Sends one chat request (an OpenAI-format payload) and returns the answer."""

    name: str

    def send(
        self, payload: dict[str, Any], *, stage: str, prompt_id: str, timeout: float
    ) -> RawCompletion:
        """Blocking call; raises TransportError on failure."""
        ...

    async def asend(
        self, payload: dict[str, Any], *, stage: str, prompt_id: str, timeout: float
    ) -> RawCompletion:
        """Async call; raises TransportError on failure."""
        ...

    def close(self) -> None:
        """Release connections."""
        ...


def parse_retry_after(value: str | None) -> float | None:
    """Seconds from a Retry-After header (delta-seconds or an HTTP date)."""
    if not value:
        return None
    value = value.strip()
    try:
        return max(0.0, float(value))
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(value)
    except (TypeError, ValueError):
        return None
    return max(0.0, when.timestamp() - time.time())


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


def translate_error(exc: Exception) -> TransportError:
    """Map an `openai` exception onto the retry policy's terms."""
    if isinstance(exc, openai.APITimeoutError):
        return TransportError("request timed out", retryable=True)
    if isinstance(exc, openai.APIConnectionError):
        cause = exc.__cause__ or exc.__context__
        detail = f": {type(cause).__name__}" if cause is not None else ""
        return TransportError(f"connection error{detail}", retryable=True)
    if isinstance(exc, openai.APIStatusError):
        status = exc.status_code
        message = f"HTTP {status}: {_status_message(exc)}"
        if status == 429:
            return TransportError(
                message, retryable=True, status=status, retry_after=_retry_after(exc)
            )
        if status >= 500:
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


def _completion(response: Any) -> RawCompletion:
    try:
        choice = response.choices[0]
    except (AttributeError, IndexError, TypeError):
        raise TransportError("the server's answer has no choices", retryable=True) from None
    usage = getattr(response, "usage", None)
    return RawCompletion(
        text=choice.message.content or "",
        finish_reason=choice.finish_reason or "stop",
        model=getattr(response, "model", None) or "",
        tokens_in=int(getattr(usage, "prompt_tokens", 0) or 0),
        tokens_out=int(getattr(usage, "completion_tokens", 0) or 0),
    )


class OpenAIBackend:
    """Any OpenAI-compatible chat endpoint through the official client, its retries off."""

    name = "openai"

    def __init__(self, base_url: str, api_key: str, timeout: float) -> None:
        self.base_url = base_url
        # max_retries=0: our retry policy is the only one, so every attempt is counted.
        self._sync = openai.OpenAI(
            base_url=base_url, api_key=api_key, timeout=timeout, max_retries=0
        )
        self._api_key = api_key
        self._timeout = timeout
        self._async: weakref.WeakKeyDictionary[asyncio.AbstractEventLoop, openai.AsyncOpenAI] = (
            weakref.WeakKeyDictionary()
        )

    def _headers(self, stage: str, prompt_id: str) -> dict[str, str]:
        return {STAGE_HEADER: stage, PROMPT_HEADER: prompt_id}

    def send(
        self, payload: dict[str, Any], *, stage: str, prompt_id: str, timeout: float
    ) -> RawCompletion:
        """Blocking chat completion."""
        try:
            response = self._sync.chat.completions.create(
                **payload, timeout=timeout, extra_headers=self._headers(stage, prompt_id)
            )
        except (openai.OpenAIError, ValueError) as exc:
            raise translate_error(exc) from None
        return _completion(response)

    def _async_client(self) -> openai.AsyncOpenAI:
        # An async HTTP client belongs to the event loop it first ran on.
        loop = asyncio.get_running_loop()
        client = self._async.get(loop)
        if client is None:
            client = openai.AsyncOpenAI(
                base_url=self.base_url, api_key=self._api_key, timeout=self._timeout, max_retries=0
            )
            self._async[loop] = client
        return client

    async def asend(
        self, payload: dict[str, Any], *, stage: str, prompt_id: str, timeout: float
    ) -> RawCompletion:
        """Async chat completion."""
        try:
            response = await self._async_client().chat.completions.create(
                **payload, timeout=timeout, extra_headers=self._headers(stage, prompt_id)
            )
        except (openai.OpenAIError, ValueError) as exc:
            raise translate_error(exc) from None
        return _completion(response)

    def list_models(self, timeout: float) -> list[str]:
        """Model ids the endpoint offers (GET /models)."""
        try:
            page = self._sync.with_options(timeout=timeout).models.list()
        except (openai.OpenAIError, ValueError) as exc:
            raise translate_error(exc) from None
        return sorted(m.id for m in page.data)

    def close(self) -> None:
        """Close the blocking client (async clients close with their loop)."""
        self._sync.close()
