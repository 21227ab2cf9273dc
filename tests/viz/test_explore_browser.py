"""The explorer pages in real headless Chromium (network blocked): render, search, click, plans.

One browser for the module. Skips with the reason when Playwright or Chromium is missing.
Screenshots are kept under the session's temporary folder; their paths are printed.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from explore_testutil import DATA

from unidomain.pddl.reader import read_domain, read_problem
from unidomain.pddl.simulate import Simulator, parse_plan
from unidomain.viz.browser import BrowserSession, headless_page, why_no_browser
from unidomain.viz.explore import ExploreResult, build_site

_REASON = why_no_browser()
pytestmark = pytest.mark.skipif(_REASON is not None, reason=f"no headless browser: {_REASON}")


@pytest.fixture(scope="module")
def browser() -> Iterator[BrowserSession]:
    with headless_page(1280, 860) as session:
        yield session


@pytest.fixture(scope="module")
def shots(tmp_path_factory: pytest.TempPathFactory) -> Path:
    given = os.environ.get("UNIDOMAIN_EXPLORE_SCREENSHOTS")  # a folder that outlives pytest's
    folder = Path(given) if given else tmp_path_factory.mktemp("explore-screenshots")
    folder.mkdir(parents=True, exist_ok=True)
    print(f"\nexplorer screenshots: {folder}")
    return folder


@pytest.fixture(autouse=True)
def _clean_console(browser: BrowserSession) -> Iterator[None]:
    """Every test: no console error, no page error, no request outside the page."""
    before = len(browser.console_errors), len(browser.page_errors), len(browser.blocked)
    yield
    assert browser.console_errors[before[0] :] == []
    assert browser.page_errors[before[1] :] == []
    assert browser.blocked[before[2] :] == []


def _open(browser: BrowserSession, source: Path, out: Path) -> dict[str, Any]:
    site = build_site(source, out)
    browser.open(site.page.resolve().as_uri(), timeout_s=120)
    return {"site": site, "ready_ms": browser.ready_ms()}


def test_blocking_sees_requests(browser: BrowserSession, tmp_path: Path) -> None:
    # the interception the other tests rely on: an outside request is caught and recorded
    page = tmp_path / "leak.html"
    page.write_text(
        "<img src='http://192.0.2.1/x.png'><script>window.__ready = 1</script>", encoding="utf-8"
    )
    browser.open(page.as_uri())
    browser.page.wait_for_timeout(300)
    assert "http://192.0.2.1/x.png" in browser.blocked
    browser.blocked.remove("http://192.0.2.1/x.png")
    browser.console_errors.clear()  # the failed image load is reported on the console


def test_paper_size_page_renders(browser: BrowserSession, paper_site: ExploreResult,
                                 paper_size: Path, shots: Path) -> None:  # fmt: skip
    browser.open(paper_site.page.resolve().as_uri(), timeout_s=120)
    opened = {"site": paper_site, "ready_ms": browser.ready_ms()}
    print(
        f"paper-size page: {opened['site'].bytes / 1e6:.2f} MB, ready {opened['ready_ms']:.0f} ms"
    )
    page = browser.page
    assert "3137 operators, 2875 predicates, 16481 causal edges" in page.inner_text("#graph-stats")
    # the canvas is drawn: count painted pixels
    painted = page.evaluate(
        """() => { const c = document.getElementById('graph-canvas');
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let k = 0; for (let i = 3; i < d.length; i += 4) if (d[i]) k++; return k; }"""
    )
    assert painted > 20000
    page.select_option("#filter-verb", label="pour")
    shown = page.evaluate("window.__explorer.visibleCount()")
    meta = json.loads((paper_size / "domain.meta.json").read_text())
    pours = sum(1 for o in meta["operators"].values() if o["skill"]["verb"] == "pour")
    assert pours < shown < 8072  # the pour operators and the literals they touch
    page.screenshot(path=str(shots / "paper_size.png"))


def test_search_then_click_shows_pddl_and_provenance(browser: BrowserSession, tmp_path: Path,
                                                      shots: Path) -> None:  # fmt: skip
    _open(browser, DATA / "meta", tmp_path / "site")
    page = browser.page
    page.fill("#search", "pick_up")
    page.click("#search-results li[data-id='op:pick_up']")
    assert page.inner_text("#details-name").startswith("pick_up")
    assert "(:action pick_up" in page.inner_text("#details-pddl")
    provenance = page.inner_text("#details-provenance")
    assert "demo_01_pick_place_table/pick_up" in provenance
    assert "demo_38_camel_pick/PickUp" in provenance
    assert "judge structural" in provenance  # the merge decisions that made it
    assert "pick_up" in page.inner_text("#details-skill")
    # a real click on the canvas, at the node's place, selects it too
    page.evaluate("window.__explorer.fit()")  # the whole graph in view again
    x, y = page.evaluate("window.__explorer.screenPos('hand_free')")
    page.mouse.click(x, y)
    assert page.inner_text("#details-name").startswith("hand_free")
    assert "group: state" in page.inner_text("#details")
    page.screenshot(path=str(shots / "meta_details.png"))


def test_plan_highlight_marks_exactly_the_plans_operators(browser: BrowserSession,
                                                          demo_run: Path, tmp_path: Path,
                                                          shots: Path) -> None:  # fmt: skip
    _open(browser, demo_run, tmp_path / "site")
    page = browser.page
    page.click(".tab[data-view=graph]")
    plan = json.loads((demo_run / "summary.json").read_text())["plan"]
    ops = [line.strip("()").split()[0] for line in plan]
    assert sorted(page.evaluate("window.__explorer.highlighted()")) == sorted(
        {f"op:{o}" for o in ops}
    )
    order = dict((name, steps) for name, steps in page.evaluate("window.__explorer.planOrder()"))
    for k, op in enumerate(ops, start=1):
        assert k in order[op]
    page.click("#plan-steps li >> nth=4")  # step 5: (put_in_bowl corn orange_bowl)
    assert "state after step 5" in page.inner_text("#plan-state")
    atoms = page.locator("#plan-state ul.state li").all_inner_texts()
    assert "(in_bowl corn orange_bowl)" in atoms and "(holding corn)" not in atoms
    sim = Simulator(read_domain(demo_run / "domain_compact.pddl"),
                    read_problem(demo_run / "problem.pddl"))  # fmt: skip
    steps = parse_plan("\n".join(plan)).steps
    for step in steps[:4]:
        sim.apply(step)
    before = set(sim.state)
    sim.apply(steps[4])
    assert sorted(atoms) == sorted(str(a) for a in sim.state)
    added = sorted(str(a) for a in sim.state - before)
    assert sorted(page.locator("#plan-state li.added").all_inner_texts()) == added
    assert "deleted: (holding corn)" in page.inner_text("#plan-state")
    page.screenshot(path=str(shots / "demo_plan.png"))
    page.click("#plan-clear")
    assert page.evaluate("window.__explorer.highlighted()") == []


def test_fusion_tree_opens_a_nodes_decisions(browser: BrowserSession, tmp_path: Path,
                                             shots: Path) -> None:  # fmt: skip
    _open(browser, DATA / "meta", tmp_path / "site")
    page = browser.page
    page.click(".tab[data-view=tree]")
    tree = json.loads((DATA / "meta" / "tree.json").read_text())
    root = next(n for n in tree["nodes"] if n["id"] == tree["root"])
    page.click(f"#tree-svg circle[data-id='{root['id']}']")
    assert root["id"] in page.inner_text("#tree-node-title")
    rows = page.locator("#decisions tr").count() - 1
    report = root["report"]
    assert rows == len(report["predicate_decisions"]) + len(report["operator_decisions"])
    page.check("#merges-only")
    merges = page.locator("#decisions tr").count() - 1
    assert merges == report["merged_predicates"] + report["merged_operators"]
    assert "structural" in page.inner_text("#decisions")
    page.screenshot(path=str(shots / "meta_tree.png"))


def test_pretraining_and_evaluation_views(browser: BrowserSession, pretrain_run: Path,
                                          eval_run: Path, tmp_path: Path) -> None:  # fmt: skip
    _open(browser, pretrain_run, tmp_path / "p")
    page = browser.page
    page.click(".tab[data-view=pretrain]")
    card = page.locator(".card[data-id=demo_video_refined]")
    frames = len(list((pretrain_run / "keyframes" / "demo_video_refined" / "keyframes").glob("*")))
    assert card.locator("image.thumb").count() == frames
    assert card.locator("table.rounds tr").count() == 1 + 2
    assert "passed" in card.inner_text()
    _open(browser, eval_run / "blocks_01", tmp_path / "e")
    page.click(".tab[data-view=eval]")
    page.click("details.task[data-id=blocks_01] summary")
    # The task's body is drawn when it opens: wait for it rather than read a half-open card.
    task = page.locator("details.task[data-id=blocks_01][open]")
    task.wait_for(timeout=15000)
    task.get_by_text("inapplicable at step 1").first.wait_for(timeout=15000)
    text = page.inner_text("details.task[data-id=blocks_01]")
    assert "inapplicable at step 1" in text and "(clear b3)" in text
    assert "false in the simulated reference-world state" in text
    assert "0.00" in page.inner_text("#per-class")
