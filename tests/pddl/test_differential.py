"""Differential test: our reader and checks agree with the Fast Downward translator.

What is compared. The translator needs a domain and a problem, so the unit is a pair: every
problem with its domain, and every domain that has no problem with an empty problem of its
own. Our verdict is the reading that decides whether `unidomain check` reports an error and
whether `unidomain solve` hands the task to the planner: parse both files, then
`check_domain` and `check_problem`; any error rejects.

Which reading mode. LENIENT reading is compared first, because it is the default of `check`
and `solve`. It is more forgiving than the translator exactly where it repairs LLM-style text;
strict reading is stricter than the translator on glued `?` (its tokenizer inserts a space
before every `?`). Strict reading is compared too, as a second verdict. Every disagreement in
either mode must have one of the named reasons below, each checked against its evidence;
anything else fails.

Outside the subset. Pairs with a construct outside the supported subset get our verdict
`unsupported`; they are not compared for accept/reject, but the verdict itself is checked
against the independent scan of the texts.

Accepted pairs are compared further: the translator's own parse of the task (in process) must
give the same types, objects, predicates, actions, initial state and goal as our model.

The default run uses a sample (the first problem of every domain, every domain without
problems, every GPT-4-written and every buggy IPC problem); the `slow` test sweeps all pairs.
"""

from __future__ import annotations

import enum
import re
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

from unidomain.pddl import (
    Diagnostic,
    Domain,
    Problem,
    check_domain,
    check_problem,
    parse_domain,
    parse_problem,
)


class Verdict(str, enum.Enum):
    """Our reading of a pair."""

    ACCEPT = "accept"
    REJECT = "reject"
    UNSUPPORTED = "unsupported"


@dataclass
class Ours:
    """Our verdict on a pair, with what led to it."""

    verdict: Verdict
    diagnostics: list[Diagnostic] = field(default_factory=list)
    domain: Domain | None = None
    problem: Problem | None = None

    @property
    def errors(self) -> list[Diagnostic]:
        """The errors among the diagnostics."""
        return [d for d in self.diagnostics if d.is_error]


def our_verdict(pair: Any, lenient: bool) -> Ours:
    """Read and check a pair the way `unidomain check DOMAIN PROBLEM` does."""
    dres = parse_domain(pair.domain.text, pair.domain.rel, lenient)
    prel = pair.problem.rel if pair.problem is not None else "empty-problem.pddl"
    pres = parse_problem(pair.problem_text, prel, lenient)
    diags = dres.diagnostics + pres.diagnostics
    dom = dres.model if isinstance(dres.model, Domain) else None
    prob = pres.model if isinstance(pres.model, Problem) else None
    if dres.ok and dom is not None:
        diags = diags + check_domain(dom)
        if pres.ok and prob is not None:
            diags = diags + check_problem(dom, prob)
    errors = [d for d in diags if d.is_error]
    if any(d.code == "unsupported" for d in errors):
        return Ours(Verdict.UNSUPPORTED, diags, dom, prob)
    return Ours(Verdict.REJECT if errors else Verdict.ACCEPT, diags, dom, prob)


def _names_in(output: str) -> list[str]:
    """The names the translator complains about ("Got: X")."""
    return [m.group(1) for m in re.finditer(r"^Got: (\S+)", output, re.MULTILINE)]


# --- named reasons for disagreements -----------------------------------------------------------


def lenient_repair(pair: Any, ours: Ours, fd: Any) -> str | None:
    """LENIENT_REPAIR: we accept only because lenient reading repaired the text (the translator
    has no repairs). Evidence: strict reading rejects, exactly at lines that were repaired."""
    if ours.verdict is not Verdict.ACCEPT or fd.accepted:
        return None
    repaired = {(d.file, d.line) for d in ours.diagnostics if d.code.startswith("repair-")}
    strict = our_verdict(pair, lenient=False)
    if not repaired or strict.verdict is not Verdict.REJECT:
        return None
    if {(d.file, d.line) for d in strict.errors} <= repaired:
        return "LENIENT_REPAIR"
    return None


def problem_object_in_action(_pair: Any, ours: Ours, fd: Any) -> str | None:
    """PROBLEM_OBJECT_IN_ACTION: an action names an object that is no domain constant. The
    translator requires it in :constants; we accept it when the problem declares it (with an
    `undefined-constant` warning), and `solve` declares it a constant for the planner.
    Evidence: our warning and the translator's "Undefined object" name the same object, and the
    problem declares it."""
    if ours.verdict is not Verdict.ACCEPT or fd.accepted or ours.problem is None:
        return None
    warned = {
        m.group(1)
        for d in ours.diagnostics
        if d.code == "undefined-constant"
        for m in [re.match(r"'([^']+)'", d.message)]
        if m
    }
    got = _names_in(fd.output)
    if (
        "Undefined object" in fd.output
        and got
        and got[0] in warned
        and got[0] in ours.problem.objects
    ):
        return "PROBLEM_OBJECT_IN_ACTION"
    return None


