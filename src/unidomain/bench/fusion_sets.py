"""Held-out fusion quality set: atomize external domains into renamed atomic domains, with truth.

The synonym list below was written from the source domains' names alone, before any fusion
result on this set was seen, and is committed on its own: tuning the judge must never edit it.
Each word maps to how another author (or a VLM) might plausibly say it; many alternatives share
no word and no spelling with the original (`carry` / `transporting`, `free` / `vacant`).
"""

from __future__ import annotations

import itertools
import random
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from unidomain.domains import write_domain_folder
from unidomain.domains.atomic import default_meta
from unidomain.domains.meta import DomainMeta, source_ref
from unidomain.errors import InputError
from unidomain.files import atomic_write_json
from unidomain.pddl.model import (
    EQUALITY,
    Atom,
    Domain,
    Literal,
    Operator,
    Predicate,
    Problem,
    TypedName,
)
from unidomain.pddl.reader import parse_domain, read_text

# word of an original name -> alternatives another author might write (frozen: see above)
HELDOUT_SYNONYMS: dict[str, tuple[str, ...]] = {
    # places and positions
    "at": ("located_at", "positioned_at", "situated"),
    "in": ("inside", "within", "loaded_in"),
    "on": ("on_top_of", "upon", "resting_on"),
    "above": ("higher_than", "over"),
    "next": ("successor", "following", "adjacent_to"),
    "link": ("road", "connection", "connected"),
    "path": ("trail", "footpath", "walkway"),
    "location": ("place", "spot", "site"),
    "place": ("spot", "site"),
    "room": ("chamber", "area"),
    "city": ("town", "municipality"),
    "floor": ("storey", "level"),
    "origin": ("start_floor", "source_floor"),
    "destin": ("destination", "goal_floor"),
    "direction": ("heading", "bearing"),
    "kitchen": ("galley", "cookroom"),
    "tray": ("platter", "serving_tray"),
    "table": ("desk", "counter"),
    "ontable": ("on_table", "on_counter"),
    "curb": ("kerb", "sidewalk"),
    "behind": ("after", "back_of"),
    # agents and vehicles
    "robby": ("robot", "bot"),
    "robot": ("bot", "agent"),
    "gripper": ("hand", "claw"),
    "hand": ("gripper", "manipulator"),
    "truck": ("lorry", "van"),
    "airplane": ("plane", "jet"),
    "aircraft": ("plane", "jet"),
    "airport": ("airfield", "aerodrome"),
    "lift": ("elevator", "raise"),
    "hoist": ("crane", "winch"),
    "driver": ("chauffeur", "operator"),
    "person": ("traveller", "passenger"),
    "passenger": ("rider", "traveller"),
    "car": ("vehicle", "auto"),
    "satellite": ("spacecraft", "probe"),
    "instrument": ("sensor", "device"),
    # objects
    "ball": ("sphere", "orb"),
    "package": ("parcel", "shipment"),
    "crate": ("box", "case"),
    "pallet": ("platform", "skid"),
    "surface": ("support", "base"),
    "depot": ("warehouse", "storehouse"),
    "distributor": ("dispatcher", "outlet"),
    "shot": ("glass", "shot_glass"),
    "shaker": ("mixer", "blender"),
    "cocktail": ("drink", "beverage"),
    "ingredient": ("component", "element"),
    "dispenser": ("tap", "spout"),
    "sandwich": ("sub", "snack"),
    "bread": ("loaf", "bun"),
    "content": ("filling", "topping"),
    "child": ("kid", "pupil"),
    "tent": ("shelter", "camp"),
    "shoe": ("footwear", "boot"),
    "sock": ("stocking", "hosiery"),
    "image": ("picture", "photo"),
    "mode": ("setting", "configuration"),
    "fuel": ("gas", "petrol"),
    "level": ("grade", "amount"),
    "flevel": ("fuel_grade", "tank_level"),
    # states
    "free": ("vacant", "unoccupied", "available"),
    "empty": ("vacant", "unfilled", "bare"),
    "handempty": ("hand_vacant", "nothing_held"),
    "clear": ("unobstructed", "nothing_above", "uncovered"),
    "clean": ("spotless", "washed"),
    "used": ("dirtied", "consumed"),
    "available": ("ready", "idle"),
    "carry": ("transporting", "holding", "bearing"),
    "holding": ("grasping", "clutching", "carrying"),
    "lifting": ("raising", "hoisting"),
    "driving": ("operating", "steering"),
    "boarded": ("aboard", "embarked"),
    "served": ("delivered", "satisfied"),
    "waiting": ("expecting", "queued"),
    "calibrated": ("tuned", "adjusted"),
    "calibration": ("tuning", "alignment"),
    "target": ("objective", "aim"),
    "pointing": ("aimed", "facing"),
    "power": ("energy", "electricity"),
    "avail": ("available", "spare"),
    "supports": ("handles", "offers"),
    "board": ("embark", "get_in"),
    "have": ("got", "owns"),
    "shaked": ("shaken", "mixed"),
    "unshaked": ("unshaken", "unmixed"),
    "contains": ("holds", "filled_with"),
    "dispenses": ("pours", "serves"),
    "part1": ("first_part", "base_part"),
    "part2": ("second_part", "top_part"),
    "allergic": ("intolerant", "sensitive"),
    "gluten": ("wheat", "gliadin"),
    "notexist": ("not_made", "unprepared"),
    "exist": ("made", "prepared"),
    "partners": ("companions", "couple"),
    "walked": ("hiked", "traversed"),
    "up": ("pitched", "raised"),
    "down": ("folded", "struck"),
    "wearing": ("dressed_in", "has_on"),
    "bare": ("barefoot", "unshod"),
    # actions
    "pick": ("grab", "grasp", "take"),
    "drop": ("release", "put_down", "let_go"),
    "move": ("go", "travel", "relocate"),
    "depart": ("exit", "alight", "get_off"),
    "load": ("stow", "put_into"),
    "unload": ("unstow", "take_out"),
    "drive": ("steer", "ride", "motor"),
    "fly": ("jet_to", "air_travel"),
    "walk": ("stroll", "hike", "go_on_foot"),
    "disembark": ("get_out", "leave"),
    "debark": ("alight", "deplane"),
    "refuel": ("replenish", "top_up"),
    "zoom": ("speed", "rush"),
    "calibrate": ("tune", "adjust"),
    "switch": ("toggle", "flip"),
    "take": ("capture", "snap"),
    "turn": ("rotate", "slew"),
    "grasp": ("grab", "seize", "pick_up"),
    "leave": ("release", "put_down", "set_down"),
    "fill": ("pour_into", "top"),
    "refill": ("replenish", "top_up"),
    "pour": ("decant", "tip"),
    "shake": ("mix", "agitate"),
    "make": ("prepare", "assemble"),
    "serve": ("deliver", "hand_out"),
    "put": ("place", "set"),
    "goto": ("travel_to", "visit"),
    "puton": ("don", "wear"),
    "remove": ("take_off", "doff"),
}


