"""Exact retrieval of the cheapest task trees in an AND/OR graph.

What "cost" means
-----------------
A task tree is a *set* of functional units, each executed once, so its cost is the sum of the costs
of its distinct units. This is what the functions here minimise and report, also when two inputs
share a sub-tree. FOON units often output a container and its contents and the next unit consumes
both; the sub-tree that made them is paid once, not twice.

The textbook recurrence for AND/OR graphs (Knuth's generalisation of Dijkstra: an object costs the
minimum over its producers, a unit its motion cost plus the cost of each input) pays a shared sub-tree
once per *use*. On the universal FOON that overcounts wildly (a tomato soup "costs" 750 where its best
tree costs 16) and its tree is not the cheapest for about half of the dishes, so it is only the start
here (:func:`~foonplan.search.bounds.additive_costs`): it discards producers that can never be grounded
in the kitchen, orders alternatives cheapest first and gives a first tree, whose cost bounds the rest.

The search proper is a depth-first branch and bound over the choice of one producer per needed object
(a tree is such a choice without cycles: refusing any choice that would make an object depend on itself
is how cycles such as pick-and-place back and forth are handled). It prunes with the cost so far plus
an admissible lower bound on the rest: disjoint "one of these producers is needed" sets, and, when a
goal needs more than a few hundred decisions, the LM-cut landmarks of
:func:`~foonplan.search.bounds.landmark_cut`. Every tree it returns is minimal (no unit can be dropped)
and comes with an executable order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from foonplan.errors import SearchError
from foonplan.model import ObjectNode, TaskTree
from foonplan.search.bounds import EPS, Landmark, additive_costs, landmark_cut
from foonplan.search.goals import GoalPattern
from foonplan.search.graph import LocalGraph, SearchGraph
from foonplan.search.result import Retrieval
from foonplan.search.trees import GoalSearch, is_minimal, make_tree, makes_goal, minimal_subset, missing_objects

#: Default cap on branch-and-bound decisions; past it the best trees found are returned, flagged
#: ``proven_optimal=False``.
DEFAULT_MAX_EXPANSIONS = 200_000
#: Decisions tried with the cheap bound alone before the LM-cut landmarks are computed.
QUICK_EXPANSIONS = 100


@dataclass(frozen=True)
class _Solution:
    cost: float
    preference: float
    goal: int
    units: frozenset[int]


class _BranchAndBound:
    """Depth-first branch and bound over one producer per needed object, keeping the k cheapest trees."""

    def __init__(
        self, graph: LocalGraph, dist: dict[int, float], k: int, limit: int, incumbents: list[_Solution]
    ) -> None:
        self.graph = graph
        self.dist = dist
        self.k = k
        self.limit = limit
        self.expansions = 0
        self.exhausted = False
        self.solutions: list[_Solution] = []
        self.seen: set[frozenset[int]] = set()
        self.choice: dict[int, int] = {}  # needed object -> the unit chosen to make it
        self.use_count: dict[int, int] = {}  # chosen unit -> how many objects it was chosen for
        self._offer: dict[int, float] = {}
        self._grounded: dict[int, list[int]] = {}
        self._cheapest: dict[int, float] = {}
        # With preferences (e.g. sample support) a tie on cost can still be won: ties are explored.
        self.uses_preference = any(graph.preference)
        self.landmark_cost: list[float] = []
        self.landmarks_of: dict[int, list[int]] = {}
        self.hits: list[int] = []
        self.unhit_cost = 0.0
        for solution in incumbents:
            self.add_solution(minimal_subset(graph, solution.units, solution.goal), solution.goal)

    # -- bookkeeping ------------------------------------------------------------------------------
    def offer(self, unit: int) -> float:
        """Knuth's additive cost of ``unit`` (infinite when an input can never be made)."""
        value = self._offer.get(unit)
        if value is None:
            ins = self.graph.inputs[unit]
            value = (
                self.graph.unit_cost[unit] + math.fsum(self.dist[i] for i in ins)
                if all(i in self.dist for i in ins)
                else math.inf
            )
            self._offer[unit] = value
        return value

    def producers(self, obj: int) -> list[int]:
        """Producers of ``obj`` that can be grounded in the kitchen."""
        found = self._grounded.get(obj)
        if found is None:
            found = self._grounded[obj] = [u for u in self.graph.producers[obj] if self.offer(u) < math.inf]
            self._cheapest[obj] = min((self.graph.unit_cost[u] for u in found), default=math.inf)
        return found

    def use_landmarks(self, landmarks: list[Landmark]) -> None:
        self.landmark_cost = [cost for _, cost in landmarks]
        self.landmarks_of = {}
        for index, (cut, _) in enumerate(landmarks):
            for unit in cut:
                self.landmarks_of.setdefault(unit, []).append(index)
        self.hits = [0] * len(landmarks)
        for unit in self.use_count:
            self._hit(unit, +1, adjust=False)
        self.unhit_cost = math.fsum(c for c, h in zip(self.landmark_cost, self.hits, strict=True) if not h)

    def _hit(self, unit: int, step: int, *, adjust: bool = True) -> None:
        for index in self.landmarks_of.get(unit, ()):
            before = self.hits[index]
            self.hits[index] += step
            if adjust and (before == 0) != (self.hits[index] == 0):
                self.unhit_cost += -self.landmark_cost[index] if step > 0 else self.landmark_cost[index]

    def add_solution(self, units: frozenset[int], goal: int) -> None:
        """Keep ``units`` if among the k best. A spare unit costs something or nothing: with k = 1 the
        set is kept as found and trimmed at the end (a strictly cheaper trim is met by the search
        itself); with k > 1 a non-minimal set is dropped, since its trim is another tree the search meets.
        """
        if self.k > 1 and not is_minimal(self.graph, units, goal):
            return
        if units in self.seen:
            return
        self.seen.add(units)
        cost = math.fsum(self.graph.unit_cost[u] for u in units)
        preference = math.fsum(self.graph.preference[u] for u in units)
        self.solutions.append(_Solution(cost, preference, goal, units))
        self.solutions.sort(key=lambda s: (s.cost, -s.preference, len(s.units)))
        del self.solutions[self.k :]

    # -- bounds -----------------------------------------------------------------------------------
    def bound(self) -> float:
        """Cost above which partial trees are pruned: the k-th best so far, or infinity."""
        return self.solutions[-1].cost if len(self.solutions) >= self.k else math.inf

    def disjoint_bound(self, open_objects: list[int]) -> float:
        """Sum of the cheapest producers of open objects whose producer sets are disjoint (admissible:
        each needs a different new unit)."""
        candidates = []
        chosen = self.use_count
        for obj in open_objects:
            producers = self.producers(obj)
            if not any(u in chosen for u in producers):  # else a chosen unit makes it for free
                candidates.append((self._cheapest[obj], producers))
        candidates.sort(key=lambda item: -item[0])
        used: set[int] = set()
        total = 0.0
        for cost, producers in candidates:
            if used.isdisjoint(producers):
                used.update(producers)
                total += cost
        return total

    def prunable(self, cost: float, open_objects: list[int]) -> bool:
        bound = self.bound()
        if bound == math.inf:
            return False
        estimate = cost + self.unhit_cost
        if estimate <= bound + EPS:
            estimate = max(estimate, cost + self.disjoint_bound(open_objects))
        if estimate > bound + EPS:
            return True
        # An equal cost is only worth finishing when it could still win the tie on preference.
        return estimate >= bound - EPS and (self.k > 1 or not self.uses_preference)

    # -- search -----------------------------------------------------------------------------------
    def creates_cycle(self, obj: int, unit: int) -> bool:
        """Whether making ``obj`` with ``unit`` would make ``obj`` depend on itself."""
        stack = list(self.graph.inputs[unit])
        seen: set[int] = set()
        while stack:
            current = stack.pop()
            if current == obj:
                return True
            if current not in seen:
                seen.add(current)
                chosen = self.choice.get(current)
                if chosen is not None:
                    stack.extend(self.graph.inputs[chosen])
        return False

    def pick(self, open_objects: list[int]) -> int:
        """Index of the next object to decide: one a chosen unit makes for free, else the most constrained."""
        best_index, best_rank = 0, (2, math.inf, 0)
        for index, obj in enumerate(open_objects):
            producers = self.producers(obj)
            rank = (0 if any(u in self.use_count for u in producers) else 1, len(producers), obj)
            if rank < best_rank:
                best_index, best_rank = index, rank
        return best_index

    def run(self, goal: int, limit: int) -> None:
        """Search trees for ``goal`` until done, or until ``limit`` decisions in all (``exhausted``)."""
        self.exhausted = False
        self.limit = limit
        if self.graph.available[goal]:
            self.add_solution(frozenset(), goal)
        else:
            self.expand([goal], 0.0, goal)

    def expand(self, open_objects: list[int], cost: float, goal: int) -> None:
        if not open_objects:
            self.add_solution(frozenset(self.use_count), goal)
            return
        if self.prunable(cost, open_objects):
            return
        self.expansions += 1
        if self.expansions > self.limit:
            self.exhausted = True
            return
        graph = self.graph
        index = self.pick(open_objects)
        obj = open_objects[index]
        rest = open_objects[:index] + open_objects[index + 1 :]
        alternatives = sorted(
            self.producers(obj),
            key=lambda u: (u not in self.use_count, self.offer(u), -graph.preference[u], graph.positions[u]),
        )
        for unit in alternatives:
            if self.creates_cycle(obj, unit):
                continue
            new = unit not in self.use_count
            self.choice[obj] = unit
            self.use_count[unit] = self.use_count.get(unit, 0) + 1
            needed, added = rest, 0.0
            if new:
                self._hit(unit, +1)
                added = graph.unit_cost[unit]
                pending = set(rest)
                needed = rest + [
                    i
                    for i in graph.inputs[unit]
                    if not graph.available[i] and i not in self.choice and i not in pending
                ]
            self.expand(needed, cost + added, goal)
            self.use_count[unit] -= 1
            if not self.use_count[unit]:
                del self.use_count[unit]
                self._hit(unit, -1)
            del self.choice[obj]
            if self.exhausted:
                return


