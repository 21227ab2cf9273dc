"""Fusion quality on labelled sets: the shipped data/atomic, a generated held-out and tune set.

1. Shipped: data/atomic fused as `unidomain fuse` does, scored against the hand-checked truth
   in benchmarks/fusion_quality_shipped_truth.json (which original nodes are one concept).
2. Held-out: `unidomain.bench.fusion_sets.generate_heldout` atomizes 12 IPC and household
   domains that data/atomic does not use into per-demonstration atomic domains (renamed with
   a synonym list committed before any result, arguments permuted, operators split among
   demonstrations and duplicated across them) and writes the truth; each source is fused on
   its own. Sources are split by a fixed rule (sorted ids, even positions "tune", odd
   positions "holdout"): only the tune half may guide changes to the judge.
3. Extra tune (--extra-tune): `generate_extra_tune` atomizes the EXTRA_TUNE_SOURCES of
   quality.py (19 IPC, pddlgym, LLM+P, planetarium and formalizer domains in neither
   data/atomic nor the held-out set; four were added in session 5) the same way, reported
   per source and as a third half, "extra tune". The synonym list was written for the 12
   held-out sources, so many of their words have no alternatives and
   keep their names; arguments are still permuted, operators split and duplicated across
   demonstrations and spelling styles changed. --tune-only skips the holdout half entirely
   (use it while tuning: the holdout is then never fused).
4. Renamed tune (--renamed-tune): `generate_renamed_tune` atomizes the extra tune sources (and
   sliding tiles) again, renamed with a second synonym list written in session 8 for their words
   (RENAMED_TUNE_SYNONYMS), so that nearly every word may change as in the held-out set. It is
   the tune-side image of the holdout's difficulty, a fourth half, "renamed tune".
5. Structure tune (--structure-tune): `generate_structure_tune` atomizes six sources shaped like
   the held-out ones (paired variants of one action, many static relations, long parameter
   lists of one type, grounded names) that no other set uses, renamed with a third list written
   in session 13 before any run on them and the two lists above, a fifth half.

Precision and recall are pairwise over original nodes, per source and per half; argument
order errors count merged copies of one predicate whose arguments were lined up differently.
The generator's seed is printed with the results. --legacy also runs the first labelled set
(external domains split two operators at a time; --llm counts LLM judge calls there).

    python benchmarks/fusion_quality.py [--seed N] [--json] [--legacy]
        [--extra-tune] [--renamed-tune] [--structure-tune] [--tune-only] [--seeds 1,2,3]

--seeds prints every half for each seed, the means over the seeds of the pooled pairwise
scores, and the means of the per-source means (every source weighs the same: pooled pairs are
dominated by the sources with the most copies of one predicate, such as ipc-tidybot). The
split by source is fixed, so the same sources are held out at every seed; only the renaming
changes.
--given-predicates is a diagnostic, not a score: the same draws with every predicate kept as
its source writes it, so the operator errors left are the operator matching's own.
"""

from __future__ import annotations

import argparse
import itertools
import json
import random
import re
import sys
import tempfile
import time
from collections import defaultdict
from dataclasses import replace
from pathlib import Path
from typing import Any

from unidomain.domains.atomic import AtomicDomain, default_meta
from unidomain.domains.fused import FusedDomain
from unidomain.embeddings import Embedder, make_embedder
from unidomain.fusion.judges import CascadeJudge, LLMJudge, StructuralJudge
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import TreeConfig, fuse_tree
from unidomain.pddl.model import Atom, Domain, Literal, Operator, Predicate, Problem, TypedName
from unidomain.pddl.reader import parse_domain, parse_problem, read_text
from unidomain.planner import Limits, solve