# A second list, written on 2026-12-23 from the names of the extra tune sources (and the two
# added with it below) alone, before any fusion result on the renamed tune set was seen, for
# the words HELDOUT_SYNONYMS has no entry for. Frozen like the first: tuning must not edit it.
RENAMED_TUNE_SYNONYMS: dict[str, tuple[str, ...]] = {
    # places, shapes and positions
    "left": ("leftward", "west_of", "port"),
    "right": ("rightward", "east_of", "starboard"),
    "conn": ("linked", "joined", "adjacent"),
    "connected": ("linked", "joined", "reachable"),
    "neighbor": ("adjacent", "beside", "nearby"),
    "succ": ("after", "follows", "one_more"),
    "goal": ("target", "destination", "objective"),
    "nongoal": ("non_target", "ordinary", "plain"),
    "ground": ("floor", "earth"),
    "province": ("region", "territory", "district"),
    "planet": ("world", "orb"),
    "position": ("coordinate", "placement"),
    "height": ("elevation", "altitude", "tallness"),
    "visible": ("in_sight", "observable", "seen_from"),
    "counter": ("worktop", "bench"),
    "base": ("chassis", "platform"),
    # things
    "key": ("fob", "opener"),
    "newkey": ("fresh_key", "other_key"),
    "shape": ("form", "profile"),
    "lock": ("latch", "bolt"),
    "color": ("colour", "hue", "shade"),
    "block": ("cube", "brick"),
    "tile": ("square", "cell"),
    "blank": ("gap", "hole", "empty_cell"),
    "cart": ("trolley", "wagon"),
    "obstacle": ("obstruction", "barrier"),
    "wheel": ("tyre", "rim"),
    "jack": ("lifter", "car_jack"),
    "egg": ("yolk", "ovum"),
    "flour": ("meal", "powder"),
    "oven": ("stove", "kiln"),
    "pan": ("tin", "dish"),
    "soap": ("detergent", "cleanser"),
    "cake": ("sponge", "gateau"),
    "souffle": ("puff", "mousse"),
    "cheese": ("brie", "cheddar"),
    "chips": ("crisps", "fries"),
    "crackers": ("biscuits", "wafers"),
    "dip": ("salsa", "sauce"),
    "movie": ("film", "feature"),
    "rock": ("stone", "boulder"),
    "soil": ("dirt", "earth"),
    "store": ("bin", "compartment"),
    "data": ("readings", "results", "info"),
    "analysis": ("assay", "study"),
    "lander": ("base_station", "module"),
    "channel": ("band", "frequency"),
    "camera": ("imager", "cam"),
    "objective": ("lens", "optic"),
    "waypoint": ("marker", "checkpoint"),
    "rover": ("buggy", "explorer"),
    # states
    "locked": ("latched", "bolted", "secured"),
    "unlocked": ("unlatched", "unbolted", "accessible"),
    "loose": ("slack", "unscrewed", "lying"),
    "tight": ("snug", "firm", "secured"),
    "fastened": ("attached", "secured", "bolted_on"),
    "unfastened": ("detached", "unsecured"),
    "inflated": ("pumped", "filled_up"),
    "intact": ("whole", "undamaged", "sound"),
    "closed": ("shut", "sealed"),
    "painted": ("coloured", "colored", "coated"),
    "mixed": ("blended", "stirred", "combined"),
    "consumed": ("used_up", "spent"),
    "full": ("filled", "occupied", "loaded"),
    "handfull": ("hand_occupied", "grip_busy"),
    "handsfree": ("hands_idle", "grip_open"),
    "visited": ("seen", "toured", "been_at"),
    "done": ("finished", "complete"),
    "parked": ("stationed", "stopped"),
    "pushed": ("shoved", "nudged"),
    "pushing": ("shoving", "pressing"),
    "rewound": ("rewinded", "at_start"),
    "communicated": ("sent", "transmitted", "reported"),
    "equipped": ("fitted", "outfitted", "capable"),
    "active": ("live", "enabled", "on"),
    "harmony": ("peace", "calm"),
    "craves": ("desires", "longs_for", "wants"),
    "pain": ("ache", "hurt"),
    # actions
    "stack": ("pile", "place_on", "heap"),
    "unstack": ("unpile", "lift_off", "take_from"),
    "pickup": ("grab", "lift", "pick_up"),
    "putdown": ("set_down", "lay_down", "release"),
    "unlock": ("unlatch", "open_lock"),
    "change": ("swap", "switch", "alter"),
    "paint": ("colour", "coat", "spray"),
    "get": ("obtain", "fetch", "acquire"),
    "reset": ("zero", "clear", "restart"),
    "rewind": ("wind_back", "rerun"),
    "push": ("shove", "nudge", "press"),
    "create": ("build", "make", "spawn"),
    "destroy": ("remove", "demolish", "break"),
    "finish": ("complete", "end", "wrap_up"),
    "park": ("station", "stop"),
    "unpark": ("leave_station", "start_up"),
    "ungrasp": ("release", "let_go", "unhand"),
    "close": ("shut", "seal"),
    "open": ("unseal", "undo"),
    "fetch": ("retrieve", "get", "bring"),
    "inflate": ("pump", "blow_up"),
    "loosen": ("slacken", "undo"),
    "tighten": ("secure", "snug_up", "fasten"),
    "undo": ("unfasten", "detach"),
    "do": ("fasten", "attach"),
    "mix": ("blend", "stir", "combine"),
    "moveto": ("go_to", "travel_to", "head_to"),
    "navigate": ("drive", "travel", "roam"),
    "traverse": ("cross", "pass"),
    "sample": ("collect", "gather", "scoop"),
    "communicate": ("transmit", "send", "report"),
    "attack": ("assault", "strike"),
    "feast": ("dine", "eat"),
    "overcome": ("defeat", "conquer"),
    "succumb": ("yield", "give_in"),
    "inc": ("increase", "plus_one"),
    "dec": ("decrease", "minus_one"),
}

