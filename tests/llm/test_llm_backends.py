"""The backend registry (a new backend is one class and one line) and `check_ready`."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import pytest
from llm_testutil import call_main

from unidomain.errors import ConfigError
from unidomain.llm import LLMClient, check_ready, load_config
from unidomain.llm.backend import BACKENDS, RawCompletion, backend_help, spec_forms
from unidomain.llm.config import LLMConfig, parse_spec
from unidomain.testing.scripted import payload_text


class ShoutBackend:
    """A whole new backend: answers with the request's text, upper-cased, ARG times."""

    name = "shout"

    def __init__(self, config: LLMConfig) -> None:
        self.times = int(config.backend_arg or "1")

    def send(
        self,
        payload: dict[str, Any],
        *,
        stage: str,  # noqa: ARG002
        prompt_id: str,  # noqa: ARG002
        timeout: float,  # noqa: ARG002
    ) -> RawCompletion:
        text = " ".join([payload_text(payload).upper()] * self.times)
        return RawCompletion(text, "stop", "shout-1", 1, 1)

    async def asend(
        self, payload: dict[str, Any], *, stage: str, prompt_id: str, timeout: float
    ) -> RawCompletion:
        return self.send(payload, stage=stage, prompt_id=prompt_id, timeout=timeout)

    def close(self) -> None:
        pass


@pytest.fixture
def shout(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(BACKENDS, "shout", ShoutBackend)  # the one registry line


@pytest.mark.usefixtures("shout")
def test_a_backend_registered_in_one_line_is_selectable(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    assert "shout[:ARG]" in backend_help() and "shout[:ARG]" in spec_forms()
    config = load_config(spec="shout:2", env={"UNIDOMAIN_CACHE_DIR": str(tmp_path)})
    assert config.backend == "shout" and config.backend_arg == "2"
    with LLMClient(config) as client:
        assert client.complete("hi there").text == "HI THERE HI THERE"
        assert client.complete("hi there").cached  # the cache works for any backend
    env = {"UNIDOMAIN_CACHE_DIR": str(tmp_path / "cli")}
    code, out, _ = call_main(["llm", "ask", "quiet", "--llm", "shout"], env, monkeypatch, capsys)
    assert (code, out) == (0, "QUIET\n")


def test_unknown_backend_lists_the_registry() -> None:
    with pytest.raises(ConfigError) as info:
        parse_spec("gpt5")
    message = str(info.value)
    assert "unknown LLM spec 'gpt5'" in message
    for form in ("openai[:MODEL]", "replay:PATH", "scripted:PATH", "off"):
        assert form in message
    with pytest.raises(ConfigError, match="'off' takes no argument"):
        parse_spec("off:now")


def test_llm_option_help_comes_from_the_registry(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = call_main(["llm", "ask", "--help"], {"COLUMNS": "300"}, monkeypatch, capsys)
    assert code == 0
    flat = " ".join(out.split())
    assert "openai[:MODEL], replay:PATH, scripted:PATH, off" in flat
    assert "Exit codes: 0 answered; 1 the call failed" in flat and "2 configuration" in flat


def _env(tmp_path: Path, **extra: str) -> dict[str, str]:
    return {"UNIDOMAIN_CACHE_DIR": str(tmp_path / "cache"), **extra}


def test_check_ready_no_key_is_immediate(tmp_path: Path) -> None:
    config = load_config(overrides={"base_url": "https://api.example.com/v1"}, env=_env(tmp_path))
    import unidomain.llm.openai_backend  # noqa: F401 - time the check, not the first import

    started = time.monotonic()
    with pytest.raises(ConfigError, match=r"no API key for https://api.example.com/v1: set \$"):
        check_ready(config, stage="fusion_judge")
    assert time.monotonic() - started < 1.5  # nothing was sent, nothing waited for (was 6 s)
    with LLMClient(config) as client, pytest.raises(ConfigError, match="no API key"):
        client.check_ready("grouping")


def test_check_ready_per_stage_endpoints(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    toml = tmp_path / "llm.toml"
    toml.write_text(
        '[llm]\nbase_url = "http://127.0.0.1:9/v1"\n'
        '[llm.stages.grounding]\nbase_url = "https://api.example.com/v1"\n'
        'api_key_env = "GROUNDING_KEY"\n'
    )
    monkeypatch.delenv("GROUNDING_KEY", raising=False)
    config = load_config(toml, env=_env(tmp_path))
    assert check_ready(config, stage=("ask", "fusion_judge")) is config  # local: no key needed
    with pytest.raises(ConfigError, match=r"\$GROUNDING_KEY"):
        check_ready(config, stage=["ask", "grounding"])
    monkeypatch.setenv("GROUNDING_KEY", "k-1234")
    check_ready(config, stage="grounding")


def test_check_ready_files(tmp_path: Path) -> None:
    bad = tmp_path / "script.json"
    bad.write_text('{"rules": [{"replies": "not a list"}]}')
    config = load_config(spec=f"scripted:{bad}", env=_env(tmp_path))
    with pytest.raises(ConfigError, match=r"script.json: rule 1: needs a \"replies\" list"):
        check_ready(config)
    with pytest.raises(ConfigError, match='needs a "replies" list'):
        LLMClient(config)  # construction validates too
    good = tmp_path / "good.json"
    good.write_text(json.dumps([{"replies": ["ok"]}]))
    check_ready(load_config(spec=f"scripted:{good}", env=_env(tmp_path)))
    with pytest.raises(ConfigError, match="replay cache not found"):
        check_ready(LLMConfig(backend="replay", cache_path=tmp_path / "missing.sqlite"))
    not_cache = tmp_path / "not-a-cache.sqlite"
    not_cache.write_text("hello")
    with pytest.raises(ConfigError, match="not a usable LLM cache"):
        check_ready(LLMConfig(backend="replay", cache_path=not_cache))
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    with pytest.raises(ConfigError, match="cannot create the LLM cache folder"):
        check_ready(LLMConfig(base_url="http://127.0.0.1:9/v1", cache_dir=blocker / "sub"))
    check_ready(LLMConfig(backend="off", cache_mode="off"))  # off is ready: it never calls