DATA = (Path(__file__).resolve().parents[1] / ".." / "shared" / "data").resolve()
SOURCES = [
    (
        "llmp-blocksworld",
        "llm-plus-p/domains/blocksworld/domain.pddl",
        "llm-plus-p/domains/blocksworld/p0[1-3].pddl",
    ),
    (
        "llmp-grippers",
        "llm-plus-p/domains/grippers/domain.pddl",
        "llm-plus-p/domains/grippers/p0[1-3].pddl",
    ),
    (
        "llmp-manipulation",
        "llm-plus-p/domains/manipulation/domain.pddl",
        "llm-plus-p/domains/manipulation/p0[1-3].pddl",
    ),
    (
        "llmp-tyreworld",
        "llm-plus-p/domains/tyreworld/domain.pddl",
        "llm-plus-p/domains/tyreworld/p01.pddl",
    ),
    (
        "pddlgym-rearrangement",
        "pddlgym/pddlgym/pddl/rearrangement.pddl",
        "pddlgym/pddlgym/pddl/rearrangement/problem[0-2].pddl",
    ),
    (
        "pddlgym-baking",
        "pddlgym/pddlgym/pddl/baking.pddl",
        "pddlgym/pddlgym/pddl/baking/problem[0-2].pddl",
    ),
    (
        "pddlgym-doors",
        "pddlgym/pddlgym/pddl/doors.pddl",
        "pddlgym/pddlgym/pddl/doors/problem[0-2].pddl",
    ),
    (
        "vilain-cooking",
        "vilain-prodg/data/cooking/domain.pddl",
        "vilain-prodg/data/cooking/problems/problem[1-3].pddl",
    ),
]
HOUSEHOLD = "llm-world-models-household/results/household/model_blocksworld/corrected"

# Renaming styles of the benchmark. The synonyms are what a VLM plausibly writes; the judge's
# lexicon was written independently of this table (overlap is unavoidable for common words).
SYNONYMS = {
    "holding": ["grasping", "carrying", "holds"],
    "hand": ["gripper", "arm"],
    "empty": ["free"],
    "at": ["located_at", "location"],
    "clear": ["free_top"],
    "on": ["on_top_of"],
    "in": ["inside"],
    "open": ["opened"],
    "opened": ["open"],
    "closed": ["shut"],
    "clean": ["cleaned"],
    "dirty": ["soiled"],
    "pick": ["grab", "take"],
    "put": ["place"],
    "place": ["put"],
    "move": ["go"],
    "robot": ["bot"],
    "ontable": ["on_table"],
    "handempty": ["hand_empty", "arm_free"],
}


def _words(name: str) -> list[str]:
    return [w for w in re.split(r"[-_]", name) if w]


def restyle(name: str, rng: random.Random) -> str:
    """A realistic respelling: synonyms for some words, then one spelling style."""
    words = []
    for w in _words(name):
        if w in SYNONYMS and rng.random() < 0.5:
            words.extend(_words(rng.choice(SYNONYMS[w])))
        else:
            words.append(w)
    style = rng.choice(["snake", "kebab", "is", "keep", "concat" if len(words) <= 2 else "snake"])
    if style == "snake":
        return "_".join(words)
    if style == "kebab":
        return "-".join(words)
    if style == "is" and len(words) <= 2:
        return "is_" + "_".join(words)
    if style == "concat":
        return "".join(words)
    return name


def _household() -> tuple[Domain, list[Problem]] | None:
    folder = DATA / HOUSEHOLD
    if not folder.is_dir():
        return None
    actions = json.loads((folder / "pddl.json").read_text())
    preds = [
        line.split(":")[0].strip()
        for line in (folder / "predicates.txt").read_text().splitlines()
        if line.strip().startswith("(")
    ]
    parts = []
    for title, body in actions.items():
        text = body["preconditions"] + body["effects"]
        if "(or" in text or "forall" in text or "when" in text:
            continue  # outside our STRIPS subset
        name = "-".join(re.findall(r"[a-z]+", title.lower())[:4])
        params = " ".join(p.split(":")[0].strip() for p in body["parameters"])
        parts.append(
            f"(:action {name} :parameters ({params}) :precondition "
            f"{body['preconditions']} :effect {body['effects']})"
        )
    text = (
        "(define (domain household) (:requirements :strips :typing :negative-preconditions "
        ":equality) (:types householdObject furnitureAppliance smallReceptacle) "
        f"(:predicates {' '.join(preds)}) {' '.join(parts)})"
    )
    res = parse_domain(text, "household(pddl.json)")
    return (res.model, []) if isinstance(res.model, Domain) and res.ok else None


