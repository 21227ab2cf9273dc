"""`unidomain llm ...`: one call through the LLM layer, for checking endpoints and for scripts."""

from __future__ import annotations

from pathlib import Path

import typer

from unidomain.llm.backend import backend_help

llm_app = typer.Typer(
    name="llm",
    help="Talk to the configured language/vision model (cache, retries and ledger included).",
    no_args_is_help=True,
)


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
    llm: str | None = typer.Option(None, "--llm", help=backend_help()),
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
    """Send PROMPT (and images) to the model and print the answer.

    Exit codes: 0 answered; 1 the call failed (endpoint down, retries used up, no usable
    answer); 2 configuration or input (bad settings, no API key, missing file, replay miss).
    """
    from unidomain.console import print_json
    from unidomain.inputs import In, Out, check_paths, check_text
    from unidomain.llm.ask import ask as ask_once
    from unidomain.llm.config import load_config

    check_paths(
        [*(In(i, "file", "--image") for i in image), In(config_file, "file", "--config")],
        [Out(run_dir, "folder", "--run-dir", apart=False)],
    )
    prompt = check_text(prompt, "PROMPT")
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
    result = ask_once(
        config,
        prompt,
        images=image,
        system_prompt=system_prompt,
        stage=stage,
        answer_json=answer_json,
        run_dir=run_dir,
    )
    if json_out:
        print_json(result)
    elif answer_json:
        print_json(result["answer"])
    else:
        typer.echo(result["answer"])


llm_app.command("ask")(ask)


def register(app: typer.Typer) -> None:
    """Add the `llm` command group to the CLI."""
    app.add_typer(llm_app, name="llm")