# A third list, written on 2026-12-24 from the names of the structure tune sources below alone,
# before any fusion result on that set was seen, for the words neither list above has an entry
# for. Frozen like the others: tuning must not edit it.
STRUCTURE_TUNE_SYNONYMS: dict[str, tuple[str, ...]] = {
    # relations and states
    "attacks": ("assails", "threatens", "menaces"),
    "eats": ("devours", "feeds_on", "preys_on"),
    "fears": ("dreads", "afraid_of", "scared_of"),
    "orbits": ("circles", "revolves_around"),
    "locale": ("whereabouts", "haunt"),
    "food": ("nourishment", "edible", "victual"),
    "pleasure": ("delight", "joy", "enjoyment"),
    "smaller": ("tinier", "narrower", "less_wide"),
    "compatible": ("matching", "fits_with", "stackable_with"),
    "storearea": ("storage_spot", "bay", "slot"),
    "transitarea": ("transit_zone", "corridor", "passage"),
    "whole": ("uncut", "entire", "unsliced"),
    "sliced": ("diced", "chopped", "cut_up"),
    "workspace": ("work_area", "cutting_board", "station"),
    "can": ("able", "may"),
    "is": ("currently", "now"),
    "normal": ("regular", "standard", "usual"),
    "updated": ("refreshed", "current", "synced"),
    "yes": ("true", "positive"),
    "no": ("false", "negative"),
    "endof": ("end_of", "after_all"),
    "desired": ("wanted", "required", "target"),
    "satisfied": ("met", "fulfilled", "achieved"),
    "less": ("fewer", "below", "under"),
    "lte": ("at_most", "le", "not_above"),
    "size": ("capacity", "volume", "bulk"),
    "sum": ("total", "sum_of", "added"),
    "count": ("tally", "number", "quantity"),
    "bag": ("sack", "pouch", "multiset"),
    # actions
    "drink": ("sip", "imbibe", "quaff"),
    "cut": ("chop", "sever", "carve"),
    "slice": ("dice", "chop_up", "cut_up"),
    "go": ("head", "proceed", "walk"),
    "out": ("outside", "exit", "away"),
    "act": ("action", "step", "do_it"),
    "wait": ("pause", "idle", "hold_on"),
    "to": ("into", "towards", "onto"),
}

