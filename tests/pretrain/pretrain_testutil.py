"""Answers that look like what real models write, and helpers to script the fake server by stage."""

from __future__ import annotations

from pathlib import Path

from PIL import Image

from unidomain.testing.fakeserver import FakeOpenAIServer

PROPOSAL_PICK = """Sure! First the cup stands on the table; in the second image the robot holds it.

```pddl
(:types robot item)
(:predicates (on_table ?o - item) (holding ?r - robot ?o - item) (hand_free ?r - robot))
(:action pick_up
  :parameters (?r - robot ?o - item)
  :precondition (and (on_table ?o) (hand_free?r))
  :effect (and (holding?r ?o) (not (on_table ?o)) (not (hand_free ?r))))
```
Let me know if you need anything else."""

PROPOSAL_PLACE = """The robot now puts the cup on the rack. New predicate: on_rack.

```lisp
(:predicates (on_rack ?o - item))
(:action place_on_rack
  :parameters (?r - robot ?o - item)
  :precondition (and (holding ?r ?o)
  :effect (and (on_rack ?o) (hand_free ?r) (not (holding ?r ?o))))
```"""

_PICK = """  (:action pick_up
    :parameters (?r - robot ?o - item)
    :precondition (and (on_table ?o) (hand_free?r))
    :effect (and (holding ?r ?o) (not (on_table ?o)) (not (hand_free ?r))))"""

_PLACE = """  (:action place_on_rack
    :parameters (?r - robot ?o - item)
    :precondition (and (holding ?r ?o))
    :effect (and (on_rack ?o) (hand_free ?r) (not (holding ?r ?o))))"""

_HEAD = """(define (domain kitchen)
  (:types robot item)
  (:predicates (on_table ?o - item) (on_rack ?o - item) (holding ?r - robot ?o - item)
               (hand_free ?r - robot))
"""


def domain_answer(*actions: str, chatter: bool = True) -> str:
    """A whole domain as a model writes it: prose, a fence, no :requirements."""
    body = _HEAD + "\n".join(actions) + ")"
    if not chatter:
        return body
    return f"Here is the revised domain:\n\n```pddl\n{body}\n```\n\nI merged the predicates."


FULL_DOMAIN = domain_answer(_PICK, _PLACE)
PICK_ONLY_DOMAIN = domain_answer(_PICK)
# A missing ')' at the end of the precondition of place_on_rack.
BROKEN_DOMAIN = domain_answer(_PICK, _PLACE.replace("(holding ?r ?o))\n", "(holding ?r ?o)\n"))
# The arity of holding is wrong in one action: (holding ?o).
ARITY_DOMAIN = domain_answer(_PICK, _PLACE.replace("(not (holding ?r ?o))", "(not (holding ?o))"))
# pick_up adds and deletes hand_free.
CONFLICT_DOMAIN = domain_answer(
    _PICK.replace("(not (hand_free ?r))", "(hand_free ?r) (not (hand_free ?r))"), _PLACE
)


def problem(n: int, items: list[str], goal: str, init_extra: str = "") -> str:
    """A test problem in the kitchen vocabulary."""
    objects = " ".join(items)
    init = " ".join(f"(on_table {i})" for i in items)
    return (
        f"(define (problem test_{n})\n  (:domain kitchen)\n"
        f"  (:objects r1 - robot {objects} - item)\n"
        f"  (:init (hand_free r1) {init} {init_extra})\n"
        f"  (:goal (and {goal})))"
    )


def problems_answer(*problems: str) -> str:
    """Several problems in one answer, with prose and fences around each."""
    parts = ["Here are the test problems, from easy to hard."]
    for i, p in enumerate(problems, 1):
        parts.append(f"Problem {i}:\n```pddl\n{p}\n```")
    return "\n\n".join(parts)


