"""Every command, given each kind of bad path: exit 2, a message naming the path, no traceback,
and nothing written, before any work.

The kinds: a missing input; a file where a folder is expected; -o an existing file (an output
file: an existing folder); -o under a file; -o equal to, inside, or containing an input.
Every command of the app with a path parameter must appear in `COMMANDS` (so a command added
later is walked too).
"""

from __future__ import annotations

import hashlib
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import click
import pytest
import typer.main

from unidomain.cli import app, main

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data"


@dataclass
class World:
    """Small copies of the shipped inputs, so a wrong write could never touch data/."""

    root: Path

    @property
    def meta(self) -> Path:
        return self.root / "meta"

    @property
    def atomic(self) -> Path:
        return self.root / "atomic"

    @property
    def demo(self) -> Path:
        return self.root / "demo"

    @property
    def suite(self) -> Path:
        return self.root / "suite"

    @property
    def task(self) -> Path:
        return self.suite / "Kitchen" / "kitchen_01"

    @property
    def plans(self) -> Path:
        return self.root / "plans"

    @property
    def results(self) -> Path:
        return self.root / "results"

    @property
    def file(self) -> Path:
        return self.root / "a_file.txt"


def _world(root: Path) -> World:
    w = World(root)
    w.meta.mkdir(parents=True)
    for name in ("domain.pddl", "domain.meta.json"):
        shutil.copy(DATA / "meta" / name, w.meta / name)
    for name in sorted(p.name for p in (DATA / "atomic").iterdir())[:2]:
        shutil.copytree(DATA / "atomic" / name, w.atomic / name)
    shutil.copytree(DATA / "demo", w.demo)
    shutil.copytree(DATA / "bench" / "Kitchen" / "kitchen_01", w.task)
    w.plans.mkdir()
    (w.plans / "kitchen_01.plan").write_text("pick_up(corn)\n")
    w.results.mkdir()
    (w.results / "results.json").write_text(
        '{"method": "m", "aggregate": {"SR": 1}, "per_class": {}}\n'
    )
    w.file.write_text("not a folder\n")
    return w


Argv = Callable[[World, dict[str, Path]], list[str]]


@dataclass
class Command:
    """How to call one command; `inputs` maps a slot to (default path, kind), `out` the -o."""

    argv: Argv
    inputs: dict[str, tuple[Callable[[World], Path], str]]
    out: str | None = None  # the output slot's option (None: the command writes no folder)
    out_kind: str = "folder"  # folder or file
    apart: bool = True  # an output folder refused when it contains an input
    folder: Callable[[World], Path] | None = None  # the input folder -o must keep apart from
    item_failures: bool = False  # a missing input fails that input alone (the batch goes on)

    def apart_from(self, w: World) -> Path | None:
        """The input folder of the overlap cases (default: the first folder input)."""
        if self.folder is not None:
            return self.folder(w)
        for default, kind in self.inputs.values():
            if kind == "folder":
                return default(w)
        return None


def _inp(w: World, p: dict[str, Path], key: str, default: Callable[[World], Path]) -> str:
    return str(p.get(key, default(w)))


