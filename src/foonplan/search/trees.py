"""Turning sets of unit ids into task trees, and explaining unreachable goals."""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from foonplan.errors import SearchError
from foonplan.model import ObjectNode, TaskTree
from foonplan.search.goals import AnyOf, GoalPattern, as_goal, match_goal_objects
from foonplan.search.graph import LocalGraph, SearchGraph
from foonplan.search.result import Retrieval, SearchStats


def goal_objects(graph: SearchGraph, pattern: GoalPattern) -> list[ObjectNode]:
    """The graph objects matching ``pattern`` (graph order); :class:`GoalNotFoundError` when none does."""
    labels = pattern.labels if isinstance(pattern, AnyOf) else (pattern.label,)
    candidates = dict.fromkeys(node for label in labels for node in graph.candidates(label))
    found = [node for node in candidates if pattern.matches(node)]
    return found if found else match_goal_objects(graph.foon.objects(), pattern)  # raises, with hints


@dataclass(frozen=True)
class GoalSearch:
    """Where every retrieval method starts: the goal pattern, the graph objects it matched, and the
    local graph they depend on (with their ids in it). It also turns the method's answer into a
    :class:`Retrieval`, timed from the start."""

    graph: SearchGraph
    method: str
    pattern: GoalPattern
    matched: tuple[ObjectNode, ...]
    local: LocalGraph
    goal_ids: tuple[int, ...]
    started: float = field(default_factory=time.perf_counter)

    @classmethod
    def start(cls, graph: SearchGraph, goal: GoalPattern | ObjectNode | str, method: str) -> GoalSearch:
        """Raises :class:`~foonplan.errors.GoalNotFoundError` when no graph object matches ``goal``."""
        started = time.perf_counter()
        pattern = as_goal(goal, graph.kitchen.normaliser)
        matched = goal_objects(graph, pattern)
        local = graph.local(matched)
        goal_ids = tuple(local.object_ids[node] for node in matched)
        return cls(graph, method, pattern, tuple(matched), local, goal_ids, started)

    def stats(self, expansions: int) -> SearchStats:
        local = self.local
        return SearchStats(len(local.units), len(local.objects), expansions, time.perf_counter() - self.started)

    def found(self, trees: tuple[TaskTree, ...], expansions: int, *, proven_optimal: bool = True) -> Retrieval:
        return Retrieval(
            self.pattern,
            self.method,
            trees,
            self.matched,
            uncosted_motions=self.graph.uncosted_motions(u for tree in trees for u in tree.units),
            proven_optimal=proven_optimal,
            stats=self.stats(expansions),
        )

    def not_found(self, reason: str, expansions: int, missing: tuple[ObjectNode, ...] = ()) -> Retrieval:
        return Retrieval(
            self.pattern, self.method, (), self.matched, missing=missing, reason=reason, stats=self.stats(expansions)
        )


def executable_order(graph: LocalGraph, units: Iterable[int]) -> list[int] | None:
    """The units in an order a robot can follow: repeatedly the first (in graph order) whose inputs are
    all available or made. None when some unit never becomes executable (a cycle, or a missing input).
    """
    pending = set(units)
    waiting = {u: sum(1 for i in graph.inputs[u] if not graph.available[i]) for u in pending}
    watchers: dict[int, list[int]] = {}
    for unit in pending:
        for obj in graph.inputs[unit]:
            if not graph.available[obj]:
                watchers.setdefault(obj, []).append(unit)
    ready = [u for u, n in waiting.items() if n == 0]
    heapq.heapify(ready)
    made: set[int] = set()
    order: list[int] = []
    while ready:
        unit = heapq.heappop(ready)
        order.append(unit)
        for obj in graph.outputs[unit]:
            if obj in made or graph.available[obj]:
                continue
            made.add(obj)
            for later in watchers.get(obj, ()):
                waiting[later] -= 1
                if waiting[later] == 0:
                    heapq.heappush(ready, later)
    return order if len(order) == len(pending) else None


