"""Named planner configurations: the registry behind the CLI's `--config` choices."""

from __future__ import annotations

from dataclasses import dataclass

from unidomain.errors import InputError


@dataclass(frozen=True)
class PlannerConfig:
    """A Fast Downward configuration: an alias or a search string, and what it guarantees."""

    name: str
    optimal: bool
    search: str | None = None
    alias: str | None = None
    anytime: bool = False
    description: str = ""

    def driver_args(self) -> tuple[list[str], list[str]]:
        """(options before the PDDL files, options after them)."""
        if self.alias:
            return ["--alias", self.alias], []
        assert self.search is not None
        return [], ["--search", self.search]

    @property
    def label(self) -> str:
        """The search as shown in results."""
        return self.search or f"alias:{self.alias}"


_MS = (
    "astar(merge_and_shrink("
    "shrink_strategy=shrink_bisimulation(greedy=false),"
    "merge_strategy=merge_sccs(order_of_sccs=topological,"
    "merge_selector=score_based_filtering(scoring_functions=[goal_relevance(),dfp(),"
    "total_order()])),"
    "label_reduction=exact(before_shrinking=true,before_merging=false),"
    "max_states=50k,threshold_before_merge=1))"
)

CONFIGS: dict[str, PlannerConfig] = {
    c.name: c
    for c in [
        PlannerConfig(
            "astar-lmcut",
            True,
            "astar(lmcut())",
            description="A* with the LM-cut heuristic (optimal; default)",
        ),
        PlannerConfig(
            "astar-ms", True, _MS, description="A* with a merge-and-shrink heuristic (optimal)"
        ),
        PlannerConfig(
            "astar-blind",
            True,
            "astar(blind())",
            description="A* without a heuristic (optimal; small tasks)",
        ),
        PlannerConfig(
            "lama-first",
            False,
            alias="lama-first",
            description="LAMA, first plan only (satisficing; default satisficing)",
        ),
        PlannerConfig(
            "lama",
            False,
            alias="seq-sat-lama-2011",
            anytime=True,
            description="LAMA 2011 anytime: improves plans until the time limit",
        ),
    ]
}
DEFAULT_OPTIMAL = "astar-lmcut"
DEFAULT_SATISFICING = "lama-first"


def get_config(name: str) -> PlannerConfig:
    """Look a configuration up by name, with the valid names in the error."""
    try:
        return CONFIGS[name]
    except KeyError:
        raise InputError(
            f"unknown planner configuration '{name}'; choose one of: {', '.join(CONFIGS)}"
        ) from None
