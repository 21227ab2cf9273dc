"""`fuse --judge llm` end to end against the fake server: batched calls, routing in summary."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from test_fusion_llm_cli import _fuse
from test_judge_batch import A, B

fakeserver = pytest.importorskip("unidomain.testing.fakeserver")

# A model-like batch answer: chatter, a fence, a bare list; pair 5 is the rack pair.
ANSWER = """Sure, here are my decisions.
```json
[{"pair": 5, "merge": true, "name": "on_rack", "argument_order": [1, 0],
  "comment": "a rack supporting a cup is the cup on the rack"},
 {"pair": 1, "merge": false, "comment": "kept apart"},
 {"pair": 2, "merge": false, "comment": "kept apart"},
 {"pair": 3, "merge": false, "comment": "different"},
 {"pair": 4, "merge": false, "comment": "different"}]
```"""


def test_cli_judge_llm_batches_and_reports_routing(tmp_path: Path) -> None:
    folders = []
    for ident, text in (("a", A), ("b", B)):
        folder = tmp_path / "atomic" / ident
        folder.mkdir(parents=True)
        (folder / "domain.pddl").write_text(text)
        folders.append(str(folder))
    out = tmp_path / "out"
    with fakeserver.fake_openai_server() as server:
        server.add(ANSWER, stage="fusion_judge", match="model A predicate")
        server.add('{"answers": [{"pair": 1, "merge": false}]}', repeat_last=True)
        p = _fuse(server, tmp_path, *folders, "-o", str(out), "--judge", "llm")
        assert p.returncode == 0, p.stderr
        requests = len(server.chat_requests)
    summary = json.loads(p.stdout)
    routing = summary["judge_routing"]
    assert routing["asked"] >= 3 and routing["unusable_answers"] == 0
    assert routing["decided_structurally"] >= 2
    llm = summary["llm"]
    # One call for the predicate pairs, one for the operator pair.
    assert llm["llm_calls"] == llm["batch_calls"] == requests == 2
    assert "(on_rack" in (out / "domain.pddl").read_text()
    assert "rack_supports" not in (out / "domain.pddl").read_text()
