"""Scripted answers: rules mapping a stage or prompt pattern to replies and faults; a backend."""

from __future__ import annotations

import asyncio
import re
import threading
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from unidomain.errors import InputError
from unidomain.files import read_json
from unidomain.llm.backend import RawCompletion
from unidomain.llm.errors import TransportError

_TOKEN = re.compile(r"\w+|[^\w\s]")
IMAGE_TOKENS = 85  # a flat charge per image, like low-detail images on hosted APIs


def count_tokens(text: str) -> int:
    """A deterministic token estimate (words and punctuation marks)."""
    return len(_TOKEN.findall(text))


def payload_text(payload: dict[str, Any]) -> str:
    """All text of a request's messages, joined by newlines (what rule patterns search)."""
    chunks: list[str] = []
    for message in payload.get("messages", []):
        content = message.get("content")
        if isinstance(content, str):
            chunks.append(content)
        elif isinstance(content, list):
            chunks.extend(p.get("text", "") for p in content if p.get("type") == "text")
    return "\n".join(chunks)


def payload_tokens(payload: dict[str, Any]) -> int:
    """Token estimate of a request: its text plus a flat charge per image."""
    images = 0
    for message in payload.get("messages", []):
        content = message.get("content")
        if isinstance(content, list):
            images += sum(1 for p in content if p.get("type") == "image_url")
    return count_tokens(payload_text(payload)) + IMAGE_TOKENS * images


@dataclass(frozen=True)
class Reply:
    """One scripted reply: an answer, or a fault to inject instead of (or before) one."""

    text: str = ""
    finish_reason: str = "stop"
    status: int = 200
    retry_after: float | None = None
    error_message: str | None = None
    delay_s: float = 0.0
    drop: bool = False
    bad_body: bool = False
    # HTTP 200 whose message content is null (some servers answer so on an empty generation).
    null_content: bool = False

    @classmethod
    def answer(cls, text: str, *, finish_reason: str = "stop", delay_s: float = 0.0) -> Reply:
        """A normal answer (optionally after `delay_s`)."""
        return cls(text=text, finish_reason=finish_reason, delay_s=delay_s)

    @classmethod
    def truncated(cls, text: str) -> Reply:
        """An answer cut off by the token limit (finish_reason "length")."""
        return cls(text=text, finish_reason="length")

    @classmethod
    def error(
        cls, status: int, message: str | None = None, *, retry_after: float | None = None
    ) -> Reply:
        """An HTTP error status (429 with Retry-After, 500, 400, 401, ...)."""
        return cls(status=status, error_message=message, retry_after=retry_after)

    @classmethod
    def dropped(cls) -> Reply:
        """Close the connection without answering."""
        return cls(drop=True)

    @classmethod
    def broken_body(cls) -> Reply:
        """HTTP 200 whose body is cut-off JSON."""
        return cls(bad_body=True)

    @classmethod
    def null(cls) -> Reply:
        """HTTP 200 whose message content is null."""
        return cls(null_content=True)

    @classmethod
    def from_json(cls, value: Any, origin: str) -> Reply:
        """A reply from a script file entry: a string is an answer, an object names fields."""
        if isinstance(value, str):
            return cls.answer(value)
        if not isinstance(value, dict):
            raise InputError(f"{origin}: a reply must be a string or an object")
        names = {
            "text": "text",
            "finish_reason": "finish_reason",
            "status": "status",
            "retry_after": "retry_after",
            "message": "error_message",
            "delay": "delay_s",
            "drop": "drop",
            "bad_body": "bad_body",
            "null_content": "null_content",
        }
        unknown = sorted(set(value) - set(names))
        if unknown:
            raise InputError(f"{origin}: unknown reply field(s) {', '.join(unknown)}")
        try:
            return cls(**{names[k]: v for k, v in value.items()})
        except TypeError as exc:
            raise InputError(f"{origin}: {exc}") from None

    def status_message(self) -> str:
        """The error message sent with a non-200 status."""
        if self.error_message:
            return self.error_message
        return {
            429: "Rate limit reached, slow down.",
            500: "The server had an error.",
            400: "Bad request.",
            401: "Invalid authentication.",
            503: "The server is overloaded.",
        }.get(self.status, f"HTTP {self.status}")


@dataclass
class Rule:
    """Replies for requests of `stage` (None: any) whose text matches `pattern` (None: any)."""

    replies: list[Reply]
    stage: str | None = None
    pattern: str | None = None
    repeat_last: bool = False
    served: int = 0

    def matches(self, stage: str | None, text: str) -> bool:
        """Whether a request of `stage` with this text is this rule's."""
        if self.stage is not None and self.stage != stage:
            return False
        return self.pattern is None or re.search(self.pattern, text, re.S) is not None

    def take(self) -> Reply | None:
        """The next reply, or None when used up."""
        if self.served < len(self.replies):
            self.served += 1
            return self.replies[self.served - 1]
        if self.repeat_last and self.replies:
            self.served += 1
            return self.replies[-1]
        return None


