"""Explorer page of a paper-size unified domain: time to interactive in headless Chromium.

Generates the paper-size domain (benchmarks/paper_domain.py: 3,137 operators, 2,875
predicates, 16,481 causal edges), writes its page with `unidomain explore`, opens it in
headless Chromium with the network blocked, and prints, per load, navigation start to
`window.__ready` (set after the graph's first frame and one more animation frame), the
phases inside the page, and the time of a first search + click. Side by side: the shipped
meta-domain's page, the smallest the explorer writes, as the floor of page and browser cost.

    python benchmarks/explore_load.py [--runs 5] [--keep DIR]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import paper_domain
from unidomain.viz.browser import headless_page, why_no_browser
from unidomain.viz.explore import build_site

ROOT = Path(__file__).resolve().parents[1]
TARGET_MS = 2000
LIMIT_BYTES = 10 * 1024 * 1024

_PHASES = """() => {
  const m = (n) => performance.getEntriesByName(n)[0]?.startTime;
  return {start: m('ud-start'), parsed: m('ud-parsed'), model: m('ud-model'),
          painted: m('ud-painted'), ready: window.__ready};
}"""


def _interact(page: object, name: str) -> float:
    """A search, then a click on the first result until the details show its PDDL (ms)."""
    t = time.perf_counter()
    page.fill("#search", name)  # type: ignore[attr-defined]
    page.click("#search-results li[data-id]")  # type: ignore[attr-defined]
    page.wait_for_selector("#details-pddl")  # type: ignore[attr-defined]
    return (time.perf_counter() - t) * 1000


def main() -> int:
    """Measure both pages `--runs` times; print medians; exit 1 when over the target."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--keep", type=Path, help="Keep the pages (and a screenshot) here.")
    args = parser.parse_args()
    reason = why_no_browser()
    if reason:
        print(f"cannot measure: {reason}")
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        work = args.keep or Path(tmp)
        domain = paper_domain.write(Path(tmp) / "paper_size")
        t = time.perf_counter()
        paper = build_site(domain, work / "paper")
        build_s = time.perf_counter() - t
        small = build_site(ROOT / "data" / "meta", work / "meta")
        run = Path(tmp) / "demo_run"
        subprocess.run(
            [sys.executable, "-m", "unidomain", "demo", "-o", str(run)],
            check=True,
            capture_output=True,
        )
        demo = build_site(run, work / "demo")
        pages = {
            "paper-size": (paper, "pick_up_"),
            "data/meta": (small, "pick_up"),
            "demo run": (demo, "pick_up"),
        }
        rows = {}
        with headless_page() as session:
            for label, (site, query) in pages.items():
                url = site.page.resolve().as_uri()
                runs = []
                for _ in range(args.runs):
                    session.open(url, timeout_s=120)
                    phases = session.page.evaluate(_PHASES)
                    phases["click"] = _interact(session.page, query)
                    runs.append(phases)
                if args.keep:
                    session.page.screenshot(path=str(work / f"{label.replace('/', '_')}.png"))
                rows[label] = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
                rows[label]["mb"] = site.bytes / 1e6
            assert not session.blocked, session.blocked
            errors = session.console_errors + session.page_errors
    print(
        f"paper-size page: {paper.stats['operators']} operators, {paper.stats['predicates']} "
        f"predicates, {paper.stats['causal_edges']} causal edges; written in {build_s:.1f} s"
    )
    print(f"median of {args.runs} loads in headless Chromium (ms from navigation start)")
    print(
        f"{'page':<11} {'MB':>5} {'script':>7} {'parsed':>7} {'model':>6} {'painted':>8} "
        f"{'ready':>6} {'search+click':>13}"
    )
    for label, r in rows.items():
        print(
            f"{label:<11} {r['mb']:>5.2f} {r['start']:>7.0f} {r['parsed']:>7.0f} "
            f"{r['model']:>6.0f} {r['painted']:>8.0f} {r['ready']:>6.0f} {r['click']:>13.0f}"
        )
    ratio = rows["paper-size"]["ready"] / rows["data/meta"]["ready"]
    print(f"ready: paper-size / data/meta = {ratio:.2f}x; target < {TARGET_MS} ms, page < 10 MB")
    if errors:
        print("console errors:", errors)
    ok = rows["paper-size"]["ready"] < TARGET_MS and paper.bytes < LIMIT_BYTES and not errors
    print("target met" if ok else "target NOT met")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
