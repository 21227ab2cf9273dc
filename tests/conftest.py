"""Shared test fixtures: the external PDDL corpus under ../shared/data and how to find its files.

The corpus is real, external material (IPC benchmarks, PDDLGym, LLM-written problems, ...). It is
never copied into the repository; tests read it in place and skip cleanly when it is absent.

Test modules cannot import this file (several `conftest.py` files share the module name), so the
corpus reaches them in two ways: the `corpus` fixture at run time, and collection-time
parametrization of these argument names (see `pytest_generate_tests`):

- `corpus_file`: every PDDL file (and every domain assembled from JSON), one test each;
- `corpus_pair`: every problem with its domain, plus every domain that has no problem;
  a representative sample unless the test is marked `slow`;
- `small_task`: the first problem of each domain folder (the first two under `slow`), leaving
  out the GPT-4-written, the buggy IPC and the unsolvable problems (tested on their own).
"""

from __future__ import annotations

import bisect
import hashlib
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

import pytest

from shared_data import missing

DATA_DIR = (Path(__file__).resolve().parents[1] / ".." / "shared" / "data").resolve()

_DEFINE = re.compile(r"\(\s*define\s*\(\s*(domain|problem)\b", re.IGNORECASE)
_DOMAIN_NAME = re.compile(r"\(\s*define\s*\(\s*domain\s+([^\s()]+)", re.IGNORECASE)
_COMMENT = re.compile(r";[^\n]*")
_PROBLEM_FOLDERS = ("instances", "problems", "generated_basic")
_LLM_IC = "llm-plus-p/experiments/run0/problems/llm_ic_pddl"
_WORLD_MODELS = "llm-world-models-household"
_MODEL_ANSWERS = "local-model-answers"  # raw answers of small local models (often broken)
# Recorded runs of unidomain with real models (model-written problems, copies of our own suite):
# not a PDDL corpus; their replay tests (tests/online, tests/pretrain) read them.
_RUN_RECORDS = "real-runs"


@dataclass(frozen=True)
class Construct:
    """A construct outside STRIPS + typing + negation + equality + action costs, and where."""

    keyword: str  # e.g. "forall", ":derived", "either", "increase"
    line: int
    column: int


# Heads of lists that are always outside the subset, wherever they occur.
_OUTSIDE_HEADS = frozenset(
    {
        "forall",
        "exists",
        "when",
        "or",
        "imply",
        "either",
        "assign",
        "scale-up",
        "scale-down",
        "decrease",
        "<",
        ">",
        "<=",
        ">=",
        ":derived",
        ":durative-action",
        ":constraints",
        "preference",
        "probabilistic",
        "oneof",
    }
)
_TOKEN = re.compile(r"[()]|[^\s()]+")


def _outside_head(
    tokens: list[tuple[str, int, int]], k: int, head: str, section: str | None
) -> str | None:
    """The construct a list opened at token `k` starts when it is outside the subset."""
    nxt = tokens[k + 2][0] if k + 2 < len(tokens) else ""
    after = tokens[k + 3][0] if k + 3 < len(tokens) else ""
    if head == "either" and section == ":predicates":
        return None  # a predicate's (either ...) is read as the members' common supertype
    if head in _OUTSIDE_HEADS:
        return head
    if head == "increase" and not (nxt == "(" and after == "total-cost"):
        return "increase"
    if head == "=" and nxt == "(" and section != ":init":
        return "="  # numeric comparison
    metric = [t for t, _, _ in tokens[k + 2 : k + 6]]
    if head == ":metric" and metric != ["minimize", "(", "total-cost", ")"]:
        return ":metric"
    return None


def outside_subset_constructs(text: str) -> list[Construct]:
    """Outermost constructs outside the subset in `text` (nested ones are not listed).

    Written independently of the reader under test (a plain token scan), so that tests can
    check the reader's `unsupported` verdicts against it.
    """
    stripped = _COMMENT.sub(lambda m: " " * len(m.group(0)), text)
    starts = [0] + [m.end() for m in re.finditer("\n", stripped)]
    tokens = []
    for m in _TOKEN.finditer(stripped):
        line = bisect.bisect_right(starts, m.start())
        tokens.append((m.group(0).lower(), line, m.start() - starts[line - 1] + 1))
    found: list[Construct] = []
    # Stack of open lists: (head, skip) where skip marks the inside of a reported construct.
    stack: list[tuple[str | None, bool]] = []
    section: str | None = None
    for k, (tok, line, col) in enumerate(tokens):
        if tok == "(":
            head = tokens[k + 1][0] if k + 1 < len(tokens) else None
            inside = bool(stack) and stack[-1][1]
            if len(stack) == 1:
                section = head
            hit = None if inside or head is None else _outside_head(tokens, k, head, section)
            if hit:
                found.append(Construct(hit, line, col))
            stack.append((head, inside or hit is not None))
        elif tok == ")":
            if stack:
                stack.pop()
        elif tok == ":vars" and not (stack and stack[-1][1]):
            found.append(Construct(":vars", line, col))
    return found


