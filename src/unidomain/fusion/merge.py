"""Fusing two domains into one: merge types, predicates (renamed by structure), then operators."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field, replace
from typing import Any, Generic, TypeVar

from unidomain.domains.fused import FusedDomain, Rename
from unidomain.domains.grouping import majority_group
from unidomain.domains.meta import DomainMeta, OperatorInfo, PredicateInfo, Skill
from unidomain.domains.normalize import (
    NameKey,
    Relation,
    concept_words,
    name_key,
    raw_tokens,
    relation,
    written_apart,
)
from unidomain.domains.skills import verb_class
from unidomain.fusion.embeddings import Embedder, operator_text, predicate_text, similarity
from unidomain.fusion.judges import (
    BatchingJudge,
    Decision,
    Judge,
    LookalikeJudge,
    OperatorQuestion,
    PredicateQuestion,
    StructuralJudge,
    Verdict,
    pick_name,
    static_pair,
    type_orders,
)
from unidomain.fusion.judges.structural.contrasts import (
    Contrasts,
    forget_keys,
    marked_key,
    undecided_in,
)
from unidomain.fusion.judges.structural.identifiers import identifiers_differ, split_codes
from unidomain.fusion.judges.structural.thesaurus import (
    kind_words,
    leaning,
    load_thesaurus,
    name_link,
    names_apart,
    names_opposed,
    refining_kinds,
    refining_states,
    splitting,
)
from unidomain.fusion.lineups import Observation, inverse, line_up, orders_where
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
from unidomain.fusion.structure import (
    Equivalence,
    PredMap,
    equivalence,
    equivalences,
    is_plain,
)
from unidomain.pddl.model import OBJECT, Domain, Operator, Predicate


@dataclass(frozen=True)
class FusionConfig:
    """Thresholds and switches of pairwise fusion."""

    tau_predicates: float | None = 0.3  # None: no candidates by similarity, only by name
    tau_operators: float | None = 0.3
    merge_predicates: bool = True
    merge_operators: bool = True
    # Operators by structure: equivalent operators merge whatever their names and
    # make their predicates one, to a fixpoint. Off by default: on, it changes data/meta.
    structural_operators: bool = False
    # With structural_operators: WordNet (judges/structural/thesaurus.py) relates names
    # (lorry ~ truck) and tells kinds apart (truck / airplane).
    thesaurus: bool = True
    # With structural_operators: concepts some demonstration names side by side (soil and
    # rock) are never merged (judges/structural/contrasts.py); `fuse_tree` learns them over
    # all leaves.
    contrasts: bool = True
    learned: Contrasts = field(default_factory=Contrasts, compare=False, repr=False)

    @property
    def uses_thesaurus(self) -> bool:
        """Whether fusion asks the thesaurus (only structural mode does)."""
        return self.structural_operators and self.thesaurus

    @property
    def told_apart(self) -> Contrasts | None:
        """The learned contrasts fusion respects, or None (only structural mode has them)."""
        return self.learned if self.structural_operators and self.contrasts else None

    def to_json(self) -> dict[str, Any]:
        """JSON form (recorded in tree.json; all but the thresholds are part of every node
        id). A switch at its default is left out, so the ids of runs from before it existed
        stay valid."""
        out: dict[str, Any] = {
            "tau_predicates": self.tau_predicates,
            "tau_operators": self.tau_operators,
            "merge_predicates": self.merge_predicates,
            "merge_operators": self.merge_operators,
        }
        if self.structural_operators:
            out["structural_operators"] = True
            out["thesaurus"] = load_thesaurus().version if self.thesaurus else None
            out["contrasts"] = self.learned.digest() if self.contrasts else None
        return out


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


def _vocab(
    *domains: Domain, corpus: Contrasts | None = None, thesaurus: bool = False
) -> frozenset[str]:
    """Words that appear separated in some name: they help split run-together names. Given
    the `corpus` contrasts, also the corpus words the run-together names hold; with the
    `thesaurus`, the WordNet words of run-together names nothing else splits (`coatup`)."""
    names = [n for d in domains for n in [*d.predicates, *d.operators, *d.types]]
    own = written_apart(names)
    if corpus is None and not thesaurus:
        return own
    toks = {t for n in names for t in raw_tokens(n)}
    if corpus is not None:
        own |= corpus.splitting(t for t in toks if t not in own)
    if thesaurus:
        own |= splitting(load_thesaurus(), toks, own)
        # a code run onto words (`notshutsd2`) is no word of its own: its pieces are
        own = split_codes(names, own)
    return own


def _skills(meta: DomainMeta) -> dict[str, Skill | None]:
    return {n: info.skill for n, info in meta.operators.items()}


def _decision_json(left: str, right: str, sim: float, d: Decision) -> dict[str, Any]:
    return {"left": left, "right": right, "similarity": round(sim, 4), **d.to_json()}


UsedTypes = tuple[frozenset[str], ...]  # per argument, the parameter types it takes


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
    # look-alike operator pairs (left, right) a second judge was asked about while matching
    # predicates, and whether it took them for one action (not asked again for operators)
    lookalikes: dict[tuple[str, str], Decision] = field(default_factory=dict)
    # per side (0 left, 1 right), the types each predicate's arguments take (see _uses),
    # collected once when first asked for
    used: dict[int, dict[str, UsedTypes]] = field(default_factory=dict)

    def uses(self, side: int) -> dict[str, UsedTypes]:
        """`_uses` of the left (0) or right (1) domain, computed once per pair."""
        if side not in self.used:
            self.used[side] = _uses((self.left, self.right)[side].domain)
        return self.used[side]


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
    spoken: dict[tuple[str, str], tuple[str, str]] = {}
    if pair.config.structural_operators:
        spoken = _shared_names(
            _known_as(pair.left, lnames, pair.vocab),
            _known_as(pair.right, rnames, pair.vocab),
            _names_opposed(pair.config, pair.vocab),
        )
        cands = _with_shared_names(cands, spoken, lnames, rnames, sims)
    report.tau_predicates = report.tau_predicates.meet(
        tau_range(lnames, rnames, sims, tau, lkeys, rkeys)
    )
    report.candidate_pairs += len(cands)

    def question(left: str, right: str, sim: float) -> PredicateQuestion:
        lp, rp = ld.predicates[left], rd.predicates[right]
        orders = _orders_by_use(pair, lp, rp)
        # the names the two groups share, if any, speak for them (see _shared_names)
        lsaid, rsaid = spoken.get((left, right), (left, right))
        lkey, rkey = name_key(lsaid, pair.vocab), name_key(rsaid, pair.vocab)
        return PredicateQuestion(
            lp,
            rp,
            lkey,
            rkey,
            lroles[left],
            rroles[right],
            frozenset(lkeys[o] for o in lroles[left].opposites),
            frozenset(rkeys[o] for o in rroles[right].opposites),
            orders,
            sim,
            pair.left.weight("p", left),
            pair.right.weight("p", right),
            *_words(pair.config, lsaid, rsaid, pair.vocab),
            strict_refinements=pair.config.structural_operators,
            contrast=_contrast(pair.config, lkey, rkey),
        )

    decided: dict[tuple[str, str], Decision] = {}
    recorded: set[tuple[str, str]] = set()

    def decide(c: Candidate, weighed: bool = True) -> _Match | None:
        """The judge's decision, recorded once; unless `weighed`, an uncertain merge waits."""
        key = (c.left, c.right)
        q = question(c.left, c.right, c.similarity)
        if key not in decided:
            d = pair.judge.judge_predicates(q)
            if key in spoken and d.merge and d.certain:
                # a name shared below is weaker evidence than a current name: structure first
                d = replace(
                    d,
                    certain=False,
                    reason=f"{d.reason}, as named below ({' / '.join(spoken[key])})",
                )
            decided[key] = d
        d = decided[key]
        if d.merge and not d.certain and not weighed:
            return None
        if key not in recorded:
            recorded.add(key)
            entry = _decision_json(c.left, c.right, c.similarity, d)
            entry["evidence"] = _predicate_evidence(q)
            report.predicate_decisions.append(entry)
        return _Match(c.left, c.right, d) if d.merge and pair.config.merge_predicates else None

    if isinstance(pair.judge, BatchingJudge):
        # Batching judges are asked about every candidate now; `decide` reads the answers.
        pair.judge.prefetch_predicates([question(c.left, c.right, c.similarity) for c in cands])
    if not (pair.config.structural_operators and pair.config.merge_predicates):
        matching = _match(cands, decide, lnames, rnames)
        report.merged_predicates = len(matching.matches)
        return matching
    sim_of = {(i, j): float(sims[a, b]) for a, i in enumerate(lnames) for b, j in enumerate(rnames)}

    def squestion(a: str, b: str) -> PredicateQuestion:
        return question(a, b, sim_of[(a, b)])

    # Certain name merges first, then structure, and only then the names' weaker evidence for
    # what is still free (structure beats "one name refines the other"), then structure again.
    matches = structural_predicates(
        pair, _match(cands, lambda c: decide(c, False), lnames, rnames).matches, squestion
    )
    taken_l, taken_r = {m.left for m in matches}, {m.right for m in matches}
    rest = [c for c in cands if c.left not in taken_l and c.right not in taken_r]
    weak = _match(rest, decide, lnames, rnames).matches
    if weak:
        matches = structural_predicates(pair, matches + weak, squestion)
    report.merged_predicates = len(matches)
    return _named(matches, lnames, rnames)


