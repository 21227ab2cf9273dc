"""The external test corpus (../shared/data): where it is, and the one way tests skip without it."""

from __future__ import annotations

from pathlib import Path

import pytest

SHARED_DATA = (Path(__file__).resolve().parents[1] / ".." / "shared" / "data").resolve()
HOW = "external test corpus, not in the repository: place it beside the checkout"


def missing(path: Path = SHARED_DATA) -> str:
    """The skip reason for a missing part of the corpus: `needs ../shared/data/<folder> (...)`."""
    try:
        rel = Path(path).resolve().relative_to(SHARED_DATA).as_posix()
    except ValueError:
        rel = str(path)
    else:
        rel = "../shared/data" + ("" if rel == "." else f"/{rel}")
    return f"needs {rel} ({HOW})"


def require(*paths: Path) -> None:
    """Skip the calling test unless every path exists."""
    for path in paths:
        if not Path(path).exists():
            pytest.skip(missing(path))


def unless_present(*paths: Path) -> pytest.MarkDecorator:
    """A skip mark for tests that need these paths of the corpus."""
    absent = [p for p in paths if not Path(p).exists()]
    return pytest.mark.skipif(bool(absent), reason=missing(absent[0]) if absent else "")
