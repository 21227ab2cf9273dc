"""Shared helpers of the bench tests: a small suite folder built from hand-written scenes."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from unidomain.bench.generators import TaskSpec, corn_towel
from unidomain.bench.methods import MethodSettings
from unidomain.bench.runner import run_eval
from unidomain.bench.scenes import Scene
from unidomain.bench.suite import write_task
from unidomain.testing.fakeserver import FakeOpenAIServer, client_for

ROOT = Path(__file__).resolve().parents[2]
SUITE = ROOT / "data" / "bench"
META = ROOT / "data" / "meta"


def eval_on_server(
    suite: Path,
    server: FakeOpenAIServer,
    cache: Path,
    method: str,
    only: list[str],
    **settings: Any,
) -> Any:
    """`run_eval` of `method` on the tasks `only`, its model calls answered by `server`."""
    with client_for(server, cache) as client:
        return run_eval(
            suite, method=method, settings=MethodSettings(client=client, **settings), only=only
        )


def blocks_scene() -> Scene:
    """Blue block on the red block; goal: red on blue (c* = 4)."""
    scene = Scene()
    scene.stack(["red_block", "blue_block"])
    scene.want("on_block", "red_block", "blue_block")
    return scene


def pen_scene() -> Scene:
    """The pen in the closed green drawer; goal: the pen on the desk (c* = 3)."""
    scene = Scene(table="desk")
    scene.drawer("green_drawer")
    scene.place("pen", "tool", "green_drawer")
    scene.place("stapler", "tool", None)
    scene.want("on_table", "pen")
    return scene


def wipe_scene() -> Scene:
    """A dirty desk and a cloth on it; goal: the desk clean (c* = 2)."""
    scene = Scene(table="desk")
    scene.fact("dirty", "desk")
    scene.cloth("cloth", None)
    scene.want("clean", "desk")
    return scene


def build_small_suite(root: Path) -> dict[str, int]:
    """Five tasks in three classes under root; their c* by id."""
    corn = corn_towel()
    specs = [
        corn,
        TaskSpec("kitchen_02", "Kitchen", corn.instruction, corn.scene, "test"),
        TaskSpec(
            "blocks_01",
            "BlockWorld",
            "Put the red block on the blue block.",
            blocks_scene(),
            "test",
        ),
        TaskSpec(
            "desktop_01", "Desktop", "Take the pen out of the green drawer.", pen_scene(), "test"
        ),
        TaskSpec("desktop_02", "Desktop", "Wipe the desk with the cloth.", wipe_scene(), "test"),
    ]
    return {s.id: write_task(root, s)["optimal_cost"] for s in specs}


CORN_OPTIMAL = """\
pick_up(orange_bowl, rack)
put_down(orange_bowl)
pick_up(lid, pot)
pick_up(corn, pot)
put_down(corn, orange_bowl)
open(yellow_drawer)
pick_up(towel, yellow_drawer)
wipe(towel, table)
put_down(towel, yellow_drawer)
close(yellow_drawer)
"""

CORN_WORDS = """\
1. Take the orange bowl off the rack and put it down on the table.
2. Remove the lid from the pot.
3. Take the corn out of the pot, then place it into the orange bowl.
4. Open the yellow drawer; take out the towel.
5. Wipe the table with the towel.
6. Put the towel back in the drawer and shut the drawer.
"""

PEN_EXTRA_STEP = """\
(open_drawer green_drawer)
(pick_from_drawer pen green_drawer)
(put_on_table pen desk)
(close_drawer green_drawer)
"""

BLOCKS_INAPPLICABLE = "pick up the red block\nstack the red block on the blue block\n"
WIPE_UNMET = "pick_up(cloth)\n"
PARSE_ERROR = "dance with the towel\n"
