"""CLI commands of the fusion stage: `unidomain fuse` and `unidomain retrieve`."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from unidomain.fusion.embeddings import AUTO

JUDGES = ("structural", "llm", "llm-only")
EMBEDDER_HELP = (
    "Embedding model: auto (offline MiniLM when installed, else hash), minilm, "
    "hash, or a sentence-transformers model name or path."
)
ANNOTATE_HELP = (
    "Predicate groups and skill annotations of the result: heuristic (offline, "
    "from the inputs' metadata) or llm (one call per kind; items the model gets "
    "wrong keep the heuristic value; reasons in annotation.json)."
)
ANNOTATION_FILE = "annotation.json"
LLM_HELP = "LLM backend spec (openai, openai:MODEL, replay:PATH, scripted:PATH); see `llm ask`."


def _client(spec: str | None, run_dir: Path | None) -> Any:
    from unidomain.llm.client import LLMClient

    return LLMClient.from_config(spec=spec, run_dir=run_dir)


def make_judge(kind: str, llm: str | None, run_dir: Path | None) -> tuple[Any, Any]:
    """The judge for `--judge` and the LLM client behind it (None for the structural judge)."""
    from unidomain.errors import InputError
    from unidomain.fusion.judges import CascadeJudge, LLMJudge, StructuralJudge

    if kind == "structural":
        return StructuralJudge(), None
    if kind not in JUDGES:
        raise InputError(f"--judge: unknown judge '{kind}' (use {', '.join(JUDGES)})")
    client = _client(llm, run_dir)
    llm_judge = LLMJudge(client)
    if kind == "llm-only":
        return llm_judge, client
    return CascadeJudge(StructuralJudge(), llm_judge), client


def _write_flat(out: Path, domain: Any, meta: Any, info: dict[str, Any]) -> None:
    from unidomain.domains.meta import META_FILENAME, write_meta
    from unidomain.files import atomic_write_json, atomic_write_text
    from unidomain.pddl.writer import write_domain

    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "domain.pddl", write_domain(domain))
    write_meta(out / META_FILENAME, meta)
    atomic_write_json(out / "tree.json", info)


def annotate_output(out: Path, domain: Any, meta: Any, client: Any) -> dict[str, Any]:
    """Re-annotate the written meta-domain by LLM; write its metadata and annotation.json."""
    from unidomain.domains.meta import META_FILENAME, write_meta
    from unidomain.files import atomic_write_json
    from unidomain.fusion.annotations import llm_annotate

    new, reports = llm_annotate(domain, meta, client)
    write_meta(out / META_FILENAME, new)
    atomic_write_json(
        out / ANNOTATION_FILE, {"annotate": "llm", "reports": [r.to_json() for r in reports]}
    )
    return {
        r.kind: {
            "status": r.status.value,
            "from_llm": len(r.items) - len(r.fallbacks),
            "fallbacks": len(r.fallbacks),
        }
        for r in reports
    }


def register(app: typer.Typer) -> None:
    """Add `fuse` and `retrieve` to the CLI."""

    @app.command()
    def fuse(
        domain_dirs: list[Path] = typer.Argument(
            ..., help="Atomic domain folders (domain.pddl + domain.meta.json) or folders of them."
        ),
        out: Path = typer.Option(..., "-o", "--out", help="Output meta-domain folder."),
        judge: str = typer.Option(
            "structural",
            "--judge",
            help="structural (offline), llm (structural first, the LLM "
            "for uncertain pairs) or llm-only (one call per pair).",
        ),
        embedder: str = typer.Option(AUTO, "--embedder", help=EMBEDDER_HELP),
        tau_p: float = typer.Option(0.3, "--tau-p", help="Predicate similarity threshold."),
        tau_o: float = typer.Option(0.3, "--tau-o", help="Operator similarity threshold."),
        smoke_test: bool | None = typer.Option(
            None,
            "--smoke-test/--no-smoke-test",
            help="Solve the atomic domains' test problems after every node (default: on for "
            "at most 64 domains).",
        ),
        name: str = typer.Option("meta", "--name", help="Name of the fused domain."),
        mode: str = typer.Option(
            "tree",
            "--mode",
            help="tree (binary-tree fusion), none (closest atomic "
            "domain; needs --task), union (naive union) or oneshot "
            "(one LLM merge).",
        ),
        task: str | None = typer.Option(None, "--task", help="Task class, for --mode none."),
        png: bool = typer.Option(True, "--png/--no-png", help="Draw tree.png."),
        annotate: str = typer.Option("heuristic", "--annotate", help=ANNOTATE_HELP),
        llm: str | None = typer.Option(None, "--llm", help=LLM_HELP),
        cache: Path | None = typer.Option(
            None, "--embedding-cache", help="SQLite file caching embeddings."
        ),
        json_out: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
    ) -> None:
        """Fuse atomic domains into one meta-domain by binary-tree merging.

        Writes DIR/domain.pddl, DIR/domain.meta.json, DIR/tree.json (every node's inputs and
        decisions with judge and reason), DIR/tree.png and DIR/nodes/ (one checked folder per
        node; a rerun resumes from them).
        """
        from rich.progress import Progress

        from unidomain.console import fail, print_json
        from unidomain.fusion.ablations import MODES, naive_union, no_fusion, one_shot
        from unidomain.fusion.annotations import ANNOTATORS
        from unidomain.fusion.atomic import load_all
        from unidomain.fusion.embeddings import make_embedder
        from unidomain.fusion.merge import FusionConfig
        from unidomain.fusion.plot import tree_png
        from unidomain.fusion.tree import TreeConfig, TreeNode, fuse_tree

        if mode not in MODES:
            fail(f"--mode: unknown mode '{mode}' (use {', '.join(MODES)})")
        if annotate not in ANNOTATORS:
            fail(f"--annotate: unknown annotator '{annotate}' (use {', '.join(ANNOTATORS)})")
        if not 0.0 <= tau_p <= 1.0 or not 0.0 <= tau_o <= 1.0:
            fail("--tau-p and --tau-o must be between 0 and 1")
        atomics = load_all(list(domain_dirs))
        emb = make_embedder(embedder, cache)
        client: Any = None
        if mode == "none":
            if not task:
                fail("--mode none needs --task (the task class to pick a domain for)")
            best = no_fusion(atomics, task, emb)
            _write_flat(out, best.domain, best.meta, {"mode": "none", "chosen": best.id})
            summary: dict[str, Any] = {"mode": "none", "chosen": best.id}
            written = best.domain, best.meta
        elif mode == "union":
            fd = naive_union(atomics, name)
            _write_flat(
                out,
                fd.domain,
                fd.meta,
                {"mode": "union", "atomic_domains": sorted(a.id for a in atomics)},
            )
            summary = {
                "mode": "union",
                "predicates": len(fd.domain.predicates),
                "operators": len(fd.domain.operators),
            }
            written = fd.domain, fd.meta
        elif mode == "oneshot":
            client = _client(llm, out)
            dom, meta = one_shot(atomics, client, name)
            _write_flat(
                out, dom, meta, {"mode": "oneshot", "atomic_domains": sorted(a.id for a in atomics)}
            )
            summary = {
                "mode": "oneshot",
                "predicates": len(dom.predicates),
                "operators": len(dom.operators),
            }
            written = dom, meta
        else:
            the_judge, client = make_judge(judge, llm, out)
            cfg = TreeConfig(
                FusionConfig(tau_p, tau_o),
                judge=judge,
                embedder=emb.model_id,
                smoke_test=smoke_test,
                name=name,
            )
            with Progress(transient=True) as progress:
                task_id = progress.add_task("fusing", total=max(0, len(atomics) - 1))

                def step(node: TreeNode, resumed: bool) -> None:
                    progress.advance(task_id)

                result = fuse_tree(atomics, out, the_judge, emb, cfg, step)
            if png:
                tree_png(result.tree, out / "tree.png")
            summary = {
                "mode": "tree",
                **result.tree["summary"],
                "nodes_computed": result.computed,
                "nodes_resumed": result.resumed,
            }
            stats = getattr(getattr(the_judge, "second", the_judge), "stats", None)
            if stats is not None:
                summary["llm"] = stats.to_json()
            written = result.root.domain, result.root.meta
        if annotate == "llm":
            if client is None:
                client = _client(llm, out)
            summary["annotation"] = annotate_output(out, *written, client)
        else:  # a report of an earlier LLM run would describe metadata no longer there
            (out / ANNOTATION_FILE).unlink(missing_ok=True)
        if client is not None:
            client.close()
        if json_out:
            print_json(summary)
        else:
            for key, value in summary.items():
                typer.echo(f"{key}: {value}")

    @app.command()
    def retrieve(
        domain_dirs: list[Path] = typer.Argument(
            ..., help="Atomic domain folders (the unified domain's sources)."
        ),
        task: str = typer.Option(..., "--task", help="Task class description."),
        method: str = typer.Option(
            "manual",
            "--method",
            help="manual (match instructions) or auto (actions -> "
            "top-K operators -> their domains).",
        ),
        action: list[str] = typer.Option(
            [],
            "--action",
            help="An action the class needs (auto; repeat). Without any, the LLM lists them.",
        ),
        k: int = typer.Option(
            3, "-k", help="Operators per action (auto) / at most k domains (manual)."
        ),
        threshold: float = typer.Option(
            0.5, "--threshold", help="Instruction similarity threshold (manual)."
        ),
        embedder: str = typer.Option(AUTO, "--embedder", help=EMBEDDER_HELP),
        llm: str | None = typer.Option(None, "--llm", help=LLM_HELP),
        json_out: bool = typer.Option(False, "--json", help="Print the retrieval as JSON."),
    ) -> None:
        """Choose the atomic domains a task class needs; prints their folders (one a line)."""
        from unidomain.console import fail, print_json
        from unidomain.fusion.atomic import discover, load_all
        from unidomain.fusion.embeddings import make_embedder
        from unidomain.fusion.retrieval import automatic, manual

        if k < 1:
            fail("-k must be at least 1")
        folders = {p.name: p for p in discover(list(domain_dirs))}
        atomics = load_all(list(domain_dirs))
        emb = make_embedder(embedder)
        if method == "manual":
            res = manual(atomics, task, emb, threshold, k if k != 3 else None)
        elif method == "auto":
            client = None if action else _client(llm, None)
            res = automatic(atomics, task, emb, action or None, client, k)
        else:
            fail(f"--method: unknown method '{method}' (use manual or auto)")
        if json_out:
            print_json({**res.to_json(), "paths": [str(folders[d]) for d in res.domains]})
        else:
            for d in res.domains:
                typer.echo(str(folders[d]))
