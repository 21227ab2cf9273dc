"""The fake server itself: request shape checks, models endpoint, scripts, script files."""

from __future__ import annotations

import json
from pathlib import Path

import httpx
import pytest

from unidomain.errors import InputError
from unidomain.llm.client import LLMClient
from unidomain.llm.errors import TransportError
from unidomain.llm.fakeserver import FakeOpenAIServer, check_chat_request
from unidomain.llm.scripted import Reply, Script, ScriptedBackend

PNG_1PX = (
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAAAAAA6fptVAAAACklEQVR4nGNgAAAAAgABSK+kcQAAAABJRU5ErkJggg=="
)


def post(server: FakeOpenAIServer, body: object, key: str = "k") -> httpx.Response:
    return httpx.post(
        f"{server.base_url}/chat/completions",
        json=body,
        headers={"Authorization": f"Bearer {key}"},
        timeout=5,
    )


@pytest.mark.parametrize(
    ("body", "problem"),
    [
        ({"messages": [{"role": "user", "content": "hi"}]}, "model: missing"),
        ({"model": "m", "messages": []}, "messages: missing or empty"),
        ({"model": "m", "messages": [{"role": "robot", "content": "hi"}]}, "is not a chat role"),
        (
            {
                "model": "m",
                "messages": [
                    {
                        "role": "user",
                        "content": [
                            {"type": "image_url", "image_url": {"url": "http://example.com/x.png"}}
                        ],
                    }
                ],
            },
            "not a base64 image data URL",
        ),
        (
            {
                "model": "m",
                "messages": [
                    {
                        "role": "user",
                        "content": [
                            {"type": "image_url", "image_url": {"url": "data:image/png;base64,@@@"}}
                        ],
                    }
                ],
            },
            "invalid base64",
        ),
        (
            {
                "model": "m",
                "messages": [
                    {
                        "role": "user",
                        "content": [
                            {
                                "type": "image_url",
                                "image_url": {"url": "data:image/jpeg;base64," + PNG_1PX},
                            }
                        ],
                    }
                ],
            },
            "bytes are not image/jpeg",
        ),
        (
            {
                "model": "m",
                "messages": [
                    {
                        "role": "system",
                        "content": [
                            {
                                "type": "image_url",
                                "image_url": {"url": "data:image/png;base64," + PNG_1PX},
                            }
                        ],
                    }
                ],
            },
            "images are only allowed in user messages",
        ),
        (
            {
                "model": "m",
                "messages": [{"role": "user", "content": "x"}],
                "response_format": {"type": "json_schema", "json_schema": {"name": "a"}},
            },
            "json_schema.schema: missing",
        ),
        (
            {"model": "m", "messages": [{"role": "user", "content": "x"}], "max_tokens": "10"},
            "max_tokens: wrong type str",
        ),
    ],
)
def test_shape_problems(body: object, problem: str) -> None:
    problems = check_chat_request(body)
    assert any(problem in p for p in problems), problems


def test_well_formed_request_passes() -> None:
    body = {
        "model": "m",
        "temperature": 0,
        "max_tokens": 5,
        "response_format": {"type": "json_object"},
        "messages": [
            {"role": "system", "content": "s"},
            {
                "role": "user",
                "content": [
                    {"type": "text", "text": "what?"},
                    {"type": "image_url", "image_url": {"url": "data:image/png;base64," + PNG_1PX}},
                ],
            },
        ],
    }
    assert check_chat_request(body) == []


def test_server_rejects_bad_shapes_and_records_them(fake_server: FakeOpenAIServer) -> None:
    fake_server.add("never served")
    resp = post(fake_server, {"model": "m", "messages": [{"role": "user"}]})
    assert resp.status_code == 400
    assert "content: must be a string" in resp.json()["error"]["message"]
    assert fake_server.shape_errors and fake_server.script.remaining() == 1
    assert httpx.post(f"{fake_server.base_url}/chat/completions", json={}).status_code == 401
    assert post(fake_server, {}, key="k").status_code == 400
    models = httpx.get(f"{fake_server.base_url}/models", headers={"Authorization": "Bearer k"})
    assert models.json()["data"][0]["id"] == "fake-model"
    assert httpx.get(f"{fake_server.base_url}/nothing").status_code == 404
    assert [r.status for r in fake_server.requests] == [400, 401, 400, 200, 404]


def test_rules_by_stage_pattern_and_order() -> None:
    script = (
        Script()
        .add("for proposals", stage="proposal")
        .add("first drawer", "second drawer", match=r"drawer")
        .add("default", repeat_last=True)
    )
    assert script.next_reply("proposal", "open the drawer") == Reply.answer("for proposals")
    assert script.next_reply("proposal", "open the drawer").text == "first drawer"
    assert script.next_reply(None, "close the DRAWER").text == "default"  # case matters
    assert script.next_reply(None, "drawer").text == "second drawer"
    assert script.next_reply(None, "drawer").text == "default"
    assert script.next_reply(None, "anything").text == "default"


