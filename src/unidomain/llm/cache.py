"""Content-addressed response cache in SQLite (WAL), shared safely by several processes."""

from __future__ import annotations

import hashlib
import json
import logging
import os
import sqlite3
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from unidomain.errors import InputError
from unidomain.llm.config import CacheMode

__all__ = ["CacheMode", "CachedAnswer", "ResponseCache", "request_key"]

log = logging.getLogger("unidomain.llm")
SCHEMA_VERSION = 1
# An entry records either an answer or the fact that the server refused `response_format`,
# so a replay takes the same fallback path as the recorded run.
KIND_ANSWER = "answer"
KIND_REJECTED = "rejected_response_format"


def canonical_json(value: Any) -> str:
    """Key-sorted, compact JSON: the same value always gives the same text."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def request_key(payload: dict[str, Any], sample: int = 0) -> str:
    """The cache key of a request: sha256 of model, messages (with image bytes) and parameters.

    `sample` separates deliberate repeats of one request (several samples at temperature > 0).
    """
    body = canonical_json({"payload": payload, "sample": sample})
    return hashlib.sha256(body.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class CachedAnswer:
    """What the cache holds for one request."""

    text: str
    finish_reason: str
    model: str
    tokens_in: int
    tokens_out: int
    latency_s: float
    kind: str = KIND_ANSWER


def _nearest_existing(path: Path) -> Path:
    for candidate in (path, *path.parents):
        if candidate.exists():
            return candidate
    return Path("/")


def check_cache(path: Path, mode: CacheMode) -> None:
    """Raise InputError if a cache at `path` could not be used in `mode`; writes nothing."""
    path = Path(path)
    if mode is CacheMode.OFF:
        return
    if mode is not CacheMode.READ_WRITE:
        if path.exists() or mode is CacheMode.REPLAY:
            ResponseCache(path, mode).close()  # opened read-only: nothing is written
        return
    if path.exists():
        if not (os.access(path, os.W_OK) and os.access(path.parent, os.W_OK)):
            raise InputError(
                f"{path}: cannot open the LLM cache for writing (read-only); use "
                "--cache-mode read-only (or replay)"
            )
        ResponseCache(path, CacheMode.READ_ONLY).close()  # a file that is not a cache
        return
    base = _nearest_existing(path.parent)
    if not base.is_dir() or not os.access(base, os.W_OK | os.X_OK):
        reason = "not a folder" if not base.is_dir() else "not writable"
        raise InputError(
            f"{path.parent}: cannot create the LLM cache folder ({base} is {reason}); set "
            "UNIDOMAIN_CACHE_DIR, or use --cache-mode read-only or off"
        )


LOCK_TIMEOUT = 60.0  # seconds a connection waits for another process's lock


def _execute_waiting(conn: sqlite3.Connection, sql: str) -> None:
    """Run one statement that may need a write lock, waiting out other processes.

    SQLite answers "database is locked" at once, without its busy timeout, when waiting
    could deadlock: a connection that read the file asks for a write lock another process
    holds, as when several batch jobs start together on one new cache and each switches it
    to WAL and creates the table. The statement is retried here up to LOCK_TIMEOUT (WAL is
    stored in the file, and the table is created if missing, so a retry is harmless).
    """
    deadline = time.monotonic() + LOCK_TIMEOUT
    delay = 0.01
    while True:
        try:
            conn.execute(sql).fetchall()
            return
        except sqlite3.OperationalError as exc:
            if "locked" not in str(exc) and "busy" not in str(exc):
                raise
            if time.monotonic() + delay > deadline:
                raise
            time.sleep(delay)
            delay = min(delay * 2, 0.5)


class ResponseCache:
    """request key -> answer, in one SQLite file; `mode` decides whether it is read or written."""

    def __init__(self, path: Path, mode: CacheMode = CacheMode.READ_WRITE) -> None:
        self.path = Path(path)
        self.mode = mode
        self._lock = threading.Lock()
        self._conn: sqlite3.Connection | None = None
        if mode is CacheMode.OFF:
            return
        if mode in (CacheMode.REPLAY, CacheMode.READ_ONLY) and not self.path.exists():
            if mode is CacheMode.REPLAY:
                raise InputError(f"{self.path}: replay cache not found")
            return  # read-only on a cache that does not exist yet: every lookup misses
        self._conn = self._connect()

    def _connect(self) -> sqlite3.Connection:
        try:
            if self.mode is CacheMode.READ_WRITE:
                return self._open_read_write()
            return self._open_read_only()
        except sqlite3.DatabaseError as exc:
            raise InputError(f"{self.path}: not a usable LLM cache ({exc})") from None

    def _open_read_write(self) -> sqlite3.Connection:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(
                f"{self.path.parent}: cannot create the LLM cache folder "
                f"({exc.strerror or exc}); set UNIDOMAIN_CACHE_DIR, or use --cache-mode "
                "read-only or off"
            ) from None
        try:
            conn = sqlite3.connect(
                self.path, timeout=LOCK_TIMEOUT, isolation_level=None, check_same_thread=False
            )
            _execute_waiting(conn, "PRAGMA journal_mode=WAL")
        except sqlite3.OperationalError as exc:
            raise InputError(
                f"{self.path}: cannot open the LLM cache for writing ({exc}); on a read-only "
                "folder use --cache-mode read-only (or replay)"
            ) from None
        conn.execute("PRAGMA synchronous=NORMAL")
        _execute_waiting(
            conn,
            "CREATE TABLE IF NOT EXISTS answers ("
            " key TEXT PRIMARY KEY, kind TEXT NOT NULL, model TEXT NOT NULL,"
            " stage TEXT NOT NULL, prompt_id TEXT NOT NULL, request TEXT NOT NULL,"
            " answer TEXT NOT NULL, created_at REAL NOT NULL)",
        )
        _execute_waiting(conn, f"PRAGMA user_version={SCHEMA_VERSION}")
        return conn

    def _open_read_only(self) -> sqlite3.Connection:
        """Open without writing anything, not even lock or WAL index files.

        Plain `mode=ro` first (it sees a concurrent writer's latest answers); where that
        cannot work, e.g. on a read-only mount, `immutable=1`, which needs no side files.
        """
        base = self.path.resolve().as_uri()
        try:
            return self._query_ready(f"{base}?mode=ro")
        except sqlite3.OperationalError:
            return self._query_ready(f"{base}?mode=ro&immutable=1")

    def _query_ready(self, uri: str) -> sqlite3.Connection:
        conn = sqlite3.connect(
            uri, uri=True, timeout=LOCK_TIMEOUT, isolation_level=None, check_same_thread=False
        )
        try:
            conn.execute("SELECT count(*) FROM answers").fetchone()
        except sqlite3.DatabaseError:
            conn.close()
            raise
        return conn

    @property
    def readable(self) -> bool:
        """Whether lookups can hit."""
        return self._conn is not None

    @property
    def writable(self) -> bool:
        """Whether new answers are stored."""
        return self._conn is not None and self.mode is CacheMode.READ_WRITE

    def get(self, key: str) -> CachedAnswer | None:
        """The stored answer for `key`, or None."""
        if self._conn is None:
            return None
        try:
            with self._lock:
                row = self._conn.execute(
                    "SELECT kind, answer FROM answers WHERE key = ?", (key,)
                ).fetchone()
        except sqlite3.DatabaseError as exc:
            raise InputError(f"{self.path}: cannot read the LLM cache ({exc})") from None
        if row is None:
            return None
        data = json.loads(row[1])
        return CachedAnswer(kind=row[0], **data)

    def put(
        self,
        key: str,
        answer: CachedAnswer,
        *,
        stage: str,
        prompt_id: str,
        request_summary: dict[str, Any],
    ) -> None:
        """Store `answer` under `key` (the first writer wins; a no-op unless read-write)."""
        if not self.writable:
            return
        assert self._conn is not None
        data = asdict(answer)
        kind = data.pop("kind")
        try:
            with self._lock:
                self._conn.execute(
                    "INSERT OR IGNORE INTO answers"
                    " (key, kind, model, stage, prompt_id, request, answer, created_at)"
                    " VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                    (
                        key,
                        kind,
                        answer.model,
                        stage,
                        prompt_id,
                        canonical_json(request_summary),
                        canonical_json(data),
                        time.time(),
                    ),
                )
        except sqlite3.Error as exc:
            # The answer is still returned to the caller; only its reuse is lost.
            log.warning("%s: could not store an LLM answer in the cache (%s)", self.path, exc)

    def __len__(self) -> int:
        if self._conn is None:
            return 0
        with self._lock:
            return int(self._conn.execute("SELECT count(*) FROM answers").fetchone()[0])

    def entries(self) -> list[dict[str, Any]]:
        """Every entry's key, kind, stage, prompt id and model, sorted by key."""
        if self._conn is None:
            return []
        with self._lock:
            rows = self._conn.execute(
                "SELECT key, kind, stage, prompt_id, model FROM answers ORDER BY key"
            ).fetchall()
        return [
            dict(zip(("key", "kind", "stage", "prompt_id", "model"), r, strict=True)) for r in rows
        ]

    def close(self) -> None:
        """Close the database."""
        with self._lock:
            if self._conn is not None:
                self._conn.close()
                self._conn = None
