"""Doctor section for the planner: is Fast Downward installed and runnable."""

from __future__ import annotations

from typing import Any

from unidomain.doctor import add_section


def _planner(_ping: bool) -> dict[str, Any]:
    from unidomain.errors import PlannerError
    from unidomain.planner.configs import SEARCHES
    from unidomain.planner.fast_downward import driver_path, planner_version

    try:
        path = driver_path()
    except PlannerError as exc:
        return {"ok": False, "error": str(exc)}
    out: dict[str, Any] = {
        "ok": True,
        "fast_downward": planner_version(),
        "driver": str(path),
        "searches": ", ".join(SEARCHES),
    }
    return out


add_section("planner", _planner)
