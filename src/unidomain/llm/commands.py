"""`unidomain llm ...`: one call through the LLM layer, for checking endpoints and for scripts."""

from __future__ import annotations

from pathlib import Path
from typing import Any, cast

import typer

llm_app = typer.Typer(
    name="llm",
    help="Talk to the configured language/vision model (cache, retries and ledger included).",
    no_args_is_help=True,
)


@llm_app.command("ask")
def ask(
    prompt: str = typer.Argument(..., help="The question to send."),
    image: list[Path] = typer.Option(
        [], "--image", "-i", help="Attach an image file (repeatable); resized to image_max_side."
    ),
    json_out: bool = typer.Option(
        False, "--json", help="Print one JSON object: the answer plus model, tokens and cache use."
    ),
    answer_json: bool = typer.Option(
        False,
        "--answer-json",
        help="Ask for a JSON answer (response_format, lenient parsing, repair turns) and print it.",
    ),
    stage: str = typer.Option("ask", "--stage", help="Stage name: selects per-stage settings."),
    system_prompt: str | None = typer.Option(None, "--system", help="A system message."),
    llm: str | None = typer.Option(
        None, "--llm", help="Backend: openai, openai:MODEL, replay:PATH, scripted:PATH or off."
    ),
    model: str | None = typer.Option(None, "--model", help="Model id (overrides config)."),
    base_url: str | None = typer.Option(None, "--base-url", help="OpenAI-compatible endpoint."),
    config_file: Path | None = typer.Option(
        None, "--config", help="TOML config file with an 'llm' table (default $UNIDOMAIN_CONFIG)."
    ),
    cache_mode: str | None = typer.Option(
        None, "--cache-mode", help="read-write, read-only, replay or off."
    ),
    temperature: float | None = typer.Option(None, "--temperature", help="Sampling temperature."),
    max_tokens: int | None = typer.Option(None, "--max-tokens", help="Output token limit."),
    run_dir: Path | None = typer.Option(
        None, "--run-dir", help="Append the call to DIR/trace.jsonl and totals to summary.json."
    ),
) -> None:
    """Send PROMPT (and images) to the model and print the answer."""
    from unidomain.console import print_json
    from unidomain.llm.client import LLMClient
    from unidomain.llm.config import load_config
    from unidomain.llm.messages import image_from_file, system, user

    config = load_config(
        config_file,
        spec=llm,
        overrides={
            "model": model,
            "base_url": base_url,
            "cache_mode": cache_mode,
            "temperature": temperature,
            "max_tokens": max_tokens,
        },
    )
    parts: list[Any] = [prompt]
    parts += [image_from_file(p, config.image_max_side) for p in image]
    messages = ([system(system_prompt)] if system_prompt else []) + [user(*parts)]
    with LLMClient(config, run_dir=run_dir) as client:
        try:
            answer: Any
            if answer_json:
                result = client.complete_json(messages, cast(Any, Any), stage=stage)
                answer = result.value
                record = client.ledger.records[-1]
                info = {
                    "cached": record.cache.value == "hit",
                    "attempts": result.attempts,
                    "prompt_id": result.prompt_id,
                    "model": record.model,
                }
            else:
                resp = client.complete(messages, stage=stage)
                answer = resp.text
                info = {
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
    if json_out:
        print_json(
            {
                "answer": answer,
                "stage": stage,
                **info,
                "tokens_in": totals["tokens_in"],
                "tokens_out": totals["tokens_out"],
                "requests_total": totals["requests"],
                "calls": totals["calls"],
            }
        )
    elif answer_json:
        print_json(answer)
    else:
        typer.echo(answer)


def register(app: typer.Typer) -> None:
    """Add the `llm` command group to the CLI."""
    app.add_typer(llm_app, name="llm")
