"""One-to-one matching: candidates decided best first, each name merged at most once, then named."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Generic, TypeVar

from unidomain.fusion.judges import Decision
from unidomain.fusion.predicates import Candidate
from unidomain.pddl.model import Operator
from unidomain.pddl.names import unique_names


@dataclass(frozen=True)
class Match:
    """A candidate pair the judge merged: left name, right name and the decision."""

    left: str
    right: str
    decision: Decision


@dataclass(frozen=True)
class OperatorMatch(Match):
    """A merged operator pair, with the right operator aligned to the left one."""

    aligned: Operator
    mapping: dict[str, str]  # right parameter -> merged parameter (for the right skill)


MatchT = TypeVar("MatchT", bound=Match)


@dataclass
class Matching(Generic[MatchT]):
    """The one-to-one merges of a step and the final name of every item of both sides."""

    matches: list[MatchT]
    final: dict[str, str]  # "m:<left>", "l:<name>", "r:<name>" -> final name

    def kept(self, side: str, names: Iterable[str]) -> Iterator[tuple[str, str]]:
        """(name, final name) of each unmerged item of one side ("l" or "r"), sorted by name."""
        for n in sorted(names):
            key = f"{side}:{n}"
            if key in self.final:
                yield n, self.final[key]


def match(
    candidates: list[Candidate],
    decide: Callable[[Candidate], MatchT | None],
    left_names: list[str],
    right_names: list[str],
) -> Matching[MatchT]:
    """Decide candidates best first, each name merged at most once; then name every item."""
    matches: list[MatchT] = []
    taken_l: set[str] = set()
    taken_r: set[str] = set()
    for c in candidates:
        if c.left in taken_l or c.right in taken_r:
            continue
        m = decide(c)
        if m is not None:
            taken_l.add(c.left)
            taken_r.add(c.right)
            matches.append(m)
    return named(matches, left_names, right_names)


def named(matches: list[MatchT], left_names: list[str], right_names: list[str]) -> Matching[MatchT]:
    """Final names for the merged pairs and for every unmerged item of both sides."""
    taken_l = {m.left for m in matches}
    taken_r = {m.right for m in matches}
    wanted: list[tuple[str, str]] = []
    for m in sorted(matches, key=lambda x: (x.decision.name or x.left, x.left, x.right)):
        wanted.append((f"m:{m.left}", m.decision.name or m.left))
    wanted += [(f"l:{n}", n) for n in left_names if n not in taken_l]
    wanted += [(f"r:{n}", n) for n in right_names if n not in taken_r]
    return Matching(matches, unique_names(wanted))
