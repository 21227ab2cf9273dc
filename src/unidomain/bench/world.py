"""The reference world: one PDDL domain in the 16 primitive skills, with commonsense constraints.

Every benchmark task simulates plans in this domain (DESIGN.md §5). Each operator is one
primitive skill; its annotation in `domain.meta.json` names the skill and which parameters are
the skill's object and target. The constraints of the scene are preconditions:

- one arm: every grasp needs `(hand_free)`, every placement frees it;
- drawers: taking from or putting into a drawer needs it open; opening and closing need a free hand;
- stacked blocks: only a clear block can be picked up or stacked on;
- lids: a pot with its lid on can neither be filled nor emptied; removing a lid sets it down on
  the table (the paper's overview plan has no separate step for it); a lid goes back on a pot
  or on the table, never into a container;
- bowls are filled standing on the table: a bowl on a rack is taken off it first (the paper's
  overview plan: pick_from_rack, place_on_table, then put_in_bowl); things on a rack are taken
  from the rack;
- a cloth is folded or scrunched lying on the table, wiping needs the cloth in hand,
  stirring a utensil in hand, pouring a full cup in hand;
- boxes are pushed, pulled or slid between spots with a free hand; a lamp is switched on or off,
  a printer started with its button; a book is leaned against a support.
"""

from __future__ import annotations

from functools import lru_cache

from unidomain.domains import DomainMeta, OperatorInfo, PredicateInfo, Skill
from unidomain.errors import InputError
from unidomain.pddl.model import Domain
from unidomain.pddl.reader import parse_domain

WORLD_NAME = "skills"
WORLD_SOURCE = "reference_world"