def fd_splits_glued_variables(pair: Any, ours: Ours, fd: Any) -> str | None:
    """FD_SPLITS_GLUED_VARIABLES (strict mode): the translator's tokenizer inserts a space
    before every '?', so `(aircraft?a)` is `(aircraft ?a)` to it, while strict reading rejects
    the missing whitespace. Evidence: every strict error is that one, and lenient reading (which
    splits the same way) accepts."""
    if ours.verdict is not Verdict.REJECT or not fd.accepted:
        return None
    if (
        ours.errors
        and all("missing whitespace before '?'" in d.message for d in ours.errors)
        and our_verdict(pair, lenient=True).verdict is Verdict.ACCEPT
    ):
        return "FD_SPLITS_GLUED_VARIABLES"
    return None


REASONS = {
    True: [lenient_repair, problem_object_in_action],
    False: [problem_object_in_action, fd_splits_glued_variables],
}


def compare(pair: Any, translator: Any, lenient: bool) -> str:
    """'agree', 'unsupported' or the name of the reason for a disagreement; fails otherwise."""
    ours = our_verdict(pair, lenient)
    fd = translator(pair.domain.text, pair.problem_text)
    mode = "lenient" if lenient else "strict"
    assert fd.exit_code in (0, 31, None), f"translator exit {fd.exit_code}:\n{fd.error}"
    if ours.verdict is Verdict.UNSUPPORTED:
        scanned = pair.domain.outside_subset() + (
            pair.problem.outside_subset() if pair.problem is not None else []
        )
        assert scanned, (
            "'unsupported' but the scan finds nothing outside the subset:\n"
            + "\n".join(str(d) for d in ours.errors)
        )
        return "unsupported"
    if (ours.verdict is Verdict.ACCEPT) == fd.accepted:
        if not fd.accepted:
            # Both reject: the name the translator complains about is one we name too (in an
            # error, or in the warning of PROBLEM_OBJECT_IN_ACTION, where it stops earlier).
            text = " ".join(
                d.message for d in ours.diagnostics if d.is_error or d.code == "undefined-constant"
            )
            for name in _names_in(fd.output):
                assert name in text, f"translator: {fd.error}\nours: {text}"
        return "agree"
    for reason in REASONS[lenient]:
        named = reason(pair, ours, fd)
        if named:
            return named
    ours_text = "\n".join(str(d) for d in ours.errors) or "(no errors)"
    pytest.fail(
        f"{mode}: we say {ours.verdict.value}, the translator says "
        f"{'accept' if fd.accepted else 'reject'}\nours:\n{ours_text}\n"
        f"translator:\n{fd.error}"
    )


def test_reader_agrees_with_translator(corpus_pair: Any, translator: Any) -> None:
    """Lenient and strict verdicts agree with the translator, or disagree for a named reason."""
    compare(corpus_pair, translator, lenient=True)
    compare(corpus_pair, translator, lenient=False)


@pytest.mark.slow
def test_reader_agrees_with_translator_full_sweep(corpus_pair: Any, translator: Any) -> None:
    """The same on every pair of the corpus."""
    compare(corpus_pair, translator, lenient=True)
    compare(corpus_pair, translator, lenient=False)


# The disagreements we know of, by pair: (lenient reason, strict reason); None means agreement.
EXPECTED_DISAGREEMENTS = {
    "ipc-downward-benchmarks/zenotravel/p01.pddl+domain.pddl": (None, "FD_SPLITS_GLUED_VARIABLES"),
    "pddlgym/pddlgym/pddl/easygripper/prob00.pddl+pddlgym/pddlgym/pddl/easygripper.pddl": (
        "LENIENT_REPAIR",
        None,
    ),
    "llm-plus-p/domains/tyreworld/p01.pddl+domain.pddl": (
        "PROBLEM_OBJECT_IN_ACTION",
        "PROBLEM_OBJECT_IN_ACTION",
    ),
}


@pytest.mark.parametrize("pair_id", sorted(EXPECTED_DISAGREEMENTS))
def test_known_disagreements_are_what_they_are(corpus: Any, translator: Any, pair_id: str) -> None:
    """Each kind of disagreement occurs where we know it does, for the reason we say."""
    (pair,) = [p for p in corpus.pairs() if p.id == pair_id]
    got = tuple(compare(pair, translator, lenient) for lenient in (True, False))
    want = tuple(r or "agree" for r in EXPECTED_DISAGREEMENTS[pair_id])
    assert got == want


# --- content: our model against the translator's own parse -----------------------------------


def _fd_literals(cond: Any) -> set[tuple[str, tuple[str, ...], bool]]:
    from fast_downward.translate import pddl

    if isinstance(cond, pddl.Conjunction):
        out: set[tuple[str, tuple[str, ...], bool]] = set()
        for part in cond.parts:
            out |= _fd_literals(part)
        return out
    if isinstance(cond, pddl.Truth):
        return set()
    assert isinstance(cond, pddl.Literal), type(cond)
    return {(cond.predicate, tuple(cond.args), not cond.negated)}


