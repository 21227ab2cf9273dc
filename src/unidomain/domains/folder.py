"""The domain folder on disk: `domain.pddl`, `domain.meta.json`, `instruction.txt`, `tests/*.pddl`.

Every stage reads domain folders with `read_domain_folder` and writes them with
`write_domain_folder`, so the layout (DESIGN.md §3) lives in this one module.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

from unidomain.domains.meta import META_FILENAME, DomainMeta, read_meta, write_meta
from unidomain.errors import InputError
from unidomain.files import atomic_write_text, read_text_limited
from unidomain.pddl.checks import check_domain
from unidomain.pddl.diagnostics import has_errors
from unidomain.pddl.model import Domain, Problem
from unidomain.pddl.reader import parse_domain, parse_problem, read_text
from unidomain.pddl.writer import write_domain, write_problem

DOMAIN_FILENAME = "domain.pddl"
INSTRUCTION_FILENAME = "instruction.txt"
TESTS_DIRNAME = "tests"


@dataclass
class DomainFolder:
    """What a domain folder holds; `meta` is None when the folder has no `domain.meta.json`."""

    path: Path
    domain: Domain
    meta: DomainMeta | None = None
    instruction: str = ""
    tests: list[tuple[str, Problem]] = field(default_factory=list)
    digest: str = ""

    @property
    def id(self) -> str:
        """The folder's name: the id that metadata sources refer to."""
        return self.path.name


def is_domain_folder(path: str | Path) -> bool:
    """True when `path` is a folder holding a `domain.pddl`."""
    return (Path(path) / DOMAIN_FILENAME).is_file()


def _read_domain_file(path: Path) -> Domain:
    res = parse_domain(read_text(path), str(path), lenient=True)
    diags = list(res.diagnostics)
    if isinstance(res.model, Domain) and not has_errors(diags):
        diags += check_domain(res.model)
    if not isinstance(res.model, Domain) or has_errors(diags):
        first = next((d for d in diags if d.is_error), None)
        raise InputError(str(first) if first else f"{path}: not a PDDL domain")
    return res.model


def _read_problem_file(path: Path) -> Problem:
    res = parse_problem(read_text(path), str(path), lenient=True)
    if not isinstance(res.model, Problem) or has_errors(res.diagnostics):
        first = next((d for d in res.diagnostics if d.is_error), None)
        raise InputError(str(first) if first else f"{path}: not a PDDL problem")
    return res.model


def read_domain_folder(folder: str | Path) -> DomainFolder:
    """Read one domain folder (lenient PDDL, checked); errors name the file and the problem.

    `digest` hashes every file read, so a changed input is recognised by resumable stages.
    """
    root = Path(folder)
    dom_path = root / DOMAIN_FILENAME
    if not dom_path.is_file():
        raise InputError(f"{root}: not a domain folder (no {DOMAIN_FILENAME})")
    domain = _read_domain_file(dom_path)
    digest = hashlib.sha256()
    digest.update(dom_path.read_bytes())
    meta: DomainMeta | None = None
    meta_path = root / META_FILENAME
    if meta_path.is_file():
        meta = read_meta(meta_path)
        digest.update(meta_path.read_bytes())
    instruction = ""
    instr_path = root / INSTRUCTION_FILENAME
    if instr_path.is_file():
        instruction = read_text_limited(instr_path).strip()
        digest.update(instruction.encode())
    tests: list[tuple[str, Problem]] = []
    for test in sorted((root / TESTS_DIRNAME).glob("*.pddl")):
        tests.append((test.name, _read_problem_file(test)))
        digest.update(test.name.encode() + b"\0" + test.read_bytes())
    return DomainFolder(root, domain, meta, instruction, tests, digest.hexdigest())


def write_domain_folder(
    folder: str | Path,
    domain: Domain,
    meta: DomainMeta | None = None,
    *,
    instruction: str | None = None,
    tests: list[tuple[str, Problem]] | None = None,
) -> Path:
    """Write a domain folder canonically; each file atomically (temp + rename).

    Given `tests`, test files that are not among them are removed, so the folder holds
    exactly what was written.
    """
    root = Path(folder)
    if root.exists() and not root.is_dir():
        raise InputError(f"{root}: exists and is not a folder")
    atomic_write_text(root / DOMAIN_FILENAME, write_domain(domain))
    if meta is not None:
        write_meta(root / META_FILENAME, meta)
    if instruction is not None:
        atomic_write_text(root / INSTRUCTION_FILENAME, instruction.strip() + "\n")
    if tests is not None:
        names = set()
        for name, problem in tests:
            if Path(name).name != name or not name.endswith(".pddl"):
                raise InputError(f"test file name {name!r}: expected a plain '<name>.pddl'")
            names.add(name)
            atomic_write_text(root / TESTS_DIRNAME / name, write_problem(problem))
        for stale in (root / TESTS_DIRNAME).glob("*.pddl"):
            if stale.name not in names:
                stale.unlink()
    return root