# ---------------------------------------------------------------------------------------------
# The generator (written after the synonym list above; the list is its only vocabulary).

# (source id, domain file under the data root); none of them is used by data/atomic.
HELDOUT_SOURCES: tuple[tuple[str, str], ...] = (
    ("ipc-barman", "ipc-downward-benchmarks/barman-opt11-strips/domain.pddl"),
    ("ipc-childsnack", "ipc-downward-benchmarks/childsnack-opt14-strips/domain.pddl"),
    ("ipc-depot", "ipc-downward-benchmarks/depot/domain.pddl"),
    ("ipc-driverlog", "ipc-downward-benchmarks/driverlog/domain.pddl"),
    ("pddlgym-footwear", "pddlgym/pddlgym/pddl/footwear.pddl"),
    ("ipc-gripper", "ipc-downward-benchmarks/gripper/domain.pddl"),
    ("ipc-hiking", "ipc-downward-benchmarks/hiking-opt14-strips/domain.pddl"),
    ("ipc-logistics00", "ipc-downward-benchmarks/logistics00/domain.pddl"),
    ("ipc-miconic", "ipc-downward-benchmarks/miconic/domain.pddl"),
    ("ipc-parking", "ipc-downward-benchmarks/parking-opt11-strips/domain.pddl"),
    ("ipc-satellite", "ipc-downward-benchmarks/satellite/domain.pddl"),
    ("ipc-zenotravel", "ipc-downward-benchmarks/zenotravel/domain.pddl"),
)
TUNE, HOLDOUT = "tune", "holdout"