def _fd_cost(action: Any) -> object:
    from fast_downward.translate import pddl

    if action.cost is None:
        return None
    expr = action.cost.expression
    if isinstance(expr, pddl.NumericConstant):
        return expr.value
    return (expr.symbol, tuple(expr.args))


def _widened(type_name: Any, parents: dict[str, str]) -> Any:
    """A translator argument type as we read it: `(either t1 t2)` of a predicate becomes the
    members' closest common supertype (our reader widens it so, with a warning)."""
    if not (isinstance(type_name, list) and type_name[:1] == ["either"]):
        return type_name

    def chain(t: str) -> list[str]:
        out = [t]
        while out[-1] in parents and parents[out[-1]] not in out:
            out.append(parents[out[-1]])
        return out if "object" in out else [*out, "object"]

    chains = [chain(t) for t in type_name[1:]]
    return next(t for t in chains[0] if all(t in c for c in chains[1:]))


def translator_model(domain_text: str, problem_text: str) -> dict[str, Any]:
    """The translator's parse of a task, as plain sets and dicts."""
    from fast_downward.translate import options, pddl
    from fast_downward.translate.pddl_parser import pddl_file

    with tempfile.TemporaryDirectory() as tmp:
        dom, prob = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
        dom.write_text(domain_text, encoding="utf-8")
        prob.write_text(problem_text, encoding="utf-8")
        options.set_options([str(dom), str(prob)])
        task = pddl_file.open(str(dom), str(prob))
    parents = {t.name: t.basetype_name for t in task.types if t.name != "object"}
    return {
        "types": parents,
        "objects": {o.name: o.type_name for o in task.objects},
        "predicates": {
            p.name: tuple(_widened(a.type_name, parents) for a in p.arguments)
            for p in task.predicates
            if p.name != "="
        },
        "actions": {
            a.name: (
                tuple((p.name, p.type_name) for p in a.parameters),
                _fd_literals(a.precondition),
                {
                    (e.literal.predicate, tuple(e.literal.args), not e.literal.negated)
                    for e in a.effects
                },
                _fd_cost(a),
            )
            for a in task.actions
        },
        "init": {
            (a.predicate, tuple(a.args))
            for a in task.init
            if isinstance(a, pddl.Atom) and a.predicate != "="
        },
        "function_values": {
            (a.fluent.symbol, tuple(a.fluent.args)): a.expression.value
            for a in task.init
            if isinstance(a, pddl.Assign)
        },
        "goal": _fd_literals(task.goal),
    }


def our_model(dom: Domain, prob: Problem) -> dict[str, Any]:
    """Our model of a task in the shape of `translator_model`."""
    actions = {}
    for op in dom.operators.values():
        adds = {lit.atom for lit in op.effect if lit.positive}
        # The translator keeps the add of an atom that is both added and deleted
        # (add-after-delete), and drops actions without effects.
        effect = {
            (lit.predicate, lit.args, lit.positive)
            for lit in op.effect
            if lit.positive or lit.atom not in adds
        }
        if not effect:
            continue
        cost = (
            op.cost
            if isinstance(op.cost, int) or op.cost is None
            else (op.cost.predicate, op.cost.args)
        )
        actions[op.name] = (
            tuple((p.name, p.type) for p in op.parameters),
            {(lit.predicate, lit.args, lit.positive) for lit in op.precondition},
            effect,
            cost,
        )
    return {
        "types": dict(dom.types),
        "objects": {**dom.constants, **prob.objects},
        "predicates": {p.name: p.types for p in dom.predicates.values()},
        "actions": actions,
        "init": {(a.predicate, a.args) for a in prob.init},
        "function_values": {(a.predicate, a.args): v for a, v in prob.function_values.items()},
        "goal": {(lit.predicate, lit.args, lit.positive) for lit in prob.goal},
    }


def test_accepted_tasks_read_like_the_translator_reads_them(corpus_pair: Any) -> None:
    """Where both accept, both read the same task (lenient reading, as `solve` does)."""
    from fast_downward.translate.pddl_parser import ParseError

    ours = our_verdict(corpus_pair, lenient=True)
    if ours.verdict is not Verdict.ACCEPT:
        return  # accept/reject is the business of test_reader_agrees_with_translator
    try:
        want = translator_model(corpus_pair.domain.text, corpus_pair.problem_text)
    except (ParseError, SystemExit):
        return  # the translator rejects: a disagreement the other test explains
    assert ours.domain is not None and ours.problem is not None
    got = our_model(ours.domain, ours.problem)
    assert want["actions"] or want["predicates"], "nothing to compare"
    for key in want:
        assert got[key] == want[key], key


@pytest.mark.slow
def test_accepted_tasks_read_like_the_translator_reads_them_full_sweep(corpus_pair: Any) -> None:
    """The same on every pair of the corpus."""
    test_accepted_tasks_read_like_the_translator_reads_them(corpus_pair)
