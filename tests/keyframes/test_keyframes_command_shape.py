"""Shape of the `keyframes` command: thin, module level, exit codes in help, progress callback."""

from __future__ import annotations

import ast
import inspect
import json
from pathlib import Path
from typing import Any

import pytest
from kf_testutil import ROOT, encode_video, moving_frames
from typer.testing import CliRunner

from unidomain.cli import app
from unidomain.keyframes import batch, commands
from unidomain.keyframes.config import KeyframeConfig

KEYFRAMES_SRC = ROOT / "src" / "unidomain" / "keyframes"


def test_help_lists_exit_codes_without_artefacts() -> None:
    result = CliRunner().invoke(app, ["keyframes", "--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    text = result.stdout
    assert "Exit codes: 0 every input succeeded; 2 any input failed" in text
    assert "130 interrupted" in text
    assert "one size" in text  # frames of different sizes: documented as refused
    for artefact in ("{INPUT...}", "INPUT......", "<list[Path]>", "<bool>", "list[Path]"):
        assert artefact not in text
    assert "Usage:" in text and "INPUT..." in text


def test_command_is_module_level_and_register_only_adds_it() -> None:
    source = inspect.getsource(commands.register)
    body = ast.parse(source).body[0]
    assert isinstance(body, ast.FunctionDef)
    statements = [s for s in body.body if not isinstance(s, ast.Expr) or s is not body.body[0]]
    assert len(statements) == 1 and 'app.command("keyframes")(keyframes)' in source
    assert callable(commands.keyframes)


def test_library_code_draws_no_progress_bars() -> None:
    for path in KEYFRAMES_SRC.glob("*.py"):
        if path.name == "commands.py":
            continue
        text = path.read_text()
        assert "rich" not in text and "unidomain.cli" not in text, path.name


def test_run_batch_reports_progress_through_the_callback(tmp_path: Path) -> None:
    a = encode_video(tmp_path / "a.mp4", moving_frames(12, seed=1))
    b = encode_video(tmp_path / "b.mp4", moving_frames(14, seed=2))
    calls: list[tuple[str, int, int]] = []
    missing = tmp_path / "missing.mp4"
    config = KeyframeConfig(plot=False)

    def progress(label: str, done: int, total: int) -> None:
        calls.append((label, done, total))

    results = batch.extract_batch([a, missing, b], tmp_path / "out", config, progress=progress)
    assert [r.status.value for r in results] == ["done", "failed", "done"]
    # Inputs stream: each is recorded when the batch reaches it; the total is counted first.
    assert calls == [("a done", 1, 3), ("missing failed", 2, 3), ("b done", 3, 3)]
    calls.clear()
    batch.extract_batch([a, b], tmp_path / "out", config, progress=progress)
    assert calls == [("a skipped", 1, 2), ("b skipped", 2, 2)]


def test_cli_prints_a_progress_line_per_input_when_not_a_terminal(tmp_path: Path) -> None:
    a = encode_video(tmp_path / "a.mp4", moving_frames(12, seed=1))
    b = encode_video(tmp_path / "b.mp4", moving_frames(14, seed=2))
    out = tmp_path / "out"
    result = CliRunner().invoke(
        app, ["keyframes", str(a), str(b), "-o", str(out), "--json", "--no-plot"]
    )
    assert result.exit_code == 0, result.stderr
    lines = result.stderr.splitlines()
    assert lines == ["keyframes: a done (1/2)", "keyframes: b done (2/2)"]
    assert [d["status"] for d in json.loads(result.stdout)] == ["done", "done"]
    quiet = CliRunner().invoke(
        app, ["keyframes", str(a), "-o", str(out), "--json", "--quiet", "--force", "--no-plot"]
    )
    assert quiet.exit_code == 0 and quiet.stderr == ""


def test_interrupt_exits_130_and_keeps_finished_inputs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from unidomain.cli import main

    a = encode_video(tmp_path / "a.mp4", moving_frames(12, seed=1))
    b = encode_video(tmp_path / "b.mp4", moving_frames(14, seed=2))
    real = batch.run_one

    def interrupted_on_b(source: Any, *args: Any) -> Any:
        if source.id == "b":
            raise KeyboardInterrupt
        return real(source, *args)

    monkeypatch.setattr(batch, "run_one", interrupted_on_b)
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as caught:
        main(["keyframes", str(a), str(b), "-o", str(out), "--quiet", "--no-plot"])
    assert caught.value.code == 130
    assert sorted(p.name for p in out.iterdir()) == ["a", "status.jsonl"]
    monkeypatch.setattr(batch, "run_one", real)
    results = batch.extract_batch([a, b], out, KeyframeConfig(plot=False))
    assert [r.status.value for r in results] == ["skipped", "done"]


def test_a_batch_takes_its_inputs_as_it_goes_and_keeps_what_it_is_told(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    rows = []
    for i in range(4):
        encode_video(tmp_path / f"v{i}.mp4", moving_frames(10, seed=i))
        rows.append(json.dumps({"id": f"v{i}", "instruction": "x", "path": f"v{i}.mp4"}))
    manifest = tmp_path / "m.jsonl"
    manifest.write_text("\n".join(rows) + "\n")
    passes: list[list[str]] = []
    original = batch.iter_sources

    def counted(*args: Any, **kwargs: Any) -> Any:
        passes.append([])
        for item in original(*args, **kwargs):
            passes[-1].append(item.id)
            yield item

    monkeypatch.setattr(batch, "iter_sources", counted)
    read_at_first_result: list[int] = []

    def on_result(_result: object) -> None:
        read_at_first_result.append(len(passes[-1]))

    kept = batch.extract_batch(
        [manifest],
        tmp_path / "out",
        KeyframeConfig(plot=False),
        on_result=on_result,
        keep=lambda r: (r.id, r.status.value),
    )
    # A counting pass, then the running pass, which had read one input when it finished one.
    assert passes == [["v0", "v1", "v2", "v3"]] * 2
    assert read_at_first_result[0] == 1
    assert kept == [(f"v{i}", "done") for i in range(4)]
