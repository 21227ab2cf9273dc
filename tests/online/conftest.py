"""Fixtures for online-planning tests: a fake OpenAI-compatible server scripted by stage."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from unidomain.testing.fakeserver import FakeOpenAIServer, fake_openai_server


@pytest.fixture
def grounding_server() -> Iterator[FakeOpenAIServer]:
    """A running fake server with an empty script."""
    with fake_openai_server() as server:
        yield server
