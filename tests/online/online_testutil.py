"""Helpers for online-planning tests: paths, model-like answers, a blocksworld meta-domain."""

from __future__ import annotations

import os
import sys
from functools import cache
from pathlib import Path

import pytest

from shared_data import require
from unidomain.domains import DomainMeta, OperatorInfo, PredicateInfo, Skill, write_domain_folder
from unidomain.pddl import read_domain, read_problem
from unidomain.planner import solve

REPO = Path(__file__).resolve().parents[2]
META = REPO / "data" / "meta"
DEMO = REPO / "data" / "demo"
SHARED = (REPO / ".." / "shared" / "data").resolve()
VILAIN_BW = SHARED / "vilain-prodg" / "data" / "blocksworld"


def _blocks_meta(*more_states: str) -> DomainMeta:
    """Groups and skills of the 4-operator blocks domain (pick-up, put-down, stack, unstack)."""
    states = ("clear", "handempty", "holding", *more_states)
    return DomainMeta(
        predicates={
            "on": PredicateInfo("spatial"),
            "ontable": PredicateInfo("spatial"),
            **{name: PredicateInfo("state") for name in states},
        },
        operators={
            "pick-up": OperatorInfo(Skill("pick_up", "?x")),
            "put-down": OperatorInfo(Skill("put_down", "?x")),
            "stack": OperatorInfo(Skill("put_down", "?x", "?y")),
            "unstack": OperatorInfo(Skill("pick_up", "?x", "?y")),
        },
    )


def vilain_blocks_folder(tmp: Path) -> Path:
    """A user's meta-domain folder: ViLaIn's blocksworld domain with a domain.meta.json we write."""
    require(VILAIN_BW / "domain.pddl")
    return write_domain_folder(
        tmp / "blocks-meta", read_domain(VILAIN_BW / "domain.pddl"), _blocks_meta("handfull")
    )


@cache
def optimal_cost(domain_path: Path, problem_path: Path) -> int:
    """The optimal cost the planner finds for these files (solved once per session)."""
    res = solve(read_domain(domain_path), read_problem(problem_path))
    assert res.status.value == "solved_optimally" and res.cost is not None
    return res.cost


def call_cli(
    args: list[str], monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], **env: str
) -> tuple[int, str, str]:
    """Run the real entry point in this process with only `env` as LLM settings."""
    for name in list(os.environ):
        if name.startswith(("OPENAI_", "UNIDOMAIN_")) or name == "XDG_CACHE_HOME":
            monkeypatch.delenv(name)
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    monkeypatch.setattr(sys, "argv", ["unidomain", *args])
    from unidomain.cli import main

    with pytest.raises(SystemExit) as info:
        main(args)
    out = capsys.readouterr()
    code = info.value.code
    return (code if isinstance(code, int) else 0), out.out, out.err


# What models write (see ../shared/data/local-model-answers): prose, fences, glued atoms.
DEMO_PASS1 = """Sure! Looking at the image, I can see a pot with a lid on it and the corn inside, an
orange bowl standing on a rack, a yellow drawer that is closed, and a dirty table.

```pddl
(define (problem corn_towel)
  (:domain meta)
  (:objects corn - item lid - lid pot - pot orange_bowl - bowl rack - rack
            towel - cloth yellow_drawer - drawer table - surface)
  (:init (hand_free)(inside_pot corn pot) (lid_on lid pot) (on_rack orange_bowl rack)
         (inside towel yellow_drawer) (drawer_closed yellow_drawer) (dirty table))
  (:goal (and (in_bowl corn orange_bowl) (clean table)
              (inside towel yellow_drawer)(drawer_closed yellow_drawer)))
)
```

This problem captures the initial state and the goal of the instruction."""

DEMO_PASS2 = """Here is the refined problem for the compact domain:

```
(define (problem corn_towel)
  (:domain meta)
  (:objects
    corn - item
    lid - lid
    pot - pot
    orange_bowl - bowl
    rack - rack
    towel - cloth
    yellow_drawer - drawer
    table - surface)
  (:init
    (hand_free)
    (inside_pot corn pot)
    (lid_on lid pot)
    (on_rack orange_bowl rack)
    (inside towel yellow_drawer)
    (drawer_closed yellow_drawer)
    (dirty table))
  (:goal (and
    (in_bowl corn orange_bowl)
    (clean table)
    (inside towel yellow_drawer)
    (drawer_closed yellow_drawer))))
```
The bowl still has to come off the rack before the corn goes in."""

# Pass 2 with the corn nowhere: every check passes, but no plan exists.
DEMO_PASS2_UNSOLVABLE = DEMO_PASS2.replace("    (inside_pot corn pot)\n", "")

BLOCKS_INSTRUCTION = "Create a stack of block: pink over red over yellow over green."

# Pass 1 with an undeclared object (pink_block), a wrong arity ((handempty)), an undeclared
# predicate (arm_free) and glued atoms.
BLOCKS_PASS1 = """Based on the image, I see four blocks on the table: green, yellow, red and pink.

(define (problem stack_blocks)
  (:domain blocksworld)
  (:objects green_block yellow_block red_block - block robot - robot)
  (:init (ontable green_block) (ontable yellow_block) (ontable red_block) (ontable pink_block)
         (clear green_block)(clear yellow_block) (clear red_block) (clear pink_block)
         (handempty) (arm_free robot))
  (:goal (and (on pink_block red_block) (on red_block yellow_block) (on yellow_block green_block))))

Let me know if you need anything else!"""

BLOCKS_FIXED = """You are right, I apologize for the mistakes. Here is the corrected problem:

```pddl
(define (problem stack_blocks)
  (:domain blocksworld)
  (:objects green_block yellow_block red_block pink_block - block robot - robot)
  (:init (ontable green_block) (ontable yellow_block) (ontable red_block) (ontable pink_block)
         (clear green_block) (clear yellow_block) (clear red_block) (clear pink_block)
         (handempty robot))
  (:goal (and (on pink_block red_block) (on red_block yellow_block) (on yellow_block green_block))))
```"""

BLOCKS_PASS2 = """```lisp
(define (problem stack_blocks) (:domain blocksworld)
  (:objects green_block - block yellow_block - block red_block - block pink_block - block
            robot - robot)
  (:init (ontable green_block)(ontable yellow_block)(ontable red_block)(ontable pink_block)
    (clear green_block)(clear yellow_block)(clear red_block)(clear pink_block)(handempty robot))
  (:goal (and (on yellow_block green_block) (on red_block yellow_block) (on pink_block red_block))))
```"""

# Rules match the prompt text: a repair turn quotes "cannot be used as it is".
REPAIR_MATCH = "cannot be used as it is"
PASS1_MATCH = "First grounding pass"
PASS2_MATCH = "Second grounding pass"


LOCAL_ANSWERS = SHARED / "local-model-answers"
IPC_BLOCKS = SHARED / "ipc-downward-benchmarks" / "blocks" / "domain.pddl"


def real_answer(name: str) -> str:
    """A real small model's answer, verbatim (skips when the data is absent)."""
    path = LOCAL_ANSWERS / name
    require(path)
    return path.read_text(encoding="utf-8")


def ipc_blocks_folder(tmp: Path) -> Path:
    """The IPC 4-operator blocks domain as a user's meta-domain folder (metadata written here)."""
    require(IPC_BLOCKS)
    return write_domain_folder(tmp / "ipc-blocks", read_domain(IPC_BLOCKS), _blocks_meta())
