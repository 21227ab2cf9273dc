"""Response cache: hit, miss, read-only, off, replay byte for byte, replay misses, processes."""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from pydantic import BaseModel

from unidomain.errors import InputError
from unidomain.llm.cache import CachedAnswer, ResponseCache, request_key
from unidomain.llm.client import LLMClient
from unidomain.llm.config import CACHE_FILENAME, LLMConfig
from unidomain.llm.errors import ReplayMissError
from unidomain.llm.messages import image_from_array, user
from unidomain.testing.fakeserver import FakeOpenAIServer

MakeClient = Callable[..., LLMClient]


class Objects(BaseModel):
    objects: list[str]


def rows(path: Path) -> int:
    with sqlite3.connect(path) as conn:
        return int(conn.execute("SELECT count(*) FROM answers").fetchone()[0])


def test_hit_and_miss(fake_server: FakeOpenAIServer, make_client: MakeClient) -> None:
    fake_server.add("first answer", repeat_last=True)
    client = make_client()
    first = client.complete("What is in the drawer?", stage="proposal")
    again = client.complete("What is in the drawer?", stage="proposal")
    assert (first.cached, again.cached) == (False, True)
    assert again.text == first.text and again.cache_key == first.cache_key
    assert again.requests == 0 and len(fake_server.chat_requests) == 1
    # Anything that changes the request changes the key.
    assert not client.complete("What is in the drawer?", temperature=0.9).cached
    assert not client.complete("What is in the drawer?", sample=1).cached
    assert not client.complete("What is in the drawer?", model="other-model").cached
    assert len(fake_server.chat_requests) == 4
    # A new client on the same file sees the stored answers.
    assert make_client().complete("What is in the drawer?", stage="revision").cached


