"""Knowledge graph: nodes, causal edges with negated literals as own nodes, exports."""

from __future__ import annotations

import json
from pathlib import Path

import networkx as nx

from unidomain.pddl.graph import build_graph, graph_stats, write_graphml, write_html, write_json
from unidomain.pddl.model import Domain
from unidomain.pddl.reader import parse_domain

TEXT = """(define (domain drawer) (:requirements :strips :negative-preconditions)
  (:predicates (is_open ?d) (hand_free) (lamp_on))
  (:action open_drawer :parameters (?d) :precondition (and (hand_free) (not (is_open ?d)))
    :effect (is_open ?d))
  (:action close_drawer :parameters (?d) :precondition (and (hand_free) (is_open ?d))
    :effect (not (is_open ?d))))"""


def model() -> Domain:
    d = parse_domain(TEXT).model
    assert isinstance(d, Domain)
    return d


def test_counts() -> None:
    g = build_graph(model())
    stats = graph_stats(g)
    # open: hand_free->op, not is_open->op, op->is_open; close: hand_free->op, is_open->op,
    # op->not is_open
    assert stats["predicates"] == 3
    assert stats["operators"] == 2
    assert stats["causal_edges"] == 6
    assert stats["literal_nodes"] == 4  # hand_free, is_open, not is_open, lamp_on
    assert stats["components"] == 2  # lamp_on is isolated
    assert stats["unused_predicates"] == ["lamp_on"]
    assert g.has_edge("not is_open", "op:open_drawer")
    assert g.has_edge("op:close_drawer", "not is_open")


def test_union_merges_equal_nodes() -> None:
    other = parse_domain("""(define (domain lamp) (:predicates (hand_free) (lamp_on))
      (:action press :parameters () :precondition (hand_free) :effect (lamp_on)))""").model
    assert isinstance(other, Domain)
    g = build_graph([model(), other])
    stats = graph_stats(g)
    assert stats["operators"] == 3 and stats["components"] == 1
    assert g.nodes["hand_free"]["domains"] == "drawer,lamp"


def test_exports(tmp_path: Path) -> None:
    g = build_graph(model())
    write_graphml(g, tmp_path / "g.graphml")
    back = nx.read_graphml(tmp_path / "g.graphml")
    assert back.number_of_edges() == g.number_of_edges()
    write_json(g, tmp_path / "g.json")
    data = json.loads((tmp_path / "g.json").read_text())
    assert len(data["edges"]) == 6 and data["stats"]["operators"] == 2
    write_html(g, tmp_path / "g.html", "drawer")
    html = (tmp_path / "g.html").read_text()
    assert "<svg" in html and "open_drawer" in html and "not is_open" in html