def _known_as(
    fd: FusedDomain, names: list[str], vocab: frozenset[str]
) -> dict[str, dict[NameKey, str]]:
    """Every name each predicate had in the atomic domains below (its sources), by key."""
    out: dict[str, dict[NameKey, str]] = {}
    for n in names:
        info = fd.meta.predicates.get(n)
        keys: dict[NameKey, str] = {}
        # the current name first: its key leads
        for said in [n, *sorted({s.split("/", 1)[-1] for s in (info.sources if info else [])})]:
            keys.setdefault(name_key(said, vocab), said)
        out[n] = keys
    return out


def _by_key(known: dict[str, dict[NameKey, str]]) -> dict[NameKey, list[str]]:
    """Name key -> the predicates that had a name with it below, in `known`'s order."""
    out: dict[NameKey, list[str]] = {}
    for n, keys in known.items():
        for k in keys:
            out.setdefault(k, []).append(n)
    return out


def _names_opposed(config: FusionConfig, vocab: frozenset[str]) -> Callable[[str, str], bool]:
    """Whether two names say opposite things (antonyms, WordNet's, or told apart)."""

    def opposed(a: str, b: str) -> bool:
        return antonym_names(a, b, vocab, config.uses_thesaurus, config.told_apart)

    return opposed


def _at_odds(
    left: dict[NameKey, str], right: dict[NameKey, str], opposed: Callable[[str, str], bool]
) -> bool:
    """Whether some name one group had below says the opposite of one the other had."""
    return any(opposed(a, b) for a in left.values() for b in right.values())


def _shared_names(
    left: dict[str, dict[NameKey, str]],
    right: dict[str, dict[NameKey, str]],
    opposed: Callable[[str, str], bool],
) -> dict[tuple[str, str], tuple[str, str]]:
    """Pairs of predicates whose current names differ but which some demonstrations on both
    sides named alike: (left, right) -> the two names to judge them by.

    A fused node names a merged group after one of its members; the other side may have
    named the same group after another (`agent_has` here, `robot-has` there, each group
    holding both), and the current names alone would look like two concepts.
    """
    by_key = _by_key(right)
    out: dict[tuple[str, str], tuple[str, str]] = {}
    for lname, lkeys in left.items():
        for k in sorted(lkeys, key=lambda k: lkeys[k]):
            for r in by_key.get(k, []):
                rkeys = right[r]
                if next(iter(lkeys)) == next(iter(rkeys)) or (lname, r) in out:
                    continue
                if _at_odds(lkeys, rkeys, opposed):
                    continue  # named alike by some, opposite by others: no evidence
                out[(lname, r)] = (lkeys[k], rkeys[k])
    return out


def _with_shared_names(
    cands: list[Candidate],
    spoken: dict[tuple[str, str], tuple[str, str]],
    lnames: list[str],
    rnames: list[str],
    sims: Any,
) -> list[Candidate]:
    """The candidates, with pairs that share a name (see _shared_names) ranked as equal keys."""
    if not spoken:
        return cands
    li = {n: i for i, n in enumerate(lnames)}
    ri = {n: j for j, n in enumerate(rnames)}
    seen = {(c.left, c.right) for c in cands}
    out = [replace(c, same_key=True) if (c.left, c.right) in spoken else c for c in cands]
    out += [
        Candidate(a, b, float(sims[li[a], ri[b]]), False, True)
        for a, b in sorted(spoken)
        if (a, b) not in seen
    ]
    out.sort(key=Candidate.rank_key)
    return out


def _words(
    config: FusionConfig, a: str, b: str, vocab: frozenset[str]
) -> tuple[str | None, str | None, bool, str | None, str | None, str | None]:
    """(link, apart, kinds, opposed, refined_by, refined_state): what the thesaurus says
    about two names, when fusion asks it."""
    if not config.uses_thesaurus:
        return None, None, False, None, None, None
    rel = relation(name_key(a, vocab), name_key(b, vocab))
    th = load_thesaurus()
    if rel is Relation.SUBSET:
        kinds_added = refining_kinds(th, a, b, vocab)
        return None, None, False, None, kinds_added, refining_states(th, a, b, vocab)
    if rel not in (Relation.OVERLAP, Relation.DISJOINT):
        return None, None, False, None, None, None
    apart = names_apart(th, a, b, vocab)
    kinds = apart is not None and kind_words(th, a, b, vocab)
    return name_link(th, a, b, vocab), apart, kinds, names_opposed(th, a, b, vocab), None, None


def _contrast(config: FusionConfig, a: NameKey, b: NameKey) -> str | None:
    """How the learned contrasts tell two names apart, when fusion respects them."""
    told_apart = config.told_apart
    return told_apart.between(a, b) if told_apart is not None else None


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
        **({"thesaurus_link": q.link} if q.link else {}),
        **({"thesaurus_apart": q.apart} if q.apart else {}),
        **({"thesaurus_opposed": q.opposed} if q.opposed else {}),
        **({"told_apart": q.contrast} if q.contrast else {}),
        **({"refined_by": q.refined_by} if q.refined_by else {}),
        **({"refined_state": q.refined_state} if q.refined_state else {}),
    }


MAX_STRUCTURE_ROUNDS = 8
# Two predicate maps fit equivalent operators equally: the one whose pairs' embedding
# similarities sum higher by this margin wins (similarity as one signal, never alone).
STRUCTURE_TIE_MARGIN = 0.1
# A name this much closer to another unmerged predicate vetoes a pair whose names share nothing.
STRUCTURE_NAME_MARGIN = 0.2  # set on the tune half of the held-out set
_RIGHT = "~r~"  # prefix of right-side predicates not merged yet (never a PDDL name)
_REORDER = "~o~"  # key prefix of a merged predicate whose argument order equivalence corrects


def _provisional(pair: _Pair, matches: list[_Match]) -> tuple[dict[str, Operator], frozenset[str]]:
    """Right operators over the left's names where merged, and the unmerged right names."""
    rd = pair.right.domain
    ren: dict[str, Rename] = {}
    for m in matches:
        arity = rd.predicates[m.right].arity
        ren[m.right] = Rename(m.left, m.decision.order or tuple(range(arity)))
    free = []
    for n, p in rd.predicates.items():
        if n not in ren:
            ren[n] = Rename.identity(_RIGHT + n, p.arity)
            free.append(_RIGHT + n)
    return {n: rename_operator(op, ren) for n, op in rd.operators.items()}, frozenset(free)


def _by_names(maps: tuple[PredMap, ...], vocab: frozenset[str]) -> PredMap | None:
    """Of several predicate maps, the one whose pairs share the most name concepts once
    normalized (`drink_part1` / `cocktail_first_part` share part and 1, `cocktail_second_part`
    only part), when no other shares as many; else None. Antonym or negated pairs count
    against a map."""

    def shared(m: PredMap) -> int:
        total = 0
        for r, lname, _ in m:
            if r == lname:
                continue
            a, b = name_key(r.removeprefix(_RIGHT), vocab), name_key(lname, vocab)
            if relation(a, b) in (Relation.ANTONYM, Relation.NEGATED, Relation.CONVERSE):
                total -= 1
            else:
                total += len(a.concepts & b.concepts)
        return total

    scored = sorted(((shared(m), m) for m in maps), key=lambda x: -x[0])
    return scored[0][1] if scored[0][0] > scored[1][0] else None


def _resolved(
    eq: Equivalence, sim: Callable[[str, str], float], vocab: frozenset[str] | None = None
) -> PredMap:
    """The predicate pairs an equivalence shows: those all its maps agree on, and of the
    rest, the map whose pairs' names are most alike when it is clearly ahead (embedding
    similarity, then, given `vocab`, normalized names)."""
    if len(eq.maps) == 1:
        return eq.maps[0]
    scored = sorted(
        (
            (sum(sim(lname, r[len(_RIGHT) :]) for r, lname, _ in m if r.startswith(_RIGHT)), m)
            for m in eq.maps
        ),
        key=lambda x: -x[0],
    )
    if scored[0][0] - scored[1][0] >= STRUCTURE_TIE_MARGIN:
        return scored[0][1]
    named = _by_names(eq.maps, vocab) if vocab is not None else None
    return eq.certain if named is None else named


