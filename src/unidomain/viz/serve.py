"""Serve a written explorer page on 127.0.0.1 until interrupted (Ctrl-C or SIGTERM)."""

from __future__ import annotations

import functools
import http.server
from collections.abc import Callable
from pathlib import Path


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: object) -> None:
        pass


def serve_folder(folder: Path, port: int, announce: Callable[[str], None]) -> None:
    """Serve `folder` at http://127.0.0.1:PORT/ (index.html); returns when interrupted.

    The interrupt (an exception from the CLI's signal handler) propagates after the socket
    is closed, so the command ends with its usual 130/143 exit code.
    """
    handler = functools.partial(_Quiet, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
    server.daemon_threads = True
    try:
        announce(f"http://127.0.0.1:{server.server_address[1]}/")
        server.serve_forever(poll_interval=0.2)
    finally:
        server.server_close()
