"""Headless Chromium for measuring and testing pages: fixed flags, no network, console kept."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

LAUNCH_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
_CANDIDATES = ("chromium", "chromium-browser", "google-chrome")


def find_chromium() -> str | None:
    """The Chromium executable: $UNIDOMAIN_CHROMIUM, else the first on PATH; None if none."""
    given = os.environ.get("UNIDOMAIN_CHROMIUM")
    if given:
        return given if Path(given).is_file() else None
    for name in _CANDIDATES:
        found = shutil.which(name)
        if found:
            return found
    return None


def why_no_browser() -> str | None:
    """Why pages cannot be driven here (a sentence), or None when they can."""
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the 'playwright' Python package is not installed (pip install -e '.[browser]')"
    if find_chromium() is None:
        return "no Chromium executable (apt-get install -y chromium chromium-driver)"
    return None


@dataclass
class BrowserSession:
    """A page with every request outside the allowed URLs blocked and recorded."""

    page: Any
    allowed: set[str] = field(default_factory=set)
    blocked: list[str] = field(default_factory=list)
    console_errors: list[str] = field(default_factory=list)
    page_errors: list[str] = field(default_factory=list)

    def open(
        self, url: str, ready: str = "window.__ready !== undefined", timeout_s: float = 60
    ) -> None:
        """Navigate to `url` (allowed from now on) and wait until `ready` holds."""
        self.allowed.add(url)
        self.page.goto(url)
        self.page.wait_for_function(
            f"({ready}) || window.__error !== undefined", timeout=timeout_s * 1000
        )
        error = self.page.evaluate("window.__error")
        if error:
            raise RuntimeError(f"the page reported an error: {error}")

    def ready_ms(self) -> float:
        """Navigation start to `window.__ready` (ms), as the page measured it."""
        return float(self.page.evaluate("window.__ready"))


@contextmanager
def headless_page(
    width: int = 1280, height: int = 860, chromium: str | None = None
) -> Iterator[BrowserSession]:
    """A fresh profile in a temporary folder, one page; closed (and removed) on exit."""
    from playwright.sync_api import sync_playwright

    executable = chromium or find_chromium()
    if executable is None:
        raise RuntimeError(why_no_browser() or "no Chromium")
    with (
        tempfile.TemporaryDirectory(prefix="unidomain-chromium-") as profile,
        sync_playwright() as pw,
    ):
        context = pw.chromium.launch_persistent_context(
            profile,
            executable_path=executable,
            args=LAUNCH_ARGS,
            viewport={"width": width, "height": height},
            service_workers="block",
        )
        try:
            page = context.pages[0] if context.pages else context.new_page()
            session = BrowserSession(page)

            def route(r: Any) -> None:
                url = r.request.url
                if url in session.allowed:
                    r.continue_()
                else:
                    session.blocked.append(url)
                    r.abort()

            context.route("**/*", route)

            def console(message: Any) -> None:
                if message.type == "error":
                    session.console_errors.append(message.text)

            def page_error(error: Any) -> None:
                session.page_errors.append(str(error))

            page.on("console", console)
            page.on("pageerror", page_error)
            yield session
        finally:
            context.close()