def load_sources(max_problems: int) -> list[tuple[str, Domain, list[Problem]]]:
    """The external domains that parse in our subset, with up to `max_problems` problems."""
    out = []
    for name, dpath, pglob in SOURCES:
        path = DATA / dpath
        if not path.is_file():
            continue
        res = parse_domain(read_text(path), str(path))
        if not isinstance(res.model, Domain) or not res.ok:
            print(f"skip {name}: {next(d for d in res.diagnostics if d.is_error)}")
            continue
        probs = []
        for p in sorted(DATA.glob(pglob))[:max_problems]:
            pres = parse_problem(read_text(p), str(p))
            if isinstance(pres.model, Problem) and pres.ok:
                probs.append(pres.model)
        out.append((name, res.model, probs))
    hh = _household()
    if hh is not None:
        out.append(("guan-household", hh[0], hh[1]))
    return out


def split(
    name: str, dom: Domain, seed: int
) -> tuple[list[AtomicDomain], dict[str, tuple[str, str]]]:
    """Atomic domains of one source and the truth: source ref -> (kind, original name)."""
    rng = random.Random(f"{seed}:{name}")
    ops = sorted(dom.operators)
    truth: dict[str, tuple[str, str]] = {}
    atomics = []
    groups = [
        [ops[k], ops[(k + 1) % len(ops)]] if len(ops) > 1 else [ops[k]] for k in range(len(ops))
    ]
    for k, group in enumerate(groups):
        aid = f"{name}-{k:02d}"
        used = sorted(
            {
                lit.predicate
                for o in group
                for lit in dom.operators[o].literals()
                if lit.predicate != "="
            }
        )
        pmap = {p: restyle(p, rng) for p in used}
        # Distinct originals must stay distinct inside one atomic domain.
        if len(set(pmap.values())) < len(pmap):
            pmap = {p: p for p in used}
        preds = {pmap[p]: Predicate(pmap[p], dom.predicates[p].params) for p in used}
        new_ops = {}
        for o in group:
            op = dom.operators[o]
            vmap = {p.name: f"?{restyle(p.name[1:], rng)}{k}" for p in op.parameters}
            oname = restyle(o, rng)
            lits = [
                (
                    Literal(
                        Atom(
                            pmap.get(lit.predicate, lit.predicate),
                            tuple(vmap.get(a, a) for a in lit.args),
                        ),
                        lit.positive,
                    )
                )
                for lit in op.literals()
            ]
            pre = frozenset(lits[: len(op.precondition)])
            eff = frozenset(lits[len(op.precondition) :])
            cost = op.cost
            if isinstance(cost, Atom):
                cost = Atom(cost.predicate, tuple(vmap.get(a, a) for a in cost.args))
            new_ops[oname] = Operator(
                oname, tuple(TypedName(vmap[p.name], p.type) for p in op.parameters), pre, eff, cost
            )
            truth[f"{aid}/{oname}"] = ("o", o)
        for p in used:
            truth[f"{aid}/{pmap[p]}"] = ("p", p)
        adom = Domain(
            aid,
            dom.requirements,
            dict(dom.types),
            dict(dom.constants),
            preds,
            dict(dom.functions),
            new_ops,
        )
        atomics.append(
            AtomicDomain(
                aid,
                Path(aid),
                adom,
                default_meta(aid, adom),
                "",
                [],
                f"{seed}:{aid}:{sorted(pmap.items())}",
            )
        )
    return atomics, truth


def pair_scores(
    root: FusedDomain, truth: dict[str, tuple[str, str]], kind: str
) -> tuple[int, int, int]:
    """(true positive, predicted, actual) merged pairs of original nodes of one kind."""
    table = root.meta.predicates if kind == "p" else root.meta.operators
    predicted = set()
    for info in table.values():
        srcs = sorted(s for s in info.sources if truth.get(s, ("", ""))[0] == kind)
        predicted.update(itertools.combinations(srcs, 2))
    by_orig: dict[tuple[str, str], list[str]] = defaultdict(list)
    for src, (k, orig) in truth.items():
        if k == kind:
            by_orig[(src.split("/", 1)[0].rsplit("-", 1)[0], orig)].append(src)
    actual = {pair for srcs in by_orig.values() for pair in itertools.combinations(sorted(srcs), 2)}
    return len(predicted & actual), len(predicted), len(actual)


