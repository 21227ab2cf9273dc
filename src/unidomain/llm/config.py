"""LLM configuration: defaults < TOML file < environment < CLI flags, with per-stage overrides."""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

from unidomain.errors import ConfigError, InputError
from unidomain.files import read_text_limited
from unidomain.llm.redact import redact

# Stages that may carry their own model settings. A dotted stage name ("baselines.saycan")
# inherits from its prefix ("baselines"), so each baseline can be tuned on its own.
STAGES: tuple[str, ...] = (
    "proposal",
    "revision",
    "test_problems",
    "verification",
    "fusion_judge",
    "grouping",
    "grounding",
    "baselines",
    "ask",
)

DEFAULT_BASE_URL = "https://api.openai.com/v1"
DEFAULT_MODEL = "gpt-4o-mini"
CACHE_FILENAME = "llm-cache.sqlite"
# Sent instead of a real key to endpoints on this machine: the openai client refuses to run
# without one, and local servers (vLLM, Ollama, llama.cpp) ignore it.
LOCAL_DUMMY_KEY = "unidomain-local-no-key"
# A response body larger than this is cut off with an error (a runaway or hostile server).
DEFAULT_MAX_RESPONSE_BYTES = 32 * 1024 * 1024
# Answers longer than this (UTF-8 bytes) are returned but not cached; the trace says so.
DEFAULT_CACHE_MAX_ANSWER_BYTES = 1024 * 1024


class BackendKind(str, Enum):
    """The built-in backends (`unidomain.llm.backend.BACKENDS` may register more by name)."""

    OPENAI = "openai"
    REPLAY = "replay"
    SCRIPTED = "scripted"
    OFF = "off"


class CacheMode(str, Enum):
    """How the response cache is used."""

    READ_WRITE = "read-write"
    READ_ONLY = "read-only"
    REPLAY = "replay"
    OFF = "off"


class JSONMode(str, Enum):
    """How structured output is requested from the server."""

    SCHEMA = "json_schema"  # OpenAI strict schemas, Ollama, vLLM
    OBJECT_SCHEMA = "json_object_schema"  # llama.cpp: json_object with a "schema" (a grammar)
    OBJECT = "json_object"  # JSON syntax only, no schema
    PROMPT = "prompt"  # no response_format: the prompt asks for JSON, we read it leniently
    AUTO = "auto"  # probe the endpoint once (cached) and use the strongest mode it enforces


@dataclass(frozen=True)
class Price:
    """USD per million tokens, input (prompt) and output (completion)."""

    input_per_mtok: float
    output_per_mtok: float

    def cost(self, tokens_in: int, tokens_out: int) -> float:
        """Cost in USD of one call."""
        return (tokens_in * self.input_per_mtok + tokens_out * self.output_per_mtok) / 1e6


@dataclass(frozen=True)
class StageOverride:
    """Settings one stage changes; None keeps the global value."""

    model: str | None = None
    base_url: str | None = None
    api_key_env: str | None = None
    temperature: float | None = None
    max_tokens: int | None = None
    timeout: float | None = None
    json_mode: JSONMode | None = None


@dataclass(frozen=True)
class StageSettings:
    """Fully resolved settings for one call's stage."""

    stage: str
    model: str
    base_url: str
    api_key_env: str
    temperature: float
    max_tokens: int
    timeout: float
    json_mode: JSONMode


def default_cache_dir(env: Mapping[str, str] | None = None) -> Path:
    """$UNIDOMAIN_CACHE_DIR, else $XDG_CACHE_HOME/unidomain, else ~/.cache/unidomain."""
    env = os.environ if env is None else env
    if env.get("UNIDOMAIN_CACHE_DIR"):
        return Path(env["UNIDOMAIN_CACHE_DIR"]).expanduser()
    if env.get("XDG_CACHE_HOME"):
        return Path(env["XDG_CACHE_HOME"]).expanduser() / "unidomain"
    return Path.home() / ".cache" / "unidomain"