def _shown_pairs(
    eqs: list[Equivalence],
    sim: Callable[[str, str], float],
    vocab: frozenset[str] | None,
    affinity: Callable[[str, str], int] | None,
) -> tuple[
    dict[str, set[tuple[str, tuple[int, ...]]]],
    dict[tuple[str, str, tuple[int, ...]], tuple[int, Equivalence]],
]:
    """For `_induced`: key -> every (left, order) the equivalences show, and per (key, left,
    order) the best name affinity of the pairs showing it with the first pair showing it so
    (key: a right predicate's name, or `_REORDER` + a shared one)."""
    seen: dict[str, set[tuple[str, tuple[int, ...]]]] = {}
    support: dict[tuple[str, str, tuple[int, ...]], tuple[int, Equivalence]] = {}
    # pairs shown in any of several orders (see `Equivalence.order_only`): placed after the
    # pairs shown in one order, in the order those show when it is one of theirs
    loose: list[tuple[str, str, frozenset[tuple[int, ...]], int, Equivalence]] = []

    def show(key: str, lname: str, order: tuple[int, ...], named: int, eq: Equivalence) -> None:
        seen.setdefault(key, set()).add((lname, order))
        if (key, lname, order) not in support or support[(key, lname, order)][0] < named:
            support[(key, lname, order)] = (named, eq)

    for eq in eqs:
        named = affinity(eq.left, eq.right) if affinity is not None else 0
        resolved = _resolved(eq, sim, vocab)
        for r, lname, order in resolved:
            # a shared predicate: operators that line it up as merged count as well, so that
            # one pair showing another order does not outvote them
            key = r[len(_RIGHT) :] if r.startswith(_RIGHT) else _REORDER + r
            show(key, lname, order, named, eq)
        done = {r for r, _, _ in resolved}
        for r, lname, orders in eq.order_only():
            if r.startswith(_RIGHT) and r not in done:
                loose.append((r[len(_RIGHT) :], lname, orders, named, eq))
    for key, lname, orders, named, eq in loose:
        fits = sorted(o for left, o in seen.get(key, ()) if left == lname and o in orders)
        show(key, lname, fits[0] if fits else min(orders), named, eq)
    return seen, support


def _induced(
    eqs: list[Equivalence],
    sim: Callable[[str, str], float],
    veto: Callable[[str, str, tuple[int, ...]], str | None] | None = None,
    vocab: frozenset[str] | None = None,
    affinity: Callable[[str, str], int] | None = None,
) -> dict[str, tuple[str, tuple[int, ...], Equivalence]]:
    """right predicate -> (left predicate, order, the equivalence showing it); conflicts dropped.

    A merged predicate is lined up again only when every equivalence that shows its line-up
    shows the same other order.

    A right predicate shown with several left partners keeps those `veto` (left, right,
    order) does not refuse: a look-alike pair the names refuse is no counter-evidence. Given
    `affinity` (see `equivalences`), it also keeps the one shown by operators whose names
    agree better than those of every other showing pair: mirrored operators (move up / move
    down over one `above`) fit either line-up, and then only the names tell which is which."""
    seen, support = _shown_pairs(eqs, sim, vocab, affinity)
    for key, shown in seen.items():
        named_best = _best_named(key, shown, support)
        if named_best is not None:
            seen[key] = {named_best}
    refused = {
        (key, lname, o)
        for key, shown in seen.items()
        for lname, o in shown
        if veto is not None and not key.startswith(_REORDER) and veto(lname, key, o) is not None
    }
    for key, shown in seen.items():
        kept = {(lname, o) for lname, o in shown if (key, lname, o) not in refused}
        if len(shown) > 1 and len(kept) == 1:
            seen[key] = kept
    lefts = Counter(
        lname
        for k, v in seen.items()
        if len(v) == 1 and not k.startswith(_REORDER)
        for lname, o in v
        if (k, lname, o) not in refused
    )
    out = {}
    for r, v in sorted(seen.items()):
        if len(v) != 1:
            continue
        lname, order = next(iter(v))
        if r.startswith(_REORDER) and order == tuple(range(len(order))):
            continue  # lined up as merged
        if r.startswith(_REORDER) or (r, lname, order) in refused or lefts[lname] == 1:
            # a refused pair is kept to record its veto
            out[r] = (lname, order, support[(r, lname, order)][1])
    return out


def _best_named(
    key: str,
    shown: set[tuple[str, tuple[int, ...]]],
    support: dict[tuple[str, str, tuple[int, ...]], tuple[int, Equivalence]],
) -> tuple[str, tuple[int, ...]] | None:
    """Of several (left, order) a predicate is shown with, the one shown by operators whose
    names agree (affinity > 0) better than those showing any other; None if none is."""
    if len(shown) < 2:
        return None
    score = {x: support[(key, x[0], x[1])][0] for x in shown}
    ranked = sorted(shown, key=lambda x: (-score[x], x))
    best = score[ranked[0]]
    return ranked[0] if best > 0 and score[ranked[1]] < best else None


def _reorder(
    pair: _Pair,
    matches: list[_Match],
    lname: str,
    order: tuple[int, ...],
    eq: Equivalence,
    question: Callable[[str, str], PredicateQuestion],
) -> int:
    """Correct the argument order of the merge of `lname` as equivalent operators show (1 when
    corrected, 0 when the types refuse the new order)."""
    i = next(k for k, m in enumerate(matches) if m.left == lname)
    m = matches[i]
    old = m.decision.order or tuple(range(len(order)))
    new = tuple(old[j] for j in order)
    q = question(m.left, m.right)
    ok = new in q.orders
    d = (
        Decision(
            Verdict.MERGE,
            False,
            "structure",
            f"argument order {list(old)} -> {list(new)}: equivalent operators {eq.left} / "
            f"{eq.right} line the arguments up so",
            m.decision.name,
            new,
        )
        if ok
        else Decision(Verdict.MERGE, False, "structure", "reorder refused by the types")
    )
    entry = _decision_json(m.left, m.right, q.similarity, d)
    entry["evidence"] = {**_predicate_evidence(q), "operators": [eq.left, eq.right], "veto": None}
    pair.report.predicate_decisions.append(entry)
    if not ok:
        return 0
    matches[i] = _Match(m.left, m.right, d)
    return 1


def _closer_name(
    pair: _Pair,
    lname: str,
    rname: str,
    sim: float,
    question: Callable[[str, str], PredicateQuestion],
    unmerged: tuple[frozenset[str], frozenset[str]],
) -> str | None:
    """For names that share no concept: a veto when either has a clearly closer name (by
    embedding similarity, same arity, not merged yet) on the other side: look-alike operators
    (load a truck, load a plane) fit each other, and then only the names tell them apart."""
    ld, rd = pair.left.domain, pair.right.domain
    arity = ld.predicates[lname].arity
    lu, ru = pair.uses(0), pair.uses(1)
    for other in sorted(unmerged[1]):
        if other != rname and rd.predicates[other].arity == arity:
            s = question(lname, other).similarity
            if s >= sim + STRUCTURE_NAME_MARGIN and _may_meet(lu[lname], ru[other], pair):
                return f"{lname} is closer to {other} ({s:.2f}) than to {rname} ({sim:.2f})"
    for other in sorted(unmerged[0]):
        if other != lname and ld.predicates[other].arity == arity:
            s = question(other, rname).similarity
            if s >= sim + STRUCTURE_NAME_MARGIN and _may_meet(lu[other], ru[rname], pair):
                return f"{rname} is closer to {other} ({s:.2f}) than to {lname} ({sim:.2f})"
    return None


def _uses(dom: Domain) -> dict[str, UsedTypes]:
    """Per predicate and argument, the types of the operator parameters it takes there
    (what an untyped declaration such as `(open ?x)` leaves unsaid: a container)."""
    out = {n: [set[str]() for _ in d.params] for n, d in dom.predicates.items()}
    for op in dom.operators.values():
        types = {p.name: p.type for p in op.parameters}
        for x in (*op.precondition, *op.effect):
            slots = out.get(x.predicate)
            if slots is not None and len(x.args) == len(slots):
                for slot, a in zip(slots, x.args):
                    if a in types:
                        slot.add(types[a])
    return {n: tuple(frozenset(t) for t in v) for n, v in out.items()}


def _types_meet(xs: frozenset[str], ys: frozenset[str], ts: TypeSystem) -> bool:
    """Whether one argument used with types `xs` and one used with `ys` may be one object
    (some pair compatible, or a side never used there)."""
    return not xs or not ys or any(ts.compatible(x, y) for x in xs for y in ys)


def _fits_use(a: UsedTypes, b: UsedTypes, order: Iterable[int], ts: TypeSystem) -> bool:
    """Whether argument i of one predicate and argument order[i] of another are used with
    compatible types at every position (or one side is never used there)."""
    return all(_types_meet(a[i], b[j], ts) for i, j in enumerate(order))


def _may_meet(a: UsedTypes, b: UsedTypes, pair: _Pair) -> bool:
    """Whether two predicates' arguments could stand for the same objects: at every
    position (in some argument order) some type one takes is compatible with one the other
    takes, or a side takes none there."""
    return bool(orders_where(len(a), lambda i, j: _types_meet(a[i], b[j], pair.types), limit=1))


def _orders_by_use(pair: _Pair, lp: Predicate, rp: Predicate) -> tuple[tuple[int, ...], ...]:
    """The argument orders the declared types allow; in structural mode narrowed to those
    the operators' types fit (see `_uses`) when some do (`(loose ?x ?y)` declared untyped,
    used with a nut and a hub here and a hub and a nut there, reads turned around); all of
    them when none does (a predicate used for trucks here and packages there is still one)."""
    orders = type_orders(lp, rp, pair.types.compatible)
    if not pair.config.structural_operators or len(orders) < 2:
        return orders
    a, b = pair.uses(0)[lp.name], pair.uses(1)[rp.name]
    fitting = tuple(o for o in orders if _fits_use(a, b, o, pair.types))
    return fitting or orders