def translate(
    problem: Problem,
    _name: str,
    root: FusedDomain,
    atomics: list[AtomicDomain],
    truth: dict[str, tuple[str, str]],
) -> Problem:
    """The original problem in the fused vocabulary: every fused variant of each predicate."""
    variants: dict[str, set[tuple[str, tuple[int, ...]]]] = defaultdict(set)
    for a in atomics:
        for pname in a.domain.predicates:
            orig = truth[f"{a.id}/{pname}"][1]
            r = root.renames[a.id][pname]
            variants[orig].add((r.name, r.order))

    def atoms(atom: Atom) -> list[Atom]:
        return [
            Atom(n, tuple(atom.args[i] for i in order))
            for n, order in sorted(variants.get(atom.predicate, set()))
        ] or [atom]

    # Facts of predicates no operator mentions are in no atomic domain: irrelevant, dropped.
    init = frozenset(x for a in problem.init if a.predicate in variants for x in atoms(a))
    goal = frozenset(Literal(x, lit.positive) for lit in problem.goal for x in atoms(lit.atom))
    return replace(problem, domain_name=root.domain.name, init=init, goal=goal)


def run(
    judge: Any,
    embedder: Embedder,
    sources: list[tuple[str, Domain, list[Problem]]],
    seed: int,
    solve_problems: bool,
) -> dict[str, Any]:
    """Fuse every source with `judge`; precision/recall and problem outcomes per source."""
    rows = []
    totals = defaultdict(int)
    for name, dom, probs in sources:
        atomics, truth = split(name, dom, seed)
        with tempfile.TemporaryDirectory() as tmp:
            cfg = TreeConfig(
                FusionConfig(),
                judge=getattr(judge, "name", "?"),
                embedder=embedder.model_id,
                smoke_test=False,
                name=name,
            )
            res = fuse_tree(atomics, Path(tmp), judge, embedder, cfg)
            candidates = sum(n["report"].get("candidate_pairs", 0) for n in res.tree["nodes"])
        root = res.root
        row: dict[str, Any] = {
            "source": name,
            "atomic": len(atomics),
            "predicates": f"{len(dom.predicates)}->{len(root.domain.predicates)}",
            "operators": f"{len(dom.operators)}->{len(root.domain.operators)}",
        }
        for kind in ("p", "o"):
            tp, pred, act = pair_scores(root, truth, kind)
            totals[f"{kind}_tp"] += tp
            totals[f"{kind}_pred"] += pred
            totals[f"{kind}_act"] += act
            row[f"{kind}_precision"] = round(tp / pred, 3) if pred else 1.0
            row[f"{kind}_recall"] = round(tp / act, 3) if act else 1.0
        row["candidate_pairs"] = candidates
        same = solved = counted = 0
        if solve_problems:
            for prob in probs:
                ref = solve(dom, prob, "astar-lmcut", Limits(60, 2048))
                if not ref.status.solved:
                    continue  # e.g. tyreworld uses undeclared constants: FD rejects the original
                counted += 1
                got = solve(
                    root.domain,
                    translate(prob, name, root, atomics, truth),
                    "astar-lmcut",
                    Limits(60, 2048),
                )
                solved += got.status.solved
                same += got.status.solved and ref.status.solved and got.cost == ref.cost
        row["problems"] = f"{same}/{counted} same optimal cost ({solved} solved)"
        totals["problems"] += counted
        totals["same_cost"] += same
        rows.append(row)
    summary = {
        "predicate_precision": round(totals["p_tp"] / max(1, totals["p_pred"]), 4),
        "predicate_recall": round(totals["p_tp"] / max(1, totals["p_act"]), 4),
        "operator_precision": round(totals["o_tp"] / max(1, totals["o_pred"]), 4),
        "operator_recall": round(totals["o_tp"] / max(1, totals["o_act"]), 4),
        "problems_same_optimal_cost": f"{totals['same_cost']}/{totals['problems']}",
    }
    return {"rows": rows, "summary": summary}


