"""A fake OpenAI-compatible HTTP server on 127.0.0.1 for tests: scripted replies and faults.

Written on the standard library's http.server so tests need nothing beyond the package; it
speaks just enough of the protocol (`POST /v1/chat/completions`, `GET /v1/models`) for the
official client, checks the shape of every request and records what it saw.
"""

from __future__ import annotations

import base64
import binascii
import json
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import TYPE_CHECKING, Any

from unidomain.llm.backend import PROMPT_HEADER, STAGE_HEADER
from unidomain.testing.scripted import Reply, Script, count_tokens, payload_text, payload_tokens

if TYPE_CHECKING:
    from unidomain.llm.client import LLMClient

_ROLES = {"system", "user", "assistant", "tool", "developer"}
_IMAGE_MAGIC = {"image/png": b"\x89PNG\r\n\x1a\n", "image/jpeg": b"\xff\xd8\xff"}


def check_chat_request(body: Any) -> list[str]:
    """Problems with a chat completion request body (empty when it is well formed)."""
    if not isinstance(body, dict):
        return ["body is not a JSON object"]
    problems: list[str] = []
    if not isinstance(body.get("model"), str) or not body["model"]:
        problems.append("model: missing or not a string")
    messages = body.get("messages")
    if not isinstance(messages, list) or not messages:
        return [*problems, "messages: missing or empty"]
    for i, message in enumerate(messages):
        where = f"messages[{i}]"
        if not isinstance(message, dict):
            problems.append(f"{where}: not an object")
            continue
        if message.get("role") not in _ROLES:
            problems.append(f"{where}.role: {message.get('role')!r} is not a chat role")
        content = message.get("content")
        if isinstance(content, str):
            continue
        if not isinstance(content, list) or not content:
            problems.append(f"{where}.content: must be a string or a non-empty list of parts")
            continue
        for j, part in enumerate(content):
            problems.extend(_check_part(part, f"{where}.content[{j}]", message.get("role")))
    problems.extend(_check_response_format(body.get("response_format")))
    for name, kind in (
        ("temperature", (int, float)),
        ("max_tokens", int),
        ("max_completion_tokens", int),
        ("seed", int),
    ):
        if name in body and (not isinstance(body[name], kind) or isinstance(body[name], bool)):
            problems.append(f"{name}: wrong type {type(body[name]).__name__}")
    return problems


def _check_part(part: Any, where: str, role: Any) -> list[str]:
    if not isinstance(part, dict):
        return [f"{where}: not an object"]
    if part.get("type") == "text":
        return [] if isinstance(part.get("text"), str) else [f"{where}.text: not a string"]
    if part.get("type") != "image_url":
        return [f"{where}.type: {part.get('type')!r} is not text or image_url"]
    if role != "user":
        return [f"{where}: images are only allowed in user messages"]
    url = (part.get("image_url") or {}).get("url")
    if not isinstance(url, str):
        return [f"{where}.image_url.url: missing"]
    head, sep, data = url.partition(";base64,")
    if not sep or not head.startswith("data:image/"):
        return [f"{where}.image_url.url: not a base64 image data URL"]
    try:
        raw = base64.b64decode(data, validate=True)
    except (binascii.Error, ValueError):
        return [f"{where}.image_url.url: invalid base64"]
    magic = _IMAGE_MAGIC.get(head[len("data:") :])
    if magic is not None and not raw.startswith(magic):
        return [f"{where}.image_url.url: bytes are not {head[len('data:') :]}"]
    return []


def _check_response_format(fmt: Any) -> list[str]:
    if fmt is None:
        return []
    if not isinstance(fmt, dict) or fmt.get("type") not in ("text", "json_object", "json_schema"):
        return ["response_format.type: must be text, json_object or json_schema"]
    if fmt["type"] == "json_schema":
        spec = fmt.get("json_schema")
        if not isinstance(spec, dict) or not isinstance(spec.get("name"), str):
            return ["response_format.json_schema.name: missing"]
        if not isinstance(spec.get("schema"), dict):
            return ["response_format.json_schema.schema: missing or not an object"]
    return []


