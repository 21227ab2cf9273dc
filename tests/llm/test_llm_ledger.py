"""Usage ledger: trace lines per call, totals by stage and model, costs, summary.json."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest

from unidomain.llm.client import LLMClient
from unidomain.llm.config import Price
from unidomain.llm.errors import LLMCallError
from unidomain.testing.fakeserver import FakeOpenAIServer
from unidomain.testing.scripted import Reply, count_tokens

MakeClient = Callable[..., LLMClient]


def test_trace_and_totals(
    fake_server: FakeOpenAIServer, make_client: MakeClient, tmp_path: Path
) -> None:
    answer = "Open the drawer, then pick up the spoon."
    fake_server.add(Reply.error(500), answer, match="spoon")
    fake_server.add(Reply.error(400, "bad image"), match="broken")
    fake_server.add("A bowl.", match="bowl")
    run = tmp_path / "run"
    prices = {"fake-model": Price(input_per_mtok=2.0, output_per_mtok=8.0)}
    client = make_client(run_dir=run, prices=prices)

    first = client.complete("How do I get the spoon?", stage="grounding", prompt_id="g/spoon")
    client.complete("How do I get the spoon?", stage="grounding", prompt_id="g/spoon")  # hit
    with pytest.raises(LLMCallError):
        client.complete("broken request", stage="proposal", prompt_id="p/broken")
    client.complete("What is in the bowl?", stage="proposal", prompt_id="p/bowl")

    lines = [json.loads(x) for x in (run / "trace.jsonl").read_text().splitlines()]
    got = [(x["stage"], x["prompt_id"], x["cache"], x["outcome"], x["requests"]) for x in lines]
    assert got == [
        ("grounding", "g/spoon", "miss", "ok", 2),
        ("grounding", "g/spoon", "hit", "ok", 0),
        ("proposal", "p/broken", "miss", "error", 1),
        ("proposal", "p/bowl", "miss", "ok", 1),
    ]
    assert all(x["kind"] == "llm_call" and len(x["cache_key"]) == 64 for x in lines)
    assert lines[0]["tokens_out"] == count_tokens(answer) == first.tokens_out
    assert lines[0]["tokens_in"] == first.tokens_in > 0
    expected_cost = (first.tokens_in * 2.0 + first.tokens_out * 8.0) / 1e6
    assert lines[0]["cost_usd"] == pytest.approx(expected_cost)
    assert lines[1]["cost_usd"] == 0.0  # a cache hit costs nothing
    assert lines[1]["recorded_latency_s"] == lines[0]["latency_s"]
    assert "HTTP 400: bad image" in lines[2]["error"]

    totals = client.ledger.totals()
    assert (totals["calls"], totals["cache_hits"], totals["cache_misses"]) == (4, 1, 3)
    assert (totals["errors"], totals["requests"]) == (1, 4)
    assert totals["tokens_in"] == sum(x["tokens_in"] for x in lines)
    assert totals["tokens_out"] == sum(x["tokens_out"] for x in lines)
    assert totals["cost_usd"] == pytest.approx(sum(x["cost_usd"] for x in lines), abs=1e-6)
    assert totals["by_stage"]["grounding"]["calls"] == 2
    assert totals["by_stage"]["proposal"]["errors"] == 1
    assert totals["by_model"]["fake-model"]["calls"] == 4
    assert totals["unpriced_calls"] == 0

    (run / "summary.json").write_text(json.dumps({"stage": "pretrain", "domains": 3}))
    path = client.write_summary()
    summary = json.loads(path.read_text())
    assert summary["stage"] == "pretrain" and summary["domains"] == 3  # kept
    assert summary["llm"]["calls"] == 4 and summary["llm"]["cache_hits"] == 1
    assert not list(run.glob(".summary.json.*"))  # no temp file left behind


def test_unpriced_models_are_counted_not_guessed(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add("ok")
    client = make_client()
    client.complete("q")
    totals = client.ledger.totals()
    assert totals["unpriced_calls"] == 1 and totals["cost_usd"] == 0.0
    assert client.ledger.records[0].cost_usd is None