def _truth_script(sources: list[tuple[str, Domain, list[Problem]]], seed: int) -> Any:
    """Fake-server rules: 'merge' for pairs of renamings of one original node, else 'no'."""
    from unidomain.testing.scripted import Script

    script = Script()
    for name, dom, _ in sources:
        _, truth = split(name, dom, seed)
        by_orig: dict[tuple[str, str], set[str]] = defaultdict(set)
        for src, (kind, orig) in truth.items():
            by_orig[(kind, orig)].add(src.split("/", 1)[1].lower())
            by_orig[(kind, orig)].add(orig.lower())  # the name this oracle gives merged nodes
        for (kind, orig), names in sorted(by_orig.items()):
            alts = "|".join(sorted(re.escape(n) for n in names))
            head = (
                "First predicate \\(model A\\): \\("
                if kind == "p"
                else "Action from model A:\\s*\\(:action "
            )
            nxt = (
                "Second predicate \\(model B\\): \\("
                if kind == "p"
                else "Action from model B:\\s*\\(:action "
            )
            answer = json.dumps({"merge": True, "name": orig, "comment": "same node"})
            script.add(
                answer, match=f"(?s){head}({alts})[ )\\n].*{nxt}({alts})[ )\\n]", repeat_last=True
            )
    script.add(json.dumps({"merge": False, "name": "", "comment": "different"}), repeat_last=True)
    return script


SHIPPED_TRUTH = Path(__file__).resolve().with_name("fusion_quality_shipped_truth.json")
SHIPPED = Path(__file__).resolve().parents[1] / "data" / "atomic"


def _pairs(groups: list[list[str]]) -> set[tuple[str, str]]:
    return {pair for g in groups for pair in itertools.combinations(sorted(set(g)), 2)}


def _prf(predicted: set[tuple[str, str]], actual: set[tuple[str, str]]) -> dict[str, Any]:
    tp = len(predicted & actual)
    return {
        "precision": round(tp / len(predicted), 4) if predicted else 1.0,
        "recall": round(tp / len(actual), 4) if actual else 1.0,
        "tp": tp,
        "predicted": len(predicted),
        "actual": len(actual),
    }


def _fused_groups(root: FusedDomain, kind: str, known: set[str]) -> list[list[str]]:
    table: dict[str, Any] = root.meta.predicates if kind == "p" else root.meta.operators
    return [[s.lower() for s in info.sources if s.lower() in known] for info in table.values()]


FUSION = FusionConfig()


def _fuse_folders(folders: list[Path], judge: Any, embedder: Embedder, name: str) -> Any:
    from unidomain.domains.atomic import load_all

    atomics = load_all([str(f) for f in folders])
    with tempfile.TemporaryDirectory() as tmp:
        cfg = TreeConfig(
            FUSION,
            judge=getattr(judge, "name", "?"),
            embedder=embedder.model_id,
            smoke_test=False,
            name=name,
        )
        return fuse_tree(atomics, Path(tmp), judge, embedder, cfg)


def shipped_set(judge: Any, embedder: Embedder) -> dict[str, Any]:
    """data/atomic fused as shipped, scored against the hand-checked truth file."""
    truth = json.loads(SHIPPED_TRUTH.read_text())
    res = _fuse_folders(sorted(SHIPPED.iterdir()), judge, embedder, "meta")
    row: dict[str, Any] = {"source": "data/atomic (kitchen/desktop/blocks household set)"}
    for kind, key in (("p", "predicates"), ("o", "operators")):
        groups = [[s.lower() for s in g] for g in truth[key].values()]
        known = {s for g in groups for s in g}
        row[key] = _prf(_pairs(_fused_groups(res.root, kind, known)), _pairs(groups))
    return row


def _order_errors(root: FusedDomain, nodes: dict[str, Any]) -> int:
    """Merged pairs of one original predicate whose arguments were lined up wrongly
    (`nodes`: the predicates' truth, by lowercase reference)."""
    seen: dict[tuple[str, str], set[tuple[int, ...]]] = defaultdict(set)
    for leaf, table in root.renames.items():
        for gen, ren in table.items():
            node = nodes.get(f"{leaf}/{gen}".lower())
            if node is None:
                continue
            composed = tuple(node["order"][i] for i in ren.order)
            seen[(ren.name, node["original"])].add(composed)
    return sum(len(v) - 1 for v in seen.values())


