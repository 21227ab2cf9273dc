"""LLM and VLM layer: one client for OpenAI-compatible endpoints, with cache, retries and ledger."""

from unidomain.llm.cache import CacheMode, ResponseCache
from unidomain.llm.client import LLMClient, LLMResponse
from unidomain.llm.config import LLMConfig, load_config
from unidomain.llm.errors import (
    ExtractionError,
    LLMCallError,
    LLMDisabledError,
    LLMError,
    ReplayMissError,
    StructuredOutputError,
)
from unidomain.llm.messages import (
    Message,
    assistant,
    image_from_array,
    image_from_file,
    system,
    user,
)
from unidomain.llm.structured import (
    StructuredResult,
    StructuredStatus,
    extract_json,
    extract_pddl,
    extract_pddl_blocks,
)

__all__ = [
    "CacheMode",
    "ExtractionError",
    "LLMCallError",
    "LLMClient",
    "LLMConfig",
    "LLMDisabledError",
    "LLMError",
    "LLMResponse",
    "Message",
    "ReplayMissError",
    "ResponseCache",
    "StructuredOutputError",
    "StructuredResult",
    "StructuredStatus",
    "assistant",
    "extract_json",
    "extract_pddl",
    "extract_pddl_blocks",
    "image_from_array",
    "image_from_file",
    "load_config",
    "system",
    "user",
]
