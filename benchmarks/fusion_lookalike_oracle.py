"""Structural mode with and without `--judge llm`, the model an oracle: what asking can recover.

Each source of a generated quality set (src/unidomain/fusion/quality.py) is fused twice in
structural mode: by the structural judge alone, and by the `--judge llm` cascade against the
fake OpenAI-compatible server, whose scripted model answers every `fusion_judge` prompt (single,
batched, look-alike) from the generator's truth, with chatter and a fenced JSON like a real
model. The model is always right, so the second column is an upper bound on what the cascade's
questions (mixed evidence, and look-alike operators the names leave open) can recover, and
what it costs in calls; it says nothing about how well a real model answers.

The held-out half prints pooled numbers only (no per-source rows): it is not for tuning.

    python benchmarks/fusion_lookalike_oracle.py [--half tune|extra|renamed|holdout] [--seeds 1,2]
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import tempfile
from collections import defaultdict
from pathlib import Path
from typing import Any

import fusion_quality as fq
from fusion_llm_calls import TruthModel
from unidomain.fusion.embeddings import Embedder, make_embedder
from unidomain.fusion.judges import BATCH_SIZE, CascadeJudge, LLMJudge, StructuralJudge
from unidomain.fusion.merge import FusionConfig
from unidomain.testing.fakeserver import client_for, fake_openai_server
from unidomain.testing.scripted import Reply

KINDS = (("p", "predicates"), ("o", "operators"))
_PRED = re.compile(
    r"[Ff]irst predicate \(model A\): \((\S+?)([ )][^\n]*)\n.*?"
    r"[Ss]econd predicate \(model B\): \((\S+?)([ )][^\n]*)",
    re.S,
)
_VAR = re.compile(r"\?[\w-]+")


class OracleModel(TruthModel):
    """The scripted judge of fusion_llm_calls, answering from one generated source's truth: two
    names are one when every node so named in the source is one original node."""

    def __init__(self, nodes: dict[str, dict[str, Any]], source: str) -> None:
        super().__init__({"predicates": {}, "operators": {}})
        seen: dict[tuple[str, str], set[str]] = defaultdict(set)
        for kind, table in nodes.items():
            for ref, node in table.items():
                if node["source"] == source:
                    seen[(kind, ref.split("/", 1)[1].lower())].add(node["original"])
        # a name two originals share is one of neither: never merged by the oracle
        self.group = {k: next(iter(v)) if len(v) == 1 else f"?{k}" for k, v in seen.items()}

    def next_reply(self, stage: str | None, text: str) -> Reply | None:
        """As the truth model, and for predicates also the argument order, read off the
        variable names (the generator permutes arguments and keeps their names)."""
        if "predicate (model A)" not in text:
            return super().next_reply(stage, text)
        found = _PRED.findall(text)
        rows = [
            {"pair": i + 1, **self._predicate(a, pa, b, pb)}
            for i, (a, pa, b, pb) in enumerate(found)
        ]
        body: Any = rows if "Pair 1\n" in text else (rows[0] if rows else {"merge": False})
        return Reply.answer(f"My reading:\n\n```json\n{json.dumps(body, indent=1)}\n```")

    def _predicate(self, left: str, lparams: str, right: str, rparams: str) -> dict[str, Any]:
        answer = self._answer("p", left, right)
        lvars, rvars = _VAR.findall(lparams), _VAR.findall(rparams)
        if answer["merge"] and sorted(lvars) == sorted(rvars) and len(set(lvars)) == len(lvars):
            answer["argument_order"] = [rvars.index(v) for v in lvars]
        return answer


def _judges(client: Any) -> tuple[CascadeJudge, LLMJudge]:
    llm = LLMJudge(client, batch_size=BATCH_SIZE)
    return CascadeJudge(StructuralJudge(), llm, mixed_only=True), llm


def _score(res: Any, nodes: dict[str, dict[str, Any]], source: str) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for kind, key in KINDS:
        by_orig: dict[str, list[str]] = defaultdict(list)
        for ref, node in nodes[kind].items():
            if node["source"] == source:
                by_orig[node["original"]].append(ref)
        known = {r for g in by_orig.values() for r in g}
        out[key] = (
            fq._pairs(fq._fused_groups(res.root, kind, known)),
            fq._pairs(list(by_orig.values())),
        )
    return out


def measure(half: str, seeds: list[int], emb: Embedder) -> dict[str, Any]:
    """Per source and pooled: P/R of both judges, LLM calls and look-alike pairs asked."""
    from unidomain.bench.fusion_sets import (
        HELDOUT_SOURCES,
        generate_extra_tune,
        generate_heldout,
        generate_renamed_tune,
        half_of,
        truth_by_kind,
    )

    fq.FUSION = FusionConfig(structural_operators=True)
    pooled: dict[str, dict[str, set[tuple[str, str]]]] = defaultdict(lambda: defaultdict(set))
    rows: list[dict[str, Any]] = []
    calls = lookalikes = merges = 0
    for seed in seeds:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "set"
            if half == "extra":
                truth = generate_extra_tune(fq.DATA, out, seed)
            elif half == "renamed":
                truth = generate_renamed_tune(fq.DATA, out, seed)
            else:
                chosen = [s for s, _ in HELDOUT_SOURCES if half_of(s) == half]
                truth = generate_heldout(fq.DATA, out, seed, chosen)
            nodes = truth_by_kind(truth)
            for source, info in truth["sources"].items():
                folders = [out / source / aid for aid in info["atomic_domains"]]
                name = source.replace(".", "-")
                alone = fq._fuse_folders(folders, StructuralJudge(), emb, name)
                with fake_openai_server(OracleModel(nodes, source)) as server:
                    client = client_for(server, Path(tmp) / "cache" / source)
                    judge, llm = _judges(client)
                    asked = fq._fuse_folders(folders, judge, emb, name)
                    client.close()
                calls += llm.stats.llm_calls
                lookalikes += judge.counts()["lookalikes_asked"]
                merges += asked.summary["predicate_merges"] + asked.summary["operator_merges"]
                row: dict[str, Any] = {"seed": seed, "source": source}
                for label, res in (("structural", alone), ("oracle", asked)):
                    for key, (pred, act) in _score(res, nodes, source).items():
                        pooled[f"{label}:{key}"]["pred"] |= {(source, seed, *p) for p in pred}
                        pooled[f"{label}:{key}"]["act"] |= {(source, seed, *p) for p in act}
                        row[f"{label}:{key}"] = fq._prf(pred, act)
                row["llm_calls"] = llm.stats.llm_calls
                row["lookalikes_asked"] = judge.counts()["lookalikes_asked"]
                rows.append(row)
    totals = {k: fq._prf(v["pred"], v["act"]) for k, v in pooled.items()}
    return {
        "half": half,
        "seeds": seeds,
        "embedder": emb.model_id,
        "rows": rows if half != "holdout" else [],
        "pooled": totals,
        "llm_calls": calls,
        "lookalikes_asked": lookalikes,
        "merges": merges,
        "calls_per_merge": round(calls / max(1, merges), 3),
    }


def _cell(score: dict[str, Any]) -> str:
    return f"{score['precision']:.3f}/{score['recall']:.3f}"


def main() -> int:
    """Run both judges over the chosen half and print them side by side."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--half", choices=("tune", "extra", "renamed", "holdout"), default="tune")
    ap.add_argument("--seeds", default="1,2", help="generator seeds, comma-separated")
    ap.add_argument("--embedder", default="auto")
    args = ap.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    out = measure(args.half, seeds, make_embedder(args.embedder))
    print(f"half {out['half']}, seeds {seeds}, embedder {out['embedder']}, structural mode")
    print(
        f"{'':<34}{'pred P/R structural':>22}{'oracle':>14}{'op P/R structural':>20}{'oracle':>14}"
    )
    for row in out["rows"]:
        cells = "".join(
            f"{_cell(row[f'{label}:{key}']):>{w}}"
            for key, (w1, w2) in (("predicates", (22, 14)), ("operators", (20, 14)))
            for label, w in (("structural", w1), ("oracle", w2))
        )
        print(f"  seed {row['seed']:<3} {row['source']:<25}{cells}  calls {row['llm_calls']}")
    p = out["pooled"]
    print(
        f"pooled{'':<28}{_cell(p['structural:predicates']):>22}{_cell(p['oracle:predicates']):>14}"
        f"{_cell(p['structural:operators']):>20}{_cell(p['oracle:operators']):>14}"
    )
    print(
        f"LLM calls {out['llm_calls']} ({out['calls_per_merge']} per merge, "
        f"{out['merges']} merges), look-alike pairs asked {out['lookalikes_asked']}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
