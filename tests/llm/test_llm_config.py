"""Configuration precedence, per-stage overrides, --llm specs and clear errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from unidomain.errors import ConfigError
from unidomain.llm.config import (
    CACHE_FILENAME,
    LOCAL_DUMMY_KEY,
    BackendKind,
    CacheMode,
    JSONMode,
    LLMConfig,
    load_config,
    parse_spec,
)

TOML = """
[planner]
time_limit = 30   # another stage's table is ignored

[llm]
model = "file-model"
base_url = "http://file.example/v1"
temperature = 0.7
max_tokens = 512
timeout = 30

[llm.stages.proposal]
model = "vision-large"
max_tokens = 4096

[llm.stages.baselines]
temperature = 0.2

[llm.stages.baselines.saycan]
model = "saycan-model"

[llm.prices."file-model"]
input = 0.5
output = 1.5
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "unidomain.toml"
    path.write_text(text)
    return path


def test_file_then_env_then_flags(tmp_path: Path) -> None:
    path = write(tmp_path, TOML)
    only_file = load_config(path, env={})
    assert only_file.model == "file-model"
    assert (only_file.temperature, only_file.max_tokens) == (0.7, 512)
    assert only_file.base_url == "http://file.example/v1"

    env = {"OPENAI_BASE_URL": "http://env.example/v1", "UNIDOMAIN_LLM_TEMPERATURE": "0.3"}
    with_env = load_config(path, env=env)
    assert with_env.base_url == "http://env.example/v1"
    assert with_env.temperature == 0.3
    assert with_env.model == "file-model"

    # UNIDOMAIN_LLM_BASE_URL beats the generic OPENAI_BASE_URL.
    both = load_config(path, env={**env, "UNIDOMAIN_LLM_BASE_URL": "http://ours.example/v1"})
    assert both.base_url == "http://ours.example/v1"

    flags = load_config(
        path,
        env=env,
        overrides={"temperature": 1.0, "model": None, "base_url": "http://flag.example/v1"},
    )
    assert flags.temperature == 1.0
    assert flags.model == "file-model"  # a None flag keeps the lower layer
    assert flags.base_url == "http://flag.example/v1"
    assert flags.sources == ("defaults", f"file:{path}", "env", "flags")


def test_stage_overrides_inherit_through_dotted_names(tmp_path: Path) -> None:
    config = load_config(write(tmp_path, TOML), env={})
    proposal = config.for_stage("proposal")
    assert proposal.model == "vision-large"
    assert (proposal.max_tokens, proposal.temperature) == (4096, 0.7)
    revision = config.for_stage("revision")
    assert (revision.model, revision.max_tokens) == ("file-model", 512)
    saycan = config.for_stage("baselines.saycan")
    assert (saycan.model, saycan.temperature) == ("saycan-model", 0.2)
    other = config.for_stage("baselines.llm_only")
    assert (other.model, other.temperature) == ("file-model", 0.2)
    assert config.prices["file-model"].cost(1_000_000, 2_000_000) == pytest.approx(3.5)


