"""How two domains become one: candidates -> judge -> match -> union, for predicates and operators.

Predicates first. Candidate pairs come from embedding similarity and from names that
normalize alike (`candidate_pairs`); the judge decides each pair (`Judge.judge_predicates`);
the decisions are taken best first, one to one (`matching.match`); the merged predicates get
one declaration and each side a rename (`_merge_predicates`). Then the same four steps for the
operators, rewritten over the merged predicates: candidates, the judge, one-to-one matching,
and the union of each merged pair (a union that contradicts itself, or of operators whose
effects differ, is refused).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from unidomain.domains.fused import FusedDomain, Rename, rename_operator
from unidomain.domains.meta import DomainMeta, OperatorInfo, PredicateInfo
from unidomain.domains.normalize import NameKey, name_key
from unidomain.domains.skills import verb_class
from unidomain.embeddings import Embedder, operator_text, predicate_text, similarity
from unidomain.fusion.judges import (
    BatchingJudge,
    Decision,
    Judge,
    OperatorQuestion,
    PredicateQuestion,
    Verdict,
    type_orders,
)
from unidomain.fusion.matching import Match, Matching, OperatorMatch, match
from unidomain.fusion.operators import (
    align,
    effects_refusal,
    full_mapping,
    mapped,
    merged_operator_info,
    union,
)
from unidomain.fusion.predicates import (
    Candidate,
    candidate_pairs,
    merged_declaration,
    merged_info,
    vocabulary,
)
from unidomain.fusion.report import FusionConfig, NodeReport, decision_json, predicate_evidence
from unidomain.fusion.roles import domain_roles, operator_skills
from unidomain.fusion.typesystem import TypeSystem, merge_constants, merge_types
from unidomain.pddl.model import Domain, Operator, Predicate


def fuse_pair(
    left: FusedDomain,
    right: FusedDomain,
    judge: Judge,
    embedder: Embedder,
    config: FusionConfig,
    name: str,
) -> tuple[FusedDomain, NodeReport]:
    """Fuse two domains into one named `name`; deterministic for the same inputs."""
    report = NodeReport()
    ld, rd = left.domain, right.domain
    types, notes = merge_types(ld.types, rd.types)
    report.notes += notes
    ts = TypeSystem(types)
    pair = _Pair(left, right, judge, embedder, config, ts, vocabulary(ld, rd), report)
    preds = _merge_predicates(pair)
    ops, ometa = _merge_operators(pair, preds)
    constants = merge_constants(ld, rd, ts, report.notes)
    functions = dict(rd.functions)
    functions.update(ld.functions)
    domain = Domain(
        name, ld.requirements | rd.requirements, types, constants, preds.predicates, functions, ops
    )
    renames: dict[str, dict[str, Rename]] = {}
    for fd, ren in ((left, preds.left_renames), (right, preds.right_renames)):
        for leaf in fd.leaves:
            renames[leaf] = {orig: r.then(ren[r.name]) for orig, r in fd.renames[leaf].items()}
    fused = FusedDomain(
        domain,
        DomainMeta(preds.meta, ometa),
        tuple(sorted(left.leaves + right.leaves)),
        renames,
        left.used_sources | right.used_sources,
    )
    return fused, report


@dataclass(frozen=True)
class _Pair:
    """The two domains being fused and what every step of the fusion shares."""

    left: FusedDomain
    right: FusedDomain
    judge: Judge
    embedder: Embedder
    config: FusionConfig
    types: TypeSystem
    vocab: frozenset[str]
    report: NodeReport


def _match_predicates(pair: _Pair) -> Matching[Match]:
    """Judge the candidate predicate pairs and name the predicates of the fused domain."""
    ld, rd, report = pair.left.domain, pair.right.domain, pair.report
    lroles = domain_roles(ld, operator_skills(pair.left.meta))
    rroles = domain_roles(rd, operator_skills(pair.right.meta))
    lnames, rnames = sorted(ld.predicates), sorted(rd.predicates)
    lkeys: dict[str, NameKey] = {n: name_key(n, pair.vocab) for n in lnames}
    rkeys: dict[str, NameKey] = {n: name_key(n, pair.vocab) for n in rnames}
    sims = similarity(
        pair.embedder.embed([predicate_text(ld.predicates[n]) for n in lnames]),
        pair.embedder.embed([predicate_text(rd.predicates[n]) for n in rnames]),
    )
    cands, taus = candidate_pairs(lnames, rnames, sims, pair.config.tau_predicates, lkeys, rkeys)
    report.tau_predicates = report.tau_predicates.meet(taus)
    report.candidate_pairs += len(cands)

    def question(left: str, right: str, sim: float) -> PredicateQuestion:
        lp, rp = ld.predicates[left], rd.predicates[right]
        return PredicateQuestion(
            lp,
            rp,
            lkeys[left],
            rkeys[right],
            lroles[left],
            rroles[right],
            frozenset(lkeys[o] for o in lroles[left].opposites),
            frozenset(rkeys[o] for o in rroles[right].opposites),
            type_orders(lp, rp, pair.types.compatible),
            sim,
            pair.left.weight("p", left),
            pair.right.weight("p", right),
        )

    def decide(c: Candidate) -> Match | None:
        """The judge's decision, recorded in the report."""
        q = question(c.left, c.right, c.similarity)
        d = pair.judge.judge_predicates(q)
        entry = decision_json(c.left, c.right, c.similarity, d)
        entry["evidence"] = predicate_evidence(q)
        report.predicate_decisions.append(entry)
        return Match(c.left, c.right, d) if d.merge and pair.config.merge_predicates else None

    if isinstance(pair.judge, BatchingJudge):
        # Batching judges are asked about every candidate now; `decide` reads the answers.
        pair.judge.prefetch_predicates([question(c.left, c.right, c.similarity) for c in cands])
    matching = match(cands, decide, lnames, rnames)
    report.merged_predicates = len(matching.matches)
    return matching