_DOMAIN = """
(define (domain skills)
  (:requirements :strips :typing)
  (:types
    graspable drawer pot rack surface spot box appliance button support - object
    thing lid - graspable
    block item - thing
    cloth utensil cup food tool book document bowl - item
    table - surface)
  (:predicates
    (hand_free) (holding ?o - graspable)
    (on_table ?o - graspable ?t - table) (clear ?b - block) (on_block ?a ?b - block)
    (in_drawer ?o - graspable ?d - drawer) (drawer_open ?d - drawer) (drawer_closed ?d - drawer)
    (in_pot ?o - graspable ?p - pot) (lid_on ?l - lid ?p - pot) (uncovered ?p - pot)
    (in_bowl ?o - graspable ?b - bowl) (on_rack ?o - graspable ?r - rack)
    (dirty ?s - surface) (clean ?s - surface)
    (flat ?c - cloth) (folded ?c - cloth) (scrunched ?c - cloth)
    (full ?c - cup) (filled ?b - bowl) (stirred ?b - bowl)
    (at ?x - box ?s - spot)
    (switched_on ?a - appliance) (switched_off ?a - appliance) (has_switch ?a - appliance)
    (controls ?b - button ?a - appliance)
    (leaning ?o - book ?w - support))
  (:action pick_from_table
    :parameters (?o - item ?t - table)
    :precondition (and (hand_free) (on_table ?o ?t))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o ?t))))
  (:action pick_block_from_table
    :parameters (?b - block ?t - table)
    :precondition (and (hand_free) (on_table ?b ?t) (clear ?b))
    :effect (and (holding ?b) (not (hand_free)) (not (on_table ?b ?t)) (not (clear ?b))))
  (:action unstack
    :parameters (?b ?c - block)
    :precondition (and (hand_free) (on_block ?b ?c) (clear ?b))
    :effect (and (holding ?b) (clear ?c) (not (hand_free)) (not (on_block ?b ?c))
      (not (clear ?b))))
  (:action pick_from_drawer
    :parameters (?o - thing ?d - drawer)
    :precondition (and (hand_free) (in_drawer ?o ?d) (drawer_open ?d))
    :effect (and (holding ?o) (not (hand_free)) (not (in_drawer ?o ?d))))
  (:action pick_from_pot
    :parameters (?o - thing ?p - pot)
    :precondition (and (hand_free) (in_pot ?o ?p) (uncovered ?p))
    :effect (and (holding ?o) (not (hand_free)) (not (in_pot ?o ?p))))
  (:action pick_from_bowl
    :parameters (?o - thing ?b - bowl)
    :precondition (and (hand_free) (in_bowl ?o ?b))
    :effect (and (holding ?o) (not (hand_free)) (not (in_bowl ?o ?b))))
  (:action pick_from_rack
    :parameters (?o - thing ?r - rack)
    :precondition (and (hand_free) (on_rack ?o ?r))
    :effect (and (holding ?o) (not (hand_free)) (not (on_rack ?o ?r))))
  (:action remove_lid
    :parameters (?l - lid ?p - pot ?t - table)
    :precondition (and (hand_free) (lid_on ?l ?p))
    :effect (and (on_table ?l ?t) (uncovered ?p) (not (lid_on ?l ?p))))
  (:action put_on_table
    :parameters (?o - item ?t - table)
    :precondition (and (holding ?o))
    :effect (and (on_table ?o ?t) (hand_free) (not (holding ?o))))
  (:action put_block_on_table
    :parameters (?b - block ?t - table)
    :precondition (and (holding ?b))
    :effect (and (on_table ?b ?t) (clear ?b) (hand_free) (not (holding ?b))))
  (:action stack
    :parameters (?b ?c - block)
    :precondition (and (holding ?b) (clear ?c))
    :effect (and (on_block ?b ?c) (clear ?b) (hand_free) (not (holding ?b)) (not (clear ?c))))
  (:action put_in_drawer
    :parameters (?o - thing ?d - drawer)
    :precondition (and (holding ?o) (drawer_open ?d))
    :effect (and (in_drawer ?o ?d) (hand_free) (not (holding ?o))))
  (:action put_in_pot
    :parameters (?o - thing ?p - pot)
    :precondition (and (holding ?o) (uncovered ?p))
    :effect (and (in_pot ?o ?p) (hand_free) (not (holding ?o))))
  (:action put_in_bowl
    :parameters (?o - thing ?b - bowl ?t - table)
    :precondition (and (holding ?o) (on_table ?b ?t))
    :effect (and (in_bowl ?o ?b) (hand_free) (not (holding ?o))))
  (:action put_on_rack
    :parameters (?o - thing ?r - rack)
    :precondition (and (holding ?o))
    :effect (and (on_rack ?o ?r) (hand_free) (not (holding ?o))))
  (:action pick_lid_from_table
    :parameters (?l - lid ?t - table)
    :precondition (and (hand_free) (on_table ?l ?t))
    :effect (and (holding ?l) (not (hand_free)) (not (on_table ?l ?t))))
  (:action put_lid_on_table
    :parameters (?l - lid ?t - table)
    :precondition (and (holding ?l))
    :effect (and (on_table ?l ?t) (hand_free) (not (holding ?l))))
  (:action put_lid_on
    :parameters (?l - lid ?p - pot)
    :precondition (and (holding ?l) (uncovered ?p))
    :effect (and (lid_on ?l ?p) (hand_free) (not (holding ?l)) (not (uncovered ?p))))
  (:action open_drawer
    :parameters (?d - drawer)
    :precondition (and (hand_free) (drawer_closed ?d))
    :effect (and (drawer_open ?d) (not (drawer_closed ?d))))
  (:action close_drawer
    :parameters (?d - drawer)
    :precondition (and (hand_free) (drawer_open ?d))
    :effect (and (drawer_closed ?d) (not (drawer_open ?d))))
  (:action fold_cloth
    :parameters (?c - cloth ?t - table)
    :precondition (and (hand_free) (on_table ?c ?t) (flat ?c))
    :effect (and (folded ?c) (not (flat ?c))))
  (:action scrunch_cloth
    :parameters (?c - cloth ?t - table)
    :precondition (and (hand_free) (on_table ?c ?t) (flat ?c))
    :effect (and (scrunched ?c) (not (flat ?c))))
  (:action wipe_surface
    :parameters (?c - cloth ?s - surface)
    :precondition (and (holding ?c) (dirty ?s))
    :effect (and (clean ?s) (not (dirty ?s))))
  (:action stir_bowl
    :parameters (?u - utensil ?b - bowl)
    :precondition (and (holding ?u))
    :effect (and (stirred ?b)))
  (:action pour_into_bowl
    :parameters (?c - cup ?b - bowl)
    :precondition (and (holding ?c) (full ?c))
    :effect (and (filled ?b) (not (full ?c))))
  (:action push_box
    :parameters (?x - box ?from ?to - spot)
    :precondition (and (hand_free) (at ?x ?from))
    :effect (and (at ?x ?to) (not (at ?x ?from))))
  (:action pull_box
    :parameters (?x - box ?from ?to - spot)
    :precondition (and (hand_free) (at ?x ?from))
    :effect (and (at ?x ?to) (not (at ?x ?from))))
  (:action slide_box
    :parameters (?x - box ?from ?to - spot)
    :precondition (and (hand_free) (at ?x ?from))
    :effect (and (at ?x ?to) (not (at ?x ?from))))
  (:action press_button
    :parameters (?b - button ?a - appliance)
    :precondition (and (hand_free) (controls ?b ?a) (switched_off ?a))
    :effect (and (switched_on ?a) (not (switched_off ?a))))
  (:action turn_on
    :parameters (?a - appliance)
    :precondition (and (hand_free) (has_switch ?a) (switched_off ?a))
    :effect (and (switched_on ?a) (not (switched_off ?a))))
  (:action turn_off
    :parameters (?a - appliance)
    :precondition (and (hand_free) (switched_on ?a))
    :effect (and (switched_off ?a) (not (switched_on ?a))))
  (:action lean_book
    :parameters (?o - book ?w - support)
    :precondition (and (holding ?o))
    :effect (and (leaning ?o ?w) (hand_free) (not (holding ?o)))))
"""

