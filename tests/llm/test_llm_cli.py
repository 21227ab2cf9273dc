"""`unidomain llm ask` and the doctor section, run through the real CLI entry point."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from llm_testutil import call_main, clean_env, run_cli
from PIL import Image

from unidomain.llm.config import CACHE_FILENAME
from unidomain.llm.fakeserver import FakeOpenAIServer, fake_openai_server
from unidomain.llm.scripted import Reply


def test_must_show_429_then_500_then_success_then_cache_hit(
    fake_server: FakeOpenAIServer, tmp_path: Path
) -> None:
    fake_server.add(
        Reply.error(429, retry_after=1), Reply.error(500), "Hi! How can I help you today?"
    )
    env = clean_env(
        OPENAI_BASE_URL=fake_server.base_url,
        UNIDOMAIN_CACHE_DIR=str(tmp_path),
        UNIDOMAIN_LLM_BACKOFF_BASE="0.05",
    )
    started = time.monotonic()
    first = run_cli(["llm", "ask", "hi", "--json"], env)
    assert first.returncode == 0, first.stderr.decode()
    out = json.loads(first.stdout)
    assert out["answer"] == "Hi! How can I help you today?"
    assert (out["cached"], out["requests"]) == (False, 3)
    assert [r.status for r in fake_server.chat_requests] == [429, 500, 200]
    gap = fake_server.chat_requests[1].at - fake_server.chat_requests[0].at
    assert gap >= 1.0  # Retry-After: 1 was honoured
    assert time.monotonic() - started >= 1.0

    second = run_cli(["llm", "ask", "hi", "--json"], env)
    assert second.returncode == 0, second.stderr.decode()
    again = json.loads(second.stdout)
    assert again["answer"] == out["answer"]
    assert (again["cached"], again["requests"]) == (True, 0)
    assert len(fake_server.requests) == 3  # zero new requests

    plain = run_cli(["llm", "ask", "hi"], env)
    assert plain.stdout == b"Hi! How can I help you today?\n"


def test_image_answer_json_and_replay_byte_for_byte(
    fake_server: FakeOpenAIServer,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    image = tmp_path / "scene.png"
    pixels = np.zeros((600, 800, 3), np.uint8)
    pixels[:, 400:] = (30, 160, 60)
    Image.fromarray(pixels).save(image)
    fake_server.add(
        "The left half is black; the right half looks like a green table.  ", match="Describe"
    )
    fake_server.add(
        'Here are the objects:\n```json\n{"objects": ["table", "cloth",],\n'
        '"count": 2}\n```\nAnything else?',
        match="objects",
    )
    run = tmp_path / "run"
    env = clean_env(
        UNIDOMAIN_LLM_BASE_URL=fake_server.base_url,
        UNIDOMAIN_CACHE_DIR=str(tmp_path / "cache"),
        UNIDOMAIN_LLM_IMAGE_MAX_SIDE="256",
    )
    describe = [
        "llm",
        "ask",
        "Describe this scene.",
        "--image",
        str(image),
        "--stage",
        "proposal",
        "--run-dir",
        str(run),
    ]
    objects = ["llm", "ask", "List the objects.", "--answer-json", "--stage", "grounding"]
    recorded = [run_cli(describe, env), run_cli(objects, env)]
    for proc in recorded:
        assert proc.returncode == 0, proc.stderr.decode()
    assert json.loads(recorded[1].stdout) == {"count": 2, "objects": ["table", "cloth"]}
    seen = fake_server.chat_requests
    assert len(seen) == 2 and fake_server.shape_errors == []
    assert seen[0].stage == "proposal"
    assert seen[0].messages[0]["content"][1]["image_url"]["url"].startswith("data:image/png")
    assert seen[1].body["response_format"] == {"type": "json_object"}
    trace = [json.loads(x) for x in (run / "trace.jsonl").read_text().splitlines()]
    assert [x["stage"] for x in trace] == ["proposal"]
    assert json.loads((run / "summary.json").read_text())["llm"]["calls"] == 1

    cache = tmp_path / "cache" / CACHE_FILENAME
    # Same settings (the image size is part of the request), but the cache alone answers
    # (replayed in this process, compared with the recording processes' bytes).
    replay_env = {
        "UNIDOMAIN_LLM_BASE_URL": fake_server.base_url,
        "UNIDOMAIN_LLM_IMAGE_MAX_SIDE": "256",
    }
    replayed = [
        call_main([*describe[:-2], "--llm", f"replay:{cache}"], replay_env, monkeypatch, capsys),
        call_main([*objects, "--llm", f"replay:{cache.parent}"], replay_env, monkeypatch, capsys),
    ]
    for (code, out, err), want in zip(replayed, recorded, strict=True):
        assert code == 0, err
        assert out.encode() == want.stdout
    assert len(fake_server.requests) == 2  # replay made no HTTP request

    code, _, err = call_main(
        ["llm", "ask", "Something new.", "--stage", "revision", "--llm", f"replay:{cache}"],
        replay_env,
        monkeypatch,
        capsys,
    )
    assert code == 2
    err = err.strip()
    assert err.startswith("error: ") and len(err.splitlines()) == 1
    assert "stage 'revision'" in err and "prompt '" in err


def test_clear_errors(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    env = {"UNIDOMAIN_CACHE_DIR": str(tmp_path)}

    def cli(*args: str) -> tuple[int, str]:
        code, _, err = call_main(list(args), env, monkeypatch, capsys)
        assert "Traceback" not in err
        return code, err.strip()

    code, err = cli("llm", "ask", "hi", "--llm", "off")
    assert code == 2 and err.startswith("error: stage 'ask' (prompt '")
    assert err.endswith(
        "') needs a model, but the LLM layer is off (--llm off); choose a backend with --llm"
    )
    bad = tmp_path / "bad.toml"
    bad.write_text("[llm]\ntemperature = 'warm'\n")
    assert cli("llm", "ask", "hi", "--config", str(bad)) == (
        2,
        f"error: {bad}: [llm]: temperature: expected a number, got 'warm'",
    )
    code, err = cli("llm", "ask", "hi", "--llm", f"replay:{tmp_path}/none.sqlite")
    assert code == 2 and "none.sqlite: replay cache not found" in err
    code, err = cli(
        "llm",
        "ask",
        "hi",
        "--image",
        str(tmp_path / "nope.png"),
        "--base-url",
        "http://127.0.0.1:9/v1",
    )
    assert code == 2 and "nope.png: no such file" in err
    code, err = cli("llm", "ask", "hi", "--base-url", "https://api.example.com/v1")
    assert code == 2
    assert err == (
        "error: no API key for https://api.example.com/v1: set $OPENAI_API_KEY"
        " (or point api_key_env at the variable that holds it)"
    )
    code, err = cli("llm", "ask", "hi", "--cache-mode", "sometimes")
    assert code == 2 and "--cache-mode: cache_mode: expected one of read-write" in err


def test_endpoint_down_is_one_quick_retry_then_a_clear_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    with fake_openai_server() as server:
        url = server.base_url  # a port that is free again once the server stops
    # Default retry settings (6 attempts, 1 s backoff): a refusal must still end at once.
    env = {"UNIDOMAIN_CACHE_DIR": str(tmp_path)}
    started = time.monotonic()
    code, _, err = call_main(["llm", "ask", "hi", "--base-url", url], env, monkeypatch, capsys)
    assert time.monotonic() - started < 2.0
    assert code == 1
    last = err.strip().splitlines()[-1]
    assert last.startswith("error: LLM call failed for stage 'ask'")
    assert last.endswith(
        f"after 2 attempt(s): cannot connect to {url}: connection refused; is the server running?"
    )


def test_scripted_backend_from_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "script.json"
    script.write_text(
        json.dumps(
            {
                "rules": [
                    {"stage": "ask", "match": "capital", "replies": ["Paris, of course."]},
                    {"replies": [{"status": 500}, "fallback answer"]},
                ]
            }
        )
    )
    env = {"UNIDOMAIN_CACHE_DIR": str(tmp_path), "UNIDOMAIN_LLM_BACKOFF_BASE": "0.01"}
    spec = f"scripted:{script}"
    code, out, _ = call_main(
        ["llm", "ask", "What is the capital of France?", "--llm", spec, "--cache-mode", "off"],
        env,
        monkeypatch,
        capsys,
    )
    assert (code, out) == (0, "Paris, of course.\n")
    code, out, _ = call_main(
        ["llm", "ask", "Anything?", "--llm", spec, "--json", "--cache-mode", "off"],
        env,
        monkeypatch,
        capsys,
    )
    answer = json.loads(out)
    assert (code, answer["answer"], answer["requests"]) == (0, "fallback answer", 2)
    script.write_text('{"rules": [{"replies": "not a list"}]}')
    code, _, err = call_main(["llm", "ask", "x", "--llm", spec], env, monkeypatch, capsys)
    assert code == 2 and err.strip() == f'error: {script}: rule 1: needs a "replies" list'


def test_doctor_shows_config_without_key_and_pings(
    fake_server: FakeOpenAIServer,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    key = "sk-doctor-secret-4242424242"
    env = {
        "OPENAI_BASE_URL": fake_server.base_url,
        "OPENAI_API_KEY": key,
        "UNIDOMAIN_CACHE_DIR": str(tmp_path),
        "UNIDOMAIN_LLM_MODEL": "fake-model",
    }
    code, out, err = call_main(["doctor", "--json", "--ping"], env, monkeypatch, capsys)
    assert code == 0, err
    assert key not in out
    llm = json.loads(out)["llm"]
    assert llm["ok"] is True and llm["api_key_set"] is True
    assert llm["base_url"] == fake_server.base_url and llm["model"] == "fake-model"
    assert llm["ping"].startswith("ok in ") and llm["model_listed"] is True
    # The ping lists the models, then probes the structured-output forms (tiny, cached calls).
    assert fake_server.requests[0].path == "/v1/models"
    probes = fake_server.chat_requests
    assert [r.stage for r in probes] == ["probe"] * len(probes) and 1 <= len(probes) <= 3
    assert set(llm["structured_output"]["tried"]) <= {
        "json_schema",
        "json_object_schema",
        "json_object",
    }
    code, out, _ = call_main(["doctor"], env, monkeypatch, capsys)
    assert code == 0 and "api_key_set" in out and key not in out


@pytest.mark.slow  # ~10 s; tests/test_readme.py runs every docs block by default
def test_docs_llm_page_runs(tmp_path: Path) -> None:
    """docs/llm.md's shell block runs as written (the server picks a free port; fresh HOME)."""
    page = (Path(__file__).resolve().parents[2] / "docs" / "llm.md").read_text()
    block = re.findall(r"```bash\n(.*?)\n```\n", page, re.S)[0]
    # The picture the page names, wherever it says it is (scene.png, data/demo/scene.png).
    for image in re.findall(r"--image (\S+)", block):
        (tmp_path / image).parent.mkdir(parents=True, exist_ok=True)
        Image.new("RGB", (640, 480), (90, 60, 30)).save(tmp_path / image)
    script = "set -euo pipefail\ntrap 'kill $(jobs -p) 2>/dev/null || true' EXIT\n" + block
    path = f"{Path(sys.executable).parent}:{os.environ.get('PATH', '/usr/bin:/bin')}"
    env = clean_env(HOME=str(tmp_path), PATH=path)
    proc = subprocess.run(
        ["bash", "-c", script],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout
    # The fake server printed its URL (a free port) first, into the file the page names.
    (url,) = (tmp_path / "fakeserver.url").read_text().splitlines()
    assert re.fullmatch(r"http://127\.0\.0\.1:\d+/v1", url), url
    assert out.startswith("Hello from the fake server.\n{\n")
    assert '"cached": true' in out and '"requests": 0' in out
    assert '{\n  "objects": [\n    "cup",\n    "plate"\n  ]\n}' in out
    assert out.splitlines().count("Hello from the fake server.") == 3  # ask, image, replay
    assert (tmp_path / "out" / "ask" / "trace.jsonl").exists()
    assert (tmp_path / ".cache" / "unidomain" / CACHE_FILENAME).exists()
    assert "ok in" in out  # doctor's ping


def test_llm_off_never_answers_from_the_cache(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "script.json"
    script.write_text(json.dumps({"rules": [{"replies": ["Paris, of course."]}]}))
    env = {"UNIDOMAIN_CACHE_DIR": str(tmp_path)}
    ask = ["llm", "ask", "What is the capital of France?"]
    code, out, _ = call_main([*ask, "--llm", f"scripted:{script}"], env, monkeypatch, capsys)
    assert (code, out) == (0, "Paris, of course.\n")
    code, out, _ = call_main([*ask, "--llm", f"replay:{tmp_path}"], env, monkeypatch, capsys)
    assert (code, out) == (0, "Paris, of course.\n")  # the answer is in the cache
    code, out, err = call_main([*ask, "--llm", "off"], env, monkeypatch, capsys)
    assert code == 2 and out == "" and "needs a model, but the LLM layer is off" in err
