"""The real openai client against the fake server: text, images, JSON, faults, limits."""

from __future__ import annotations

import asyncio
import base64
import io
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from pydantic import BaseModel

from unidomain.llm.client import LLMClient
from unidomain.llm.errors import LLMAuthError, LLMCallError, StructuredOutputError
from unidomain.llm.messages import image_from_array, system, user
from unidomain.llm.structured import REPAIR_PREFIX, StructuredStatus
from unidomain.testing.fakeserver import FakeOpenAIServer
from unidomain.testing.scripted import Reply

MakeClient = Callable[..., LLMClient]


class Step(BaseModel):
    action: str
    objects: list[str]


class Plan(BaseModel):
    steps: list[Step]
    done: bool


GOOD_PLAN = """Here's the plan as JSON:

```json
{
  "steps": [
    {"action": "open", "objects": ["drawer"]},
    {"action": "pick_up", "objects": ["spoon", "drawer"]},
  ],
  "done": true
}
```
"""


def test_text_call(fake_server: FakeOpenAIServer, make_client: MakeClient) -> None:
    fake_server.add("The red block is on the blue block.", match="What is stacked")
    client = make_client(temperature=0.4, max_tokens=77)
    resp = client.complete(
        [system("You describe scenes."), user("What is stacked?")],
        stage="verification",
        prompt_id="verify/1",
    )
    assert resp.text == "The red block is on the blue block."
    assert (resp.requests, resp.cached, resp.finish_reason) == (1, False, "stop")
    assert resp.tokens_out == 9 and resp.tokens_in > 0
    [seen] = fake_server.chat_requests
    assert seen.stage == "verification" and seen.prompt_id == "verify/1"
    assert seen.body["temperature"] == 0.4 and seen.body["max_tokens"] == 77
    assert seen.body["messages"][0] == {"role": "system", "content": "You describe scenes."}
    assert "response_format" not in seen.body
    assert fake_server.shape_errors == []


def test_image_call_sends_resized_data_url(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add("I see a gripper above a drawer.")
    frame = np.zeros((480, 640, 3), np.uint8)
    frame[100:200, 100:300] = (255, 0, 0)
    client = make_client(image_max_side=320)
    part = image_from_array(frame, max_side=client.config.image_max_side)
    resp = client.complete([user("Describe keyframe 3.", part)], stage="proposal")
    assert resp.text == "I see a gripper above a drawer."
    [seen] = fake_server.chat_requests
    content = seen.messages[0]["content"]
    assert content[0] == {"type": "text", "text": "Describe keyframe 3."}
    url = content[1]["image_url"]["url"]
    assert url.startswith("data:image/png;base64,")
    image = Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1])))
    assert image.size == (320, 240)
    assert image.getpixel((100, 70)) == (255, 0, 0)
    assert fake_server.shape_errors == []