@dataclass(frozen=True)
class CorpusFile:
    """One PDDL text of the corpus; `rel` (its path under the data folder) is its id."""

    rel: str
    kind: str  # "domain" or "problem"
    text: str = field(repr=False, compare=False)
    path: Path | None = field(default=None, compare=False)  # None: assembled from JSON

    @property
    def source(self) -> str:
        """The collection it belongs to (first folder under the data folder)."""
        return self.rel.split("/", 1)[0]

    @property
    def folder(self) -> str:
        """Its folder relative to the data folder."""
        return self.rel.rsplit("/", 1)[0]

    @property
    def name(self) -> str:
        """Its file name."""
        return self.rel.rsplit("/", 1)[-1]

    def outside_subset(self) -> list[Construct]:
        """Constructs outside the supported subset, found by our own independent token scan."""
        return outside_subset_constructs(self.text)

    @property
    def domain_name(self) -> str | None:
        """The `(domain NAME)` it declares, found by a regular expression (domains only)."""
        m = _DOMAIN_NAME.search(_COMMENT.sub("", self.text))
        return m.group(1).lower() if m else None


@dataclass(frozen=True)
class CorpusPair:
    """A domain and one of its problems (None for a domain the corpus has no problem for)."""

    domain: CorpusFile
    problem: CorpusFile | None

    @property
    def problem_text(self) -> str:
        """The problem's text; for a domain without problems, a minimal empty task of it."""
        if self.problem is not None:
            return self.problem.text
        return empty_problem_text(self.domain.domain_name or "unknown")

    @property
    def id(self) -> str:
        """A readable test id."""
        if self.problem is None:
            return self.domain.rel
        if self.problem.folder == self.domain.folder:
            return f"{self.problem.rel}+{self.domain.name}"
        return f"{self.problem.rel}+{self.domain.rel}"


@dataclass
class Corpus:
    """Every PDDL file of the corpus, with the domain each problem belongs to."""

    root: Path
    files: list[CorpusFile]
    domain_of: dict[str, CorpusFile]  # problem rel -> its domain
    orphans: list[CorpusFile]  # problems whose domain could not be found

    def domains(self) -> list[CorpusFile]:
        """Every domain, sorted by path."""
        return [f for f in self.files if f.kind == "domain"]

    def problems(self) -> list[CorpusFile]:
        """Every problem, sorted by path."""
        return [f for f in self.files if f.kind == "problem"]

    def file(self, rel: str) -> CorpusFile:
        """The file at `rel` (relative to the data folder)."""
        for f in self.files:
            if f.rel == rel:
                return f
        raise KeyError(rel)

    def problems_of(self, domain: CorpusFile) -> list[CorpusFile]:
        """The problems of `domain` in natural order (p2 before p10)."""
        found = [p for p in self.problems() if self.domain_of.get(p.rel) == domain]
        return sorted(found, key=lambda p: natural_key(p.rel))

    def pairs(self) -> list[CorpusPair]:
        """Every problem with its domain, then every domain without a problem."""
        out = [
            CorpusPair(self.domain_of[p.rel], p) for p in self.problems() if p.rel in self.domain_of
        ]
        used = {pair.domain.rel for pair in out}
        out += [CorpusPair(d, None) for d in self.domains() if d.rel not in used]
        return out


def empty_problem_text(domain_name: str) -> str:
    """A problem with no objects, an empty initial state and an empty goal."""
    return f"(define (problem empty) (:domain {domain_name}) (:init) (:goal (and)))\n"


def natural_key(text: str) -> list[object]:
    """Sort key that orders embedded numbers numerically."""
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", text)]


def pddl_kind(text: str) -> str | None:
    """'domain' or 'problem' from the first `(define (...)` outside comments."""
    m = _DEFINE.search(_COMMENT.sub("", text))
    return m.group(1).lower() if m else None


