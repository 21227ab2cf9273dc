"""unidomain: learn, fuse and plan with unified PDDL domains from robot demonstrations."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("unidomain")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+local"

__all__ = ["__version__"]
