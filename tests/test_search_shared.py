"""Retrieval on the universal FOON: every dish of the 111 recipes, replayed step by step."""

from __future__ import annotations

import pytest

from foonplan.kb import KnowledgeBase, load_knowledge_base
from foonplan.kb.layout import DataLayout
from foonplan.search import (
    CostModel,
    SearchGraph,
    compile_search_graph,
    load_cost_model,
    recipe_kitchen,
    retrieve_cheapest_tree,
    retrieve_greedy_tree,
    retrieve_k_cheapest_trees,
    robot_profile,
)
from search_helpers import replay


@pytest.fixture(scope="module")
def kb(shared_data: DataLayout) -> KnowledgeBase:
    return load_knowledge_base(shared_data.root)


@pytest.fixture(scope="module")
def universal(kb: KnowledgeBase) -> SearchGraph:
    kitchen = recipe_kitchen(kb.recipes.values(), kb.utensils)
    return compile_search_graph(kb.foon, kitchen, CostModel(kb.motion_costs, name="motion_cost.json"))


def test_every_dish_is_retrieved_and_replays(kb: KnowledgeBase, universal: SearchGraph) -> None:
    cheaper_than_recipe = 0
    for name, dish in kb.dish_goals().items():
        result = retrieve_cheapest_tree(universal, dish)
        assert result.reachable and result.proven_optimal, name
        replay(result.tree, universal)
        # The recipe's own tree is one candidate: the optimum never costs more than it.
        own = sum(universal.unit_cost(u) for u in set(kb.recipes[name].units))
        assert result.cost <= own + 1e-9, name
        cheaper_than_recipe += result.cost < own - 1e-9
    assert cheaper_than_recipe > 50  # merging 111 recipes finds cheaper ways for most dishes


def test_greedy_is_never_cheaper(kb: KnowledgeBase, universal: SearchGraph) -> None:
    for name, dish in list(kb.dish_goals().items())[::7]:
        greedy = retrieve_greedy_tree(universal, dish)
        if greedy.reachable:
            replay(greedy.tree, universal)
            assert greedy.cost >= retrieve_cheapest_tree(universal, dish).cost - 1e-9, name


def test_k_cheapest_on_a_real_dish(kb: KnowledgeBase, universal: SearchGraph) -> None:
    result = retrieve_k_cheapest_trees(universal, kb.dish_goals()["0023-garlic_rice"], 5)
    costs = [t.cost for t in result.trees]
    assert len(costs) == 5 and costs == sorted(costs)
    for tree in result.trees:
        replay(tree, universal)


def test_cost_files_and_profiles_cover_the_foon_motions(kb: KnowledgeBase, shared_data: DataLayout) -> None:
    table = load_cost_model(shared_data.motion_costs)
    assert table.cost("pick-and-place") == 0.2
    uncovered_by_table = {m for m in kb.foon.motions() if table.lookup(m).entry is None}
    assert uncovered_by_table == set()  # 'pour*' and friends find 'pour' through the lookup key
    for name in ("one-arm", "two-arms", "appliance-cell"):
        profile = robot_profile(name)
        assert {m for m in kb.foon.motions() if profile.lookup(m).entry is None} == set(), name


def test_a_robot_profile_changes_the_tree(kb: KnowledgeBase) -> None:
    kitchen = recipe_kitchen(kb.recipes.values(), kb.utensils)
    dish = kb.dish_goals()["0006-blood_orange_salad"]
    one = retrieve_cheapest_tree(compile_search_graph(kb.foon, kitchen, robot_profile("one-arm")), dish)
    two = retrieve_cheapest_tree(compile_search_graph(kb.foon, kitchen, robot_profile("two-arms")), dish)
    assert one.cost > two.cost