def _additive_tree(graph: LocalGraph, best: dict[int, int], goal: int) -> frozenset[int]:
    """Knuth's tree for ``goal``: follow each object's best producer (acyclic by construction, since a
    best producer's inputs were settled before the object it makes)."""
    units: set[int] = set()
    stack = [goal]
    seen: set[int] = set()
    while stack:
        obj = stack.pop()
        if graph.available[obj] or obj in seen:
            continue
        seen.add(obj)
        units.add(best[obj])
        stack.extend(graph.inputs[best[obj]])
    return frozenset(units)


def _retrieve(
    graph: SearchGraph,
    goal: GoalPattern | ObjectNode | str,
    k: int,
    max_expansions: int,
    method: str,
    incumbent: TaskTree | None = None,
) -> Retrieval:
    if not isinstance(k, int) or isinstance(k, bool) or k < 1:
        raise SearchError(f"k must be a positive integer, got {k!r}")
    if not isinstance(max_expansions, int) or max_expansions < 1:
        raise SearchError(f"max_expansions must be a positive integer, got {max_expansions!r}")
    search_for = GoalSearch.start(graph, goal, method)
    local = search_for.local
    dist, best = additive_costs(local)
    reachable = sorted((g for g in search_for.goal_ids if g in dist), key=lambda g: (dist[g], g))
    if not reachable:
        missing = missing_objects(local, search_for.goal_ids, dist)
        return search_for.not_found("no tree makes the goal from the kitchen", 0, missing)
    seeds = [_Solution(0.0, 0.0, reachable[0], _additive_tree(local, best, reachable[0]))]
    if incumbent is not None:
        position = {p: i for i, p in enumerate(local.positions)}
        given = [position.get(graph.foon.index_of(u)) if u in graph.foon else None for u in incumbent.units]
        units_given = frozenset(u for u in given if u is not None)
        made = next((g for g in reachable if None not in given and makes_goal(local, units_given, g)), None)
        if made is not None:
            seeds.append(_Solution(0.0, 0.0, made, units_given))
    search = _BranchAndBound(local, dist, k, QUICK_EXPANSIONS, seeds)
    for goal_id in reachable:
        # Easy goals finish before landmarks would pay for themselves; the others go on with them.
        # (Landmarks hold for one goal object only: none are in force while another goal starts.)
        search.use_landmarks([])
        search.run(goal_id, search.expansions + QUICK_EXPANSIONS)
        if search.exhausted:
            search.use_landmarks(landmark_cut(local, goal_id))
            search.run(goal_id, max_expansions)
        if search.exhausted:
            break
    trees = tuple(make_tree(local, minimal_subset(local, s.units, s.goal), s.goal) for s in search.solutions)
    return search_for.found(trees, search.expansions, proven_optimal=not search.exhausted)


