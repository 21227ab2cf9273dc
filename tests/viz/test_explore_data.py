"""The explorer's data, page and figures, without a browser: what each stage's folder yields."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest
from explore_testutil import DATA, REPO, run_cli

from unidomain.domains import read_domain_folder
from unidomain.errors import InputError
from unidomain.pddl.graph import build_graph, graph_stats
from unidomain.pddl.reader import read_domain, read_problem
from unidomain.pddl.simulate import parse_plan, validate_plan
from unidomain.viz.explore import ExploreResult, build_site, render_page
from unidomain.viz.explore_data import collect, detect, graph_section


def test_detect_kinds(demo_run: Path, tmp_path: Path) -> None:
    assert detect(DATA / "meta") == "fusion"
    assert detect(DATA / "atomic") == "domains"
    assert detect(DATA / "atomic" / "demo_01_pick_place_table") == "domain"
    assert detect(demo_run) == "plan"
    (tmp_path / "x.txt").write_text("no")
    with pytest.raises(InputError, match=str(tmp_path)):
        detect(tmp_path)


def test_cli_bad_input_and_output_inside_input(tmp_path: Path) -> None:
    empty = tmp_path / "empty"
    empty.mkdir()
    res = run_cli("explore", str(empty), "-o", str(tmp_path / "site"))
    assert res.returncode == 2 and "not a domain folder" in res.stderr
    res = run_cli("explore", str(DATA / "meta"), "-o", str(DATA / "meta" / "site"))
    assert res.returncode == 2 and "inside the input" in res.stderr
    assert not (DATA / "meta" / "site").exists()
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "domain.pddl").write_text("(define (domain d) (:action a :parameters (?x) ")
    res = run_cli("explore", str(bad), "-o", str(tmp_path / "site2"))
    assert res.returncode == 2 and "domain.pddl" in res.stderr


def test_graph_counts_match_the_knowledge_graph_and_negations_are_nodes() -> None:
    folder = read_domain_folder(DATA / "meta")
    g = graph_section([folder])
    stats = graph_stats(build_graph(folder.domain))
    assert g["stats"]["operators"] == stats["operators"]
    assert g["stats"]["predicates"] == stats["predicates"]
    assert g["stats"]["causal_edges"] == stats["causal_edges"] == len(g["edges"]) // 3
    names = g["names"]
    negated = [n for n, k in zip(names, g["kinds"]) if k == 1]
    assert negated and all(n.startswith("not ") and n[4:] in names for n in negated)
    # every edge joins an operator and a literal: preconditions into it, effects out of it
    for a, b, role in zip(g["edges"][::3], g["edges"][1::3], g["edges"][2::3]):
        assert (g["kinds"][b] == 2) == (role == 0) and (g["kinds"][a] == 2) == (role != 0)
    # a deleted literal's edge is a delete effect onto the positive node
    op = folder.domain.operators["close_drawer"]
    i = names.index("close_drawer")
    deletes = {names[b] for a, b, r in zip(g["edges"][::3], g["edges"][1::3], g["edges"][2::3])
               if a == i and r == 2}  # fmt: skip
    assert deletes == {f"not {x.predicate}" for x in op.effect if not x.positive}


def test_fusion_provenance_follows_merges_to_the_final_node() -> None:
    data = collect(DATA / "meta")
    g = data["graph"]
    meta = read_domain_folder(DATA / "meta").meta
    assert meta is not None
    nodes = {p.name.rsplit("-", 1)[-1]: p for p in (DATA / "meta" / "nodes").iterdir()}
    checked = 0
    for i, d in enumerate(g["details"]):
        for m in d.get("merges", []):
            assert m["verdict"] == "merge" and m["judge"]
            node_meta = json.loads((nodes[m["node"]] / "domain.meta.json").read_text())
            table = "operators" if m["kind"] == "operator" else "predicates"
            there = set(node_meta[table][m["name"]]["sources"])
            final = g["names"][i].removeprefix("not ")
            assert there <= set(getattr(meta, table)[final].sources)
            checked += 1
    tree = json.loads((DATA / "meta" / "tree.json").read_text())
    merges = sum(
        1
        for n in tree["nodes"]
        for k in ("predicate_decisions", "operator_decisions")
        for d in n["report"][k]
        if d["verdict"] == "merge"
    )
    # each predicate merge is listed on both literal nodes (p and not p) when both exist
    assert checked >= merges > 0
    pick = g["details"][g["names"].index("pick_up")]
    assert {"demo_01_pick_place_table/pick_up", "demo_02_table_to_rack/pickup"} <= set(
        pick["sources"]
    )
    assert any({m["left"], m["right"]} == {"pick_up", "pickup"} for m in pick["merges"])
    assert sum(len(n["decisions"]) for n in data["tree"]["nodes"]) == sum(
        len(n["report"]["predicate_decisions"]) + len(n["report"]["operator_decisions"])
        for n in tree["nodes"]
    )


def test_plan_states_are_the_simulators(demo_run: Path) -> None:
    data = collect(demo_run)
    (plan,) = data["plans"]
    summary = json.loads((demo_run / "summary.json").read_text())
    assert [s["op"] for s in plan["steps"]] == [
        line.strip("()").split()[0] for line in summary["plan"]
    ]
    domain = read_domain(demo_run / "domain_compact.pddl")
    problem = read_problem(demo_run / "problem.pddl")
    result = validate_plan(domain, problem, parse_plan("\n".join(summary["plan"])))
    atoms = plan["atoms"]
    state = {atoms[i] for i in plan["init"]}
    for step in plan["steps"]:
        after = {atoms[i] for i in step["state"]}
        assert after == (state - set(step["del"])) | set(step["add"])
        state = after
    assert state == {str(a) for a in result.final_state}
    assert plan["failure"] is None and plan["unmet"] == []


def test_eval_failure_names_a_precondition_false_in_the_world(eval_run: Path) -> None:
    failed = collect(eval_run / "blocks_01")["eval"]["tasks"][0]
    assert not failed["success"] and failed["failure"]["class"] == "inapplicable"
    assert failed["false"] == ["(clear b3)"]
    assert failed["world"]["checked_false"] == [{"literal": "(clear b3)", "false_in_state": True}]
    ok = collect(eval_run / "desktop_01")
    task = ok["eval"]["tasks"][0]
    assert task["success"] and task["failure"] is None
    assert len(task["world"]["steps"]) == task["cost"]
    assert ok["eval"]["per_class"]["Desktop"]["SR"] == 1.0
    assert ok["plans"][0]["steps"][0]["op"] == task["plan"][0].strip("()").split()[0]


def test_pretraining_rounds_keyframes_and_status(pretrain_run: Path) -> None:
    data = collect(pretrain_run)
    items = {it["id"]: it for it in data["pretrain"]["items"]}
    status = {
        json.loads(x)["id"]: json.loads(x)["status"]
        for x in (pretrain_run / "status.jsonl").read_text().splitlines()
    }
    assert {k: v["status"] for k, v in items.items()} == status
    refined = items["demo_video_refined"]
    pngs = sorted((pretrain_run / "keyframes" / "demo_video_refined" / "keyframes").glob("*.png"))
    assert [k["frame"] for k in refined["keyframes"]] == [int(p.stem) for p in pngs]
    assert all(k["image"].startswith("data:image/jpeg;base64,") for k in refined["keyframes"])
    assert [r["passed"] for r in refined["rounds"]] == [False, True]
    assert [t["status"] for t in refined["rounds"][1]["tests"]].count("solved_optimally") == 5
    assert refined["result"]["status"] == "passed" and "(define" in refined["domain"]
    assert items["demo_frames_never"]["status"] == "failed"
    assert data["graph"]["stats"]["operators"] >= 2  # the passed domains' union


def test_page_is_self_contained_and_script_safe(tmp_path: Path) -> None:
    site = build_site(DATA / "meta", tmp_path / "site")
    page = site.page.read_text(encoding="utf-8")
    assert "default-src 'none'" in page  # the browser itself refuses any fetch
    assert not re.search(r"<(script|link|img|iframe)[^>]+(src|href)=", page)
    assert "sourceMappingURL" not in page
    data = {"kind": "domain", "title": "t", "graph": {"details": [{"pddl": "</script><b>"}]}}
    assert "</script><b>" not in render_page(data)


def test_pages_are_deterministic(tmp_path: Path) -> None:
    a = build_site(DATA / "atomic", tmp_path / "a", png_dir=tmp_path / "pa")
    b = build_site(DATA / "atomic", tmp_path / "b", png_dir=tmp_path / "pb")
    assert a.page.read_bytes() == b.page.read_bytes()
    assert (tmp_path / "pa" / "verbs.png").read_bytes() == (
        tmp_path / "pb" / "verbs.png"
    ).read_bytes()


def test_verb_counts_cover_every_atomic_operator() -> None:
    g = collect(DATA / "atomic")["graph"]
    total = sum(
        len(read_domain_folder(p).domain.operators)
        for p in (DATA / "atomic").iterdir()
        if (p / "domain.pddl").is_file()
    )
    assert sum(g["verb_counts"].values()) == total
    assert g["verb_counts"]["pick_up"] > g["verb_counts"]["open"] > 0


def test_level_counts_shrink_to_the_meta_domain(tmp_path: Path) -> None:
    res = run_cli("explore", str(DATA / "meta"), "-o", str(tmp_path / "s"), "--png",
                  str(tmp_path / "png"), "--json")  # fmt: skip
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert out["kind"] == "fusion" and out["bytes"] < 10 * 1024 * 1024
    rows = json.loads((tmp_path / "png" / "levels.json").read_text())
    last = rows[-1]
    stats = graph_stats(build_graph(read_domain(DATA / "meta" / "domain.pddl")))
    assert (last["predicates"], last["operators"], last["causal_edges"]) == (
        stats["predicates"], stats["operators"], stats["causal_edges"],
    )  # fmt: skip
    assert rows[0]["operators"] >= rows[1]["operators"] >= last["operators"]
    for name in ("verbs.png", "levels.png"):
        assert (tmp_path / "png" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_paper_size_page_is_under_10_mb(paper_site: ExploreResult) -> None:
    assert paper_site.stats == {
        "operators": 3137, "predicates": 2875, "causal_edges": 16481, "components": 37,
    }  # fmt: skip
    assert paper_site.bytes < 10 * 1024 * 1024


def test_serve_prints_a_url_and_stops_on_sigterm() -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "unidomain", "explore", str(DATA / "meta"), "--serve"],
        cwd=REPO,
        env={"PYTHONPATH": str(REPO / "src"), "PATH": "/usr/bin:/bin"},
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        url = None
        deadline = time.monotonic() + 120
        assert proc.stdout is not None
        while time.monotonic() < deadline and url is None:
            line = proc.stdout.readline()
            m = re.search(r"(http://127\.0\.0\.1:\d+/)", line)
            url = m.group(1) if m else None
            if not line and proc.poll() is not None:
                break
        assert url, proc.stderr.read() if proc.stderr else ""
        with urllib.request.urlopen(url, timeout=30) as r:
            body = r.read().decode("utf-8")
        assert "ud-data" in body and "graphology" in body
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=30) == 143
        with pytest.raises(OSError):
            urllib.request.urlopen(url, timeout=5)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