@dataclass
class _PredicateMerge:
    """What merging predicates hands to merging operators: renames, declarations, metadata."""

    left_renames: dict[str, Rename]
    right_renames: dict[str, Rename]
    predicates: dict[str, Predicate]
    meta: dict[str, PredicateInfo]


def _merge_predicates(pair: _Pair) -> _PredicateMerge:
    """The fused domain's predicates, their metadata, and how each side's predicates map there."""
    left, right = pair.left, pair.right
    ld, rd = left.domain, right.domain
    matching = _match_predicates(pair)
    out = _PredicateMerge({}, {}, {}, {})
    for m in matching.matches:
        fname = matching.final[f"m:{m.left}"]
        lp, rp = ld.predicates[m.left], rd.predicates[m.right]
        order = m.decision.order if m.decision.order is not None else tuple(range(lp.arity))
        out.left_renames[m.left] = Rename.identity(fname, lp.arity)
        out.right_renames[m.right] = Rename(fname, order)
        out.predicates[fname] = merged_declaration(fname, lp, rp, order, pair.types.general)
        out.meta[fname] = merged_info(
            left.meta.predicates.get(m.left), right.meta.predicates.get(m.right)
        )
    for side, dom, ren, meta in (
        ("l", ld, out.left_renames, left.meta),
        ("r", rd, out.right_renames, right.meta),
    ):
        for n, fname in matching.kept(side, dom.predicates):
            p = dom.predicates[n]
            ren[n] = Rename.identity(fname, p.arity)
            out.predicates[fname] = Predicate(fname, p.params)
            info = meta.predicates.get(n)
            out.meta[fname] = PredicateInfo(
                info.group if info else None, list(info.sources) if info else []
            )
    return out


def _operator_question(pair: _Pair, lop: Operator, rop: Operator, sim: float) -> OperatorQuestion:
    """The question whether a left and a right operator are one: the right aligned to the
    left, their union and its contradictions."""
    al = align(lop, rop, pair.types.specific)
    raligned = mapped(rop, al, lop)
    merged, contra = union(lop, raligned, lop.name, pair.types.specific)
    return OperatorQuestion(
        lop,
        rop,
        raligned,
        al,
        merged,
        tuple(contra),
        sim,
        pair.left.weight("o", lop.name),
        pair.right.weight("o", rop.name),
    )