def _find_domain(problem: Path, root: Path, domains: dict[Path, list[Path]]) -> Path | None:
    rel = problem.relative_to(root).as_posix()
    if rel.startswith(_LLM_IC + "/"):
        # GPT-4 wrote these problems for the gold domains of llm-plus-p.
        target = root / "llm-plus-p" / "domains" / problem.parent.name / "domain.pddl"
        return target if target.is_file() else None
    here = domains.get(problem.parent, [])
    if len(here) == 1:
        return here[0]
    if len(here) > 1:
        # pathways: domain_p01.pddl for p01.pddl; psr-small: p01-domain.pddl for p01-s2-....
        m = re.match(r"(p\d+)", problem.name)
        if m:
            tagged = [d for d in here if re.search(rf"(^|[_-]){m.group(1)}([_.-])", d.name)]
            if len(tagged) == 1:
                return tagged[0]
        plain = [d for d in here if d.name == "domain.pddl"]
        if plain:
            return plain[0]
        return _closest_domain(problem, here)
    parent = problem.parent
    if parent.name in _PROBLEM_FOLDERS:
        up = domains.get(parent.parent, [])
        return up[0] if len(up) == 1 else None
    # PDDLGym: problems of pddl/blocks.pddl live in pddl/blocks/ and pddl/blocks_test/.
    stem = parent.name.removesuffix("_test")
    sibling = parent.parent / f"{stem}.pddl"
    return sibling if sibling in domains.get(parent.parent, []) else None


_PROBLEM_DOMAIN = re.compile(r"\(\s*:domain\s+([^\s()]+)", re.IGNORECASE)


def _closest_domain(problem: Path, candidates: list[Path]) -> Path | None:
    """Among several domains of a folder, the one the problem names in `(:domain NAME)` whose
    file name shares the longest prefix, then the longest suffix, with the problem's (model
    answers: `q15-qb_problem_guided.pddl` goes with `q15-qa_domain_guided.pddl`); ties go to
    the shorter file name. None when no domain of the folder declares that name."""
    m = _PROBLEM_DOMAIN.search(
        _COMMENT.sub("", problem.read_text(encoding="utf-8", errors="replace"))
    )
    if m is None:
        return None
    wanted = m.group(1).lower()
    named = []
    for d in candidates:
        found = _DOMAIN_NAME.search(
            _COMMENT.sub("", d.read_text(encoding="utf-8", errors="replace"))
        )
        if found and found.group(1).lower() == wanted:
            named.append(d)
    if not named:
        return None
    stem = problem.stem

    def shared(a: str, b: str) -> int:
        return next((k for k, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))

    def score(d: Path) -> tuple[int, int, int, str]:
        prefix = shared(stem, d.stem)
        suffix = shared(stem[::-1], d.stem[::-1])
        return (-prefix, -suffix, len(d.name), d.name)

    return min(named, key=score)


def _world_model_domains(root: Path) -> list[CorpusFile]:
    """Domains of Guan et al. assembled from their JSON action models and predicate lists."""
    base = root / _WORLD_MODELS
    out = []
    specs = [
        ("household", "pddl.json", "predicates.txt"),
        ("logistics", "gpt-4_final_pddl.json", "gpt-4_final_predicates.txt"),
        ("tyreworld", "gpt-4_final_pddl.json", "gpt-4_final_predicates.txt"),
    ]
    for name, actions_file, predicates_file in specs:
        folder = base / "results" / name / "model_blocksworld" / "corrected"
        hierarchy = base / "prompts" / name / "hierarchy_requirements.json"
        if not (folder / actions_file).is_file() or not hierarchy.is_file():
            continue
        text = world_model_domain_text(
            name,
            json.loads((folder / actions_file).read_text(encoding="utf-8")),
            (folder / predicates_file).read_text(encoding="utf-8"),
            json.loads(hierarchy.read_text(encoding="utf-8")),
        )
        rel = (folder / actions_file).relative_to(root).as_posix()
        out.append(CorpusFile(rel, "domain", text, None))
    return out