@dataclass(frozen=True)
class SeenRequest:
    """One request the server received."""

    method: str
    path: str
    body: Any
    stage: str | None
    prompt_id: str | None
    auth_ok: bool
    status: int
    at: float

    @property
    def messages(self) -> list[dict[str, Any]]:
        """The chat messages of the request (empty for other endpoints)."""
        if isinstance(self.body, dict) and isinstance(self.body.get("messages"), list):
            return self.body["messages"]
        return []

    @property
    def text(self) -> str:
        """All message text of the request."""
        return payload_text(self.body) if isinstance(self.body, dict) else ""


@dataclass
class _State:
    script: Script
    model: str
    api_key: str | None
    accept_response_format: bool
    latency_s: float = 0.0  # added to every chat answer (benchmarks: a model's fixed latency)
    requests: list[SeenRequest] = field(default_factory=list)
    shape_errors: list[str] = field(default_factory=list)
    in_flight: int = 0
    max_in_flight: int = 0
    lock: threading.Lock = field(default_factory=threading.Lock)


class _Handler(BaseHTTPRequestHandler):
    server: _Server
    protocol_version = "HTTP/1.1"
    _counted = False  # this request is in the in-flight total

    def log_message(self, format: str, *args: Any) -> None:  # keep test output clean
        pass

    def _send_json(self, status: int, obj: Any, headers: dict[str, str] | None = None) -> None:
        data = json.dumps(obj).encode()
        self._send_bytes(status, data, headers)

    def _send_bytes(self, status: int, data: bytes, headers: dict[str, str] | None = None) -> None:
        self._leave()  # before the answer leaves: its client cannot send a next call sooner
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        for name, value in (headers or {}).items():
            self.send_header(name, value)
        self.end_headers()
        self.wfile.write(data)

    def _leave(self) -> None:
        """Count this request out of the in-flight total, once."""
        if self._counted:
            self._counted = False
            with self.server.state.lock:
                self.server.state.in_flight -= 1

    def _error(
        self,
        status: int,
        message: str,
        headers: dict[str, str] | None = None,
        param: str | None = None,
    ) -> None:
        kind = {401: "authentication_error", 429: "rate_limit_error"}.get(
            status, "server_error" if status >= 500 else "invalid_request_error"
        )
        self._send_json(
            status,
            {"error": {"message": message, "type": kind, "param": param, "code": None}},
            headers,
        )

    def _record(self, body: Any, auth_ok: bool, status: int) -> None:
        state = self.server.state
        with state.lock:
            state.requests.append(
                SeenRequest(
                    self.command,
                    self.path,
                    body,
                    self.headers.get(STAGE_HEADER),
                    self.headers.get(PROMPT_HEADER),
                    auth_ok,
                    status,
                    time.monotonic(),
                )
            )

    def _auth_ok(self) -> bool:
        expected = self.server.state.api_key
        header = self.headers.get("Authorization", "")
        if expected is None:
            return header.startswith("Bearer ") and len(header) > len("Bearer ")
        return header == f"Bearer {expected}"

    def do_GET(self) -> None:
        state = self.server.state
        auth_ok = self._auth_ok()
        if self.path.rstrip("/") != "/v1/models":
            self._record(None, auth_ok, 404)
            self._error(404, f"unknown path {self.path}")
            return
        if not auth_ok:
            self._record(None, auth_ok, 401)
            self._error(401, "Invalid API key.")
            return
        self._record(None, auth_ok, 200)
        self._send_json(
            200,
            {
                "object": "list",
                "data": [{"id": state.model, "object": "model", "created": 0, "owned_by": "fake"}],
            },
        )

    def do_POST(self) -> None:
        state = self.server.state
        with state.lock:
            state.in_flight += 1
            state.max_in_flight = max(state.max_in_flight, state.in_flight)
        self._counted = True
        try:
            self._chat()
        except (BrokenPipeError, ConnectionResetError):
            pass  # the client gave up (timeout); nothing to answer
        finally:
            self._leave()

    def _chat(self) -> None:
        state = self.server.state
        length = int(self.headers.get("Content-Length") or 0)
        raw = self.rfile.read(length)
        try:
            body = json.loads(raw)
        except json.JSONDecodeError:
            body = None
        auth_ok = self._auth_ok()
        if self.path.rstrip("/") != "/v1/chat/completions":
            self._record(body, auth_ok, 404)
            self._error(404, f"unknown path {self.path}")
            return
        if not auth_ok:
            self._record(body, auth_ok, 401)
            # Echo the credential, as some real servers do, so tests can prove that the
            # client redacts it from every message it logs or stores.
            shown = self.headers.get("Authorization", "").removeprefix("Bearer ")
            self._error(401, f"Incorrect API key provided: {shown}.")
            return
        problems = check_chat_request(body)
        if problems:
            with state.lock:
                state.shape_errors.extend(problems)
            self._record(body, auth_ok, 400)
            self._error(400, "; ".join(problems))
            return
        if "response_format" in body and not state.accept_response_format:
            self._record(body, auth_ok, 400)
            self._error(
                400, "response_format is not supported by this model", param="response_format"
            )
            return
        stage = self.headers.get(STAGE_HEADER)
        reply = state.script.next_reply(stage, payload_text(body))
        if reply is None:
            self._record(body, auth_ok, 400)
            self._error(400, f"fake server: no scripted reply for stage {stage!r}")
            return
        self._record(body, auth_ok, 0 if reply.drop else reply.status)
        self._serve(reply, body)

    def _serve(self, reply: Reply, body: dict[str, Any]) -> None:
        wait = reply.delay_s + self.server.state.latency_s
        if wait:
            time.sleep(wait)
        if reply.drop:
            self.close_connection = True
            return
        if reply.status != 200:
            headers = {}
            if reply.retry_after is not None:
                headers["Retry-After"] = f"{reply.retry_after:g}"
            self._error(reply.status, reply.status_message(), headers)
            return
        state = self.server.state
        with state.lock:
            number = len(state.requests)
        completion = {
            "id": f"chatcmpl-fake-{number}",
            "object": "chat.completion",
            "created": 0,
            "model": state.model,
            "choices": [
                {
                    "index": 0,
                    "finish_reason": reply.finish_reason,
                    "message": {
                        "role": "assistant",
                        "content": None if reply.null_content else reply.text,
                    },
                }
            ],
            "usage": {
                "prompt_tokens": payload_tokens(body),
                "completion_tokens": count_tokens(reply.text),
                "total_tokens": payload_tokens(body) + count_tokens(reply.text),
            },
        }
        data = json.dumps(completion).encode()
        if reply.bad_body:
            data = data[: len(data) // 2]
        self._send_bytes(200, data)


class _Server(ThreadingHTTPServer):
    daemon_threads = True
    request_queue_size = 256  # a benchmark's burst of connections is queued, not refused
    state: _State

    def handle_error(self, request: Any, client_address: Any) -> None:
        pass  # dropped and timed-out connections are part of the tests


class FakeOpenAIServer:
    """Serves scripted chat completions on a free port of 127.0.0.1 in a background thread.

    `script` decides each reply (per stage via the X-Unidomain-Stage header, or per prompt
    pattern); `api_key` set makes the server demand exactly that key; with
    `accept_response_format=False` any request carrying `response_format` gets HTTP 400.
    """

    def __init__(
        self,
        script: Script | None = None,
        *,
        model: str = "fake-model",
        api_key: str | None = None,
        accept_response_format: bool = True,
        latency_s: float = 0.0,
    ) -> None:
        self._state = _State(script or Script(), model, api_key, accept_response_format, latency_s)
        self._server: _Server | None = None
        self._thread: threading.Thread | None = None

    # -- lifecycle ---------------------------------------------------------------------------
    def start(self) -> FakeOpenAIServer:
        """Bind a free port and serve in a daemon thread."""
        server = _Server(("127.0.0.1", 0), _Handler)
        server.state = self._state
        self._server = server
        self._thread = threading.Thread(
            target=server.serve_forever,
            kwargs={"poll_interval": 0.05},
            name="fake-openai-server",
            daemon=True,
        )
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop serving and release the port."""
        if self._server is not None:
            self._server.shutdown()
            self._server.server_close()
            self._server = None

    def __enter__(self) -> FakeOpenAIServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    # -- scripting ---------------------------------------------------------------------------
    @property
    def script(self) -> Script:
        """The reply script (add rules at any time)."""
        return self._state.script

    def add(
        self,
        *replies: Reply | str,
        stage: str | None = None,
        match: str | None = None,
        repeat_last: bool = False,
    ) -> FakeOpenAIServer:
        """Append a rule of replies; strings are answers."""
        self._state.script.add(*replies, stage=stage, match=match, repeat_last=repeat_last)
        return self

    @property
    def accept_response_format(self) -> bool:
        """Whether requests with `response_format` are served (else HTTP 400)."""
        return self._state.accept_response_format

    @accept_response_format.setter
    def accept_response_format(self, value: bool) -> None:
        self._state.accept_response_format = value

    # -- what it saw -------------------------------------------------------------------------
    @property
    def base_url(self) -> str:
        """`http://127.0.0.1:<port>/v1`."""
        if self._server is None:
            raise RuntimeError("the fake server is not running")
        return f"http://127.0.0.1:{self._server.server_address[1]}/v1"

    @property
    def requests(self) -> list[SeenRequest]:
        """Every request so far, in arrival order."""
        with self._state.lock:
            return list(self._state.requests)

    @property
    def chat_requests(self) -> list[SeenRequest]:
        """The chat completion requests so far."""
        return [r for r in self.requests if r.path.rstrip("/") == "/v1/chat/completions"]

    @property
    def shape_errors(self) -> list[str]:
        """Problems found in malformed requests."""
        with self._state.lock:
            return list(self._state.shape_errors)

    @property
    def max_in_flight(self) -> int:
        """The most chat requests that were being served at once."""
        return self._state.max_in_flight


@contextmanager
def fake_openai_server(script: Script | None = None, **kwargs: Any) -> Iterator[FakeOpenAIServer]:
    """Run a FakeOpenAIServer for the duration of a `with` block (use as a pytest fixture body)."""
    server = FakeOpenAIServer(script, **kwargs)
    server.start()
    try:
        yield server
    finally:
        server.stop()


def client_for(
    server: FakeOpenAIServer, cache_dir: Path, *, run_dir: Path | None = None, **settings: Any
) -> LLMClient:
    """An LLMClient pointed at `server` with a cache in `cache_dir` and fast retries.

    `settings` override any LLMConfig field (e.g. cache_mode, json_mode, timeout).
    """
    from unidomain.llm.client import LLMClient
    from unidomain.llm.config import LLMConfig

    values: dict[str, Any] = {
        "base_url": server.base_url,
        "model": server._state.model,
        "cache_dir": Path(cache_dir),
        "backoff_base": 0.01,
        "backoff_max": 0.05,
        "timeout": 5.0,
    }
    values.update(settings)
    return LLMClient(LLMConfig(**values), run_dir=run_dir)


def main(argv: list[str] | None = None) -> None:
    """`python -m unidomain.testing.fakeserver`: serve a script in the foreground (for demos)."""
    import argparse
    import sys

    from unidomain.errors import UnidomainError

    parser = argparse.ArgumentParser(
        prog="python -m unidomain.testing.fakeserver",
        description="A fake OpenAI-compatible server on 127.0.0.1 with scripted replies.",
    )
    parser.add_argument(
        "--port",
        type=int,
        default=0,
        help="port; 0 (the default) picks a free one. The first line of stdout is always the "
        "server's URL, http://127.0.0.1:PORT/v1, so a caller can read the port from it",
    )
    parser.add_argument("--script", type=Path, help="JSON script file of rules and replies")
    parser.add_argument(
        "--reply",
        default=None,
        help="answer every request not covered by the script with this text",
    )
    parser.add_argument("--model", default="fake-model", help="model id to report")
    parser.add_argument(
        "--latency", type=float, default=0.0, help="seconds added to every answer (default 0)"
    )
    args = parser.parse_args(argv)
    try:
        script = Script.load(args.script) if args.script else Script()
    except UnidomainError as exc:
        print(f"error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
    if args.reply is not None:
        script.add(args.reply, repeat_last=True)
    try:
        server = _Server(("127.0.0.1", args.port), _Handler)
    except OSError as exc:  # the port is taken (or not ours to bind): one line, exit 2
        print(
            f"error: cannot listen on 127.0.0.1:{args.port}: {exc.strerror or exc} "
            "(omit --port to pick a free one)",
            file=sys.stderr,
        )
        raise SystemExit(2) from None
    server.state = _State(script, args.model, None, True, args.latency)
    print(f"http://127.0.0.1:{server.server_address[1]}/v1", flush=True)
    try:
        server.serve_forever(poll_interval=0.2)
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()


if __name__ == "__main__":
    main()
