"""The classic FOON retrieval, kept as a baseline: breadth first, the first producer of each object."""

from __future__ import annotations

from collections import deque

from foonplan.model import ObjectNode
from foonplan.search.bounds import additive_costs
from foonplan.search.goals import GoalPattern
from foonplan.search.graph import SearchGraph
from foonplan.search.result import Retrieval
from foonplan.search.trees import GoalSearch, executable_order, make_tree, missing_objects


def retrieve_greedy_tree(graph: SearchGraph, goal: GoalPattern | ObjectNode | str) -> Retrieval:
    """The tree the classic FOON search finds: costs play no part.

    Starting from the first matching goal object that can be made, objects are expanded breadth first;
    each one not available is made by the first of its producers (in graph order) that does not need
    the object itself or anything already waiting on it, and all of whose inputs can be made at all.
    There is no backtracking: when the first choices lead nowhere, the baseline reports the goal
    unreachable although another tree may exist. Its cost is reported for comparison with
    :func:`~foonplan.search.retrieve_cheapest_tree`.

    Examples
    --------
    >>> from foonplan.model import Foon, FunctionalUnit, Motion
    >>> from foonplan.search import CostModel, compile_search_graph
    >>> whole, diced = ObjectNode("onion", ("whole",)), ObjectNode("onion", ("diced",))
    >>> chopped = ObjectNode("onion", ("chopped",))
    >>> foon = Foon([FunctionalUnit((whole,), Motion("dice"), (diced,)),
    ...              FunctionalUnit((whole,), Motion("chop"), (chopped,)),
    ...              FunctionalUnit((chopped,), Motion("mince"), (diced,))])
    >>> graph = compile_search_graph(foon, costs=CostModel({"dice": 0.9, "chop": 0.3, "mince": 0.4}))
    >>> result = retrieve_greedy_tree(graph, GoalPattern("onion", states=("diced",)))
    >>> [unit.motion.label for unit in result.tree.units], result.cost
    (['dice'], 0.9)
    """
    search_for = GoalSearch.start(graph, goal, "greedy")
    local = search_for.local
    # Whether an object can be made at all (ignoring cost): the fixpoint of Knuth's pass.
    makeable, _ = additive_costs(local)
    expansions = 0

    for goal_id in search_for.goal_ids:
        if goal_id not in makeable:
            continue
        choice: dict[int, int] = {}
        ancestors: dict[int, set[int]] = {goal_id: set()}
        queue = deque([goal_id])
        failed = False
        while queue:
            obj = queue.popleft()
            if local.available[obj] or obj in choice:
                continue
            expansions += 1
            above = ancestors[obj] | {obj}
            unit = next(
                (
                    u
                    for u in local.producers[obj]
                    if all(i in makeable for i in local.inputs[u]) and not above.intersection(local.inputs[u])
                ),
                None,
            )
            if unit is None:
                failed = True
                break
            choice[obj] = unit
            for i in local.inputs[unit]:
                if not local.available[i] and i not in choice:
                    ancestors.setdefault(i, set()).update(above)
                    queue.append(i)
        chosen = frozenset(choice.values())
        if failed or executable_order(local, chosen) is None:
            continue  # a dead end, or first choices that wait on each other: the baseline fails here
        return search_for.found((make_tree(local, chosen, goal_id),), expansions)
    if any(g in makeable for g in search_for.goal_ids):
        reason = "the first producer of some object leads to a dead end or a cycle (a tree exists: try 'cheapest')"
        return search_for.not_found(reason, expansions)
    missing = missing_objects(local, search_for.goal_ids, makeable)
    return search_for.not_found("no tree makes the goal from the kitchen", expansions, missing)
