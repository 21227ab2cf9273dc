"""How close energy keyframes fall to phase boundaries, against uniform sampling of as many frames.

Evaluation set: rendered pick-and-place demonstrations with exactly known boundaries (encoded to
H.264 and read back through the video path), plus the two real Franka teleoperation GIFs with the
hand annotations in tests/fixtures/keyframes/franka_boundaries.json. Boundaries are the first
frames of every phase after the first; the first and last frames are left out of both sides
(both methods always pick them). Matching is one-to-one within ±N frames.

    python benchmarks/keyframes_boundaries.py [--demos 24] [--seed 0]
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from unidomain.keyframes.boundaries import MatchCounts, interior, match, uniform_frames
from unidomain.keyframes.selection import select_keyframes
from unidomain.keyframes.sources import GifSource, Source, SourceKind, VideoSource
from unidomain.keyframes.synthetic import random_scene, write_video
from unidomain.keyframes.window import adaptive_window

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / ".." / "shared" / "data"
FIXTURE = ROOT / "tests" / "fixtures" / "keyframes" / "franka_boundaries.json"
TOLERANCES = (1, 2, 3, 5, 10)


@dataclass
class Demo:
    """One evaluated demonstration."""

    name: str
    source: Source
    boundaries: list[int]


def energies_of(source: Source) -> list[int]:
    """Energies through the same source code the extractor uses."""
    source.open()
    return [frame.energy for frame in source.frames()]


def synthetic_demos(folder: Path, count: int, seed: int) -> list[Demo]:
    """Render `count` scenes of 60–600 frames (so several window sizes occur)."""
    rng = np.random.default_rng(seed)
    demos = []
    for i in range(count):
        cfg = random_scene(rng, int(rng.integers(60, 600)))
        path = folder / f"synthetic_{i:02d}.mp4"
        write_video(cfg, path, crf=23)
        bounds = sorted(v for k, v in cfg.boundaries.items() if k != "approach")
        demos.append(Demo(path.stem, VideoSource(path.stem, path, SourceKind.VIDEO), bounds))
    return demos


def franka_demos() -> list[Demo]:
    """The annotated Franka GIFs (skipped when ../shared/data is absent)."""
    notes = json.loads(FIXTURE.read_text())["demos"]
    demos = []
    for name, note in notes.items():
        path = DATA / note["path"]
        if not path.is_file():
            print(f"(skipping {name}: {path} not found)")
            continue
        bounds = sorted(v for k, v in note["boundaries"].items() if v > 0)
        demos.append(Demo(name, GifSource(name, path, SourceKind.GIF), bounds))
    return demos


def evaluate(demos: list[Demo], label: str) -> None:
    """Print per-demo keyframes and pooled precision/recall for each tolerance."""
    ours = {n: MatchCounts(0, 0, 0) for n in TOLERANCES}
    uniform = {n: MatchCounts(0, 0, 0) for n in TOLERANCES}
    print(f"\n== {label}: {len(demos)} demonstrations")
    for demo in demos:
        energies = energies_of(demo.source)
        length = len(energies)
        keyframes = select_keyframes(energies, adaptive_window(length))
        baseline = uniform_frames(length, len(keyframes))
        ours_in, uni_in = interior(keyframes, length), interior(baseline, length)
        for n in TOLERANCES:
            ours[n] += match(ours_in, demo.boundaries, n)
            uniform[n] += match(uni_in, demo.boundaries, n)
        if len(demos) <= 4 or demo is demos[0]:
            print(f"  {demo.name}: n={length} K={adaptive_window(length)}")
            print(f"    boundaries {demo.boundaries}")
            print(f"    keyframes  {keyframes}")
            print(f"    uniform    {baseline}")
    header = f"{'±N':>4} {'ours P':>8} {'ours R':>8} {'unif P':>8} {'unif R':>8}"
    print(f"  {header}   selected/boundaries")
    for n in TOLERANCES:
        o, u = ours[n], uniform[n]
        print(
            f"  {n:>4} {o.precision:8.3f} {o.recall:8.3f} {u.precision:8.3f} {u.recall:8.3f}"
            f"   {o.selected}/{o.boundaries} (uniform {u.selected})"
        )


def main() -> None:
    """Run the evaluation and print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--demos", type=int, default=24, help="rendered demonstrations")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        evaluate(synthetic_demos(Path(tmp), args.demos, args.seed), "rendered pick-and-place")
    franka = franka_demos()
    if franka:
        evaluate(franka, "real Franka GIFs (hand-annotated)")
    print(f"\n({time.perf_counter() - started:.1f} s)")


if __name__ == "__main__":
    main()