def test_script_files(tmp_path: Path) -> None:
    path = tmp_path / "s.json"
    path.write_text(
        json.dumps(
            [
                {
                    "match": "hi",
                    "replies": [
                        "hello",
                        {"status": 429, "retry_after": 2},
                        {"text": "cut", "finish_reason": "length"},
                        {"drop": True},
                        {"delay": 0.5, "text": "slow"},
                    ],
                }
            ]
        )
    )
    script = Script.load(path)
    replies = [script.next_reply(None, "hi") for _ in range(5)]
    assert replies == [
        Reply.answer("hello"),
        Reply.error(429, retry_after=2),
        Reply.truncated("cut"),
        Reply.dropped(),
        Reply.answer("slow", delay_s=0.5),
    ]
    for text, message in [
        ("{not json", "line 1: invalid JSON"),
        ('{"rules": {}}', "expected a list of rules"),
        ('[{"replies": [{"colour": 1}]}]', "rule 1 reply 1: unknown reply field(s) colour"),
        ('[{"replies": [], "match": "("}]', "rule 1: bad match pattern"),
        ('[{"replies": [], "stages": "x"}]', "rule 1: unknown field(s) stages"),
    ]:
        path.write_text(text)
        with pytest.raises(InputError) as info:
            Script.load(path)
        assert str(info.value).startswith(f"{path}: ") and message in str(info.value)


def test_scripted_backend_faults_and_records() -> None:
    backend = ScriptedBackend(
        [Reply.error(429, retry_after=1.5), Reply.answer("late", delay_s=1.0), "fine"],
        accept_response_format=True,
    )
    payload = {"model": "m", "messages": [{"role": "user", "content": "q"}]}
    with pytest.raises(TransportError) as info:
        backend.send(payload, stage="s", prompt_id="p", timeout=1)
    assert (info.value.retryable, info.value.status, info.value.retry_after) == (True, 429, 1.5)
    with pytest.raises(TransportError, match="timed out"):
        backend.send(payload, stage="s", prompt_id="p", timeout=0.05)
    assert backend.send(payload, stage="s", prompt_id="p", timeout=1).text == "fine"
    assert len(backend.requests) == 3
    picky = ScriptedBackend(["x"], accept_response_format=False)
    with pytest.raises(TransportError) as info:
        picky.send(
            {**payload, "response_format": {"type": "json_object"}},
            stage="s",
            prompt_id="p",
            timeout=1,
        )
    assert (info.value.status, info.value.retryable) == (400, False)


def test_command_line_server_on_port_zero(tmp_path: Path) -> None:
    """`python -m unidomain.llm.fakeserver --port 0`: stdout's first line is the URL (port)."""
    import subprocess
    import sys

    from unidomain.llm.config import LLMConfig

    script = tmp_path / "script.json"
    script.write_text('{"rules": [{"replies": ["from the command line"]}]}')
    proc = subprocess.Popen(
        [sys.executable, "-m", "unidomain.llm.fakeserver", "--port", "0", "--script", str(script)],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        url = proc.stdout.readline().strip()
        host, _, port = url.removeprefix("http://").removesuffix("/v1").partition(":")
        assert host == "127.0.0.1" and int(port) > 0
        config = LLMConfig(base_url=url, cache_mode="off", max_attempts=1)
        with LLMClient(config) as client:
            assert client.complete("hello").text == "from the command line"
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def test_fake_server_command_picks_a_free_port_and_a_taken_port_is_one_line() -> None:
    """No --port: a free port, printed; a taken --port: one error line and exit 2."""
    import socket
    import subprocess
    import sys

    cmd = [sys.executable, "-m", "unidomain.llm.fakeserver", "--reply", "hi"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None
        url = proc.stdout.readline().strip()
        port = int(url.removeprefix("http://127.0.0.1:").removesuffix("/v1"))
        assert url == f"http://127.0.0.1:{port}/v1" and port > 0
        with socket.create_connection(("127.0.0.1", port), timeout=10):
            pass  # it listens there
        taken = subprocess.run(
            [*cmd, "--port", str(port)], capture_output=True, text=True, timeout=60
        )
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    assert taken.returncode == 2 and "Traceback" not in taken.stderr
    assert taken.stderr.startswith(f"error: cannot listen on 127.0.0.1:{port}: ")
    assert len(taken.stderr.strip().splitlines()) == 1
