"""Fusing two domains into one: merge types, predicates (renamed by structure), then operators."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field, replace
from typing import Any

from unidomain.domains.meta import DomainMeta, OperatorInfo, PredicateInfo, Skill
from unidomain.fusion.embeddings import Embedder, operator_text, predicate_text, similarity
from unidomain.fusion.grouping import majority_group
from unidomain.fusion.judges import (
    Decision,
    Judge,
    OperatorQuestion,
    PredicateQuestion,
    Verdict,
    type_orders,
)
from unidomain.fusion.normalize import NameKey, name_key, raw_tokens
from unidomain.fusion.operators import align, full_mapping, mapped, union
from unidomain.fusion.predicates import (
    Rename,
    candidate_pairs,
    merged_declaration,
    rename_operator,
    unique_names,
)
from unidomain.fusion.roles import domain_roles
from unidomain.pddl.model import OBJECT, Domain, Operator, Predicate


@dataclass(frozen=True)
class FusionConfig:
    """Thresholds and switches of pairwise fusion."""

    tau_predicates: float = 0.3
    tau_operators: float = 0.3
    merge_predicates: bool = True
    merge_operators: bool = True

    def to_json(self) -> dict[str, Any]:
        """JSON form (part of every node id)."""
        return {
            "tau_predicates": self.tau_predicates,
            "tau_operators": self.tau_operators,
            "merge_predicates": self.merge_predicates,
            "merge_operators": self.merge_operators,
        }


@dataclass
class FusedDomain:
    """A domain with its metadata and, for every atomic domain below it, how its predicates
    are now named (original name -> current name and argument order)."""

    domain: Domain
    meta: DomainMeta
    leaves: tuple[str, ...]
    renames: dict[str, dict[str, Rename]]
    used_sources: frozenset[str] = frozenset()  # predicate sources some operator used

    def weight(self, kind: str, name: str) -> int:
        """How many original nodes a predicate or operator stands for."""
        table: dict[str, Any] = self.meta.predicates if kind == "p" else self.meta.operators
        info = table.get(name)
        return max(1, len(info.sources)) if info else 1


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
    words: set[str] = set()
    for d in domains:
        for name in [*d.predicates, *d.operators, *d.types]:
            toks = raw_tokens(name)
            if len(toks) > 1:
                words.update(t for t in toks if len(t) > 1)
    return frozenset(words)


def _skills(meta: DomainMeta) -> dict[str, Skill | None]:
    return {n: info.skill for n, info in meta.operators.items()}


def _decision_json(kind: str, left: str, right: str, sim: float, d: Decision) -> dict[str, Any]:
    return {"left": left, "right": right, "similarity": round(sim, 4), **d.to_json()}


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
    vocab = _vocab(ld, rd)

    # -- predicates ------------------------------------------------------------------------
    lroles = domain_roles(ld, _skills(left.meta))
    rroles = domain_roles(rd, _skills(right.meta))
    lnames, rnames = sorted(ld.predicates), sorted(rd.predicates)
    lkeys: dict[str, NameKey] = {n: name_key(n, vocab) for n in lnames}
    rkeys: dict[str, NameKey] = {n: name_key(n, vocab) for n in rnames}
    sims = similarity(
        embedder.embed([predicate_text(ld.predicates[n]) for n in lnames]),
        embedder.embed([predicate_text(rd.predicates[n]) for n in rnames]),
    )
    pairs: list[tuple[str, str, Decision]] = []
    taken_l: set[str] = set()
    taken_r: set[str] = set()
    pcands = candidate_pairs(lnames, rnames, sims, config.tau_predicates, lkeys, rkeys)
    report.candidate_pairs += len(pcands)
    for c in pcands:
        if c.left in taken_l or c.right in taken_r:
            continue
        lp, rp = ld.predicates[c.left], rd.predicates[c.right]
        q = PredicateQuestion(
            lp,
            rp,
            lkeys[c.left],
            rkeys[c.right],
            lroles[c.left],
            rroles[c.right],
            frozenset(lkeys[o] for o in lroles[c.left].opposites),
            frozenset(rkeys[o] for o in rroles[c.right].opposites),
            type_orders(lp, rp, ts.compatible),
            c.similarity,
            left.weight("p", c.left),
            right.weight("p", c.right),
        )
        d = judge.judge_predicates(q)
        report.predicate_decisions.append(_decision_json("p", c.left, c.right, c.similarity, d))
        if d.merge and config.merge_predicates:
            taken_l.add(c.left)
            taken_r.add(c.right)
            pairs.append((c.left, c.right, d))
    report.merged_predicates = len(pairs)
    wanted: list[tuple[str, str]] = []
    for ln, _, d in sorted(pairs, key=lambda t: (t[2].name or t[0], t[0], t[1])):
        wanted.append((f"m:{ln}", d.name or ln))
    wanted += [(f"l:{n}", n) for n in lnames if n not in taken_l]
    wanted += [(f"r:{n}", n) for n in rnames if n not in taken_r]
    final = unique_names(wanted)
    lren: dict[str, Rename] = {}
    rren: dict[str, Rename] = {}
    preds: dict[str, Predicate] = {}
    pmeta: dict[str, PredicateInfo] = {}
    for ln, rn, d in pairs:
        fname = final[f"m:{ln}"]
        lp, rp = ld.predicates[ln], rd.predicates[rn]
        order = d.order if d.order is not None else tuple(range(lp.arity))
        lren[ln] = Rename.identity(fname, lp.arity)
        rren[rn] = Rename(fname, order)
        preds[fname] = merged_declaration(fname, lp, rp, order, ts.general)
        pmeta[fname] = _merge_pred_info(left.meta.predicates.get(ln), right.meta.predicates.get(rn))
    for side, dom, ren, meta in (("l", ld, lren, left.meta), ("r", rd, rren, right.meta)):
        for n in sorted(dom.predicates):
            key = f"{side}:{n}"
            if key not in final:
                continue
            fname = final[key]
            p = dom.predicates[n]
            ren[n] = Rename.identity(fname, p.arity)
            preds[fname] = Predicate(fname, p.params)
            info = meta.predicates.get(n)
            pmeta[fname] = PredicateInfo(
                info.group if info else None, list(info.sources) if info else []
            )
    lops = {n: rename_operator(op, lren) for n, op in ld.operators.items()}
    rops = {n: rename_operator(op, rren) for n, op in rd.operators.items()}

    # -- operators -------------------------------------------------------------------------
    lonames, ronames = sorted(lops), sorted(rops)
    okeys_l = {n: name_key(n, vocab) for n in lonames}
    okeys_r = {n: name_key(n, vocab) for n in ronames}
    osims = similarity(
        embedder.embed([operator_text(lops[n]) for n in lonames]),
        embedder.embed([operator_text(rops[n]) for n in ronames]),
    )
    opairs: list[tuple[str, str, Decision, Operator, dict[str, str]]] = []
    otaken_l: set[str] = set()
    otaken_r: set[str] = set()
    ocands = candidate_pairs(lonames, ronames, osims, config.tau_operators, okeys_l, okeys_r)
    report.candidate_pairs += len(ocands)
    for c in ocands:
        if c.left in otaken_l or c.right in otaken_r:
            continue
        lop, rop = lops[c.left], rops[c.right]
        al = align(lop, rop, ts.specific)
        raligned = mapped(rop, al, lop)
        merged, contra = union(lop, raligned, lop.name, ts.specific)
        oq = OperatorQuestion(
            lop,
            rop,
            raligned,
            al,
            merged,
            tuple(contra),
            c.similarity,
            left.weight("o", c.left),
            right.weight("o", c.right),
        )
        d = judge.judge_operators(oq)
        entry = _decision_json("o", c.left, c.right, c.similarity, d)
        entry["alignment"] = al.to_json()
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
        if d.merge and config.merge_operators:
            otaken_l.add(c.left)
            otaken_r.add(c.right)
            opairs.append((c.left, c.right, d, raligned, full_mapping(al.mapping(), lop, rop)))
    report.merged_operators = len(opairs)
    owanted: list[tuple[str, str]] = []
    for ln, _, d, _, _ in sorted(opairs, key=lambda t: (t[2].name or t[0], t[0], t[1])):
        owanted.append((f"m:{ln}", d.name or ln))
    owanted += [(f"l:{n}", n) for n in lonames if n not in otaken_l]
    owanted += [(f"r:{n}", n) for n in ronames if n not in otaken_r]
    ofinal = unique_names(owanted)
    ops: dict[str, Operator] = {}
    ometa: dict[str, OperatorInfo] = {}
    for ln, rn, _, raligned, pmap in opairs:
        fname = ofinal[f"m:{ln}"]
        merged, _ = union(lops[ln], raligned, fname, ts.specific)
        ops[fname] = merged
        oli, ori = left.meta.operators.get(ln), right.meta.operators.get(rn)
        skill = (
            oli.skill
            if oli and oli.skill
            else (ori.skill.renamed(pmap) if ori and ori.skill else None)
        )
        ometa[fname] = OperatorInfo(
            skill, sorted({*(oli.sources if oli else []), *(ori.sources if ori else [])})
        )
    for side, table, meta in (("l", lops, left.meta), ("r", rops, right.meta)):
        for n in sorted(table):
            key = f"{side}:{n}"
            if key not in ofinal:
                continue
            fname = ofinal[key]
            ops[fname] = replace(table[n], name=fname)
            oinfo = meta.operators.get(n)
            ometa[fname] = OperatorInfo(
                oinfo.skill if oinfo else None, list(oinfo.sources) if oinfo else []
            )

    constants = dict(ld.constants)
    for cname, ctype in sorted(rd.constants.items()):
        if cname in constants and constants[cname] != ctype:
            spec = ts.specific(constants[cname], ctype)
            if spec is None:
                report.notes.append(
                    f"constant '{cname}' is a '{constants[cname]}' on the left "
                    f"and a '{ctype}' on the right; kept '{constants[cname]}'"
                )
            else:
                constants[cname] = spec
        else:
            constants[cname] = ctype
    functions = dict(rd.functions)
    functions.update(ld.functions)
    domain = Domain(
        name, ld.requirements | rd.requirements, types, constants, preds, functions, ops
    )
    renames: dict[str, dict[str, Rename]] = {}
    for fd, ren in ((left, lren), (right, rren)):
        for leaf in fd.leaves:
            renames[leaf] = {orig: r.then(ren[r.name]) for orig, r in fd.renames[leaf].items()}
    fused = FusedDomain(
        domain,
        DomainMeta(pmeta, ometa),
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
