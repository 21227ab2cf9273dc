"""Knowledge graph of domains: predicate and operator nodes joined by causal edges."""

from __future__ import annotations

import html
import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import networkx as nx

from unidomain.files import atomic_write_text
from unidomain.pddl.model import EQUALITY, Domain

PRED = "predicate"
OP = "operator"


def operator_node(name: str) -> str:
    """Node id of an operator (prefixed so it cannot collide with a predicate)."""
    return f"op:{name}"


def build_graph(domains: Domain | Iterable[Domain]) -> nx.DiGraph:
    """The knowledge graph of one or several domains; equal names become one node."""
    if isinstance(domains, Domain):
        domains = [domains]
    g = nx.DiGraph()
    for dom in domains:
        for pred in dom.predicates.values():
            _add_pred(g, pred.name, False, pred.arity, dom.name)
        for op in dom.operators.values():
            node = operator_node(op.name)
            if node not in g:
                g.add_node(
                    node, kind=OP, name=op.name, negated=False, arity=len(op.parameters), domains=""
                )
            _note_domain(g, node, dom.name)
            for lit in op.precondition:
                if lit.predicate == EQUALITY:
                    continue
                src = _add_pred(g, lit.predicate, not lit.positive, len(lit.args), dom.name)
                g.add_edge(src, node, role="precondition")
            for lit in op.effect:
                dst = _add_pred(g, lit.predicate, not lit.positive, len(lit.args), dom.name)
                g.add_edge(node, dst, role="add" if lit.positive else "delete")
    return g


def _note_domain(g: nx.DiGraph, node: str, domain: str) -> None:
    names = set(filter(None, g.nodes[node]["domains"].split(",")))
    names.add(domain)
    g.nodes[node]["domains"] = ",".join(sorted(names))


def _add_pred(g: nx.DiGraph, name: str, negated: bool, arity: int, domain: str) -> str:
    node = f"not {name}" if negated else name
    if node not in g:
        g.add_node(node, kind=PRED, name=name, negated=negated, arity=arity, domains="")
    _note_domain(g, node, domain)
    return node


def graph_stats(g: nx.DiGraph) -> dict[str, Any]:
    """The counts `unidomain graph` prints (DESIGN.md §4)."""
    preds = {d["name"] for _, d in g.nodes(data=True) if d["kind"] == PRED}
    ops = [n for n, d in g.nodes(data=True) if d["kind"] == OP]
    literal_nodes = [n for n, d in g.nodes(data=True) if d["kind"] == PRED]
    isolated = sorted(n for n in literal_nodes if g.degree(n) == 0)
    return {
        "predicates": len(preds),
        "operators": len(ops),
        "causal_edges": g.number_of_edges(),
        "precondition_edges": sum(1 for *_, r in g.edges(data="role") if r == "precondition"),
        "effect_edges": sum(1 for *_, r in g.edges(data="role") if r != "precondition"),
        "literal_nodes": len(literal_nodes),
        "components": nx.number_weakly_connected_components(g) if len(g) else 0,
        "unused_predicates": isolated,
    }


def graph_json(g: nx.DiGraph) -> dict[str, Any]:
    """Nodes and edges as sorted JSON-able lists."""
    nodes = [{"id": n, **g.nodes[n]} for n in sorted(g.nodes)]
    edges = [
        {"source": u, "target": v, "role": r}
        for u, v, r in sorted(g.edges(data="role"), key=lambda e: (e[0], e[1]))
    ]
    return {"nodes": nodes, "edges": edges, "stats": graph_stats(g)}


def write_graphml(g: nx.DiGraph, path: str | Path) -> None:
    """Write GraphML (networkx), atomically."""
    atomic_write_text(path, "\n".join(nx.generate_graphml(g)) + "\n")


def write_json(g: nx.DiGraph, path: str | Path) -> None:
    """Write the JSON form, atomically."""
    atomic_write_text(path, json.dumps(graph_json(g), indent=2, sort_keys=True) + "\n")


def write_html(g: nx.DiGraph, path: str | Path, title: str = "knowledge graph") -> None:
    """A self-contained HTML page drawing the graph as SVG (no scripts, works offline)."""
    pos = nx.spring_layout(g, seed=0, k=None) if len(g) else {}
    size = 900
    pad = 60

    def xy(node: str) -> tuple[float, float]:
        x, y = pos[node]
        return (pad + (x + 1) / 2 * (size - 2 * pad), pad + (y + 1) / 2 * (size - 2 * pad))

    colors = {"precondition": "#4a7bd0", "add": "#2e9e4f", "delete": "#d0443a"}
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{size}" height="{size}" '
        'font-family="sans-serif" font-size="10">',
        '<defs><marker id="a" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="6" '
        'markerHeight="6" orient="auto"><path d="M0,0L10,5L0,10z" fill="#888"/></marker></defs>',
    ]
    for u, v, role in sorted(g.edges(data="role"), key=lambda e: (e[0], e[1])):
        (x1, y1), (x2, y2) = xy(u), xy(v)
        parts.append(
            f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" '
            f'stroke="{colors.get(role, "#888")}" stroke-opacity="0.6" marker-end="url(#a)">'
            f"<title>{html.escape(u)} → {html.escape(v)} ({role})</title></line>"
        )
    for node in sorted(g.nodes):
        data = g.nodes[node]
        x, y = xy(node)
        label = html.escape(data["name"] if data["kind"] == OP else node)
        if data["kind"] == OP:
            parts.append(
                f'<rect x="{x - 5:.1f}" y="{y - 5:.1f}" width="10" height="10" fill="#f0a030">'
                f"<title>operator {label} ({html.escape(data['domains'])})</title></rect>"
            )
        else:
            fill = "#bbbbbb" if data["negated"] else "#6fa8dc"
            parts.append(
                f'<circle cx="{x:.1f}" cy="{y:.1f}" r="5" fill="{fill}">'
                f"<title>{label} ({html.escape(data['domains'])})</title></circle>"
            )
        parts.append(f'<text x="{x + 7:.1f}" y="{y + 3:.1f}">{label}</text>')
    parts.append("</svg>")
    stats = graph_stats(g)
    rows = "".join(
        f"<tr><td>{html.escape(k)}</td><td>{html.escape(str(v))}</td></tr>"
        for k, v in stats.items()
        if not isinstance(v, list)
    )
    page = (
        f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        "</head><body><h1>" + html.escape(title) + "</h1>"
        "<p>Circles: predicates (grey: negated literals). Squares: operators. Edges: blue "
        "precondition, green add effect, red delete effect. Hover for details.</p>"
        f"<table>{rows}</table>" + "".join(parts) + "</body></html>\n"
    )
    atomic_write_text(path, page)
