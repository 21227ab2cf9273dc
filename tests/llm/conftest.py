"""Fixtures for LLM-layer tests: a fake OpenAI-compatible server and clients pointed at it."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from unidomain.llm.client import LLMClient
from unidomain.testing.fakeserver import FakeOpenAIServer, client_for, fake_openai_server


@pytest.fixture
def fake_server() -> Iterator[FakeOpenAIServer]:
    """A running fake server with an empty script (add replies with `.add`)."""
    with fake_openai_server() as server:
        yield server


@pytest.fixture
def make_client(
    fake_server: FakeOpenAIServer, tmp_path: Path
) -> Iterator[Callable[..., LLMClient]]:
    """Factory: `make_client(**LLMConfig fields)` -> client on the fake server, cache in tmp."""
    made: list[LLMClient] = []

    def make(**settings: Any) -> LLMClient:
        settings.setdefault("cache_dir", tmp_path / "cache")
        cache_dir = settings.pop("cache_dir")
        client = client_for(fake_server, cache_dir, **settings)
        made.append(client)
        return client

    yield make
    for client in made:
        client.close()