# operator -> (skill verb, object parameter, target parameter)
SKILL_OF: dict[str, tuple[str, str | None, str | None]] = {
    "pick_from_table": ("pick_up", "?o", "?t"),
    "pick_block_from_table": ("pick_up", "?b", "?t"),
    "unstack": ("pick_up", "?b", "?c"),
    "pick_from_drawer": ("pick_up", "?o", "?d"),
    "pick_from_pot": ("pick_up", "?o", "?p"),
    "pick_from_bowl": ("pick_up", "?o", "?b"),
    "pick_from_rack": ("pick_up", "?o", "?r"),
    "remove_lid": ("pick_up", "?l", "?p"),
    "pick_lid_from_table": ("pick_up", "?l", "?t"),
    "put_lid_on_table": ("put_down", "?l", "?t"),
    "put_on_table": ("put_down", "?o", "?t"),
    "put_block_on_table": ("put_down", "?b", "?t"),
    "stack": ("put_down", "?b", "?c"),
    "put_in_drawer": ("put_down", "?o", "?d"),
    "put_in_pot": ("put_down", "?o", "?p"),
    "put_in_bowl": ("put_down", "?o", "?b"),
    "put_on_rack": ("put_down", "?o", "?r"),
    "put_lid_on": ("put_down", "?l", "?p"),
    "open_drawer": ("open", "?d", None),
    "close_drawer": ("close", "?d", None),
    "fold_cloth": ("fold", "?c", None),
    "scrunch_cloth": ("scrunch", "?c", None),
    "wipe_surface": ("wipe", "?c", "?s"),
    "stir_bowl": ("stir", "?u", "?b"),
    "pour_into_bowl": ("pour", "?c", "?b"),
    "push_box": ("push", "?x", "?to"),
    "pull_box": ("pull", "?x", "?to"),
    "slide_box": ("slide", "?x", "?to"),
    "press_button": ("press", "?b", None),
    "turn_on": ("turn_on", "?a", None),
    "turn_off": ("turn_off", "?a", None),
    "lean_book": ("lean", "?o", "?w"),
}

_GROUPS = {
    "hand_free": "state",
    "holding": "state",
    "clear": "state",
    "drawer_open": "state",
    "drawer_closed": "state",
    "uncovered": "state",
    "dirty": "state",
    "clean": "state",
    "flat": "state",
    "folded": "state",
    "scrunched": "state",
    "full": "state",
    "filled": "state",
    "stirred": "state",
    "switched_on": "state",
    "switched_off": "state",
    "has_switch": "affordance",
    "controls": "affordance",
}


@lru_cache(maxsize=1)
def _parsed() -> Domain:
    res = parse_domain(_DOMAIN, "<reference world>", lenient=False)
    if not isinstance(res.model, Domain) or not res.ok:
        raise InputError(f"reference world does not parse: {res.diagnostics}")
    return res.model


def world_domain() -> Domain:
    """The reference world as a PDDL domain (a fresh copy)."""
    return _parsed().copy()


def world_meta() -> DomainMeta:
    """Its `domain.meta.json`: every operator's skill annotation, predicate groups."""
    domain = _parsed()
    meta = DomainMeta()
    for name in domain.predicates:
        meta.predicates[name] = PredicateInfo(
            _GROUPS.get(name, "spatial"), [f"{WORLD_SOURCE}/{name}"]
        )
    for name in domain.operators:
        verb, obj, target = SKILL_OF[name]
        meta.operators[name] = OperatorInfo(Skill(verb, obj, target), [f"{WORLD_SOURCE}/{name}"])
    return meta