COMMANDS: dict[str, Command] = {
    "fuse": Command(
        lambda w, p: [
            "fuse",
            str(p.get("dirs", w.atomic)),
            "-o",
            str(p.get("out", w.root / "fused")),
            "--no-png",
        ],
        {"dirs": (lambda w: w.atomic, "any")},
        "out",
        folder=lambda w: w.atomic,
    ),
    "unify": Command(
        lambda w, p: ["unify", str(p.get("dir", w.atomic)), "-o", str(p.get("out", w.root / "u"))],
        {"dir": (lambda w: w.atomic, "folder")},
        "out",
    ),
    "plan": Command(
        lambda w, p: [
            "plan",
            str(p.get("meta", w.meta)),
            "--instruction",
            "move the corn",
            "--problem",
            str(p.get("problem", w.demo / "problem.pddl")),
            "-o",
            str(p.get("out", w.root / "plan_out")),
        ],
        {
            "meta": (lambda w: w.meta, "folder"),
            "problem": (lambda w: w.demo / "problem.pddl", "file"),
        },
        "out",
    ),
    "plan-batch": Command(
        lambda w, p: [
            "plan-batch",
            str(p.get("manifest", w.demo / "manifest.jsonl")),
            str(p.get("meta", w.meta)),
            "--oracle",
            "-o",
            str(p.get("out", w.root / "batch_out")),
        ],
        {
            "manifest": (lambda w: w.demo / "manifest.jsonl", "file"),
            "meta": (lambda w: w.meta, "folder"),
        },
        "out",
    ),
    "pretrain": Command(
        lambda w, p: [
            "pretrain",
            str(p.get("manifest", w.demo / "manifest.jsonl")),
            "-o",
            str(p.get("out", w.root / "pre_out")),
            "--llm",
            "off",
        ],
        {"manifest": (lambda w: w.demo / "manifest.jsonl", "file")},
        "out",
        folder=lambda w: w.demo,  # the manifest's item folder
    ),
    "eval": Command(
        lambda w, p: [
            "eval",
            "--suite",
            str(p.get("suite", w.suite)),
            "--plans",
            str(p.get("plans", w.plans)),
            "-o",
            str(p.get("out", w.root / "eval_out")),
        ],
        {"suite": (lambda w: w.suite, "any"), "plans": (lambda w: w.plans, "folder")},
        "out",
        folder=lambda w: w.suite,
    ),
    "evaluate": Command(
        lambda w, p: [
            "evaluate",
            str(p.get("task", w.task)),
            str(p.get("plan", w.plans / "kitchen_01.plan")),
        ],
        {
            "task": (lambda w: w.task, "folder"),
            "plan": (lambda w: w.plans / "kitchen_01.plan", "file"),
        },
    ),
    "report": Command(
        lambda w, p: [
            "report",
            str(p.get("results", w.results)),
            "--png",
            str(p.get("out", w.root / "chart.png")),
        ],
        {"results": (lambda w: w.results / "results.json", "any")},
        "out",
        "file",
    ),
    "keyframes": Command(
        lambda w, p: [
            "keyframes",
            str(p.get("input", w.demo)),
            "-o",
            str(p.get("out", w.root / "kf")),
        ],
        {"input": (lambda w: w.demo, "any")},
        "out",
        folder=lambda w: w.demo,
        item_failures=True,
    ),
    "solve": Command(
        lambda w, p: [
            "solve",
            str(p.get("domain", w.meta / "domain.pddl")),
            str(p.get("problem", w.demo / "problem.pddl")),
            "--plan-out",
            str(p.get("out", w.root / "plan.txt")),
        ],
        {
            "domain": (lambda w: w.meta / "domain.pddl", "file"),
            "problem": (lambda w: w.demo / "problem.pddl", "file"),
        },
        "out",
        "file",
    ),
    "graph": Command(
        lambda w, p: [
            "graph",
            str(p.get("domain", w.meta / "domain.pddl")),
            "--html",
            str(p.get("out", w.root / "g.html")),
        ],
        {"domain": (lambda w: w.meta / "domain.pddl", "any")},
        "out",
        "file",
    ),
    "llm ask": Command(
        lambda w, p: [
            "llm",
            "ask",
            "hello",
            "--llm",
            "off",
            "--image",
            str(p.get("image", w.demo / "scene.png")),
            "--run-dir",
            str(p.get("out", w.root / "run")),
        ],
        {"image": (lambda w: w.demo / "scene.png", "file")},
        "out",
        apart=False,
    ),
    "explore": Command(
        lambda w, p: [
            "explore",
            str(p.get("dir", w.meta)),
            "-o",
            str(p.get("out", w.root / "site")),
        ],
        {"dir": (lambda w: w.meta, "folder")},
        "out",
    ),
    "retrieve": Command(
        lambda w, p: ["retrieve", str(p.get("dirs", w.atomic)), "--task", "kitchen"],
        {"dirs": (lambda w: w.atomic, "folder")},
    ),
    "check": Command(
        lambda w, p: ["check", str(p.get("domain", w.meta / "domain.pddl"))],
        {"domain": (lambda w: w.meta / "domain.pddl", "file")},
    ),
    "fmt": Command(
        lambda w, p: ["fmt", str(p.get("file", w.meta / "domain.pddl"))],
        {"file": (lambda w: w.meta / "domain.pddl", "file")},
    ),
}
# `demo` writes only; its inputs are the shipped demo task and meta-domain (see its own test).
NO_PATH_INPUTS = {"demo", "doctor"}


