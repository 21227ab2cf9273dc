"""Manifest items: videos, frame folders, LeRobot episodes and keyframe folders become keyframes."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from pretrain_testutil import write_keyframes

from unidomain.errors import InputError
from unidomain.manifest import safe_id
from unidomain.pretrain.batch import ManifestItem, keyframes_for, read_manifest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "data" / "examples" / "keyframes"


def test_manifest_json_jsonl_and_items(tmp_path: Path) -> None:
    rows = [
        {"id": "a/1", "instruction": " Open the drawer. ", "path": "x"},
        {"instruction": "Close it.", "path": "sub/y.mp4", "episode": 2},
    ]
    (tmp_path / "m.json").write_text(json.dumps({"items": rows}))
    (tmp_path / "m.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    for name in ("m.json", "m.jsonl"):
        items = read_manifest(tmp_path / name)
        assert [i.id for i in items] == [safe_id("a/1"), "y"]
        assert items[0].id.startswith("a_1-") and items[0].original_id == "a/1"
        assert items[0].instruction == "Open the drawer."
        assert items[1].path == (tmp_path / "sub" / "y.mp4").resolve() and items[1].episode == 2
    (tmp_path / "dup.json").write_text(json.dumps([rows[0], rows[0]]))
    with pytest.raises(InputError, match=f"item 2: id '{safe_id('a/1')}' appears twice"):
        read_manifest(tmp_path / "dup.json")
    (tmp_path / "bad.jsonl").write_text('{"id": 1,\n')
    with pytest.raises(InputError, match=r"bad\.jsonl:1: invalid JSON"):
        read_manifest(tmp_path / "bad.jsonl")


def test_keyframe_folders_are_used_as_they_are(tmp_path: Path) -> None:
    frames = write_keyframes(tmp_path / "run" / "keyframes", count=4)
    for path in (tmp_path / "run", tmp_path / "run" / "keyframes"):
        assert keyframes_for(ManifestItem("k", "x", path), tmp_path / "cache") == frames
    assert not (tmp_path / "cache").exists()  # nothing extracted


@pytest.mark.parametrize("name", ["pick_place.mp4", "pick_place_frames"])
def test_videos_and_frame_folders_are_extracted_once(tmp_path: Path, name: str) -> None:
    item = ManifestItem("demo", "Put the block on the plate.", EXAMPLES / name)
    frames = keyframes_for(item, tmp_path / "cache")
    assert len(frames) >= 2 and all(
        f.parent == tmp_path / "cache" / "demo" / "keyframes" for f in frames
    )
    stamp = [f.stat().st_mtime_ns for f in frames]
    assert keyframes_for(item, tmp_path / "cache") == frames  # reused, not extracted again
    assert [f.stat().st_mtime_ns for f in frames] == stamp


def test_a_lerobot_episode_is_named_by_its_index(tmp_path: Path) -> None:
    sys.path.insert(0, str(ROOT / "tests" / "keyframes"))
    try:
        from kf_lerobot import build_v21
    finally:
        sys.path.pop(0)
    build_v21(tmp_path / "ds")
    item = ManifestItem("ep1", "put the cube in the bowl", tmp_path / "ds", episode=1)
    frames = keyframes_for(item, tmp_path / "cache")
    assert len(frames) >= 2
    energy = json.loads((tmp_path / "cache" / "ep1" / "energy.json").read_text())
    assert energy["episode"] == 1
    with pytest.raises(InputError, match="holds 2 demonstrations"):
        keyframes_for(ManifestItem("all", "x", tmp_path / "ds"), tmp_path / "cache")
    with pytest.raises(InputError, match="has no episode_000007"):
        keyframes_for(ManifestItem("e7", "x", tmp_path / "ds", episode=7), tmp_path / "cache")
