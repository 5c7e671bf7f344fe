"""Helpers for search tests: tiny graphs by name, a step-by-step replay, and a brute-force optimum."""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence

from foonplan.model import Foon, FunctionalUnit, Motion, ObjectNode, TaskTree
from foonplan.search import CostModel, Kitchen, LocalGraph, SearchGraph, compile_search_graph


def obj(name: str) -> ObjectNode:
    return ObjectNode(name)


def unit(motion: str, inputs: Sequence[str], outputs: Sequence[str]) -> FunctionalUnit:
    return FunctionalUnit(tuple(obj(i) for i in inputs), Motion(motion), tuple(obj(o) for o in outputs))


def graph_of(
    units: Iterable[tuple[str, Sequence[str], Sequence[str], float]],
    available: Iterable[str],
    *,
    leaves: bool = False,
) -> SearchGraph:
    """A compiled graph from (motion, inputs, outputs, cost) rows; motions must be distinct."""
    rows = list(units)
    foon = Foon(unit(m, i, o) for m, i, o, _ in rows)
    kitchen = Kitchen(tuple(obj(a) for a in available), leaves_available=leaves)
    return compile_search_graph(foon, kitchen, CostModel({m: c for m, _, _, c in rows}, missing_cost=None))


def replay(tree: TaskTree, graph: SearchGraph) -> None:
    """Execute ``tree`` step by step from the kitchen: every input must be there when its step starts,
    and the last step must leave the goal."""
    have: set[ObjectNode] = set()
    for step, u in enumerate(tree.units):
        for node in u.inputs:
            assert node in have or graph.is_available(node), f"step {step} ({u}) lacks {node}"
        have.update(u.outputs)
    assert tree.goal is not None
    assert tree.goal in have or graph.is_available(tree.goal), "the tree does not make its goal"
    assert tree.cost is not None
    assert math.isclose(tree.cost, math.fsum(graph.unit_cost(u) for u in set(tree.units)))


def _reaches(graph: LocalGraph, units: set[int], goals: set[int]) -> bool:
    made = {i for i, a in enumerate(graph.available) if a}
    if made & goals:
        return True
    changed = True
    while changed:
        changed = False
        for u in units:
            if all(i in made for i in graph.inputs[u]) and not set(graph.outputs[u]) <= made:
                made.update(graph.outputs[u])
                changed = True
    return bool(made & goals)


def brute_force_costs(search: SearchGraph, goal: str) -> list[float]:
    """Costs of every minimal set of units that makes ``goal``, cheapest first (exponential: tiny graphs).

    Works on every unit of the graph, relevant or not, so it also checks the relevance cut-off."""
    graph = LocalGraph()
    for position, u in enumerate(search.foon):
        ins = tuple(graph.object_id(n, search.is_available(n)) for n in u.inputs)
        outs = tuple(graph.object_id(n, search.is_available(n)) for n in u.outputs)
        graph.units.append(u)
        graph.positions.append(position)
        graph.inputs.append(ins)
        graph.outputs.append(outs)
        graph.unit_cost.append(search.unit_cost(u))
    goals = {graph.object_ids[obj(goal)]}
    n = len(graph.units)
    working = [
        set(s) for r in range(n + 1) for s in itertools.combinations(range(n), r) if _reaches(graph, set(s), goals)
    ]
    minimal = [s for s in working if not any(_reaches(graph, s - {u}, goals) for u in s)]
    return sorted(math.fsum(graph.unit_cost[u] for u in s) for s in minimal)
