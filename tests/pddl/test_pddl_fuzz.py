"""Fuzzing the reader and checks (hypothesis): hostile text never breaks them, and what `check`
accepts, the Fast Downward translator accepts too.

Inputs: random PDDL-like token streams (keywords, names, variables, parentheses, numbers,
unicode, fences, comments, BOMs) and mutations of real files (tokens deleted, duplicated,
swapped, glued, replaced; parentheses and unicode inserted) of the corpus in ../shared/data and
of the shipped examples.

Properties:
- robustness: reading in both modes, `check_domain` / `check_problem`, writing, re-reading,
  validating a plan and `parse_plan` raise nothing but `InputError` (plan syntax); every error
  names a line; every example finishes within its deadline (a hang is cut off by an alarm);
- round trip: text that reads strictly without error is written canonically, reads back
  strictly to the same model, and writes to the same bytes;
- oracle: when our verdict on a domain and problem is "no error", the translator accepts the
  raw texts (strict reading) or, with lenient reading, our canonical writing of them; a
  disagreement is allowed only for a reason the differential test names and checks.

The default run keeps the translator calls few (`ORACLE_EXAMPLES`); the `slow` sweep runs
many more examples of each property.
"""

from __future__ import annotations

import re
import signal
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from datetime import timedelta
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_differential import REASONS, Verdict, our_verdict

from unidomain.errors import InputError
from unidomain.pddl import (
    Domain,
    Problem,
    check_domain,
    check_problem,
    parse_domain,
    parse_plan,
    parse_problem,
    validate_plan,
    write_domain,
    write_problem,
)
from unidomain.pddl.model import Plan, PlanStep

EXAMPLES = Path(__file__).resolve().parents[2] / "data" / "examples"
ROBUST_EXAMPLES = 150  # per property, default run (no translator call)
ORACLE_EXAMPLES = 30  # translator calls stay few in the default run
SLOW_FACTOR = 20
DEADLINE = timedelta(seconds=10)  # per example, generous for a busy 2-core machine
HANG_S = 60  # an example still running after this is a hang: the alarm fails it

VOCAB = [
    "(",
    ")",
    "(",
    ")",
    "define",
    "domain",
    "problem",
    ":domain",
    ":requirements",
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":equality",
    ":action-costs",
    ":adl",
    ":types",
    ":constants",
    ":predicates",
    ":functions",
    ":action",
    ":parameters",
    ":precondition",
    ":effect",
    ":objects",
    ":init",
    ":goal",
    ":metric",
    "minimize",
    "total-cost",
    "increase",
    "and",
    "not",
    "or",
    "forall",
    "exists",
    "when",
    "imply",
    "either",
    "=",
    "-",
    "number",
    "object",
    "?x",
    "?y",
    "?",
    "a",
    "b",
    "c",
    "p",
    "q",
    "on",
    "block",
    "1",
    "-1",
    "2.5",
    ";comment\n",
    "```pddl\n",
    "```\n",
    "🤖",
    "é",
    "\u00a0",
    "\ufeff",
    "Here is the domain:",
    "hand_free?r",
    "?x-block",
    "-block",
    "(and",
    "))",
    "((",
    "\t",
    "\n",
]

ORACLE_CALLS: list[int] = []  # translator calls per oracle example (read by the last test)
_TOKEN = re.compile(r";[^\n]*|\(|\)|[^\s();]+")


def tokens_of(text: str) -> list[str]:
    """Parentheses, names and comments of `text` (white space dropped)."""
    return _TOKEN.findall(text)


def join_tokens(tokens: list[str]) -> str:
    """Tokens separated by a space (a newline after a comment, which needs one)."""
    out = []
    for tok in tokens:
        out.append(tok)
        out.append("\n" if tok.startswith(";") else " ")
    return "".join(out)


@contextmanager
def hang_guard(seconds: int = HANG_S) -> Iterator[None]:
    """Fail (instead of hanging the suite) when the body runs longer than `seconds`."""

    def expired(*_args: object) -> None:
        raise TimeoutError(f"example still running after {seconds} s")

    old = signal.signal(signal.SIGALRM, expired)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def _exercise(text: str, kind: str) -> None:
    """Everything `check`, `fmt` and `solve` do with a text; only our own errors may escape."""
    read = parse_domain if kind == "domain" else parse_problem
    for lenient in (True, False):
        res = read(text, "fuzz.pddl", lenient)
        for d in res.diagnostics:
            if d.is_error:
                assert d.file == "fuzz.pddl" and d.line is not None and d.line >= 1, str(d)
        model = res.model
        if isinstance(model, Domain):
            check_domain(model)
            if res.ok:
                _round_trip(model, lenient)
        elif isinstance(model, Problem):
            check_problem(_BLOCKS_DOMAIN, model)
            # A lenient read of a problem with no (:domain) leaves the name to whoever gives
            # it its domain (a warning); there is nothing canonical to write until then.
            if res.ok and model.domain_name:
                _round_trip(model, lenient)


