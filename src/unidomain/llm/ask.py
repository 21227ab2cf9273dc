"""One question to the model, as `unidomain llm ask` asks it: the library side of the command."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, cast

from unidomain.llm.client import LLMClient
from unidomain.llm.config import LLMConfig
from unidomain.llm.messages import Message, image_from_file, system, user


def build_messages(
    prompt: str, images: Sequence[Path], system_prompt: str | None, image_max_side: int
) -> list[Message]:
    """The chat messages of one question: an optional system message, then the user turn."""
    parts: list[Any] = [prompt]
    parts += [image_from_file(p, image_max_side) for p in images]
    return ([system(system_prompt)] if system_prompt else []) + [user(*parts)]


def ask(
    config: LLMConfig,
    prompt: str,
    *,
    images: Sequence[Path] = (),
    system_prompt: str | None = None,
    stage: str = "ask",
    answer_json: bool = False,
    run_dir: Path | None = None,
) -> dict[str, Any]:
    """Ask once (text, or a JSON value with `answer_json`) and report how it went.

    Returns `{"answer", "stage", "cached", "prompt_id", "model", ...}` plus the run's token
    and request totals. With `run_dir`, the call is in its trace and its summary.json.
    Raises ConfigError before any request when the configuration cannot work.
    """
    messages = build_messages(prompt, images, system_prompt, config.image_max_side)
    with LLMClient(config, run_dir=run_dir) as client:
        client.check_ready(stage)
        try:
            info: dict[str, Any]
            if answer_json:
                result = client.complete_json(messages, cast(Any, Any), stage=stage)
                record = client.ledger.records[-1]
                info = {
                    "answer": result.value,
                    "cached": record.cache.value == "hit",
                    "attempts": result.attempts,
                    "prompt_id": result.prompt_id,
                    "model": record.model,
                }
            else:
                resp = client.complete(messages, stage=stage)
                info = {
                    "answer": resp.text,
                    "cached": resp.cached,
                    "requests": resp.requests,
                    "prompt_id": resp.prompt_id,
                    "model": resp.model,
                    "finish_reason": resp.finish_reason,
                }
        finally:
            if run_dir is not None:
                client.write_summary()
        totals = client.ledger.totals()
    return {
        **info,
        "stage": stage,
        "tokens_in": totals["tokens_in"],
        "tokens_out": totals["tokens_out"],
        "requests_total": totals["requests"],
        "calls": totals["calls"],
    }
