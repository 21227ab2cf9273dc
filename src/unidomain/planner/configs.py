"""Named planner search configurations: the registry behind the CLI's `--search` choices."""

from __future__ import annotations

from dataclasses import dataclass

from unidomain.registry import Registry


@dataclass(frozen=True)
class PlannerConfig:
    """A named search configuration: a search string or a backend alias, and its guarantee.

    The backend turns it into its own arguments (Fast Downward: `--search` or `--alias`).
    """

    name: str
    optimal: bool
    search: str | None = None
    alias: str | None = None
    anytime: bool = False
    description: str = ""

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

_ASTAR_LMCUT = "astar-lmcut"
_LAMA_FIRST = "lama-first"  # our name for it and Fast Downward's alias

SEARCHES: Registry[PlannerConfig] = Registry(
    "planner search",
    {
        c.name: c
        for c in [
            PlannerConfig(
                _ASTAR_LMCUT,
                True,
                "astar(lmcut())",
                description="A* with the LM-cut heuristic (optimal; the default)",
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
                _LAMA_FIRST,
                False,
                alias=_LAMA_FIRST,
                description="LAMA, first plan only (satisficing; the satisficing default)",
            ),
            PlannerConfig(
                "lama",
                False,
                alias="seq-sat-lama-2011",
                anytime=True,
                description="LAMA 2011 anytime: improves plans until the time limit",
            ),
        ]
    },
)
"""Search configurations by name: the CLI's `--search` choices and help come from here."""
DEFAULT_OPTIMAL = _ASTAR_LMCUT
DEFAULT_SATISFICING = _LAMA_FIRST


def get_config(name: str) -> PlannerConfig:
    """Look a search configuration up by name, with the valid names in the error."""
    return SEARCHES.lookup(name)


def search_help() -> str:
    """One line per search configuration, for `--help`."""
    return "; ".join(f"{c.name}: {c.description}" for c in SEARCHES.values())
