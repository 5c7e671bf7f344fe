"""What a retrieval returns."""

from __future__ import annotations

from dataclasses import dataclass

from foonplan.errors import SearchError
from foonplan.model import ObjectNode, TaskTree
from foonplan.search.goals import GoalPattern


class GoalUnreachableError(SearchError):
    """The goal exists in the graph but no tree makes it from the kitchen; ``missing`` says what is lacking."""

    def __init__(self, message: str, missing: tuple[ObjectNode, ...]) -> None:
        super().__init__(message)
        self.missing = missing


@dataclass(frozen=True)
class SearchStats:
    relevant_units: int
    relevant_objects: int
    expansions: int
    seconds: float


@dataclass(frozen=True)
class Retrieval:
    """The answer to one retrieval.

    ``trees`` are best first (one for the cheapest and greedy methods, up to k for k-best), each a
    :class:`TaskTree` whose units are in an executable order, whose ``goal`` is the graph object it
    makes, and whose ``cost`` is the sum of its distinct units' costs. ``matched`` lists every graph
    object the goal pattern matched. When the goal cannot be made, ``trees`` is empty and ``missing``
    names what is lacking: objects the goal depends on that are neither available nor made by any
    unit (nearest to the goal first). ``uncosted_motions`` are motions of the returned trees priced by
    the cost model's missing-motion policy. ``proven_optimal`` is False only when the search stopped at
    its expansion limit; the trees are then the best found. ``reason`` says why there is no tree.
    """

    goal: GoalPattern
    method: str
    trees: tuple[TaskTree, ...]
    matched: tuple[ObjectNode, ...]
    missing: tuple[ObjectNode, ...] = ()
    uncosted_motions: tuple[str, ...] = ()
    proven_optimal: bool = True
    stats: SearchStats | None = None
    reason: str = ""

    @property
    def reachable(self) -> bool:
        return bool(self.trees)

    @property
    def tree(self) -> TaskTree:
        """The best tree; raises :class:`GoalUnreachableError` (naming the missing objects) when there is none."""
        if not self.trees:
            shown = "; ".join(str(node) for node in self.missing[:10])
            detail = f"; missing: {shown}" if shown else ""
            raise GoalUnreachableError(f"{self.method} retrieval of {self.goal}: {self.reason}{detail}", self.missing)
        return self.trees[0]

    @property
    def cost(self) -> float:
        cost = self.tree.cost
        assert cost is not None
        return cost
