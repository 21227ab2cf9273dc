"""Graph libraries side by side in headless Chromium: load and interaction on ~6,000 nodes.

One random graph (6,000 nodes, 16,000 edges, positions given, as the explorer gives them) is
drawn by each library in its own page; each page marks `window.__ready` after the first frame
drawn. Printed per library: navigation start to ready (ms), one neighbourhood highlight
(restyle the clicked node's neighbours, then the next frame, ms), one zoom step (ms), and the
minified bundle size. The libraries are not part of the package: install them first with

    npm install --prefix /tmp/graphlibs cytoscape sigma graphology vis-network
    python benchmarks/explore_libraries.py --node-modules /tmp/graphlibs/node_modules [--runs 3]
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import sys
import tempfile
from pathlib import Path
from typing import Any

NODES = 6000
EDGES = 16000

BUNDLES = {
    "cytoscape-canvas": ["cytoscape/dist/cytoscape.min.js"],
    "cytoscape-webgl": ["cytoscape/dist/cytoscape.min.js"],
    "sigma+graphology": ["graphology/dist/graphology.umd.min.js", "sigma/dist/sigma.min.js"],
    "vis-network": ["vis-network/standalone/umd/vis-network.min.js"],
    "graphology+canvas": ["graphology/dist/graphology.umd.min.js"],
}

_COMMON = """
const G = JSON.parse(document.getElementById('data').textContent);
function frame() { return new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))); }
"""

# Each driver defines start(), highlight(i) and zoom(), each resolving after the frame drawn.
DRIVERS = {
    "cytoscape": """
let cy;
async function start(webgl) {
  const els = [];
  for (const n of G.nodes) els.push({group: 'nodes', data: {id: n.id}, position: {x: n.x, y: n.y},
                                     classes: n.kind});
  for (const [i, e] of G.edges.entries()) els.push({group: 'edges', data: {id: 'e' + i,
                                                    source: e[0], target: e[1]}});
  cy = cytoscape({container: document.getElementById('g'), elements: els,
    layout: {name: 'preset'}, textureOnViewport: true, hideEdgesOnViewport: true,
    pixelRatio: 1, motionBlur: false, renderer: webgl ? {name: 'canvas', webgl: true} : undefined,
    style: [{selector: 'node', style: {width: 6, height: 6, 'background-color': '#6fa8dc'}},
            {selector: 'node.op', style: {shape: 'rectangle', 'background-color': '#f0a030'}},
            {selector: 'edge', style: {width: 0.5, 'line-color': '#bbb'}},
            {selector: '.hl', style: {'background-color': '#d0443a', 'line-color': '#d0443a'}}]});
  await frame();
}
async function highlight(i) {
  cy.batch(() => { cy.elements('.hl').removeClass('hl');
                   cy.getElementById(G.nodes[i].id).closedNeighborhood().addClass('hl'); });
  await frame();
}
async function zoom() { cy.zoom({level: cy.zoom() * 1.3, renderedPosition: {x: 400, y: 300}});
                        await frame(); }
""",
    "sigma+graphology": """
let s, graph, hl = new Set();
async function start() {
  graph = new graphology.Graph({multi: false});
  for (const n of G.nodes) graph.addNode(n.id, {x: n.x, y: -n.y, size: 2,
                                         color: n.kind === 'op' ? '#f0a030' : '#6fa8dc'});
  for (const e of G.edges) if (!graph.hasEdge(e[0], e[1])) graph.addEdge(e[0], e[1],
                                                                          {color: '#bbb'});
  s = new Sigma(graph, document.getElementById('g'), {
    nodeReducer: (n, d) => hl.has(n) ? {...d, color: '#d0443a'} : d,
    renderLabels: false});
  await frame();
}
async function highlight(i) {
  const id = G.nodes[i].id; hl = new Set([id, ...graph.neighbors(id)]); s.refresh();
  await frame();
}
async function zoom() {
  const c = s.getCamera(); c.setState({ratio: c.ratio / 1.3}); await frame();
}
""",
    "graphology+canvas": """
let graph, ctx, hl = new Set(), scale = 0.2;
function paint() {
  ctx.clearRect(0, 0, 1200, 800);
  ctx.beginPath();
  for (const e of G.edges) { const a = POS[e[0]], b = POS[e[1]];
    ctx.moveTo(a[0] * scale, a[1] * scale); ctx.lineTo(b[0] * scale, b[1] * scale); }
  ctx.strokeStyle = 'rgba(120,120,120,0.35)'; ctx.lineWidth = 0.6; ctx.stroke();
  for (const n of G.nodes) {
    ctx.fillStyle = hl.has(n.id) ? '#d0443a' : n.kind === 'op' ? '#f0a030' : '#6fa8dc';
    ctx.fillRect(n.x * scale - 1.5, n.y * scale - 1.5, 3, 3); }
}
let POS;
async function start() {
  graph = new graphology.DirectedGraph();
  POS = {};
  for (const n of G.nodes) { graph.addNode(n.id); POS[n.id] = [n.x, n.y]; }
  for (const e of G.edges) graph.addDirectedEdge(e[0], e[1]);
  const c = document.createElement('canvas'); c.width = 1200; c.height = 800;
  document.getElementById('g').append(c); ctx = c.getContext('2d');
  paint(); await frame();
}
async function highlight(i) { const id = G.nodes[i].id; hl = new Set([id, ...graph.neighbors(id)]);
  paint(); await frame(); }