def _match_operators(
    pair: _Pair, lops: dict[str, Operator], rops: dict[str, Operator]
) -> Matching[OperatorMatch]:
    """Judge the candidate operator pairs (contradictory unions refused) and name the operators."""
    report = pair.report
    lnames, rnames = sorted(lops), sorted(rops)
    lkeys = {n: name_key(n, pair.vocab) for n in lnames}
    rkeys = {n: name_key(n, pair.vocab) for n in rnames}
    sims = similarity(
        pair.embedder.embed([operator_text(lops[n]) for n in lnames]),
        pair.embedder.embed([operator_text(rops[n]) for n in rnames]),
    )
    cands, taus = candidate_pairs(lnames, rnames, sims, pair.config.tau_operators, lkeys, rkeys)
    report.tau_operators = report.tau_operators.meet(taus)
    report.candidate_pairs += len(cands)
    asked: dict[tuple[str, str], OperatorQuestion] = {}

    def question(c: Candidate) -> OperatorQuestion:
        if (c.left, c.right) not in asked:
            asked[(c.left, c.right)] = _operator_question(
                pair, lops[c.left], rops[c.right], c.similarity
            )
        return asked[(c.left, c.right)]

    def decide(c: Candidate) -> OperatorMatch | None:
        oq = question(c)
        lop, rop, al, raligned = oq.left, oq.right, oq.alignment, oq.right_aligned
        contra = list(oq.contradictions)
        d = pair.judge.judge_operators(oq)
        if d.merge and (why := effects_refusal(lop, raligned, d.certain)) is not None:
            d = Decision(Verdict.SEPARATE, False, "structure", f"{why} ({d.judge}: {d.reason})")
        entry = decision_json(c.left, c.right, c.similarity, d)
        entry["alignment"] = al.mapping()
        entry["evidence"] = {
            "skills": [verb_class(c.left), verb_class(c.right)],
            "contradictions": len(contra),
        }
        if contra and d.merge:
            # The judge would merge, but the union requires or makes p and (not p).
            report.reject_union(c.left, c.right, contra, d)
            d = Decision(Verdict.SEPARATE, True, d.judge, "union rejected: " + "; ".join(contra))
            entry.update(d.to_json())
        report.operator_decisions.append(entry)
        if not (d.merge and pair.config.merge_operators):
            return None
        return OperatorMatch(c.left, c.right, d, raligned, full_mapping(al.mapping(), lop, rop))

    if isinstance(pair.judge, BatchingJudge):
        pair.judge.prefetch_operators([question(c) for c in cands])
    matching = match(cands, decide, lnames, rnames)
    report.merged_operators = len(matching.matches)
    return matching


def _merge_operators(
    pair: _Pair, preds: _PredicateMerge
) -> tuple[dict[str, Operator], dict[str, OperatorInfo]]:
    """The fused domain's operators (over the merged predicates) and their metadata."""
    left, right = pair.left, pair.right
    lops = {n: rename_operator(op, preds.left_renames) for n, op in left.domain.operators.items()}
    rops = {n: rename_operator(op, preds.right_renames) for n, op in right.domain.operators.items()}
    matching = _match_operators(pair, lops, rops)
    ops: dict[str, Operator] = {}
    ometa: dict[str, OperatorInfo] = {}
    for m in matching.matches:
        fname = matching.final[f"m:{m.left}"]
        merged, _ = union(lops[m.left], m.aligned, fname, pair.types.specific)
        ops[fname] = merged
        ometa[fname] = merged_operator_info(
            left.meta.operators.get(m.left), right.meta.operators.get(m.right), m.mapping
        )
    for side, table, meta in (("l", lops, left.meta), ("r", rops, right.meta)):
        for n, fname in matching.kept(side, table):
            ops[fname] = replace(table[n], name=fname)
            oinfo = meta.operators.get(n)
            ometa[fname] = OperatorInfo(
                oinfo.skill if oinfo else None, list(oinfo.sources) if oinfo else []
            )
    return ops, ometa
