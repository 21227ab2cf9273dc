"""Seeded task generators for the four classes, and the paper's two published tasks by hand.

Each generator draws a scene and a few sub-goals from `random.Random(seed)`; a sub-goal adds its
objects (with implicit preconditions: closed drawers, lids on pots, stacked blocks), its goal
facts and its sentence. Distractor objects are added that no goal needs.
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from unidomain.bench.scenes import Scene, spoken

CLASSES = ("BlockWorld", "Desktop", "Kitchen", "Combination")
TASKS_PER_CLASS = 25
COLOURS = ("red", "blue", "green", "yellow", "orange", "purple", "white", "black", "pink", "brown")


@dataclass
class TaskSpec:
    """One task before it is solved and written: id, class, words, scene, where it came from."""

    id: str
    cls: str
    instruction: str
    scene: Scene
    source: str


@dataclass
class _Ctx:
    """Shared holders of one task (drawers, bowls, pots) so sub-goals can reuse them."""

    rng: random.Random
    scene: Scene
    sentences: list[str] = field(default_factory=list)

    def fresh(self, pool: tuple[str, ...] | list[str]) -> str:
        options = [n for n in pool if not self.scene.has(n)]
        if not options:
            raise ValueError(f"name pool exhausted: {pool}")
        return self.rng.choice(options)

    def holder(self, kind: str) -> str:
        """An existing holder of that kind, or a new one (drawers closed, pots with a lid)."""
        have = sorted(n for n, k in self.scene.objects.items() if k == kind)
        if have and self.rng.random() < 0.6:
            return self.rng.choice(have)
        colour = self.fresh([f"{c}_{kind}" for c in COLOURS])
        if kind == "drawer":
            return self.scene.drawer(colour)
        if kind == "pot":
            lid = f"{colour}_lid"
            return self.scene.pot(colour, lid)
        if kind == "bowl":
            self.scene.add(colour, "bowl")
            rack = "rack" if self.scene.has("rack") else self.scene.add("rack", "rack")
            self.scene.stands[colour] = rack
            return colour
        return self.scene.add(colour, kind)

    def say(self, sentence: str) -> None:
        self.sentences.append(sentence[0].upper() + sentence[1:])


def _the(name: str) -> str:
    return f"the {spoken(name)}"


def _partition(rng: random.Random, items: list[str], parts: int) -> list[list[str]]:
    order = list(items)
    rng.shuffle(order)
    k = min(parts, len(order))
    cuts = sorted(rng.sample(range(1, len(order)), k - 1)) if k > 1 else []
    bounds = [0, *cuts, len(order)]
    return [order[a:b] for a, b in itertools.pairwise(bounds)]


def _tower_words(tower: list[str]) -> str:
    if len(tower) == 1:
        return f"{_the(tower[0])} alone on the table"
    return ", ".join(_the(b) for b in reversed(tower))


# -- BlockWorld -------------------------------------------------------------------------------
def _blocks_rebuild(ctx: _Ctx, n: int) -> None:
    rng = ctx.rng
    blocks = [f"{c}_block" for c in rng.sample(COLOURS, n)]
    start = _partition(rng, blocks, rng.randint(1, 3))
    goal = start
    while {tuple(t) for t in goal} == {tuple(t) for t in start}:
        goal = _partition(rng, blocks, rng.randint(1, 3))
    for tower in start:
        ctx.scene.stack(tower)
    for tower in goal:
        ctx.scene.want("on_table", tower[0])
        for below, above in itertools.pairwise(tower):
            ctx.scene.want("on_block", above, below)
    words = "; ".join(_tower_words(t) for t in sorted(goal, key=lambda t: t[0]))
    count = len(goal)
    ctx.say(
        f"rearrange the blocks into {count} tower{'s' if count > 1 else ''}, each listed "
        f"from top to bottom: {words}."
    )


def _blocks_sort(ctx: _Ctx, n: int) -> None:
    rng = ctx.rng
    colours = rng.sample(COLOURS[:6], 2)
    blocks = [f"{colours[i % 2]}_block_{i // 2 + 1}" for i in range(n)]
    for tower in _partition(rng, blocks, rng.randint(2, 3)):
        ctx.scene.stack(tower)
    for colour in colours:
        bowl = f"{colour}_bowl"
        ctx.scene.place(bowl, "bowl")
        for b in blocks:
            if b.startswith(colour):
                ctx.scene.want("in_bowl", b, bowl)
    ctx.say(
        f"sort the blocks by colour: every {colours[0]} block into the {colours[0]} bowl and "
        f"every {colours[1]} block into the {colours[1]} bowl."
    )


def _blocks_from_drawer(ctx: _Ctx, n: int) -> None:
    rng = ctx.rng
    blocks = [f"{c}_block" for c in rng.sample(COLOURS, n)]
    stored = rng.sample(blocks, rng.randint(1, 2))
    rest = [b for b in blocks if b not in stored]
    drawer = ctx.holder("drawer")
    for b in stored:
        ctx.scene.place(b, "block", drawer)
    for tower in _partition(rng, rest, rng.randint(1, 2)):
        ctx.scene.stack(tower)
    tower = list(blocks)
    rng.shuffle(tower)
    ctx.scene.want("on_table", tower[0])
    for below, above in itertools.pairwise(tower):
        ctx.scene.want("on_block", above, below)
    ctx.say(f"build one tower, from top to bottom: {_tower_words(tower)}.")
    if rng.random() < 0.5:
        ctx.scene.want("drawer_closed", drawer)
        ctx.say(f"leave {_the(drawer)} closed.")


def _distractors(ctx: _Ctx, pool: tuple[tuple[str, str], ...], count: int) -> None:
    holders = sorted(
        n for n, k in ctx.scene.objects.items() if k in ("drawer", "rack", "bowl", "pot")
    )
    for _ in range(count):
        options = [(n, k) for n, k in pool if not ctx.scene.has(n)]
        if not options:
            return
        name, kind = ctx.rng.choice(options)
        where = ctx.rng.choice([None, *holders]) if holders else None
        if kind == "cloth":
            ctx.scene.cloth(name, where)
        else:
            ctx.scene.place(name, kind, where)


_DESK_THINGS = (
    ("pen", "tool"),
    ("stapler", "tool"),
    ("scissors", "tool"),
    ("tape", "tool"),
    ("ruler", "tool"),
    ("calculator", "tool"),
    ("eraser", "tool"),
    ("notebook", "book"),
)
_KITCHEN_THINGS = (
    ("fork", "tool"),
    ("knife", "tool"),
    ("ladle", "tool"),
    ("salt_shaker", "tool"),
    ("mug", "cup"),
    ("apple", "food"),
    ("banana", "food"),
)


def blockworld(rng: random.Random) -> tuple[Scene, str]:
    """A block task: rebuild towers, sort by colour, or a tower with blocks in a drawer."""
    ctx = _Ctx(rng, Scene())
    kind = rng.randrange(3)
    if kind == 0:
        _blocks_rebuild(ctx, rng.randint(4, 7))
    elif kind == 1:
        _blocks_sort(ctx, rng.randint(4, 6))
    else:
        _blocks_from_drawer(ctx, rng.randint(4, 6))
    _distractors(ctx, (("mug", "cup"), ("pen", "tool"), ("apple", "food")), rng.randint(0, 2))
    return ctx.scene, " ".join(ctx.sentences)


# -- Desktop ----------------------------------------------------------------------------------
def _store(ctx: _Ctx) -> None:
    name = ctx.fresh([n for n, _ in _DESK_THINGS])
    kind = dict(_DESK_THINGS)[name]
    drawer = ctx.holder("drawer")
    ctx.scene.place(name, kind, None)
    ctx.scene.want("in_drawer", name, drawer)
    if ctx.rng.random() < 0.6:
        ctx.scene.want("drawer_closed", drawer)
        ctx.say(f"put {_the(name)} away in {_the(drawer)} and close it.")
    else:
        ctx.say(f"put {_the(name)} into {_the(drawer)}.")


def _retrieve(ctx: _Ctx) -> None:
    name = ctx.fresh([n for n, _ in _DESK_THINGS])
    kind = dict(_DESK_THINGS)[name]
    drawer = ctx.holder("drawer")
    ctx.scene.place(name, kind, drawer)
    ctx.scene.want("on_table", name)
    ctx.say(f"take {_the(name)} out of {_the(drawer)} and put it on {_the(ctx.scene.table)}.")


def _wipe(ctx: _Ctx, surface: str | None = None) -> None:
    scene = ctx.scene
    target = surface or scene.table
    if not scene.has(target):
        scene.add(target, "surface")
    scene.fact("dirty", target)
    cloth = ctx.fresh(["cloth", "rag", "sponge", "towel"])
    drawer = ctx.holder("drawer") if ctx.rng.random() < 0.6 else None
    scene.cloth(cloth, drawer)
    scene.want("clean", target)
    where = f" from {_the(drawer)}" if drawer else ""
    if drawer and ctx.rng.random() < 0.6:
        scene.want("in_drawer", cloth, drawer)
        scene.want("drawer_closed", drawer)
        ctx.say(
            f"wipe {_the(target)} with {_the(cloth)}{where}, then put it back and shut the drawer."
        )
    else:
        ctx.say(f"wipe {_the(target)} with {_the(cloth)}{where}.")


def _fold(ctx: _Ctx) -> None:
    cloth = ctx.fresh(["napkin", "tea_towel", "shirt", "tissue"])
    ctx.scene.cloth(cloth, None)
    if ctx.rng.random() < 0.7:
        ctx.scene.want("folded", cloth)
        ctx.say(f"fold {_the(cloth)}.")
    else:
        ctx.scene.want("scrunched", cloth)
        ctx.say(f"scrunch up {_the(cloth)}.")


def _documents(ctx: _Ctx) -> None:
    docs = ctx.rng.sample(["report", "letter", "invoice", "receipt", "form"], ctx.rng.randint(2, 3))
    drawer = ctx.holder("drawer")
    for d in docs:
        ctx.scene.place(d, "document", None)
        ctx.scene.want("in_drawer", d, drawer)
    ctx.scene.want("drawer_closed", drawer)
    names = ", ".join(_the(d) for d in docs[:-1]) + f" and {_the(docs[-1])}"
    ctx.say(f"file the documents: {names} go into {_the(drawer)}, which must end up closed.")


def _push(ctx: _Ctx) -> None:
    box = ctx.fresh(["box", "crate", "paper_box"])
    spots = ["left_corner", "right_corner", "middle_spot"]
    start, end = ctx.rng.sample(spots, 2)
    for s in (start, end):
        if not ctx.scene.has(s):
            ctx.scene.add(s, "spot")
    ctx.scene.add(box, "box")
    ctx.scene.fact("at", box, start)
    ctx.scene.want("at", box, end)
    ctx.say(f"push {_the(box)} to {_the(end)}.")


def _lamp(ctx: _Ctx) -> None:
    if ctx.rng.random() < 0.5:
        ctx.scene.add("lamp", "appliance")
        ctx.scene.fact("switched_off", "lamp")
        ctx.scene.fact("has_switch", "lamp")
        ctx.scene.want("switched_on", "lamp")
        ctx.say("turn on the lamp.")
    else:
        ctx.scene.add("printer", "appliance")
        ctx.scene.add("printer_button", "button")
        ctx.scene.fact("switched_off", "printer")
        ctx.scene.fact("controls", "printer_button", "printer")
        ctx.scene.want("switched_on", "printer")
        ctx.say("start the printer by pressing its button.")


def _lean(ctx: _Ctx) -> None:
    book = ctx.fresh(["book", "folder", "manual"])
    ctx.scene.place(book, "book", ctx.holder("drawer") if ctx.rng.random() < 0.5 else None)
    ctx.scene.add("bookend", "support")
    ctx.scene.want("leaning", book, "bookend")
    ctx.say(f"lean {_the(book)} against the bookend.")


def _compose(
    ctx: _Ctx,
    pool: Sequence[Callable[[_Ctx], None]],
    count: int,
    extra: Callable[[_Ctx], None] | None = None,
) -> None:
    chosen = ctx.rng.sample(list(pool), count)
    if extra is not None:
        chosen.append(extra)
    for sub in chosen:
        sub(ctx)


def desktop(rng: random.Random, index: int) -> tuple[Scene, str]:
    """A desk task: store, retrieve, wipe, fold, file, push; some need a lamp or a lean."""
    ctx = _Ctx(rng, Scene(table="desk"))
    pool = [_store, _retrieve, _wipe, _fold, _documents, _push]
    extra = [_lamp, _lean][index % 2] if index % 6 == 5 else None
    _compose(ctx, pool, rng.randint(3, 4), extra)
    _distractors(ctx, _DESK_THINGS, rng.randint(1, 2))
    return ctx.scene, " ".join(ctx.sentences)


# -- Kitchen ----------------------------------------------------------------------------------
_FOODS = ("corn", "carrot", "potato", "egg", "tomato", "onion")


def _pot_to_bowl(ctx: _Ctx) -> None:
    food = ctx.fresh(_FOODS)
    pot = ctx.holder("pot")
    bowl = ctx.holder("bowl")
    ctx.scene.place(food, "food", pot)
    ctx.scene.want("in_bowl", food, bowl)
    ctx.say(f"move {_the(food)} from {_the(pot)} into {_the(bowl)}.")


def _into_pot(ctx: _Ctx) -> None:
    food = ctx.fresh(_FOODS)
    pot = ctx.holder("pot")
    ctx.scene.place(food, "food", None)
    ctx.scene.want("in_pot", food, pot)
    lid = next((f[1] for f in sorted(ctx.scene.facts) if f[0] == "lid_on" and f[2] == pot), None)
    if lid and ctx.rng.random() < 0.6:
        ctx.scene.want("lid_on", lid, pot)
        ctx.say(f"cook {_the(food)}: put it in {_the(pot)} and cover the pot again.")
    else:
        ctx.say(f"put {_the(food)} into {_the(pot)}.")


def _stir(ctx: _Ctx) -> None:
    bowl = ctx.holder("bowl")
    spoon = ctx.fresh(["spoon", "whisk", "spatula"])
    drawer = ctx.holder("drawer") if ctx.rng.random() < 0.5 else None
    ctx.scene.place(spoon, "utensil", drawer)
    ctx.scene.want("stirred", bowl)
    if drawer:
        ctx.say(f"take {_the(spoon)} out of {_the(drawer)} and stir {_the(bowl)} with it.")
    else:
        ctx.say(f"stir {_the(bowl)} with {_the(spoon)}.")


def _pour(ctx: _Ctx) -> None:
    bowl = ctx.holder("bowl")
    cup = ctx.fresh(["milk_cup", "water_cup", "juice_cup"])
    rack = "rack" if ctx.scene.has("rack") else ctx.scene.add("rack", "rack")
    ctx.scene.place(cup, "cup", rack if ctx.rng.random() < 0.5 else None)
    ctx.scene.fact("full", cup)
    ctx.scene.want("filled", bowl)
    if ctx.rng.random() < 0.5:
        ctx.scene.want("on_rack", cup, rack)
        ctx.say(f"pour {_the(cup)} into {_the(bowl)} and leave the cup on the rack.")
    else:
        ctx.say(f"pour {_the(cup)} into {_the(bowl)}.")


def _rack(ctx: _Ctx) -> None:
    thing = ctx.fresh(["plate", "cutting_board", "mug", "glass"])
    rack = "rack" if ctx.scene.has("rack") else ctx.scene.add("rack", "rack")
    kind = "cup" if thing in ("mug", "glass") else "tool"
    if ctx.rng.random() < 0.5:
        ctx.scene.place(thing, kind, None)
        ctx.scene.want("on_rack", thing, rack)
        ctx.say(f"put {_the(thing)} on {_the(rack)} to dry.")
    else:
        ctx.scene.place(thing, kind, rack)
        ctx.scene.want("on_table", thing)
        ctx.say(f"take {_the(thing)} off {_the(rack)} and set it on {_the(ctx.scene.table)}.")


def _counter(ctx: _Ctx) -> None:
    _wipe(ctx, "counter" if not ctx.scene.has("counter") else None)


def kitchen(rng: random.Random) -> tuple[Scene, str]:
    """A kitchen task: pot to bowl, into the pot, stir, pour, rack, wipe, fold."""
    ctx = _Ctx(rng, Scene())
    pool = [_pot_to_bowl, _into_pot, _stir, _pour, _rack, _counter, _fold]
    _compose(ctx, pool, rng.randint(3, 4))
    _distractors(ctx, _KITCHEN_THINGS, rng.randint(1, 2))
    return ctx.scene, " ".join(ctx.sentences)


# -- Combination ------------------------------------------------------------------------------
def _small_blocks(ctx: _Ctx) -> None:
    rng = ctx.rng
    if rng.random() < 0.5:
        _blocks_rebuild(ctx, rng.randint(3, 4))
    else:
        blocks = [f"{c}_block" for c in rng.sample(COLOURS, 3)]
        ctx.scene.stack(blocks)
        bowl = ctx.holder("bowl")
        ctx.scene.want("in_bowl", blocks[0], bowl)
        ctx.say(f"put {_the(blocks[0])}, at the bottom of the stack, into {_the(bowl)}.")


def combination(rng: random.Random, index: int) -> tuple[Scene, str]:
    """Across all three: a block sub-goal, desk sub-goals and kitchen sub-goals in one scene."""
    ctx = _Ctx(rng, Scene())
    _small_blocks(ctx)
    _compose(ctx, [_store, _retrieve, _wipe, _fold, _documents, _push], 1)
    _compose(ctx, [_pot_to_bowl, _into_pot, _stir, _pour, _rack], rng.randint(1, 2))
    if index % 12 == 11:
        _lamp(ctx)
    _distractors(ctx, _KITCHEN_THINGS + _DESK_THINGS, rng.randint(1, 2))
    return ctx.scene, " ".join(ctx.sentences)


# -- the paper's published tasks --------------------------------------------------------------
def eight_blocks() -> TaskSpec:
    """The 8-block task: one stack 1 5 7 6 2 8 4 3 (top to bottom) into 1 3 5 7 and 2 4 6 8."""
    scene = Scene()
    scene.stack(["b3", "b4", "b8", "b2", "b6", "b7", "b5", "b1"])
    for tower in (["b7", "b5", "b3", "b1"], ["b8", "b6", "b4", "b2"]):
        scene.want("on_table", tower[0])
        for below, above in itertools.pairwise(tower):
            scene.want("on_block", above, below)
    instruction = (
        "The eight blocks stand in one stack, from top to bottom b1, b5, b7, b6, b2, b8, b4, b3. "
        "Rearrange them into two stacks, from top to bottom b1, b3, b5, b7 and b2, b4, b6, b8."
    )
    source = "paper: the 8-block two-stack task (data/examples/blocks/eight-blocks.pddl)"
    return TaskSpec("blocks_01", "BlockWorld", instruction, scene, source)


def corn_towel() -> TaskSpec:
    """The overview task of data/demo: corn from the pot to the orange bowl, wipe with the towel."""
    scene = Scene()
    scene.fact("dirty", "table")
    scene.pot("pot", "lid")
    scene.place("corn", "food", "pot")
    scene.add("rack", "rack")
    scene.add("orange_bowl", "bowl")
    scene.stands["orange_bowl"] = "rack"
    scene.drawer("yellow_drawer")
    scene.cloth("towel", "yellow_drawer")
    for goal in (
        ("clean", "table"),
        ("drawer_closed", "yellow_drawer"),
        ("in_bowl", "corn", "orange_bowl"),
        ("in_drawer", "towel", "yellow_drawer"),
    ):
        scene.want(*goal)
    instruction = (
        "Move the corn from the pot into the orange bowl, wipe the table with the towel in the "
        "drawer and put it back to the closed drawer."
    )
    source = "paper: the overview corn and towel task (data/demo)"
    return TaskSpec("kitchen_01", "Kitchen", instruction, scene, source)


def hard_blocks() -> TaskSpec:
    """By hand: reverse a six-block tower and crown it with a block kept in a closed drawer."""
    scene = Scene()
    tower = [
        "red_block",
        "blue_block",
        "green_block",
        "yellow_block",
        "orange_block",
        "purple_block",
    ]
    scene.stack(tower)
    scene.drawer("wooden_drawer")
    scene.place("white_block", "block", "wooden_drawer")
    scene.place("mug", "cup", None)
    goal = [*reversed(tower), "white_block"]
    scene.want("on_table", goal[0])
    for below, above in itertools.pairwise(goal):
        scene.want("on_block", above, below)
    scene.want("drawer_closed", "wooden_drawer")
    words = (
        "Turn the tower upside down: from top to bottom it must read white, red, blue, green, "
        "yellow, orange, purple, with the white block from the wooden drawer on top. Leave the "
        "drawer closed and do not move the mug."
    )
    return TaskSpec("blocks_25", "BlockWorld", words, scene, "by hand: reversed tower")


def hard_desktop() -> TaskSpec:
    """By hand: tidy the whole desk for the night."""
    scene = Scene(table="desk")
    scene.fact("dirty", "desk")
    scene.drawer("blue_drawer")
    scene.drawer("green_drawer")
    scene.cloth("cloth", "blue_drawer")
    scene.cloth("napkin", None)
    for doc in ("report", "letter", "invoice"):
        scene.place(doc, "document", None)
    scene.place("pen", "tool", None)
    scene.place("stapler", "tool", "green_drawer")
    scene.place("ruler", "tool", None)
    for spot in ("left_corner", "middle_spot"):
        scene.add(spot, "spot")
    scene.add("paper_box", "box")
    scene.fact("at", "paper_box", "middle_spot")
    for goal in (
        ("in_drawer", "report", "blue_drawer"),
        ("in_drawer", "letter", "blue_drawer"),
        ("in_drawer", "invoice", "blue_drawer"),
        ("in_drawer", "pen", "green_drawer"),
        ("on_table", "stapler"),
        ("clean", "desk"),
        ("in_drawer", "cloth", "blue_drawer"),
        ("folded", "napkin"),
        ("at", "paper_box", "left_corner"),
        ("drawer_closed", "blue_drawer"),
        ("drawer_closed", "green_drawer"),
    ):
        scene.want(*goal)
    words = (
        "Tidy the desk for the night: file the report, the letter and the invoice in the blue "
        "drawer; swap the pen and the stapler (the pen goes into the green drawer, the stapler "
        "comes out onto the desk); wipe the desk with the cloth from the blue drawer and put the "
        "cloth back; fold the napkin; push the paper box to the left corner. Both drawers must end "
        "up closed; the ruler stays where it is."
    )
    return TaskSpec("desktop_25", "Desktop", words, scene, "by hand: tidy the desk")


def hard_kitchen() -> TaskSpec:
    """By hand: prepare a soup with two pots, lids, a rack, a drawer and a dirty counter."""
    scene = Scene()
    scene.add("counter", "surface")
    scene.fact("dirty", "counter")
    scene.pot("soup_pot", "soup_lid")
    scene.pot("small_pot", "small_lid")
    scene.add("rack", "rack")
    scene.add("white_bowl", "bowl")
    scene.stands["white_bowl"] = "rack"
    scene.drawer("cutlery_drawer")
    scene.place("spoon", "utensil", "cutlery_drawer")
    scene.cloth("sponge", "cutlery_drawer")
    scene.place("carrot", "food", None)
    scene.place("potato", "food", None)
    scene.place("corn", "food", "small_pot")
    scene.place("milk_cup", "cup", "rack")
    scene.fact("full", "milk_cup")
    scene.place("knife", "tool", None)
    for goal in (
        ("in_pot", "carrot", "soup_pot"),
        ("in_pot", "potato", "soup_pot"),
        ("lid_on", "soup_lid", "soup_pot"),
        ("in_bowl", "corn", "white_bowl"),
        ("filled", "white_bowl"),
        ("on_rack", "milk_cup", "rack"),
        ("stirred", "white_bowl"),
        ("in_drawer", "spoon", "cutlery_drawer"),
        ("clean", "counter"),
        ("drawer_closed", "cutlery_drawer"),
    ):
        scene.want(*goal)
    words = (
        "Make soup: put the carrot and the potato into the soup pot and cover it again. Move the "
        "corn from the small pot into the white bowl, pour the milk cup into the bowl and put the "
        "cup back on the rack, then stir the bowl with the spoon from the cutlery drawer and put "
        "the spoon back. Wipe the counter with the sponge and close the cutlery drawer."
    )
    return TaskSpec("kitchen_25", "Kitchen", words, scene, "by hand: make soup")


def hard_combination() -> TaskSpec:
    """By hand: blocks, desk and kitchen in one long task."""
    scene = Scene()
    scene.stack(["red_block", "green_block", "blue_block"])
    scene.drawer("yellow_drawer")
    scene.place("notebook", "book", "yellow_drawer")
    scene.cloth("towel", "yellow_drawer")
    scene.fact("dirty", "table")
    scene.pot("pot", "lid")
    scene.place("egg", "food", "pot")
    scene.add("rack", "rack")
    scene.add("orange_bowl", "bowl")
    scene.stands["orange_bowl"] = "rack"
    scene.place("spoon", "utensil", None)
    scene.place("pen", "tool", None)
    for goal in (
        ("on_table", "blue_block"),
        ("on_block", "green_block", "blue_block"),
        ("on_block", "red_block", "green_block"),
        ("on_table", "notebook"),
        ("clean", "table"),
        ("in_drawer", "towel", "yellow_drawer"),
        ("in_drawer", "pen", "yellow_drawer"),
        ("drawer_closed", "yellow_drawer"),
        ("in_bowl", "egg", "orange_bowl"),
        ("stirred", "orange_bowl"),
    ):
        scene.want(*goal)
    words = (
        "Turn the block tower upside down (blue at the bottom, then green, red on top). Take the "
        "notebook out of the yellow drawer, wipe the table with the towel from the same drawer and "
        "put the towel back together with the pen, leaving the drawer closed. Move the egg from "
        "the pot into the orange bowl and stir the bowl with the spoon."
    )
    return TaskSpec("combo_25", "Combination", words, scene, "by hand: everything at once")


HAND_WRITTEN: dict[str, Callable[[], TaskSpec]] = {
    "blocks_01": eight_blocks,
    "kitchen_01": corn_towel,
    "blocks_25": hard_blocks,
    "desktop_25": hard_desktop,
    "kitchen_25": hard_kitchen,
    "combo_25": hard_combination,
}
"""Tasks written by hand: the paper's two published tasks and the hardest of each class."""

_PREFIX = {
    "BlockWorld": "blocks",
    "Desktop": "desktop",
    "Kitchen": "kitchen",
    "Combination": "combo",
}


def task_ids() -> list[tuple[str, str]]:
    """(class, task id) of every task of the suite, in suite order."""
    return [
        (cls, f"{_PREFIX[cls]}_{i:02d}") for cls in CLASSES for i in range(1, TASKS_PER_CLASS + 1)
    ]


def make_task(cls: str, task_id: str, seed: int) -> TaskSpec:
    """The task `task_id` of class `cls`, drawn from the suite seed (hand-written ones fixed)."""
    if task_id in HAND_WRITTEN:
        return HAND_WRITTEN[task_id]()
    index = int(task_id.rsplit("_", 1)[1])
    rng = random.Random(f"{seed}/{task_id}")
    if cls == "BlockWorld":
        scene, words = blockworld(rng)
    elif cls == "Desktop":
        scene, words = desktop(rng, index)
    elif cls == "Kitchen":
        scene, words = kitchen(rng)
    else:
        scene, words = combination(rng, index)
    return TaskSpec(task_id, cls, words, scene, f"generated: seed {seed}, {task_id}")