def _commands_with_paths() -> set[str]:
    out: set[str] = set()

    def walk(cmd: click.Command, path: tuple[str, ...]) -> None:
        if isinstance(cmd, click.Group):
            for name, sub in cmd.commands.items():
                walk(sub, (*path, name))
        elif any(isinstance(p.type, click.Path) for p in cmd.params):
            out.add(" ".join(path))

    walk(typer.main.get_command(app), ())
    return out


def test_every_command_with_paths_is_walked() -> None:
    assert _commands_with_paths() - NO_PATH_INPUTS <= set(COMMANDS)


def _digest(root: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        h.update(str(p.relative_to(root)).encode())
        if p.is_file():
            h.update(p.read_bytes())
    return h.hexdigest()


def _cases() -> list[tuple[str, str, str]]:
    cases = []
    probe = World(Path("/nonexistent"))
    for name, cmd in COMMANDS.items():
        for slot, (_default, kind) in cmd.inputs.items():
            cases.append((name, "missing_input", slot))
            if kind == "folder":
                cases.append((name, "file_for_folder", slot))
        if cmd.out is not None:
            # An output folder that is a file; an output file that is a folder.
            cases += [(name, "out_is_file", ""), (name, "out_under_file", "")]
            if cmd.out_kind == "folder" and cmd.apart_from(probe) is not None:
                cases += [(name, "out_is_input", ""), (name, "out_inside_input", "")]
                if cmd.apart:
                    cases.append((name, "out_contains_input", ""))
            else:
                cases.append((name, "out_is_input_file", ""))
    return cases


def _bad(cmd: Command, w: World, kind: str, slot: str) -> tuple[dict[str, Path], Path]:
    """The argv overrides of one bad case and the path the error must name."""
    out_key = cmd.out or "out"
    if kind == "missing_input":
        path = w.root / "no_such_thing"
        return {slot: path}, path
    if kind == "file_for_folder":
        return {slot: w.file}, w.file
    if kind == "out_is_file" and cmd.out_kind == "file":
        return {out_key: w.plans}, w.plans  # the file to write is an existing folder
    if kind == "out_is_file":
        return {out_key: w.file}, w.file
    if kind == "out_under_file":
        path = w.file / "sub" / ("x.png" if cmd.out_kind == "file" else "dir")
        return {out_key: path}, path
    if kind == "out_is_input_file":
        default = next(iter(cmd.inputs.values()))[0](w)
        target = default if default.is_file() else default / "results.json"
        slot0 = next(iter(cmd.inputs))
        return {slot0: target, out_key: target}, target
    folder = cmd.apart_from(w)
    assert folder is not None and folder.is_dir()
    if kind == "out_is_input":
        return {out_key: folder}, folder
    if kind == "out_inside_input":
        path = folder / "inner_out"
        return {out_key: path}, path
    assert kind == "out_contains_input"
    return {out_key: folder.parent}, folder.parent


@pytest.mark.parametrize(("name", "kind", "slot"), _cases(), ids=lambda v: str(v) or "-")
def test_bad_path_is_refused_before_any_work(
    name: str,
    kind: str,
    slot: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.delenv("UNIDOMAIN_DEBUG", raising=False)
    monkeypatch.setenv("UNIDOMAIN_CACHE_DIR", str(tmp_path / "llm-cache"))
    cmd = COMMANDS[name]
    w = _world(tmp_path / "w")
    overrides, named = _bad(cmd, w, kind, slot)
    before = _digest(w.root)
    with pytest.raises(SystemExit) as exc:
        main(cmd.argv(w, overrides))
    out = capsys.readouterr()
    text = out.out + out.err
    assert exc.value.code == 2, text
    assert "Traceback" not in text and "internal error" not in text
    assert str(named) in text, text
    if not (cmd.item_failures and kind == "missing_input"):
        assert _digest(w.root) == before, "an input or a file beside it was changed"


def test_demo_output_kinds_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import unidomain.online.demo as demo

    w = _world(tmp_path / "w")
    monkeypatch.setattr(demo, "DEMO_TASK", w.demo)
    monkeypatch.setattr(demo, "DEMO_META", w.meta)
    before = _digest(w.root)
    for out in (w.file, w.file / "sub", w.meta, w.meta / "x", w.demo, w.root):
        with pytest.raises(SystemExit) as exc:
            main(["demo", "--oracle", "-o", str(out)])
        text = capsys.readouterr().err
        assert exc.value.code == 2 and str(out) in text and "Traceback" not in text, text
    assert _digest(w.root) == before
