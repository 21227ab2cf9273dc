"""Keyframe extraction speed, side by side on the same generated 640×480 H.264 videos.

Pipelines, each run in its own process (wall time of the work, peak RSS from wait4):
  jpeg     the ffmpeg CLI writes every frame as JPEG, then Pillow opens each, converts to 'L'
           and sums squares (what the official code does); time = ffmpeg + Pillow loop
  decode   pure PyAV decoding of every frame, nothing else (the floor)
  ours     our energies (Y plane + LUT) and streaming keyframe selection
  ours+io  full extraction as the CLI does it: also keyframe PNGs and energy.json (no plot)
Decoder threading is the same (FFmpeg automatic) for decode, ours and ours+io.
A 3× longer low-bitrate video checks that our peak memory does not grow with length.

    python benchmarks/keyframes_speed.py [--frames 900] [--repeats 3]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

TARGET_VS_JPEG = 20.0
TARGET_VS_DECODE = 1.5


def generate(path: Path, frames: int, crf: int, noise: float) -> None:
    """Render the pick-and-place scene at 640×480 and encode it with libx264."""
    from unidomain.keyframes.synthetic import random_scene, write_video

    rng = np.random.default_rng(1)
    cfg = random_scene(rng, frames, width=640, height=480, noise=noise)
    write_video(cfg, path, fps=30, crf=crf, preset="veryfast")


def child(mode: str, video: str, work: str) -> dict[str, Any]:
    """Run one pipeline in this process; return frames, seconds (work only) and energies."""
    import av
    from PIL import Image

    from unidomain.keyframes.extract import KeyframeConfig, extract
    from unidomain.keyframes.selection import StreamingSelector
    from unidomain.keyframes.sources import SourceKind, VideoSource
    from unidomain.keyframes.window import adaptive_window

    energies: list[int] = []
    started = time.perf_counter()
    cpu_started = time.process_time()
    if mode == "decode":
        with av.open(video) as container:
            stream = container.streams.video[0]
            stream.thread_type = "AUTO"
            frames = sum(1 for _ in container.decode(stream))
    elif mode == "ours":
        source = VideoSource("bench", Path(video), SourceKind.VIDEO)
        source.open()
        selector: StreamingSelector[Any] = StreamingSelector(
            adaptive_window(source.length_hint or 0)
        )
        for frame in source.frames():
            selector.push(frame.energy, frame)
        selector.finish()
        energies = selector.energies
        frames = len(energies)
    elif mode == "ours+io":
        source = VideoSource("bench", Path(video), SourceKind.VIDEO)
        result = extract(source, Path(work), KeyframeConfig(plot=False))
        frames = result.frames or 0
    elif mode == "jpeg-pil":
        files = sorted(Path(work).glob("*.jpg"))
        for file in files:
            luma = np.asarray(Image.open(file).convert("L"), dtype=np.int64)
            energies.append(int((luma * luma).sum()))
        frames = len(files)
    else:
        raise SystemExit(f"unknown mode {mode}")
    seconds = time.perf_counter() - started
    cpu = time.process_time() - cpu_started
    peak = peak_rss(os.getpid())
    return {"frames": frames, "seconds": seconds, "cpu": cpu, "energies": energies, "peak": peak}


def peak_rss(pid: int) -> int:
    """Peak resident memory of a live process (VmHWM, bytes); 0 when it cannot be read.

    VmHWM belongs to the process image after exec; ru_maxrss from wait4 would also count the
    memory of the forked copy of this (large) parent before exec.
    """
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def measured(cmd: list[str]) -> tuple[float, int, bytes, float]:
    """Run `cmd`; return wall seconds, peak RSS (polled VmHWM), stdout and CPU seconds."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    peak = [0]
    stop = threading.Event()

    def poll() -> None:
        while not stop.is_set():
            peak[0] = max(peak[0], peak_rss(proc.pid))
            stop.wait(0.01)

    watcher = threading.Thread(target=poll, daemon=True)
    watcher.start()
    out, err = proc.communicate()
    elapsed = time.perf_counter() - started
    stop.set()
    watcher.join()
    if proc.returncode:
        raise RuntimeError(f"{' '.join(cmd[:3])} failed: {err.decode(errors='replace')[-800:]}")
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return elapsed, peak[0], out, cpu


