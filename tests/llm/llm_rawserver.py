"""A hostile HTTP server on a raw socket (127.0.0.1): trickles, resets, half-closes, floods, echoes.

Each accepted connection reads one request and then does what `behaviour` names; the server
records every request's raw bytes so tests can see what the client sent.
"""

from __future__ import annotations

import json
import socket
import struct
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

Behaviour = Callable[["RawServer", socket.socket, bytes], None]


def _read_request(conn: socket.socket) -> bytes:
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = conn.recv(65536)
        if not chunk:
            return data
        data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    length = 0
    for line in head.split(b"\r\n")[1:]:
        name, _, value = line.partition(b":")
        if name.strip().lower() == b"content-length":
            length = int(value.strip())
    while len(body) < length:
        chunk = conn.recv(65536)
        if not chunk:
            break
        body += chunk
    return head + b"\r\n\r\n" + body


def response(status: int, body: bytes, *, length: int | None = None) -> bytes:
    """An HTTP/1.1 response with a JSON content type (and `length` as Content-Length).

    It says `Connection: close` because the server closes every connection after one answer;
    without it the client may send its next request on a connection the server is closing,
    and gets a reset (a race, seen once in CI).
    """
    reason = {200: "OK", 500: "Internal Server Error"}.get(status, "Status")
    head = (
        f"HTTP/1.1 {status} {reason}\r\nContent-Type: application/json\r\n"
        f"Content-Length: {len(body) if length is None else length}\r\n"
        "Connection: close\r\n\r\n"
    )
    return head.encode() + body


def completion(content: str | None) -> bytes:
    """A chat completion body whose message content is `content` (None: JSON null)."""
    return json.dumps(
        {
            "id": "raw-1",
            "object": "chat.completion",
            "created": 0,
            "model": "raw-model",
            "choices": [
                {
                    "index": 0,
                    "finish_reason": "stop",
                    "message": {"role": "assistant", "content": content},
                }
            ],
            "usage": {"prompt_tokens": 3, "completion_tokens": 4, "total_tokens": 7},
        }
    ).encode()


class RawServer:
    """Accepts connections in a thread; `behaviour(server, conn, request)` answers each."""

    def __init__(self, behaviour: Behaviour) -> None:
        self.behaviour = behaviour
        self.requests: list[bytes] = []
        self.stopping = threading.Event()
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._sock.bind(("127.0.0.1", 0))
        self._sock.listen(16)
        self._sock.settimeout(0.1)
        self._thread = threading.Thread(target=self._serve, daemon=True)

    @property
    def base_url(self) -> str:
        """`http://127.0.0.1:<port>/v1`."""
        return f"http://127.0.0.1:{self._sock.getsockname()[1]}/v1"

    def _serve(self) -> None:
        while not self.stopping.is_set():
            try:
                conn, _ = self._sock.accept()
            except (TimeoutError, OSError):
                continue
            threading.Thread(target=self._handle, args=(conn,), daemon=True).start()

    def _handle(self, conn: socket.socket) -> None:
        try:
            request = _read_request(conn)
            self.requests.append(request)
            self.behaviour(self, conn, request)
        except OSError:
            pass  # the client gave up: that is what most behaviours provoke
        finally:
            conn.close()

    def start(self) -> RawServer:
        """Serve in a daemon thread."""
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop accepting and let every behaviour loop end."""
        self.stopping.set()
        self._thread.join(timeout=2.0)
        self._sock.close()


@contextmanager
def raw_server(behaviour: Behaviour) -> Iterator[RawServer]:
    """Run a RawServer for a `with` block."""
    server = RawServer(behaviour).start()
    try:
        yield server
    finally:
        server.stop()


# -- behaviours --------------------------------------------------------------------------------
def trickle_body(server: RawServer, conn: socket.socket, _request: bytes) -> None:
    """Headers at once, then the body one byte every 0.2 s (forever, until the client leaves)."""
    body = completion("never finished " * 1000)
    conn.sendall(response(200, b"", length=len(body)))
    for byte in body:
        if server.stopping.wait(0.2):
            return
        conn.sendall(bytes([byte]))


def trickle_headers(server: RawServer, conn: socket.socket, _request: bytes) -> None:
    """The status line and headers one byte every 0.2 s, padded by an endless header."""
    head = b"HTTP/1.1 200 OK\r\nX-Padding: " + b"a" * 100000
    for byte in head:
        if server.stopping.wait(0.2):
            return
        conn.sendall(bytes([byte]))


def reset(_server: RawServer, conn: socket.socket, _request: bytes) -> None:
    """Abort the connection with a TCP reset instead of answering."""
    conn.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))


def half_close(server: RawServer, conn: socket.socket, _request: bytes) -> None:
    """Close the sending side without a byte of answer, keep the socket open a while."""
    conn.shutdown(socket.SHUT_WR)
    server.stopping.wait(3.0)


def huge_body(server: RawServer, conn: socket.socket, _request: bytes) -> None:
    """A 200 announcing 1 GB and sending as fast as the client reads."""
    conn.sendall(response(200, b'{"choices": [{"message": {"content": "', length=10**9))
    chunk = b"x" * 65536
    while not server.stopping.is_set():
        conn.sendall(chunk)


def echo_headers_500(_server: RawServer, conn: socket.socket, request: bytes) -> None:
    """HTTP 500 whose error message quotes every request header (Authorization included)."""
    head = request.partition(b"\r\n\r\n")[0].decode("latin-1")
    key = ""
    for line in head.split("\r\n"):
        if line.lower().startswith("authorization:"):
            key = line.split()[-1]
    message = f"internal error handling {head!r}; the key was {key}"
    conn.sendall(response(500, json.dumps({"error": {"message": message}}).encode()))


def echo_key_200(_server: RawServer, conn: socket.socket, request: bytes) -> None:
    """A normal answer that repeats the caller's key (a server that leaks it back)."""
    head = request.partition(b"\r\n\r\n")[0].decode("latin-1")
    key = next(
        (line.split()[-1] for line in head.split("\r\n") if line.lower().startswith("authoriz")),
        "",
    )
    conn.sendall(response(200, completion(f"Your key is {key}. Hello!")))


def null_content(_server: RawServer, conn: socket.socket, _request: bytes) -> None:
    """A well-formed completion whose message content is null."""
    conn.sendall(response(200, completion(None)))


def answer_of(size: int) -> Behaviour:
    """A normal answer of `size` characters."""

    def behave(_server: RawServer, conn: socket.socket, _request: bytes) -> None:
        conn.sendall(response(200, completion("y" * size)))

    return behave


def wait_then(seconds: float, then: Behaviour) -> Behaviour:
    """Sleep `seconds` (a slow but honest server), then behave as `then`."""

    def behave(server: RawServer, conn: socket.socket, request: bytes) -> None:
        time.sleep(seconds)
        then(server, conn, request)

    return behave
