"""Fusing two domains into one: merge types, predicates, then operators rewritten over them."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field, replace
from typing import Any, Generic, TypeVar

from unidomain.domains.fused import FusedDomain, Rename
from unidomain.domains.grouping import majority_group
from unidomain.domains.meta import DomainMeta, OperatorInfo, PredicateInfo, Skill
from unidomain.domains.normalize import NameKey, name_key, relation, written_apart
from unidomain.domains.skills import verb_class
from unidomain.fusion.embeddings import Embedder, operator_text, predicate_text, similarity
from unidomain.fusion.judges import (
    BatchingJudge,
    Decision,
    Judge,
    OperatorQuestion,
    PredicateQuestion,
    Verdict,
    type_orders,
)
from unidomain.fusion.operators import align, full_mapping, mapped, union
from unidomain.fusion.predicates import (
    Candidate,
    TauRange,
    candidate_pairs,
    merged_declaration,
    rename_operator,
    tau_range,
    unique_names,
)
from unidomain.fusion.roles import domain_roles, role_agreement
from unidomain.pddl.model import OBJECT, Domain, Operator, Predicate


@dataclass(frozen=True)
class FusionConfig:
    """Thresholds and switches of pairwise fusion."""

    tau_predicates: float | None = 0.3  # None: no candidates by similarity, only by name
    tau_operators: float | None = 0.3
    merge_predicates: bool = True
    merge_operators: bool = True

    def to_json(self) -> dict[str, Any]:
        """JSON form (recorded in tree.json; all but the thresholds are part of every node id)."""
        return {
            "tau_predicates": self.tau_predicates,
            "tau_operators": self.tau_operators,
            "merge_predicates": self.merge_predicates,
            "merge_operators": self.merge_operators,
        }


@dataclass
class NodeReport:
    """What happened while fusing two domains (written into tree.json)."""

    predicate_decisions: list[dict[str, Any]] = field(default_factory=list)
    operator_decisions: list[dict[str, Any]] = field(default_factory=list)
    rejected_unions: list[dict[str, Any]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    merged_predicates: int = 0
    merged_operators: int = 0
    candidate_pairs: int = 0  # pairs proposed (what a judge asked about every pair would see)
    # The thresholds that propose the same pairs at every step (not in to_json: tree.py keeps
    # them, met over a node's attempts, to reuse the node under another threshold).
    tau_predicates: TauRange = field(default_factory=TauRange)
    tau_operators: TauRange = field(default_factory=TauRange)

    def to_json(self) -> dict[str, Any]:
        """JSON form."""
        return {
            "predicate_decisions": self.predicate_decisions,
            "operator_decisions": self.operator_decisions,
            "rejected_unions": self.rejected_unions,
            "notes": self.notes,
            "merged_predicates": self.merged_predicates,
            "merged_operators": self.merged_operators,
            "candidate_pairs": self.candidate_pairs,
        }


class TypeSystem:
    """Subtype queries over a merged type hierarchy."""

    def __init__(self, types: dict[str, str]) -> None:
        self._probe = Domain("types", types=types)

    def compatible(self, a: str, b: str) -> bool:
        """Whether one type is the other or descends from it."""
        return self._probe.is_subtype(a, b) or self._probe.is_subtype(b, a)

    def general(self, a: str, b: str) -> str:
        """The more general of two compatible types (object when unrelated)."""
        if self._probe.is_subtype(a, b):
            return b
        if self._probe.is_subtype(b, a):
            return a
        return OBJECT

    def specific(self, a: str, b: str) -> str | None:
        """The more specific of two compatible types, None when unrelated."""
        if self._probe.is_subtype(a, b):
            return a
        if self._probe.is_subtype(b, a):
            return b
        return None


def merge_types(left: dict[str, str], right: dict[str, str]) -> tuple[dict[str, str], list[str]]:
    """The union of two type hierarchies; a type with two parents keeps the more specific one."""
    out = dict(left)
    notes: list[str] = []
    for tp in sorted(right):
        parent = right[tp]
        if tp not in out or out[tp] == parent:
            out[tp] = parent
            continue
        if out[tp] == OBJECT:
            out[tp] = parent
        elif parent != OBJECT:
            notes.append(
                f"type '{tp}' has parent '{out[tp]}' on the left and '{parent}' on the "
                f"right; kept '{out[tp]}'"
            )
    for tp in sorted(out):
        seen, cur = {tp}, out[tp]
        while cur in out:
            if cur in seen:
                notes.append(f"type '{tp}' would be its own ancestor; its parent is now object")
                out[tp] = OBJECT
                break
            seen.add(cur)
            cur = out[cur]
    return out, notes


def _vocab(*domains: Domain) -> frozenset[str]:
    """Words that appear separated in some name: they help split run-together names."""
    return written_apart([n for d in domains for n in [*d.predicates, *d.operators, *d.types]])


def _skills(meta: DomainMeta) -> dict[str, Skill | None]:
    return {n: info.skill for n, info in meta.operators.items()}


def _decision_json(left: str, right: str, sim: float, d: Decision) -> dict[str, Any]:
    return {"left": left, "right": right, "similarity": round(sim, 4), **d.to_json()}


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


@dataclass(frozen=True)
class _Match:
    """A candidate pair the judge merged: left name, right name and the decision."""

    left: str
    right: str
    decision: Decision


@dataclass(frozen=True)
class _OperatorMatch(_Match):
    """A merged operator pair, with the right operator aligned to the left one."""

    aligned: Operator
    mapping: dict[str, str]  # right parameter -> merged parameter (for the right skill)


_MatchT = TypeVar("_MatchT", bound=_Match)


@dataclass
class _Matching(Generic[_MatchT]):
    """The one-to-one merges of a step and the final name of every item of both sides."""

    matches: list[_MatchT]
    final: dict[str, str]  # "m:<left>", "l:<name>", "r:<name>" -> final name

    def kept(self, side: str, names: Iterable[str]) -> Iterator[tuple[str, str]]:
        """(name, final name) of each unmerged item of one side ("l" or "r"), sorted by name."""
        for n in sorted(names):
            key = f"{side}:{n}"
            if key in self.final:
                yield n, self.final[key]


@dataclass
class _PredicateMerge:
    """What merging predicates hands to merging operators: renames, declarations, metadata."""

    left_renames: dict[str, Rename]
    right_renames: dict[str, Rename]
    predicates: dict[str, Predicate]
    meta: dict[str, PredicateInfo]


def _match(
    candidates: list[Candidate],
    decide: Callable[[Candidate], _MatchT | None],
    left_names: list[str],
    right_names: list[str],
) -> _Matching[_MatchT]:
    """Decide candidates best first, each name merged at most once; then name every item."""
    matches: list[_MatchT] = []
    taken_l: set[str] = set()
    taken_r: set[str] = set()
    for c in candidates:
        if c.left in taken_l or c.right in taken_r:
            continue
        m = decide(c)
        if m is not None:
            taken_l.add(c.left)
            taken_r.add(c.right)
            matches.append(m)
    return _named(matches, left_names, right_names)


def _named(
    matches: list[_MatchT], left_names: list[str], right_names: list[str]
) -> _Matching[_MatchT]:
    """Final names for the merged pairs and for every unmerged item of both sides."""
    taken_l = {m.left for m in matches}
    taken_r = {m.right for m in matches}
    wanted: list[tuple[str, str]] = []
    for m in sorted(matches, key=lambda x: (x.decision.name or x.left, x.left, x.right)):
        wanted.append((f"m:{m.left}", m.decision.name or m.left))
    wanted += [(f"l:{n}", n) for n in left_names if n not in taken_l]
    wanted += [(f"r:{n}", n) for n in right_names if n not in taken_r]
    return _Matching(matches, unique_names(wanted))


def _match_predicates(pair: _Pair) -> _Matching[_Match]:
    """Judge the candidate predicate pairs and name the predicates of the fused domain."""
    ld, rd, report = pair.left.domain, pair.right.domain, pair.report
    lroles = domain_roles(ld, _skills(pair.left.meta))
    rroles = domain_roles(rd, _skills(pair.right.meta))
    lnames, rnames = sorted(ld.predicates), sorted(rd.predicates)
    lkeys: dict[str, NameKey] = {n: name_key(n, pair.vocab) for n in lnames}
    rkeys: dict[str, NameKey] = {n: name_key(n, pair.vocab) for n in rnames}
    sims = similarity(
        pair.embedder.embed([predicate_text(ld.predicates[n]) for n in lnames]),
        pair.embedder.embed([predicate_text(rd.predicates[n]) for n in rnames]),
    )
    tau = pair.config.tau_predicates
    cands = candidate_pairs(lnames, rnames, sims, tau, lkeys, rkeys)
    report.tau_predicates = report.tau_predicates.meet(
        tau_range(lnames, rnames, sims, tau, lkeys, rkeys)
    )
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

    def decide(c: Candidate) -> _Match | None:
        """The judge's decision, recorded in the report."""
        q = question(c.left, c.right, c.similarity)
        d = pair.judge.judge_predicates(q)
        entry = _decision_json(c.left, c.right, c.similarity, d)
        entry["evidence"] = _predicate_evidence(q)
        report.predicate_decisions.append(entry)
        return _Match(c.left, c.right, d) if d.merge and pair.config.merge_predicates else None

    if isinstance(pair.judge, BatchingJudge):
        # Batching judges are asked about every candidate now; `decide` reads the answers.
        pair.judge.prefetch_predicates([question(c.left, c.right, c.similarity) for c in cands])
    matching = _match(cands, decide, lnames, rnames)
    report.merged_predicates = len(matching.matches)
    return matching


