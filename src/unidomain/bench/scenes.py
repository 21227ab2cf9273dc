"""A benchmark scene: objects and facts, and its views (reference and gold problems, words, image).

Facts are written once, in the reference world's vocabulary with the table left implicit
(`("on_table", "cup")`); `reference_problem` and `gold_problem` turn them into the two PDDL
problems, `describe` into sentences and `render` into a labelled Pillow drawing.
"""

from __future__ import annotations

import io
import itertools
from dataclasses import dataclass, field

from PIL import Image, ImageDraw, ImageFont

from unidomain.pddl.model import Atom, Literal, Problem

Fact = tuple[str, ...]

# Reference-world type -> meta-domain type (data/meta); None: the meta-domain has no such thing.
META_TYPES: dict[str, str | None] = {
    "block": "block",
    "cloth": "cloth",
    "lid": "lid",
    "utensil": "item",
    "cup": "item",
    "food": "item",
    "tool": "item",
    "book": "item",
    "document": "item",
    "box": "item",
    "drawer": "drawer",
    "pot": "pot",
    "bowl": "bowl",
    "rack": "rack",
    "spot": "spot",
    "table": "surface",
    "surface": "surface",
    "appliance": None,
    "button": None,
    "support": None,
}

# Reference predicate -> meta predicate; None: not expressible in the meta-domain.
META_PREDICATES: dict[str, str | None] = {
    "hand_free": "hand_free",
    "on_table": "on_table",
    "on_block": "on_top_of",
    "clear": "is_clear",
    "in_drawer": "inside",
    "drawer_open": "drawer_open",
    "drawer_closed": "drawer_closed",
    "in_pot": "inside_pot",
    "lid_on": "lid_on",
    "uncovered": "uncovered",
    "in_bowl": "in_bowl",
    "on_rack": "on_rack",
    "dirty": "dirty",
    "clean": "clean",
    "flat": "flat",
    "folded": "folded",
    "scrunched": "scrunched",
    "full": "full",
    "filled": "full",
    "stirred": "stirred",
    "at": "at",
    "switched_on": None,
    "switched_off": None,
    "has_switch": None,
    "controls": None,
    "leaning": None,
}


class SceneError(ValueError):
    """A scene built inconsistently (a generator bug)."""


@dataclass
class Scene:
    """Objects (name -> reference type), facts of the initial state, and the goal."""

    table: str = "table"
    objects: dict[str, str] = field(default_factory=dict)
    facts: set[Fact] = field(default_factory=set)
    goal: list[Fact] = field(default_factory=list)
    stands: dict[str, str] = field(default_factory=dict)  # bowl -> the rack it stands on

    def __post_init__(self) -> None:
        self.objects.setdefault(self.table, "table")
        self.facts.add(("hand_free",))

    # -- building ---------------------------------------------------------------------------
    def add(self, name: str, kind: str) -> str:
        """Declare an object; a name is declared once."""
        if name in self.objects:
            raise SceneError(f"object {name!r} declared twice")
        if kind not in META_TYPES:
            raise SceneError(f"unknown kind {kind!r}")
        self.objects[name] = kind
        return name

    def has(self, name: str) -> bool:
        """Whether an object of that name exists."""
        return name in self.objects

    def fact(self, *fact: str) -> None:
        """Add an initial fact."""
        self.facts.add(tuple(fact))

    def want(self, *fact: str) -> None:
        """Add a goal fact (kept in order of addition, duplicates dropped)."""
        if tuple(fact) not in self.goal:
            self.goal.append(tuple(fact))

    def stack(self, blocks: list[str]) -> None:
        """A stack of blocks, bottom first, on the table."""
        for b in blocks:
            if not self.has(b):
                self.add(b, "block")
        self.fact("on_table", blocks[0])
        for below, above in itertools.pairwise(blocks):
            self.fact("on_block", above, below)
        self.fact("clear", blocks[-1])

    def drawer(self, name: str, is_open: bool = False) -> str:
        """A drawer, closed unless said otherwise."""
        self.add(name, "drawer")
        self.fact("drawer_open" if is_open else "drawer_closed", name)
        return name

    def pot(self, name: str, lid: str | None) -> str:
        """A pot, with its lid on when `lid` is given."""
        self.add(name, "pot")
        if lid:
            self.add(lid, "lid")
            self.fact("lid_on", lid, name)
        else:
            self.fact("uncovered", name)
        return name

    def place(self, name: str, kind: str, where: str | None = None) -> str:
        """An object on the table (where=None) or in/on a drawer, pot, bowl or rack."""
        self.add(name, kind)
        if where is None:
            self.fact("on_table", name)
            if kind == "block":
                self.fact("clear", name)
            return name
        relation = {"drawer": "in_drawer", "pot": "in_pot", "bowl": "in_bowl", "rack": "on_rack"}
        holder = self.objects.get(where)
        if holder not in relation:
            raise SceneError(f"{where!r} cannot hold things")
        self.fact(relation[holder], name, where)
        return name

    def cloth(self, name: str, where: str | None = None) -> str:
        """A flat cloth."""
        self.place(name, "cloth", where)
        self.fact("flat", name)
        return name

    # -- views ------------------------------------------------------------------------------
    def initial_facts(self) -> set[Fact]:
        """The initial state: the facts, and each standing bowl on its rack."""
        return self.facts | {("on_rack", bowl, rack) for bowl, rack in self.stands.items()}

    def location(self, name: str) -> tuple[str, str | None]:
        """(relation, holder) of where a thing is in the initial state."""
        for f in sorted(self.facts):
            if len(f) == 3 and f[1] == name and f[0] in _HOLDS:
                return f[0], f[2]
            if f == ("on_table", name):
                return "on_table", self.table
            if len(f) == 3 and f[0] in ("on_block", "at") and f[1] == name:
                return f[0], f[2]
        return "", None


