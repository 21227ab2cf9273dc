"""Operators of one domain that structure alone cannot tell apart once predicate names say nothing.

Floortile's `paint-up` and `paint-down` differ only in the order in which they read one static
relation; rover's `sample_rock` and `sample_soil` only in which of two interchangeable predicate
families they touch. A fusion that reads structure can line such operators up either way: only
names decide. This module finds them by colour refinement (1-dimensional Weisfeiler-Leman) on a
graph of the domain whose predicates carry their argument types but not their names: operators
left with one colour are look-alikes. Refinement can call two operators alike that no symmetry
of the domain maps onto each other (it over-approximates the orbits), never the other way round.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Hashable, Mapping

from unidomain.pddl.model import Domain

MAX_ROUNDS = 64  # refinement stops earlier, when no colour class splits any more


def _graph(dom: Domain) -> tuple[dict[str, Hashable], dict[str, list[tuple[str, str]]]]:
    """Nodes (id -> first colour) and labelled edges of the name-blind domain graph.

    Predicates, their argument positions, operators, their parameters, each literal and each
    of its argument slots are nodes; a slot joins its literal, the predicate position it fills
    and the parameter (or constant) in it, so argument order is structure, not a label.
    """
    colour: dict[str, Hashable] = {}
    edges: dict[str, list[tuple[str, str]]] = defaultdict(list)

    def link(a: str, b: str, label: str) -> None:
        edges[a].append((label, b))
        edges[b].append((label, a))

    def predicate(name: str, types: tuple[str, ...]) -> None:
        if f"p:{name}" in colour:
            return
        colour[f"p:{name}"] = ("predicate", types)
        for i, t in enumerate(types):
            colour[f"q:{name}:{i}"] = ("position", t)
            link(f"p:{name}", f"q:{name}:{i}", "position")

    for name, decl in sorted(dom.predicates.items()):
        predicate(name, tuple(p.type for p in decl.params))
    constant_types = dict(dom.constants)
    for oname, op in sorted(dom.operators.items()):
        o = f"o:{oname}"
        colour[o] = ("operator",)
        for p in op.parameters:
            colour[f"v:{oname}:{p.name}"] = ("parameter", p.type)
            link(o, f"v:{oname}:{p.name}", "parameter")
        literals = [("pre", lit) for lit in op.precondition] + [("eff", lit) for lit in op.effect]
        for k, (section, lit) in enumerate(sorted(literals, key=lambda sl: (sl[0], str(sl[1])))):
            if lit.predicate not in dom.predicates:  # equality, or undeclared
                predicate(lit.predicate, ("object",) * len(lit.args))
            node = f"l:{oname}:{k}"
            colour[node] = ("literal", section, lit.positive)
            link(o, node, "literal")
            link(node, f"p:{lit.predicate}", "of")
            for i, arg in enumerate(lit.args):
                slot = f"s:{oname}:{k}:{i}"
                colour[slot] = ("slot",)
                link(node, slot, "slot")
                link(slot, f"q:{lit.predicate}:{i}", "fills")
                if arg.startswith("?"):
                    link(slot, f"v:{oname}:{arg}", "holds")
                else:
                    const = f"c:{arg}"
                    colour.setdefault(const, ("constant", constant_types.get(arg, "object")))
                    link(slot, const, "holds")
    return colour, edges


def _refine(colour: dict[str, Hashable], edges: dict[str, list[tuple[str, str]]]) -> dict[str, int]:
    """Colour refinement to its fixpoint: colours as small integers, stable for one graph."""
    ids = _numbered(colour)
    for _ in range(MAX_ROUNDS):
        signature = {
            n: (ids[n], tuple(sorted((label, ids[m]) for label, m in edges.get(n, ()))))
            for n in ids
        }
        new = _numbered(signature)
        if len(set(new.values())) == len(set(ids.values())):
            return new
        ids = new
    return ids


def _numbered(colour: Mapping[str, Hashable]) -> dict[str, int]:
    """Each node's colour replaced by its rank among the distinct colours."""
    ranks = {c: i for i, c in enumerate(sorted(set(colour.values()), key=repr))}
    return {n: ranks[c] for n, c in colour.items()}


def lookalike_operators(dom: Domain) -> dict[str, tuple[str, ...]]:
    """Each operator that has look-alikes in `dom`, with them (sorted): operators that colour
    refinement of the name-blind domain leaves with one colour."""
    colour, edges = _graph(dom)
    final = _refine(colour, edges)
    by_colour: dict[int, list[str]] = defaultdict(list)
    for name in sorted(dom.operators):
        by_colour[final[f"o:{name}"]].append(name)
    return {
        n: tuple(m for m in group if m != n)
        for group in by_colour.values()
        if len(group) > 1
        for n in group
    }
