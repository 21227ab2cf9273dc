"""What real servers do that scripted answers did not: format refusals, filters, text only."""

from __future__ import annotations

import json
from typing import Any

import pytest

from unidomain.llm.backend import RawCompletion
from unidomain.llm.client import LLMClient
from unidomain.llm.config import JSONMode, LLMConfig
from unidomain.llm.errors import LLMCallError, TransportError
from unidomain.llm.messages import ImagePart, user

SCHEMA = {"type": "object", "properties": {"x": {"type": "integer"}}, "required": ["x"]}


class LlamaCppLike:
    """Behaves as llama-cpp-python's server: json_schema is an HTTP 500, json_object + schema
    is enforced (a grammar), plain json_object is JSON but follows no schema."""

    name = "llamacpp-like"

    def __init__(self, answers: list[RawCompletion] | None = None) -> None:
        self.payloads: list[dict[str, Any]] = []
        self.answers = list(answers or [])

    def send(self, payload: dict[str, Any], **_: Any) -> RawCompletion:
        self.payloads.append(payload)
        fmt = payload.get("response_format")
        if fmt and fmt.get("type") == "json_schema":
            raise TransportError(
                "HTTP 500: Input should be 'text' or 'json_object'", retryable=True, status=500
            )
        if self.answers:
            return self.answers.pop(0)
        if fmt and "schema" in fmt:
            enum = fmt["schema"]["properties"].get("probe", {}).get("enum")
            text = json.dumps({"probe": enum[0]} if enum else {"x": 1})
        elif fmt:
            text = '{"greeting": "hello"}'
        else:
            text = "hello"
        return RawCompletion(text, "stop", "m", 500, 5)

    async def asend(self, payload: dict[str, Any], **kw: Any) -> RawCompletion:
        return self.send(payload, **kw)

    def close(self) -> None:
        pass


def _client(tmp_path, backend, **settings: Any) -> LLMClient:
    config = LLMConfig(
        cache_dir=tmp_path / "cache", max_attempts=4, backoff_base=0.0, model="m", **settings
    )
    return LLMClient(config, backend=backend, run_dir=tmp_path / "run")


def test_a_500_refusing_json_schema_is_not_retried_and_falls_back_to_the_schema_in_json_object(
    tmp_path,
):
    backend = LlamaCppLike()
    with _client(tmp_path, backend) as client:
        fmt = {"type": "json_schema", "json_schema": {"name": "a", "schema": SCHEMA}}
        resp = client.complete("q", response_format=fmt)
        assert resp.text == '{"x": 1}'
        kinds = [p.get("response_format", {}).get("type") for p in backend.payloads]
        assert kinds == ["json_schema", "json_object"]  # one refusal, not 4 attempts
        assert backend.payloads[1]["response_format"]["schema"] == SCHEMA
        client.complete("other", response_format=fmt)  # known now: no second refusal
        assert [p["response_format"]["type"] for p in backend.payloads[2:]] == ["json_object"]
    # a new client on the same cache replays the refusal without a request
    again = LlamaCppLike()
    with _client(tmp_path, again) as client:
        assert client.complete("q", response_format=fmt).text == '{"x": 1}'
    assert again.payloads == []


def test_probe_finds_the_strongest_enforced_form_once(tmp_path):
    backend = LlamaCppLike()
    with _client(tmp_path, backend, json_mode="auto") as client:
        probe = client.probe_structured()
        assert probe.mode is JSONMode.OBJECT_SCHEMA
        assert probe.tried == {
            "json_schema": "refused",
            "json_object_schema": "enforced",
            "json_object": "accepted, not enforced",
        }
        assert client.json_mode("grounding") is JSONMode.OBJECT_SCHEMA
        assert client.response_format("grounding", SCHEMA) == {
            "type": "json_object",
            "schema": SCHEMA,
        }
        sent = len(backend.payloads)
        client.probe_structured()
    assert sent == 3 and len(backend.payloads) == 3
    replayed = LlamaCppLike()
    with _client(tmp_path, replayed, json_mode="auto") as client:
        assert client.probe_structured().mode is JSONMode.OBJECT_SCHEMA
    assert replayed.payloads == []  # the probe is cached with the answers


def test_content_filter_is_a_failed_attempt_and_never_cached(tmp_path):
    filtered = RawCompletion("", "content_filter", "m", 10, 0)
    backend = LlamaCppLike([filtered, RawCompletion("fine", "stop", "m", 10, 1)])
    with _client(tmp_path, backend) as client:
        with pytest.raises(LLMCallError, match="content filter"):
            client.complete("q")
        assert len(backend.payloads) == 1
        assert client.complete("q").text == "fine"  # asked again: nothing was cached
        assert len(backend.payloads) == 2


def test_length_is_continued_once_and_a_second_cut_stays_length(tmp_path):
    backend = LlamaCppLike(
        [
            RawCompletion('{"x": ', "length", "m", 10, 5),
            RawCompletion("1}", "stop", "m", 20, 2),
            RawCompletion("(define", "length", "m", 10, 5),
            RawCompletion(" (problem", "length", "m", 20, 5),
        ]
    )
    with _client(tmp_path, backend) as client:
        whole = client.complete_whole("q", prompt_id="t/1")
        assert whole.text == '{"x": 1}' and whole.finish_reason == "stop"
        assert backend.payloads[1]["messages"][-2] == {"role": "assistant", "content": '{"x": '}
        cut = client.complete_whole("r", prompt_id="t/2")
        assert cut.truncated and cut.text == "(define (problem"
    assert len(backend.payloads) == 4


def _image() -> ImagePart:
    import io

    from PIL import Image

    buf = io.BytesIO()
    Image.new("RGB", (4, 4)).save(buf, format="PNG")
    return ImagePart(buf.getvalue(), "image/png")


def test_text_only_setting_sends_no_image_part(tmp_path):
    backend = LlamaCppLike()
    with _client(tmp_path, backend, vision=False) as client:
        client.complete([user("describe the scene " * 20, _image())])
    content = backend.payloads[0]["messages"][0]["content"]
    assert isinstance(content, str) and content.startswith("describe the scene")


def test_a_tiny_prompt_count_for_an_image_request_is_warned(tmp_path, caplog):
    backend = LlamaCppLike([RawCompletion("I cannot assist", "stop", "m", 12, 4)])
    with _client(tmp_path, backend) as client:
        client.complete([user("a long instruction about the scene " * 30, _image())])
        records = client.ledger.records
    assert "dropped the message" in caplog.text
    assert records[-1].note is not None and "vision = false" in records[-1].note