_HOLDS = ("in_drawer", "in_pot", "in_bowl", "on_rack", "lid_on", "leaning")


def _reference_atom(scene: Scene, fact: Fact) -> Atom:
    if fact[0] == "on_table":
        return Atom("on_table", (fact[1], scene.table))
    return Atom(fact[0], fact[1:])


def reference_problem(scene: Scene, name: str) -> Problem:
    """The task in the reference world."""
    init = frozenset(_reference_atom(scene, f) for f in scene.initial_facts())
    goal = frozenset(Literal(_reference_atom(scene, f)) for f in scene.goal)
    return Problem(name, "skills", objects=dict(scene.objects), init=init, goal=goal)


def gold_problem(scene: Scene, name: str) -> tuple[Problem | None, str]:
    """The task in the meta-domain's vocabulary, or (None, why it cannot be said there)."""
    for f in scene.goal:
        if META_PREDICATES.get(f[0]) is None:
            return None, f"the meta-domain has no predicate for goal ({' '.join(f)})"
    objects = {n: t for n, k in scene.objects.items() if (t := META_TYPES[k]) is not None}
    init = set()
    for f in sorted(scene.initial_facts()):
        pred = META_PREDICATES.get(f[0])
        if pred is not None and all(a in objects for a in f[1:]):
            init.add(Atom(pred, f[1:]))
    for n, k in scene.objects.items():
        if k in ("table", "surface") and ("dirty", n) not in scene.facts:
            init.add(Atom("clean", (n,)))
    goal = frozenset(Literal(Atom(META_PREDICATES[f[0]] or "", f[1:])) for f in scene.goal)
    return Problem(name, "meta", objects=objects, init=frozenset(init), goal=goal), ""


# -- words ----------------------------------------------------------------------------------
def spoken(name: str) -> str:
    """`green_drawer` -> `green drawer`."""
    return name.replace("_", " ")


def _where(scene: Scene, name: str) -> str:
    rel, holder = scene.location(name)
    if rel == "on_table":
        return f"on the {spoken(scene.table)}"
    if rel == "on_block":
        return f"on the {spoken(holder or '')}"
    if rel == "at":
        return f"at the {spoken(holder or '')}"
    if rel == "on_rack":
        return f"on the {spoken(holder or '')}"
    if rel == "lid_on":
        return f"on the {spoken(holder or '')}"
    if rel:
        return f"in the {spoken(holder or '')}"
    return ""


def _state_words(scene: Scene, name: str) -> list[str]:
    words = []
    states = {
        "drawer_open": "open",
        "drawer_closed": "closed",
        "dirty": "dirty",
        "folded": "folded",
        "scrunched": "scrunched up",
        "full": "full",
        "filled": "filled",
        "stirred": "stirred",
        "switched_on": "switched on",
        "switched_off": "switched off",
    }
    for pred, word in states.items():
        if (pred, name) in scene.facts:
            words.append(word)
    return words


def describe(scene: Scene) -> str:
    """The scene in words: one sentence per object, in name order, then the hand."""
    lines = []
    for name in sorted(scene.objects):
        kind = scene.objects[name]
        states = _state_words(scene, name)
        where = _where(scene, name)
        if kind in ("table", "surface"):
            lines.append(f"The {spoken(name)} is {'dirty' if 'dirty' in states else 'clean'}.")
            continue
        parts = [f"The {spoken(name)}"]
        if states:
            parts.append(f"({', '.join(states)})")
        parts.append(f"is {where}." if where else "is in the scene.")
        if kind == "bowl" and name in scene.stands:
            parts[-1] = f"stands on the {spoken(scene.stands[name])}."
        if kind == "pot":
            lid = next((f[1] for f in scene.facts if f[0] == "lid_on" and f[2] == name), None)
            parts[-1] = "has its lid on." if lid else "is uncovered."
        if kind == "appliance":
            parts[-1] = "is on the desk."
        lines.append(" ".join(parts))
    for f in sorted(scene.facts):
        if f[0] == "controls":
            lines.append(f"The {spoken(f[1])} starts the {spoken(f[2])}.")
    lines.append("The robot has one hand, and it is free.")
    return "\n".join(lines) + "\n"


