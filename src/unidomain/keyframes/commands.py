"""CLI command `unidomain keyframes`: extract keyframes from demonstrations."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer

from unidomain.executors.options import ADDRESS_OPTION, EXECUTOR_OPTION
from unidomain.keyframes.config import IMAGE_FORMATS, KeyframeConfig

if TYPE_CHECKING:
    from unidomain.keyframes.extract import KeyframeResult


def keyframes(
    inputs: list[Path] = typer.Argument(
        ..., metavar="INPUT...", show_default=False, help="Demonstrations (see above)."
    ),
    output: Path = typer.Option(..., "-o", "--output", help="Output folder DIR."),
    json_out: bool = typer.Option(False, "--json", help="Print per-input results as JSON."),
    window: int | None = typer.Option(
        None, "--window", "-k", min=0, help="Fixed window K (default: adaptive to length)."
    ),
    min_spacing: int = typer.Option(
        KeyframeConfig.min_spacing,
        "--min-spacing",
        min=0,
        help="Minimum frames between keyframes (0: no limit).",
    ),
    camera: str | None = typer.Option(
        None, "--camera", help="LeRobot camera key, or a unique part of it (default: first)."
    ),
    workers: int = typer.Option(1, "--workers", "-j", min=1, help="Worker processes."),
    executor: str = EXECUTOR_OPTION,
    address: str | None = ADDRESS_OPTION,
    image_format: str = typer.Option(
        KeyframeConfig.image_format,
        "--image-format",
        help=f"Keyframe image format, one of: {', '.join(IMAGE_FORMATS)}.",
    ),
    no_plot: bool = typer.Option(False, "--no-plot", help="Skip the energy-curve PNG."),
    allow_truncated: bool = typer.Option(
        False,
        "--allow-truncated",
        help="Keep a video that decodes fewer frames than its container announces, with a "
        "warning in the JSON and energy.json (default: that input fails).",
    ),
    force: bool = typer.Option(False, "--force", help="Redo inputs finished earlier."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress display."),
) -> None:
    """Extract keyframes from demonstrations (energy extrema in an adaptive window).

    A keyframe is a frame whose energy (sum of squared BT.601 luma) is the maximum or minimum
    within K frames on either side, K adaptive to the length.

    INPUT is a video (anything FFmpeg reads), a folder of frame images (natural order, all of
    one size: a frame of another size is an error naming it), an animated GIF, a folder of
    videos or frame folders, a LeRobot-format dataset (v2.x or v3.0; pick the camera with
    --camera), or a JSON/JSONL manifest of {id, instruction, path}.

    Per input, DIR/<id>/ gets keyframes/<frame index>.png, energy.json and energy.png.
    Finished inputs are skipped on rerun (DIR/status.jsonl); a bad input is reported on one
    'error:' line and the others go on. A video that decodes fewer frames than its container
    announces (a truncated file) is a bad input unless --allow-truncated is given.

    Exit codes: 0 every input succeeded; 2 any input failed, or bad arguments, or DIR cannot
    be written; 130 interrupted, 143 terminated (finished inputs are kept and skipped on
    rerun).

    Inputs run in a local process pool (--workers) or on a Ray cluster (--executor ray).
    """
    from unidomain.console import EXIT_USAGE, fail, print_json, progress
    from unidomain.errors import InputError
    from unidomain.executors.options import cli_options
    from unidomain.inputs import Out, check_overlap
    from unidomain.keyframes.batch import extract_batch
    from unidomain.keyframes.extract import ItemStatus

    try:
        # A missing or unreadable input is that input's failure (the others go on), and
        # extract_batch checks the output folder before any input; here: the output keeps
        # apart from every input there is.
        check_overlap([Out(output)], [i for i in inputs if i.exists()])
        config = KeyframeConfig(
            window=window,
            min_spacing=min_spacing,
            camera=camera,
            image_format=image_format.lower(),
            plot=not no_plot,
            decode_threads=0 if workers == 1 else 1,
            allow_truncated=allow_truncated,
        )
        failed = [False]

        def on_result(result: KeyframeResult) -> None:
            _report(result)
            failed[0] = failed[0] or result.status is ItemStatus.FAILED

        def shown(result: KeyframeResult) -> Any:
            # Only what is printed is kept of each result: its line, or its JSON.
            return result.to_json() if json_out else _row(result)

        with progress("keyframes", enabled=not quiet) as callback:
            lines = extract_batch(
                inputs,
                output,
                config,
                workers=workers,
                force=force,
                progress=callback,
                on_result=on_result,
                executor=cli_options(executor, address, workers),
                keep=shown,
            )
    except InputError as exc:
        fail(str(exc))
    if json_out:
        print_json(lines)
    else:
        from unidomain.console import print_table

        print_table(lines, header=("id", "frames", "K", "keyframes", "status", "output"))
    if failed[0]:
        raise typer.Exit(EXIT_USAGE)


def _report(result: KeyframeResult) -> None:
    # Through sys.stderr, not click: a live progress bar redirects it to print above the bar.
    from unidomain.keyframes.extract import ItemStatus

    if result.status is ItemStatus.FAILED:
        print(f"error: {result.error}", file=sys.stderr, flush=True)
    for warning in result.warnings:
        print(f"warning: {warning}", file=sys.stderr, flush=True)


def _row(r: KeyframeResult) -> tuple[object, ...]:
    """A result as a line of the table."""
    return (
        r.id,
        r.frames if r.frames is not None else "-",
        r.window if r.window is not None else "-",
        len(r.keyframes),
        r.status.value,
        r.output or (r.error or ""),
    )


def register(app: typer.Typer) -> None:
    """Add the `keyframes` command to the CLI."""
    app.command("keyframes")(keyframes)