def world_model_domain_text(
    name: str,
    actions: dict[str, dict[str, Any]],
    predicates: str,
    hierarchy: dict[str, Any],
) -> str:
    """PDDL domain text from an action-model JSON, a predicate list and a type hierarchy."""
    tree: dict[str, list[str]] = hierarchy.get("hierarchy", {})
    types: list[str] = []
    for parent, children in tree.items():
        types.append(f"{parent} - object")
        types.extend(f"{child} - {parent}" for child in children)
    reqs = " ".join(":" + r for r in hierarchy.get("requirements", []))
    preds = []
    for line in predicates.splitlines():
        line = line.strip()
        if line.startswith("("):
            # "(robot-at ?x - furnitureAppliance): true if ..." -> the declaration only
            preds.append(line[: line.index(")") + 1])
    lines = [
        f"(define (domain {name})",
        f"  (:requirements {reqs})",
        "  (:types " + " ".join(types) + ")",
        "  (:predicates",
        *("    " + p for p in preds),
        "  )",
    ]
    for title, action in actions.items():
        op = re.sub(r"[^a-z0-9]+", "_", title.lower()).strip("_")
        # "?x - furnitureAppliance: the furniture ..." -> "?x - furnitureAppliance"
        params = " ".join(str(p).split(":", 1)[0] for p in action["parameters"])
        lines += [
            f"  (:action {op}",
            f"    :parameters ({params})",
            f"    :precondition {action['preconditions']}",
            f"    :effect {action['effects']})",
        ]
    return "\n".join(lines) + "\n)\n"


@cache
def load_corpus(root: Path = DATA_DIR) -> Corpus:
    """Discover every PDDL file under `root` and pair each problem with its domain."""
    files: list[CorpusFile] = []
    domains: dict[Path, list[Path]] = {}
    kinds: dict[Path, str] = {}
    texts: dict[Path, str] = {}
    for path in sorted(root.rglob("*.pddl")):
        if path.relative_to(root).parts[0] == _RUN_RECORDS:
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        kind = pddl_kind(text)
        if kind is None:
            continue
        kinds[path], texts[path] = kind, text
        if kind == "domain":
            domains.setdefault(path.parent, []).append(path)
    by_path: dict[Path, CorpusFile] = {}
    for path, kind in kinds.items():
        cf = CorpusFile(path.relative_to(root).as_posix(), kind, texts[path], path)
        by_path[path] = cf
        files.append(cf)
    domain_of: dict[str, CorpusFile] = {}
    orphans: list[CorpusFile] = []
    for path, kind in kinds.items():
        if kind != "problem":
            continue
        dom = _find_domain(path, root, domains)
        if dom is None:
            orphans.append(by_path[path])
        else:
            domain_of[by_path[path].rel] = by_path[dom]
    files += _world_model_domains(root)
    files.sort(key=lambda f: natural_key(f.rel))
    return Corpus(root, files, domain_of, orphans)


def _sample_pairs(corpus: Corpus) -> list[CorpusPair]:
    """Per domain: its first problem, plus every problem of the LLM-written and buggy sets."""
    out = []
    for pair in corpus.pairs():
        p = pair.problem
        if p is None:
            out.append(pair)
            continue
        siblings = corpus.problems_of(pair.domain)
        if p == siblings[0] or p.rel.startswith(_LLM_IC) or "additional-notes" in p.rel:
            out.append(pair)
    return out


def _small_tasks(corpus: Corpus, per_domain: int) -> list[CorpusPair]:
    """The first `per_domain` problems of every domain (folders of problems count separately)."""
    out = []
    for dom in corpus.domains():
        by_folder: dict[str, list[CorpusFile]] = {}
        for p in corpus.problems_of(dom):
            if (
                p.rel.startswith(_LLM_IC)
                or p.source == _MODEL_ANSWERS
                or "additional-notes" in p.rel
                or p.source == "ipc2016-unsolvability"
            ):
                continue  # model-written, deliberately buggy or unsolvable: tested on their own
            by_folder.setdefault(p.folder, []).append(p)
        for probs in by_folder.values():
            out += [CorpusPair(dom, p) for p in probs[:per_domain]]
    return out


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    """Parametrize `corpus_file`, `corpus_pair` and `small_task` over the corpus."""
    wanted = {"corpus_file", "corpus_pair", "small_task"} & set(metafunc.fixturenames)
    if not wanted:
        return
    slow = metafunc.definition.get_closest_marker("slow") is not None
    corpus = load_corpus() if DATA_DIR.is_dir() else None
    for name in sorted(wanted):
        if corpus is None:
            metafunc.parametrize(
                name,
                [pytest.param(None, marks=pytest.mark.skip(reason=missing(DATA_DIR)))],
            )
            continue
        if name == "corpus_file":
            metafunc.parametrize(name, corpus.files, ids=[f.rel for f in corpus.files])
        elif name == "corpus_pair":
            pairs = corpus.pairs() if slow else _sample_pairs(corpus)
            metafunc.parametrize(name, pairs, ids=[p.id for p in pairs])
        else:
            tasks = _small_tasks(corpus, 2 if slow else 1)
            metafunc.parametrize(name, tasks, ids=[p.id for p in tasks])


