"""Registry[T]: lookup by name with the choices in the error, CLI help, registration order."""

from __future__ import annotations

import pytest

from unidomain.errors import ConfigError, InputError
from unidomain.registry import Registry


def _fast() -> str:
    """the quick one.

    More text that the help leaves out.
    """
    return "fast"


class _Slow:
    description = "the careful one"


def test_lookup_help_and_order() -> None:
    reg: Registry[object] = Registry("widget", {"fast": _fast})
    reg.register("slow", _Slow)
    assert reg.names() == ["fast", "slow"] and list(reg) == ["fast", "slow"]
    assert reg.lookup("fast") is _fast and "slow" in reg and len(reg) == 2
    assert reg.help("Widgets:") == "Widgets: fast (the quick one); slow (the careful one)."
    msg = r"^--w: unknown widget 'x' \(choose one of: fast, slow\)$"
    with pytest.raises(InputError, match=msg):
        reg.lookup("x", "--w")
    with pytest.raises(ValueError, match="registered already"):
        reg.register("fast", _fast)


def test_error_type_per_registry() -> None:
    reg: Registry[int] = Registry("backend", {"a": 1}, error=ConfigError)
    with pytest.raises(ConfigError, match="unknown backend 'b'"):
        reg.lookup("b")


def test_the_registries_are_registries() -> None:
    from unidomain.bench.methods import METHODS
    from unidomain.bench.protocol import GROUNDINGS
    from unidomain.fusion.judges import JUDGES
    from unidomain.fusion.run import ANNOTATORS, MODES
    from unidomain.llm.backend import BACKENDS
    from unidomain.planner import PLANNERS, SEARCHES

    for reg in (METHODS, GROUNDINGS, JUDGES, ANNOTATORS, MODES, BACKENDS, PLANNERS, SEARCHES):
        assert isinstance(reg, Registry) and reg.names()
    assert GROUNDINGS.names() == ["oracle", "llm"]
    assert JUDGES.names() == ["structural", "llm", "llm-only"]
