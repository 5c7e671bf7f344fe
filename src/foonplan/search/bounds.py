"""Heuristics over the AND/OR graph: Knuth's additive costs and LM-cut landmarks.

Both run on the :class:`~foonplan.search.graph.LocalGraph` of the units relevant to a goal.
:func:`additive_costs` pays a shared sub-tree once per use (an upper bound on a tree's true cost, exact
when nothing is shared); :func:`landmark_cut` gives an admissible lower bound on the true cost. The
exact search in :mod:`foonplan.search.cheapest` uses the first to order and seed, the second to prune.
"""

from __future__ import annotations

import heapq
import itertools
import math

from foonplan.search.graph import LocalGraph

EPS = 1e-9

Landmark = tuple[frozenset[int], float]


def additive_costs(graph: LocalGraph) -> tuple[dict[int, float], dict[int, int]]:
    """Knuth's generalised Dijkstra: per object, the additive cost and its best producer.

    Available objects cost 0. A unit becomes usable once all its inputs are settled, and then offers
    its motion cost plus the sum of its inputs' costs to each of its outputs. Objects that cannot be
    made from the kitchen are absent from the result. Ties go to the unit with the higher preference,
    then to the one found first.

    Available inputs count as settled from the start.
    """
    dist: dict[int, float] = {o: 0.0 for o, free in enumerate(graph.available) if free}
    best: dict[int, int] = {}
    best_rank: dict[int, tuple[float, float]] = {}
    counter = itertools.count()
    heap: list[tuple[float, int, int]] = []
    remaining: dict[int, int] = {}
    settled: set[int] = set(dist)

    def fire(unit: int) -> None:
        offer = graph.unit_cost[unit] + math.fsum(dist[i] for i in graph.inputs[unit])
        rank = (offer, -graph.preference[unit])
        for out in graph.outputs[unit]:
            if out in settled:
                continue
            known = best_rank.get(out)
            if known is None or rank[0] < known[0] - EPS or (abs(rank[0] - known[0]) <= EPS and rank[1] < known[1]):
                dist[out] = offer
                best[out] = unit
                best_rank[out] = rank
                heapq.heappush(heap, (offer, next(counter), out))

    for unit, ins in enumerate(graph.inputs):
        remaining[unit] = sum(1 for i in ins if i not in settled)
        if remaining[unit] == 0:
            fire(unit)
    while heap:
        _, _, obj = heapq.heappop(heap)
        if obj in settled:
            continue
        settled.add(obj)
        for unit in graph.consumers[obj]:
            remaining[unit] -= 1
            if remaining[unit] == 0:
                fire(unit)
    return dist, best


def landmark_cut(graph: LocalGraph, goal: int) -> list[Landmark]:
    """Disjunctive unit landmarks of ``goal`` with costs, by the LM-cut procedure (Helmert & Domshlak).

    Every task tree for ``goal`` contains at least one unit of each landmark, and the landmark costs
    are a cost partitioning: a unit's cost is at least the sum of the costs of the landmarks holding
    it. So for any partial tree, the costs of the landmarks it does not yet hit add up to a lower
    bound on what the rest must cost. Each round cuts the justification graph (each unit hangs on its
    most expensive input under h_max with the residual costs) in front of the goal's zero-cost zone
    and charges the cut its cheapest unit; h_max is then updated incrementally, since residual costs
    only go down.
    """
    residual = dict(enumerate(graph.unit_cost))
    sources = [o for o, free in enumerate(graph.available) if free]
    value: dict[int, float] = {o: 0.0 for o in sources}
    pcf: dict[int, int] = {}  # unit -> its precondition choice: the input with the largest h_max
    offer: dict[int, float] = {}
    heap: list[tuple[float, int]] = []
    settled: set[int] = set(sources)
    remaining: dict[int, int] = {}

    def fire(unit: int, last: int, cost: float) -> None:
        pcf[unit] = last
        offer[unit] = cost + residual[unit]
        for out in graph.outputs[unit]:
            if out not in settled and offer[unit] < value.get(out, math.inf):
                value[out] = offer[unit]
                heapq.heappush(heap, (offer[unit], out))

    # Available inputs are settled at cost 0 from the start (a unit with only those hangs on the first).
    for unit, ins in enumerate(graph.inputs):
        remaining[unit] = sum(1 for i in ins if i not in settled)
        if remaining[unit] == 0:
            fire(unit, ins[0], 0.0)
    while heap:
        cost, obj = heapq.heappop(heap)
        if obj in settled:
            continue
        settled.add(obj)
        for unit in graph.consumers[obj]:
            remaining[unit] -= 1
            if remaining[unit] == 0:
                fire(unit, obj, cost)
    landmarks: list[Landmark] = []
    if goal not in settled:
        return landmarks
    producers_of: dict[int, list[int]] = {}
    consumers_of: dict[int, list[int]] = {}
    for unit, pre in pcf.items():
        consumers_of.setdefault(pre, []).append(unit)  # the justification graph's edges
        for out in graph.outputs[unit]:
            producers_of.setdefault(out, []).append(unit)
    while value[goal] > EPS:
        # The goal zone: objects from which the goal follows through zero-cost justification edges.
        zone = {goal}
        stack = [goal]
        while stack:
            obj = stack.pop()
            for unit in producers_of.get(obj, ()):
                if residual[unit] <= EPS and pcf[unit] not in zone:
                    zone.add(pcf[unit])
                    stack.append(pcf[unit])
        # Objects reachable from the kitchen in the justification graph without entering the zone.
        before = {o for o in sources if o not in zone}
        stack = list(before)
        cut: set[int] = set()
        while stack:
            obj = stack.pop()
            for unit in consumers_of.get(obj, ()):
                if pcf[unit] != obj:
                    continue
                for out in graph.outputs[unit]:
                    if out in zone:
                        cut.add(unit)
                    elif out not in before:
                        before.add(out)
                        stack.append(out)
        if not cut:  # pragma: no cover - cannot happen while the goal has a positive h_max
            break
        charge = min(residual[u] for u in cut)
        landmarks.append((frozenset(cut), charge))
        # Lower the cut's costs and let the smaller h_max values flow downstream.
        heap = []
        for unit in cut:
            residual[unit] -= charge
            offer[unit] -= charge
            for out in graph.outputs[unit]:
                if offer[unit] < value[out] - EPS:
                    value[out] = offer[unit]
                    heap.append((value[out], out))
        heapq.heapify(heap)
        while heap:
            cost, obj = heapq.heappop(heap)
            if cost > value[obj] + EPS:
                continue
            for unit in consumers_of.get(obj, ()):
                if pcf[unit] != obj:
                    continue  # an edge that moved to another input earlier
                top = max(graph.inputs[unit], key=value.__getitem__)
                if top != obj:
                    pcf[unit] = top
                    consumers_of.setdefault(top, []).append(unit)
                lowered = residual[unit] + value[top]
                if lowered < offer[unit] - EPS:
                    offer[unit] = lowered
                    for out in graph.outputs[unit]:
                        if lowered < value[out] - EPS:
                            value[out] = lowered
                            heapq.heappush(heap, (lowered, out))
    return landmarks
