"""A rendered pick-and-place scene with exactly known phase boundaries (evaluation, examples).

A gripper approaches a block, grasps it, lifts it, moves it over a plate, places it, releases it
and retreats. The camera looks at the table from the front and above, so things higher up look
larger; a lamp above and a window on the left light the scene; shadows fall on the table; the
sensor adds noise. Motion within a phase is smooth (ease in, ease out), as in teleoperation.

Run `python -m unidomain.keyframes.synthetic OUT_DIR` to render the shipped example data.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

PHASES = ("approach", "grasp", "lift", "move", "place", "release", "retreat")


@dataclass(frozen=True)
class SceneConfig:
    """One demonstration: image size, phase durations and where things are."""

    width: int = 384
    height: int = 288
    durations: tuple[int, ...] = (30, 10, 18, 30, 18, 10, 24)
    object_x: float = -0.35
    target_x: float = 0.4
    start_x: float = 0.7
    end_x: float = -0.6
    high: float = 0.75
    noise: float = 2.0
    seed: int = 0

    def __post_init__(self) -> None:
        if len(self.durations) != len(PHASES) or min(self.durations) < 1:
            raise ValueError(f"durations must be {len(PHASES)} positive frame counts")

    @property
    def length(self) -> int:
        """Total number of frames."""
        return sum(self.durations)

    @property
    def boundaries(self) -> dict[str, int]:
        """First frame of each phase."""
        starts = np.concatenate([[0], np.cumsum(self.durations)[:-1]]).astype(int)
        return dict(zip(PHASES, starts.tolist(), strict=True))


def random_scene(
    rng: np.random.Generator, length: int, width: int = 384, height: int = 288, noise: float = 2.0
) -> SceneConfig:
    """A scene of about `length` frames with random phase durations and positions."""
    weights = np.array([3.0, 1.0, 1.8, 3.0, 1.8, 1.0, 2.4]) * rng.uniform(0.6, 1.5, size=7)
    durations = np.maximum(3, np.round(weights / weights.sum() * length)).astype(int)
    object_x = float(rng.uniform(-0.6, -0.1))
    target_x = float(rng.uniform(0.15, 0.6))
    if rng.random() < 0.5:  # mirror: left-to-right or right-to-left transfers
        object_x, target_x = -object_x, -target_x
    return SceneConfig(
        width=width,
        height=height,
        durations=tuple(int(d) for d in durations),
        object_x=object_x,
        target_x=target_x,
        start_x=float(rng.uniform(-0.8, 0.8)),
        end_x=float(rng.uniform(-0.8, 0.8)),
        high=float(rng.uniform(0.55, 0.85)),
        noise=noise,
        seed=int(rng.integers(1 << 31)),
    )


@dataclass
class _Pose:
    x: float
    y: float  # height of the fingertips above the table
    gap: float  # 1 open, 0 closed on the block
    carried: bool
    block_x: float
    block_y: float


def _ease(u: float) -> float:
    return u * u * (3.0 - 2.0 * u)


def poses(cfg: SceneConfig) -> Iterator[_Pose]:
    """The gripper and block state of every frame."""
    grasp_y, place_y = 0.0, 0.0
    keys = [
        # (x, y, gap) at the end of each phase
        (cfg.object_x, grasp_y, 1.0),
        (cfg.object_x, grasp_y, 0.0),
        (cfg.object_x, cfg.high, 0.0),
        (cfg.target_x, cfg.high, 0.0),
        (cfg.target_x, place_y, 0.0),
        (cfg.target_x, place_y, 1.0),
        (cfg.end_x, cfg.high, 1.0),
    ]
    state = (cfg.start_x, cfg.high, 1.0)
    for phase, (duration, key) in enumerate(zip(cfg.durations, keys, strict=True)):
        for i in range(duration):
            u = _ease((i + 1) / duration)
            x, y, gap = (
                key
                if i == duration - 1
                else tuple(s + (k - s) * u for s, k in zip(state, key, strict=True))
            )
            carried = 2 <= phase <= 4 or (phase == 5 and i == 0)
            if phase < 2:
                bx, by = cfg.object_x, 0.0
            elif carried:
                bx, by = x, y
            else:
                bx, by = cfg.target_x, place_y
            yield _Pose(x, y, gap, carried, bx, by)
        state = key


class _Renderer:
    """Draws the scene with numpy; the static background is computed once."""

    def __init__(self, cfg: SceneConfig) -> None:
        self.cfg = cfg
        w, h = cfg.width, cfg.height
        self.table_v = int(h * 0.78)
        yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
        wall = np.stack([170 + 25 * yy / h, 172 + 20 * yy / h, 165 + 15 * yy / h], axis=-1)
        grain = 8 * np.sin(xx / 7.0 + 3 * np.sin(yy / 23.0))[..., None]
        table = np.array([120, 86, 55], np.float32) + grain
        bg = np.where((yy >= self.table_v)[..., None], table, wall)
        # Window on the left: light falls off to the right; vignetting at the borders.
        vignette = 1 - 0.25 * ((xx / w - 0.5) ** 2 + (yy / h - 0.5) ** 2)
        self.light = (1.1 - 0.35 * xx / w) * vignette
        self.background = (bg * self.light[..., None]).astype(np.float32)
        self.rng = np.random.default_rng(cfg.seed)
        # Sensor noise, fresh every frame: uniform with standard deviation `noise` (random bytes
        # are ten times cheaper than Gaussian draws at 640×480, and the shape does not matter).
        self.noise_scale = np.float32(cfg.noise * np.sqrt(12.0) / 256.0)

    def _project(self, x: float, y: float) -> tuple[float, float, float]:
        """Screen position and scale of a world point (higher is nearer the camera)."""
        cfg = self.cfg
        scale = 1.0 / (1.0 - 0.35 * y)
        u = cfg.width / 2 + x * cfg.width * 0.42 * scale
        v = self.table_v - y * cfg.height * 0.4 * scale
        return u, v, scale

    def _rect(
        self,
        img: np.ndarray,
        u0: float,
        v0: float,
        u1: float,
        v1: float,
        color: tuple[float, float, float],
        light: float,
    ) -> None:
        h, w = img.shape[:2]
        a, b = max(0, round(u0)), min(w, round(u1))
        c, d = max(0, round(v0)), min(h, round(v1))
        if a < b and c < d:
            img[c:d, a:b] = np.array(color, np.float32) * light * self.light[c:d, a:b, None]

    def _shadow(self, img: np.ndarray, x: float, y: float, size: float) -> None:
        h, w = img.shape[:2]
        u, _, _ = self._project(x, 0.0)
        radius = size * w * (0.5 + 0.6 * y)
        strength = 0.45 * (1.0 - 0.6 * y)
        v = self.table_v + 0.03 * h
        c0, c1 = max(0, int(v - radius * 0.3)), min(h, int(v + radius * 0.3) + 1)
        a0, a1 = max(0, int(u - radius)), min(w, int(u + radius) + 1)
        if a0 >= a1 or c0 >= c1:
            return
        yy, xx = np.mgrid[c0:c1, a0:a1].astype(np.float32)
        r = ((xx - u) / radius) ** 2 + ((yy - v) / (radius * 0.3)) ** 2
        img[c0:c1, a0:a1] *= (1.0 - strength * np.clip(1.0 - r, 0.0, 1.0))[..., None]

    def render(self, pose: _Pose) -> np.ndarray:
        cfg = self.cfg
        w, h = cfg.width, cfg.height
        img = self.background.copy()
        # Plate (target) on the table.
        pu, pv, _ = self._project(cfg.target_x, 0.0)
        self._rect(
            img, pu - 0.1 * w, pv - 0.012 * h, pu + 0.1 * w, pv + 0.02 * h, (60, 90, 200), 1.0
        )
        self._shadow(img, pose.x, pose.y, 0.07)
        if not pose.carried:
            self._shadow(img, pose.block_x, 0.0, 0.05)
        # Block.
        bu, bv, bs = self._project(pose.block_x, pose.block_y)
        half = 0.045 * w * bs
        lamp = 0.85 + 0.3 * pose.block_y
        self._rect(img, bu - half, bv - 2 * half, bu + half, bv, (215, 60, 45), lamp)
        # Gripper: arm from the top edge, palm, two fingers.
        gu, gv, gs = self._project(pose.x, pose.y)
        lamp = 0.85 + 0.3 * pose.y
        finger_h = 0.09 * h * gs
        palm_v = gv - finger_h
        self._rect(img, gu - 0.025 * w * gs, 0, gu + 0.025 * w * gs, palm_v, (150, 150, 155), lamp)
        self._rect(
            img,
            gu - 0.09 * w * gs,
            palm_v - 0.03 * h * gs,
            gu + 0.09 * w * gs,
            palm_v,
            (70, 70, 78),
            lamp,
        )
        spread = (0.05 + 0.03 * pose.gap) * w * gs
        fw = 0.014 * w * gs
        for side in (-1, 1):
            c = gu + side * spread
            self._rect(img, c - fw, palm_v, c + fw, gv, (230, 230, 235), lamp)
        if cfg.noise > 0:
            raw = np.frombuffer(self.rng.bytes(img.size), np.uint8).reshape(img.shape)
            img += (raw.astype(np.float32) - np.float32(127.5)) * self.noise_scale
        out: np.ndarray = np.clip(img + 0.5, 0, 255).astype(np.uint8)
        return out


def render_frames(cfg: SceneConfig) -> Iterator[np.ndarray]:
    """RGB frames (H×W×3 uint8) of the demonstration."""
    renderer = _Renderer(cfg)
    for pose in poses(cfg):
        yield renderer.render(pose)


def write_video(
    cfg: SceneConfig,
    path: Path,
    fps: int = 30,
    crf: int = 23,
    preset: str = "medium",
    container_options: dict[str, str] | None = None,
) -> None:
    """Encode the demonstration as H.264 (yuv420p) with PyAV.

    Files are byte-identical run after run only when the chroma width (width / 2) is a multiple
    of 64: otherwise the frames' row padding is uninitialized memory and libx264 output varies
    with it. Hence the 384-pixel default width. `container_options` go to the muxer (e.g.
    `{"movflags": "faststart"}`: the mp4 index before the frames).
    """
    import av

    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{path.suffix}")
    with av.open(str(tmp), "w", options=container_options or {}) as container:
        stream = container.add_stream("libx264", rate=fps)
        stream.width, stream.height, stream.pix_fmt = cfg.width, cfg.height, "yuv420p"
        stream.options = {"crf": str(crf), "preset": preset}
        for rgb in render_frames(cfg):
            for packet in stream.encode(av.VideoFrame.from_ndarray(rgb, format="rgb24")):
                container.mux(packet)
        for packet in stream.encode():
            container.mux(packet)
    tmp.replace(path)


def write_frames(cfg: SceneConfig, folder: Path, step: int = 1) -> None:
    """Write every `step`-th frame as frame_<n>.png (unpadded numbers: natural order matters)."""
    from PIL import Image

    folder.mkdir(parents=True, exist_ok=True)
    for index, rgb in enumerate(render_frames(cfg)):
        if index % step == 0:
            Image.fromarray(rgb).save(folder / f"frame_{index // step}.png", optimize=True)


@dataclass
class Annotation:
    """Phase boundaries of a demonstration, as committed in fixtures and examples."""

    name: str
    frames: int
    boundaries: dict[str, int]
    source: str = "rendered"
    notes: str = ""
    scene: dict[str, object] = field(default_factory=dict)


def annotation(cfg: SceneConfig, name: str, step: int = 1) -> Annotation:
    """Exact boundaries of a rendered scene (frame indices divided by `step`)."""
    return Annotation(
        name=name,
        frames=-(-cfg.length // step),
        boundaries={k: -(-v // step) for k, v in cfg.boundaries.items()},
        notes="exact: phase k starts at the sum of the durations of phases before it",
        scene={k: v for k, v in asdict(cfg).items() if k != "durations"}
        | {"durations": list(cfg.durations)},
    )


def write_examples(out: Path) -> None:
    """Render the shipped example: an mp4 and a PNG-frame folder with their boundaries."""
    video_cfg = SceneConfig(noise=1.5, seed=7)
    write_video(video_cfg, out / "pick_place.mp4", crf=30)
    frames_cfg = SceneConfig(width=96, height=72, durations=(7, 3, 5, 7, 5, 3, 6), noise=0.0)
    write_frames(frames_cfg, out / "pick_place_frames")
    notes = {
        "pick_place.mp4": asdict(annotation(video_cfg, "pick_place.mp4")),
        "pick_place_frames": asdict(annotation(frames_cfg, "pick_place_frames")),
    }
    (out / "boundaries.json").write_text(json.dumps(notes, indent=2, sort_keys=True) + "\n")


if __name__ == "__main__":
    write_examples(Path(sys.argv[1] if len(sys.argv) > 1 else "data/examples/keyframes"))