def heldout_set(
    judge: Any,
    embedder: Embedder,
    seed: int,
    keep: Path | None = None,
    extra: bool = False,
    tune_only: bool = False,
    renamed: bool = False,
    given_predicates: bool = False,
    structure: bool = False,
) -> dict[str, Any]:
    """The generated held-out set (and the extra and renamed tune sets): per source and per
    half, P and R. `given_predicates`: the same draws with the predicates as the sources write
    them (see `quality.atomize`)."""
    from unidomain.bench.fusion_sets import (
        EXTRA_TUNE,
        HELDOUT_SOURCES,
        RENAMED_TUNE,
        STRUCTURE_TUNE,
        TUNE,
        generate_extra_tune,
        generate_heldout,
        generate_renamed_tune,
        generate_structure_tune,
        half_of,
    )

    chosen = [s for s, _ in HELDOUT_SOURCES if not tune_only or half_of(s) == TUNE]
    with tempfile.TemporaryDirectory() as tmp:
        out = keep or Path(tmp)
        truth = generate_heldout(DATA, out / "heldout", seed, chosen, given_predicates)
        rows, totals = _score_set(truth, out / "heldout", judge, embedder)
        halves = [TUNE] if tune_only else [TUNE, "holdout"]
        more = [
            (extra, generate_extra_tune, "extra", EXTRA_TUNE),
            (renamed, generate_renamed_tune, "renamed", RENAMED_TUNE),
            (structure, generate_structure_tune, "structure", STRUCTURE_TUNE),
        ]
        for wanted, generate, folder, half in more:
            if wanted:
                xtruth = generate(DATA, out / folder, seed, None, given_predicates)
                xrows, xtotals = _score_set(xtruth, out / folder, judge, embedder)
                rows += xrows
                totals.update(xtotals)
                halves.append(half)
    scored = {
        half: {
            key: _prf(totals[f"{half}:{key}"]["pred"], totals[f"{half}:{key}"]["act"])
            for key in ("predicates", "operators")
        }
        for half in halves
    }
    for half in halves:
        scored[half]["operators_by_shape"] = _by_shape(totals[f"{half}:operators"])
    return {"seed": seed, "split_rule": truth["split_rule"], "rows": rows, "halves": scored}


def _score_set(
    truth: dict[str, Any], out: Path, judge: Any, embedder: Embedder
) -> tuple[list[dict[str, Any]], dict[str, dict[str, set[tuple[str, str]]]]]:
    """Fuse each source of a generated set on its own; rows and pooled pairs per half."""
    from fusion_symmetry import lookalike_operators
    from unidomain.bench.fusion_sets import load_source, truth_by_kind

    nodes = truth_by_kind(truth)
    rows = []
    totals: dict[str, dict[str, set[tuple[str, str]]]] = defaultdict(lambda: defaultdict(set))
    for source, info in truth["sources"].items():
        folders = [out / source / aid for aid in info["atomic_domains"]]
        res = _fuse_folders(folders, judge, embedder, source.replace(".", "-"))
        row: dict[str, Any] = {"source": source, "half": info["half"]}
        for kind, key in (("p", "predicates"), ("o", "operators")):
            by_orig: dict[str, list[str]] = defaultdict(list)
            for ref, node in nodes[kind].items():
                if node["source"] == source:
                    by_orig[node["original"]].append(ref)
            known = {r for g in by_orig.values() for r in g}
            pred = _pairs(_fused_groups(res.root, kind, known))
            act = _pairs(list(by_orig.values()))
            row[key] = _prf(pred, act)
            # the wrong merges, by the sources' own names (what to read in tree.json)
            row[f"{key}_wrong"] = sorted(
                f"{nodes[kind][a]['original']} = {nodes[kind][b]['original']} ({a} + {b})"
                for a, b in pred - act
            )
            totals[f"{info['half']}:{key}"]["pred"] |= pred
            totals[f"{info['half']}:{key}"]["act"] |= act
            if kind == "o":
                # the breakdown by shape: pairs of operators with a look-alike in their source
                looks = lookalike_operators(load_source(DATA, info["origin"]))
                alike = {pr for pr in act if nodes["o"][pr[0]]["original"] in looks}
                totals[f"{info['half']}:{key}"]["act_lookalike"] |= alike
        row["argument_order_errors"] = _order_errors(res.root, nodes["p"])
        row["nodes"] = f"{info['predicates']} predicates, {info['operators']} operators"
        rows.append(row)
    return rows, totals


def _by_shape(total: dict[str, set[tuple[str, str]]]) -> dict[str, dict[str, Any]]:
    """Operator recall apart for pairs whose operator has a look-alike in its source domain
    (`fusion_symmetry.lookalike_operators`: structure cannot tell them apart once predicate names
    say nothing) and for the rest: where the misses are, not another target."""
    act, alike = total["act"], total["act_lookalike"]
    out = {}
    for part, pairs in (("unique shape", act - alike), ("look-alike", alike)):
        score = _prf(total["pred"] & pairs, pairs)  # precision means nothing on a part
        out[part] = {k: score[k] for k in ("recall", "tp", "actual")}
    return out


