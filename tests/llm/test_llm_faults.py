"""Fault suite: a raw socket server that trickles, resets, half-closes, floods and echoes.

Every call must end by its deadline (`timeout` is wall-clock for a whole request), fail with
a clear message and the documented exit code, and the API key must not appear in stdout,
stderr, trace.jsonl, summary.json or the cache file.
"""

from __future__ import annotations

import asyncio
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest
from llm_rawserver import (
    Behaviour,
    answer_of,
    echo_headers_500,
    echo_key_200,
    half_close,
    huge_body,
    null_content,
    raw_server,
    reset,
    trickle_body,
    trickle_headers,
)
from llm_testutil import call_main, clean_env, run_cli

from unidomain.llm import LLMClient
from unidomain.llm.config import CACHE_FILENAME, LLMConfig
from unidomain.llm.errors import LLMCallError

# Not shaped like any known key format: only the registry of read keys can mask it.
KEY = "fault-KEY-7f3a9c1e5b0d2468"
TIMEOUT = 1.0  # the deadline the deadline tests set
ANSWERED = 30.0  # every other call's: under load a 1 s deadline could fire before an answer
SLACK = 1.5  # scheduling on a loaded 2-core machine (7 agents), thread start-up, closing


def client(base_url: str, tmp_path: Path, **settings: Any) -> LLMClient:
    values: dict[str, Any] = {
        "base_url": base_url,
        "model": "raw-model",
        "cache_dir": tmp_path / "cache",
        "timeout": ANSWERED,
        "max_attempts": 1,
        "backoff_base": 0.01,
        "backoff_max": 0.02,
    }
    values.update(settings)
    return LLMClient(LLMConfig(**values), run_dir=tmp_path / "run")


def failure(
    behaviour: Behaviour, tmp_path: Path, **settings: Any
) -> tuple[LLMCallError, float, int]:
    """(the error, seconds the call took, requests the server saw) of one failing call."""
    with raw_server(behaviour) as server, client(server.base_url, tmp_path, **settings) as c:
        started = time.monotonic()
        with pytest.raises(LLMCallError) as info:
            c.complete("hello?")
        return info.value, time.monotonic() - started, len(server.requests)


@pytest.mark.parametrize("behaviour", [trickle_body, trickle_headers], ids=["body", "headers"])
def test_a_trickling_server_cannot_hold_a_call_past_its_deadline(
    behaviour: Behaviour, tmp_path: Path
) -> None:
    error, took, _ = failure(behaviour, tmp_path, timeout=TIMEOUT)
    assert TIMEOUT - 0.05 <= took < TIMEOUT + SLACK
    assert "request timed out: no complete answer within 1 s" in str(error)


def test_the_deadline_holds_for_async_calls(tmp_path: Path) -> None:
    async def ask(c: LLMClient) -> None:
        await asyncio.gather(c.acomplete("one?"), c.acomplete("two?"))

    with (
        raw_server(trickle_body) as server,
        client(server.base_url, tmp_path, timeout=TIMEOUT) as c,
    ):
        started = time.monotonic()
        with pytest.raises(LLMCallError, match="no complete answer within 1 s"):
            asyncio.run(ask(c))
        assert time.monotonic() - started < TIMEOUT + SLACK