# A second, larger tune set: sources in neither data/atomic nor HELDOUT_SOURCES (nor a variant
# of a held-out source), added after the split above was fixed so that tuning can use more than
# six domains. HELDOUT_SYNONYMS was written for the twelve sources above, so many words here have
# no alternative and keep their names; arguments are still permuted, operators split among
# demonstrations and duplicated, and spelling styles changed. Never part of the holdout.
EXTRA_TUNE = "extra tune"
EXTRA_TUNE_SOURCES: tuple[tuple[str, str], ...] = (
    ("ipc-blocks", "ipc-downward-benchmarks/blocks/domain.pddl"),
    ("ipc-floortile", "ipc-downward-benchmarks/floortile-opt11-strips/domain.pddl"),
    ("ipc-grid", "ipc-downward-benchmarks/grid/domain.pddl"),
    ("ipc-logistics98", "ipc-downward-benchmarks/logistics98/domain.pddl"),
    ("ipc-movie", "ipc-downward-benchmarks/movie/domain.pddl"),
    ("ipc-sokoban", "ipc-downward-benchmarks/sokoban-opt08-strips/domain.pddl"),
    ("ipc-termes", "ipc-downward-benchmarks/termes-opt18-strips/domain.pddl"),
    ("ipc-tidybot", "ipc-downward-benchmarks/tidybot-opt11-strips/domain.pddl"),
    ("llmp-manipulation", "llm-plus-p/domains/manipulation/domain.pddl"),
    ("llmp-tyreworld", "llm-plus-p/domains/tyreworld/domain.pddl"),
    ("pddlgym-baking", "pddlgym/pddlgym/pddl/baking.pddl"),
    ("pddlgym-blocks", "pddlgym/pddlgym/pddl/blocks.pddl"),
    ("pddlgym-doors", "pddlgym/pddlgym/pddl/doors.pddl"),
    ("pddlgym-easygripper", "pddlgym/pddlgym/pddl/easygripper.pddl"),
    ("pddlgym-rearrangement", "pddlgym/pddlgym/pddl/rearrangement.pddl"),
    # a satellite-like rover, obfuscated names, a one-action grid
    ("ipc-visitall", "ipc-downward-benchmarks/visitall-opt11-strips/domain.pddl"),
    (
        "formalizer-mystery-blocks",
        "llm-as-pddl-formalizer/data/textual_mystery_blocksworld/Mystery_BlocksWorld-100_PDDL/"
        "domain.pddl",
    ),
    ("planetarium-floortile", "planetarium/planetarium/domains/floor-tile.pddl"),
    ("planetarium-rover", "planetarium/planetarium/domains/rover.pddl"),
)
# The renamed tune set: the extra tune sources (and sliding tiles, added with it) renamed with
# RENAMED_TUNE_SYNONYMS as well, so that, as in the held-out set, nearly every word of a name
# may change. It shows on tune sources what the extra tune set hides: names that share nothing.
RENAMED_TUNE = "renamed tune"
RENAMED_TUNE_SOURCES: tuple[tuple[str, str], ...] = (
    *EXTRA_TUNE_SOURCES,
    ("ipc-sliding-tiles", "ipc2016-unsolvability/domains/FINAL/sliding-tiles/domain.pddl"),
)
RENAMED_SYNONYMS: dict[str, tuple[str, ...]] = {**RENAMED_TUNE_SYNONYMS, **HELDOUT_SYNONYMS}
# The structure tune set: sources with the kind of structure the held-out
# sources have (from their domain files, never from results): one action in paired variants
# (bag-barman's cocktail pours, like childsnack's gluten-free serves), many static relations per
# operator (mystery's food chains, storage's areas, bag-gripper's counting), long parameter lists
# of one type, and grounded names that differ only in digits (psr). None is in data/atomic, and
# none is a variant of a held-out source (bag-barman and bag-gripper vary tune sources). Renamed
# with all three synonym lists.
STRUCTURE_TUNE = "structure tune"
STRUCTURE_TUNE_SOURCES: tuple[tuple[str, str], ...] = (
    ("ipc-bag-barman", "ipc2016-unsolvability/domains/FINAL/bag-barman/dom01.pddl"),
    ("ipc-bag-gripper", "ipc2016-unsolvability/domains/FINAL/bag-gripper/domain.pddl"),
    (
        "ipc-mystery",
        "ipc-potassco/ipc-1998/domains/mystery-prime-round-1-strips/additional-notes/"
        "domain-source-2.pddl",
    ),
    ("ipc-psr-small", "ipc-downward-benchmarks/psr-small/p01-domain.pddl"),
    ("ipc-storage", "ipc-downward-benchmarks/storage/domain.pddl"),
    ("prodg-cooking", "vilain-prodg/data/cooking/domain.pddl"),
)
# Text edits that bring a source into our PDDL subset before it is parsed (storage types one
# argument `(either storearea crate)`; both are surfaces, the least common supertype).
SOURCE_EDITS: dict[str, tuple[tuple[str, str], ...]] = {
    "ipc-downward-benchmarks/storage/domain.pddl": (("(either storearea crate)", "surface"),),
}
STRUCTURE_SYNONYMS: dict[str, tuple[str, ...]] = {
    **STRUCTURE_TUNE_SYNONYMS,
    **RENAMED_TUNE_SYNONYMS,
    **HELDOUT_SYNONYMS,
}
TRUTH_FILE = "truth.json"
DEFAULT_SEED = 12
P_SYNONYM = 0.5  # chance that a word with alternatives is replaced
P_PERMUTE = 0.35  # chance that a predicate of arity >= 2 lists its arguments in another order
P_SHUFFLE = 0.5  # chance that an operator lists its parameters in another order
EXTRA_OPERATORS = (1, 2)  # operators a demonstration uses besides its own (fewer if none left)


def half_of(source: str) -> str:
    """The fixed split: sources sorted by id, even positions tune, odd positions are held out."""
    ids = sorted(s for s, _ in HELDOUT_SOURCES)
    return TUNE if ids.index(source) % 2 == 0 else HOLDOUT


def _words(name: str) -> list[str]:
    return [w for w in re.split(r"[-_]", name.lower()) if w]


def respell(
    name: str, rng: random.Random, synonyms: dict[str, tuple[str, ...]] = HELDOUT_SYNONYMS
) -> str:
    """Another author's name for `name`: synonyms for some words, then one spelling style."""
    words: list[str] = []
    for w in _words(name):
        alts = synonyms.get(w)
        if alts and rng.random() < P_SYNONYM:
            words.extend(_words(rng.choice(alts)))
        else:
            words.append(w)
    style = rng.choice(("snake", "kebab", "camel", "concat", "keep"))
    if style == "kebab":
        out = "-".join(words)
    elif style == "camel":
        out = words[0] + "".join(w.capitalize() for w in words[1:])
    elif style == "concat" and len(words) <= 2:
        out = "".join(words)
    else:
        out = "_".join(words)
    return out if re.match(r"^[a-z][a-z0-9_\-]*$", out, re.IGNORECASE) else "p_" + out