_BLOCKS = parse_domain((EXAMPLES / "blocks" / "domain.pddl").read_text(), lenient=False).model
assert isinstance(_BLOCKS, Domain)
_BLOCKS_DOMAIN: Domain = _BLOCKS


def _round_trip(model: Domain | Problem, lenient: bool) -> None:
    """The canonical text reads back strictly (to the same model when read strictly) and
    writes to the same bytes."""
    write: Callable[[Any], str] = write_domain if isinstance(model, Domain) else write_problem
    read = parse_domain if isinstance(model, Domain) else parse_problem
    text = write(model)
    again = read(text, "w.pddl", lenient=False)
    assert again.ok, (text, [str(d) for d in again.diagnostics])
    if not lenient:
        assert again.model == model
    assert write(again.model) == text


_MUTATIONS = ("delete", "duplicate", "swap", "glue", "open", "close", "replace", "unicode")


@st.composite
def mutated(draw: st.DrawFn, text: str) -> str:
    """`text` with 1 to 6 random token-level mutations."""
    toks = tokens_of(text)
    for _ in range(draw(st.integers(1, 6))):
        if not toks:
            toks = ["("]
        i = draw(st.integers(0, len(toks) - 1))
        op = draw(st.sampled_from(_MUTATIONS))
        if op == "delete":
            del toks[i]
        elif op == "duplicate":
            toks.insert(i, toks[i])
        elif op == "swap" and i + 1 < len(toks):
            toks[i], toks[i + 1] = toks[i + 1], toks[i]
        elif op == "glue" and i + 1 < len(toks) and not toks[i].startswith(";"):
            toks[i : i + 2] = [toks[i] + toks[i + 1]]
        elif op == "open":
            toks.insert(i, "(")
        elif op == "close":
            toks.insert(i, ")")
        elif op == "replace":
            toks[i] = draw(st.sampled_from(VOCAB))
        elif op == "unicode":
            toks[i] = toks[i] + draw(st.sampled_from(["🤖", "é", "\u00a0", "ß", "\u200b"]))
    return join_tokens(toks)


def _sublists(toks: list[str]) -> list[tuple[int, int]]:
    """(start, end) token spans of every balanced parenthesised list."""
    spans, opened = [], []
    for k, tok in enumerate(toks):
        if tok == "(":
            opened.append(k)
        elif tok == ")" and opened:
            spans.append((opened.pop(), k + 1))
    return spans


_KEEPING = ("drop-list", "copy-list", "swap-lists", "rename", "case")


@st.composite
def reshaped(draw: st.DrawFn, text: str) -> str:
    """`text` with 0 to 3 mutations that keep it balanced: a list dropped, copied, swapped with
    another, a name renamed to another name of the text, a name's case changed. Many results
    are still valid PDDL, so the oracle meets accepted texts."""
    toks = tokens_of(text)
    names = sorted({t for t in toks if re.fullmatch(r"[a-z][a-z0-9_-]*", t, re.I)})
    for _ in range(draw(st.integers(0, 3))):
        if not toks:
            break
        spans = _sublists(toks)
        op = draw(st.sampled_from(_KEEPING))
        if op in ("drop-list", "copy-list", "swap-lists") and len(spans) > 2:
            a, b = draw(st.sampled_from(spans))
            if op == "drop-list":
                toks[a:b] = []
            elif op == "copy-list":
                toks[b:b] = toks[a:b]
            else:
                c, d = draw(st.sampled_from(spans))
                if b <= c:
                    toks = toks[:a] + toks[c:d] + toks[b:c] + toks[a:b] + toks[d:]
        elif op == "rename" and names:
            old, new = draw(st.sampled_from(names)), draw(st.sampled_from(names))
            k = draw(st.sampled_from([i for i, t in enumerate(toks) if t in names] or [0]))
            if toks[k] == old or draw(st.booleans()):
                toks[k] = new
        elif op == "case" and names:
            k = draw(st.integers(0, len(toks) - 1))
            toks[k] = toks[k].upper()
    return join_tokens(toks)


token_streams = st.lists(st.one_of(st.sampled_from(VOCAB), st.text(max_size=6)), max_size=120).map(
    lambda toks: " ".join(toks)
)


def _seed_texts() -> list[tuple[str, str]]:
    """(kind, text) of the shipped examples (always present)."""
    out = []
    for p in sorted(EXAMPLES.rglob("*")):
        if p.suffix in (".pddl", ".txt") and p.is_file() and "(define" in p.read_text():
            text = p.read_text(encoding="utf-8")
            out.append(("domain" if "(domain" in text.split(")")[0] else "problem", text))
    return out