def test_image_bytes_are_part_of_the_key(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add("a frame", repeat_last=True)
    client = make_client()
    frame = np.zeros((16, 16, 3), np.uint8)
    other = frame.copy()
    other[3, 3] = (1, 0, 0)  # one pixel differs
    a = client.complete([user("Describe.", image_from_array(frame))])
    b = client.complete([user("Describe.", image_from_array(frame.copy()))])
    c = client.complete([user("Describe.", image_from_array(other))])
    assert b.cached and a.cache_key == b.cache_key
    assert not c.cached and c.cache_key != a.cache_key


def test_cache_stores_image_hashes_not_bytes(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add("a frame")
    client = make_client()
    part = image_from_array(np.full((32, 32, 3), 7, np.uint8))
    client.complete([user("Describe.", part)])
    with sqlite3.connect(client.cache.path) as conn:
        (request,) = conn.execute("SELECT request FROM answers").fetchone()
    assert part.sha256 in request and "base64" not in request


def test_read_only_uses_but_never_writes(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add("recorded", "fresh", "fresh again")
    recorder = make_client()
    recorder.complete("old question")
    path = recorder.cache.path
    recorder.close()
    before = rows(path)
    reader = make_client(cache_mode="read-only")
    assert reader.complete("old question").cached
    fresh = reader.complete("new question")
    assert not fresh.cached and fresh.text == "fresh"
    assert not reader.complete("new question").cached  # not stored, so asked again
    assert rows(path) == before == 1
    assert len(fake_server.chat_requests) == 3


def test_read_only_without_a_cache_file(
    fake_server: FakeOpenAIServer, make_client: MakeClient, tmp_path: Path
) -> None:
    fake_server.add("ok")
    client = make_client(cache_mode="read-only", cache_dir=tmp_path / "none")
    assert client.complete("q").text == "ok"
    assert not (tmp_path / "none").exists()


def test_off_mode(fake_server: FakeOpenAIServer, make_client: MakeClient, tmp_path: Path) -> None:
    fake_server.add("ok", repeat_last=True)
    client = make_client(cache_mode="off", cache_dir=tmp_path / "off")
    assert not client.complete("q").cached and not client.complete("q").cached
    assert len(fake_server.chat_requests) == 2
    assert not (tmp_path / "off").exists()
    assert client.ledger.totals()["cache_misses"] == 0  # "off", not "miss"


def _session(client: LLMClient) -> list[str]:
    """A small run: text, image, JSON with a repair turn, and several stages."""
    outputs = [client.complete("Name the objects.", stage="proposal", prompt_id="p/1").text]
    frame = np.zeros((24, 32, 3), np.uint8)
    frame[4:10, 4:10] = 200
    outputs.append(
        client.complete(
            [user("Describe.", image_from_array(frame))], stage="proposal", prompt_id="p/2"
        ).text
    )
    result = client.complete_json(
        "List objects as JSON.", Objects, stage="grounding", prompt_id="g/1"
    )
    outputs.append(result.value.model_dump_json())
    outputs.append(client.complete("Is the plan valid?", stage="verification").text)
    return outputs


def _script(server: FakeOpenAIServer) -> None:
    server.add("Objects: a red block, a bowl and a drawer.\n", match="Name the objects")
    server.add("A grey square on black — maybe a box?  ", match="Describe")
    server.add(
        'Sure:\n```json\n{"objects": ["block", "bowl",]\n```',  # missing brace
        '```json\n{"objects": ["block", "bowl", "drawer",],}\n```',
        match="List objects",
    )
    server.add("Yes.\n\nThe plan is valid ✓", match="plan valid")


@pytest.mark.parametrize("accept_response_format", [True, False])
def test_replay_reproduces_outputs_without_http(
    fake_server: FakeOpenAIServer,
    make_client: MakeClient,
    tmp_path: Path,
    accept_response_format: bool,
) -> None:
    fake_server.accept_response_format = accept_response_format
    _script(fake_server)
    recorded = _session(make_client())
    seen = len(fake_server.requests)
    assert seen == 5 + (0 if accept_response_format else 1)
    cache_file = tmp_path / "cache" / CACHE_FILENAME
    # Replay: same base URL (so any HTTP would be seen), the cache alone answers.
    config = LLMConfig(
        backend="replay", cache_path=cache_file, base_url=fake_server.base_url, model="fake-model"
    )
    with LLMClient(config) as replay:
        replayed = _session(replay)
        assert replayed == recorded  # byte for byte
        assert [o.encode() for o in replayed] == [o.encode() for o in recorded]
        assert len(fake_server.requests) == seen  # no HTTP request at all
        totals = replay.ledger.totals()
        assert totals["requests"] == 0 and totals["cache_misses"] == 0
        # A recorded refusal of response_format is replayed too (one more hit).
        assert totals["cache_hits"] == 5 + (0 if accept_response_format else 1)


def test_replay_miss_names_stage_and_prompt(
    fake_server: FakeOpenAIServer, make_client: MakeClient, tmp_path: Path
) -> None:
    fake_server.add("recorded")
    make_client().complete("known")
    config = LLMConfig(backend="replay", cache_dir=tmp_path / "cache", model="fake-model")
    with LLMClient(config) as replay:
        with pytest.raises(ReplayMissError) as info:
            replay.complete("never asked", stage="revision", prompt_id="rev/demo_0007/2")
        assert info.value.exit_code == 2
        message = str(info.value)
        assert "stage 'revision'" in message and "prompt 'rev/demo_0007/2'" in message
        assert CACHE_FILENAME in message
        [record] = replay.ledger.records
        assert record.outcome.value == "replay_miss"
        with pytest.raises(ReplayMissError, match="stage 'grounding'"):
            replay.complete_json("never asked either", Objects, stage="grounding")
    assert len(fake_server.chat_requests) == 1


def test_broken_cache_file_is_an_input_error(tmp_path: Path) -> None:
    path = tmp_path / "llm-cache.sqlite"
    path.write_text("this is not a database")
    with pytest.raises(InputError, match=r"llm-cache\.sqlite: not a usable LLM cache"):
        ResponseCache(path)


WRITER = """
import sys
from pathlib import Path
from unidomain.llm.cache import CachedAnswer, ResponseCache
cache = ResponseCache(Path(sys.argv[1]))
tag = sys.argv[2]
for i in range(60):
    cache.put(f"{tag}-{i}", CachedAnswer(f"answer {tag} {i}", "stop", "m", 1, 2, 0.1),
              stage="s", prompt_id=f"{tag}/{i}", request_summary={"i": i})
    assert cache.get(f"{tag}-{i}").text == f"answer {tag} {i}"
    cache.put("shared", CachedAnswer(f"first writer {tag}", "stop", "m", 1, 2, 0.1),
              stage="s", prompt_id="shared", request_summary={})
"""


def test_several_processes_share_one_cache(tmp_path: Path) -> None:
    path = tmp_path / "shared.sqlite"
    procs = [
        subprocess.Popen([sys.executable, "-c", WRITER, str(path), tag], stderr=subprocess.PIPE)
        for tag in ("a", "b", "c")
    ]
    for proc in procs:
        _, err = proc.communicate(timeout=60)
        assert proc.returncode == 0, err.decode()
    cache = ResponseCache(path)
    assert len(cache) == 3 * 60 + 1
    assert cache.get("b-59") == CachedAnswer("answer b 59", "stop", "m", 1, 2, 0.1)
    assert cache.get("shared") is not None
    with sqlite3.connect(path) as conn:
        assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"


def test_request_key_is_canonical() -> None:
    a = {"model": "m", "messages": [{"role": "user", "content": "hi"}], "temperature": 0}
    b = {"temperature": 0, "messages": [{"content": "hi", "role": "user"}], "model": "m"}
    assert request_key(a) == request_key(b)
    assert request_key(a) != request_key(a, sample=1)
    assert request_key(a) != request_key({**a, "temperature": 0.5})
    assert json.dumps(a) != json.dumps(b)


def test_a_failed_cache_write_does_not_lose_the_answer(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    cache = ResponseCache(tmp_path / "c.sqlite")
    blocker = sqlite3.connect(tmp_path / "c.sqlite", timeout=0.1, isolation_level=None)
    blocker.execute("BEGIN EXCLUSIVE")  # another process holds the write lock
    cache._conn.execute("PRAGMA busy_timeout=100")  # type: ignore[union-attr]
    cache.put(
        "k",
        CachedAnswer("text", "stop", "m", 1, 1, 0.1),
        stage="s",
        prompt_id="p",
        request_summary={},
    )
    assert "could not store an LLM answer" in caplog.text
    blocker.execute("ROLLBACK")
    assert cache.get("k") is None


def test_statements_that_need_a_lock_wait_for_it(tmp_path: Path) -> None:
    """SQLite refuses some lock requests at once ("database is locked") instead of waiting
    its busy timeout, as when several processes create one cache together; those statements
    are retried until the lock is free, and other errors still raise."""
    import threading
    import time

    from unidomain.llm.cache import _execute_waiting

    path = tmp_path / "c.sqlite"
    holder = sqlite3.connect(path, isolation_level=None, check_same_thread=False)
    holder.execute("BEGIN EXCLUSIVE")
    waiter = sqlite3.connect(path, timeout=0, isolation_level=None)  # no busy handler
    with pytest.raises(sqlite3.OperationalError, match="locked"):
        waiter.execute("CREATE TABLE t (x)")
    threading.Timer(0.3, lambda: holder.execute("COMMIT")).start()
    t0 = time.monotonic()
    _execute_waiting(waiter, "CREATE TABLE t (x)")
    assert time.monotonic() - t0 >= 0.2
    assert waiter.execute("SELECT name FROM sqlite_master").fetchall() == [("t",)]
    with pytest.raises(sqlite3.OperationalError, match="syntax"):
        _execute_waiting(waiter, "CREATE TABLE (")
    holder.close()
    waiter.close()
