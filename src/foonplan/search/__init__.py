"""Task-tree retrieval: goals, kitchens, robot costs, and exact, greedy and k-best search.

Search, task representation and costs are kept apart: :mod:`~foonplan.search.graph` compiles a
:class:`~foonplan.model.Foon` with a :class:`Kitchen` and a :class:`CostModel` into a
:class:`SearchGraph`; the algorithms in :mod:`~foonplan.search.cheapest` and
:mod:`~foonplan.search.greedy` work on that. :data:`METHODS` names them for the CLI and the tests.
"""

from collections.abc import Callable

from foonplan.model import ObjectNode
from foonplan.search.bounds import additive_costs, landmark_cut
from foonplan.search.cheapest import DEFAULT_MAX_EXPANSIONS, retrieve_cheapest_tree, retrieve_k_cheapest_trees
from foonplan.search.costs import (
    ROBOT_PROFILES,
    CostLookup,
    CostModel,
    cost_model_from_data,
    load_cost_model,
    motion_classes,
    robot_profile,
    uniform_costs,
)
from foonplan.search.goals import AnyOf, GoalPattern, match_goal_objects
from foonplan.search.graph import LocalGraph, SearchGraph, compile_search_graph, first_unexecutable_step
from foonplan.search.greedy import retrieve_greedy_tree
from foonplan.search.kitchen import Kitchen, kitchen_from_data, load_kitchen, recipe_kitchen, starting_objects
from foonplan.search.result import GoalUnreachableError, Retrieval, SearchStats

#: Retrieval methods by name: each takes a compiled graph and a goal and returns a Retrieval.
METHODS: dict[str, Callable[[SearchGraph, GoalPattern | ObjectNode | str], Retrieval]] = {
    "cheapest": retrieve_cheapest_tree,
    "greedy": retrieve_greedy_tree,
}

__all__ = [
    "DEFAULT_MAX_EXPANSIONS",
    "METHODS",
    "ROBOT_PROFILES",
    "AnyOf",
    "CostLookup",
    "CostModel",
    "GoalPattern",
    "GoalUnreachableError",
    "Kitchen",
    "LocalGraph",
    "Retrieval",
    "SearchGraph",
    "SearchStats",
    "additive_costs",
    "compile_search_graph",
    "cost_model_from_data",
    "first_unexecutable_step",
    "kitchen_from_data",
    "landmark_cut",
    "load_cost_model",
    "load_kitchen",
    "match_goal_objects",
    "motion_classes",
    "recipe_kitchen",
    "retrieve_cheapest_tree",
    "retrieve_greedy_tree",
    "retrieve_k_cheapest_trees",
    "robot_profile",
    "starting_objects",
    "uniform_costs",
]