def run_pipeline(mode: str, video: Path, scratch: Path) -> dict[str, Any]:
    """One timed run of a pipeline; returns seconds, peak bytes, frames, energies."""
    me = [sys.executable, str(Path(__file__).resolve()), "--child"]
    if mode == "jpeg":
        jpg = scratch / "jpg"
        shutil.rmtree(jpg, ignore_errors=True)
        jpg.mkdir(parents=True)
        t_ff, peak_ff, _, cpu_ff = measured(
            ["ffmpeg", "-v", "error", "-i", str(video), "-q:v", "2", str(jpg / "%06d.jpg")]
        )
        _, peak_py, out, _ = measured([*me, "jpeg-pil", str(video), str(jpg)])
        data = json.loads(out)
        peak_py = max(peak_py, data["peak"])
        disk = sum(f.stat().st_size for f in jpg.iterdir())
        shutil.rmtree(jpg)
        return {
            "seconds": t_ff + data["seconds"],
            "cpu": cpu_ff + data["cpu"],
            "peak": max(peak_ff, peak_py),
            "frames": data["frames"],
            "energies": data["energies"],
            "disk": disk,
            "ffmpeg_s": t_ff,
        }
    work = scratch / "out"
    shutil.rmtree(work, ignore_errors=True)
    _, peak, out, _ = measured([*me, mode, str(video), str(work)])
    data = json.loads(out)
    return {
        "seconds": data["seconds"],
        "cpu": data["cpu"],
        "peak": max(peak, data["peak"]),
        "frames": data["frames"],
        "energies": data["energies"],
    }


def ratio(value: float, width: int, digits: int) -> str:
    """`value` as `1.5x` right-aligned in `width` characters; `-` when not measured (NaN)."""
    text = "-" if value != value else f"{value:.{digits}f}x"
    return f"{text:>{width}}"


def bench_file(
    label: str, video: Path, scratch: Path, repeats: int, modes: tuple[str, ...]
) -> dict[str, dict[str, Any]]:
    """Run every pipeline `repeats` times interleaved; keep the fastest wall and CPU times."""
    best: dict[str, dict[str, Any]] = {}
    for _ in range(repeats):
        for mode in modes:
            run = run_pipeline(mode, video, scratch)
            if mode not in best:
                best[mode] = run
            else:
                cpu = min(best[mode]["cpu"], run["cpu"])
                if run["seconds"] < best[mode]["seconds"]:
                    best[mode] = run
                best[mode]["cpu"] = cpu
    size = video.stat().st_size
    frames = best[modes[0]]["frames"]
    mbps = size * 8 / (frames / 30) / 1e6
    print(
        f"\n== {label}: {video.name}, 640x480, {frames} frames, {mbps:.2f} Mbit/s, "
        f"{size / 1e6:.1f} MB"
    )
    print(
        f"  {'pipeline':<9} {'wall s':>7} {'frames/s':>9} {'vs jpeg':>8} {'vs decode':>10}"
        f" {'CPU s':>7} {'vs jpeg':>8} {'vs decode':>10} {'peak RSS':>9}"
    )
    nan = float("nan")
    for mode in modes:
        run = best[mode]
        fps = run["frames"] / run["seconds"]
        vs_jpeg = best["jpeg"]["seconds"] / run["seconds"] if "jpeg" in best else nan
        vs_dec = run["seconds"] / best["decode"]["seconds"] if "decode" in best else nan
        cpu_jpeg = best["jpeg"]["cpu"] / run["cpu"] if "jpeg" in best else nan
        cpu_dec = run["cpu"] / best["decode"]["cpu"] if "decode" in best else nan
        extra = (
            f"  (ffmpeg {run['ffmpeg_s']:.2f} s, JPEGs {run['disk'] / 1e6:.0f} MB on disk)"
            if mode == "jpeg"
            else ""
        )
        print(
            f"  {mode:<9} {run['seconds']:7.2f} {fps:9.0f} {ratio(vs_jpeg, 8, 1)} "
            f"{ratio(vs_dec, 10, 2)} {run['cpu']:7.2f} {ratio(cpu_jpeg, 8, 1)} "
            f"{ratio(cpu_dec, 10, 2)}"
            f" {run['peak'] / 2**20:7.0f}MB{extra}"
        )
    if "jpeg" not in best:
        print("  (jpeg row skipped: no ffmpeg CLI; targets against it not checked)")
    if "jpeg" in best and "ours" in best:
        ours = np.array(best["ours"]["energies"], dtype=np.float64)
        jpeg = np.array(best["jpeg"]["energies"], dtype=np.float64)
        if ours.shape == jpeg.shape:
            rel = np.abs(ours - jpeg) / jpeg
            print(
                f"  energy agreement ours vs jpeg: max rel diff {rel.max():.2e}, "
                f"mean {rel.mean():.2e} (JPEG is lossy)"
            )
        floor = best["jpeg"]["seconds"] / best["decode"]["seconds"]
        ours_vs_jpeg = best["jpeg"]["seconds"] / best["ours"]["seconds"]
        ours_vs_dec = best["ours"]["seconds"] / best["decode"]["seconds"]
        cpu_vs_jpeg = best["jpeg"]["cpu"] / best["ours"]["cpu"]
        cpu_vs_dec = best["ours"]["cpu"] / best["decode"]["cpu"]

        def verdict(ok: bool) -> str:
            return "met" if ok else "NOT met"

        print(
            f"  target ours >= {TARGET_VS_JPEG:.0f}x jpeg: wall {ours_vs_jpeg:.1f}x, CPU "
            f"{cpu_vs_jpeg:.1f}x ({verdict(ours_vs_jpeg >= TARGET_VS_JPEG)}; pure decode alone "
            f"is {floor:.1f}x jpeg, the ceiling for any extractor that reads every frame)"
        )
        print(
            f"  target ours within {TARGET_VS_DECODE}x of decode: wall {ours_vs_dec:.2f}x, CPU "
            f"{cpu_vs_dec:.2f}x ({verdict(ours_vs_dec <= TARGET_VS_DECODE)})"
        )
    return best


