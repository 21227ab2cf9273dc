"""`run_fusion`: one call from atomic domain folders to a written meta-domain folder.

The CLI's `unidomain fuse` parses flags into a `FuseConfig` and calls `run_fusion`; Python users
get the same behaviour. Every choice (mode, judge, annotator, embedder) is looked up by name in a
registry, and every configuration error is raised before any domain is read or any model called.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from unidomain.console import ProgressCallback
from unidomain.domains.atomic import AtomicDomain, discover, load_all
from unidomain.domains.meta import META_FILENAME, DomainMeta, write_meta
from unidomain.embeddings import AUTO, Embedder, make_embedder
from unidomain.errors import InputError
from unidomain.files import atomic_write_json, atomic_write_text
from unidomain.fusion.ablations import naive_union, no_fusion, one_shot
from unidomain.fusion.judges import JUDGES, Judge
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import Leaf, TreeConfig, TreeNode, fuse_tree
from unidomain.inputs import In, Out, check_paths, output_lock
from unidomain.pddl.model import Domain
from unidomain.pddl.names import is_pddl_name
from unidomain.pddl.writer import write_domain
from unidomain.registry import Registry

ANNOTATION_FILE = "annotation.json"


@dataclass(frozen=True)
class FuseConfig:
    """Every setting of a fusion run; the defaults are the CLI's."""

    mode: str = "tree"
    judge: str = "structural"
    annotate: str = "heuristic"
    embedder: str = AUTO
    fusion: FusionConfig = field(default_factory=FusionConfig)
    smoke_test: bool | None = None  # None: TreeConfig decides by the number of leaves
    name: str = "meta"
    task: str | None = None  # the task class of --mode none
    png: bool = True
    llm: str | None = None  # LLM backend spec; None: the configured one
    llm_config_file: Path | None = None  # TOML settings file; None: $UNIDOMAIN_CONFIG
    embedding_cache: Path | None = None
    workers: int = 1  # tree mode: subtrees fused in this many processes, each reading its own


@dataclass
class FuseOutcome:
    """What `run_fusion` wrote: the summary the CLI prints, and the domain with its metadata."""

    summary: dict[str, Any]
    domain: Domain
    meta: DomainMeta


@dataclass
class FusionRun:
    """Shared state of one run: the output folder, the embedder, the LLM client (lazily)."""

    out: Path
    config: FuseConfig
    progress: ProgressCallback | None = None
    _client: Any = None
    _embedder: Embedder | None = None

    def client(self) -> Any:
        """The LLM client, built (and its configuration checked) on first use."""
        if self._client is None:
            from unidomain.llm.client import LLMClient

            self._client = LLMClient.from_config(
                self.config.llm_config_file, spec=self.config.llm, run_dir=self.out
            )
        return self._client

    @property
    def has_client(self) -> bool:
        """Whether something asked for the LLM client."""
        return self._client is not None

    def embedder(self) -> Embedder:
        """The embedder, built on first use."""
        if self._embedder is None:
            self._embedder = make_embedder(self.config.embedder, self.config.embedding_cache)
        return self._embedder

    def report(self, label: str, done: int, total: int) -> None:
        """Pass progress on to the caller's callback, if any."""
        if self.progress is not None:
            self.progress(label, done, total)

    def close(self) -> None:
        """Release the LLM client."""
        if self._client is not None:
            self._client.close()


ModeResult = tuple[dict[str, Any], Domain, DomainMeta]


def _write_flat(out: Path, domain: Domain, meta: DomainMeta, info: dict[str, Any]) -> None:
    atomic_write_text(out / "domain.pddl", write_domain(domain))
    write_meta(out / META_FILENAME, meta)
    atomic_write_json(out / "tree.json", info)


def _flat(
    run: FusionRun, mode: str, domain: Domain, meta: DomainMeta, atomics: list[AtomicDomain]
) -> ModeResult:
    """Write a domain made from all `atomics` at once (no tree); its summary."""
    ids = sorted(a.id for a in atomics)
    _write_flat(run.out, domain, meta, {"mode": mode, "atomic_domains": ids})
    summary = {
        "mode": mode,
        "predicates": len(domain.predicates),
        "operators": len(domain.operators),
    }
    return summary, domain, meta


