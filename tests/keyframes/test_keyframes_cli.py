"""`unidomain keyframes` end to end: outputs, JSON contract, bad inputs, resume, workers."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from kf_testutil import EXAMPLES, FRANKA_GIFS, ROOT, encode_video, moving_frames, naive_keyframes
from PIL import Image
from typer.testing import CliRunner

from shared_data import missing
from unidomain.cli import app
from unidomain.keyframes import batch
from unidomain.keyframes.extract import KeyframeConfig, extract
from unidomain.keyframes.sources import FrameFolderSource, SourceKind, VideoSource
from unidomain.keyframes.window import adaptive_window

CONTRACT_KEYS = {"input", "frames", "window", "keyframes", "energy"}


def run_cli(*args: str) -> tuple[int, list[dict[str, Any]], str]:
    result = CliRunner().invoke(app, ["keyframes", *args, "--quiet"])
    if result.exception and not isinstance(result.exception, SystemExit):
        raise result.exception
    data = json.loads(result.stdout) if "--json" in args and result.stdout.strip() else []
    return result.exit_code, data, result.stderr


def direct_energy(image: Image.Image) -> int:
    luma = np.asarray(image.convert("L"), dtype=np.int64)
    return int((luma * luma).sum())


def make_frame_folder(folder: Path, count: int = 45) -> list[np.ndarray]:
    folder.mkdir(parents=True)
    frames = moving_frames(count, seed=5)
    if count > 24:
        frames[20:24] = [frames[20]] * 4  # an exact plateau of identical frames
    for i, rgb in enumerate(frames):
        Image.fromarray(rgb).save(folder / f"img{i}.png")  # unpadded: natural order matters
    return frames


def test_png_folder_energies_keyframes_and_images(tmp_path: Path) -> None:
    frames = make_frame_folder(tmp_path / "frames")
    code, data, _ = run_cli(str(tmp_path / "frames"), "-o", str(tmp_path / "out"), "--json")
    assert code == 0
    [item] = data
    assert set(item) >= CONTRACT_KEYS and item["status"] == "done"
    record = json.loads(Path(item["energy"]).read_text())
    expected = [direct_energy(Image.fromarray(f)) for f in frames]
    assert record["energies"] == expected
    window = adaptive_window(len(frames))
    assert item["window"] == record["window"] == window == 10
    assert item["keyframes"] == record["keyframes"] == naive_keyframes(expected, window)
    assert item["frames"] == record["frames"] == len(frames)
    assert "BT.601" in record["grayscale"]
    out = Path(item["output"])
    names = sorted(p.name for p in (out / "keyframes").iterdir())
    assert names == [f"{i:06d}.png" for i in item["keyframes"]]
    for i in item["keyframes"]:  # lossless: the saved keyframe is the frame itself
        saved = np.asarray(Image.open(out / "keyframes" / f"{i:06d}.png"))
        assert np.array_equal(saved, frames[i])
    with Image.open(out / "energy.png") as plot:
        assert plot.format == "PNG" and plot.width > 400
    lines = (tmp_path / "out" / "status.jsonl").read_text().splitlines()
    assert json.loads(lines[-1])["status"] == "done"


def test_overrides_window_and_spacing(tmp_path: Path) -> None:
    make_frame_folder(tmp_path / "frames")
    code, data, _ = run_cli(
        str(tmp_path / "frames"),
        "-o",
        str(tmp_path / "out"),
        "--json",
        "--window",
        "3",
        "--min-spacing",
        "4",
        "--no-plot",
        "--image-format",
        "jpg",
    )
    assert code == 0
    record = json.loads(Path(data[0]["energy"]).read_text())
    assert record["window"] == 3 and record["window_rule"] == "override"
    assert record["keyframes"] == naive_keyframes(record["energies"], 3, 4)
    assert np.diff(record["keyframes"]).min() >= 4 or len(record["keyframes"]) <= 2
    out = Path(data[0]["output"])
    assert not (out / "energy.png").exists()
    assert sorted(p.suffix for p in (out / "keyframes").iterdir()) == [".jpg"] * len(
        record["keyframes"]
    )


def test_franka_gifs_and_mp4_through_the_real_entry_point(tmp_path: Path) -> None:
    gifs = [g for g in FRANKA_GIFS if g.is_file()]
    if not gifs:
        pytest.skip(missing(FRANKA_GIFS[0]))
    mp4 = encode_video(tmp_path / "demo.mp4", moving_frames(130, seed=2), fps=30)
    out = tmp_path / "out"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "unidomain",
            "keyframes",
            *map(str, gifs),
            str(mp4),
            "-o",
            str(out),
            "--json",
        ],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert [d["id"] for d in data] == [g.stem for g in gifs] + ["demo"]
    for item in data:
        assert set(item) >= CONTRACT_KEYS
        folder = Path(item["output"])
        record = json.loads((folder / "energy.json").read_text())
        assert (
            record["keyframes"]
            == item["keyframes"]
            == naive_keyframes(record["energies"], record["window"])
        )
        assert sorted(p.name for p in (folder / "keyframes").iterdir()) == [
            f"{i:06d}.png" for i in item["keyframes"]
        ]
        assert (folder / "energy.png").stat().st_size > 10_000
        assert item["keyframes"][0] == 0 and item["keyframes"][-1] == item["frames"] - 1
    assert data[-1]["frames"] == 130 and data[-1]["window"] == 20
    gif_record = json.loads(Path(data[0]["energy"]).read_text())
    assert gif_record["frames"] in (51, 54) and gif_record["fps"] == pytest.approx(10.0)


def test_corrupt_input_is_reported_and_the_batch_goes_on(tmp_path: Path) -> None:
    good = encode_video(tmp_path / "good.mp4", moving_frames(30))
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(os.urandom(5000))
    out = tmp_path / "out"
    code, data, stderr = run_cli(
        str(junk), str(tmp_path / "missing_dir"), str(good), "-o", str(out), "--json"
    )
    assert code == 2
    assert [d["status"] for d in data] == ["failed", "failed", "done"]
    assert "junk.mp4" in data[0]["error"] and "missing_dir" in data[1]["error"]
    error_lines = [line for line in stderr.splitlines() if line.startswith("error:")]
    assert len(error_lines) == 2
    assert any("junk.mp4" in x for x in error_lines)
    assert any("missing_dir" in x for x in error_lines)
    assert "Traceback" not in stderr
    assert sorted(p.name for p in out.iterdir()) == ["good", "status.jsonl"]  # nothing half-written


def test_resume_skips_finished_inputs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    a = encode_video(tmp_path / "a.mp4", moving_frames(25, seed=1))
    b = encode_video(tmp_path / "b.mp4", moving_frames(25, seed=2))
    out = tmp_path / "out"
    code, first, _ = run_cli(str(a), str(b), "-o", str(out), "--json", "--no-plot")
    assert code == 0
    stamp = (out / "a" / "energy.json").stat().st_mtime_ns
    # A crashed run leaves a torn status line and a partial folder: both are harmless.
    with (out / "status.jsonl").open("a") as fh:
        fh.write('{"id": "b", "status": "do')
    (out / ".a.partial").mkdir()

    calls: list[str] = []
    real_extract = batch.extract

    def counting_extract(source: Any, *args: Any, **kwargs: Any) -> Any:
        calls.append(source.id)
        return real_extract(source, *args, **kwargs)

    monkeypatch.setattr(batch, "extract", counting_extract)
    code, second, _ = run_cli(str(a), str(b), "-o", str(out), "--json", "--no-plot")
    assert code == 0 and calls == []
    assert [d["status"] for d in second] == ["skipped", "skipped"]
    assert [d["keyframes"] for d in second] == [d["keyframes"] for d in first]
    assert (out / "a" / "energy.json").stat().st_mtime_ns == stamp

    encode_video(b, moving_frames(31, seed=3))  # input changed: redo it only
    code, third, _ = run_cli(str(a), str(b), "-o", str(out), "--json", "--no-plot")
    assert calls == ["b"] and [d["status"] for d in third] == ["skipped", "done"]
    assert third[1]["frames"] == 31

    calls.clear()  # a frame folder notices a rewritten frame of the same size
    make_frame_folder(tmp_path / "frames", count=6)
    run_cli(str(tmp_path / "frames"), "-o", str(out), "--no-plot")
    assert calls == ["frames"]
    Image.fromarray(moving_frames(6, seed=99)[3]).save(tmp_path / "frames" / "img3.png")
    run_cli(str(tmp_path / "frames"), "-o", str(out), "--no-plot")
    run_cli(str(tmp_path / "frames"), "-o", str(out), "--no-plot", "--camera", "x")
    assert calls == ["frames", "frames"]  # --camera does not concern a frame folder

    calls.clear()  # different options: redo everything
    run_cli(str(a), str(b), "-o", str(out), "--json", "--no-plot", "--window", "2")
    assert calls == ["a", "b"]
    calls.clear()
    run_cli(str(a), "-o", str(out), "--json", "--no-plot", "--window", "2", "--force")
    assert calls == ["a"]
    assert not (out / ".a.partial").exists()


def test_failed_inputs_are_retried_on_rerun(tmp_path: Path) -> None:
    bad = tmp_path / "late.mp4"
    bad.write_bytes(b"nope")
    out = tmp_path / "out"
    code, data, _ = run_cli(str(bad), "-o", str(out), "--json")
    assert code == 2 and data[0]["status"] == "failed"
    encode_video(bad, moving_frames(12))
    code, data, _ = run_cli(str(bad), "-o", str(out), "--json")
    assert code == 0 and data[0]["status"] == "done"


def test_two_workers_give_the_same_results(tmp_path: Path) -> None:
    inputs = [
        str(encode_video(tmp_path / f"v{i}.mp4", moving_frames(20 + 5 * i, seed=i)))
        for i in range(3)
    ]
    _, serial, _ = run_cli(*inputs, "-o", str(tmp_path / "one"), "--json", "--no-plot")
    code, parallel, _ = run_cli(
        *inputs, "-o", str(tmp_path / "two"), "--json", "--no-plot", "-j", "2"
    )
    assert code == 0
    assert [(d["id"], d["keyframes"], d["frames"]) for d in parallel] == [
        (d["id"], d["keyframes"], d["frames"]) for d in serial
    ]


def test_wrong_frame_count_hint_is_repaired(tmp_path: Path) -> None:
    """K depends on the length; when the container lies about it, a second pass fixes the set."""
    video = encode_video(tmp_path / "v.mp4", moving_frames(160, seed=9))

    class LyingSource(VideoSource):
        def open(self) -> None:
            super().open()
            self.length_hint = 40  # predicts K=10, the true length gives K=30

    result = extract(
        LyingSource("v", video, SourceKind.VIDEO), tmp_path / "out", KeyframeConfig(plot=False)
    )
    record = json.loads(Path(result.energy or "").read_text())
    assert record["window"] == 30 and record["expected_frames"] == 40
    assert result.keyframes == naive_keyframes(record["energies"], 30)
    names = sorted(p.name for p in (tmp_path / "out" / "v" / "keyframes").iterdir())
    assert names == [f"{i:06d}.png" for i in result.keyframes]


def test_frame_folder_extract_api(tmp_path: Path) -> None:
    make_frame_folder(tmp_path / "f", count=12)
    result = extract(
        FrameFolderSource("f", tmp_path / "f", SourceKind.FRAMES),
        tmp_path / "o",
        KeyframeConfig(plot=False),
    )
    again = extract(
        FrameFolderSource("f", tmp_path / "f", SourceKind.FRAMES),
        tmp_path / "o",
        KeyframeConfig(plot=False),
    )
    assert result.keyframes == again.keyframes  # replacing an existing result works
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["f"]


def test_usage_errors(tmp_path: Path) -> None:
    make_frame_folder(tmp_path / "f", count=5)
    code, _, stderr = run_cli(
        str(tmp_path / "f"), "-o", str(tmp_path / "o"), "--image-format", "bmp"
    )
    assert code == 2 and "--image-format" in stderr
    (tmp_path / "file").write_text("x")
    code, _, stderr = run_cli(str(tmp_path / "f"), "-o", str(tmp_path / "file"))
    assert code == 2 and "not a folder" in stderr


def test_shipped_example_data(tmp_path: Path) -> None:
    video = EXAMPLES / "pick_place.mp4"
    frames = EXAMPLES / "pick_place_frames"
    assert video.is_file() and frames.is_dir()
    size = sum(p.stat().st_size for p in EXAMPLES.rglob("*") if p.is_file())
    assert size < 300_000
    code, data, _ = run_cli(str(video), str(frames), "-o", str(tmp_path / "o"), "--json")
    assert code == 0
    truth = json.loads((EXAMPLES / "boundaries.json").read_text())
    for item, key in zip(data, ("pick_place.mp4", "pick_place_frames"), strict=True):
        assert item["frames"] == truth[key]["frames"]
        assert item["keyframes"][0] == 0 and item["keyframes"][-1] == item["frames"] - 1


def test_many_equal_extrema_spill_to_disk(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Hundreds of exactly equal window maxima: held frames go to disk, results stay exact."""
    from unidomain.keyframes import extract as extract_module

    monkeypatch.setattr(extract_module, "HOLD_LIMIT", 4)
    rng = np.random.default_rng(0)
    folder = tmp_path / "f"
    folder.mkdir()
    frames = []
    for i in range(120):  # three gray levels: energies tie all the time
        level = int(rng.integers(0, 3)) * 60 + 40
        rgb = np.full((6, 8, 3), level, np.uint8)
        frames.append(rgb)
        Image.fromarray(rgb).save(folder / f"{i}.png")
    result = extract(
        FrameFolderSource("f", folder, SourceKind.FRAMES),
        tmp_path / "out",
        KeyframeConfig(window=30, plot=False),
    )
    record = json.loads(Path(result.energy or "").read_text())
    assert result.keyframes == naive_keyframes(record["energies"], 30)
    assert result.spilled > 0 and len(result.keyframes) > 20
    out = tmp_path / "out" / "f"
    assert sorted(p.name for p in (out / "keyframes").iterdir()) == [
        f"{i:06d}.png" for i in result.keyframes
    ]
    for i in result.keyframes:
        assert np.array_equal(np.asarray(Image.open(out / "keyframes" / f"{i:06d}.png")), frames[i])
    assert not (out / ".spill").exists()