def _corpus_seeds(corpus: Any, limit: int) -> list[tuple[str, str]]:
    """(kind, text) of small corpus files, a deterministic spread over the collections."""
    small = [f for f in corpus.files if len(f.text) < 3000]
    step = max(1, len(small) // limit)
    return [(f.kind, f.text) for f in small[::step][:limit]]


def _corpus_pairs(corpus: Any, limit: int) -> list[tuple[str, str]]:
    """(domain text, problem text) of small corpus pairs inside the subset."""
    pairs = [
        (p.domain.text, p.problem_text)
        for p in corpus.pairs()
        if len(p.domain.text) + len(p.problem_text) < 5000
    ]
    step = max(1, len(pairs) // limit)
    return pairs[::step][:limit]


@pytest.fixture(scope="module")
def seeds(corpus: Any) -> list[tuple[str, str]]:
    """Texts to mutate: the examples and small corpus files."""
    return _seed_texts() + _corpus_seeds(corpus, 200)


@pytest.fixture(scope="module")
def seed_pairs(corpus: Any) -> list[tuple[str, str]]:
    """Domain and problem texts to mutate for the oracle."""
    blocks = EXAMPLES / "blocks"
    own = [
        ((blocks / "domain.pddl").read_text(), (blocks / name).read_text())
        for name in ("three-blocks.pddl", "eight-blocks.pddl")
    ]
    return own + _corpus_pairs(corpus, 100)


# --- robustness ------------------------------------------------------------------------------

# The default run is derandomized (the same examples every run: no flaky CI); the slow sweeps
# draw new examples each time.
_FAST = settings(
    max_examples=ROBUST_EXAMPLES,
    derandomize=True,
    deadline=DEADLINE,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
_SLOW = settings(_FAST, max_examples=ROBUST_EXAMPLES * SLOW_FACTOR, derandomize=False)


def _token_stream_property(text: str) -> None:
    with hang_guard():
        for kind in ("domain", "problem"):
            _exercise(text, kind)
            _exercise(f"(define ({kind} fuzz) {text})", kind)


@_FAST
@given(token_streams)
def test_token_streams_never_break_the_reader(text: str) -> None:
    _token_stream_property(text)


@pytest.mark.slow
@_SLOW
@given(token_streams)
def test_token_streams_never_break_the_reader_sweep(text: str) -> None:
    _token_stream_property(text)


def _mutation_property(data: st.DataObject, seeds: list[tuple[str, str]]) -> None:
    kind, text = data.draw(st.sampled_from(seeds), label="seed")
    bad = data.draw(mutated(text), label="mutated")
    with hang_guard():
        _exercise(bad, kind)


@_FAST
@given(data=st.data())
def test_mutated_files_never_break_the_reader(
    data: st.DataObject, seeds: list[tuple[str, str]]
) -> None:
    _mutation_property(data, seeds)


@pytest.mark.slow
@_SLOW
@given(data=st.data())
def test_mutated_files_never_break_the_reader_sweep(
    data: st.DataObject, seeds: list[tuple[str, str]]
) -> None:
    _mutation_property(data, seeds)


@_FAST
@given(st.text(max_size=300), st.lists(st.sampled_from(["a", "b", "c", "d"]), max_size=3))
def test_plans_never_break_the_simulator(text: str, args: list[str]) -> None:
    """Any plan text: a plan or a PlanSyntaxError; any step: a verdict, never an exception."""
    blocks = EXAMPLES / "blocks"
    dom = parse_domain((blocks / "domain.pddl").read_text()).model
    prob = parse_problem((blocks / "three-blocks.pddl").read_text()).model
    assert isinstance(dom, Domain) and isinstance(prob, Problem)
    with hang_guard():
        try:
            plan = parse_plan(text, "fuzz.plan")
        except InputError as exc:
            assert "fuzz.plan:" in str(exc)
            plan = Plan(())
        for steps in (plan.steps, (PlanStep("pick-up", tuple(args)),)):
            result = validate_plan(dom, prob, Plan(tuple(steps)))
            assert result.message


# --- the oracle: what `check` accepts, the translator accepts ---------------------------------


def _fake_pair(domain_text: str, problem_text: str, scan: Callable[[str], list[Any]]) -> Any:
    """A pair shaped like the corpus pairs the differential test's reasons read."""

    def file(rel: str, text: str) -> Any:
        return SimpleNamespace(rel=rel, text=text, outside_subset=lambda: scan(text))

    return SimpleNamespace(
        domain=file("fuzz-domain.pddl", domain_text),
        problem=file("fuzz-problem.pddl", problem_text),
        problem_text=problem_text,
    )


def _oracle(
    domain_text: str, problem_text: str, translator: Any, scan: Callable[[str], list[Any]]
) -> int:
    """Check the oracle property on one pair; returns how many translator calls it made.

    Strict reading judges the files as they are: when it finds no error, the translator must
    accept the raw texts (or disagree for a reason the differential test names). Lenient
    reading judges what `solve` sends, our canonical writing of the repaired models: when it
    finds no error, the translator must accept that writing."""
    pair = _fake_pair(domain_text, problem_text, scan)
    calls = 0
    for lenient in (False, True):
        ours = our_verdict(pair, lenient)
        if ours.verdict is not Verdict.ACCEPT:
            continue  # rejected (or outside the subset): nothing to hold the translator to
        if not lenient:
            fd = translator(domain_text, problem_text)
            calls += 1
            named = fd.accepted or [r.__name__ for r in REASONS[lenient] if r(pair, ours, fd)]
            assert named, (
                "check --strict accepts, the translator refuses:"
                f"\n{fd.error}\n--- domain:\n{domain_text}\n--- problem:\n{problem_text}"
            )
            continue
        if any(d.code == "undefined-constant" for d in ours.diagnostics):
            continue  # solve declares those objects as constants for the planner
        assert ours.domain is not None and ours.problem is not None
        dom, prob = write_domain(ours.domain), write_problem(ours.problem)
        written = translator(dom, prob)
        calls += 1
        assert written.accepted, (
            f"check accepts, the translator refuses our writing:\n{written.error}"
            f"\n--- domain:\n{dom}\n--- problem:\n{prob}"
        )
    return calls


def _oracle_property(
    data: st.DataObject, seed_pairs: list[tuple[str, str]], translator: Any, scan: Any
) -> None:
    domain_text, problem_text = data.draw(st.sampled_from(seed_pairs), label="pair")
    which = data.draw(st.sampled_from(["domain", "problem", "both"]), label="mutate")
    # Mostly balanced reshaping (often still valid), sometimes any mutation.
    change = data.draw(st.sampled_from([reshaped, reshaped, reshaped, mutated]), label="how")
    if which in ("domain", "both"):
        domain_text = data.draw(change(domain_text), label="domain")
    if which in ("problem", "both"):
        problem_text = data.draw(change(problem_text), label="problem")
    with hang_guard(HANG_S * 3):
        ORACLE_CALLS.append(_oracle(domain_text, problem_text, translator, scan))


_ORACLE = settings(
    max_examples=ORACLE_EXAMPLES,
    derandomize=True,
    deadline=None,  # translator runs: bounded by the translator's own limits
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


@_ORACLE
@given(data=st.data())
def test_what_check_accepts_the_translator_accepts(
    data: st.DataObject, seed_pairs: list[tuple[str, str]], translator: Any, subset_scan: Any
) -> None:
    _oracle_property(data, seed_pairs, translator, subset_scan)


@pytest.mark.slow
@settings(_ORACLE, max_examples=ORACLE_EXAMPLES * SLOW_FACTOR, derandomize=False)
@given(data=st.data())
def test_what_check_accepts_the_translator_accepts_sweep(
    data: st.DataObject, seed_pairs: list[tuple[str, str]], translator: Any, subset_scan: Any
) -> None:
    _oracle_property(data, seed_pairs, translator, subset_scan)


def test_the_oracle_can_fail(translator: Any, subset_scan: Any) -> None:
    """A pair we accept and the translator refuses fails the oracle (so it tests something)."""
    dom = "(define (domain d) (:predicates (p)) (:action a :parameters () :effect (p)))"
    prob = "(define (problem q) (:domain d) (:init) (:goal (p)))"
    assert _oracle(dom, prob, translator, subset_scan) >= 1
    wrong_name = prob.replace("(:domain d)", "(:domain e)")
    real = translator(dom, wrong_name)
    assert not real.accepted

    class Lenient:  # a translator that refuses everything
        def __call__(self, *_texts: str) -> Any:
            return real

    with pytest.raises(AssertionError, match="the translator refuses"):
        _oracle(dom, prob, Lenient(), subset_scan)


def test_the_oracle_met_accepted_texts() -> None:
    """The oracle examples above (run first, in file order) called the translator on texts
    that `check` accepts, not only on rejected ones."""
    if not ORACLE_CALLS:
        pytest.skip("the oracle test did not run in this session")
    accepted = sum(1 for n in ORACLE_CALLS if n)
    print(f"oracle: {len(ORACLE_CALLS)} examples, {accepted} accepted by check, ", end="")
    print(f"{sum(ORACLE_CALLS)} translator calls")
    assert accepted >= len(ORACLE_CALLS) // 5, ORACLE_CALLS