def _certain_veto(
    q: PredicateQuestion,
    order: tuple[int, ...],
    same_named: bool = False,
    between_children: bool = False,
) -> str | None:
    """The refusals every merge that structure shows must pass (pairs and inside a node): the
    structural judge's certain refusals, and an argument order the types refuse.
    `same_named`: operators of one name show the pair (see `StructuralJudge.refusal`).
    `between_children`: the pair joins the two children of a node, where static predicates
    with unrelated names are refused (inside a node, copies of one concept coincide)."""
    refused = StructuralJudge.refusal(q, shown_by_operators=True, same_named=same_named)
    if refused is not None:
        return refused
    unrelated = relation(q.left_key, q.right_key) is Relation.DISJOINT and q.link is None
    if unrelated and between_children and not same_named and static_pair(q):
        # kinds and fixed relations (`(beach ?p)`, `(forest ?p)`) sit in the same places of
        # operators by design: only their names could tell them apart
        return "static predicates with unrelated names: operators cannot tell them apart"
    if order not in q.orders:
        return f"argument order {list(order)} does not fit the types"
    return None


@dataclass(frozen=True)
class _StructureVeto:
    """Why a predicate pair that equivalent operators show is refused (None: not refused):
    the structural judge's certain refusals, an argument order the types refuse, or (names
    sharing nothing) a clearly closer unmerged name."""

    pair: _Pair
    question: Callable[[str, str], PredicateQuestion]
    unmerged: tuple[frozenset[str], frozenset[str]]
    # (left, right) pairs operators of the same name show: no look-alikes, whatever is closer
    named: frozenset[tuple[str, str]] = frozenset()

    def __call__(self, lname: str, r: str, order: tuple[int, ...]) -> str | None:
        """The refusal of merging right `r` into left `lname` with `order`, or None."""
        q = self.question(lname, r)
        refused = _certain_veto(q, order, (lname, r) in self.named, between_children=True)
        if refused is not None:
            return refused
        if (lname, r) in self.named:
            return None
        if relation(q.left_key, q.right_key) is Relation.DISJOINT:
            return _closer_name(self.pair, lname, r, q.similarity, self.question, self.unmerged)
        return None


def structural_predicates(
    pair: _Pair, matches: list[_Match], question: Callable[[str, str], PredicateQuestion]
) -> list[_Match]:
    """Predicate merges that equivalent operators show, added round by round to a fixpoint.

    Each new pair still passes the structural judge's vetoes (arity, types, negation,
    antonyms, opposite roles): only a certain refusal stops it.
    """
    matches = list(matches)
    affinity = _pair_affinity(pair)
    answers = pair.lookalikes  # look-alike pairs asked about, over all rounds
    ask = _lookalike_asker(pair, answers)
    for _ in range(MAX_STRUCTURE_ROUNDS):
        taken_l = {m.left for m in matches}
        rops, rfree = _provisional(pair, matches)
        lfree = frozenset(n for n in pair.left.domain.predicates if n not in taken_l)
        lops = pair.left.domain.operators
        eqs = [
            e
            for e in equivalences(lops, rops, lfree, rfree, affinity, ask)
            if not antonym_names(
                e.left, e.right, pair.vocab, pair.config.uses_thesaurus, pair.config.told_apart
            )
            and skills_differ(e.left, e.right) is None
        ]
        unnamed = [
            (e.left, e.right)
            for e in eqs
            if (e.left, e.right) not in answers
            and _pair_mirror(pair, lops[e.left], rops[e.right]) is not None
        ]
        if unnamed and ask is not None:
            ask(unnamed)
        eqs = [e for e in eqs if _counts(e, answers, set(unnamed))]
        added = 0

        def sim(a: str, b: str) -> float:
            return question(a, b).similarity

        named = frozenset(
            (lname, r.removeprefix(_RIGHT))
            for e in eqs
            if affinity(e.left, e.right) == SAME_NAME
            for r, lname, _ in _resolved(e, sim, pair.vocab)
        )
        veto_of = _StructureVeto(
            pair, question, (lfree, frozenset(n[len(_RIGHT) :] for n in rfree)), named
        )
        induced = _induced(eqs, sim, veto_of, pair.vocab, affinity)
        for key, (lname, order, eq) in induced.items():
            if key.startswith(_REORDER):
                added += _reorder(pair, matches, lname, order, eq, question)
                continue
            r = key
            q = question(lname, r)
            evidence = {
                **_predicate_evidence(q),
                "operators": [eq.left, eq.right],
                "veto": veto_of(lname, r, order),
            }
            if evidence["veto"] is not None:
                d = Decision(Verdict.SEPARATE, True, "structure", "vetoed: " + evidence["veto"])
            else:
                why = f"equivalent operators {eq.left} / {eq.right} use them in the same places"
                name = pick_name(lname, r, q.left_weight, q.right_weight)
                d = Decision(Verdict.MERGE, False, "structure", why, name, order)
                matches.append(_Match(lname, r, d))
                added += 1
            entry = _decision_json(lname, r, q.similarity, d)
            entry["evidence"] = evidence
            pair.report.predicate_decisions.append(entry)
        if not added:
            break
    return matches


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


def _static(ops: Iterable[Operator]) -> frozenset[str]:
    """Predicates no operator changes (type-like facts such as `(truck ?t)`)."""
    ops = list(ops)
    changed = {x.predicate for op in ops for x in op.effect}
    return frozenset(x.predicate for op in ops for x in op.precondition) - changed


def _kind_clash(left: Operator, right: Operator, static: frozenset[str]) -> str | None:
    """Why two aligned operators act on different kinds of object or relation: arguments one
    requires to be in a static fact `p` and the other in a static `q` (same arity), neither
    requiring the other's (a truck or a plane; moving up or down a static grid)."""

    def kinds(op: Operator) -> dict[tuple[str, ...], set[str]]:
        out: dict[tuple[str, ...], set[str]] = {}
        for x in op.precondition:
            if x.positive and x.args and x.predicate in static:
                out.setdefault(tuple(sorted(x.args)), set()).add(x.predicate)
        return out

    lk, rk = kinds(left), kinds(right)
    for args in sorted(set(lk) & set(rk)):
        if lk[args] - rk[args] and rk[args] - lk[args]:
            return (
                f"{' '.join(args)}: {'/'.join(sorted(lk[args]))} on the left and "
                f"{'/'.join(sorted(rk[args]))} on the right: different kinds of object or relation"
            )
    return None


def antonym_names(
    a: str,
    b: str,
    vocab: frozenset[str] = frozenset(),
    thesaurus: bool = False,
    told_apart: Contrasts | None = None,
) -> bool:
    """Whether two operator names say two things: antonyms (move up / move down, go left /
    go right; with `thesaurus`, also the antonyms WordNet lists: raise / lower) or, given
    `told_apart`, concepts a demonstration tells apart (sample soil / sample rock). Operators
    named so are two, however alike their structure (structural mode only)."""
    return _opposed_names(a, b, vocab, thesaurus, told_apart) is not None


def _opposed_names(
    a: str, b: str, vocab: frozenset[str], thesaurus: bool, told_apart: Contrasts | None
) -> str | None:
    """Why two operator names say two things (see `antonym_names`), or None."""
    ka, kb = name_key(a, vocab), name_key(b, vocab)
    if relation(ka, kb) is Relation.ANTONYM:
        return f"antonym operator names ({a} vs {b})"
    if (apart := identifiers_differ(a, b)) is not None:
        return f"operator names of different objects: {apart}"
    if thesaurus and (opposed := names_opposed(load_thesaurus(), a, b, vocab)) is not None:
        return f"antonym operator names ({a} vs {b}: {opposed})"
    if told_apart is not None and (seen := told_apart.between(ka, kb)) is not None:
        return f"a demonstration tells the operator names apart ({seen})"
    if told_apart is not None:
        ma, mb = marked_key(a, vocab), marked_key(b, vocab)
        if (ma, mb) != (ka, kb) and relation(ma, mb) is Relation.ANTONYM:
            return f"antonym operator names ({a} vs {b}, as written)"
    return None


SAME_NAME = 3  # the name affinity of operator names with the same concepts


def _name_affinity(
    vocab: frozenset[str], thesaurus: bool, told_apart: Contrasts | None
) -> Callable[[str, str], int]:
    """How alike two operator names are, for telling look-alike operators apart: 3 the same
    concepts, 2 linked by the thesaurus, 1 sharing a concept, 0 unrelated, -1 opposed."""

    def affinity(a: str, b: str) -> int:
        if _opposed_names(a, b, vocab, thesaurus, told_apart) is not None:
            return -1
        ka, kb = name_key(a, vocab), name_key(b, vocab)
        rel = relation(ka, kb)
        if rel is Relation.EQUAL:
            return SAME_NAME
        if thesaurus and name_link(load_thesaurus(), a, b, vocab) is not None:
            return 2
        if rel in (Relation.SUBSET, Relation.OVERLAP):
            return 1
        return 0

    return affinity


def _pair_affinity(pair: _Pair) -> Callable[[str, str], int]:
    """`_name_affinity` with a fusion pair's vocabulary and settings."""
    cfg = pair.config
    return _name_affinity(pair.vocab, cfg.uses_thesaurus, cfg.told_apart)


