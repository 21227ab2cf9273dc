"""The API key never reaches logs, traces, summaries, error messages or the cache."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import pytest
from llm_testutil import clean_env, run_cli
from pydantic import BaseModel

from unidomain.llm.errors import LLMAuthError
from unidomain.testing.fakeserver import client_for, fake_openai_server
from unidomain.testing.scripted import Reply

SECRET = "sk-proj-Zq81TopSecretKey0987654321"


class Answer(BaseModel):
    ok: bool


def files_under(*roots: Path) -> list[Path]:
    return [p for root in roots for p in root.rglob("*") if p.is_file()]


def test_key_is_nowhere_in_process(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.DEBUG)  # every logger, including openai's and httpx's
    monkeypatch.setenv("OPENAI_API_KEY", SECRET)
    run, cache = tmp_path / "run", tmp_path / "cache"
    with fake_openai_server(api_key=SECRET) as server:
        server.add(Reply.error(500), "Fine, thanks.", match="How are")
        server.add('{"ok": "perhaps"}', '```json\n{"ok": true,}\n```', match="ok")
        client = client_for(server, cache, run_dir=run)
        assert client.complete("How are you?").text == "Fine, thanks."
        assert client.complete_json("Reply ok.", Answer).value.ok
        client.write_summary()
        client.close()
        assert all(r.auth_ok for r in server.requests)  # the key really was sent
    # A server that rejects the key and echoes it back in its error message.
    with fake_openai_server(api_key="sk-some-other-key-000000") as server:
        server.add("unreachable")
        client = client_for(server, cache, run_dir=run)
        with pytest.raises(LLMAuthError) as info:
            client.complete("Hello?")
        client.write_summary()
        client.close()
        assert server.requests and not server.requests[0].auth_ok
    assert "HTTP 401: Incorrect API key provided: ***" in str(info.value)
    assert SECRET not in str(info.value)
    assert SECRET not in caplog.text
    assert "retrying" in caplog.text  # the logs were captured at all
    written = files_under(run, cache)
    assert {p.name for p in written} >= {"trace.jsonl", "summary.json", "llm-cache.sqlite"}
    for path in written:
        assert SECRET.encode() not in path.read_bytes(), path
    trace = (run / "trace.jsonl").read_text()
    assert "Incorrect API key provided: ***" in trace


def test_key_is_nowhere_through_the_cli(tmp_path: Path) -> None:
    run, cache = tmp_path / "run", tmp_path / "cache"
    with fake_openai_server(api_key="sk-expected-by-server-111111") as server:
        server.add("unreachable")
        env = clean_env(
            OPENAI_API_KEY=SECRET, OPENAI_BASE_URL=server.base_url, UNIDOMAIN_CACHE_DIR=str(cache)
        )
        proc = run_cli(["llm", "ask", "hi", "--run-dir", str(run), "--json"], env)
    assert proc.returncode == 2
    assert b"Incorrect API key provided: ***" in proc.stderr
    assert SECRET.encode() not in proc.stdout + proc.stderr
    for path in files_under(run, cache):
        assert SECRET.encode() not in path.read_bytes(), path
    record = json.loads((run / "trace.jsonl").read_text())
    assert record["outcome"] == "error" and "***" in record["error"]