def test_config_file_from_environment(tmp_path: Path) -> None:
    path = write(tmp_path, TOML)
    assert load_config(env={"UNIDOMAIN_CONFIG": str(path)}).model == "file-model"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("[llm]\ntemperature = 'hot'\n", r"toml: \[llm\]: temperature: expected a number"),
        ("[llm]\ntemperature = 3\n", "temperature: must be between 0 and 2"),
        ("[llm]\nmodle = 'x'\n", "unknown key 'modle'"),
        ("[llm.stages.propsal]\nmodel = 'x'\n", "unknown stage"),
        ("[llm.stages.proposal]\ncolour = 'x'\n", r"\[llm.stages.proposal\]: unknown key 'colour'"),
        ("[llm]\nmax_tokens = 1.5\n", "max_tokens: expected an integer"),
        ("[llm.prices.m]\ninput = 1\n", "expected {input = USD/Mtok"),
        ("[llm\nmodel = 'x'\n", "invalid TOML"),
        ("[llm]\nbase_url = 'ftp://x'\n", "base_url: must be an http"),
    ],
)
def test_bad_file_values_name_file_and_key(tmp_path: Path, text: str, expected: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(ConfigError, match=expected) as info:
        load_config(path, env={})
    assert str(path) in str(info.value)


def test_bad_env_and_flag_values_name_their_source(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="environment UNIDOMAIN_LLM_MAX_TOKENS: max_tokens"):
        load_config(env={"UNIDOMAIN_LLM_MAX_TOKENS": "many"})
    with pytest.raises(ConfigError, match="--cache-mode: cache_mode: expected one of"):
        load_config(env={}, overrides={"cache_mode": "sometimes"})
    with pytest.raises(ConfigError, match="config file not found"):
        load_config(tmp_path / "missing.toml", env={})


def test_specs(tmp_path: Path) -> None:
    assert parse_spec("openai") == {"backend": BackendKind.OPENAI}
    assert parse_spec("openai:gpt-x") == {"backend": BackendKind.OPENAI, "model": "gpt-x"}
    assert parse_spec("off") == {"backend": BackendKind.OFF}
    assert parse_spec(f"scripted:{tmp_path}/s.json")["script_path"] == tmp_path / "s.json"
    # A directory means the cache file inside it.
    assert parse_spec(f"replay:{tmp_path}")["cache_path"] == tmp_path / CACHE_FILENAME
    with pytest.raises(ConfigError, match="unknown LLM spec 'gpt4'"):
        parse_spec("gpt4")
    with pytest.raises(ConfigError, match="needs a path"):
        parse_spec("replay:")
    with pytest.raises(ConfigError, match="replay cache not found"):
        load_config(spec=f"replay:{tmp_path}/nothing.sqlite", env={})


def test_replay_spec_forces_replay_cache_mode(tmp_path: Path) -> None:
    db = tmp_path / "c.sqlite"
    db.write_bytes(b"")
    config = load_config(spec=f"replay:{db}", env={"UNIDOMAIN_LLM_CACHE_MODE": "read-write"})
    assert config.backend is BackendKind.REPLAY
    assert config.cache_mode is CacheMode.REPLAY
    assert config.resolved_cache_path == db


def test_env_spec_and_cache_dir(tmp_path: Path) -> None:
    config = load_config(
        env={
            "UNIDOMAIN_LLM": "off",
            "UNIDOMAIN_CACHE_DIR": str(tmp_path),
            "UNIDOMAIN_LLM_JSON_MODE": "json_schema",
        }
    )
    assert config.backend is BackendKind.OFF
    assert config.resolved_cache_path == tmp_path / CACHE_FILENAME
    assert config.json_mode is JSONMode.SCHEMA


def test_key_is_read_at_use_and_never_described(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MY_KEY", "sk-verysecret-123456")
    config = LLMConfig(api_key_env="MY_KEY")
    assert config.api_key() == "sk-verysecret-123456"
    described = config.describe()
    assert described["api_key_set"] is True
    assert "sk-verysecret" not in repr(described)
    monkeypatch.delenv("MY_KEY")
    assert config.api_key() is None  # hosted endpoint: no dummy
    assert LLMConfig(api_key_env="MY_KEY", base_url="http://127.0.0.1:9/v1").api_key() == (
        LOCAL_DUMMY_KEY
    )
    assert config.describe()["api_key_set"] is False


def test_size_limits_are_settings(tmp_path: Path) -> None:
    default = LLMConfig()
    assert default.max_response_bytes == 32 * 1024 * 1024
    assert default.cache_max_answer_bytes == 1024 * 1024
    toml = tmp_path / "llm.toml"
    toml.write_text("[llm]\nmax_response_bytes = 4096\ncache_max_answer_bytes = 0\n")
    config = load_config(toml, env={"UNIDOMAIN_LLM_MAX_RESPONSE_BYTES": "8192"})
    assert (config.max_response_bytes, config.cache_max_answer_bytes) == (8192, 0)
    assert config.describe()["cache_max_answer_bytes"] == 0
    with pytest.raises(ConfigError, match="max_response_bytes: must be at least 1024, got 10"):
        load_config(overrides={"max_response_bytes": 10}, env={})