def _unnamed_mirror(
    a: Operator, b: Operator, vocab: frozenset[str], thesaurus: bool, told_apart: Contrasts | None
) -> str | None:
    """Why two operators' structure is no evidence that they are one (None: it is): their
    shape is mirrored in the corpus (see `judges/structural/contrasts.py`), their names leave
    open which look-alike is which, and they neither say the same nor link through the
    thesaurus (structural mode, with contrasts)."""
    if told_apart is None:
        return None
    ka, kb = marked_key(a.name, vocab), marked_key(b.name, vocab)
    sa, sb = told_apart.lookalikes(a), told_apart.lookalikes(b)  # shapes looked up once

    def undecided(x: NameKey, y: NameKey) -> str | None:
        return undecided_in(sa, x, y) or undecided_in(sb, y, x)

    seen = undecided(ka, kb)
    if seen is None or relation(ka, kb) not in (Relation.DISJOINT, Relation.OVERLAP):
        return None
    if thesaurus:
        if name_link(load_thesaurus(), a.name, b.name, vocab) is not None:
            return None
        kb2 = _telling_named(a, ka, b.name, kb, vocab, sa[1] if sa else ())
        ka2 = _telling_named(b, kb, a.name, ka, vocab, sb[1] if sb else ())
        if undecided(ka, kb2) is None or undecided(ka2, kb) is None:
            return None
    return f"look-alike operators ({seen} have this shape) whose names do not say which is which"


def _telling_named(
    a: Operator,
    ka: NameKey,
    other: str,
    kb: NameKey,
    vocab: frozenset[str],
    pairs: tuple[tuple[str, str], ...],
) -> NameKey:
    """`kb` (the key of the name `other`) with each concept it has and `ka` lacks replaced
    by the telling concept of `ka` it names rather than that concept's counterpart, through
    the thesaurus: against `load_truck` / `load_airplane`, `put_into_lorry` says truck."""
    th = load_thesaurus()
    own, _ = concept_words(a.name, vocab)
    theirs, _ = concept_words(other, vocab)
    concepts = set(kb.concepts)
    for mine, rival in sorted({*pairs, *((y, x) for x, y in pairs)}):
        if mine not in ka.concepts or rival in ka.concepts or mine in concepts:
            continue
        # the concept of `other` that names `mine`: the one surest, when no other is as sure
        mine_words = own.get(mine, frozenset({mine}))
        sure = {
            c: leaning(th, theirs.get(c, frozenset({c})), mine_words, {rival})
            for c in sorted(concepts - ka.concepts)
        }
        best = max(sure.values(), default=0)
        found = [c for c, v in sure.items() if v == best]
        if best > 0 and len(found) == 1:
            concepts.discard(found[0])
            concepts.add(mine)
    return NameKey(frozenset(concepts), kb.negated)


def _sources_opposed(
    a: OperatorInfo | None,
    b: OperatorInfo | None,
    vocab: frozenset[str],
    thesaurus: bool,
    told_apart: Contrasts | None,
) -> str | None:
    """Why two merged operators are two after all: some name one was merged from and some
    name the other was merged from say two things (`base_up` inside one, `base-down` inside
    the other, whatever names they go by now). None otherwise."""
    if a is None or b is None:
        return None
    names_a = sorted({s.split("/", 1)[-1] for s in a.sources})
    names_b = sorted({s.split("/", 1)[-1] for s in b.sources})
    if len(names_a) * len(names_b) <= 1:
        return None  # the current names were asked about already
    for x in names_a:
        for y in names_b:
            opposed = _opposed_names(x, y, vocab, thesaurus, told_apart)
            if opposed is not None:
                return f"merged from names that say two things: {opposed}"
    return None


def _pair_mirror(pair: _Pair, a: Operator, b: Operator) -> str | None:
    """`_unnamed_mirror` with a fusion pair's vocabulary and settings."""
    cfg = pair.config
    return _unnamed_mirror(a, b, pair.vocab, cfg.uses_thesaurus, cfg.told_apart)


def _counts(
    e: Equivalence, answers: dict[tuple[str, str], Decision], unnamed: set[tuple[str, str]]
) -> bool:
    """Whether an operator equivalence is predicate evidence: a second judge asked about it
    took it for one action, or nobody asked and it is no look-alike the names leave open."""
    asked = answers.get((e.left, e.right))
    return asked.merge if asked is not None else (e.left, e.right) not in unnamed


def _lookalike_asker(
    pair: _Pair, answers: dict[tuple[str, str], Decision]
) -> Callable[[list[tuple[str, str]]], set[tuple[str, str]]] | None:
    """With a judge that has a second opinion on look-alike operators (`--judge llm`): a
    function from (left, right) operator names to the pairs it takes for one action, each
    asked about once (as written in its own domain; `answers` keeps what was said). None
    otherwise: structure and names alone decide."""
    judge = pair.judge
    if not isinstance(judge, LookalikeJudge):
        return None
    lops, rops = pair.left.domain.operators, pair.right.domain.operators
    why = "operators that coincide once predicates are matched, which the names do not tell apart"

    def ask(pairs: list[tuple[str, str]]) -> set[tuple[str, str]]:
        new = [k for k in pairs if k not in answers]
        qs = [
            replace(_operator_question(pair, lops[a], rops[b], 0.0, False), lookalike=why)
            for a, b in new
        ]
        for (a, b), d in zip(new, judge.lookalikes(qs) if qs else [], strict=True):
            answers[(a, b)] = d
            entry = _decision_json(a, b, 0.0, d)
            entry["evidence"] = {"lookalike": True, "asked_as": "predicate evidence"}
            pair.report.operator_decisions.append(entry)
        return {k for k in pairs if answers[k].merge}

    return ask


def skills_differ(a: str, b: str) -> str | None:
    """Why two operator names say different primitive skills (fold / scrunch), or None:
    structure shows the same change for both, but the robot does two different things."""
    va, vb = verb_class(a), verb_class(b)
    if va != vb and not va.startswith("other:") and not vb.startswith("other:"):
        return f"names of different skills ({va} / {vb})"
    return None


def _structural_refusal(
    pair: _Pair,
    lop: Operator,
    raligned: Operator,
    static: frozenset[str],
    d: Decision,
) -> Decision:
    """Structural mode: the judge's merge `d` of two aligned operators, or why they stay two
    (antonym names, different static kinds, identical effects with other skills and
    preconditions, effects that only contain each other)."""
    lname, rname = lop.name, raligned.name
    cfg = pair.config
    opposed = _opposed_names(lname, rname, pair.vocab, cfg.uses_thesaurus, cfg.told_apart)
    if opposed is None and cfg.told_apart is not None:
        opposed = _sources_opposed(
            pair.left.meta.operators.get(lname),
            pair.right.meta.operators.get(rname),
            pair.vocab,
            cfg.uses_thesaurus,
            cfg.told_apart,
        )
    if opposed is None:
        opposed = skills_differ(lname, rname)
    if opposed is not None:
        return Decision(Verdict.SEPARATE, True, "structure", opposed)
    kinds = _kind_clash(lop, raligned, static)
    if kinds is not None:
        return Decision(Verdict.SEPARATE, True, "structure", kinds)
    if (
        not d.certain
        and lop.effect == raligned.effect
        and lop.precondition != raligned.precondition
    ):
        # Different skills and different preconditions: identical effects alone are what
        # look-alike operators share (move up / move down over one grid).
        return Decision(
            Verdict.SEPARATE,
            False,
            "structure",
            f"preconditions differ and the skills do not confirm ({d.judge}: {d.reason})",
        )
    if lop.effect != raligned.effect:
        # Copies of one operator coincide once their predicates are one; effects that only
        # contain each other are two operators (pour into a clean / a used shaker).
        return Decision(
            Verdict.SEPARATE, False, "structure", f"effects differ ({d.judge}: {d.reason})"
        )
    return d