def retrieve_cheapest_tree(
    graph: SearchGraph,
    goal: GoalPattern | ObjectNode | str,
    *,
    max_expansions: int = DEFAULT_MAX_EXPANSIONS,
    incumbent: TaskTree | None = None,
) -> Retrieval:
    """The task tree of least total cost (sum over its distinct units) that makes the goal from the kitchen.

    Parameters
    ----------
    graph
        A compiled graph (:func:`~foonplan.search.compile_search_graph`), which fixes the kitchen and
        the robot's costs.
    goal
        A :class:`GoalPattern`, an object or a label. When several objects match, the cheapest tree
        over all of them is returned, and ``Retrieval.matched`` lists them all.
    max_expansions
        Cap on branch-and-bound decisions; when reached, the best tree found is returned with
        ``proven_optimal=False``.
    incumbent
        A known tree for the goal (its units must be units of the graph); the result never costs more
        than it, even when the search stops at ``max_expansions`` (the super-FOON search passes the
        mini-FOON's tree). A tree that does not make the goal here is ignored.

    Returns
    -------
    Retrieval
        ``trees`` holds the one best tree, or nothing and ``missing`` when the goal cannot be made.

    Raises
    ------
    GoalNotFoundError
        When no object of the graph matches ``goal``.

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
    >>> result = retrieve_cheapest_tree(graph, GoalPattern("onion", states=("diced",)))
    >>> [unit.motion.label for unit in result.tree.units], result.cost
    (['chop', 'mince'], 0.7)
    """
    return _retrieve(graph, goal, 1, max_expansions, "cheapest", incumbent)


def retrieve_k_cheapest_trees(
    graph: SearchGraph,
    goal: GoalPattern | ObjectNode | str,
    k: int,
    *,
    max_expansions: int = DEFAULT_MAX_EXPANSIONS,
) -> Retrieval:
    """Up to ``k`` distinct minimal task trees for the goal, cheapest first.

    Trees are distinct as sets of units, and minimal: none contains a unit it could do without. Ties
    keep the order in which the search met them. See :func:`retrieve_cheapest_tree` for the rest.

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
    >>> [tree.cost for tree in retrieve_k_cheapest_trees(graph, GoalPattern("onion", states=("diced",)), 5).trees]
    [0.7, 0.9]
    """
    return _retrieve(graph, goal, k, max_expansions, "k-cheapest")