@dataclass(frozen=True)
class TranslatorVerdict:
    """What the Fast Downward translator made of a domain and problem."""

    accepted: bool
    exit_code: int | None
    parsed: bool  # the translator got past parsing (it prints "Normalizing task")
    timed_out: bool
    output: str = field(repr=False)

    @property
    def error(self) -> str:
        """The translator's explanation of a rejection (its last lines)."""
        lines = [ln for ln in self.output.splitlines() if ln.strip()]
        return "\n".join(lines[-6:])


class Translator:
    """Runs the translator component of Fast Downward, caching verdicts for the session.

    It is invoked exactly as the `up_fast_downward` driver's `--translate` does it: the same
    interpreter, `-m fast_downward.translate` from the driver's build folder, in a temporary
    working directory. After `time_limit_s` a run is cut off as soon as parsing is done, and
    then counts as accepted (grounding large tasks takes minutes; parsing decides).
    """

    def __init__(self, time_limit_s: float = 5.0, parse_limit_s: float = 120.0) -> None:
        from unidomain.planner.fast_downward import driver_path

        self.time_limit_s = time_limit_s
        self.parse_limit_s = parse_limit_s
        self.build = driver_path().parent / "builds" / "release" / "bin"
        self._cache: dict[str, TranslatorVerdict] = {}

    def __call__(self, domain_text: str, problem_text: str) -> TranslatorVerdict:
        """The verdict for this pair of texts (run once per session)."""
        key = hashlib.sha256((domain_text + "\0" + problem_text).encode()).hexdigest()
        if key not in self._cache:
            self._cache[key] = self._run(domain_text, problem_text)
        return self._cache[key]

    def _run(self, domain_text: str, problem_text: str) -> TranslatorVerdict:
        env = {**os.environ, "PYTHONPATH": str(self.build), "PYTHONUNBUFFERED": "1"}
        with tempfile.TemporaryDirectory(prefix="unidomain-translate-") as tmp:
            work = Path(tmp)
            (work / "domain.pddl").write_text(domain_text, encoding="utf-8")
            (work / "problem.pddl").write_text(problem_text, encoding="utf-8")
            cmd = [
                sys.executable,
                "-m",
                "fast_downward.translate",
                "domain.pddl",
                "problem.pddl",
                "--sas-file",
                "output.sas",
            ]
            log = work / "translate.log"
            with log.open("w", encoding="utf-8") as fh:
                proc = subprocess.Popen(
                    cmd,
                    cwd=work,
                    env=env,
                    stdout=fh,
                    stderr=subprocess.STDOUT,
                    start_new_session=True,
                )
                timed_out = False
                try:
                    proc.wait(timeout=self.time_limit_s)
                except subprocess.TimeoutExpired:
                    # Cut it off only once parsing is done (a busy machine may need longer).
                    deadline = time.monotonic() + self.parse_limit_s
                    while (
                        proc.poll() is None
                        and "Normalizing task" not in log.read_text()
                        and time.monotonic() < deadline
                    ):
                        time.sleep(0.05)
                    if proc.poll() is None:
                        timed_out = True
                        os.killpg(proc.pid, signal.SIGKILL)
                        proc.wait()
            out = log.read_text(encoding="utf-8", errors="replace")
        parsed = "Normalizing task" in out
        accepted = proc.returncode == 0 or (timed_out and parsed)
        return TranslatorVerdict(
            accepted, None if timed_out else proc.returncode, parsed, timed_out, out
        )


@pytest.fixture(scope="session")
def translator() -> Translator:
    """The Fast Downward translator as an accept/reject oracle (verdicts cached per run)."""
    return Translator()


@pytest.fixture(scope="session")
def subset_scan() -> Callable[[str], list[Construct]]:
    """The independent scan for constructs outside the supported subset."""
    return outside_subset_constructs


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The external test data folder (../shared/data); skips when it is absent."""
    if not DATA_DIR.is_dir():
        pytest.skip(missing(DATA_DIR))
    return DATA_DIR


@pytest.fixture(scope="session")
def corpus(shared_data: Path) -> Corpus:
    """The discovered corpus (files, domains, problem-to-domain pairing)."""
    return load_corpus(shared_data)
