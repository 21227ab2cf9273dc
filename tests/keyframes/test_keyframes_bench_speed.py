"""benchmarks/keyframes_speed.py without the ffmpeg CLI: the jpeg row is skipped with a message."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from kf_testutil import ROOT


def _load() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "kf_bench_speed", ROOT / "benchmarks" / "keyframes_speed.py"
    )
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_without_ffmpeg_the_other_rows_still_run(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    bench = _load()
    runs: list[tuple[str, tuple[str, ...]]] = []

    def fake_bench(label: str, _video: Path, _scratch: Path, _repeats: int, modes: Any) -> Any:
        runs.append((label, tuple(modes)))
        return {m: {"peak": 0} for m in modes}

    monkeypatch.setattr(bench.shutil, "which", lambda _name: None)
    monkeypatch.setattr(bench, "generate", lambda *_args, **_kwargs: None)
    monkeypatch.setattr(bench, "bench_file", fake_bench)
    monkeypatch.setattr(sys, "argv", ["keyframes_speed.py", "--frames", "3"])
    bench.main()
    out = capsys.readouterr().out
    assert "skipping the jpeg row: it needs the ffmpeg CLI on PATH" in out
    assert [modes for _, modes in runs] == [
        ("decode", "ours", "ours+io"),
        ("decode", "ours", "ours+io"),
        ("decode", "ours"),
    ]


def test_ratio_shows_a_dash_for_a_missing_row() -> None:
    bench = _load()
    assert bench.ratio(float("nan"), 8, 1) == "       -"
    assert bench.ratio(21.04, 8, 1) == "   21.0x"
