"""A generated unified domain of the paper's size, deterministic: 3,137 operators, 2,875 predicates.

Its knowledge graph has exactly 16,481 causal edges (DESIGN.md §4 counting). Predicates fall into
scenes (a scene's operators use mostly its own predicates, a few shared ones like `holding`),
as a union of many atomic domains does; every operator has a skill annotation and sources,
every predicate a group, so the explorer's filters and provenance have something to show.

    python benchmarks/paper_domain.py OUT_DIR     # writes OUT_DIR/domain.pddl + domain.meta.json
"""

from __future__ import annotations

import argparse
import json
import random
from pathlib import Path

OPERATORS = 3137
PREDICATES = 2875
CAUSAL_EDGES = 16481
SCENES = 160
SHARED = 15  # predicates every scene may use (hand state and the like)

SKILLS = (
    "pick_up", "put_down", "open", "close", "fold", "wipe", "scrunch", "stir",
    "push", "slide", "press", "turn_on", "turn_off", "pull", "pour", "lean",
)  # fmt: skip
GROUPS = ("category", "state", "spatial", "affordance")
NOUNS = (
    "cup", "bowl", "drawer", "lid", "pot", "towel", "block", "rack", "plate", "box", "cloth",
    "bottle", "spoon", "knife", "lamp", "switch", "door", "shelf", "basket", "tray", "book",
    "folder", "mug", "pan", "sponge", "cabinet", "button", "can", "jar", "fruit",
)  # fmt: skip
STATES = (
    "open", "closed", "clean", "dirty", "folded", "flat", "held", "on", "in", "under",
    "near", "stacked", "filled", "empty", "mixed", "pressed", "lit", "leaning", "covered", "wet",
)  # fmt: skip


def _edge_budget(rng: random.Random) -> list[int]:
    """Edges per operator: 5 or 6 (a few 4 and 7), summing to exactly CAUSAL_EDGES."""
    sizes = [rng.choice((4, 5, 5, 5, 6, 6, 7)) for _ in range(OPERATORS)]
    i = 0
    while sum(sizes) != CAUSAL_EDGES:
        step = 1 if sum(sizes) < CAUSAL_EDGES else -1
        if 4 <= sizes[i % OPERATORS] + step <= 7:
            sizes[i % OPERATORS] += step
        i += 7
    return sizes


def generate(seed: int = 0) -> tuple[str, dict[str, object]]:
    """(domain.pddl text, domain.meta.json content); the same seed gives the same bytes."""
    rng = random.Random(seed)
    names: list[str] = []
    seen: set[str] = set()
    k = 0
    while len(names) < PREDICATES:
        noun, state = NOUNS[k % len(NOUNS)], STATES[(k // len(NOUNS)) % len(STATES)]
        name = f"{state}_{noun}" + (f"_{k // (len(NOUNS) * len(STATES))}" if k >= 600 else "")
        k += 1
        if name not in seen:
            seen.add(name)
            names.append(name)
    arity = {n: 1 + (i % 3 == 0) for i, n in enumerate(names)}
    shared, own = names[:SHARED], names[SHARED:]
    scenes = [own[i::SCENES] for i in range(SCENES)]
    ops: list[str] = []
    op_meta: dict[str, dict[str, object]] = {}
    used: set[str] = set()
    for i, budget in enumerate(_edge_budget(rng)):
        scene = scenes[i % SCENES]
        verb = SKILLS[rng.randrange(len(SKILLS))]
        name = f"{verb}_{scene[0]}_{i:04d}"
        # a predicate's first uses cover it, so every declared predicate is in the graph
        fresh = [p for p in scene if p not in used]
        pool = fresh[:2] + rng.sample(scene, min(len(scene), 6)) + rng.sample(shared, 2)
        literals: list[tuple[str, str, bool]] = []  # (role, predicate, positive)
        taken: set[tuple[str, str, bool]] = set()
        pre_names: set[str] = set()
        add_names: set[str] = set()
        del_names: set[str] = set()
        j = 0
        while len(literals) < budget:
            pred = pool[j % len(pool)]
            role = "pre" if j % 2 == 0 else "eff"
            positive = (j // 2) % 3 != 2
            j += 1
            if role == "pre" and pred in pre_names:
                continue
            if role == "eff" and (pred in add_names or pred in del_names):
                continue
            key = (role, pred, positive)
            if key in taken:
                continue
            taken.add(key)
            literals.append(key)
            used.add(pred)
            if role == "pre":
                pre_names.add(pred)
            elif positive:
                add_names.add(pred)
            else:
                del_names.add(pred)

        def lit(pred: str, positive: bool) -> str:
            args = "?o ?t" if arity[pred] == 2 else "?o"
            atom = f"({pred} {args})"
            return atom if positive else f"(not {atom})"

        pre = sorted(lit(p, s) for r, p, s in literals if r == "pre")
        eff = sorted(lit(p, s) for r, p, s in literals if r == "eff")
        ops.append(
            f"  (:action {name}\n    :parameters (?o - object ?t - object)\n"
            f"    :precondition (and {' '.join(pre)})\n    :effect (and {' '.join(eff)}))"
        )
        demo = f"demo_{i % 700:04d}"
        op_meta[name] = {
            "skill": {"verb": verb, "object": "?o", "target": "?t" if i % 2 else None},
            "sources": sorted({f"{demo}/{verb}", f"demo_{(i * 7 + 3) % 700:04d}/{verb}_it"}),
        }
    unused = [p for p in names if p not in used]
    if unused:  # not reached with these sizes; kept so a size change cannot go unnoticed
        raise RuntimeError(f"{len(unused)} predicates unused, e.g. {unused[0]}")
    decls = "\n".join(
        f"    ({n} ?o - object{' ?t - object' if arity[n] == 2 else ''})" for n in sorted(names)
    )
    text = (
        "(define (domain paper_size)\n  (:requirements :strips :typing :negative-preconditions)\n"
        f"  (:predicates\n{decls})\n" + "\n".join(sorted(ops)) + ")\n"
    )
    meta = {
        "operators": {n: op_meta[n] for n in sorted(op_meta)},
        "predicates": {
            n: {
                "group": GROUPS[i % len(GROUPS)],
                "sources": [f"demo_{i % 700:04d}/{n}"],
            }
            for i, n in enumerate(sorted(names))
        },
    }
    return text, meta


def write(out: Path, seed: int = 0) -> Path:
    """Write the domain folder `out` (domain.pddl, domain.meta.json); returns `out`."""
    text, meta = generate(seed)
    out.mkdir(parents=True, exist_ok=True)
    (out / "domain.pddl").write_text(text, encoding="utf-8")
    (out / "domain.meta.json").write_text(json.dumps(meta, indent=1, sort_keys=True) + "\n")
    return out


def main(argv: list[str] | None = None) -> None:
    """Write the domain folder named on the command line."""
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("out_dir", type=Path, help="folder to write (made if missing)")
    args = parser.parse_args(argv)
    print(write(args.out_dir))


if __name__ == "__main__":
    main()