def test_json_call_uses_response_format(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add(GOOD_PLAN)
    result = make_client().complete_json(
        "Plan: take the spoon out of the drawer.", Plan, stage="grounding", prompt_id="plan/spoon"
    )
    assert result.value.steps[1] == Step(action="pick_up", objects=["spoon", "drawer"])
    assert (result.status, result.attempts, result.problems) == (StructuredStatus.OK, 1, ())
    [seen] = fake_server.chat_requests
    assert seen.body["response_format"] == {"type": "json_object"}
    assert "JSON Schema" in seen.messages[0]["content"]
    assert '"steps"' in seen.messages[0]["content"]  # the schema itself is in the prompt


def test_json_schema_mode(fake_server: FakeOpenAIServer, make_client: MakeClient) -> None:
    fake_server.add(GOOD_PLAN)
    make_client(json_mode="json_schema").complete_json("Plan it.", Plan)
    fmt = fake_server.chat_requests[0].body["response_format"]
    assert fmt["type"] == "json_schema" and fmt["json_schema"]["name"] == "Plan"
    assert fmt["json_schema"]["schema"]["required"] == ["steps", "done"]
    assert fake_server.shape_errors == []


def test_malformed_json_then_valid_quotes_the_parse_error(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    malformed = (
        'Sure, here you go:\n```json\n{"steps": [{"action": "open" "objects": '
        '["drawer"]}], "done": false}\n```'
    )
    fake_server.add(malformed, GOOD_PLAN)
    result = make_client().complete_json("Plan: open the drawer.", Plan, prompt_id="plan/open")
    assert result.value.done is True and len(result.value.steps) == 2
    assert result.status is StructuredStatus.REPAIRED and result.attempts == 2
    first, second = fake_server.chat_requests
    # The follow-up turn repeats the bad answer and quotes exactly what was wrong.
    assert second.messages[-2] == {"role": "assistant", "content": malformed}
    repair = second.messages[-1]["content"]
    assert repair.startswith(REPAIR_PREFIX)
    assert "invalid JSON at line 3, column 30 of the answer: Expecting ',' delimiter" in repair
    assert '"open" "objects"' in repair
    assert result.problems[0] in repair
    assert second.prompt_id == "plan/open#repair1"
    assert second.messages[: len(first.messages)] == first.messages


def test_wrong_schema_then_valid_names_the_fields(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    wrong = '{"steps": [{"verb": "open", "objects": "drawer"}], "done": "not yet"}'
    fake_server.add(wrong, GOOD_PLAN)
    result = make_client().complete_json("Plan.", Plan)
    assert result.attempts == 2
    repair = fake_server.chat_requests[1].messages[-1]["content"]
    assert "`steps[0].action`: Field required" in repair
    assert "`steps[0].objects`: Input should be a valid list (got 'drawer')" in repair
    assert "`done`: Input should be a valid boolean" in repair


def test_truncated_answer_is_reported_as_cut_off(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add(Reply.truncated('```json\n{"steps": [{"action": "open", "obj'), GOOD_PLAN)
    result = make_client().complete_json("Plan.", Plan)
    assert result.attempts == 2
    repair = fake_server.chat_requests[1].messages[-1]["content"]
    assert "cut off by the output token limit" in repair and "shorter" in repair


def test_json_attempts_are_bounded(fake_server: FakeOpenAIServer, make_client: MakeClient) -> None:
    fake_server.add("I cannot produce JSON for this, sorry.", repeat_last=True)
    with pytest.raises(StructuredOutputError, match="after 3 attempt") as info:
        make_client(json_attempts=3).complete_json("Plan.", Plan, stage="revision")
    assert len(fake_server.chat_requests) == 3
    assert len(info.value.problems) == 3 and info.value.stage == "revision"


def test_rejected_response_format_falls_back_to_prompt(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.accept_response_format = False
    fake_server.add(GOOD_PLAN, GOOD_PLAN)
    client = make_client()
    assert client.complete_json("Plan A.", Plan).value.done
    first, second = fake_server.requests
    assert first.status == 400 and "response_format" in first.body
    assert second.status == 200 and "response_format" not in second.body
    assert "JSON Schema" in second.messages[0]["content"]  # instructions stay in the prompt
    # The client remembers: the next JSON call goes straight to the prompt-only form.
    assert client.complete_json("Plan B.", Plan).value.done
    assert len(fake_server.requests) == 3


@pytest.mark.parametrize(
    ("fault", "name"),
    [
        (Reply.error(500), "500"),
        (Reply.error(503, "overloaded"), "503"),
        (Reply.error(429), "429 without Retry-After"),
        (Reply.dropped(), "dropped connection"),
        (Reply.broken_body(), "truncated body"),
        (Reply.answer("too late", delay_s=1.3), "latency past the timeout"),
    ],
)
def test_transient_faults_are_survived(
    fake_server: FakeOpenAIServer, make_client: MakeClient, fault: Reply, name: str
) -> None:
    fake_server.add(fault, fault, "Recovered answer.")
    resp = make_client(timeout=1.0).complete(f"fault: {name}")
    assert resp.text == "Recovered answer."
    assert resp.requests == 3
    assert len(fake_server.chat_requests) == 3


def test_latency_below_the_timeout_is_just_slow(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add(Reply.answer("slow but fine", delay_s=0.3))
    started = time.monotonic()
    resp = make_client(timeout=2.0).complete("slow")
    assert resp.text == "slow but fine" and resp.requests == 1
    assert time.monotonic() - started >= 0.3


def test_retry_after_is_honoured(fake_server: FakeOpenAIServer, make_client: MakeClient) -> None:
    fake_server.add(Reply.error(429, retry_after=0.5), "ok")
    started = time.monotonic()
    resp = make_client(backoff_base=0.0).complete("rate limited")
    assert resp.requests == 2
    first, second = fake_server.chat_requests
    assert second.at - first.at >= 0.5
    assert time.monotonic() - started >= 0.5


def test_retry_after_beyond_the_cap_fails_at_once(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add(Reply.error(429, retry_after=3600), "never")
    with pytest.raises(LLMCallError, match="HTTP 429") as info:
        make_client(retry_after_max=60).complete("quota gone")
    assert info.value.attempts == 1 and len(fake_server.chat_requests) == 1


def test_retries_are_bounded(fake_server: FakeOpenAIServer, make_client: MakeClient) -> None:
    fake_server.add(Reply.error(500), repeat_last=True)
    with pytest.raises(LLMCallError, match="after 4 attempt") as info:
        make_client(max_attempts=4).complete(
            "always broken", stage="fusion_judge", prompt_id="judge/7"
        )
    assert info.value.attempts == 4 and info.value.status == 500
    assert "stage 'fusion_judge', prompt 'judge/7'" in str(info.value)
    assert len(fake_server.chat_requests) == 4


@pytest.mark.parametrize("status", [400, 404, 422])
def test_no_retry_on_client_errors(
    fake_server: FakeOpenAIServer, make_client: MakeClient, status: int
) -> None:
    fake_server.add(Reply.error(status, "model 'x' does not exist"), "unreachable")
    with pytest.raises(LLMCallError, match=f"not retried.*HTTP {status}") as info:
        make_client().complete("bad request")
    assert info.value.attempts == 1 and len(fake_server.chat_requests) == 1


def test_no_retry_on_bad_key(make_client: MakeClient, monkeypatch: pytest.MonkeyPatch) -> None:
    from unidomain.testing.fakeserver import fake_openai_server

    with fake_openai_server(api_key="sk-right-key-000000") as server:
        monkeypatch.setenv("OPENAI_API_KEY", "sk-wrong-key-123456789")
        server.add("unreachable")
        from unidomain.testing.fakeserver import client_for

        client = client_for(server, make_client().config.cache_dir)
        with pytest.raises(LLMAuthError, match="HTTP 401") as info:
            client.complete("hello")
        assert info.value.exit_code == 2
        assert "sk-wrong-key" not in str(info.value)
        assert len(server.chat_requests) == 1 and not server.chat_requests[0].auth_ok


@pytest.mark.usefixtures("fake_server")
def test_no_reply_scripted_is_a_clear_error(make_client: MakeClient) -> None:
    with pytest.raises(LLMCallError, match="no scripted reply for stage 'grouping'"):
        make_client().complete("unscripted", stage="grouping")


def test_stage_routing(fake_server: FakeOpenAIServer, make_client: MakeClient) -> None:
    fake_server.add("proposal answer", stage="proposal")
    fake_server.add("revision answer", stage="revision")
    client = make_client()
    assert client.complete("Revise.", stage="revision").text == "revision answer"
    assert client.complete("Propose.", stage="proposal").text == "proposal answer"
    # The stage is not part of the cache key: same model and messages, same answer.
    assert client.complete("Propose.", stage="revision").cached


def test_async_batch_respects_concurrency_limit(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    for i in range(6):
        fake_server.add(Reply.answer(f"answer {i}", delay_s=0.15), match=f"question {i}$")
    client = make_client(max_concurrency=2)

    async def batch() -> list[str]:
        calls = [client.acomplete(f"question {i}", stage="proposal") for i in range(6)]
        return [r.text for r in await asyncio.gather(*calls)]

    started = time.monotonic()
    assert asyncio.run(batch()) == [f"answer {i}" for i in range(6)]
    assert fake_server.max_in_flight == 2
    assert time.monotonic() - started >= 3 * 0.15


def test_threads_share_the_concurrency_limit(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    from concurrent.futures import ThreadPoolExecutor

    fake_server.add(Reply.answer("ok", delay_s=0.1), repeat_last=True)
    client = make_client(max_concurrency=3)
    with ThreadPoolExecutor(8) as pool:
        texts = list(pool.map(lambda i: client.complete(f"q{i}").text, range(8)))
    assert texts == ["ok"] * 8
    assert fake_server.max_in_flight == 3


def test_requests_per_minute_spaces_request_starts(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add("ok", repeat_last=True)
    client = make_client(requests_per_minute=300, max_concurrency=4)  # one per 0.2 s

    async def batch() -> None:
        await asyncio.gather(*[client.acomplete(f"q{i}") for i in range(4)])

    started = time.monotonic()
    asyncio.run(batch())
    assert time.monotonic() - started >= 0.6
    starts = sorted(r.at for r in fake_server.chat_requests)
    # Without the limit all four arrive within milliseconds; with it, the fourth leaves the
    # client 0.6 s after the first did, so it reaches the (in-process) server no sooner. The
    # first arrival may itself be late on a loaded machine: measure from the batch's start.
    assert len(starts) == 4 and starts[-1] - started >= 0.6


def test_rate_schedule_is_shared_and_exact() -> None:
    from unidomain.llm.limits import RequestLimiter

    limiter = RequestLimiter(max_concurrency=2, rpm=120)  # one start per 0.5 s
    waits = [limiter._reserve() for _ in range(4)]
    assert waits[0] == 0.0
    for i, wait in enumerate(waits[1:], start=1):
        assert 0.5 * i - 0.05 <= wait <= 0.5 * i
    assert RequestLimiter(max_concurrency=2)._reserve() == 0.0  # no rate limit


def test_async_json_repair(fake_server: FakeOpenAIServer, make_client: MakeClient) -> None:
    fake_server.add('{"steps": [], "done": maybe}', GOOD_PLAN)
    result = asyncio.run(make_client().acomplete_json("Plan.", Plan))
    assert result.attempts == 2 and result.value.done
    assert "Expecting value" in fake_server.chat_requests[1].messages[-1]["content"]


def test_async_faults_are_retried(fake_server: FakeOpenAIServer, make_client: MakeClient) -> None:
    fake_server.add(
        Reply.error(429, retry_after=0.2), Reply.dropped(), Reply.error(502), "async answer"
    )
    resp = asyncio.run(make_client().acomplete("async please", stage="baselines.saycan"))
    assert (resp.text, resp.requests) == ("async answer", 4)
    assert [r.status for r in fake_server.chat_requests] == [429, 0, 502, 200]
    assert fake_server.chat_requests[0].stage == "baselines.saycan"


def test_async_client_error_is_not_retried(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add(Reply.error(401, "Invalid authentication."), "unreachable")
    with pytest.raises(LLMAuthError):
        asyncio.run(make_client().acomplete("hello"))
    assert len(fake_server.chat_requests) == 1


def test_backoff_grows_is_capped_and_jittered() -> None:
    import random

    from unidomain.llm.errors import TransportError
    from unidomain.llm.retry import RetryPolicy

    policy = RetryPolicy(max_attempts=10, base=1.0, max_delay=8.0, jitter=0.5)
    rng = random.Random(0)
    transient = TransportError("HTTP 500", retryable=True, status=500)
    for attempt, nominal in [(1, 1.0), (2, 2.0), (3, 4.0), (4, 8.0), (6, 8.0)]:
        delays = [policy.delay(attempt, transient, rng) for _ in range(200)]
        assert all(nominal * 0.5 <= d <= nominal for d in delays)
        assert max(delays) - min(delays) > nominal * 0.3  # really jittered
    told = TransportError("HTTP 429", retryable=True, status=429, retry_after=2.5)
    assert policy.delay(1, told, rng) == 2.5
    assert policy.should_retry(9, transient) and not policy.should_retry(10, transient)
    assert not policy.should_retry(1, TransportError("HTTP 400", retryable=False, status=400))


def test_null_content_is_retried_then_answered(
    fake_server: FakeOpenAIServer, make_client: MakeClient
) -> None:
    fake_server.add(Reply.null(), "second time lucky")
    resp = make_client().complete("say something")
    assert (resp.text, resp.requests) == ("second time lucky", 2)


def test_null_content_from_a_script_fails_clearly() -> None:
    from unidomain.llm.config import LLMConfig
    from unidomain.testing.scripted import ScriptedBackend

    backend = ScriptedBackend([Reply.null(), Reply.null()])
    config = LLMConfig(cache_mode="off", max_attempts=2, backoff_base=0.0)
    with LLMClient(config, backend=backend) as client, pytest.raises(LLMCallError) as info:
        client.complete("anything?")
    assert str(info.value).endswith(
        "after 2 attempt(s): the server's answer has no text (message content is null)"
    )
    assert Reply.from_json({"null_content": True}, "script") == Reply.null()


def test_the_answer_limit_is_fitted_to_the_models_context(
    fake_server: FakeOpenAIServer, tmp_path: Path
) -> None:
    from unidomain.llm.client import MIN_ANSWER_TOKENS
    from unidomain.llm.config import LLMConfig
    from unidomain.llm.errors import ContextOverflowError

    fake_server.add("ok", repeat_last=True)

    def client(length: int | None) -> LLMClient:
        config = LLMConfig(
            base_url=fake_server.base_url,
            model=fake_server._state.model,
            cache_dir=tmp_path / f"c{length}",
            context_length=length,
            max_tokens=2000,
        )
        return LLMClient(config)

    prompt = "word " * 700  # 3,500 characters: about 1,100 tokens with the margin
    with client(None) as c:
        c.complete(prompt, stage="ask", prompt_id="free")
    with client(2000) as c:
        c.complete(prompt, stage="ask", prompt_id="fitted")
        with pytest.raises(ContextOverflowError, match="no room for an answer") as err:
            c.complete("word " * 2000, stage="ask", prompt_id="too-long")
    sent = {r.prompt_id: r.body for r in fake_server.chat_requests}
    assert sent["free"]["max_tokens"] == 2000
    assert MIN_ANSWER_TOKENS <= sent["fitted"]["max_tokens"] < 2000 - 1000
    assert "too-long" not in sent  # never sent
    assert err.value.attempts == 0