def _operator_question(
    pair: _Pair, lop: Operator, rop: Operator, sim: float, lookalikes: bool
) -> OperatorQuestion:
    """The question whether a left and a right operator are one: the right aligned to the
    left, their union and its contradictions; with `lookalikes`, whether they are look-alikes
    their names do not tell apart (the judge must then decide on more than structure)."""
    al = align(lop, rop, pair.types.specific)
    raligned = mapped(rop, al, lop)
    structural = pair.config.structural_operators
    merged, contra = union(lop, raligned, lop.name, pair.types.specific, structural)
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
        # a pair asked about while matching predicates keeps that answer (see decide)
        _pair_mirror(pair, lop, raligned)
        if lookalikes and (lop.name, rop.name) not in pair.lookalikes
        else None,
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
    structural: set[tuple[str, str]] = set()
    if pair.config.structural_operators:
        structural = {
            (e.left, e.right)
            for e in equivalences(lops, rops, frozenset(), frozenset())
            if any(is_plain(m) for m in e.maps)
        }
        index = {n: i for i, n in enumerate(lnames)}, {n: j for j, n in enumerate(rnames)}
        first = [
            Candidate(a, b, float(sims[index[0][a], index[1][b]]), a == b, lkeys[a] == rkeys[b])
            for a, b in sorted(structural)
        ]
        cands = first + [c for c in cands if (c.left, c.right) not in structural]
    report.candidate_pairs += len(cands)
    static = _static([*lops.values(), *rops.values()])

    asked: dict[tuple[str, str], OperatorQuestion] = {}

    def question(c: Candidate) -> OperatorQuestion:
        if (c.left, c.right) not in asked:
            asked[(c.left, c.right)] = _operator_question(
                pair, lops[c.left], rops[c.right], c.similarity, pair.config.structural_operators
            )
        return asked[(c.left, c.right)]

    def decide(c: Candidate) -> _OperatorMatch | None:
        oq = question(c)
        lop, rop, al, raligned = oq.left, oq.right, oq.alignment, oq.right_aligned
        contra = list(oq.contradictions)
        earlier = pair.lookalikes.get((c.left, c.right))
        d = pair.judge.judge_operators(oq) if earlier is None else earlier
        if pair.config.structural_operators and d.merge:
            d = _structural_refusal(pair, lop, raligned, static, d)
        entry = _decision_json(c.left, c.right, c.similarity, d)
        entry["alignment"] = al.to_json()
        entry["evidence"] = {
            "skills": [verb_class(c.left), verb_class(c.right)],
            "structurally_equal": (c.left, c.right) in structural,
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
        fresh = [c for c in cands if (c.left, c.right) not in pair.lookalikes]
        pair.judge.prefetch_operators([question(c) for c in fresh])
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
    forget_keys()  # name keys remembered for the last node: another vocabulary
    report = NodeReport()
    ld, rd = left.domain, right.domain
    types, notes = merge_types(ld.types, rd.types)
    report.notes += notes
    ts = TypeSystem(types)
    vocab = _vocab(ld, rd, corpus=config.told_apart, thesaurus=config.uses_thesaurus)
    pair = _Pair(left, right, judge, embedder, config, ts, vocab, report)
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
    if config.structural_operators and config.merge_predicates and config.merge_operators:
        fused = self_merge(fused, ts, report, _fused_similarity(pair, preds), config)
    return fused, report


def _fused_similarity(pair: _Pair, preds: _PredicateMerge) -> Similar:
    """Embedding similarity of two fused predicates, by the declarations they came from (the
    left one for a merged pair); a name merged away inside the node keeps its survivor's."""
    vectors: dict[str, Any] = {}
    for dom, ren in (
        (pair.right.domain, preds.right_renames),
        (pair.left.domain, preds.left_renames),
    ):
        names = sorted(dom.predicates)
        rows = pair.embedder.embed([predicate_text(dom.predicates[n]) for n in names])
        vectors.update({ren[n].name: row for n, row in zip(names, rows, strict=True)})

    def similar(a: str, b: str) -> float:
        return float(similarity(vectors[a][None, :], vectors[b][None, :])[0, 0])

    return similar


def _leaves_of(sources: Iterable[str]) -> frozenset[str]:
    return frozenset(src.split("/", 1)[0] for src in sources)


# A predicate pair inside one node: (x, y) with x < y, and the order reading y as x.
_PairKey = tuple[str, str]


def _pair_key(a: str, b: str) -> _PairKey:
    return (a, b) if a < b else (b, a)


# Evidence inside a node: predicate pair -> argument order -> (operator using x, using y).
_Evidence = dict[_PairKey, dict[tuple[int, ...], list[tuple[str, str]]]]


def _self_evidence(
    fd: FusedDomain,
    same: dict[str, list[Observation]] | None = None,
    thesaurus: bool = False,
    told_apart: Contrasts | None = None,
    vocab: frozenset[str] | None = None,
) -> _Evidence:
    """Predicate pairs (x < y) that equivalent operators from disjoint demonstrations show,
    by the argument order reading y as x, each with the operator pairs showing it (the one
    using x first). Names that one demonstration uses side by side are never shown. `same`
    collects, per merged predicate, how such operator pairs line up its arguments."""
    dom, meta = fd.domain, fd.meta
    pleaves = {n: _leaves_of(meta.predicates[n].sources) for n in dom.predicates}
    oleaves = {n: _leaves_of(meta.operators[n].sources) for n in dom.operators}
    allp = frozenset(dom.predicates)
    if vocab is None:
        vocab = _vocab(dom, corpus=told_apart, thesaurus=thesaurus)
    static = _static(dom.operators.values())
    ops = dom.operators
    names = sorted(ops)
    out: _Evidence = {}
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            if (
                oleaves[a] & oleaves[b]
                or antonym_names(a, b, vocab, thesaurus, told_apart)
                or skills_differ(a, b)
            ):
                continue
            maps = equivalence(ops[a], ops[b], allp, allp)
            # the mirror check reads both names and shapes: only for operators that coincide
            if not maps or _unnamed_mirror(ops[a], ops[b], vocab, thesaurus, told_apart):
                continue
            eq = Equivalence(a, b, tuple(maps))
            shown = (_by_names(eq.maps, vocab) if len(maps) > 1 else None) or eq.certain
            for r, q, order in shown:
                # turning a static relation around mirrors an action (up / down a ladder
                # of levels): only operators whose names agree show its line-up, unless the
                # corpus mirrors neither operator's shape (barman's levels, poured one way)
                shows_line_up = (
                    r not in static
                    or _related_names(a, b, vocab, thesaurus)
                    or _unmirrored(told_apart, ops[a], ops[b])
                )
                if r == q and same is not None and len(order) > 1 and shows_line_up:
                    same.setdefault(r, []).append(Observation(a, b, order))
                if r == q or pleaves[r] & pleaves[q]:
                    continue
                if q < r:
                    out.setdefault((q, r), {}).setdefault(order, []).append((a, b))
                else:
                    out.setdefault((r, q), {}).setdefault(inverse(order), []).append((b, a))
    return out


def _unmirrored(told_apart: Contrasts | None, a: Operator, b: Operator) -> bool:
    """Whether the corpus was read for mirrored shapes and shows neither operator's."""
    return (
        told_apart is not None
        and told_apart.lookalikes(a) is None
        and told_apart.lookalikes(b) is None
    )


def _related_names(a: str, b: str, vocab: frozenset[str], thesaurus: bool = False) -> bool:
    """Whether two operator names say the same once normalized (a name that only refines the
    other is not enough: `put_down` normalizes to the bare verb), or, given `thesaurus`,
    through WordNet (`get_right` / `obtain_right`)."""
    if relation(name_key(a, vocab), name_key(b, vocab)) is Relation.EQUAL:
        return True
    return thesaurus and name_link(load_thesaurus(), a, b, vocab) is not None


def _shown(pairs: list[tuple[str, str]]) -> str:
    return "; ".join(f"{a} / {b}" for a, b in pairs)


def survives(
    a: PredicateInfo | OperatorInfo | None, b: PredicateInfo | OperatorInfo | None
) -> bool:
    """Whether node `a`'s name survives a merge with `b` inside a node: it stands for more
    original nodes, or as many and its earliest source sorts first (a tie broken by the
    sources, not by where the names happen to meet in the tree)."""
    sa, sb = (sorted(x.sources) if x is not None else [] for x in (a, b))
    if len(sa) != len(sb):
        return len(sa) > len(sb)
    return bool(sa) and (not sb or sa[0] < sb[0])


def _self_proposals(
    fd: FusedDomain,
    evidence: _Evidence,
    similar: Similar | None = None,
    vocab: frozenset[str] | None = None,
    thesaurus: bool = False,
) -> dict[str, tuple[str, tuple[int, ...], str]]:
    """Inside one fused domain: predicate r -> (p, order, the operator pairs showing it), at
    most one merge per predicate per round. A pair shown with two argument orders is dropped;
    a predicate shown with several partners merges only with the one clearly best shown (more
    operator pairs, or as many and a name clearly closer by `similar`; given `vocab`, the only
    one shown by operators whose names say the same), or, when its partners are shown to be
    one as well (copies of one concept), with the first."""
    ev = {k: v for k, v in evidence.items() if len(v) == 1}
    support = {k: len(next(iter(v.values()))) for k, v in ev.items()}
    named = {
        k
        for k, v in ev.items()
        if vocab is not None
        and any(_related_names(a, b, vocab, thesaurus) for a, b in next(iter(v.values())))
    }
    partners: dict[str, set[str]] = {}
    for x, y in ev:
        partners.setdefault(x, set()).add(y)
        partners.setdefault(y, set()).add(x)

    def clear(name: str, key: _PairKey) -> bool:
        others = partners[name] - set(key)
        if not others:
            return True
        if all(support[key] > support[_pair_key(name, o)] for o in others):
            return True
        if key in named and not any(_pair_key(name, o) in named for o in others):
            return True
        if similar is not None and all(
            support[key] >= support[_pair_key(name, o)]
            and similar(*key) >= similar(name, o) + STRUCTURE_NAME_MARGIN
            for o in others
        ):
            return True
        mate = key[1] if key[0] == name else key[0]
        return all(_pair_key(mate, o) in ev for o in others)

    out: dict[str, tuple[str, tuple[int, ...], str]] = {}
    busy: set[str] = set()
    for key in sorted(ev, key=lambda k: (-support[k], k)):
        x, y = key
        if x in busy or y in busy or not (clear(x, key) and clear(y, key)):
            continue
        order, shown = next(iter(ev[key].items()))
        # y reads as x with `order`; the name with more sources survives (see `survives`).
        if survives(fd.meta.predicates.get(y), fd.meta.predicates.get(x)):
            out[x] = (y, inverse(order), _shown(shown))
        else:
            out[y] = (x, order, _shown(shown))
        busy |= {x, y}
    return out


def _self_named(
    fd: FusedDomain, vocab: frozenset[str], opposed: Callable[[str, str], bool]
) -> list[tuple[str, str, str, str]]:
    """Inside one fused domain: pairs (x, y, x's name, y's name) of predicates from disjoint
    demonstrations, of one arity, that some demonstrations named alike (see _shared_names):
    one concept whose copies the one-to-one matching of a pair kept apart."""
    dom, meta = fd.domain, fd.meta
    # static relations are left to structure: their copies are as often converses and
    # mirrors (right / left of, up / down), lined up either way. A static predicate whose
    # arguments' types fix their order cannot be turned around: its copies are one fluent
    # that these demonstrations happen never to change (`robot_has` a colour)
    ts = TypeSystem(dom.types)
    static = {
        n
        for n in _static(dom.operators.values())
        if n not in dom.predicates or _turnable(dom.predicates[n], ts)  # `=` is not declared
    }
    names = sorted(n for n in dom.predicates if n not in static)
    known = _known_as(fd, names, vocab)
    leaves = {n: _leaves_of(meta.predicates[n].sources) for n in names if n in meta.predicates}
    out: dict[tuple[str, str], tuple[str, str]] = {}
    for k, group in sorted(_by_key(known).items(), key=lambda kv: str(kv[0])):
        for i, x in enumerate(group):
            for y in group[i + 1 :]:
                if (
                    (x, y) in out
                    or dom.predicates[x].arity != dom.predicates[y].arity
                    or x not in leaves
                    or y not in leaves
                    or leaves[x] & leaves[y]
                    or _at_odds(known[x], known[y], opposed)
                ):
                    continue
                out[(x, y)] = (known[x][k], known[y][k])
    return [(x, y, a, b) for (x, y), (a, b) in sorted(out.items())]


def _turnable(decl: Predicate, ts: TypeSystem) -> bool:
    """Whether two of a predicate's arguments could trade places (compatible types)."""
    types = [p.type for p in decl.params]
    return any(ts.compatible(a, b) for i, a in enumerate(types) for b in types[i + 1 :])


@dataclass(frozen=True)
class _Reorder:
    """Demonstrations whose atoms of one predicate an earlier merge lined up the other way."""

    predicate: str
    leaves: frozenset[str]
    order: tuple[int, ...]  # new args[i] = old args[order[i]]
    operators: tuple[str, ...]  # the operators rewritten
    shown: str


def _side_leaves(
    fd: FusedDomain, name: str, pairs: list[tuple[str, str]], side: int
) -> frozenset[str]:
    """The demonstrations of `name` behind the operators on one side of some operator pairs."""
    mine = _leaves_of(fd.meta.predicates[name].sources)
    return (
        frozenset().union(*(_leaves_of(fd.meta.operators[p[side]].sources) for p in pairs)) & mine
    )


def _order_fix(
    fd: FusedDomain, key: _PairKey, shown: dict[tuple[int, ...], list[tuple[str, str]]]
) -> _Reorder | None:
    """Two argument orders shown for one pair, each by operators from other demonstrations of
    one of the two predicates (while the other's demonstrations overlap): an earlier merge of
    that predicate lined its arguments up one way for some demonstrations and the other way for
    the rest. The demonstrations behind the order less often shown are lined up again."""
    (o1, p1), (o2, p2) = sorted(shown.items(), key=lambda kv: (-len(kv[1]), kv[0]))
    for side, name in enumerate(key):
        mine, theirs = _side_leaves(fd, name, p1, side), _side_leaves(fd, name, p2, side)
        other = 1 - side
        if mine & theirs or not (
            _side_leaves(fd, key[other], p1, other) & _side_leaves(fd, key[other], p2, other)
        ):
            continue
        # key[1] reads as key[0] with o; make the p2 demonstrations agree with o1.
        inv1, inv2 = inverse(o1), inverse(o2)
        order = (
            tuple(inv2[o1[i]] for i in range(len(o1)))
            if side == 0
            else tuple(o2[inv1[j]] for j in range(len(o1)))
        )
        if not _fits_types(fd.domain.predicates[name], order):
            return None
        ops = []
        for oname, op in sorted(fd.domain.operators.items()):
            if not any(x.predicate == name for x in (*op.precondition, *op.effect)):
                continue
            used = _leaves_of(fd.meta.operators[oname].sources) & _leaves_of(
                fd.meta.predicates[name].sources
            )
            if used and used <= theirs:
                ops.append(oname)
            elif used & theirs:
                return None  # one operator mixes both line-ups: nothing to split
        return _Reorder(name, theirs, order, tuple(ops), _shown(p2))
    return None


def _apply_reorder(fd: FusedDomain, fix: _Reorder) -> FusedDomain:
    """The predicate's atoms reordered in the named operators and the named demonstrations."""
    ren = {fix.predicate: Rename(fix.predicate, fix.order)}
    ops = {
        n: rename_operator(op, ren) if n in fix.operators else op
        for n, op in fd.domain.operators.items()
    }
    renames = {
        leaf: {
            o: (x.then(ren[fix.predicate]) if leaf in fix.leaves and x.name == fix.predicate else x)
            for o, x in table.items()
        }
        for leaf, table in fd.renames.items()
    }
    return replace(fd, domain=replace(fd.domain, operators=ops), renames=renames)


# (predicate, demonstration) pairs already lined up again inside the node: never twice, so
# that two fixes reading contradicting evidence cannot undo each other round after round
_Settled = set[tuple[str, str]]


def _settle(settled: _Settled, predicate: str, leaves: frozenset[str]) -> bool:
    """Whether none of these demonstrations' line-ups of the predicate was fixed yet (and
    mark them fixed)."""
    keys = {(predicate, leaf) for leaf in leaves}
    if keys & settled:
        return False
    settled |= keys
    return True


def _fix_orders(
    fd: FusedDomain, evidence: _Evidence, report: NodeReport, settled: _Settled
) -> FusedDomain:
    """Line up again, inside one node, the predicates whose argument order equivalent operators
    show differently for different demonstrations (each fix recorded as a decision)."""
    for key, shown in sorted(evidence.items()):
        if len(shown) != 2:
            continue
        fix = _order_fix(fd, key, shown)
        if fix is None or not fix.operators or not _settle(settled, fix.predicate, fix.leaves):
            continue
        fd = _apply_reorder(fd, fix)
        orders = {str(list(o)): _shown(p) for o, p in sorted(shown.items())}
        _record_reorder(report, fix, f"operators {fix.shown}", orders)
    return fd


def _fits_types(decl: Predicate, order: tuple[int, ...]) -> bool:
    """Whether reading the predicate's arguments in `order` keeps every argument's type."""
    return all(decl.params[order[i]].type == decl.params[i].type for i in range(len(order)))


def _record_reorder(report: NodeReport, fix: _Reorder, shown_by: str, orders: Any) -> None:
    """A line-up fixed inside a node, as a decision with its evidence (for tree.json)."""
    reason = (
        f"inside the node, argument order {list(fix.order)} for demonstrations "
        f"{', '.join(sorted(fix.leaves))}: {shown_by} line the arguments up so"
    )
    d = Decision(Verdict.MERGE, False, "structure", reason, fix.predicate, fix.order)
    entry = _decision_json(fix.predicate, fix.predicate, 0.0, d)
    entry["evidence"] = {
        "operators": list(fix.operators),
        "within_node": True,
        "reordered_leaves": sorted(fix.leaves),
        "orders_shown": orders,
        "veto": None,
    }
    report.predicate_decisions.append(entry)


def _fix_line_ups(
    fd: FusedDomain, same: dict[str, list[Observation]], report: NodeReport, settled: _Settled
) -> FusedDomain:
    """Line up again, inside one node, a merged predicate whose argument order equivalent
    operators from different demonstrations show differently (a name merge had to guess it)."""
    for name, observed in sorted(same.items()):
        decl = fd.domain.predicates[name]
        mine = _leaves_of(fd.meta.predicates[name].sources)
        users = {
            oname: _leaves_of(fd.meta.operators[oname].sources) & mine
            for oname, op in fd.domain.operators.items()
            if any(x.predicate == name for x in (*op.precondition, *op.effect))
        }
        for fix in line_up(len(decl.params), users, observed) or []:
            if not _fits_types(decl, fix.order) or not _settle(settled, name, fix.leaves):
                continue
            shown = _shown([(o.left, o.right) for o in observed if o.order != fix.order][:3])
            reorder = _Reorder(name, fix.leaves, fix.order, fix.operators, shown)
            fd = _apply_reorder(fd, reorder)
            orders = sorted({f"{o.left} / {o.right}: {list(o.order)}" for o in observed})
            _record_reorder(report, reorder, "equivalent operators", orders)
    return fd


def _apply_self_merge(
    fd: FusedDomain, r: str, p: str, order: tuple[int, ...], ts: TypeSystem
) -> FusedDomain:
    """Predicate r becomes p (p's argument i = r's argument order[i]) everywhere."""
    dom, meta = fd.domain, fd.meta
    ren = {r: Rename(p, order)}
    preds = {n: d for n, d in dom.predicates.items() if n != r}
    preds[p] = merged_declaration(p, dom.predicates[p], dom.predicates[r], order, ts.general)
    pmeta = {n: i for n, i in meta.predicates.items() if n != r}
    pmeta[p] = _merge_pred_info(meta.predicates.get(p), meta.predicates.get(r))
    ops = {n: rename_operator(op, ren) for n, op in dom.operators.items()}
    renames = {
        leaf: {o: (x.then(ren[r]) if x.name == r else x) for o, x in table.items()}
        for leaf, table in fd.renames.items()
    }
    new = replace(dom, predicates=preds, operators=ops)
    return FusedDomain(
        new, DomainMeta(pmeta, dict(meta.operators)), fd.leaves, renames, fd.used_sources
    )


def _merge_equal_operators(
    fd: FusedDomain,
    report: NodeReport,
    thesaurus: bool = False,
    told_apart: Contrasts | None = None,
) -> FusedDomain:
    """Operators from disjoint demonstrations that are now equal as written become one."""
    dom, meta = fd.domain, fd.meta
    oleaves = {n: _leaves_of(meta.operators[n].sources) for n in dom.operators}
    ops, ometa = dict(dom.operators), dict(meta.operators)
    vocab = _vocab(dom, corpus=told_apart, thesaurus=thesaurus)
    for a in sorted(dom.operators):
        for b in sorted(dom.operators):
            if b <= a or a not in ops or b not in ops or oleaves[a] & oleaves[b]:
                continue
            if antonym_names(a, b, vocab, thesaurus, told_apart) or skills_differ(a, b):
                continue
            eq = equivalences({a: ops[a]}, {b: ops[b]}, frozenset(), frozenset())
            if not eq or not any(is_plain(m) for m in eq[0].maps):
                continue
            if _sources_opposed(ometa[a], ometa[b], vocab, thesaurus, told_apart) is not None:
                continue
            ia, ib = ometa[a], ometa[b]
            keep, drop = (b, a) if survives(ib, ia) else (a, b)
            ometa[keep] = OperatorInfo(
                ometa[keep].skill or ometa[drop].skill,
                sorted({*ometa[keep].sources, *ometa[drop].sources}),
            )
            del ops[drop], ometa[drop]
            oleaves[keep] = oleaves[a] | oleaves[b]
            report.merged_operators += 1
            report.operator_decisions.append(
                {
                    "left": keep,
                    "right": drop,
                    "verdict": "merge",
                    "certain": False,
                    "judge": "structure",
                    "reason": "equal as written after predicates merged inside the node",
                    "evidence": {"structurally_equal": True, "within_node": True},
                }
            )
    return replace(fd, domain=replace(dom, operators=ops), meta=DomainMeta(meta.predicates, ometa))


Similar = Callable[[str, str], float]


def self_merge(
    fd: FusedDomain,
    ts: TypeSystem,
    report: NodeReport,
    similar: Similar | None = None,
    config: FusionConfig | None = None,
) -> FusedDomain:
    """Merges inside one fused domain, to a fixpoint: a pair fuses what its sides show, but two
    copies of one concept that came from the same side (their demonstrations shared no
    operator) are found only here, through equivalent operators. The certain vetoes of pairs
    hold; `similar` (predicate names -> embedding similarity) only decides between partners
    shown equally often."""
    settled: _Settled = set()
    thesaurus = config is not None and config.uses_thesaurus
    told_apart = config.told_apart if config is not None else None
    for _ in range(MAX_STRUCTURE_ROUNDS):
        same: dict[str, list[Observation]] = {}
        # line-up fixes reorder arguments, never rename: one vocabulary serves the round
        vocab = _vocab(fd.domain, corpus=told_apart, thesaurus=thesaurus)
        evidence = _self_evidence(fd, same, thesaurus, told_apart, vocab)
        fixed = _fix_line_ups(fd, same, report, settled)
        fixed = _fix_orders(fixed, evidence, report, settled)
        if fixed is not fd:
            fd, evidence = fixed, _self_evidence(fixed, None, thesaurus, told_apart, vocab)
        props = _self_proposals(fd, evidence, similar, vocab, thesaurus)
        roles = domain_roles(fd.domain, _skills(fd.meta))
        done = 0
        for r, (p, order, shown) in props.items():
            if p not in fd.domain.predicates or r not in fd.domain.predicates:
                continue
            lp, rp = fd.domain.predicates[p], fd.domain.predicates[r]
            lk, rk = name_key(p), name_key(r)
            q = PredicateQuestion(
                lp,
                rp,
                lk,
                rk,
                roles[p],
                roles[r],
                frozenset(name_key(o) for o in roles[p].opposites),
                frozenset(name_key(o) for o in roles[r].opposites),
                type_orders(lp, rp, ts.compatible),
                0.0,
                1,
                1,
                # the node's words change with every merge: read them only when asked for
                *(
                    _words(config, p, r, _vocab(fd.domain, corpus=told_apart, thesaurus=True))
                    if config and thesaurus
                    else (None, None, False, None, None, None)
                ),
                strict_refinements=True,
                contrast=_contrast(config, lk, rk) if config is not None else None,
            )
            # (no closer-name veto inside a node: the closer name is as often another copy
            # of the same concept, consumed / used / dirtied; measured on the tune sets)
            veto = _certain_veto(q, order)
            vetoed = veto is not None
            d = (
                Decision(Verdict.SEPARATE, True, "structure", f"vetoed: {veto}")
                if vetoed
                else Decision(
                    Verdict.MERGE,
                    False,
                    "structure",
                    f"inside the node, operators {shown} coincide once {r} reads as {p}",
                    p,
                    order,
                )
            )
            entry = _decision_json(p, r, 0.0, d)
            entry["evidence"] = {
                **_predicate_evidence(q),
                "operators": shown.split("; "),
                "within_node": True,
                "veto": veto,
            }
            report.predicate_decisions.append(entry)
            if not vetoed:
                fd = _apply_self_merge(fd, r, p, order, ts)
                report.merged_predicates += 1
                done += 1
        if config is not None and config.structural_operators:
            busy = set(props) | {p for p, _, _ in props.values()}
            if done:  # the node's words change with every merge
                vocab = _vocab(fd.domain, corpus=told_apart, thesaurus=thesaurus)
            fd, named = _merge_self_named(fd, ts, report, config, busy, vocab)
            done += named
        fd = _merge_equal_operators(fd, report, thesaurus, told_apart)
        if not done:
            break
    return fd


def _merge_self_named(
    fd: FusedDomain,
    ts: TypeSystem,
    report: NodeReport,
    config: FusionConfig,
    busy: set[str],
    vocab: frozenset[str],
) -> tuple[FusedDomain, int]:
    """Merge inside the node what _self_named finds and the structural judge merges when
    asked by those names, at most one merge per predicate (none of `busy`): the node and
    how many merged."""
    roles = domain_roles(fd.domain, _skills(fd.meta))
    judge = StructuralJudge()
    done = 0
    for x, y, xsaid, ysaid in _self_named(fd, vocab, _names_opposed(config, vocab)):
        if x in busy or y in busy:  # busy holds every name merged away this round
            continue
        lp, rp = fd.domain.predicates[x], fd.domain.predicates[y]
        lk, rk = name_key(xsaid, vocab), name_key(ysaid, vocab)
        q = PredicateQuestion(
            lp,
            rp,
            lk,
            rk,
            roles[x],
            roles[y],
            frozenset(name_key(o, vocab) for o in roles[x].opposites),
            frozenset(name_key(o, vocab) for o in roles[y].opposites),
            type_orders(lp, rp, ts.compatible),
            0.0,
            fd.weight("p", x),
            fd.weight("p", y),
            *_words(config, xsaid, ysaid, vocab),
            strict_refinements=True,
            contrast=_contrast(config, lk, rk),
        )
        d = judge.judge_predicates(q)
        if not d.merge or d.order is None:
            continue
        keep, drop, order = (
            (y, x, inverse(d.order)) if fd.weight("p", y) > fd.weight("p", x) else (x, y, d.order)
        )
        # recorded as asked (x, y, d.order reading y as x), named after the one kept
        entry = _decision_json(
            x,
            y,
            0.0,
            replace(
                d,
                certain=False,
                judge="structure",
                reason=f"inside the node, named alike below ({xsaid} / {ysaid}): {d.reason}",
                name=keep,
            ),
        )
        entry["evidence"] = {**_predicate_evidence(q), "within_node": True, "veto": None}
        report.predicate_decisions.append(entry)
        fd = _apply_self_merge(fd, drop, keep, order, ts)
        report.merged_predicates += 1
        busy |= {x, y}
        done += 1
    return fd, done


def _merge_pred_info(a: PredicateInfo | None, b: PredicateInfo | None) -> PredicateInfo:
    sources = sorted({*(a.sources if a else []), *(b.sources if b else [])})
    votes: Counter[str] = Counter()
    for info in (a, b):
        if info and info.group:
            votes[info.group] += max(1, len(info.sources))
    return PredicateInfo(majority_group(votes), sources)