def main() -> None:
    """Generate the videos, run all pipelines, print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--child", nargs=3, metavar=("MODE", "VIDEO", "WORK"), help=argparse.SUPPRESS
    )
    parser.add_argument("--frames", type=int, default=900)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(child(*args.child)))
        return
    has_ffmpeg = shutil.which("ffmpeg") is not None
    if has_ffmpeg:
        version = subprocess.run(["ffmpeg", "-version"], capture_output=True, text=True).stdout
        tool = version.splitlines()[0] if version else "ffmpeg"
    else:
        tool = "no ffmpeg CLI"
        print(
            "skipping the jpeg row: it needs the ffmpeg CLI on PATH (apt-get install -y ffmpeg); "
            "the other rows run without it, and their 'vs jpeg' columns stay empty"
        )
    print(f"cores: {os.cpu_count()}, load average {os.getloadavg()[0]:.1f}, {tool}")
    print(
        "wall = elapsed time of the work (best of the repeats); CPU = user+system time of all "
        "its threads (less sensitive to other load on the machine)"
    )
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp)
        low, high, long = scratch / "low.mp4", scratch / "high.mp4", scratch / "low_long.mp4"
        t = time.perf_counter()
        generate(low, args.frames, crf=18, noise=3.0)  # about 1.5 Mbit/s
        generate(high, args.frames, crf=12, noise=6.0)  # about 20 Mbit/s
        generate(long, 3 * args.frames, crf=18, noise=3.0)
        print(f"generated videos in {time.perf_counter() - t:.0f} s")
        modes = (
            ("jpeg", "decode", "ours", "ours+io") if has_ffmpeg else ("decode", "ours", "ours+io")
        )
        bench_file("low bitrate", low, scratch, args.repeats, modes)
        bench_file("high bitrate", high, scratch, args.repeats, modes)
        best_long = bench_file("low bitrate, 3x longer", long, scratch, 1, ("decode", "ours"))
        print(
            f"\nours peak RSS on the 3x longer video: {best_long['ours']['peak'] / 2**20:.0f} MB "
            "(compare with the low-bitrate row above)"
        )
        print(f"load average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