def is_local_url(url: str) -> bool:
    """True for endpoints on this machine (localhost, 127.0.0.0/8, ::1)."""
    host = (urlparse(url).hostname or "").lower()
    return host in {"localhost", "::1"} or host.startswith("127.")


@dataclass(frozen=True)
class LLMConfig:
    """Resolved configuration of the LLM layer; `load_config` builds it from all sources."""

    # A BackendKind, or the name of another backend registered in backend.BACKENDS.
    backend: BackendKind | str = BackendKind.OPENAI
    # The ARG of `--llm NAME:ARG` for registered backends other than the built-in ones.
    backend_arg: str | None = None
    script_path: Path | None = None
    base_url: str = DEFAULT_BASE_URL
    model: str = DEFAULT_MODEL
    api_key_env: str = "OPENAI_API_KEY"
    temperature: float = 0.0
    max_tokens: int = 2048
    # Newer hosted reasoning models only accept "max_completion_tokens".
    token_limit_param: str = "max_tokens"
    # Wall-clock seconds for one HTTP request, from connecting to the body's last byte.
    timeout: float = 120.0
    max_response_bytes: int = DEFAULT_MAX_RESPONSE_BYTES
    cache_max_answer_bytes: int = DEFAULT_CACHE_MAX_ANSWER_BYTES
    seed: int | None = None
    json_mode: JSONMode = JSONMode.OBJECT
    json_attempts: int = 3
    max_attempts: int = 6
    # Wall-clock seconds for a whole call, every attempt and wait included (None: bounded by
    # max_attempts x timeout plus backoff only). Attempts are cut short to meet it.
    call_deadline: float | None = None
    backoff_base: float = 1.0
    backoff_max: float = 60.0
    retry_after_max: float = 300.0
    max_concurrency: int = 4
    requests_per_minute: float | None = None
    image_max_side: int = 1024
    # False for a text-only model: image parts are never sent (the scene goes as text).
    vision: bool = True
    # The model's context window in tokens (None: asked from the server, else unknown).
    context_length: int | None = None
    cache_mode: CacheMode = CacheMode.READ_WRITE
    cache_dir: Path = field(default_factory=default_cache_dir)
    cache_path: Path | None = None
    prices: Mapping[str, Price] = field(default_factory=dict)
    stages: Mapping[str, StageOverride] = field(default_factory=dict)
    sources: tuple[str, ...] = ("defaults",)

    def __post_init__(self) -> None:
        # Accept plain strings from Python callers for the enum fields.
        if not isinstance(self.backend, BackendKind):
            try:
                object.__setattr__(self, "backend", BackendKind(self.backend))
            except ValueError:
                object.__setattr__(self, "backend", str(self.backend))
        for name, kind in (
            ("cache_mode", CacheMode),
            ("json_mode", JSONMode),
        ):
            value = getattr(self, name)
            if not isinstance(value, kind):
                object.__setattr__(self, name, kind(value))
        for name in ("cache_dir", "cache_path", "script_path"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, Path):
                object.__setattr__(self, name, Path(value))
        if self.cache_path is None:  # derived default
            object.__setattr__(self, "cache_path", self.cache_dir / CACHE_FILENAME)
        if self.backend is BackendKind.REPLAY:
            object.__setattr__(self, "cache_mode", CacheMode.REPLAY)
        if self.backend is BackendKind.OFF:  # off means no model at all: no cached answers either
            object.__setattr__(self, "cache_mode", CacheMode.OFF)

    @property
    def backend_name(self) -> str:
        """The backend's registry name."""
        return self.backend.value if isinstance(self.backend, BackendKind) else self.backend

    @property
    def resolved_cache_path(self) -> Path:
        """The cache database file."""
        assert self.cache_path is not None
        return self.cache_path

    def for_stage(self, stage: str) -> StageSettings:
        """Settings for `stage`: global values, then its prefixes' overrides, then its own."""
        values: dict[str, Any] = {
            "model": self.model,
            "base_url": self.base_url,
            "api_key_env": self.api_key_env,
            "temperature": self.temperature,
            "max_tokens": self.max_tokens,
            "timeout": self.timeout,
            "json_mode": self.json_mode,
        }
        parts = stage.split(".")
        for i in range(1, len(parts) + 1):
            override = self.stages.get(".".join(parts[:i]))
            if override is None:
                continue
            for name, value in dataclasses.asdict(override).items():
                if value is not None:
                    values[name] = value
        return StageSettings(stage=stage, **values)

    def api_key(self, stage: str = "ask") -> str | None:
        """The key from the stage's key variable, a dummy for local endpoints, or None."""
        settings = self.for_stage(stage)
        key = os.environ.get(settings.api_key_env)
        if key:
            return key
        if is_local_url(settings.base_url):
            return LOCAL_DUMMY_KEY
        return None

    def price_for(self, model: str) -> Price | None:
        """The price of `model`, if the table lists it."""
        return self.prices.get(model)

    def describe(self) -> dict[str, Any]:
        """JSON-able view for doctor and run config files; shows whether a key is set, never it."""
        out: dict[str, Any] = {
            "backend": self.backend_name,
            "backend_arg": self.backend_arg,
            "script_path": str(self.script_path) if self.script_path else None,
            "base_url": redact(self.base_url),
            "model": self.model,
            "api_key_env": self.api_key_env,
            "api_key_set": bool(os.environ.get(self.api_key_env)),
            "temperature": self.temperature,
            "max_tokens": self.max_tokens,
            "timeout_s": self.timeout,
            "max_response_bytes": self.max_response_bytes,
            "cache_max_answer_bytes": self.cache_max_answer_bytes,
            "seed": self.seed,
            "json_mode": self.json_mode.value,
            "json_attempts": self.json_attempts,
            "max_attempts": self.max_attempts,
            "call_deadline_s": self.call_deadline,
            "backoff_base_s": self.backoff_base,
            "max_concurrency": self.max_concurrency,
            "requests_per_minute": self.requests_per_minute,
            "image_max_side": self.image_max_side,
            "vision": self.vision,
            "context_length": self.context_length,
            "cache_mode": self.cache_mode.value,
            "cache_path": str(self.resolved_cache_path),
            "priced_models": sorted(self.prices),
            "sources": list(self.sources),
        }
        stages = {}
        for name in sorted(self.stages):
            override = {
                k: (v.value if isinstance(v, Enum) else redact(v) if k == "base_url" else v)
                for k, v in dataclasses.asdict(self.stages[name]).items()
                if v is not None
            }
            stages[name] = override
        out["stages"] = stages
        return out