def _read(run: FusionRun, folders: list[Path]) -> list[AtomicDomain]:
    """The atomic domains in these folders."""
    run.report("reading atomic domains", 0, 0)
    return load_all(list(folders))


def _tree_mode(run: FusionRun, folders: list[Path], judge: Judge | None) -> ModeResult:
    """binary-tree fusion"""
    assert judge is not None
    cfg = run.config
    # With workers, each worker reads the domains of its own subtrees.
    atomics: list[Leaf] = list(folders) if cfg.workers > 1 else list(_read(run, folders))
    emb = run.embedder()
    tree_cfg = TreeConfig(
        cfg.fusion,
        judge=cfg.judge,
        embedder=emb.model_id,
        smoke_test=cfg.smoke_test,
        name=cfg.name,
    )
    total = max(0, len(folders) - 1)
    done = 0

    def step(node: TreeNode, _status: str) -> None:
        nonlocal done
        done += 1
        run.report(f"level {node.level}", done, total)

    result = fuse_tree(
        atomics, run.out, judge, emb, tree_cfg, step, progress=run.report, workers=cfg.workers
    )
    if cfg.png:
        from unidomain.viz.fusion_tree import tree_png

        tree_png(result.tree, run.out / "tree.png")
    summary = {
        "mode": "tree",
        **result.summary,
        "nodes_computed": result.computed,
        "nodes_resumed": result.resumed,
        "nodes_rechecked": result.rechecked,
        "nodes_by_level": result.by_level,
    }
    stats = getattr(getattr(judge, "second", judge), "stats", None)
    if stats is not None:
        summary["llm"] = stats.to_json()
    routing = getattr(judge, "counts", None)
    if routing is not None:
        summary["judge_routing"] = routing()
    return summary, result.root.domain, result.root.meta


def _union_mode(run: FusionRun, folders: list[Path], _judge: Judge | None) -> ModeResult:
    """naive union: identical nodes merged, clashing names suffixed"""
    atomics = _read(run, folders)
    fd = naive_union(atomics, run.config.name)
    return _flat(run, "union", fd.domain, fd.meta, atomics)


def _none_mode(run: FusionRun, folders: list[Path], _judge: Judge | None) -> ModeResult:
    """the single atomic domain closest to --task"""
    atomics = _read(run, folders)
    assert run.config.task is not None
    best = no_fusion(atomics, run.config.task, run.embedder())
    _write_flat(run.out, best.domain, best.meta, {"mode": "none", "chosen": best.id})
    return {"mode": "none", "chosen": best.id}, best.domain, best.meta


def _oneshot_mode(run: FusionRun, folders: list[Path], _judge: Judge | None) -> ModeResult:
    """one LLM merge of everything"""
    atomics = _read(run, folders)
    dom, meta = one_shot(atomics, run.client(), run.config.name)
    return _flat(run, "oneshot", dom, meta, atomics)


Mode = Callable[[FusionRun, list[Path], "Judge | None"], ModeResult]

# name -> mode; `fuse --mode` offers exactly these (help: the docstrings).
MODES: Registry[Mode] = Registry(
    "mode",
    {"tree": _tree_mode, "union": _union_mode, "none": _none_mode, "oneshot": _oneshot_mode},
)


def _heuristic_annotations(run: FusionRun, _domain: Domain, _meta: DomainMeta) -> Any:
    """offline, from the inputs' metadata and name heuristics"""
    # A report of an earlier LLM run would describe metadata that is no longer there.
    (run.out / ANNOTATION_FILE).unlink(missing_ok=True)
    return None


def _llm_annotations(run: FusionRun, domain: Domain, meta: DomainMeta) -> Any:
    """one LLM call per kind; items the model gets wrong keep the heuristic value"""
    from unidomain.domains.annotations import llm_annotate

    new, reports = llm_annotate(domain, meta, run.client())
    write_meta(run.out / META_FILENAME, new)
    atomic_write_json(
        run.out / ANNOTATION_FILE, {"annotate": "llm", "reports": [r.to_json() for r in reports]}
    )
    return {
        r.kind: {
            "status": r.status.value,
            "from_llm": len(r.items) - len(r.fallbacks),
            "fallbacks": len(r.fallbacks),
        }
        for r in reports
    }