@dataclass(frozen=True)
class TruthNode:
    """Which original node a generated node is, and (predicates) how its arguments moved."""

    kind: str  # "p" or "o"
    source: str
    original: str
    order: tuple[int, ...] = ()  # predicates: generated args[i] = original args[order[i]]

    def to_json(self) -> dict[str, Any]:
        """JSON form."""
        return {
            "kind": self.kind,
            "source": self.source,
            "original": self.original,
            "order": list(self.order),
        }


def _strip_costs(dom: Domain) -> Domain:
    """The domain without action costs (atomic domains learned from demonstrations have none)."""
    ops = {n: replace(op, cost=None) for n, op in dom.operators.items()}
    reqs = frozenset(r for r in dom.requirements if r != ":action-costs")
    return replace(dom, requirements=reqs, functions={}, operators=ops)


def _demonstrations(ops: list[str], dom: Domain, rng: random.Random) -> list[list[str]]:
    """One operator group per operator: it and 1-2 others, preferring ones it shares a
    predicate with (a demonstration uses related actions); every operator appears twice or more.
    """
    preds = {o: {lit.predicate for lit in dom.operators[o].literals()} for o in ops}
    groups = []
    for o in ops:
        others = [x for x in ops if x != o]
        related = [x for x in others if preds[x] & preds[o] - {EQUALITY}]
        pool = related or others
        k = min(len(pool), rng.randint(*EXTRA_OPERATORS))
        groups.append(sorted([o, *rng.sample(pool, k)]))
    for i, o in enumerate(ops):  # an operator seen once is added to the next demonstration
        if len(ops) > 1 and sum(o in g for g in groups) < 2:
            nxt = (i + 1) % len(ops)
            groups[nxt] = sorted({*groups[nxt], o})
    return groups


def _rename_lits(
    lits: frozenset[Literal], pmap: dict[str, tuple[str, tuple[int, ...]]], vmap: dict[str, str]
) -> frozenset[Literal]:
    out = []
    for lit in lits:
        args = tuple(vmap.get(a, a) for a in lit.args)
        if lit.predicate in pmap:
            name, order = pmap[lit.predicate]
            args = tuple(args[i] for i in order)
        else:
            name = lit.predicate
        out.append(Literal(Atom(name, args), lit.positive))
    return frozenset(out)


def _test_problem(dom: Domain, op: Operator) -> Problem | None:
    """A one-step test: the operator's positive preconditions hold; its effects are the goal."""
    if any(lit.predicate == EQUALITY and lit.positive for lit in op.precondition):
        return None
    objs = {p.name: f"obj{i + 1}" for i, p in enumerate(op.parameters)}

    def ground(lit: Literal) -> Atom:
        return Atom(lit.predicate, tuple(objs.get(a, a) for a in lit.args))

    init = frozenset(
        ground(lit) for lit in op.precondition if lit.positive and lit.predicate != EQUALITY
    )
    goal = frozenset(
        Literal(ground(lit), lit.positive)
        for lit in op.effect
        if (ground(lit) in init) != lit.positive
    )
    if not goal:
        return None
    objects = {objs[p.name]: p.type for p in op.parameters}
    return Problem(f"{dom.name}-test", dom.name, dom.requirements, objects, init, {}, goal)


