"""Atomic domain folders: `domain.pddl`, `domain.meta.json`, `instruction.txt`, `tests/*.pddl`."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from unidomain.domains.folder import (
    DOMAIN_FILENAME,
    is_domain_folder,
    read_domain_folder,
)
from unidomain.domains.grouping import HeuristicGrouper
from unidomain.domains.meta import (
    META_FILENAME,
    DomainMeta,
    OperatorInfo,
    PredicateInfo,
    Skill,
    source_ref,
)
from unidomain.domains.skills import annotate
from unidomain.errors import InputError
from unidomain.pddl.model import Domain, Problem


@dataclass
class AtomicDomain:
    """One atomic domain as pretraining writes it; `id` is its folder name."""

    id: str
    path: Path
    domain: Domain
    meta: DomainMeta
    instruction: str = ""
    tests: list[tuple[str, Problem]] = field(default_factory=list)
    digest: str = ""


def default_meta(domain_id: str, domain: Domain) -> DomainMeta:
    """Metadata for a domain that has none: itself as source, heuristic groups and skills."""
    groups = HeuristicGrouper().groups(domain)
    meta = DomainMeta()
    for name in sorted(domain.predicates):
        meta.predicates[name] = PredicateInfo(groups.get(name), [source_ref(domain_id, name)])
    for name in sorted(domain.operators):
        meta.operators[name] = OperatorInfo(
            annotate(domain.operators[name], domain), [source_ref(domain_id, name)]
        )
    return meta


def _complete_meta(domain_id: str, domain: Domain, meta: DomainMeta, path: Path) -> DomainMeta:
    """Check that `meta` describes `domain` and fill what it leaves out from the heuristics.

    PDDL names are case-insensitive and the reader lowercases them, so the metadata's names
    (and skill parameters) are matched in lowercase too.
    """
    meta = DomainMeta(
        {k.lower(): v for k, v in meta.predicates.items()},
        {
            k.lower(): OperatorInfo(
                v.skill and Skill(v.skill.verb, _low(v.skill.object), _low(v.skill.target)),
                v.sources,
            )
            for k, v in meta.operators.items()
        },
    )
    extra_p = sorted(set(meta.predicates) - set(domain.predicates))
    extra_o = sorted(set(meta.operators) - set(domain.operators))
    if extra_p or extra_o:
        names = ", ".join(extra_p + extra_o)
        raise InputError(f"{path}: describes names the domain does not declare: {names}")
    filled = default_meta(domain_id, domain)
    for name, info in meta.predicates.items():
        filled.predicates[name] = PredicateInfo(
            info.group or filled.predicates[name].group,
            info.sources or [source_ref(domain_id, name)],
        )
    for name, oinfo in meta.operators.items():
        filled.operators[name] = OperatorInfo(
            oinfo.skill or filled.operators[name].skill,
            oinfo.sources or [source_ref(domain_id, name)],
        )
    return filled


def _low(name: str | None) -> str | None:
    return name.lower() if name else name


def load_atomic(folder: str | Path) -> AtomicDomain:
    """Read one atomic domain folder; errors name the file and the problem."""
    root = Path(folder)
    if not is_domain_folder(root):
        raise InputError(f"{root}: not an atomic domain folder (no {DOMAIN_FILENAME})")
    found = read_domain_folder(root)
    if found.meta is not None:
        meta = _complete_meta(root.name, found.domain, found.meta, root / META_FILENAME)
    else:
        meta = default_meta(root.name, found.domain)
    return AtomicDomain(
        root.name, root, found.domain, meta, found.instruction, found.tests, found.digest
    )


def discover(paths: list[str | Path]) -> list[Path]:
    """Atomic domain folders among `paths`, sorted by id: each path an atomic domain folder, a
    folder of them, or a pretraining output folder (its `domains/`)."""
    found: dict[str, Path] = {}
    for raw in paths:
        path = Path(raw)
        if not path.exists():
            raise InputError(f"{path}: no such file or folder")
        if path.is_file():
            raise InputError(f"{path}: expected an atomic domain folder, not a file")
        if (path / "domains").is_dir() and (path / "status.jsonl").is_file():
            # A `unidomain pretrain -o DIR` output: its passing domains (failed/ stays out).
            path = path / "domains"
        if (path / DOMAIN_FILENAME).is_file():
            folders = [path]
        else:
            folders = sorted(p for p in path.iterdir() if (p / DOMAIN_FILENAME).is_file())
            if not folders:
                raise InputError(
                    f"{path}: holds no atomic domain folder (none has {DOMAIN_FILENAME})"
                )
        for folder in folders:
            prev = found.get(folder.name)
            if prev is not None and prev.resolve() != folder.resolve():
                raise InputError(f"{folder}: atomic domain id '{folder.name}' is also {prev}")
            found[folder.name] = folder
    return [found[k] for k in sorted(found)]


def load_all(paths: list[str | Path]) -> list[AtomicDomain]:
    """Load every atomic domain among `paths`, sorted by id (input order does not matter)."""
    return [load_atomic(p) for p in discover(paths)]