# ---------------------------------------------------------------------------------------------
# Loading


def _to_float(value: Any) -> float:
    if isinstance(value, bool):
        raise ValueError("expected a number")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError("expected a number") from None


def _to_int(value: Any) -> int:
    if isinstance(value, bool) or (isinstance(value, float) and not value.is_integer()):
        raise ValueError("expected an integer")
    try:
        return int(value)
    except (TypeError, ValueError):
        raise ValueError("expected an integer") from None


def _to_str(value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        raise ValueError("expected a non-empty string")
    return value.strip()


def _to_optional_float(value: Any) -> float | None:
    if value in (None, "", "none", "off", 0, "0"):
        return None
    return _to_float(value)


def _to_optional_int(value: Any) -> int | None:
    if value in (None, "", "none"):
        return None
    return _to_int(value)


def _to_bool(value: Any) -> bool:
    if isinstance(value, bool):
        return value
    text = str(value).strip().lower()
    if text in ("1", "true", "yes", "on"):
        return True
    if text in ("0", "false", "no", "off"):
        return False
    raise ValueError("expected true or false")


def _to_path(value: Any) -> Path:
    return Path(_to_str(value)).expanduser()


def _enum(kind: type[Enum]) -> Callable[[Any], Any]:
    def convert(value: Any) -> Any:
        try:
            return kind(
                str(value).strip().lower().replace("_", "-")
                if kind is CacheMode
                else str(value).strip().lower()
            )
        except ValueError:
            choices = ", ".join(m.value for m in kind)
            raise ValueError(f"expected one of {choices}") from None

    return convert


def _token_param(value: Any) -> str:
    text = _to_str(value)
    if text not in ("max_tokens", "max_completion_tokens"):
        raise ValueError("expected max_tokens or max_completion_tokens")
    return text


def _anything(_value: Any) -> bool:
    """A check that accepts every converted value."""
    return True


# field -> (converter, check, what the check requires)
_FIELDS: dict[str, tuple[Callable[[Any], Any], Callable[[Any], bool], str]] = {
    "base_url": (_to_str, lambda v: v.startswith(("http://", "https://")), "an http(s) URL"),
    "model": (_to_str, _anything, ""),
    "api_key_env": (_to_str, lambda v: v.replace("_", "").isalnum(), "a variable name"),
    "temperature": (_to_float, lambda v: 0.0 <= v <= 2.0, "between 0 and 2"),
    "max_tokens": (_to_int, lambda v: v > 0, "positive"),
    "token_limit_param": (_token_param, _anything, ""),
    "timeout": (_to_float, lambda v: v > 0, "positive"),
    "max_response_bytes": (_to_int, lambda v: v >= 1024, "at least 1024"),
    "cache_max_answer_bytes": (_to_int, lambda v: v >= 0, "non-negative"),
    "seed": (_to_optional_int, _anything, ""),
    "json_mode": (_enum(JSONMode), _anything, ""),
    "json_attempts": (_to_int, lambda v: v >= 1, "at least 1"),
    "max_attempts": (_to_int, lambda v: v >= 1, "at least 1"),
    "call_deadline": (_to_optional_float, lambda v: v is None or v > 0, "positive"),
    "backoff_base": (_to_float, lambda v: v >= 0, "non-negative"),
    "backoff_max": (_to_float, lambda v: v >= 0, "non-negative"),
    "retry_after_max": (_to_float, lambda v: v >= 0, "non-negative"),
    "max_concurrency": (_to_int, lambda v: v >= 1, "at least 1"),
    "requests_per_minute": (_to_optional_float, lambda v: v is None or v > 0, "positive"),
    "image_max_side": (_to_int, lambda v: v >= 16, "at least 16"),
    "vision": (_to_bool, _anything, ""),
    "context_length": (_to_optional_int, lambda v: v is None or v >= 256, "at least 256"),
    "cache_mode": (_enum(CacheMode), _anything, ""),
    "cache_dir": (_to_path, _anything, ""),
    "cache_path": (_to_path, _anything, ""),
}
_STAGE_FIELDS = (
    "model",
    "base_url",
    "api_key_env",
    "temperature",
    "max_tokens",
    "timeout",
    "json_mode",
)
# Environment variables besides UNIDOMAIN_LLM_<FIELD>; later entries win.
_ENV_ALIASES: tuple[tuple[str, str], ...] = (
    ("OPENAI_BASE_URL", "base_url"),
    ("UNIDOMAIN_CACHE_DIR", "cache_dir"),
    ("UNIDOMAIN_LLM_RPM", "requests_per_minute"),
    ("UNIDOMAIN_LLM_CACHE", "cache_path"),
)


def _convert(name: str, value: Any, origin: str) -> Any:
    converter, check, need = _FIELDS[name]
    try:
        converted = converter(value)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{origin}: {name}: {exc}, got {value!r}") from None
    if converted is not None and not check(converted):
        raise ConfigError(f"{origin}: {name}: must be {need}, got {value!r}")
    return converted


def parse_spec(spec: str, origin: str = "--llm") -> dict[str, Any]:
    """Turn an `--llm` spec (openai, openai:MODEL, replay:PATH, scripted:PATH, off, or any
    backend registered in `unidomain.llm.backend.BACKENDS`, as NAME or NAME:ARG) into values."""
    from unidomain.llm.backend import BACKENDS, spec_forms

    text = spec.strip()
    kind, _, arg = text.partition(":")
    kind = kind.strip().lower()
    if kind not in BACKENDS:
        raise ConfigError(
            f"{origin}: unknown LLM spec '{text}' (use one of: {', '.join(spec_forms())})"
        )
    if kind == "openai":
        return {"backend": BackendKind.OPENAI, **({"model": arg} if arg else {})}
    if kind == "off":
        if arg:
            raise ConfigError(f"{origin}: 'off' takes no argument, got '{text}'")
        return {"backend": BackendKind.OFF}
    if kind in ("replay", "scripted"):
        if not arg:
            raise ConfigError(f"{origin}: '{text}' needs a path, e.g. {kind}:PATH")
        path = Path(arg).expanduser()
        if kind == "scripted":
            return {"backend": BackendKind.SCRIPTED, "script_path": path}
        if path.is_dir():
            path = path / CACHE_FILENAME
        return {"backend": BackendKind.REPLAY, "cache_path": path, "cache_mode": CacheMode.REPLAY}
    return {"backend": kind, "backend_arg": arg or None}


def _load_toml(path: Path) -> dict[str, Any]:
    """The parsed TOML file; ConfigError naming the file when it cannot be read."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10: the same parser as the tomli package
        try:
            import tomli as tomllib
        except ModuleNotFoundError:
            raise ConfigError(
                f"{path}: reading TOML needs Python 3.11+ or the tomli package"
            ) from None
    try:
        if not path.exists():
            raise ConfigError(f"{path}: config file not found")
        return tomllib.loads(read_text_limited(path))
    except InputError as exc:
        raise ConfigError(str(exc)) from None
    except RecursionError:
        raise ConfigError(f"{path}: invalid TOML: nested too deeply") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: invalid TOML: {exc}") from None


def _read_file(path: Path) -> tuple[dict[str, Any], dict[str, StageOverride], dict[str, Price]]:
    raw = _load_toml(path)
    table = raw.get("llm", {})
    if not isinstance(table, dict):
        raise ConfigError(f"{path}: [llm] must be a table")
    values: dict[str, Any] = {}
    stages: dict[str, StageOverride] = {}
    prices: dict[str, Price] = {}
    for key, value in table.items():
        origin = f"{path}: [llm]"
        if key == "llm":
            values.update(parse_spec(str(value), f"{origin} llm"))
        elif key == "stages":
            if not isinstance(value, dict):
                raise ConfigError(f"{path}: [llm.stages] must be a table")
            _read_stages(path, value, "", stages)
        elif key == "prices":
            prices.update(_read_prices(path, value))
        elif key in _FIELDS:
            values[key] = _convert(key, value, origin)
        else:
            raise ConfigError(f"{origin}: unknown key '{key}'")
    return values, stages, prices


def _read_stages(
    path: Path, table: dict[str, Any], prefix: str, out: dict[str, StageOverride]
) -> None:
    for name, body in table.items():
        full = f"{prefix}{name}"
        if not prefix and name not in STAGES:
            raise ConfigError(
                f"{path}: [llm.stages.{name}]: unknown stage (known: {', '.join(STAGES)})"
            )
        if not isinstance(body, dict):
            raise ConfigError(f"{path}: [llm.stages.{full}] must be a table")
        fields: dict[str, Any] = {}
        for key, value in body.items():
            if isinstance(value, dict):
                _read_stages(path, {key: value}, f"{full}.", out)
            elif key in _STAGE_FIELDS:
                fields[key] = _convert(key, value, f"{path}: [llm.stages.{full}]")
            else:
                raise ConfigError(f"{path}: [llm.stages.{full}]: unknown key '{key}'")
        out[full] = StageOverride(**fields)


def _read_prices(path: Path, table: Any) -> dict[str, Price]:
    if not isinstance(table, dict):
        raise ConfigError(f"{path}: [llm.prices] must be a table")
    prices = {}
    for model, body in table.items():
        origin = f'{path}: [llm.prices."{model}"]'
        if not isinstance(body, dict) or set(body) != {"input", "output"}:
            raise ConfigError(f"{origin}: expected {{input = USD/Mtok, output = USD/Mtok}}")
        try:
            price = Price(_to_float(body["input"]), _to_float(body["output"]))
        except (TypeError, ValueError):
            raise ConfigError(f"{origin}: prices must be numbers") from None
        if price.input_per_mtok < 0 or price.output_per_mtok < 0:
            raise ConfigError(f"{origin}: prices must be non-negative")
        prices[model] = price
    return prices


def _from_env(env: Mapping[str, str]) -> dict[str, Any]:
    values: dict[str, Any] = {}
    for var, name in _ENV_ALIASES[:2]:
        if env.get(var):
            values[name] = _convert(name, env[var], f"environment {var}")
    for name in _FIELDS:
        var = f"UNIDOMAIN_LLM_{name.upper()}"
        if env.get(var):
            values[name] = _convert(name, env[var], f"environment {var}")
    for var, name in _ENV_ALIASES[2:]:
        if env.get(var):
            values[name] = _convert(name, env[var], f"environment {var}")
    if env.get("UNIDOMAIN_LLM"):
        values.update(parse_spec(env["UNIDOMAIN_LLM"], "environment UNIDOMAIN_LLM"))
    return values


def load_config(
    config_file: Path | None = None,
    *,
    spec: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    env: Mapping[str, str] | None = None,
) -> LLMConfig:
    """Resolve the configuration: defaults < TOML file < environment < `spec` and `overrides`.

    `config_file` defaults to $UNIDOMAIN_CONFIG when set. `overrides` are CLI flag values by
    field name; None values are ignored so unset flags keep lower layers.
    """
    env = os.environ if env is None else env
    values: dict[str, Any] = {"cache_dir": default_cache_dir(env)}
    stages: dict[str, StageOverride] = {}
    prices: dict[str, Price] = {}
    sources = ["defaults"]
    if config_file is None and env.get("UNIDOMAIN_CONFIG"):
        config_file = Path(env["UNIDOMAIN_CONFIG"]).expanduser()
    if config_file is not None:
        file_values, stages, prices = _read_file(config_file)
        values.update(file_values)
        sources.append(f"file:{config_file}")
    env_values = _from_env(env)
    if env_values:
        values.update(env_values)
        sources.append("env")
    flag_values: dict[str, Any] = {}
    for name, value in (overrides or {}).items():
        if value is None:
            continue
        if name not in _FIELDS:
            raise ConfigError(f"unknown LLM setting '{name}'")
        flag_values[name] = _convert(name, value, f"--{name.replace('_', '-')}")
    if spec:
        flag_values.update(parse_spec(spec))
    if flag_values:
        values.update(flag_values)
        sources.append("flags")
    # The cache path is derived from the cache dir unless some layer set it explicitly.
    config = LLMConfig(prices=prices, stages=stages, sources=tuple(sources), **values)
    if config.backend is BackendKind.SCRIPTED and config.script_path is None:
        raise ConfigError("the scripted backend needs a script file: --llm scripted:PATH")
    if config.backend is BackendKind.REPLAY and not config.resolved_cache_path.exists():
        raise ConfigError(f"{config.resolved_cache_path}: replay cache not found")
    from unidomain.llm.redact import register_url_secrets

    for url in {config.base_url, *(config.for_stage(s).base_url for s in config.stages)}:
        register_url_secrets(url)
    return config
