/* unidomain explorer: one offline page. The graph model is graphology (vendored); drawing is a
   plain 2D canvas with preset positions computed in Python, so opening a paper-size domain costs
   one JSON parse, one graph build and one frame. */
"use strict";
(function () {
  performance.mark("ud-start");
  const D = JSON.parse(document.getElementById("ud-data").textContent);
  performance.mark("ud-parsed");
  let DETAILS = null; // parsed on the first click: the largest part of the page
  const details = (i) => {
    if (!DETAILS) DETAILS = JSON.parse(document.getElementById("ud-details").textContent);
    return DETAILS[i];
  };
  const $ = (sel, root) => (root || document).querySelector(sel);
  const el = (tag, attrs, ...kids) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "class") e.className = v;
      else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
      else if (v !== null && v !== undefined) e.setAttribute(k, v);
    }
    for (const k of kids.flat()) if (k !== null && k !== undefined && k !== false)
      e.append(k instanceof Node ? k : document.createTextNode(String(k)));
    return e;
  };
  const put = (box, ...kids) => box.replaceChildren(
    ...kids.flat().filter((k) => k !== null && k !== undefined && k !== false));
  const fmt = (v, d = 2) => (v === null || v === undefined ? "–" : typeof v === "number" ? v.toFixed(d) : String(v));
  const api = (window.__explorer = {});

  /* ------------------------------------------------------------ tabs */
  const views = [];
  function addView(id, label, build) {
    const pane = el("section", { id: "view-" + id, class: "view", hidden: "" });
    $("#views").append(pane);
    const button = el("button", { class: "tab", "data-view": id, onclick: () => show(id) }, label);
    $("#tabs").append(button);
    views.push({ id, pane, button, build, built: false });
  }
  function show(id) {
    for (const v of views) {
      const on = v.id === id;
      v.pane.hidden = !on;
      v.button.classList.toggle("on", on);
      if (on && !v.built) { v.built = true; v.build(v.pane); }
    }
    if (id === "graph" && G) G.resize();
  }
  api.show = show;

  /* ------------------------------------------------------------ graph view */
  let G = null;
  function buildGraph(pane) {
    const g = D.graph;
    const n = g.names.length;
    g.ids = g.names.map((name, i) => (g.kinds[i] === 2 ? "op:" + name : name));
    const E = g.edges; // flat [source, target, role] triples; the edge key is the triple's index
    // The graphology model answers neighbourhood questions; drawing does not need it, so it is
    // built right after the first frame (or on the first question, if that comes sooner).
    let graphModel = null;
    const model = () => {
      if (graphModel) return graphModel;
      graphModel = new graphology.DirectedGraph();
      for (let i = 0; i < n; i++) graphModel.addNode(i);
      for (let k = 0; k < E.length; k += 3) graphModel.addDirectedEdgeWithKey(k / 3, E[k], E[k + 1]);
      return graphModel;
    };
    performance.mark("ud-model");
    const byId = new Map(g.ids.map((id, i) => [id, i]));
    const opByName = new Map();
    g.ids.forEach((id, i) => { if (g.kinds[i] === 2) opByName.set(g.names[i], i); });

    const side = el("div", { class: "side" });
    const canvasBox = el("div", { class: "canvas-box" });
    const canvas = el("canvas", { id: "graph-canvas" });
    canvasBox.append(canvas);
    const info = el("div", { class: "info", id: "details" }, el("p", { class: "muted" }, "Click a node."));
    pane.append(side, canvasBox, info);

    // search
    const search = el("input", { id: "search", type: "search", placeholder: "search a name…" });
    const results = el("ul", { id: "search-results", class: "list" });
    search.addEventListener("input", () => {
      const q = search.value.trim().toLowerCase();
      results.replaceChildren();
      if (!q) return;
      let shown = 0;
      for (let i = 0; i < n && shown < 50; i++) {
        if (g.names[i].toLowerCase().includes(q) && visible[i]) {
          shown++;
          results.append(el("li", { "data-id": g.ids[i], onclick: () => select(i, true) },
            kindBadge(i), " ", g.names[i]));
        }
      }
      if (!shown) results.append(el("li", { class: "muted" }, "no match"));
    });
    // filters
    const sel = (id, label, options) => {
      const s = el("select", { id }, el("option", { value: "" }, "all"),
        options.map(([v, t]) => el("option", { value: v }, t)));
      s.addEventListener("change", applyFilters);
      return el("label", {}, label, s);
    };
    const compSizes = new Map();
    g.component.forEach((c) => compSizes.set(c, (compSizes.get(c) || 0) + 1));
    const comps = [...compSizes.entries()].sort((a, b) => a[0] - b[0]).slice(0, 200);
    const kinds = el("div", { class: "kinds" },
      ["predicates", "negated literals", "operators"].map((t, k) =>
        el("label", {}, el("input", { type: "checkbox", checked: "", "data-kind": k, onchange: applyFilters }), " ", t)));
    side.append(
      el("h3", {}, "Search"), search, results,
      el("h3", {}, "Filter"),
      sel("filter-group", "group ", g.groups.map((x, i) => [i, x])),
      sel("filter-verb", "skill verb ", g.verbs.map((x, i) => [i, x])),
      sel("filter-component", "component ", comps.map(([c, s]) => [c, `#${c} (${s} nodes)`])),
      kinds,
      el("p", { class: "muted", id: "graph-stats" },
        `${g.stats.operators} operators, ${g.stats.predicates} predicates, ${g.stats.causal_edges} causal edges, ${g.stats.components} components`),
      legend());
    if (D.plans && D.plans.length) side.append(planPanel());

    // drawing state
    const visible = new Uint8Array(n).fill(1);
    const hl = new Uint8Array(n); // 1 neighbour, 2 selected, 3 plan step
    const planOrder = new Map();
    let selected = -1;
    const X = g.x, Y = g.y;
    let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
    for (let i = 0; i < n; i++) {
      if (X[i] < minX) minX = X[i]; if (X[i] > maxX) maxX = X[i];
      if (Y[i] < minY) minY = Y[i]; if (Y[i] > maxY) maxY = Y[i];
    }
    if (!n) { minX = minY = 0; maxX = maxY = 1; }
    let scale = 1, tx = 0, ty = 0, W = 0, H = 0, dpr = 1;
    const ctx = canvas.getContext("2d");
    function resize() { measure(); draw(); }
    function measure() {
      const r = canvasBox.getBoundingClientRect();
      dpr = window.devicePixelRatio || 1;
      W = Math.max(200, r.width); H = Math.max(200, r.height);
      canvas.width = W * dpr; canvas.height = H * dpr;
      canvas.style.width = W + "px"; canvas.style.height = H + "px";
    }
    function fit() {
      const w = maxX - minX || 1, h = maxY - minY || 1;
      scale = 0.92 * Math.min(W / w, H / h);
      tx = (W - scale * (minX + maxX)) / 2; ty = (H - scale * (minY + maxY)) / 2;
    }
    const sx = (i) => X[i] * scale + tx, sy = (i) => Y[i] * scale + ty;
    let pending = false;
    function draw() {
      if (pending) return;
      pending = true;
      requestAnimationFrame(() => { pending = false; paint(); });
    }
    const EDGE_COLORS = ["rgba(74,123,208,A)", "rgba(46,158,79,A)", "rgba(208,68,58,A)"];
    function paint() {
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ctx.clearRect(0, 0, W, H);
      const focus = selected >= 0 || planOrder.size > 0;
      const r = Math.max(1.5, Math.min(7, scale * 0.35));
      for (let role = 0; role < 3; role++) {
        ctx.beginPath();
        const strong = [];
        for (let k = 0; k < E.length; k += 3) {
          if (E[k + 2] !== role) continue;
          const a = E[k], b = E[k + 1];
          if (!visible[a] || !visible[b]) continue;
          if (focus && (hl[a] >= 2 || hl[b] >= 2)) { strong.push(a, b); continue; }
          ctx.moveTo(sx(a), sy(a)); ctx.lineTo(sx(b), sy(b));
        }
        ctx.strokeStyle = EDGE_COLORS[role].replace("A", focus ? "0.08" : "0.35");
        ctx.lineWidth = 0.6; ctx.stroke();
        if (strong.length) {
          ctx.beginPath();
          for (let k = 0; k < strong.length; k += 2) {
            ctx.moveTo(sx(strong[k]), sy(strong[k])); ctx.lineTo(sx(strong[k + 1]), sy(strong[k + 1]));
          }
          ctx.strokeStyle = EDGE_COLORS[role].replace("A", "0.9"); ctx.lineWidth = 1.6; ctx.stroke();
        }
      }
      const fills = [[], [], []];
      for (let i = 0; i < n; i++) {
        if (!visible[i]) continue;
        const x = sx(i), y = sy(i);
        if (x < -10 || y < -10 || x > W + 10 || y > H + 10) continue;
        fills[g.kinds[i]].push(i);
      }
      const alpha = focus ? 0.25 : 1;
      ctx.globalAlpha = alpha;
      if (r < 2.5) { // tiny: squares of the kind's colour cost a fraction of arcs, look the same
        for (const [k, colour] of [[0, "#6fa8dc"], [1, "#9a9a9a"]]) {
          ctx.fillStyle = colour; ctx.beginPath();
          for (const i of fills[k]) ctx.rect(sx(i) - r, sy(i) - r, 2 * r, 2 * r);
          ctx.fill();
        }
      } else {
        ctx.fillStyle = "#6fa8dc"; ctx.beginPath();
        for (const i of fills[0]) { ctx.moveTo(sx(i) + r, sy(i)); ctx.arc(sx(i), sy(i), r, 0, 6.2832); }
        ctx.fill();
        ctx.fillStyle = "#ffffff"; ctx.strokeStyle = "#8a8a8a"; ctx.lineWidth = 1.2; ctx.beginPath();
        for (const i of fills[1]) { ctx.moveTo(sx(i) + r, sy(i)); ctx.arc(sx(i), sy(i), r, 0, 6.2832); }
        ctx.fill(); ctx.stroke();
      }
      ctx.fillStyle = "#f0a030"; ctx.beginPath();
      for (const i of fills[2]) ctx.rect(sx(i) - r, sy(i) - r, 2 * r, 2 * r);
      ctx.fill();
      ctx.globalAlpha = 1;
      const labelled = [];
      for (let k = 0; k < 3; k++) for (const i of fills[k]) {
        if (hl[i]) {
          ctx.beginPath();
          const R = r + (hl[i] >= 2 ? 3 : 1.5);
          if (g.kinds[i] === 2) ctx.rect(sx(i) - R, sy(i) - R, 2 * R, 2 * R);
          else ctx.arc(sx(i), sy(i), R, 0, 6.2832);
          ctx.fillStyle = hl[i] === 3 ? "#7b2cbf" : hl[i] === 2 ? "#d1495b" : (g.kinds[i] === 2 ? "#f0a030" : g.kinds[i] === 1 ? "#cccccc" : "#6fa8dc");
          ctx.fill();
          labelled.push(i);
        } else if (scale > 9 && !focus) labelled.push(i); // with a focus, only its labels
      }
      ctx.font = "11px sans-serif"; ctx.fillStyle = "#222";
      for (const i of labelled.slice(0, 400)) {
        const label = planOrder.has(i) ? `${planOrder.get(i).join(",")}. ${g.names[i]}` : g.names[i];
        ctx.fillText(label, sx(i) + r + 3, sy(i) + 4);
      }
    }
    // spatial index for clicks: a grid over world coordinates
    const CELLS = Math.max(8, Math.ceil(Math.sqrt(n / 4)));
    const cw = (maxX - minX || 1) / CELLS, ch = (maxY - minY || 1) / CELLS;
    const grid = new Map();
    const cell = (x, y) => Math.min(CELLS - 1, Math.max(0, Math.floor((x - minX) / cw))) * 100003 +
      Math.min(CELLS - 1, Math.max(0, Math.floor((y - minY) / ch)));
    for (let i = 0; i < n; i++) {
      const c = cell(X[i], Y[i]);
      if (!grid.has(c)) grid.set(c, []);
      grid.get(c).push(i);
    }
    function nodeAt(px, py) {
      const wx = (px - tx) / scale, wy = (py - ty) / scale, rad = 8 / scale;
      let best = -1, bestD = Infinity;
      const cx0 = Math.floor((wx - rad - minX) / cw), cx1 = Math.floor((wx + rad - minX) / cw);
      const cy0 = Math.floor((wy - rad - minY) / ch), cy1 = Math.floor((wy + rad - minY) / ch);
      for (let cx = Math.max(0, cx0); cx <= Math.min(CELLS - 1, cx1); cx++)
        for (let cy = Math.max(0, cy0); cy <= Math.min(CELLS - 1, cy1); cy++)
          for (const i of grid.get(cx * 100003 + cy) || []) {
            if (!visible[i]) continue;
            const d = (X[i] - wx) ** 2 + (Y[i] - wy) ** 2;
            if (d < bestD && d <= rad * rad) { bestD = d; best = i; }
          }
      return best;
    }
    let drag = null;
    canvas.addEventListener("mousedown", (e) => { drag = { x: e.offsetX, y: e.offsetY, moved: false }; });
    canvas.addEventListener("mousemove", (e) => {
      if (!drag) return;
      const dx = e.offsetX - drag.x, dy = e.offsetY - drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 2) drag.moved = true;
      tx += dx; ty += dy; drag.x = e.offsetX; drag.y = e.offsetY; draw();
    });
    canvas.addEventListener("mouseup", (e) => {
      if (drag && !drag.moved) { const i = nodeAt(e.offsetX, e.offsetY); if (i >= 0) select(i, false); else select(-1); }
      drag = null;
    });
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      const f = Math.exp(-e.deltaY * 0.0015);
      tx = e.offsetX - (e.offsetX - tx) * f; ty = e.offsetY - (e.offsetY - ty) * f; scale *= f; draw();
    }, { passive: false });

    function applyFilters() {
      const grp = $("#filter-group").value, verb = $("#filter-verb").value, comp = $("#filter-component").value;
      const kindOn = [...document.querySelectorAll(".kinds input")].map((c) => c.checked);
      for (let i = 0; i < n; i++) {
        let ok = kindOn[g.kinds[i]];
        if (ok && comp !== "") ok = g.component[i] === +comp;
        if (ok && grp !== "") ok = g.kinds[i] === 2 ? neighbourIn(i, (j) => g.group[j] === +grp) : g.group[i] === +grp;
        if (ok && verb !== "") ok = g.kinds[i] === 2 ? g.verb[i] === +verb : neighbourIn(i, (j) => g.verb[j] === +verb);
        visible[i] = ok ? 1 : 0;
      }
      let count = 0; for (let i = 0; i < n; i++) count += visible[i];
      $("#graph-stats").textContent = `${count} of ${n} nodes shown`;
      draw();
    }
    const neighbourIn = (i, test) => model().neighbors(i).some((j) => test(+j));

    function kindBadge(i) {
      const k = g.kinds[i];
      return el("span", { class: "badge k" + k }, k === 2 ? "operator" : k === 1 ? "negated" : "predicate");
    }
    function select(i, center) {
      hl.fill(0);
      for (const [j] of planOrder) hl[j] = 3;
      selected = i;
      if (i < 0) { draw(); return; }
      hl[i] = 2;
      for (const j of model().neighbors(i)) if (!hl[+j]) hl[+j] = 1;
      if (center) { tx = W / 2 - X[i] * scale; ty = H / 2 - Y[i] * scale; if (scale < 24) { scale = 28; tx = W / 2 - X[i] * scale; ty = H / 2 - Y[i] * scale; } }
      showDetails(i);
      draw();
    }
    function nodeLink(j) {
      return el("a", { href: "#", "data-id": g.ids[j], onclick: (e) => { e.preventDefault(); select(j, true); } }, g.names[j]);
    }
    function showDetails(i) {
      const d = details(i);
      const ins = model().inNeighbors(i).map(Number), outs = model().outNeighbors(i).map(Number);
      const role = (a, b) => ["precondition", "add", "delete"][E[3 * +model().edge(a, b) + 2]];
      const box = $("#details");
      put(box, 
        el("h2", { id: "details-name" }, g.names[i], " ", kindBadge(i)),
        g.kinds[i] < 2 && g.group[i] >= 0 ? el("p", {}, "group: ", el("b", { id: "details-group" }, g.groups[g.group[i]])) : null,
        d.skill ? el("p", { id: "details-skill" }, "skill: ", el("b", {}, d.skill.verb),
          ` (object ${d.skill.object || "–"}, target ${d.skill.target || "–"})`) : null,
        el("h3", {}, "PDDL"), el("pre", { id: "details-pddl" }, d.pddl || "(no declaration)"),
        el("h3", {}, "Provenance"),
        el("div", { id: "details-provenance" },
          (d.sources || []).length ? el("ul", { class: "sources" }, d.sources.map((s) => el("li", {}, s))) : el("p", { class: "muted" }, "no sources recorded"),
          (d.domains || []).length > 1 ? el("p", {}, "in domains: " + d.domains.join(", ")) : null,
          (d.merges || []).length ? el("div", {}, el("h4", {}, `merged into it: ${d.merges.length} decision(s)`),
            d.merges.map((m) => el("div", { class: "merge" },
              el("b", {}, `${m.left} + ${m.right} → ${m.name}`), ` at level ${m.level} (node ${m.node})`,
              el("div", {}, `judge ${m.judge}: ${m.reason}` + (m.similarity !== null && m.similarity !== undefined ? `, similarity ${fmt(m.similarity, 3)}` : "")),
              m.evidence ? el("pre", { class: "evidence" }, JSON.stringify(m.evidence)) : null))) : null),
        el("h3", {}, "Neighbours"),
        ins.length ? el("div", {}, el("h4", {}, g.kinds[i] === 2 ? "preconditions" : "achieved by (in)"),
          el("ul", { class: "nb" }, ins.map((j) => el("li", {}, nodeLink(j), ` (${role(j, i)})`)))) : null,
        outs.length ? el("div", {}, el("h4", {}, g.kinds[i] === 2 ? "effects" : "needed by (out)"),
          el("ul", { class: "nb" }, outs.map((j) => el("li", {}, nodeLink(j), ` (${role(i, j)})`)))) : null,
        el("p", { class: "muted" }, `component #${g.component[i]}`));
    }

    /* plan panel: operators highlighted in order, the state after each step */
    function planPanel() {
      const box = el("div", { id: "plan-panel" }, el("h3", {}, "Plans"));
      const choose = el("select", { id: "plan-select" }, D.plans.map((p, k) => el("option", { value: k }, p.title)));
      const steps = el("ol", { id: "plan-steps", class: "list" });
      const state = el("div", { id: "plan-state" });
      const toggle = el("button", { id: "plan-highlight" }, "highlight in graph");
      const clear = el("button", { id: "plan-clear" }, "clear");
      box.append(choose, toggle, clear, steps, state);
      const render = () => {
        const p = D.plans[+choose.value];
        put(steps, ...p.steps.map((s, k) => el("li", {
          class: s.op && opByName.has(s.op) ? "step" : "step unknown",
          onclick: () => showState(p, k),
        }, s.label)));
        state.replaceChildren();
        if (p.failure) state.append(el("p", { class: "bad" }, `step ${p.failure.step} fails: ${p.failure.reason} ${p.failure.false.join(", ")}`));
      };
      choose.addEventListener("change", () => { render(); if (planOrder.size) highlightPlan(+choose.value); });
      toggle.addEventListener("click", () => highlightPlan(+choose.value));
      clear.addEventListener("click", () => { planOrder.clear(); select(-1); });
      setTimeout(render, 0);
      return box;
    }
    function showState(p, k) {
      const s = p.steps[k];
      const box = $("#plan-state");
      if (!p.atoms || !s.state) {
        put(box, el("p", { class: "muted" }, s.state === null && p.failure ? `not applicable: ${p.failure.reason} ${p.failure.false.join(", ")}` : "no state recorded for this plan"));
      } else {
        put(box, el("h4", {}, `state after step ${k + 1}`),
          el("ul", { class: "state" }, s.state.map((a) => {
            const t = p.atoms[a];
            return el("li", { class: s.add.includes(t) ? "added" : "" }, t);
          })),
          s.del.length ? el("p", { class: "deleted" }, "deleted: " + s.del.join(" ")) : null);
      }
      if (s.op && opByName.has(s.op)) select(opByName.get(s.op), true);
    }
    function highlightPlan(k) {
      const p = D.plans[k];
      planOrder.clear();
      p.steps.forEach((s, idx) => {
        if (!s.op || !opByName.has(s.op)) return;
        const i = opByName.get(s.op);
        if (!planOrder.has(i)) planOrder.set(i, []);
        planOrder.get(i).push(idx + 1);
      });
      hl.fill(0);
      for (const [j] of planOrder) hl[j] = 3;
      selected = -1;
      draw();
    }

    function legend() {
      return el("div", { class: "legend" },
        el("div", {}, el("span", { class: "sw dot" }), " predicate"),
        el("div", {}, el("span", { class: "sw ring" }), " negated literal (not p)"),
        el("div", {}, el("span", { class: "sw sq" }), " operator"),
        el("div", {}, el("span", { class: "sw line pre" }), " precondition"),
        el("div", {}, el("span", { class: "sw line add" }), " add effect"),
        el("div", {}, el("span", { class: "sw line del" }), " delete effect"));
    }

    api.select = (id) => select(byId.get(id), true);
    api.fit = () => { fit(); draw(); };
    api.screenPos = (id) => { const i = byId.get(id); const r = canvas.getBoundingClientRect(); return [r.left + sx(i), r.top + sy(i)]; };
    api.highlighted = () => g.ids.filter((_, i) => hl[i] === 3);
    api.planOrder = () => [...planOrder.entries()].map(([i, o]) => [g.names[i], o]);
    api.visibleCount = () => visible.reduce((a, b) => a + b, 0);
    api.highlightPlan = highlightPlan;
    G = { resize: () => { resize(); } };
    window.addEventListener("resize", resize);
    measure(); fit(); paint();
    performance.mark("ud-painted");
    setTimeout(() => { model(); performance.mark("ud-model-built"); }, 30);
  }

  /* ------------------------------------------------------------ fusion tree */
  function buildTree(pane) {
    const t = D.tree;
    const byId = new Map(t.nodes.map((nd) => [nd.id, nd]));
    const leafName = new Map(t.leaves.map((l) => [l.id, l.atomic]));
    const pos = new Map();
    t.levels[0].forEach((id, i) => pos.set(id, [i, 0]));
    t.levels.forEach((lvl, depth) => {
      if (!depth) return;
      for (const id of lvl) {
        const nd = byId.get(id);
        if (!nd || pos.has(id)) continue;
        const a = pos.get(nd.left), b = pos.get(nd.right);
        pos.set(id, [(a[0] + b[0]) / 2, depth]);
      }
    });
    const sx = 34, sy = 70, pad = 30, depthN = t.levels.length;
    const w = pad * 2 + sx * Math.max(1, t.levels[0].length), h = pad * 2 + sy * depthN + 110;
    const px = (id) => pad + sx * pos.get(id)[0], py = (id) => h - 120 - sy * pos.get(id)[1];
    const NS = "http://www.w3.org/2000/svg";
    const svg = document.createElementNS(NS, "svg");
    svg.setAttribute("width", w); svg.setAttribute("height", h); svg.setAttribute("id", "tree-svg");
    const mk = (tag, attrs) => { const e = document.createElementNS(NS, tag); for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v); return e; };
    for (const nd of t.nodes) for (const c of [nd.left, nd.right]) if (pos.has(c))
      svg.append(mk("line", { x1: px(nd.id), y1: py(nd.id), x2: px(c), y2: py(c), stroke: "#999" }));
    for (const [id] of pos) {
      const nd = byId.get(id);
      const c = mk("circle", { cx: px(id), cy: py(id), r: nd ? 8 : 5, fill: nd ? (nd.mode === "full" ? "#2e9e4f" : "#d0443a") : "#4a7bd0", class: "tree-node", "data-id": id });
      c.addEventListener("click", () => openNode(id));
      const title = mk("title", {}); title.textContent = nd ? `${id}: ${nd.predicates} predicates, ${nd.operators} operators` : leafName.get(id);
      c.append(title); svg.append(c);
      if (nd) { const tx = mk("text", { x: px(id) + 10, y: py(id) - 8, "font-size": 10 }); tx.textContent = `p${nd.merged_predicates} o${nd.merged_operators}`; svg.append(tx); }
      else { const tx = mk("text", { x: px(id), y: py(id) + 12, "font-size": 9, transform: `rotate(60 ${px(id)} ${py(id) + 12})` }); tx.textContent = leafName.get(id) || id; svg.append(tx); }
    }
    const s = t.summary || {};
    const panel = el("div", { class: "info", id: "tree-details" }, el("p", { class: "muted" }, "Click a node of the tree."));
    pane.append(el("div", { class: "tree-box" },
      el("p", {}, `${t.leaves.length} atomic domains → ${s.predicates ?? "?"} predicates, ${s.operators ?? "?"} operators; ` +
        `${s.predicate_merges ?? "?"} predicate and ${s.operator_merges ?? "?"} operator merges; judge ${(t.config || {}).judge || "?"}. ` +
        "Green: merged fully; red: fell back. Label: merged predicates / operators."),
      el("div", { class: "tree-scroll" }, svg)), panel);
    function openNode(id) {
      const nd = byId.get(id);
      if (!nd) { put(panel, el("h2", {}, leafName.get(id) || id), el("p", {}, "atomic domain (leaf)")); return; }
      const only = el("input", { type: "checkbox", id: "merges-only" });
      const table = el("table", { id: "decisions" });
      const fill = () => put(table, 
        el("tr", {}, ["kind", "left", "right", "verdict", "name", "judge", "reason", "similarity", "evidence"].map((x) => el("th", {}, x))),
        ...nd.decisions.filter((d) => !only.checked || d.verdict === "merge").map((d) => el("tr", { class: d.verdict === "merge" ? "merge" : "" },
          el("td", {}, d.kind), el("td", {}, d.left), el("td", {}, d.right), el("td", {}, d.verdict), el("td", {}, d.name || ""),
          el("td", {}, d.judge), el("td", {}, d.reason), el("td", {}, fmt(d.similarity, 3)),
          el("td", {}, el("code", {}, JSON.stringify(d.evidence || {}))))));
      only.addEventListener("change", fill); fill();
      put(panel, 
        el("h2", { id: "tree-node-title" }, `node ${id} (level ${nd.level})`),
        el("p", {}, `${nd.predicates} predicates, ${nd.operators} operators; merged ${nd.merged_predicates} predicates, ${nd.merged_operators} operators; mode ${nd.mode}; checks ${nd.checks_ok ? "ok" : "failed"}`),
        el("p", {}, "children: ", [nd.left, nd.right].map((c) => el("a", { href: "#", onclick: (e) => { e.preventDefault(); openNode(c); } }, leafName.get(c) || c, " "))),
        nd.tests.length ? el("p", {}, "tests: " + nd.tests.map((x) => `${x.leaf}/${x.test} ${x.status}`).join("; ")) : null,
        el("h3", {}, `decisions (${nd.decisions.length})`), el("label", {}, only, " merges only"), table);
    }
    api.openTreeNode = openNode;
  }

  /* ------------------------------------------------------------ pretraining */
  function buildPretrain(pane) {
    const P = D.pretrain;
    const s = P.summary || {};
    pane.append(el("p", {}, `${P.items.length} demonstrations: ${s.passed ?? "?"} passed, ${s.failed ?? "?"} failed, ${s.errors ?? 0} errors; mean rounds ${fmt(s.mean_rounds)}`));
    for (const it of P.items) {
      const card = el("div", { class: "card", "data-id": it.id },
        el("h2", {}, it.id, " ", el("span", { class: "badge " + (it.status === "passed" ? "ok" : "bad") }, it.status)),
        it.instruction ? el("p", {}, el("i", {}, it.instruction)) : null,
        energyCurve(it),
        roundsTable(it),
        el("p", {}, `final: ${it.result.status || it.status}, score ${fmt(it.result.score)}, rounds ${it.result.rounds ?? "?"}, LLM calls ${it.result.llm_calls ?? "?"}`),
        el("details", {}, el("summary", {}, "atomic domain"), el("pre", {}, it.domain || "(none)")),
        Object.keys(it.tests).length ? el("details", {}, el("summary", {}, `test problems of the last round (${Object.keys(it.tests).length})`),
          Object.entries(it.tests).map(([k, v]) => el("div", {}, el("h4", {}, k), el("pre", {}, v)))) : null);
      pane.append(card);
    }
  }
  function energyCurve(it) {
    const NS = "http://www.w3.org/2000/svg";
    const w = 900, h = 150, th = 70;
    const box = el("div", { class: "energy" });
    if (!it.energy.length) { box.append(el("p", { class: "muted" }, "no energy curve")); return box; }
    const lo = Math.min(...it.energy), hi = Math.max(...it.energy), span = hi - lo || 1;
    const frames = it.frames;
    const fx = (f) => 10 + (w - 20) * f / Math.max(1, frames - 1);
    const fy = (e) => h - 10 - (h - 20) * (e - lo) / span;
    const svg = document.createElementNS(NS, "svg");
    svg.setAttribute("width", w); svg.setAttribute("height", h + th + 10);
    const path = document.createElementNS(NS, "polyline");
    path.setAttribute("points", it.energy.map((e, k) => `${fx(k * it.stride).toFixed(1)},${fy(e).toFixed(1)}`).join(" "));
    path.setAttribute("fill", "none"); path.setAttribute("stroke", "#3b6ea8");
    svg.append(path);
    const spacing = (w - 20) / Math.max(1, it.keyframes.length);
    it.keyframes.forEach((k, j) => {
      const e = it.energy[Math.min(it.energy.length - 1, Math.round(k.frame / it.stride))];
      const dot = document.createElementNS(NS, "circle");
      dot.setAttribute("cx", fx(k.frame)); dot.setAttribute("cy", fy(e)); dot.setAttribute("r", 4); dot.setAttribute("fill", "#d1495b");
      svg.append(dot);
      const tw = Math.min(110, spacing - 4);
      const img = document.createElementNS(NS, "image");
      img.setAttribute("href", k.image); img.setAttribute("x", 10 + j * spacing); img.setAttribute("y", h + 5);
      img.setAttribute("width", tw); img.setAttribute("height", th); img.setAttribute("class", "thumb");
      const line = document.createElementNS(NS, "line");
      line.setAttribute("x1", fx(k.frame)); line.setAttribute("y1", fy(e)); line.setAttribute("x2", 10 + j * spacing + tw / 2); line.setAttribute("y2", h + 5);
      line.setAttribute("stroke", "#d1495b"); line.setAttribute("stroke-opacity", "0.4");
      svg.append(line, img);
      const title = document.createElementNS(NS, "title"); title.textContent = `frame ${k.frame}`; img.append(title);
    });
    box.append(el("p", { class: "muted" }, `${frames} frames, window K=${it.window ?? "?"}, ${it.keyframes.length} keyframes`), svg);
    return box;
  }
  function roundsTable(it) {
    if (!it.rounds.length) return el("p", { class: "muted" }, "no rounds recorded");
    return el("table", { class: "rounds" },
      el("tr", {}, ["round", "verdict", "score", "tests", "failure modes", "verification"].map((x) => el("th", {}, x))),
      it.rounds.map((r) => el("tr", {},
        el("td", {}, r.round), el("td", { class: r.passed ? "ok" : "bad" }, r.passed ? "passed" : "failed"),
        el("td", {}, fmt(r.score)),
        el("td", {}, r.tests.length ? el("ul", {}, r.tests.map((t) => el("li", {}, `test ${t.test}: ${t.status}` + (t.plan && t.plan.length ? ` (${t.plan.join(" ")})` : "") + (t.reason ? ` — ${t.reason}` : "")))) : (r.diagnostics || []).join("; ")),
        el("td", {}, Object.entries(r.failure_modes || {}).map(([k, v]) => `${k} ${v}`).join(", ")),
        el("td", {}, r.verification ? `${r.verification.valid ? "valid" : "invalid"}${r.verification.violations && r.verification.violations.length ? ": " + r.verification.violations.join("; ") : ""}` : ""))));
  }

  /* ------------------------------------------------------------ evaluation */
  function buildEval(pane) {
    const V = D.eval;
    const metrics = ["N", "SR", "SPL", "OR0", "OR1", "OR2"];
    const rows = Object.entries(V.per_class).concat([["overall", V.aggregate]]);
    pane.append(el("h2", {}, V.method || "evaluation"),
      el("table", { id: "per-class" }, el("tr", {}, el("th", {}, "class"), metrics.map((m) => el("th", {}, m))),
        rows.map(([c, a]) => el("tr", {}, el("td", {}, c), metrics.map((m) => el("td", {}, m === "N" ? a[m] : fmt(a[m])))))));
    const onlyFailed = el("input", { type: "checkbox", id: "failed-only" });
    const list = el("div", { id: "tasks" });
    pane.append(el("label", {}, onlyFailed, " failures only"), list);
    const fill = () => put(list, ...V.tasks.filter((t) => !onlyFailed.checked || !t.success).map(taskCard));
    onlyFailed.addEventListener("change", fill); fill();
  }
  function taskCard(t) {
    const f = t.failure;
    const body = () => {
      const failing = f && f.step ? f.step : null;
      const world = t.world;
      return el("div", {},
        el("ol", { class: "plan" }, (t.plan.length ? t.plan : t.steps.map((s) => s.call)).map((line, k) => {
          const s = t.steps.find((x) => x.line === k + 1) || t.steps[k];
          const bad = failing !== null && s && s.step === failing;
          return el("li", { class: bad ? "bad" : "" }, line, s ? el("span", { class: "muted" }, `  ${s.call}` + (s.action ? ` → ${s.action}` : "")) : null,
            bad ? el("div", { class: "why" }, f.reason) : null);
        })),
        f ? el("p", { class: "bad" }, `${f.class}${f.step ? " at step " + f.step : ""}: ${f.reason}`) : el("p", { class: "ok" }, "success"),
        t.false.length ? el("p", { class: "false-pre" }, "false precondition: ", t.false.map((x) => el("code", {}, x, " ")),
          world && world.checked_false ? el("span", { class: "muted" }, world.checked_false.every((c) => c.false_in_state) ? " (false in the simulated reference-world state)" : " (holds in the simulated state: see the reason)") : null) : null,
        world ? el("details", {}, el("summary", {}, "reference-world state after each step"),
          world.steps.map((w, k) => el("div", {}, el("h4", {}, `${k + 1}. ${w.label}`),
            w.state ? el("code", { class: "state" }, w.state.map((a) => world.atoms[a]).join(" ")) : null))) : null);
    };
    const d = el("details", { class: "task " + (t.success ? "t-ok" : "t-bad"), "data-id": t.id },
      el("summary", {}, `${t.id} [${t.class}] `, el("b", {}, t.success ? "success" : "failed"), ` cost ${t.cost ?? "–"} / c* ${t.optimal_cost}` + (f ? ` — ${f.class}` : "")));
    d.addEventListener("toggle", () => { if (d.open && d.children.length === 1) d.append(body()); }, { once: false });
    return d;
  }

  /* ------------------------------------------------------------ summary */
  function buildSummary(pane) {
    const r = D.run;
    pane.append(el("h2", {}, "planning run"),
      r.instruction ? el("p", {}, el("i", {}, r.instruction)) : null,
      el("table", {}, Object.entries(r).filter(([k]) => k !== "instruction").map(([k, v]) => el("tr", {}, el("th", {}, k), el("td", {}, fmt(v, 3))))));
  }

  /* ------------------------------------------------------------ start */
  $("#title").textContent = `${D.title} — ${D.kind}`;
  if (D.run) addView("run", "Run", buildSummary);
  if (D.graph) addView("graph", "Graph", buildGraph);
  if (D.tree) addView("tree", "Fusion tree", buildTree);
  if (D.pretrain) addView("pretrain", "Pretraining", buildPretrain);
  if (D.eval) addView("eval", "Evaluation", buildEval);
  const first = D.graph ? "graph" : views.length ? views[0].id : null;
  if (first) show(first);
  if (D.kind === "plan" && D.plans && api.highlightPlan) api.highlightPlan(0);
  requestAnimationFrame(() => { window.__ready = performance.now(); });
})();
