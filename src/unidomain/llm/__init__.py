"""LLM and VLM layer: one client for OpenAI-compatible endpoints, with cache, retries and ledger.

Names are loaded on first use so that importing the CLI does not import the `openai` package.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "CacheMode": "unidomain.llm.config",
    "LLMConfig": "unidomain.llm.config",
    "load_config": "unidomain.llm.config",
    "ResponseCache": "unidomain.llm.cache",
    "LLMClient": "unidomain.llm.client",
    "LLMResponse": "unidomain.llm.client",
    "check_ready": "unidomain.llm.client",
    "BACKENDS": "unidomain.llm.backend",
    "ExtractionError": "unidomain.llm.errors",
    "LLMCallError": "unidomain.llm.errors",
    "LLMDisabledError": "unidomain.llm.errors",
    "LLMError": "unidomain.llm.errors",
    "ReplayMissError": "unidomain.llm.errors",
    "StructuredOutputError": "unidomain.llm.errors",
    "Message": "unidomain.llm.messages",
    "assistant": "unidomain.llm.messages",
    "image_from_array": "unidomain.llm.messages",
    "image_from_file": "unidomain.llm.messages",
    "system": "unidomain.llm.messages",
    "user": "unidomain.llm.messages",
    "StructuredResult": "unidomain.llm.structured",
    "StructuredStatus": "unidomain.llm.structured",
    "extract_json": "unidomain.llm.structured",
    "extract_pddl": "unidomain.llm.structured",
    "extract_pddl_blocks": "unidomain.llm.structured",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    """Import the module that defines `name` when it is first asked for."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'unidomain.llm' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
