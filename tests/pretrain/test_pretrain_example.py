"""The shipped example (data/examples/pretrain) runs as its README says (scripted backend)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "data" / "examples" / "pretrain"


def _main(args: list[str], tmp: Path, monkeypatch: pytest.MonkeyPatch) -> int:
    for name in list(os.environ):
        if name.startswith(("OPENAI_", "UNIDOMAIN_")):
            monkeypatch.delenv(name)
    monkeypatch.setenv("UNIDOMAIN_CACHE_DIR", str(tmp / "cache"))
    from unidomain.cli import main

    with pytest.raises(SystemExit) as info:
        main(args)
    return int(info.value.code or 0)


def test_shipped_example_pretrain_then_unify(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "pretrain"
    script = f"scripted:{EXAMPLE / 'script.json'}"
    args = ["pretrain", str(EXAMPLE / "manifest.jsonl"), "-o", str(out), "--llm", script]
    assert _main([*args, "--rounds", "3", "--json", "-q"], tmp_path, monkeypatch) == 1
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == {
        "demo_frames_never": "failed",
        "demo_video_invalid_test": "passed",
        "demo_video_refined": "passed",
    }
    refined = json.loads((out / "domains" / "demo_video_refined" / "result.json").read_text())
    assert refined["rounds"] == 2 and refined["failure_modes"] == {"missing_operator": 4}
    # The rerun asks nothing: every item is finished.
    assert _main([*args, "--rounds", "3", "--json", "-q"], tmp_path, monkeypatch) == 1
    again = json.loads(capsys.readouterr().out)
    assert again["skipped"] == 3 and again["llm"]["calls"] == 0
    # A replay from the cache alone, into a fresh folder, writes byte-identical files.
    replay = ["pretrain", str(EXAMPLE / "manifest.jsonl"), "-o", str(tmp_path / "replayed")]
    replay += ["--llm", f"replay:{tmp_path / 'cache'}", "--rounds", "3", "-q"]
    assert _main(replay, tmp_path, monkeypatch) == 1
    for name in ("demo_video_refined", "demo_video_invalid_test"):
        for file in ("domain.pddl", "domain.meta.json", "result.json", "tests/task_03.pddl"):
            first = (out / "domains" / name / file).read_bytes()
            assert (tmp_path / "replayed" / "domains" / name / file).read_bytes() == first
    capsys.readouterr()
    assert (
        _main(["unify", str(out), "-o", str(tmp_path / "u"), "--json"], tmp_path, monkeypatch) == 0
    )
    stats = json.loads(capsys.readouterr().out)
    assert (stats["atomic_domains"], stats["predicates"], stats["operators"]) == (2, 4, 2)
    assert stats["verbs"] == {"pick": 1, "place": 1}


def test_cli_switches_and_bad_items(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    rows = [json.loads(x) for x in (EXAMPLE / "manifest.jsonl").read_text().splitlines()]
    rows = [{**rows[2], "path": str(ROOT / "data" / "examples" / "keyframes" / "pick_place.mp4")}]
    rows.append({"id": "gone", "instruction": "Open the drawer.", "path": "no/such/video.mp4"})
    manifest = tmp_path / "m.json"
    manifest.write_text(json.dumps(rows))
    out = tmp_path / "out"
    script = f"scripted:{EXAMPLE / 'script.json'}"
    args = ["pretrain", str(manifest), "-o", str(out), "--llm", script, "-q"]
    assert _main([*args, "--vision", "maybe"], tmp_path, monkeypatch) == 2
    assert "--vision: expected one of on, off" in capsys.readouterr().err
    code = _main([*args, "--vision", "off", "--no-verification"], tmp_path, monkeypatch)
    assert code == 1
    err = capsys.readouterr().err
    assert "error: gone: " in err and "no such file or folder" in err
    trace = (out / "domains" / "demo_video_invalid_test" / "trace.jsonl").read_text()
    records = [json.loads(line) for line in trace.splitlines()]
    stages = [r["stage"] for r in records if r["kind"] == "llm_call"]
    assert "verification" not in stages and stages.count("proposal") >= 1
    gone = json.loads((out / "failed" / "gone" / "result.json").read_text())
    assert gone["status"] == "error" and gone["llm_calls"] == 0