Annotator = Callable[[FusionRun, Domain, DomainMeta], Any]

# name -> annotator of the written result; `fuse --annotate` offers exactly these.
ANNOTATORS: Registry[Annotator] = Registry(
    "annotator", {"heuristic": _heuristic_annotations, "llm": _llm_annotations}
)

# Which settings need a model; checked before any work so a missing key fails at once.
_LLM_MODES = {"oneshot"}
_LLM_ANNOTATORS = {"llm"}


def _validate(
    config: FuseConfig, out: Path, inputs: Sequence[str | Path]
) -> tuple[Mode, Annotator]:
    mode = MODES.lookup(config.mode, "--mode")
    annotator = ANNOTATORS.lookup(config.annotate, "--annotate")
    if config.mode == "tree":
        JUDGES.lookup(config.judge, "--judge")
    fc = config.fusion
    if any(t is not None and not 0.0 <= t <= 1.0 for t in (fc.tau_predicates, fc.tau_operators)):
        raise InputError("--tau-p and --tau-o must be between 0 and 1")
    if not is_pddl_name(config.name):
        raise InputError(
            f"--name {config.name!r}: a domain name must be a PDDL name (a lowercase letter, "
            "then letters, digits, '_' or '-')"
        )
    if config.workers < 1:
        raise InputError(f"--workers {config.workers}: at least 1")
    if config.workers > 1 and config.judge != "structural":
        raise InputError(
            f"--workers {config.workers} needs --judge structural (an LLM judge's client "
            "and cache stay in the main process)"
        )
    if config.mode == "none" and not config.task:
        raise InputError("--mode none needs --task (the task class to pick a domain for)")
    check_paths(
        [
            *(In(p, "any", "DOMAIN_DIR") for p in inputs),
            In(config.llm_config_file, "file", "--config"),
        ],
        [Out(out), Out(config.embedding_cache, "file", "--embedding-cache", apart=False)],
    )
    return mode, annotator


def run_fusion(
    inputs: Sequence[str | Path],
    out: str | Path,
    config: FuseConfig | None = None,
    progress: ProgressCallback | None = None,
) -> FuseOutcome:
    """Fuse the atomic domains among `inputs` into a meta-domain folder `out`.

    Order of work: settings and output checked, LLM client built when a setting needs one
    (a missing key fails here), then the domains are read and fused.
    """
    config = config or FuseConfig()
    out = Path(out)
    mode, annotator = _validate(config, out, inputs)
    with output_lock(out, "unidomain fuse"):
        return _run(inputs, out, config, progress, mode, annotator)


def _run(
    inputs: Sequence[str | Path],
    out: Path,
    config: FuseConfig,
    progress: ProgressCallback | None,
    mode: Mode,
    annotator: Annotator,
) -> FuseOutcome:
    run = FusionRun(out, config, progress)
    try:
        judge = JUDGES.lookup(config.judge)(run) if config.mode == "tree" else None
        stages = []
        if run.has_client or config.mode in _LLM_MODES:
            stages.append("fusion_judge")  # a judge that asked for the client, or oneshot
        if config.annotate in _LLM_ANNOTATORS:
            stages.append("grouping")
        if stages:
            run.client().check_ready(stages)  # a missing key or bad backend fails here
        if config.mode in ("tree", "none"):
            emb = run.embedder()
            warm = getattr(emb, "warm_up", None)
            if callable(warm):
                warm()  # the model loads while the domains are read and their tests solved
        folders = discover(list(inputs))
        out.mkdir(parents=True, exist_ok=True)
        summary, domain, meta = mode(run, folders, judge)
        annotation = annotator(run, domain, meta)
        if annotation is not None:
            summary["annotation"] = annotation
        return FuseOutcome(summary, domain, meta)
    finally:
        run.close()
