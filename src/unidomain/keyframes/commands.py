"""CLI command `unidomain keyframes`: extract keyframes from demonstrations."""

from __future__ import annotations

from pathlib import Path

import typer

HELP = (
    "Extract keyframes from demonstrations: frames whose energy (sum of squared BT.601 luma) "
    "is the maximum or minimum within K frames on either side, K adaptive to the length.\n\n"
    "INPUT is a video (anything FFmpeg reads), a folder of frame images (natural order), an "
    "animated GIF, a folder of videos or frame folders, a LeRobot-format dataset (v2.x or v3.0; "
    "pick the camera with --camera), or a JSON/JSONL manifest of {id, instruction, path}.\n\n"
    "Per input, DIR/<id>/ gets keyframes/<frame index>.png, energy.json and energy.png. "
    "Finished inputs are skipped on rerun (DIR/status.jsonl); a bad input is reported and the "
    "others go on. Exit 0 when every input succeeded, 2 when any input could not be used."
)


def register(app: typer.Typer) -> None:
    """Add the `keyframes` command to the CLI."""

    @app.command("keyframes", help=HELP)
    def keyframes(
        inputs: list[Path] = typer.Argument(..., metavar="INPUT...", help="Demonstrations."),
        output: Path = typer.Option(..., "-o", "--output", help="Output folder DIR."),
        json_out: bool = typer.Option(False, "--json", help="Print per-input results as JSON."),
        window: int | None = typer.Option(
            None, "--window", "-k", min=0, help="Fixed window K (default: adaptive to length)."
        ),
        min_spacing: int = typer.Option(
            0, "--min-spacing", min=0, help="Minimum frames between keyframes (0: no limit)."
        ),
        camera: str | None = typer.Option(
            None, "--camera", help="LeRobot camera key, or a unique part of it (default: first)."
        ),
        workers: int = typer.Option(1, "--workers", "-j", min=1, help="Worker processes."),
        image_format: str = typer.Option("png", "--image-format", help="png or jpg."),
        no_plot: bool = typer.Option(False, "--no-plot", help="Skip the energy-curve PNG."),
        force: bool = typer.Option(False, "--force", help="Redo inputs finished earlier."),
        quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar."),
    ) -> None:
        from rich.console import Console
        from rich.table import Table

        from unidomain.console import fail, print_json
        from unidomain.errors import InputError
        from unidomain.keyframes.batch import run_batch
        from unidomain.keyframes.extract import ItemStatus, KeyframeConfig, KeyframeResult
        from unidomain.keyframes.sources import discover

        err = Console(stderr=True)
        try:
            config = KeyframeConfig(
                window=window,
                min_spacing=min_spacing,
                camera=camera,
                image_format=image_format.lower(),
                plot=not no_plot,
                decode_threads=0 if workers == 1 else 1,
            )
        except InputError as exc:
            fail(str(exc))
        if output.exists() and not output.is_dir():
            fail(f"{output}: output exists and is not a folder")

        def report(result: KeyframeResult) -> None:
            if result.status is ItemStatus.FAILED:
                err.print(f"error: {result.error}", markup=False, highlight=False, soft_wrap=True)

        items = discover(inputs, camera=camera, decode_threads=config.decode_threads)
        results = run_batch(
            items,
            output,
            config,
            workers=workers,
            force=force,
            show_progress=not quiet,
            console=err,
            on_result=report,
        )
        if json_out:
            print_json([r.to_json() for r in results])
        else:
            table = Table("id", "frames", "K", "keyframes", "status", "output")
            for r in results:
                table.add_row(
                    r.id,
                    str(r.frames if r.frames is not None else "-"),
                    str(r.window if r.window is not None else "-"),
                    str(len(r.keyframes)),
                    r.status.value,
                    r.output or (r.error or ""),
                )
            Console().print(table)
        if any(r.status is ItemStatus.FAILED for r in results):
            raise typer.Exit(2)
