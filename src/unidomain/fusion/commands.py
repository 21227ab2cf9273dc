"""CLI commands of the fusion stage: `unidomain fuse` and `unidomain retrieve`."""

from __future__ import annotations

from pathlib import Path

import typer

from unidomain.console import print_json, progress, summary_text
from unidomain.embeddings import AUTO, EMBEDDERS
from unidomain.fusion.judges import JUDGES
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.retrieval import AUTO_TOP_K, MANUAL_THRESHOLD, RETRIEVERS
from unidomain.fusion.run import ANNOTATORS, MODES, FuseConfig, run_fusion
from unidomain.llm.options import CONFIG_OPTION, LLM_OPTION

_DEFAULTS = FuseConfig()
_FUSION = FusionConfig()
EMBEDDER_HELP = (
    EMBEDDERS.help("Embedding model:")
    + " Any other value is a sentence-transformers model name or local path."
)


def fuse(
    domain_dirs: list[Path] = typer.Argument(
        ...,
        metavar="DOMAIN_DIR...",
        help="Atomic domain folders (domain.pddl + domain.meta.json) or folders of them.",
    ),
    out: Path = typer.Option(..., "-o", "--out", metavar="DIR", help="Output meta-domain folder."),
    judge: str = typer.Option(
        _DEFAULTS.judge, "--judge", help=JUDGES.help("Who decides merge candidates:")
    ),
    mode: str = typer.Option(_DEFAULTS.mode, "--mode", help=MODES.help("Fusion:")),
    annotate: str = typer.Option(
        _DEFAULTS.annotate,
        "--annotate",
        help=ANNOTATORS.help("Predicate groups and skill annotations of the result:"),
    ),
    embedder: str = typer.Option(_DEFAULTS.embedder, "--embedder", help=EMBEDDER_HELP),
    tau_p: float = typer.Option(
        _FUSION.tau_predicates, "--tau-p", help="Predicate similarity threshold (0 to 1)."
    ),
    tau_o: float = typer.Option(
        _FUSION.tau_operators, "--tau-o", help="Operator similarity threshold (0 to 1)."
    ),
    workers: int = typer.Option(
        _DEFAULTS.workers,
        "--workers",
        help="Tree mode: fuse in this many processes, each reading its own atomic domains "
        "and fusing whole subtrees (output byte-identical to 1; needs --judge structural).",
    ),
    smoke_test: bool | None = typer.Option(
        None,
        "--smoke-test/--no-smoke-test",
        help="Solve the atomic domains' test problems after every node "
        "(default: on for at most 64 domains).",
        show_default=False,
    ),
    name: str = typer.Option(_DEFAULTS.name, "--name", help="Name of the fused domain (PDDL)."),
    task: str | None = typer.Option(None, "--task", help="Task class, for --mode none."),
    png: bool = typer.Option(_DEFAULTS.png, "--png/--no-png", help="Draw tree.png."),
    llm: str | None = LLM_OPTION,
    config: Path | None = CONFIG_OPTION,
    cache: Path | None = typer.Option(
        None, "--embedding-cache", metavar="FILE", help="SQLite file caching embeddings."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress output."),
) -> None:
    """Fuse atomic domains into one meta-domain by binary-tree merging.

    Writes DIR/domain.pddl, DIR/domain.meta.json, DIR/tree.json (every node's inputs and
    decisions with judge and reason), DIR/tree.png and DIR/nodes/ (one checked folder per
    node; a rerun resumes from them). Progress goes to stderr.

    Exit codes: 0 the meta-domain was written; 2 bad arguments, unreadable input,
    configuration error, or a node that cannot be fused consistently; 130 interrupted.
    """
    cfg = FuseConfig(
        mode=mode,
        judge=judge,
        annotate=annotate,
        embedder=embedder,
        fusion=FusionConfig(tau_p, tau_o),
        smoke_test=smoke_test,
        name=name,
        task=task,
        png=png,
        workers=workers,
        llm=llm,
        llm_config_file=config,
        embedding_cache=cache,
    )
    with progress("fuse", enabled=not quiet) as report:
        outcome = run_fusion(domain_dirs, out, cfg, report)
    failed = (outcome.summary.get("llm") or {}).get("failed_calls", 0)
    if failed:
        typer.echo(
            f"warning: {failed} LLM judge call(s) failed (server error or no usable answer); "
            "those pairs kept the structural judge's decision (reasons in tree.json)",
            err=True,
        )
    if json_out:
        print_json(outcome.summary)
    else:
        typer.echo(summary_text(outcome.summary))


def retrieve(
    domain_dirs: list[Path] = typer.Argument(
        ..., metavar="DOMAIN_DIR...", help="Atomic domain folders (the unified domain's sources)."
    ),
    task: str = typer.Option(..., "--task", help="Task class description."),
    method: str = typer.Option("manual", "--method", help=RETRIEVERS.help("How to retrieve:")),
    action: list[str] = typer.Option(
        [],
        "--action",
        help="An action the class needs (auto; repeat). Without any, the LLM lists them.",
    ),
    k: int | None = typer.Option(
        None,
        "-k",
        min=1,
        help=f"auto: operators per action (default {AUTO_TOP_K}); manual: at most K domains "
        "(default: no limit).",
        show_default=False,
    ),
    threshold: float = typer.Option(
        MANUAL_THRESHOLD, "--threshold", help="Instruction similarity threshold (manual)."
    ),
    embedder: str = typer.Option(AUTO, "--embedder", help=EMBEDDER_HELP),
    llm: str | None = LLM_OPTION,
    config: Path | None = CONFIG_OPTION,
    json_out: bool = typer.Option(False, "--json", help="Print the retrieval as JSON."),
) -> None:
    """Choose the atomic domains a task class needs; prints their folders (one a line).

    Exit codes: 0 done (possibly no folder); 2 bad arguments, unreadable input or
    configuration error.
    """
    from unidomain.fusion.retrieval import run_retrieval
    from unidomain.inputs import In, check_paths

    check_paths(
        [*(In(d, "folder", "DOMAIN_DIR") for d in domain_dirs), In(config, "file", "--config")]
    )
    with progress("retrieve") as report:
        res, paths = run_retrieval(
            domain_dirs,
            task,
            method,
            actions=action,
            k=k,
            threshold=threshold,
            embedder=embedder,
            llm=llm,
            llm_config_file=config,
            progress=report,
        )
    if json_out:
        print_json({**res.to_json(), "paths": [str(p) for p in paths]})
    else:
        for p in paths:
            typer.echo(str(p))


def register(app: typer.Typer) -> None:
    """Add `fuse` and `retrieve` to the CLI."""
    app.command()(fuse)
    app.command()(retrieve)
