"""Errors of the LLM layer: failed calls, replay misses, disabled models, unusable answers."""

from __future__ import annotations

from typing import Any

from unidomain.errors import InputError, UnidomainError
from unidomain.llm.redact import redact


class LLMError(UnidomainError):
    """A model call could not produce a usable answer (exit code 1: not the user's input)."""

    exit_code: int = 1

    def __init__(self, message: str) -> None:
        super().__init__(redact(message))


class LLMCallError(LLMError):
    """The endpoint failed for good: a non-retryable status, or retries were exhausted."""

    def __init__(
        self,
        message: str,
        *,
        stage: str,
        prompt_id: str,
        attempts: int,
        status: int | None = None,
    ) -> None:
        super().__init__(message)
        self.stage = stage
        self.prompt_id = prompt_id
        self.attempts = attempts
        self.status = status

    def __reduce__(self) -> tuple[Any, ...]:
        # Keyword-only fields: pickled (a batch's worker hands it to the driver) by hand.
        fields = {"stage": self.stage, "prompt_id": self.prompt_id, "attempts": self.attempts}
        return (_rebuild, (type(self), str(self), {**fields, "status": self.status}))


def _rebuild(cls: type[LLMCallError], message: str, fields: dict[str, Any]) -> LLMCallError:
    """Unpickle an LLMCallError (its message is redacted already)."""
    return cls(message, **fields)


class ContextOverflowError(LLMCallError):
    """The prompt does not fit the model's context window with room for an answer: not sent."""


class LLMAuthError(LLMCallError):
    """The endpoint refused the credentials (401/403): a configuration problem."""

    exit_code: int = 2


class StructuredOutputError(LLMError):
    """No attempt gave an answer that parsed and validated; `problems` lists each attempt's."""

    def __init__(self, message: str, *, stage: str, prompt_id: str, problems: list[str]) -> None:
        super().__init__(message)
        self.stage = stage
        self.prompt_id = prompt_id
        self.problems = list(problems)


class ReplayMissError(InputError):
    """Replay mode was asked for a request that the cache does not hold."""

    def __init__(self, message: str, *, stage: str, prompt_id: str, key: str) -> None:
        super().__init__(message)
        self.stage = stage
        self.prompt_id = prompt_id
        self.key = key


class LLMDisabledError(InputError):
    """A stage needs a model but the LLM layer is switched off (`--llm off`)."""


class ExtractionError(ValueError):
    """A model answer holds no usable JSON or PDDL; the message says exactly why."""

    def __init__(self, message: str, *, truncated: bool = False) -> None:
        super().__init__(message)
        self.truncated = truncated


class TransportError(Exception):
    """One HTTP attempt failed; `retryable`, `retry_after` and `refused` drive the retries."""

    def __init__(
        self,
        reason: str,
        *,
        retryable: bool,
        status: int | None = None,
        retry_after: float | None = None,
        refused: bool = False,
    ) -> None:
        # Server text enters the layer here: mask keys before anything can log or store it.
        reason = redact(reason)
        super().__init__(reason)
        self.reason = reason
        self.retryable = retryable
        self.status = status
        self.retry_after = retry_after
        # The connection was refused: nothing listens there, so retrying is nearly futile.
        self.refused = refused
