"""Corpus tests: every real PDDL file reads as it should (strict or `unsupported`), round-trips.

The corpus is ../shared/data (IPC collections, PDDLGym, ALFWorld, LLM+P, Guan et al.'s household
models, PlanBench, IPC 2016 unsolvability, Planetarium, ViLaIn ProDG, LLM-as-formalizer).
Whether a file is inside the supported subset is decided by `CorpusFile.outside_subset()`, a
token scan written independently of the reader, so a wrong `unsupported` verdict fails.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

from unidomain.pddl import (
    Diagnostic,
    Domain,
    Problem,
    ReadResult,
    check_problem,
    parse_domain,
    parse_problem,
    write_domain,
    write_problem,
)

DATA_DIR = Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
LLM_IC = "llm-plus-p/experiments/run0/problems/llm_ic_pddl/"
# Collections of model-written answers (not gold): broken text is expected there, so a file only
# has to read without an exception, with every error at a line, and round-trip when it reads.
LOCAL_MODEL_ANSWERS = "local-model-answers/"
ADDITIONAL_NOTES = "/additional-notes/"

# Gold files inside the subset that strict reading must reject, each for a real defect of the
# file that lenient reading repairs: rel -> (strict error code, line, text of the message).
KNOWN_DEFECTS: dict[str, tuple[str, int, str]] = {
    # `(aircraft?a)` in the precondition of refuel.
    "ipc-downward-benchmarks/zenotravel/domain.pddl": (
        "whitespace",
        35,
        "missing whitespace before '?' in 'aircraft?a'",
    ),
    # `(?obj -ball ?room -room ...)` in the parameters of drop.
    "pddlgym/pddlgym/pddl/easygripper.pddl": ("whitespace", 27, "missing whitespace in '-ball'"),
}


def _read(kind: str, text: str, rel: str, lenient: bool) -> ReadResult:
    return (parse_domain if kind == "domain" else parse_problem)(text, rel, lenient)


def _write(model: Domain | Problem | None) -> str:
    if isinstance(model, Domain):
        return write_domain(model)
    assert isinstance(model, Problem)
    return write_problem(model)


def _errors(result: ReadResult) -> list[Diagnostic]:
    return [d for d in result.diagnostics if d.is_error]


def _show(diags: list[Diagnostic]) -> str:
    return "\n".join(str(d) for d in diags[:8])


def test_corpus_is_discovered(corpus: Any) -> None:
    """Every collection is found, and every problem is paired with a domain."""
    sources = {f.source for f in corpus.files}
    assert sources >= {
        "ipc-downward-benchmarks",
        "ipc-potassco",
        "pddlgym",
        "alfworld",
        "llm-plus-p",
        "llm-world-models-household",
        "planbench",
        "ipc2016-unsolvability",
        "planetarium",
        "vilain-prodg",
        "llm-as-pddl-formalizer",
    }
    assert corpus.orphans == []
    assert len(corpus.domains()) >= 100 and len(corpus.problems()) >= 2000
    built = [f for f in corpus.files if f.path is None]
    assert {f.rel.split("/")[2] for f in built} == {"household", "logistics", "tyreworld"}
    # The pairing rules: per-problem domains, sibling folders, the GPT-4 problems.
    pairs = {p.problem.rel: p.domain.rel for p in corpus.pairs() if p.problem}
    assert pairs["ipc-downward-benchmarks/psr-small/p02-s5-n1-l3-f30.pddl"].endswith(
        "p02-domain.pddl"
    )
    assert pairs["ipc-downward-benchmarks/pathways/p03.pddl"].endswith("domain_p03.pddl")
    assert (
        pairs["pddlgym/pddlgym/pddl/blocks_test/problem10.pddl"]
        == "pddlgym/pddlgym/pddl/blocks.pddl"
    )
    assert pairs[LLM_IC + "termes/p01.pddl"] == "llm-plus-p/domains/termes/domain.pddl"
    # Several model-written domains in one folder: the one of the problem's (:domain NAME) with
    # the closest file name (`_guided` with `_guided`).
    answers = LOCAL_MODEL_ANSWERS
    assert pairs[answers + "q15-qb_problem_guided.pddl"] == answers + "q15-qa_domain_guided.pddl"
    assert (
        pairs[answers + "q15-noamx-contended-qb_problem.pddl"]
        == answers + "q15-noamx-contended-qa_domain.pddl"
    )


def test_independent_subset_scan_finds_constructs(subset_scan: Any) -> None:
    """The scan that decides 'outside the subset' finds what it should, outermost only."""
    text = """(define (domain d) (:requirements :adl)
      ; (forall (?c) (when ...)) in a comment does not count
      (:action a :parameters (?x)
        :precondition (or (p ?x) (q ?x))
        :effect (and (forall (?y) (when (p ?y) (q ?y))) (increase (total-cost) 1)
                     (increase (fuel ?x) 2))))"""
    found = [(c.keyword, c.line) for c in subset_scan(text)]
    assert found == [("or", 4), ("forall", 5), ("increase", 6)]


def test_file_reads_as_expected(corpus_file: Any) -> None:
    """Inside the subset: strict reading finds no error (or exactly the file's known defect,
    which lenient reading repairs). Outside: an `unsupported` error at every construct, naming
    it, and never an exception. Every error names its file and line."""
    f = corpus_file
    strict = _read(f.kind, f.text, f.rel, lenient=False)
    lenient = _read(f.kind, f.text, f.rel, lenient=True)
    for result in (strict, lenient):
        for d in _errors(result):
            assert d.file == f.rel and d.line is not None, str(d)
    outside = f.outside_subset()
    if outside:
        expected = sorted((c.line, c.column) for c in outside)
        for result in (strict, lenient):
            unsupported = [d for d in result.diagnostics if d.code == "unsupported"]
            assert sorted((d.line, d.column) for d in unsupported) == expected, _show(unsupported)
            for c, d in zip(
                sorted(outside, key=lambda c: (c.line, c.column)),
                sorted(unsupported, key=lambda d: (d.line, d.column)),
            ):
                assert c.keyword.lstrip(":") in d.message, (c, str(d))
        return
    if f.rel.startswith(LLM_IC):
        return  # GPT-4-written, not gold: expectations in test_llm_written_problem
    if f.rel.startswith(LOCAL_MODEL_ANSWERS):
        # Small local models' answers, some broken on purpose: lenient reading either gives a
        # usable model (which round-trips) or errors, each at its line (checked above).
        if lenient.ok:
            _assert_round_trip(f.kind, lenient)
        else:
            assert _errors(lenient), "no model and no error"
        return
    if f.rel in KNOWN_DEFECTS:
        code, line, text = KNOWN_DEFECTS[f.rel]
        errors = _errors(strict)
        assert {(d.code, d.line) for d in errors} == {(code, line)}, _show(errors)
        assert text in errors[0].message
        assert lenient.ok, _show(_errors(lenient))
        repairs = [d for d in lenient.diagnostics if d.code.startswith("repair-")]
        assert {d.line for d in repairs} == {line}
    else:
        assert strict.ok, _show(_errors(strict))
        assert lenient.ok, _show(_errors(lenient))
    _assert_round_trip(f.kind, lenient if f.rel in KNOWN_DEFECTS else strict)


def _assert_round_trip(kind: str, result: ReadResult) -> None:
    text = _write(result.model)
    assert _write(result.model) == text, "writing twice gave different bytes"
    again = _read(kind, text, "written.pddl", lenient=False)
    assert again.ok, _show(_errors(again)) + "\n---\n" + text
    # The canonical text needs no repair: strict reading reports nothing but what the model
    # itself declares (requirements outside the subset stay declared).
    allowed = {"requirement-outside-subset", "unknown-requirement"}
    assert {d.code for d in again.diagnostics} <= allowed, _show(again.diagnostics)
    assert again.model == result.model
    assert _write(again.model) == text


def test_round_trip_keeps_what_equality_ignores(corpus: Any) -> None:
    """Equality ignores positions only: a changed model is not equal (so the round trip can
    fail)."""
    f = corpus.file("ipc-downward-benchmarks/blocks/domain.pddl")
    dom = parse_domain(f.text, f.rel, lenient=False).model
    assert isinstance(dom, Domain)
    again = parse_domain(write_domain(dom), lenient=False).model
    assert again == dom
    assert isinstance(again, Domain)
    op = again.operators["stack"]
    again.operators["stack"] = type(op)(
        op.name, op.parameters, op.precondition, op.effect - {next(iter(op.effect))}, op.cost
    )
    assert again != dom


# --- the official buggy / alternative IPC files ----------------------------------------------


def _undeclared_init_names(text: str) -> dict[str, int]:
    """Names used in :init that :objects does not declare, with their first line.

    An independent regex reading of the file (not our reader).
    """
    body = re.sub(r";[^\n]*", "", text)
    objects = re.search(r"\(:objects(.*?)\)", body, re.S | re.I)
    assert objects is not None
    declared = {t.lower() for t in objects.group(1).split() if t != "-"}
    init_start = body.lower().index("(:init")
    goal_start = body.lower().index("(:goal")
    missing: dict[str, int] = {}
    for m in re.finditer(r"\(([^()]+)\)", body[init_start + 6 : goal_start]):
        words = m.group(1).split()
        line = body[: init_start + 6 + m.start()].count("\n") + 1
        for w in words[1:]:
            if w.lower() not in declared:
                missing.setdefault(w.lower(), line)
    return missing


BUGGY_IPC: dict[str, str] = {
    # file pattern -> what is wrong with it (README of the domain, and reading the files)
    "assembly-round-1-adl/additional-notes/instance-*-bug.pddl": (
        "init facts name parts that :objects never declares (fixed in the revised archive)"
    ),
    "assembly-round-1-adl/additional-notes/domain-source-2.pddl": (
        "older ADL version 2 of the domain: action variables (:vars), either-types, quantifiers"
    ),
    "logistics-round-1-adl/additional-notes/domain-incorrect.pddl": (
        "load/unload never update (at ?obj ?loc), and ':domain-axioms' is not a requirement"
    ),
    "movie-round-1-strips/additional-notes/domain-source-2.pddl": (
        "version 2 has an empty conjunction '(and)' as a precondition (legal PDDL)"
    ),
    "mystery-prime-round-*-strips/additional-notes/domain-source-2.pddl": (
        "version 2 lacks the bug fix of version 1: 'drink' allows ?n1 = ?n2"
    ),
    "schedule-adl-*/additional-notes/domain-not-equal.pddl": (
        "alternative with negated equality inside conditional effects (ADL)"
    ),
    "satellite-*/additional-notes/domain-adl.pddl": (
        "the ADL/numeric/temporal alternative the competition omitted"
    ),
}


def _bug_of(rel: str) -> str | None:
    from fnmatch import fnmatch

    for pattern, bug in BUGGY_IPC.items():
        if fnmatch(rel, "*/" + pattern):
            return bug
    return None


def test_every_buggy_ipc_file_is_covered(corpus: Any) -> None:
    """Each additional-notes file has an entry saying what is wrong with it."""
    notes = [f.rel for f in corpus.files if ADDITIONAL_NOTES in f.rel]
    assert len(notes) == 24
    assert [rel for rel in notes if _bug_of(rel) is None] == []


def _notes_file(corpus: Any, pattern: str) -> list[Any]:
    from fnmatch import fnmatch

    return [f for f in corpus.files if fnmatch(f.rel, "*/" + pattern)]


def test_buggy_assembly_instances_name_undeclared_objects(corpus: Any, translator: Any) -> None:
    """The six buggy assembly instances: every undeclared name is an error at its line, and
    Fast Downward (given its own copy of the assembly domain) rejects the same name."""
    files = _notes_file(corpus, "assembly-round-1-adl/additional-notes/instance-*-bug.pddl")
    assert len(files) == 6
    fd_domain = corpus.file("ipc-downward-benchmarks/assembly/domain.pddl")
    for f in files:
        expected = _undeclared_init_names(f.text)
        assert expected, f.rel
        dom = parse_domain(corpus.domain_of[f.rel].text, lenient=True).model
        prob = parse_problem(f.text, f.rel, lenient=False)
        assert prob.ok, _show(_errors(prob))
        assert isinstance(dom, Domain) and isinstance(prob.model, Problem)
        found: dict[str, int] = {}
        for d in check_problem(dom, prob.model):
            if d.code == "undefined-object":
                name = re.match(r"'([^']+)'", d.message)
                assert name is not None and d.line is not None
                found.setdefault(name.group(1), d.line)
        assert found == expected, f.rel
        verdict = translator(fd_domain.text, f.text)
        assert not verdict.accepted and "Undefined object" in verdict.output
        first = min(expected, key=lambda n: expected[n])
        assert f"Got: {first}" in verdict.output


def test_incorrect_logistics_domain(corpus: Any) -> None:
    """The requirement that does not exist is reported at its line; the quantified effects are
    unsupported; the bug itself (load/unload do not move the package) is visible in the model.

    That bug is semantic: nothing in the text is ill-formed, so no checker can flag it."""
    (f,) = _notes_file(corpus, "logistics-round-1-adl/additional-notes/domain-incorrect.pddl")
    res = parse_domain(f.text, f.rel, lenient=False)
    unknown = [d for d in res.diagnostics if d.code == "unknown-requirement"]
    assert [(d.line, ":domain-axioms" in d.message) for d in unknown] == [(2, True)]
    assert [d.line for d in res.diagnostics if d.code == "unsupported"] == [28, 37]
    assert isinstance(res.model, Domain)
    load, unload = res.model.operators["load"], res.model.operators["unload"]
    assert {lit.predicate for lit in load.effect} == {"in"}
    assert {(lit.predicate, lit.positive) for lit in unload.effect} == {("in", False)}


def test_movie_version_two_empty_conjunction(corpus: Any) -> None:
    """`:precondition (and)` is legal: it reads to an empty precondition, without an error."""
    (f,) = _notes_file(corpus, "movie-round-1-strips/additional-notes/domain-source-2.pddl")
    res = parse_domain(f.text, f.rel, lenient=False)
    assert res.ok
    assert [d.code for d in res.diagnostics] == ["missing-requirements"]
    assert isinstance(res.model, Domain)
    assert res.model.operators["reset-counter"].precondition == frozenset()


def test_mystery_prime_version_two_lacks_the_fix(corpus: Any) -> None:
    """Without the fix, nothing forbids ?n1 = ?n2 in `drink`. The text is well-formed, so the
    reader must accept it (and so does Fast Downward; see the differential test)."""
    pattern = "mystery-prime-round-*-strips/additional-notes/domain-source-2.pddl"
    files = _notes_file(corpus, pattern)
    assert len(files) == 2
    for f in files:
        res = parse_domain(f.text, f.rel, lenient=False)
        assert res.ok and isinstance(res.model, Domain)
        drink = res.model.operators["drink"]
        assert all(lit.predicate != "=" for lit in drink.precondition)


ALTERNATIVES = {
    # pattern -> the constructs (as our diagnostics name them) that put the file outside
    "schedule-adl-*/additional-notes/domain-not-equal.pddl": {"(forall)", "(when)"},
    "satellite-strips-*/additional-notes/domain-adl.pddl": {"(when)"},
    "satellite-numeric-*/additional-notes/domain-adl.pddl": {
        "(>=)",
        "(decrease)",
        "(increase)",
        "(when)",
    },
    "satellite-time-*/additional-notes/domain-adl.pddl": {"(:durative-action)"},
    "satellite-complex-*/additional-notes/domain-adl.pddl": {"(:durative-action)"},
    "assembly-round-1-adl/additional-notes/domain-source-2.pddl": {
        "(forall)",
        "(or)",
        "(when)",
        "(:vars)",
    },
}


@pytest.mark.parametrize("pattern", sorted(ALTERNATIVES))
def test_alternative_ipc_domains_are_unsupported(corpus: Any, pattern: str) -> None:
    """The ADL, numeric and temporal alternatives are refused for exactly their constructs,
    each named in an `unsupported` error with its line, in both reading modes."""
    files = _notes_file(corpus, pattern)
    assert files
    for f in files:
        for lenient in (False, True):
            res = parse_domain(f.text, f.rel, lenient=lenient)
            # Strict reading also refuses the requirements the planner does not accept
            # (:fluents, :durative-actions); lenient reading drops them with a warning.
            refused = {"requirement-refused"} if not lenient else set()
            assert all(d.code in {"unsupported"} | refused and d.line for d in _errors(res))
            errors = [d for d in _errors(res) if d.code == "unsupported"]
            assert errors
            named = {
                m.group(0)
                for d in errors
                for m in [re.search(r"\((:?[a-z<>=-]+)\)|'either'", d.message)]
                if m
            }
            assert named == ALTERNATIVES[pattern], f.rel


# --- GPT-4-written problems of LLM+P ---------------------------------------------------------

# Problems that fail, with the first error (code, line, a word of the message); every other
# problem of the set parses leniently and checks without error against its gold domain.
LLM_IC_FAILURES: dict[str, tuple[str, int, str]] = {
    "blocksworld/p08.pddl": ("undefined-object", 7, "'table'"),
    "storage/p01.pddl": ("undefined-object", 13, "'container-0-0'"),
    "storage/p12.pddl": ("undefined-object", 13, "'container-0-0'"),
    "tyreworld/p20.pddl": ("syntax", 34, "in :init, got '...'"),  # GPT-4 elided the rest
}


def _llm_ic_files() -> list[str]:
    root = DATA_DIR / LLM_IC
    if not root.is_dir():
        return []
    return sorted(p.relative_to(root).as_posix() for p in root.rglob("*.pddl"))


@pytest.mark.parametrize("name", _llm_ic_files() or ["<corpus missing>"])
def test_llm_written_problem(corpus: Any, name: str) -> None:
    """A GPT-4-written problem parses leniently against its gold domain, or its first error
    names the line (and it is the one we know of)."""
    f = corpus.file(LLM_IC + name)
    dom_file = corpus.domain_of[f.rel]
    dom = parse_domain(dom_file.text, dom_file.rel, lenient=True)
    assert isinstance(dom.model, Domain)
    prob = parse_problem(f.text, f.rel, lenient=True)
    diags = list(prob.diagnostics)
    if prob.ok:
        assert isinstance(prob.model, Problem)
        diags += check_problem(dom.model, prob.model)
    errors = [d for d in diags if d.is_error]
    if name not in LLM_IC_FAILURES:
        assert errors == [], _show(errors)
        return
    code, line, word = LLM_IC_FAILURES[name]
    assert errors, "expected an error"
    first = min(errors, key=lambda d: (d.line or 0, d.column or 0))
    assert (first.code, first.line) == (code, line), str(first)
    assert word in first.message and first.file == f.rel
