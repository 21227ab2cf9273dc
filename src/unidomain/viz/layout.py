"""Deterministic force layout for large graphs: each component laid out alone, then packed.

Within a component, Fruchterman–Reingold forces: springs along edges, repulsion between all
pairs for small components and, for large ones, against a fixed-seed sample of nodes scaled
up (a stochastic estimate of the full repulsion). That keeps a paper-size graph (8,000 nodes)
at about a second in numpy instead of minutes, and the same input gives the same positions.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

EXACT_LIMIT = 400  # components up to this size get the exact all-pairs repulsion
SAMPLE = 64
ITERATIONS = 70


def components(n: int, edges: Sequence[tuple[int, int]]) -> list[int]:
    """The weakly connected component of each node, numbered by size (largest 0), then index."""
    parent = list(range(n))

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b in edges:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    roots = [find(i) for i in range(n)]
    members: dict[int, list[int]] = {}
    for i, r in enumerate(roots):
        members.setdefault(r, []).append(i)
    order = sorted(members.values(), key=lambda m: (-len(m), m[0]))
    comp = [0] * n
    for c, nodes in enumerate(order):
        for i in nodes:
            comp[i] = c
    return comp


def _force_layout(n: int, edges: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Positions of one connected component (n × 2), roughly within a disc of radius √n."""
    if n == 1:
        return np.zeros((1, 2))
    x, y = (rng.uniform(-1, 1, size=(2, n)) * np.sqrt(n)).astype(np.float64)
    temp = np.sqrt(n) / 4
    a, b = edges[:, 0], edges[:, 1]
    for _ in range(ITERATIONS):
        # repulsion k²/d (ideal edge length k = 1) from all nodes, or from a sample scaled up
        idx = np.arange(n) if n <= EXACT_LIMIT else rng.integers(0, n, size=SAMPLE)
        dx = x[:, None] - x[idx][None, :]
        dy = y[:, None] - y[idx][None, :]
        inv = 1.0 / np.maximum(dx * dx + dy * dy, 1e-4)
        scale = n / len(idx)
        fx = (dx * inv).sum(1) * scale
        fy = (dy * inv).sum(1) * scale
        if len(edges):
            ex, ey = x[a] - x[b], y[a] - y[b]
            dist = np.maximum(np.sqrt(ex * ex + ey * ey), 1e-3)  # attraction d²/k
            px, py = ex * dist, ey * dist
            fx -= np.bincount(a, px, n) - np.bincount(b, px, n)
            fy -= np.bincount(a, py, n) - np.bincount(b, py, n)
        length = np.maximum(np.sqrt(fx * fx + fy * fy), 1e-9)
        step = np.minimum(length, temp) / length
        x += fx * step
        y += fy * step
        temp *= 0.95
    pos = np.stack([x, y], axis=1)
    pos -= pos.mean(0)
    return pos


def layout(n: int, edges: Sequence[tuple[int, int]], seed: int = 0) -> tuple[np.ndarray, list[int]]:
    """(positions n × 2, component of each node); components packed in rows, largest first."""
    comp = components(n, edges)
    count = max(comp) + 1 if n else 0
    members: list[list[int]] = [[] for _ in range(count)]
    for i, c in enumerate(comp):
        members[c].append(i)
    local = {i: j for nodes in members for j, i in enumerate(nodes)}
    comp_edges: list[list[tuple[int, int]]] = [[] for _ in range(count)]
    for a, b in edges:
        comp_edges[comp[a]].append((local[a], local[b]))
    rng = np.random.default_rng(seed)
    pos = np.zeros((n, 2))
    width = max(40.0, 2.6 * np.sqrt(n))  # the row width the packing fills
    x = y = row_height = 0.0
    gap = 2.0
    for c, nodes in enumerate(members):
        e = np.asarray(comp_edges[c], dtype=np.int64).reshape(-1, 2)
        p = _force_layout(len(nodes), e, rng)
        lo, hi = p.min(0), p.max(0)
        w, h = hi - lo
        if x > 0 and x + w > width:
            x, y, row_height = 0.0, y + row_height + gap, 0.0
        pos[nodes] = p - lo + (x, y)
        x += w + gap
        row_height = max(row_height, h)
    return pos, comp