async function zoom() { scale *= 1.3; paint(); await frame(); }
""",
    "vis-network": """
let net, nodes;
async function start() {
  nodes = new vis.DataSet(G.nodes.map(n => ({id: n.id, x: n.x, y: n.y, size: 4,
                          shape: n.kind === 'op' ? 'square' : 'dot'})));
  const edges = new vis.DataSet(G.edges.map((e, i) => ({id: i, from: e[0], to: e[1]})));
  await new Promise(r => {
    net = new vis.Network(document.getElementById('g'), {nodes, edges},
      {physics: false, layout: {improvedLayout: false}, edges: {smooth: false, width: 0.5},
       interaction: {hideEdgesOnDrag: true}});
    net.once('afterDrawing', r);
  });
  await frame();
}
async function highlight(i) {
  const id = G.nodes[i].id;
  net.selectNodes([id], true);
  await new Promise(r => { net.once('afterDrawing', r); net.redraw(); });
}
async function zoom() {
  await new Promise(r => {
    net.once('afterDrawing', r); net.moveTo({scale: net.getScale() * 1.3});
  });
}
""",
}


def graph(seed: int = 0) -> dict[str, Any]:
    """A random bipartite-ish graph: a quarter operators, edges between the two kinds."""
    rng = random.Random(seed)
    nodes = [
        {
            "id": f"n{i}",
            "kind": "op" if i % 2 == 0 else "pred",
            "x": rng.uniform(0, 4000),
            "y": rng.uniform(0, 4000),
        }
        for i in range(NODES)
    ]
    edges: set[tuple[str, str]] = set()
    while len(edges) < EDGES:
        a = 2 * rng.randrange(NODES // 2)
        b = 2 * rng.randrange(NODES // 2) + 1
        edges.add((f"n{a}", f"n{b}") if rng.random() < 0.5 else (f"n{b}", f"n{a}"))
    return {"nodes": nodes, "edges": sorted(edges)}


def page(lib: str, modules: Path, data: dict[str, Any]) -> str:
    """One self-contained page drawing `data` with `lib`, marking window.__ready."""
    scripts = "".join(
        f"<script>{(modules / rel).read_text(encoding='utf-8')}</script>" for rel in BUNDLES[lib]
    )
    driver = DRIVERS["cytoscape" if lib.startswith("cytoscape") else lib]
    arg = "true" if lib == "cytoscape-webgl" else ""
    return (
        "<!doctype html><html><head><meta charset='utf-8'></head><body style='margin:0'>"
        "<div id='g' style='width:1200px;height:800px'></div>"
        f"<script type='application/json' id='data'>{json.dumps(data)}</script>{scripts}"
        f"<script>{_COMMON}{driver}\n"
        f"start({arg}).then(() => {{ window.__ready = performance.now(); }})"
        ".catch(e => { window.__error = String(e); });</script></body></html>"
    )


def measure(browser_page: Any, url: str) -> dict[str, float]:
    """Load `url`; ready time, then one highlight and one zoom timed inside the page."""
    browser_page.goto(url, timeout=300e3)
    browser_page.wait_for_function("window.__ready !== undefined || window.__error", timeout=300e3)
    error = browser_page.evaluate("window.__error")
    if error:
        raise RuntimeError(error)
    ready = browser_page.evaluate("window.__ready")
    hl = browser_page.evaluate(
        "async () => { const t = performance.now(); await highlight(17); "
        "return performance.now() - t; }"
    )
    zm = browser_page.evaluate(
        "async () => { const t = performance.now(); await zoom(); return performance.now() - t; }"
    )
    return {"ready_ms": ready, "highlight_ms": hl, "zoom_ms": zm}


def main() -> int:
    """Measure every library `--runs` times; print medians side by side."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--node-modules", type=Path, required=True)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--chromium", default="/usr/bin/chromium")
    args = parser.parse_args()
    from unidomain.viz.browser import headless_page

    data = graph()
    results: dict[str, dict[str, float]] = {}
    with tempfile.TemporaryDirectory() as tmp, headless_page(1200, 800, args.chromium) as session:
        for lib in BUNDLES:
            path = Path(tmp) / f"{lib}.html"
            path.write_text(page(lib, args.node_modules, data), encoding="utf-8")
            session.allowed.add(path.as_uri())
            runs = []
            for _ in range(args.runs):
                try:
                    runs.append(measure(session.page, path.as_uri()))
                except Exception as exc:  # a library that cannot draw here is reported as such
                    print(f"{lib}: failed: {exc}".splitlines()[0])
                    break
            if runs:
                results[lib] = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
                results[lib]["bundle_kb"] = (
                    sum((args.node_modules / rel).stat().st_size for rel in BUNDLES[lib]) / 1024
                )
    print(f"{NODES} nodes, {EDGES} edges, median of {args.runs} loads, headless Chromium")
    print(f"{'library':<18} {'ready ms':>9} {'highlight ms':>13} {'zoom ms':>8} {'bundle KB':>10}")
    for lib, r in results.items():
        print(
            f"{lib:<18} {r['ready_ms']:>9.0f} {r['highlight_ms']:>13.0f} {r['zoom_ms']:>8.0f} "
            f"{r['bundle_kb']:>10.0f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
