"""`status.jsonl`, the ledger of a resumable batch: one JSON line per finished item.

A line is appended (and fsynced) when an item finishes, so a crash loses at most the item that
was running; a torn last line is ignored on reading, and the last line of an id wins.
"""

from __future__ import annotations

import json
import os
import threading
from pathlib import Path
from typing import Any

_LOCK = threading.Lock()  # one appender at a time within a process


def load_status(path: str | Path) -> dict[str, dict[str, Any]]:
    """The latest record per id; a torn or foreign line is skipped."""
    records: dict[str, dict[str, Any]] = {}
    status = Path(path)
    if not status.is_file():
        return records
    for line in status.read_text(encoding="utf-8", errors="replace").splitlines():
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(record, dict) and isinstance(record.get("id"), str):
            records[record["id"]] = record
    return records


def append_status(path: str | Path, record: dict[str, Any]) -> None:
    """Append one record as a key-sorted JSON line and make it durable before returning."""
    line = json.dumps(record, sort_keys=True) + "\n"
    with _LOCK, Path(path).open("a", encoding="utf-8") as fh:
        fh.write(line)
        fh.flush()
        os.fsync(fh.fileno())
