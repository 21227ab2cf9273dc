"""LLM judge calls per merge on the shipped set: the old cascade against mixed-only + batching.

data/atomic is fused as `unidomain fuse --judge llm` does, against the fake OpenAI-compatible
server. The scripted judge answers like a model: a sentence of chatter, then the JSON in a
fence (an object for one pair, a bare list keyed by "pair" for a batch), saying "merge" exactly
for the pairs the hand-checked truth (benchmarks/fusion_quality_shipped_truth.json) puts in one
group. Three judges, side by side:

  old cascade     every pair the structural judge is not certain of, one call per pair
  mixed only      only uncertain pairs with evidence for and against, one call per pair
  mixed+batched   the `--judge llm` cascade: mixed only, up to BATCH_SIZE pairs per call

"calls" are judge calls (a batch is one); "requests" are what the server saw (repair turns
included); calls per merge divide calls by all merges of the tree (predicates and operators).

    python benchmarks/fusion_llm_calls.py [--embedder auto] [--json]
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import tempfile
from pathlib import Path
from typing import Any

from fusion_quality import SHIPPED, SHIPPED_TRUTH, _fused_groups, _pairs, _prf
from unidomain.domains.atomic import load_all
from unidomain.embeddings import Embedder, make_embedder
from unidomain.fusion.judges import BATCH_SIZE, CascadeJudge, LLMJudge, StructuralJudge
from unidomain.fusion.report import FusionConfig
from unidomain.fusion.tree import TreeConfig, fuse_tree
from unidomain.testing.fakeserver import client_for, fake_openai_server
from unidomain.testing.scripted import Reply, Script

_SINGLE = {
    "p": re.compile(
        r"First predicate \(model A\): \((\S+?)[ )].*?Second predicate \(model B\): \((\S+?)[ )]",
        re.S,
    ),
    "o": re.compile(
        r"Action from model A:\s*\(:action (\S+).*?Action from model B:\s*\(:action (\S+)", re.S
    ),
}
_BATCH = {
    "p": re.compile(
        r"Pair (\d+)\n  first predicate \(model A\): \((\S+?)[ )].*?"
        r"second predicate \(model B\): \((\S+?)[ )]",
        re.S,
    ),
    "o": re.compile(
        r"Pair (\d+)\nAction from model A:\s*\(:action (\S+).*?"
        r"Action from model B:\s*\(:action (\S+)",
        re.S,
    ),
}


class TruthModel(Script):
    """A scripted judge that reads the pairs from the prompt and answers from the truth file."""

    def __init__(self, truth: dict[str, Any]) -> None:
        super().__init__()
        self.group: dict[tuple[str, str], str] = {}
        for kind, key in (("p", "predicates"), ("o", "operators")):
            for name, sources in truth[key].items():
                for src in [*sources, name]:
                    self.group[(kind, src.split("/")[-1].lower())] = name

    def _answer(self, kind: str, left: str, right: str) -> dict[str, Any]:
        gl, gr = self.group.get((kind, left.lower())), self.group.get((kind, right.lower()))
        if gl is not None and gl == gr:
            return {"merge": True, "name": gl, "comment": f"{left} and {right} are one concept"}
        return {"merge": False, "name": "", "comment": f"{left} is not {right}"}

    def next_reply(self, stage: str | None, text: str) -> Reply | None:
        """One model-like answer to a single or a batched fusion_judge prompt."""
        del stage
        kind = "p" if "predicate (model A)" in text or "Second predicate" in text else "o"
        if "Pair 1\n" in text:
            body: Any = [
                {"pair": int(i), **self._answer(kind, a, b)}
                for i, a, b in _BATCH[kind].findall(text)
            ]
            intro = f"I looked at the {len(body)} pairs one at a time."
        else:
            m = _SINGLE[kind].search(text)
            body = self._answer(kind, m.group(1), m.group(2)) if m else {"merge": False}
            intro = "Here is my decision."
        return Reply.answer(f"{intro}\n\n```json\n{json.dumps(body, indent=1)}\n```\nDone.")


def _judges(client: Any) -> dict[str, tuple[CascadeJudge, LLMJudge]]:
    old, mixed, batched = (
        LLMJudge(client),
        LLMJudge(client),
        LLMJudge(client, batch_size=BATCH_SIZE),
    )
    return {
        "old cascade": (CascadeJudge(StructuralJudge(), old), old),
        "mixed only": (CascadeJudge(StructuralJudge(), mixed, mixed_only=True), mixed),
        "mixed+batched": (CascadeJudge(StructuralJudge(), batched, mixed_only=True), batched),
    }


def measure(emb: Embedder) -> dict[str, Any]:
    """Calls, requests, merges, routing counts and quality for each judge on the shipped set."""
    truth = json.loads(SHIPPED_TRUTH.read_text())
    atomics = load_all([str(f) for f in sorted(SHIPPED.iterdir())])
    rows: dict[str, Any] = {}
    for label in ("old cascade", "mixed only", "mixed+batched"):
        with (
            fake_openai_server(TruthModel(truth)) as server,
            tempfile.TemporaryDirectory() as tmp,
        ):
            client = client_for(server, Path(tmp) / "cache")
            judge, llm = _judges(client)[label]
            cfg = TreeConfig(
                FusionConfig(), judge="llm", embedder=emb.model_id, smoke_test=False, name="meta"
            )
            res = fuse_tree(atomics, Path(tmp) / "out", judge, emb, cfg)
            client.close()
            requests = len(server.chat_requests)
        merges = res.summary["predicate_merges"] + res.summary["operator_merges"]
        row: dict[str, Any] = {
            "llm_calls": llm.stats.llm_calls,
            "server_requests": requests,
            "merges": merges,
            "calls_per_merge": round(llm.stats.llm_calls / max(1, merges), 3),
            **judge.counts(),
            "batched_pairs": llm.stats.batched_pairs,
        }
        for kind, key in (("p", "predicates"), ("o", "operators")):
            groups = [[s.lower() for s in g] for g in truth[key].values()]
            known = {s for g in groups for s in g}
            row[key] = _prf(_pairs(_fused_groups(res.root, kind, known)), _pairs(groups))
        rows[label] = row
    return {"embedder": emb.model_id, "batch_size": BATCH_SIZE, "judges": rows}


def main() -> int:
    """Run the three judges and print them side by side."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--embedder", default="auto")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args()
    out = measure(make_embedder(args.embedder))
    if args.json:
        print(json.dumps(out))
        return 0
    rows = out["judges"]
    print(f"shipped set data/atomic, embedder {out['embedder']}, batch size {out['batch_size']}")
    keys = [
        "llm_calls",
        "server_requests",
        "merges",
        "calls_per_merge",
        "decided_structurally",
        "skipped_one_sided",
        "asked",
        "unusable_answers",
        "batched_pairs",
    ]
    print(f"{'':<22}" + "".join(f"{label:>16}" for label in rows))
    for key in keys:
        print(f"{key:<22}" + "".join(f"{row[key]:>16}" for row in rows.values()))
    for key in ("predicates", "operators"):
        cells = "".join(
            f"{row[key]['precision']:>8.3f}/{row[key]['recall']:<7.3f}" for row in rows.values()
        )
        print(f"{key + ' P/R':<22}{cells}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
