"""Backends behind the client: the Backend protocol and its `{name: factory}` registry.

Adding a backend is one class (with `send`, `asend`, `close`, built from the LLMConfig) and
one line in `BACKENDS`; `--llm NAME[:ARG]` then selects it (the argument is
`config.backend_arg`) and the option's help and validation list it. The HTTP backend for
OpenAI-compatible endpoints lives in `unidomain.llm.openai_backend` (imported on first use).
"""

from __future__ import annotations

import email.utils
import importlib
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

from unidomain.errors import ConfigError, InputError
from unidomain.llm.errors import LLMDisabledError, TransportError
from unidomain.registry import Registry

if TYPE_CHECKING:
    from unidomain.llm.config import LLMConfig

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


BackendFactory = Callable[["LLMConfig"], Backend]
"""Builds a backend from the resolved configuration; cheap (no request) and validating."""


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


class _NeverSends:
    """A backend that answers every request with the error `_refuse` gives."""

    def _refuse(self, stage: str, prompt_id: str) -> Exception:
        raise NotImplementedError

    def send(
        self,
        payload: dict[str, Any],  # noqa: ARG002 - nothing is sent
        *,
        stage: str,
        prompt_id: str,
        timeout: float,  # noqa: ARG002
    ) -> RawCompletion:
        """Refuse."""
        raise self._refuse(stage, prompt_id)

    async def asend(
        self, payload: dict[str, Any], *, stage: str, prompt_id: str, timeout: float
    ) -> RawCompletion:
        """Refuse."""
        return self.send(payload, stage=stage, prompt_id=prompt_id, timeout=timeout)

    def close(self) -> None:
        """Nothing to release."""


class OffBackend(_NeverSends):
    """`--llm off`: every stage that needs a model fails with a message saying so."""

    name = "off"

    def __init__(self, config: LLMConfig) -> None:
        self.config = config

    def _refuse(self, stage: str, prompt_id: str) -> Exception:
        return LLMDisabledError(
            f"stage '{stage}' (prompt '{prompt_id}') needs a model, but the LLM layer is off "
            "(--llm off); choose a backend with --llm"
        )


class ReplayBackend(_NeverSends):
    """`--llm replay:PATH`: answers come from the cache alone; nothing is ever sent.

    The client looks every request up first and reports a miss naming the stage and prompt;
    this backend is only reached if that lookup was bypassed.
    """

    name = "replay"

    def __init__(self, config: LLMConfig) -> None:
        self.path = config.resolved_cache_path
        if not self.path.exists():
            raise ConfigError(f"{self.path}: replay cache not found")

    def _refuse(self, stage: str, prompt_id: str) -> Exception:
        return TransportError(
            f"{self.path}: replay sends no requests (stage '{stage}', prompt '{prompt_id}')",
            retryable=False,
        )


def _openai(config: LLMConfig) -> Backend:
    from unidomain.llm.openai_backend import OpenAIEndpoints

    return OpenAIEndpoints(config)


def _scripted(config: LLMConfig) -> Backend:
    from unidomain.testing.scripted import Script, ScriptedBackend

    if config.script_path is None:
        raise ConfigError("the scripted backend needs a script file: --llm scripted:PATH")
    try:
        return ScriptedBackend(Script.load(config.script_path))
    except ConfigError:
        raise
    except InputError as exc:
        raise ConfigError(str(exc)) from None


# name -> factory. The order is the order of the --llm help text.
BACKENDS: Registry[BackendFactory] = Registry(
    "LLM backend",
    {"openai": _openai, "replay": ReplayBackend, "scripted": _scripted, "off": OffBackend},
    error=ConfigError,
)

# How each built-in backend's `--llm` spec takes its argument (others: NAME or NAME:ARG).
SPEC_FORMS: dict[str, str] = {
    "openai": "openai[:MODEL]",
    "replay": "replay:PATH",
    "scripted": "scripted:PATH",
    "off": "off",
}


def spec_forms() -> list[str]:
    """The accepted `--llm` spec forms, one per registered backend."""
    return [SPEC_FORMS.get(name, f"{name}[:ARG]") for name in BACKENDS]


def backend_help() -> str:
    """Help text of every `--llm` option, from the registry."""
    return f"LLM backend, one of: {', '.join(spec_forms())}."


def make_backend(config: LLMConfig) -> Backend:
    """The registered backend for `config.backend`; ConfigError when none is registered."""
    name = config.backend_name
    return BACKENDS.lookup(name)(config)


# The HTTP implementation is imported on first use, so the CLI starts without `openai`.
_LAZY = {"OpenAIBackend", "OpenAIEndpoints", "translate_error"}


def __getattr__(name: str) -> Any:
    """Names of `unidomain.llm.openai_backend`, loaded when first asked for."""
    if name in _LAZY:
        return getattr(importlib.import_module("unidomain.llm.openai_backend"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
