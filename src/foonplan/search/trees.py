"""Turning sets of unit ids into task trees, and explaining unreachable goals."""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterable

from foonplan.errors import SearchError
from foonplan.model import ObjectNode, TaskTree
from foonplan.search.goals import AnyOf, GoalPattern, match_goal_objects
from foonplan.search.graph import LocalGraph, SearchGraph


def goal_objects(graph: SearchGraph, pattern: GoalPattern) -> list[ObjectNode]:
    """The graph objects matching ``pattern`` (graph order); :class:`GoalNotFoundError` when none does."""
    labels = pattern.labels if isinstance(pattern, AnyOf) else (pattern.label,)
    candidates = dict.fromkeys(node for label in labels for node in graph.candidates(label))
    found = [node for node in candidates if pattern.matches(node)]
    return found if found else match_goal_objects(graph.foon.objects(), pattern)  # raises, with hints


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


def missing_objects(graph: LocalGraph, goals: list[int], makeable: Iterable[int]) -> tuple[ObjectNode, ...]:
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