GOOD_TESTS = problems_answer(
    problem(1, ["cup"], "(holding r1 cup)"),
    problem(2, ["cup"], "(on_rack cup)"),
    problem(3, ["cup", "plate"], "(on_rack cup) (on_rack plate)"),
    problem(4, ["cup", "plate", "bowl"], "(on_rack cup) (on_rack plate) (on_rack bowl)"),
    problem(5, ["cup", "plate"], "(on_rack plate) (holding r1 cup)"),
)
# Test 2 uses an undeclared object, test 4 wants what already holds; 3 valid tests remain.
TESTS_WITH_INVALID = problems_answer(
    problem(1, ["cup"], "(holding r1 cup)"),
    problem(2, ["cup"], "(on_rack mug)"),
    problem(3, ["cup", "plate"], "(on_rack cup) (on_rack plate)"),
    problem(4, ["cup"], "(on_table cup)"),
    problem(5, ["cup", "plate"], "(on_rack plate) (holding r1 cup)"),
)
VALID = (
    "Looking at the plan step by step, nothing is wrong.\n"
    '```json\n{"valid": true, "violations": []}\n```'
)
INVALID = (
    '{"valid": false, "violations": '
    '["the robot puts the plate on the rack while holding the cup",]}'
)


def write_keyframes(folder: Path, count: int = 3, size: int = 48) -> list[Path]:
    """`count` small distinct PNG keyframes in `folder`."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for i in range(count):
        path = folder / f"{i * 10:06d}.png"
        Image.new("RGB", (size, size), (40 * i % 255, 90, 200 - 30 * i)).save(path)
        paths.append(path)
    return paths


def script_item(
    server: FakeOpenAIServer,
    match: str,
    *,
    revision: str = FULL_DOMAIN,
    tests: str | list[str] = GOOD_TESTS,
    verification: str | list[str] = VALID,
    refinement: str | list[str] = FULL_DOMAIN,
) -> None:
    """Script every stage for the item whose prompts contain `match` (the last answer repeats)."""
    server.add(PROPOSAL_PICK, stage="proposal", match=match + r".*Step 1 of", repeat_last=True)
    server.add(PROPOSAL_PLACE, stage="proposal", match=match, repeat_last=True)
    server.add(revision, stage="revision", match=match, repeat_last=True)
    for stage, answers in (
        ("test_problems", tests),
        ("verification", verification),
        ("refinement", refinement),
    ):
        items = [answers] if isinstance(answers, str) else answers
        server.add(*items, stage=stage, match=match, repeat_last=True)


# The refinement that answers a commonsense violation: place needs a free rack slot now.
FIXED_DOMAIN = domain_answer(_PICK, _PLACE.replace("place_on_rack", "put_on_rack"))

BLOCKS_DOMAIN = """```pddl
(define (domain blocks)
  (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x))
  (:action pick_up :parameters (?x)
    :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (holding ?x) (not (ontable ?x)) (not (clear ?x)) (not (handempty))))
  (:action put_down :parameters (?x)
    :precondition (holding ?x)
    :effect (and (ontable ?x) (clear ?x) (handempty) (not (holding ?x))))
  (:action stack :parameters (?x ?y)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (on ?x ?y) (clear ?x) (handempty) (not (holding ?x)) (not (clear ?y))))
  (:action unstack :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (on ?x ?y)) (not (clear ?x)) (not (handempty)))))
```"""


def blocks_problem(n: int, blocks: int) -> str:
    """Two interleaved towers to one scrambled tower: 10 blocks take 0.8 s of optimal search
    on a 2-core CI machine, 11 over 20 s (`blocks` must not be a multiple of 7)."""
    names = [f"b{i}" for i in range(blocks)]
    init = ["(handempty)", "(ontable b0)", "(ontable b1)", f"(clear b{blocks - 1})"]
    init += [f"(clear b{blocks - 2})"] + [f"(on b{i} b{i - 2})" for i in range(2, blocks)]
    order = [names[(i * 7) % blocks] for i in range(blocks)]
    goal = [f"(on {order[i]} {order[i + 1]})" for i in range(blocks - 1)]
    return (
        f"(define (problem blocks_{n}) (:domain blocks) (:objects {' '.join(names)})\n"
        f"  (:init {' '.join(init)})\n  (:goal (and {' '.join(goal)})))"
    )


# place_on_rack asks for the cup to be on the table while held: no test that needs it solves.
UNSOLVABLE_DOMAIN = domain_answer(
    _PICK, _PLACE.replace("(and (holding ?r ?o))", "(and (holding ?r ?o) (on_table ?o))")
)