def _shape_line(shape: dict[str, dict[str, Any]]) -> str:
    """`_by_shape` as one line: recall and counts per part."""
    return "; ".join(
        f"{part} {v['recall']:.3f} ({v['tp']}/{v['actual']})" for part, v in shape.items()
    )


def _short(score: dict[str, Any]) -> str:
    counts = f"{score['tp']}/{score['predicted']}/{score['actual']}"
    return f"P {score['precision']:.3f} R {score['recall']:.3f} ({counts})"


def main() -> int:
    """Run the benchmark and print the tables."""
    from unidomain.bench.fusion_sets import DEFAULT_SEED

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--legacy", action="store_true", help="also run the first labelled set")
    ap.add_argument("--llm", action="store_true", help="legacy set: count LLM judge calls")
    ap.add_argument("--problems", type=int, default=3, help="legacy set: problems per source")
    ap.add_argument("--embedder", default="auto")
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED, help="held-out generator seed")
    ap.add_argument("--keep", type=Path, help="write the held-out set into this folder")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument(
        "--extra-tune", action="store_true", help="also score the extra tune set (third half)"
    )
    ap.add_argument(
        "--renamed-tune",
        action="store_true",
        help="also score the renamed tune set (the extra tune sources with every word renamable)",
    )
    ap.add_argument(
        "--structure-tune",
        action="store_true",
        help="also score the structure tune set (sources shaped like the held-out ones)",
    )
    ap.add_argument(
        "--tune-only",
        action="store_true",
        help="fuse only the tune half of the held-out set (and the extra tune set if asked)",
    )
    ap.add_argument(
        "--given-predicates",
        action="store_true",
        help="generated sets with every predicate as its source writes it (names and argument "
        "orders; operators still renamed): the operator errors predicate matching does not "
        "explain",
    )
    ap.add_argument(
        "--seeds",
        help="comma-separated generator seeds: one line per seed and half, then the means "
        "(replaces the per-source table)",
    )
    args = ap.parse_args()
    emb = make_embedder(args.embedder)
    if args.seeds:
        return over_seeds(args, emb)
    t0 = time.perf_counter()
    shipped = shipped_set(StructuralJudge(), emb)
    held = (
        heldout_set(
            StructuralJudge(),
            emb,
            args.seed,
            args.keep,
            args.extra_tune,
            args.tune_only,
            args.renamed_tune,
            args.given_predicates,
            args.structure_tune,
        )
        if DATA.is_dir()
        else None
    )
    if args.json:
        print(
            json.dumps(
                {
                    "embedder": emb.model_id,
                    "fusion": FUSION.to_json(),
                    "shipped": shipped,
                    "heldout": held,
                }
            )
        )
    else:
        print(
            f"structural judge, no LLM ({emb.model_id}), {FUSION.to_json()}, "
            f"{time.perf_counter() - t0:.1f} s"
        )
        print(f"shipped set, {shipped['source']}:")
        print(
            f"  predicates {_short(shipped['predicates'])}; "
            f"operators {_short(shipped['operators'])}"
        )
        if held is None:
            print(f"{DATA} not found: no held-out set")
        else:
            print(f"held-out set (generator seed {held['seed']}; {held['split_rule']}):")
            for row in held["rows"]:
                print(
                    f"  {row['half']:<12} {row['source']:<21} "
                    f"predicates {_short(row['predicates'])}"
                    f"; operators {_short(row['operators'])}; order errors "
                    f"{row['argument_order_errors']}"
                )
            for half, score in held["halves"].items():
                label = "never tuned on" if half == "holdout" else "tuned on"
                print(
                    f"  {half} half ({label}): predicates {_short(score['predicates'])}; "
                    f"operators {_short(score['operators'])}"
                )
                print(f"    operator recall by shape: {_shape_line(score['operators_by_shape'])}")
    if args.legacy:
        legacy(args, emb)
    return 0