@dataclass
class _Atomizer:
    """Builds the atomic domains of one source domain."""

    source: str
    dom: Domain
    rng: random.Random
    synonyms: dict[str, tuple[str, ...]] = field(default_factory=lambda: HELDOUT_SYNONYMS)
    truth: dict[str, TruthNode] = field(default_factory=dict)
    # predicates whose reference an operator of the same name in the same domain took
    shadowed: dict[str, TruthNode] = field(default_factory=dict)
    given_predicates: bool = False  # keep predicates' names and argument orders (see atomize)

    def predicate_map(self, used: list[str]) -> dict[str, tuple[str, tuple[int, ...]]]:
        """Original predicate -> (generated name, argument order), names distinct."""
        out: dict[str, tuple[str, tuple[int, ...]]] = {}
        taken: set[str] = set()
        for p in used:
            arity = self.dom.predicates[p].arity
            order = tuple(range(arity))
            if arity >= 2 and self.rng.random() < P_PERMUTE:
                perms = [q for q in itertools.permutations(range(arity)) if q != order]
                order = self.rng.choice(perms)
            name = respell(p, self.rng, self.synonyms)
            if name.lower() in taken:
                name = p
            taken.add(name.lower())
            # the draws above happen either way, so operators are renamed as in the full set
            out[p] = (p, tuple(range(arity))) if self.given_predicates else (name, order)
        return out

    def operator(
        self, o: str, pmap: dict[str, tuple[str, tuple[int, ...]]], taken: set[str]
    ) -> Operator:
        """The generated form of operator `o` under the predicate map `pmap`."""
        op = self.dom.operators[o]
        params = list(op.parameters)
        if len(params) >= 2 and self.rng.random() < P_SHUFFLE:
            self.rng.shuffle(params)
        vmap: dict[str, str] = {}
        for i, p in enumerate(params):
            var = f"?{_words(respell(p.name[1:], self.rng, self.synonyms))[0]}{i}"
            # ?l1 at position 1 and ?l at position 11 would both be ?l11
            vmap[p.name] = var if var not in vmap.values() else f"{var}_{i}"
        name = respell(o, self.rng, self.synonyms)
        if name.lower() in taken:
            name = o
        taken.add(name.lower())
        return Operator(
            name,
            tuple(TypedName(vmap[p.name], p.type) for p in params),
            _rename_lits(op.precondition, pmap, vmap),
            _rename_lits(op.effect, pmap, vmap),
        )

    def atomic(self, k: int, group: list[str]) -> tuple[Domain, DomainMeta, Problem | None]:
        """Atomic domain number `k`, made of the operators in `group`."""
        aid = f"{self.source}-{k:02d}"
        used = sorted(
            {
                lit.predicate
                for o in group
                for lit in self.dom.operators[o].literals()
                if lit.predicate != EQUALITY
            }
        )
        pmap = self.predicate_map(used)
        preds: dict[str, Predicate] = {}
        for p in used:
            name, order = pmap[p]
            params = self.dom.predicates[p].params
            preds[name] = Predicate(name, tuple(params[i] for i in order))
            self.truth[source_ref(aid, name)] = TruthNode("p", self.source, p, order)
        ops: dict[str, Operator] = {}
        taken: set[str] = set()
        for o in group:
            op = self.operator(o, pmap, taken)
            ops[op.name] = op
            ref = source_ref(aid, op.name)
            if ref in self.truth:  # a predicate of that name: its node stays in the truth
                self.shadowed[ref] = self.truth[ref]
            self.truth[ref] = TruthNode("o", self.source, o)
        adom = Domain(
            aid.replace(".", "-"),
            self.dom.requirements,
            dict(self.dom.types),
            dict(self.dom.constants),
            preds,
            {},
            ops,
        )
        first = ops[min(ops)]
        return adom, default_meta(aid, adom), _test_problem(adom, first)


Atomic = tuple[str, Domain, DomainMeta, "Problem | None"]


def atomize(
    source: str,
    dom: Domain,
    seed: int,
    synonyms: dict[str, tuple[str, ...]] | None = None,
    given_predicates: bool = False,
) -> tuple[list[Atomic], dict[str, TruthNode], dict[str, TruthNode]]:
    """The atomic domains of one source (id, domain, metadata, test), the truth of each node
    and, apart, the truth of predicates an operator of the same name shadows in `nodes`.

    `synonyms` None is the held-out list with the generator's first random stream; another list
    also draws another stream, so a source renamed with it is not the same draw renamed.
    `given_predicates`: the same draw with every predicate kept as the source names and orders
    it (operators still renamed, split and shuffled): operator errors that remain are the
    operator matching's own, not the predicate matching's.
    """
    dom = _strip_costs(dom)
    rng = random.Random(f"{seed}:{source}" + ("" if synonyms is None else ":renamed"))
    words = HELDOUT_SYNONYMS if synonyms is None else synonyms
    az = _Atomizer(source, dom, rng, words, given_predicates=given_predicates)
    out = []
    for k, group in enumerate(_demonstrations(sorted(dom.operators), dom, rng)):
        adom, meta, test = az.atomic(k, group)
        out.append((f"{source}-{k:02d}", adom, meta, test))
    return out, az.truth, az.shadowed


def truth_by_kind(truth: dict[str, Any]) -> dict[str, dict[str, dict[str, Any]]]:
    """A generated set's truth nodes per kind ("p", "o"), keyed by lowercase reference: the
    `nodes` map, where an operator's entry wins a name it shares with a predicate, and the
    `shadowed_predicates` that keeps those predicates."""
    out: dict[str, dict[str, dict[str, Any]]] = {"p": {}, "o": {}}
    for ref, node in truth["nodes"].items():
        out[node["kind"]][ref.lower()] = node
    for ref, node in truth.get("shadowed_predicates", {}).items():
        out["p"][ref.lower()] = node
    return out