# -- image ----------------------------------------------------------------------------------
_COLOURS = {
    "red": (210, 50, 50),
    "blue": (60, 90, 210),
    "green": (60, 160, 70),
    "yellow": (235, 205, 40),
    "orange": (245, 140, 30),
    "purple": (140, 70, 170),
    "white": (245, 245, 245),
    "black": (50, 50, 50),
    "pink": (240, 150, 190),
    "brown": (140, 90, 50),
    "grey": (150, 150, 150),
}
_KIND_COLOURS = {
    "block": (200, 160, 90),
    "drawer": (205, 180, 120),
    "pot": (80, 80, 90),
    "bowl": (230, 230, 230),
    "rack": (150, 150, 150),
    "spot": (215, 215, 200),
    "box": (170, 130, 80),
    "appliance": (240, 240, 170),
    "support": (120, 100, 80),
    "button": (200, 60, 60),
}


def _colour(name: str, kind: str) -> tuple[int, int, int]:
    for word in name.split("_"):
        if word in _COLOURS:
            return _COLOURS[word]
    return _KIND_COLOURS.get(kind, (200, 200, 210))


def _label(draw: ImageDraw.ImageDraw, x: int, y: int, text: str) -> None:
    font = ImageFont.load_default()
    box = draw.textbbox((x, y), text, font=font)
    draw.rectangle((box[0] - 2, box[1] - 1, box[2] + 2, box[3] + 1), fill="white", outline="black")
    draw.text((x, y), text, fill="black", font=font)


def _stations(scene: Scene) -> list[tuple[str, list[str]]]:
    """What stands on or by the table, left to right: a holder and what it holds (top first)."""
    stations: list[tuple[str, list[str]]] = []
    on_block = {f[2]: f[1] for f in scene.facts if f[0] == "on_block"}
    holders = {"drawer", "pot", "bowl", "rack", "spot", "support"}
    held: dict[str, list[str]] = {}
    for name in sorted(scene.objects):
        rel, holder = scene.location(name)
        if holder is not None and rel not in ("on_table", "on_block"):
            held.setdefault(holder, []).append(name)
    for name in sorted(scene.objects):
        kind = scene.objects[name]
        rel, _ = scene.location(name)
        if kind == "block" and rel == "on_table":
            tower = [name]
            while tower[-1] in on_block:
                tower.append(on_block[tower[-1]])
            stations.append(("tower", list(reversed(tower))))
        elif kind in holders or kind == "appliance" or kind == "button":
            stations.append((name, held.get(name, [])))
        elif rel == "on_table" and kind not in ("table", "surface"):
            stations.append(("item", [name]))
    return stations


def _draw_station(
    draw: ImageDraw.ImageDraw, scene: Scene, x: int, station: tuple[str, list[str]]
) -> None:
    head, things = station
    base = 300
    if head == "tower":
        for i, block in enumerate(reversed(things)):
            y = base - (i + 1) * 28
            draw.rectangle((x, y, x + 90, y + 26), fill=_colour(block, "block"), outline="black")
            _label(draw, x + 4, y + 7, spoken(block))
        return
    if head == "item":
        name = things[0]
        kind = scene.objects[name]
        draw.rectangle(
            (x + 10, base - 40, x + 80, base - 2), fill=_colour(name, kind), outline="black"
        )
        _label(draw, x, base - 60, spoken(name))
        return
    kind = scene.objects[head]
    top = base + 20 if kind == "drawer" else base - 70
    draw.rectangle((x, top, x + 100, top + 60), fill=_colour(head, kind), outline="black", width=2)
    states = _state_words(scene, head)
    _label(draw, x, top + 64, spoken(head) + (f" ({', '.join(states)})" if states else ""))
    for i, thing in enumerate(things):
        _label(draw, x + 4, top + 6 + i * 16, spoken(thing))


def render(scene: Scene) -> bytes:
    """The scene as PNG bytes: the table, towers, holders with their contents, all labelled."""
    stations = _stations(scene)
    width = max(640, 30 + 120 * len(stations))
    img = Image.new("RGB", (width, 440), (222, 230, 240))
    draw = ImageDraw.Draw(img)
    dirty = ("dirty", scene.table) in scene.facts
    draw.rectangle((10, 300, width - 10, 320), fill=(150, 105, 60), outline="black")
    _label(draw, 14, 420, f"{spoken(scene.table)} ({'dirty' if dirty else 'clean'})")
    for i, station in enumerate(stations):
        _draw_station(draw, scene, 20 + 120 * i, station)
    _label(draw, width - 140, 10, "robot hand (free)")
    others = [n for n, k in sorted(scene.objects.items()) if k == "surface"]
    for i, name in enumerate(others):
        states = "dirty" if ("dirty", name) in scene.facts else "clean"
        _label(draw, 14, 10 + 18 * i, f"{spoken(name)} ({states})")
    out = io.BytesIO()
    img.save(out, format="PNG", optimize=False)
    return out.getvalue()
