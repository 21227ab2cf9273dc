"""`unidomain explore`: one self-contained offline HTML page for any stage's output folder.

Graph library: graphology (vendored, MIT) holds the graph; a plain 2D canvas draws it from
positions computed in Python. Measured in headless Chromium on 6,000 nodes / 16,000 edges
(`benchmarks/explore_libraries.py`), cytoscape.js, sigma.js (software WebGL without a GPU)
and vis-network took seconds to first frame, where a canvas pass over preset positions takes
tens of milliseconds; see docs/explore.md for the numbers.
"""

from __future__ import annotations

import html
import json
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from unidomain.errors import InputError
from unidomain.files import atomic_write_text

PAGE_NAME = "index.html"
MAX_PAGE_BYTES = 10 * 1024 * 1024
_SOURCE_MAP = re.compile(r"^//# sourceMappingURL=.*$", re.MULTILINE)


def _asset(*parts: str) -> str:
    return resources.files("unidomain.viz").joinpath(*parts).read_text(encoding="utf-8")


def _script_json(value: Any) -> str:
    """JSON safe inside a <script> element (no `</` can close it early)."""
    text = json.dumps(value, separators=(",", ":"), sort_keys=True, ensure_ascii=False)
    return text.replace("</", "<\\/").replace("<!--", "<\\!--")


def render_page(data: dict[str, Any]) -> str:
    """The whole page: data, vendored graphology, the explorer's script and style, inline."""
    details = data.get("graph", {}).pop("details", []) if "graph" in data else []
    library = _SOURCE_MAP.sub("", _asset("vendor", "graphology.umd.min.js"))
    title = html.escape(f"{data.get('title', 'unidomain')} — unidomain explore")
    page = (
        "<!doctype html>\n<html lang='en'><head><meta charset='utf-8'>"
        "<meta http-equiv='Content-Security-Policy' content=\"default-src 'none'; "
        "script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:\">"
        f"<title>{title}</title><style>{_asset('static', 'explorer.css')}</style></head><body>"
        "<header><h1 id='title'></h1><nav id='tabs'></nav></header><main id='views'></main>"
        f"<script type='application/json' id='ud-data'>{_script_json(data)}</script>"
        f"<script type='application/json' id='ud-details'>{_script_json(details)}</script>"
        f"<script>/* graphology (MIT), see vendor/graphology.LICENSE.txt */\n{library}</script>"
        f"<script>{_asset('static', 'explorer.js')}</script></body></html>\n"
    )
    if "graph" in data:
        data["graph"]["details"] = details
    return page


@dataclass
class ExploreResult:
    """What `build_site` wrote."""

    kind: str
    page: Path
    bytes: int
    pngs: list[Path]
    stats: dict[str, Any]


def build_site(source: Path, out: Path, png_dir: Path | None = None) -> ExploreResult:
    """Write `out/index.html` for the folder `source` (and PNG figures into `png_dir`)."""
    from unidomain.viz.explore_data import collect

    _check_output(source, out)
    if png_dir is not None:
        _check_output(source, png_dir)
    data = collect(source)
    page = render_page(data)
    size = len(page.encode("utf-8"))
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / PAGE_NAME, page)
    pngs: list[Path] = []
    if png_dir is not None:
        from unidomain.viz.plots import write_plots

        pngs = write_plots(source, data, png_dir)
    stats = dict(data.get("graph", {}).get("stats", {}))
    return ExploreResult(data["kind"], out / PAGE_NAME, size, pngs, stats)


def _check_output(source: Path, out: Path) -> None:
    """An output folder must not be, contain or lie inside the input folder."""
    src, dst = source.resolve(), out.resolve()
    if src == dst or src in dst.parents or dst in src.parents:
        raise InputError(
            f"{out}: the output folder is, contains or lies inside the input {source}; "
            "choose another folder"
        )