def over_seeds(args: argparse.Namespace, emb: Embedder) -> int:
    """The held-out (and extra tune) halves for several generator seeds, and their means."""
    seeds = [int(x) for x in args.seeds.split(",") if x.strip()]
    if not DATA.is_dir():
        print(f"{DATA} not found: no held-out set")
        return 1
    print(f"structural judge, no LLM ({emb.model_id}), {FUSION.to_json()}, seeds {seeds}")
    sums: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    macro: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    shapes: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    for seed in seeds:
        held = heldout_set(
            StructuralJudge(),
            emb,
            seed,
            None,
            args.extra_tune,
            args.tune_only,
            args.renamed_tune,
            args.given_predicates,
            args.structure_tune,
        )
        for half, score in held["halves"].items():
            print(
                f"  seed {seed:>3} {half:<10} predicates {_short(score['predicates'])}; "
                f"operators {_short(score['operators'])}"
            )
            shape = score["operators_by_shape"]
            print(f"  seed {seed:>3} {half:<10} operator recall by shape: {_shape_line(shape)}")
            for key in ("predicates", "operators"):
                sums[half][f"{key} P"].append(score[key]["precision"])
                sums[half][f"{key} R"].append(score[key]["recall"])
            for part, v in shape.items():
                if v["actual"]:
                    shapes[half][part].append(v["recall"])
        for half, cols in _per_source_means(held["rows"]).items():
            for k, v in cols.items():
                macro[half][k].append(v)
    for half, cols in sums.items():
        means = ", ".join(f"{k} {sum(v) / len(v):.3f}" for k, v in cols.items())
        print(f"  mean over {len(seeds)} seeds, {half}: {means}")
    for half, cols in macro.items():
        means = ", ".join(f"{k} {sum(v) / len(v):.3f}" for k, v in cols.items())
        print(f"  mean over {len(seeds)} seeds of the per-source means, {half}: {means}")
    for half, cols in shapes.items():
        means = ", ".join(f"{k} {sum(v) / len(v):.3f} ({len(v)} seeds)" for k, v in cols.items())
        print(f"  mean operator recall by shape, {half}: {means}")
    return 0


def _per_source_means(rows: list[dict[str, Any]]) -> dict[str, dict[str, float]]:
    """Per half, the mean over its sources of each source's P and R (every source weighs
    the same, however many pairs it has; a source without pairs of a kind is left out)."""
    out: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    for row in rows:
        for key in ("predicates", "operators"):
            score = row[key]
            if score["actual"] or score["predicted"]:
                out[row["half"]][f"{key} P"].append(score["precision"])
                out[row["half"]][f"{key} R"].append(score["recall"])
    return {h: {k: sum(v) / len(v) for k, v in cols.items()} for h, cols in out.items()}


def legacy(args: argparse.Namespace, emb: Embedder) -> None:
    """The first labelled set (external domains split two operators at a time)."""
    if not DATA.is_dir():
        print(f"{DATA} not found: nothing to measure")
        return
    sources = load_sources(args.problems)
    t0 = time.perf_counter()
    result = run(StructuralJudge(), emb, sources, 0, True)
    print(
        f"legacy labelled set, structural judge ({emb.model_id}), {time.perf_counter() - t0:.1f} s"
    )
    for row in result["rows"]:
        print("  " + json.dumps(row))
    print("summary:", json.dumps(result["summary"]))
    if args.llm:
        from unidomain.testing.fakeserver import client_for, fake_openai_server

        for label, make in (
            ("structural first, LLM for the uncertain", "cascade"),
            ("LLM for every candidate pair", "llm-only"),
        ):
            with (
                fake_openai_server(_truth_script(sources, 0)) as server,
                tempfile.TemporaryDirectory() as cache,
            ):
                client = client_for(server, Path(cache))
                llm = LLMJudge(client)
                judge = CascadeJudge(StructuralJudge(), llm) if make == "cascade" else llm
                res = run(judge, emb, sources, 0, False)
                client.close()
                print(
                    f"{label}: {llm.stats.llm_calls} LLM calls "
                    f"({len(server.chat_requests)} requests seen by the fake server), "
                    f"questions: {llm.stats.predicate_questions} predicate / "
                    f"{llm.stats.operator_questions} operator; "
                    f"candidate pairs above tau: "
                    f"{sum(r['candidate_pairs'] for r in res['rows'])}"
                )
                print("  summary:", json.dumps(res["summary"]))


if __name__ == "__main__":
    sys.exit(main())