@dataclass
class Script:
    """Ordered rules; a request gets the next reply of the first matching rule with one left."""

    rules: list[Rule] = field(default_factory=list)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    def add(
        self,
        *replies: Reply | str,
        stage: str | None = None,
        match: str | None = None,
        repeat_last: bool = False,
    ) -> Script:
        """Append a rule; strings are answers. Returns self for chaining."""
        built = [Reply.answer(r) if isinstance(r, str) else r for r in replies]
        with self._lock:
            self.rules.append(Rule(built, stage, match, repeat_last))
        return self

    def next_reply(self, stage: str | None, text: str) -> Reply | None:
        """The reply for a request, or None when no rule has one."""
        with self._lock:
            for rule in self.rules:
                if rule.matches(stage, text):
                    reply = rule.take()
                    if reply is not None:
                        return reply
        return None

    def remaining(self) -> int:
        """Replies not yet served (rules that repeat count their replies once)."""
        with self._lock:
            return sum(max(0, len(r.replies) - r.served) for r in self.rules)

    @classmethod
    def load(cls, path: Path) -> Script:
        """Read a script file: JSON, `{"rules": [...]}` or a bare list of rules.

        A rule is `{"stage"?, "match"?, "replies": [...], "repeat_last"?}`.
        """
        if not Path(path).exists():
            raise InputError(f"{path}: script file not found")
        data = read_json(path)
        rules = data.get("rules") if isinstance(data, dict) else data
        if not isinstance(rules, list):
            raise InputError(f'{path}: expected a list of rules or {{"rules": [...]}}')
        script = cls()
        for i, rule in enumerate(rules):
            origin = f"{path}: rule {i + 1}"
            if not isinstance(rule, dict) or not isinstance(rule.get("replies"), list):
                raise InputError(f'{origin}: needs a "replies" list')
            unknown = sorted(set(rule) - {"stage", "match", "replies", "repeat_last"})
            if unknown:
                raise InputError(f"{origin}: unknown field(s) {', '.join(unknown)}")
            pattern = rule.get("match")
            if pattern is not None:
                try:
                    re.compile(pattern)
                except (re.error, TypeError) as exc:
                    raise InputError(f"{origin}: bad match pattern: {exc}") from None
            replies = [
                Reply.from_json(r, f"{origin} reply {j + 1}") for j, r in enumerate(rule["replies"])
            ]
            script.add(
                *replies,
                stage=rule.get("stage"),
                match=pattern,
                repeat_last=bool(rule.get("repeat_last", False)),
            )
        return script


def fault_error(reply: Reply) -> TransportError | None:
    """The transport error a scripted fault stands for, or None for a normal answer."""
    if reply.drop:
        return TransportError("connection error: server disconnected", retryable=True)
    if reply.bad_body:
        return TransportError("unreadable response body (JSONDecodeError)", retryable=True)
    if reply.null_content:
        return TransportError(
            "the server's answer has no text (message content is null)", retryable=True
        )
    if reply.status != 200:
        retryable = reply.status in (408, 429) or reply.status >= 500
        return TransportError(
            f"HTTP {reply.status}: {reply.status_message()}",
            retryable=retryable,
            status=reply.status,
            retry_after=reply.retry_after,
        )
    return None


class ScriptedBackend:
    """Answers from a Script without any HTTP; records every payload it was sent."""

    name = "scripted"

    def __init__(
        self,
        script: Script | Iterable[Reply | str] | None = None,
        *,
        model: str = "scripted-model",
        accept_response_format: bool = True,
    ) -> None:
        if script is None:
            script = Script()
        elif not isinstance(script, Script):
            script = Script().add(*script)
        self.script = script
        self.model = model
        self.accept_response_format = accept_response_format
        self.requests: list[dict[str, Any]] = []
        self._lock = threading.Lock()

    def _answer(self, payload: dict[str, Any], stage: str, timeout: float) -> tuple[Reply, float]:
        with self._lock:
            self.requests.append(payload)
        if "response_format" in payload and not self.accept_response_format:
            raise TransportError(
                "HTTP 400: response_format is not supported by this server",
                retryable=False,
                status=400,
            )
        reply = self.script.next_reply(stage, payload_text(payload))
        if reply is None:
            raise TransportError(
                f"HTTP 400: no scripted reply for stage '{stage}'", retryable=False, status=400
            )
        return reply, min(reply.delay_s, timeout)

    def _finish(self, reply: Reply, payload: dict[str, Any], timeout: float) -> RawCompletion:
        if reply.delay_s > timeout:
            raise TransportError("request timed out", retryable=True)
        error = fault_error(reply)
        if error is not None:
            raise error
        return RawCompletion(
            reply.text,
            reply.finish_reason,
            self.model,
            payload_tokens(payload),
            count_tokens(reply.text),
        )

    def send(
        self,
        payload: dict[str, Any],
        *,
        stage: str,
        prompt_id: str,  # noqa: ARG002 - part of the Backend protocol; scripts match by stage
        timeout: float,
    ) -> RawCompletion:
        """Blocking scripted answer."""
        reply, wait = self._answer(payload, stage, timeout)
        if wait:
            time.sleep(wait)
        return self._finish(reply, payload, timeout)

    async def asend(
        self,
        payload: dict[str, Any],
        *,
        stage: str,
        prompt_id: str,  # noqa: ARG002 - part of the Backend protocol; scripts match by stage
        timeout: float,
    ) -> RawCompletion:
        """Async scripted answer."""
        reply, wait = self._answer(payload, stage, timeout)
        if wait:
            await asyncio.sleep(wait)
        return self._finish(reply, payload, timeout)

    def close(self) -> None:
        """Nothing to release."""


def replies(*items: Reply | str) -> Sequence[Reply]:
    """Strings as answers, replies as they are."""
    return [Reply.answer(i) if isinstance(i, str) else i for i in items]
