"""unidomain: learn, fuse and plan with unified PDDL domains from robot demonstrations."""

from __future__ import annotations

__all__ = ["__version__"]


def __getattr__(name: str) -> str:
    """`__version__`, read from the installed metadata on first use (it costs an import)."""
    if name != "__version__":
        raise AttributeError(f"module 'unidomain' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        found = version("unidomain")
    except PackageNotFoundError:  # running from a source tree without installation
        found = "0.0.0+local"
    globals()["__version__"] = found
    return found