def _predicate_evidence(q: PredicateQuestion) -> dict[str, Any]:
    """What a predicate decision could see: arity, types, names, roles (for tree.json)."""
    agree, conflicts = role_agreement(q.left_roles, q.right_roles)
    return {
        "arity": [q.left.arity, q.right.arity],
        "type_orders": len(q.orders),
        "names": [str(q.left_key), str(q.right_key), relation(q.left_key, q.right_key).value],
        "roles_agree": agree,
        "roles_conflict": conflicts,
        "opposites": q.right_key in q.left_opposites or q.left_key in q.right_opposites,
    }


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
        out.meta[fname] = _merge_pred_info(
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
) -> _Matching[_OperatorMatch]:
    """Judge the candidate operator pairs (contradictory unions refused) and name the operators."""
    report = pair.report
    lnames, rnames = sorted(lops), sorted(rops)
    lkeys = {n: name_key(n, pair.vocab) for n in lnames}
    rkeys = {n: name_key(n, pair.vocab) for n in rnames}
    sims = similarity(
        pair.embedder.embed([operator_text(lops[n]) for n in lnames]),
        pair.embedder.embed([operator_text(rops[n]) for n in rnames]),
    )
    tau = pair.config.tau_operators
    cands = candidate_pairs(lnames, rnames, sims, tau, lkeys, rkeys)
    report.tau_operators = report.tau_operators.meet(
        tau_range(lnames, rnames, sims, tau, lkeys, rkeys)
    )
    report.candidate_pairs += len(cands)
    asked: dict[tuple[str, str], OperatorQuestion] = {}

    def question(c: Candidate) -> OperatorQuestion:
        if (c.left, c.right) not in asked:
            asked[(c.left, c.right)] = _operator_question(
                pair, lops[c.left], rops[c.right], c.similarity
            )
        return asked[(c.left, c.right)]

    def decide(c: Candidate) -> _OperatorMatch | None:
        oq = question(c)
        lop, rop, al, raligned = oq.left, oq.right, oq.alignment, oq.right_aligned
        contra = list(oq.contradictions)
        d = pair.judge.judge_operators(oq)
        entry = _decision_json(c.left, c.right, c.similarity, d)
        entry["alignment"] = al.to_json()
        entry["evidence"] = {
            "skills": [verb_class(c.left), verb_class(c.right)],
            "contradictions": len(contra),
        }

        if contra and d.merge:
            # The judge would merge, but the union requires or makes p and (not p).
            report.rejected_unions.append(
                {
                    "left": c.left,
                    "right": c.right,
                    "contradictions": contra,
                    "judge": d.judge,
                    "judge_reason": d.reason,
                }
            )
            d = Decision(Verdict.SEPARATE, True, d.judge, "union rejected: " + "; ".join(contra))
            entry.update(d.to_json())
        report.operator_decisions.append(entry)
        if not (d.merge and pair.config.merge_operators):
            return None
        return _OperatorMatch(c.left, c.right, d, raligned, full_mapping(al.mapping(), lop, rop))

    if isinstance(pair.judge, BatchingJudge):
        pair.judge.prefetch_operators([question(c) for c in cands])
    matching = _match(cands, decide, lnames, rnames)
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
        oli, ori = left.meta.operators.get(m.left), right.meta.operators.get(m.right)
        skill = (
            oli.skill
            if oli and oli.skill
            else (ori.skill.renamed(m.mapping) if ori and ori.skill else None)
        )
        ometa[fname] = OperatorInfo(
            skill, sorted({*(oli.sources if oli else []), *(ori.sources if ori else [])})
        )
    for side, table, meta in (("l", lops, left.meta), ("r", rops, right.meta)):
        for n, fname in matching.kept(side, table):
            ops[fname] = replace(table[n], name=fname)
            oinfo = meta.operators.get(n)
            ometa[fname] = OperatorInfo(
                oinfo.skill if oinfo else None, list(oinfo.sources) if oinfo else []
            )
    return ops, ometa