def makes_goal(graph: LocalGraph, units: Iterable[int], goal: int) -> bool:
    """Whether ``units`` alone make ``goal`` from the kitchen (forward chaining, linear in their inputs)."""
    if graph.available[goal]:
        return True
    waiting: dict[int, int] = {}
    watchers: dict[int, list[int]] = {}
    ready: list[int] = []
    for unit in units:
        missing = [i for i in graph.inputs[unit] if not graph.available[i]]
        waiting[unit] = len(missing)
        for obj in missing:
            watchers.setdefault(obj, []).append(unit)
        if not missing:
            ready.append(unit)
    made: set[int] = set()
    while ready:
        for obj in graph.outputs[ready.pop()]:
            if obj in made:
                continue
            if obj == goal:
                return True
            made.add(obj)
            for later in watchers.get(obj, ()):
                waiting[later] -= 1
                if waiting[later] == 0:
                    ready.append(later)
    return False


def _spare_candidates(graph: LocalGraph, units: set[int], goal: int) -> list[int]:
    """Units that might be dropped: each needed output of theirs has another maker in the set."""
    makers: dict[int, int] = {}
    for unit in units:
        for obj in graph.outputs[unit]:
            makers[obj] = makers.get(obj, 0) + 1
    needed = {goal} | {i for unit in units for i in graph.inputs[unit] if not graph.available[i]}
    return [u for u in units if all(makers[o] > 1 for o in graph.outputs[u] if o in needed)]


def is_minimal(graph: LocalGraph, units: frozenset[int], goal: int) -> bool:
    """Whether no unit can be dropped from ``units`` with the goal still made."""
    kept = set(units)
    for unit in _spare_candidates(graph, kept, goal):
        kept.discard(unit)
        if makes_goal(graph, kept, goal):
            return False
        kept.add(unit)
    return True


def minimal_subset(graph: LocalGraph, units: frozenset[int], goal: int) -> frozenset[int]:
    """``units`` without the ones the goal does not need (dearest dropped first): a tree has no spare steps.

    Only a unit whose every needed output has another maker in the set can be spare, so only those
    are tried (usually there are none); dropping one can make others spare, so it repeats.
    """
    kept = set(units)
    while True:
        for unit in sorted(_spare_candidates(graph, kept, goal), key=lambda u: (-graph.unit_cost[u], -u)):
            kept.discard(unit)
            if makes_goal(graph, kept, goal):
                break
            kept.add(unit)
        else:
            return frozenset(kept)


def make_tree(graph: LocalGraph, units: frozenset[int], goal: int) -> TaskTree:
    """The task tree of ``units`` for ``goal``: executable order, goal object, cost of its distinct units."""
    order = executable_order(graph, units)
    if order is None:
        raise SearchError("a retrieved set of units has no executable order")  # the searches never build one
    return TaskTree(
        tuple(graph.units[u] for u in order),
        goal=graph.objects[goal],
        cost=math.fsum(graph.unit_cost[u] for u in units),
    )


def missing_objects(graph: LocalGraph, goals: Sequence[int], makeable: Iterable[int]) -> tuple[ObjectNode, ...]:
    """What an unreachable goal lacks: objects it depends on that are neither available nor made by any
    unit, nearest to the goal first. When every needed object has producers but none of them grounds in
    the kitchen (the producers wait on each other in cycles), the unmade objects farthest from the goal
    are given instead: the ones the rest waits on.
    """
    grounded = set(makeable)
    seen = set(goals)
    queue = list(goals)
    leaves: list[int] = []
    ungrounded: list[int] = []
    for obj in queue:  # breadth first: the queue grows while we walk it
        if obj in grounded:
            continue
        if not graph.producers[obj]:
            leaves.append(obj)
            continue
        ungrounded.append(obj)
        for unit in graph.producers[obj]:
            for needed in graph.inputs[unit]:
                if needed not in seen:
                    seen.add(needed)
                    queue.append(needed)
    return tuple(graph.objects[o] for o in (leaves or ungrounded[::-1][:10]))