def load_source(data_root: Path, relpath: str) -> Domain:
    """A source domain; InputError when it is missing or outside our subset."""
    path = data_root / relpath
    if not path.is_file():
        raise InputError(f"{path}: held-out source domain not found")
    text = read_text(path)
    for old, new in SOURCE_EDITS.get(relpath, ()):
        if old not in text:
            raise InputError(f"{path}: expected {old!r} to edit into our PDDL subset")
        text = text.replace(old, new)
    res = parse_domain(text, str(path))
    if not isinstance(res.model, Domain) or not res.ok:
        first = next((d for d in res.diagnostics if d.is_error), None)
        raise InputError(f"{path}: not in our PDDL subset: {first.message if first else '?'}")
    return res.model


def generate_heldout(
    data_root: Path,
    out: Path,
    seed: int = DEFAULT_SEED,
    sources: list[str] | None = None,
    given_predicates: bool = False,
) -> dict[str, Any]:
    """Write the held-out set: `out/<source>/<atomic id>/` folders and `out/truth.json`.

    Returns the truth: seed, each source's half and origin, and every generated node's original.
    """
    chosen = [(s, p, half_of(s)) for s, p in HELDOUT_SOURCES if sources is None or s in sources]
    rule = "sources sorted by id: even positions tune, odd positions holdout"
    return _generate(data_root, out, seed, chosen, rule, given_predicates=given_predicates)


@dataclass(frozen=True)
class TuneSet:
    """A generated set all in one tune half: its sources, split rule and synonym list."""

    half: str
    sources: tuple[tuple[str, str], ...]
    rule: str
    synonyms: dict[str, tuple[str, ...]] | None = None

    def generate(
        self,
        data_root: Path,
        out: Path,
        seed: int = DEFAULT_SEED,
        sources: list[str] | None = None,
        given_predicates: bool = False,
    ) -> dict[str, Any]:
        """Write the set (the chosen `sources`, or all) into `out` with its truth."""
        chosen = [(s, p, self.half) for s, p in self.sources if sources is None or s in sources]
        return _generate(data_root, out, seed, chosen, self.rule, self.synonyms, given_predicates)


# the extra tune set is renamed with the held-out list (most of its words have no entry)
EXTRA_TUNE_SET = TuneSet(EXTRA_TUNE, EXTRA_TUNE_SOURCES, "extra tune sources: all tune")
RENAMED_TUNE_SET = TuneSet(
    RENAMED_TUNE,
    RENAMED_TUNE_SOURCES,
    "extra tune sources renamed with both synonym lists: all tune",
    RENAMED_SYNONYMS,
)
STRUCTURE_TUNE_SET = TuneSet(
    STRUCTURE_TUNE,
    STRUCTURE_TUNE_SOURCES,
    "sources shaped like the held-out ones, renamed with all three synonym lists: all tune",
    STRUCTURE_SYNONYMS,
)
generate_extra_tune = EXTRA_TUNE_SET.generate
generate_renamed_tune = RENAMED_TUNE_SET.generate
generate_structure_tune = STRUCTURE_TUNE_SET.generate


def _generate(
    data_root: Path,
    out: Path,
    seed: int,
    chosen: list[tuple[str, str, str]],
    rule: str,
    synonyms: dict[str, tuple[str, ...]] | None = None,
    given_predicates: bool = False,
) -> dict[str, Any]:
    """Atomize each chosen (source, path, half) into `out` and write `out/truth.json`."""
    truth: dict[str, TruthNode] = {}
    shadowed: dict[str, TruthNode] = {}
    meta_sources: dict[str, Any] = {}
    for source, relpath, half in chosen:
        dom = load_source(data_root, relpath)
        atomics, t, hidden = atomize(source, dom, seed, synonyms, given_predicates)
        for aid, adom, meta, test in atomics:
            names = ", ".join(sorted(adom.operators))
            write_domain_folder(
                out / source / aid,
                adom,
                meta,
                instruction=f"a demonstration of {names} (generated from {relpath})",
                tests=[("task_01.pddl", test)] if test is not None else [],
            )
        truth.update(t)
        shadowed.update(hidden)
        meta_sources[source] = {
            "half": half,
            "origin": relpath,
            "atomic_domains": [aid for aid, *_ in atomics],
            "predicates": len(dom.predicates),
            "operators": len(dom.operators),
        }
    data = {
        "seed": seed,
        "split_rule": rule,
        **({"given_predicates": True} if given_predicates else {}),
        "sources": meta_sources,
        "nodes": {ref: node.to_json() for ref, node in sorted(truth.items())},
        **(
            {"shadowed_predicates": {r: n.to_json() for r, n in sorted(shadowed.items())}}
            if shadowed
            else {}
        ),
    }
    atomic_write_json(out / TRUTH_FILE, data)
    return data