def _merge_constants(ld: Domain, rd: Domain, ts: TypeSystem, notes: list[str]) -> dict[str, str]:
    """Both sides' constants; a constant typed differently keeps the more specific type."""
    constants = dict(ld.constants)
    for cname, ctype in sorted(rd.constants.items()):
        if cname in constants and constants[cname] != ctype:
            spec = ts.specific(constants[cname], ctype)
            if spec is None:
                notes.append(
                    f"constant '{cname}' is a '{constants[cname]}' on the left "
                    f"and a '{ctype}' on the right; kept '{constants[cname]}'"
                )
            else:
                constants[cname] = spec
        else:
            constants[cname] = ctype
    return constants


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
    pair = _Pair(left, right, judge, embedder, config, ts, _vocab(ld, rd), report)
    preds = _merge_predicates(pair)
    ops, ometa = _merge_operators(pair, preds)
    constants = _merge_constants(ld, rd, ts, report.notes)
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


def _merge_pred_info(a: PredicateInfo | None, b: PredicateInfo | None) -> PredicateInfo:
    sources = sorted({*(a.sources if a else []), *(b.sources if b else [])})
    votes: Counter[str] = Counter()
    for info in (a, b):
        if info and info.group:
            votes[info.group] += max(1, len(info.sources))
    return PredicateInfo(majority_group(votes), sources)