def test_each_attempt_has_the_deadline_through_the_cli(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    with raw_server(trickle_body) as server:
        env = {
            "UNIDOMAIN_CACHE_DIR": str(tmp_path),
            "UNIDOMAIN_LLM_TIMEOUT": "1",
            "UNIDOMAIN_LLM_MAX_ATTEMPTS": "2",
            "UNIDOMAIN_LLM_BACKOFF_BASE": "0.05",
        }
        started = time.monotonic()
        code, out, err = call_main(
            ["llm", "ask", "hi", "--base-url", server.base_url], env, monkeypatch, capsys
        )
        took = time.monotonic() - started
    assert code == 1 and out == ""
    assert 2 * TIMEOUT <= took < 2 * TIMEOUT + 0.05 + 2 * SLACK
    assert (
        err.strip()
        .splitlines()[-1]
        .endswith("after 2 attempt(s): request timed out: no complete answer within 1 s")
    )


def test_a_reset_connection_is_retried_then_reported(tmp_path: Path) -> None:
    error, took, seen = failure(reset, tmp_path, max_attempts=2)
    assert seen == 2 and took < 3.0
    assert "after 2 attempt(s): connection error talking to http://127.0.0.1:" in str(error)
    assert "reset" in str(error).lower()


def test_a_half_closed_connection_is_reported_at_once(tmp_path: Path) -> None:
    error, took, seen = failure(half_close, tmp_path)
    assert seen == 1 and took < 2.5  # the server keeps its socket 3 s; we do not wait for it
    assert "disconnected without sending a response" in str(error)


def test_a_huge_body_is_cut_off(tmp_path: Path) -> None:
    error, took, seen = failure(
        huge_body, tmp_path, max_attempts=3, max_response_bytes=2**20, timeout=TIMEOUT
    )
    assert seen == 1  # not retried: the same server would send the same flood
    assert took < TIMEOUT + SLACK
    assert "larger than 1048576 bytes (max_response_bytes); cut off" in str(error)


def test_null_content_is_a_failed_attempt(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    error, _, seen = failure(null_content, tmp_path, max_attempts=2)
    assert seen == 2
    assert str(error).endswith(
        "after 2 attempt(s): the server's answer has no text (message content is null)"
    )
    with raw_server(null_content) as server:
        env = {"UNIDOMAIN_CACHE_DIR": str(tmp_path), "UNIDOMAIN_LLM_MAX_ATTEMPTS": "1"}
        code, out, err = call_main(
            ["llm", "ask", "hi", "--base-url", server.base_url], env, monkeypatch, capsys
        )
    assert (code, out) == (1, "")
    assert "message content is null" in err


def test_answers_over_the_cache_cap_are_returned_not_cached(tmp_path: Path) -> None:
    with raw_server(answer_of(5000)) as server:
        with client(server.base_url, tmp_path, cache_max_answer_bytes=1000) as c:
            first = c.complete("long, please")
            second = c.complete("long, please")
        assert len(first.text) == 5000 and not second.cached
        assert len(server.requests) == 2
        with client(server.base_url, tmp_path, cache_max_answer_bytes=5000) as c:
            c.complete("long, please")
            assert c.complete("long, please").cached
    records = [json.loads(line) for line in (tmp_path / "run" / "trace.jsonl").open()]
    notes = [r.get("note") for r in records]
    assert notes[:2] == ["answer of 5000 bytes not cached (cache_max_answer_bytes = 1000)"] * 2
    assert notes[2:] == [None, None]


def _files(*roots: Path) -> list[Path]:
    return [p for root in roots for p in root.rglob("*") if p.is_file()]


@pytest.mark.parametrize("behaviour", [echo_headers_500, echo_key_200], ids=["500", "200"])
def test_an_echoed_key_is_nowhere(behaviour: Behaviour, tmp_path: Path) -> None:
    run, cache = tmp_path / "run", tmp_path / "cache"
    with raw_server(behaviour) as server:
        env = clean_env(
            OPENAI_API_KEY=KEY,
            OPENAI_BASE_URL=server.base_url,
            UNIDOMAIN_CACHE_DIR=str(cache),
            UNIDOMAIN_LLM_MAX_ATTEMPTS="2",
            UNIDOMAIN_LLM_BACKOFF_BASE="0.01",
        )
        proc = run_cli(["llm", "ask", "hi", "--run-dir", str(run), "--json"], env)
        sent = b"".join(server.requests)
    assert f"Bearer {KEY}".encode() in sent  # the key really went to the server
    streams = proc.stdout + proc.stderr
    assert KEY.encode() not in streams
    written = _files(run, cache)
    assert {p.name for p in written} >= {"trace.jsonl", "summary.json"}
    for path in written:
        assert KEY.encode() not in path.read_bytes(), path
    if behaviour is echo_headers_500:
        assert proc.returncode == 1
        # The per-attempt retry line was printed, and masked.
        assert b"LLM request failed (HTTP 500: internal error handling" in proc.stderr
        assert b"authorization: ***" in proc.stderr.lower() and b"the key was ***" in proc.stderr
    else:
        assert proc.returncode == 0
        assert json.loads(proc.stdout)["answer"] == "Your key is ***. Hello!"
        assert (cache / CACHE_FILENAME).exists()


def _read_only_mount_works() -> bool:
    if sys.platform != "linux" or shutil.which("unshare") is None:
        return False
    probe = subprocess.run(
        ["unshare", "-m", "sh", "-c", "mount -t tmpfs -o ro tmpfs /mnt"],
        capture_output=True,
        check=False,
    )
    return probe.returncode == 0


# Runs each argument list through the real entry point, in one process: [code, out, err] lines.
_RUN_MANY = """
import contextlib, io, json, sys
from unidomain.cli import main
for args in json.loads(sys.argv[1]):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            main(args)
        except SystemExit as exc:
            code = exc.code
    print(json.dumps([code, out.getvalue(), err.getvalue()]), file=sys.__stdout__)
"""


def _on_read_only_mount(folder: Path, runs: list[list[str]], env: dict[str, str]) -> list[Any]:
    """Run the CLI in a private mount namespace in which `folder` is mounted read-only."""
    script = 'mount --bind "$D" "$D" && mount -o remount,bind,ro "$D" "$D" && exec "$PY" -c "$@"'
    env = {**env, "D": str(folder), "PY": sys.executable}
    proc = subprocess.run(
        ["unshare", "-m", "sh", "-c", script, "sh", _RUN_MANY, json.dumps(runs)],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    return [json.loads(line) for line in proc.stdout.splitlines()]


@pytest.mark.skipif(not _read_only_mount_works(), reason="needs unshare and mount (root)")
def test_caches_on_a_read_only_mount(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "cache"
    with raw_server(answer_of(12)) as server:
        env = {"OPENAI_BASE_URL": server.base_url, "UNIDOMAIN_CACHE_DIR": str(folder)}
        assert call_main(["llm", "ask", "hi"], env, monkeypatch, capsys)[0] == 0
        cache = folder / CACHE_FILENAME  # a WAL-mode cache file, closed
        read_only, replay, replay_file, writing = _on_read_only_mount(
            folder,
            [
                ["llm", "ask", "hi", "--cache-mode", "read-only"],
                ["llm", "ask", "hi", "--cache-mode", "replay"],
                ["llm", "ask", "hi", "--llm", f"replay:{cache}"],
                ["llm", "ask", "hi"],
            ],
            clean_env(**env),
        )
    for code, out, err in (read_only, replay, replay_file):
        assert (code, out) == (0, "y" * 12 + "\n"), err
    code, out, err = writing
    assert (code, out) == (2, "")
    assert "cannot open the LLM cache for writing" in err and "--cache-mode read-only" in err
    assert "Traceback" not in err
    assert len(server.requests) == 1  # every later answer came from the read-only cache


def test_a_cache_folder_that_cannot_be_created(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("")
    env = {"UNIDOMAIN_CACHE_DIR": str(blocker / "cache")}
    code, out, err = call_main(
        ["llm", "ask", "hi", "--base-url", "http://127.0.0.1:9/v1"], env, monkeypatch, capsys
    )
    assert (code, out) == (2, "")
    assert err.startswith(f"error: {blocker / 'cache'}: cannot create the LLM cache folder")
    assert "Traceback" not in err


def test_redaction_shapes() -> None:
    from unidomain.llm.redact import redact, register_secret

    register_secret("plain-secret-value-42")
    cases = {
        "Authorization: Bearer abc.def-1": "Authorization: ***",
        '{"Authorization": "Bearer xyz"}': '{"Authorization": "***"}',
        r"'\r\nauthorization: Bearer q\r\naccept: x'": r"'\r\nauthorization: ***\r\naccept: x'",
        "token bearer tok123 ok": "token bearer *** ok",
        "key sk-abcdefghijkl ok": "key *** ok",
        "echo plain-secret-value-42!": "echo ***!",
        "nothing to hide": "nothing to hide",
    }
    for text, masked in cases.items():
        assert redact(text) == masked


def test_a_call_deadline_bounds_every_attempt_and_wait_together(tmp_path: Path) -> None:
    # Six attempts of 1 s each would take over 6 s; the call deadline stops it at 1.5 s.
    error, took, requests = failure(
        trickle_body,
        tmp_path,
        max_attempts=6,
        call_deadline=1.5,
        backoff_base=0.05,
        timeout=TIMEOUT,
    )
    assert took < 1.5 + SLACK
    assert 1 <= requests <= 2
    assert "no complete answer" in str(error)


def test_without_a_call_deadline_attempts_are_the_bound(tmp_path: Path) -> None:
    _, took, requests = failure(
        trickle_body, tmp_path, max_attempts=2, backoff_base=0.05, timeout=TIMEOUT
    )
    assert requests == 2 and took >= 2 * TIMEOUT - 0.1


def test_a_call_deadline_is_checked_in_the_settings() -> None:
    from unidomain.errors import ConfigError
    from unidomain.llm.config import load_config

    with pytest.raises(ConfigError, match="call_deadline: must be positive"):
        load_config(overrides={"call_deadline": -1})
