"""Doctor section "llm": the resolved configuration (never the key) and an optional ping."""

from __future__ import annotations

import time
from typing import Any

import unidomain.doctor
from unidomain.errors import UnidomainError


def check(ping: bool) -> dict[str, Any]:
    """Resolved LLM settings; with `ping`, list the endpoint's models and time the request."""
    from unidomain.llm.config import BackendKind, load_config
    from unidomain.llm.redact import redact

    try:
        config = load_config()
    except UnidomainError as exc:
        return {"ok": False, "error": str(exc)}
    report: dict[str, Any] = {"ok": True, **config.describe()}
    from unidomain.llm.client import check_ready

    try:  # what a run would refuse at its start: no key, unusable cache or script
        check_ready(config, stage=("ask", *sorted(config.stages)))
        report["ready"] = "ok"
    except UnidomainError as exc:  # one state: a configuration a run would refuse is not ok
        report.update(ok=False, ready=str(exc))
    if config.backend is BackendKind.REPLAY:
        report["cache_exists"] = config.resolved_cache_path.exists()
    if not ping:
        return report
    if config.backend is not BackendKind.OPENAI:
        report["ping"] = f"skipped: backend is {config.backend_name}"
        return report
    key = config.api_key()
    if key is None:
        report.update(ok=False, ping=f"no API key: ${config.api_key_env} is not set")
        return report
    from unidomain.llm.errors import TransportError
    from unidomain.llm.openai_backend import OpenAIBackend

    backend = OpenAIBackend(config.base_url, key, config.timeout)
    started = time.monotonic()
    try:
        models = backend.list_models(timeout=min(config.timeout, 10.0))
    except TransportError as exc:
        report.update(ok=False, ping=f"failed: {redact(exc.reason, [key])}")
        return report
    finally:
        backend.close()
    report["ping"] = f"ok in {time.monotonic() - started:.3f} s, {len(models)} model(s)"
    report["model_listed"] = config.model in models
    report["structured_output"] = _probe(config)
    return report


def _probe(config: Any) -> dict[str, Any]:
    """What the endpoint does with each structured-output form (a cached probe)."""
    from unidomain.llm.client import LLMClient

    try:
        with LLMClient(config) as client:
            return client.probe_structured().to_json()
    except UnidomainError as exc:
        return {"mode": None, "error": str(exc)}


unidomain.doctor.add_section("llm", check)
