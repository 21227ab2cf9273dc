"""The shared batch manifest reader and the status.jsonl ledger."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from unidomain.errors import InputError
from unidomain.manifest import iter_manifest, manifest_rows, read_manifest
from unidomain.status import append_status, load_status

ROWS = [
    {"id": "a", "instruction": "Open the drawer.", "path": "x.mp4", "episode": 3},
    {"instruction": "Close it.", "path": "sub/y.gif"},
]


@pytest.mark.parametrize("shape", ["list", "items", "jsonl", "jsonl-as-json"])
def test_every_manifest_shape_gives_the_same_items(tmp_path: Path, shape: str) -> None:
    path = tmp_path / ("m.jsonl" if shape == "jsonl" else "m.json")
    if shape == "list":
        path.write_text(json.dumps(ROWS, indent=2))
    elif shape == "items":
        path.write_text(json.dumps({"items": ROWS}))
    else:  # one object per line, whatever the suffix
        path.write_text("\n".join(json.dumps(r) for r in ROWS) + "\n\n")
    items = read_manifest(path)
    assert [i.id for i in items] == ["a", "y"]
    assert items[0].path == (tmp_path / "x.mp4").resolve()
    assert items[0].fields == {"episode": 3} and items[1].fields == {}
    assert items[1].instruction == "Close it."


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('{"id": "a",\n', r"m.jsonl:1: invalid JSON"),
        ('{"id": "a", "instruction": "x", "path": "p"}\nnot json\n', r"m.jsonl:2: invalid JSON"),
        ('{"id": "a", "path": "p"}\n', r"m.jsonl:1: missing or empty instruction"),
        ('"just a string"\n', r"m.jsonl:1: expected an object"),
        ("", r"the manifest has no items"),
    ],
)
def test_bad_manifests_name_file_line_and_problem(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "m.jsonl"
    path.write_text(text)
    with pytest.raises(InputError, match=message):
        read_manifest(path)


def test_ids_are_unique_and_checked_when_required(tmp_path: Path) -> None:
    path = tmp_path / "m.json"
    path.write_text(json.dumps([ROWS[0], ROWS[0]]))
    with pytest.raises(InputError, match="item 2: id 'a' appears twice"):
        read_manifest(path)
    path.write_text(json.dumps([{**ROWS[0], "id": "../evil"}]))
    item = read_manifest(path, require_id=True)[0]
    assert item.id.startswith("evil-") and item.original_id == "../evil"  # sanitised, kept
    path.write_text(json.dumps(["just a string"]))
    with pytest.raises(InputError, match=r"m.json: item 1: expected an object"):
        read_manifest(path)


def test_a_manifest_that_is_not_a_regular_file_is_refused() -> None:
    with pytest.raises(InputError):
        manifest_rows(Path("/dev/zero"))


def test_status_ledger_last_line_wins_and_a_torn_line_is_ignored(tmp_path: Path) -> None:
    path = tmp_path / "status.jsonl"
    append_status(path, {"id": "a", "status": "running"})
    append_status(path, {"id": "b", "status": "done"})
    append_status(path, {"id": "a", "status": "done"})
    with path.open("a") as fh:
        fh.write('{"id": "c", "stat')  # a crash mid-write
    assert load_status(path) == {
        "a": {"id": "a", "status": "done"},
        "b": {"id": "b", "status": "done"},
    }
    assert load_status(tmp_path / "missing.jsonl") == {}


def _lines(count: int) -> list[str]:
    return [
        json.dumps({"id": f"d{i}", "instruction": "Do it.", "path": f"v{i}.mp4"})
        for i in range(count)
    ]


def test_a_jsonl_manifest_streams_one_line_at_a_time(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "m.jsonl"
    lines = _lines(3)
    path.write_text("\n".join(lines) + "\nnot json\n")
    items = iter_manifest(path)
    # Read up to the item asked for: the broken fourth line is not reached yet.
    assert [next(items).id for _ in range(3)] == ["d0", "d1", "d2"]
    with pytest.raises(InputError, match=r"m.jsonl:4: invalid JSON"):
        next(items)
    # The input limit holds per line, so a long manifest is not refused as a whole...
    path.write_text("\n".join(lines) + "\n")
    monkeypatch.setenv("UNIDOMAIN_MAX_INPUT_MB", str(len(lines[0]) * 1.5 / 10**6))
    assert [i.id for i in read_manifest(path)] == ["d0", "d1", "d2"]
    # ...while a line over it is refused, by number.
    path.write_text(lines[0] + "\n" + json.dumps({"id": "x" * 200, "path": "p"}) + "\n")
    with pytest.raises(InputError, match=r"m.jsonl:2: line longer than the input limit"):
        read_manifest(path)


def test_a_manifest_line_that_is_not_utf8_is_named(tmp_path: Path) -> None:
    path = tmp_path / "m.jsonl"
    path.write_bytes(b"\xef\xbb\xbf" + _lines(1)[0].encode() + b'\n{"id": "b\xff"}\n')
    rows = iter_manifest(path)
    assert next(rows).id == "d0"  # the byte-order mark of line 1 is dropped
    with pytest.raises(InputError, match=r"m.jsonl: line 2: not UTF-8"):
        next(rows)
