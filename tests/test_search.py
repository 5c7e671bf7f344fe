"""Retrieval on small hand-built graphs with known answers, and against a brute force on random graphs."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from examples import CUCUMBER_SALAD, SLICED_TOMATO
from foonplan.errors import GoalNotFoundError, SearchError
from foonplan.model import Foon, FunctionalUnit, Motion, ObjectNode
from foonplan.search import (
    METHODS,
    CostModel,
    GoalPattern,
    GoalUnreachableError,
    Kitchen,
    SearchGraph,
    additive_costs,
    compile_search_graph,
    landmark_cut,
    retrieve_cheapest_tree,
    retrieve_greedy_tree,
    retrieve_k_cheapest_trees,
    robot_profile,
)
from search_helpers import brute_force_costs, graph_of, obj, replay


def motions(result_tree: object) -> list[str]:
    return [u.motion.label for u in result_tree.units]  # type: ignore[attr-defined]


# Diced onion: directly (0.9), or chopped then minced (0.3 + 0.4).
ONION_ROWS = [
    ("dice", ["whole"], ["diced"], 0.9),
    ("chop", ["whole"], ["chopped"], 0.3),
    ("mince", ["chopped"], ["diced"], 0.4),
]


def test_cheaper_alternative_wins() -> None:
    graph = graph_of(ONION_ROWS, ["whole"])
    result = retrieve_cheapest_tree(graph, "diced")
    assert motions(result.tree) == ["chop", "mince"] and result.cost == pytest.approx(0.7)
    replay(result.tree, graph)


def test_shared_sub_tree_is_paid_once() -> None:
    # 'pour' outputs the bowl and its contents, 'mix' needs both: Knuth's recurrence pays 'pour' twice.
    graph = graph_of(
        [
            ("pour", ["milk"], ["bowl of milk", "milk in bowl"], 0.5),
            ("mix", ["bowl of milk", "milk in bowl"], ["batter"], 0.2),
            ("buy", ["money"], ["batter"], 1.0),
        ],
        ["milk", "money"],
    )
    local = graph.local([obj("batter")])
    dist, _ = additive_costs(local)
    assert dist[local.object_ids[obj("batter")]] == pytest.approx(1.0)  # 'buy': 1.0 < 0.5 + 0.5 + 0.2
    result = retrieve_cheapest_tree(graph, "batter")
    assert motions(result.tree) == ["pour", "mix"] and result.cost == pytest.approx(0.7)


def test_cycles_are_handled() -> None:
    # Pick-and-place back and forth between board and bowl; only the board side starts available.
    graph = graph_of(
        [
            ("to bowl", ["tomato on board"], ["tomato in bowl"], 0.2),
            ("to board", ["tomato in bowl"], ["tomato on board"], 0.2),
            ("slice", ["tomato on board"], ["sliced tomato"], 0.8),
            ("mash", ["tomato in bowl"], ["mashed tomato"], 0.3),
        ],
        ["tomato on board"],
    )
    assert motions(retrieve_cheapest_tree(graph, "mashed tomato").tree) == ["to bowl", "mash"]
    assert motions(retrieve_cheapest_tree(graph, "sliced tomato").tree) == ["slice"]


def test_a_cycle_that_never_grounds_is_unreachable() -> None:
    graph = graph_of([("a", ["y"], ["x"], 0.1), ("b", ["x"], ["y"], 0.1)], [])
    result = retrieve_cheapest_tree(graph, "x")
    assert not result.reachable and {n.label for n in result.missing} == {"x", "y"}
    with pytest.raises(GoalUnreachableError, match="no tree makes the goal"):
        _ = result.tree


def test_unreachable_goal_names_the_missing_inputs() -> None:
    graph = graph_of(
        [("crack", ["egg"], ["cracked egg"], 0.8), ("whisk", ["cracked egg", "whisk"], ["beaten egg"], 0.3)],
        ["whisk"],
    )
    result = retrieve_cheapest_tree(graph, "beaten egg")
    assert result.trees == () and [n.label for n in result.missing] == ["egg"]
    with pytest.raises(GoalUnreachableError, match="missing: egg") as caught:
        _ = result.tree
    assert caught.value.missing == (obj("egg"),)


def test_ties_are_broken_by_preference_then_graph_order() -> None:
    rows = [("left", ["a"], ["goal"], 0.5), ("right", ["a"], ["goal"], 0.5)]
    assert motions(retrieve_cheapest_tree(graph_of(rows, ["a"]), "goal").tree) == ["left"]
    foon = graph_of(rows, ["a"]).foon
    preferred = compile_search_graph(
        foon,
        Kitchen((obj("a"),), leaves_available=False),
        CostModel({"left": 0.5, "right": 0.5}),
        preference=lambda u: 2.0 if u.motion.label == "right" else 1.0,
    )
    assert motions(retrieve_cheapest_tree(preferred, "goal").tree) == ["right"]


def test_goal_matching_several_objects_takes_the_cheapest() -> None:
    foon = Foon(
        [
            FunctionalUnit((obj("lettuce"),), Motion("toss"), (ObjectNode("salad", ("tossed",), container="bowl"),)),
            FunctionalUnit((obj("lettuce"),), Motion("plate"), (ObjectNode("salad", ("plated",), container="plate"),)),
        ]
    )
    graph = compile_search_graph(foon, costs=CostModel({"toss": 0.6, "plate": 0.2}))
    result = retrieve_cheapest_tree(graph, "Salads")
    assert len(result.matched) == 2 and result.tree.goal == ObjectNode("salad", ("plated",), container="plate")
    in_bowl = retrieve_cheapest_tree(graph, GoalPattern("salad", container="bowl"))
    assert motions(in_bowl.tree) == ["toss"]


def test_unknown_goal_gives_hints() -> None:
    graph = graph_of([("slice", ["tomato"], ["sliced tomato"], 0.5)], ["tomato"])
    with pytest.raises(GoalNotFoundError, match="did you mean 'sliced tomato'"):
        retrieve_cheapest_tree(graph, "sliced tomatto")
    foon = Foon([FunctionalUnit((obj("tomato"),), Motion("slice"), (ObjectNode("tomato", ("sliced",)),))])
    with pytest.raises(GoalNotFoundError, match=r"objects labelled 'tomato': tomato; tomato \(sliced\)"):
        retrieve_cheapest_tree(compile_search_graph(foon), GoalPattern("tomato", states=("diced",)))


def test_goal_already_in_the_kitchen_needs_no_steps() -> None:
    graph = graph_of([("slice", ["bread"], ["toast"], 0.5)], ["bread", "toast"])
    result = retrieve_cheapest_tree(graph, "toast")
    assert result.tree.units == () and result.cost == 0.0


def test_kitchen_rules() -> None:
    foon = Foon(
        [
            FunctionalUnit(
                (ObjectNode("bowl"), ObjectNode("salt")), Motion("pour"), (ObjectNode("bowl", ingredients=("salt",)),)
            ),
        ]
    )
    goal = GoalPattern("bowl", ingredients=("salt",))
    # Default: objects no unit produces are available.
    assert retrieve_cheapest_tree(compile_search_graph(foon), goal).reachable
    # An explicit kitchen without salt: the bowl is a utensil, the salt is missing.
    strict = Kitchen(utensils=frozenset({"bowl"}), leaves_available=False)
    result = retrieve_cheapest_tree(compile_search_graph(foon, strict), goal)
    assert [n.label for n in result.missing] == ["salt"]
    # A kitchen can say a utensil is not there.
    no_bowl = Kitchen(
        (ObjectNode("salt"),),
        utensils=frozenset({"bowl"}),
        missing_utensils=frozenset({"bowl"}),
        leaves_available=False,
    )
    assert [n.label for n in retrieve_cheapest_tree(compile_search_graph(foon, no_bowl), goal).missing] == ["bowl"]


def test_kitchens_goals_and_validation_spell_states_alike() -> None:
    # 'thinly_sliced' in a kitchen file is the 'thinly sliced' of a recipe, as it is for goal patterns.
    kitchen = Kitchen((ObjectNode("Tomatoes", ("Thinly_Sliced",)),), leaves_available=False)
    tomato = ObjectNode("tomato", ("thinly sliced",))
    assert kitchen.has(tomato)
    assert GoalPattern("tomato", states=("thinly_sliced",)).matches(tomato)


def test_missing_motion_policy_is_explicit() -> None:
    foon = Foon([FunctionalUnit((obj("a"),), Motion("juggle"), (obj("b"),))])
    priced = retrieve_cheapest_tree(compile_search_graph(foon, costs=CostModel({}, missing_cost=0.9)), "b")
    assert priced.cost == pytest.approx(0.9) and priced.uncosted_motions == ("juggle",)
    with pytest.raises(SearchError, match="'juggle' has no cost"):
        compile_search_graph(foon, costs=CostModel({}, missing_cost=None))


def test_bad_costs_are_refused() -> None:
    with pytest.raises(SearchError, match=r"must be in \[0, 1\]"):
        CostModel({"pour": 1.5})
    with pytest.raises(SearchError, match="must be a number"):
        CostModel({"pour": "cheap"})  # type: ignore[dict-item]


def test_robot_profiles_price_every_foon_motion_differently() -> None:
    one, two = robot_profile("one-arm"), robot_profile("two-arms")
    assert one.cost("crack") > two.cost("crack") and one.cost("pour") > two.cost("pour")
    with pytest.raises(SearchError, match="unknown robot profile"):
        robot_profile("octopus")


def test_k_cheapest_are_distinct_minimal_and_ordered() -> None:
    graph = graph_of([*ONION_ROWS, ("grate", ["whole"], ["diced"], 0.7)], ["whole"])
    result = retrieve_k_cheapest_trees(graph, "diced", 10)
    assert [t.cost for t in result.trees] == pytest.approx([0.7, 0.7, 0.9])
    assert len({frozenset(t.units) for t in result.trees}) == 3
    for tree in result.trees:
        replay(tree, graph)
    with pytest.raises(SearchError, match="k must be a positive integer"):
        retrieve_k_cheapest_trees(graph, "diced", 0)


def test_greedy_baseline_takes_the_first_producer() -> None:
    greedy = retrieve_greedy_tree(graph_of(ONION_ROWS, ["whole"]), "diced")
    assert motions(greedy.tree) == ["dice"] and greedy.method == "greedy"


def test_greedy_baseline_can_dead_end_where_the_exact_search_does_not() -> None:
    # The first producer of 'sauce' needs 'stock', whose only producer needs 'sauce' back; the greedy
    # baseline does not backtrack to 'blend'.
    rows = [
        ("simmer", ["stock"], ["sauce"], 0.1),
        ("reduce", ["sauce"], ["stock"], 0.1),
        ("blend", ["tomato"], ["sauce"], 0.5),
    ]
    graph = graph_of(rows, ["tomato"])
    assert motions(retrieve_cheapest_tree(graph, "sauce").tree) == ["blend"]
    greedy = retrieve_greedy_tree(graph, "sauce")
    assert not greedy.reachable and greedy.missing == ()
    with pytest.raises(GoalUnreachableError, match="dead end or a cycle"):
        _ = greedy.tree


def test_incumbent_caps_the_result() -> None:
    graph = graph_of([("a", ["x"], ["goal"], 0.4), ("b", ["x"], ["goal"], 0.6)], ["x"])
    known = retrieve_k_cheapest_trees(graph, "goal", 2).trees[1]
    assert known.cost == pytest.approx(0.6)
    result = retrieve_cheapest_tree(graph, "goal", max_expansions=1, incumbent=known)
    assert result.cost <= 0.6


@pytest.mark.parametrize("method", list(METHODS))
def test_every_method_replays_on_the_examples(method: str) -> None:
    for example in (SLICED_TOMATO, CUCUMBER_SALAD):
        graph = compile_search_graph(Foon(example.tree().units))
        result = METHODS[method](graph, example.dish)
        replay(result.tree, graph)
        assert result.method == method


def test_landmarks_bound_the_optimum() -> None:
    graph = graph_of(
        [("a", ["s"], ["x"], 0.3), ("b", ["s"], ["y"], 0.4), ("c", ["x", "y"], ["g"], 0.2), ("d", ["s"], ["g"], 1.0)],
        ["s"],
    )
    local = graph.local([obj("g")])
    bound = math.fsum(cost for _, cost in landmark_cut(local, local.object_ids[obj("g")]))
    assert bound <= retrieve_cheapest_tree(graph, "g").cost + 1e-9


# -- random graphs against a brute force -------------------------------------------------------


RandomCase = tuple[list[tuple[str, list[str], list[str], float]], list[str], str]  # rows, available, goal


@st.composite
def random_graphs(draw: st.DrawFn) -> RandomCase:
    names = [f"o{i}" for i in range(draw(st.integers(3, 7)))]
    rows = []
    for index in range(draw(st.integers(1, 8))):
        inputs = draw(st.lists(st.sampled_from(names), min_size=1, max_size=3, unique=True))
        outputs = draw(st.lists(st.sampled_from(names), min_size=1, max_size=2, unique=True))
        cost = draw(st.sampled_from([0.0, 0.1, 0.2, 0.25, 0.5, 0.7, 1.0]))
        rows.append((f"m{index}", inputs, outputs, cost))
    available = draw(st.lists(st.sampled_from(names), min_size=1, max_size=3, unique=True))
    goal = draw(st.sampled_from(names))
    return rows, available, goal


def graph_and_brute_force(case: RandomCase) -> tuple[SearchGraph, str, list[float]] | None:
    """The random case's graph, goal and every minimal tree cost by brute force; None when the goal is
    no object of the graph."""
    rows, available, goal = case
    graph = graph_of(rows, available)
    if not graph.candidates(goal):
        return None
    return graph, goal, brute_force_costs(graph, goal)


@settings(max_examples=400, deadline=None)
@given(random_graphs())
def test_cheapest_equals_brute_force_and_replays(case: RandomCase) -> None:
    known = graph_and_brute_force(case)
    if known is None:
        return
    graph, goal, expected = known
    result = retrieve_cheapest_tree(graph, goal)
    if not expected:
        assert not result.reachable and result.missing
        return
    assert result.proven_optimal
    assert result.cost == pytest.approx(expected[0], abs=1e-9)
    replay(result.tree, graph)
    greedy = retrieve_greedy_tree(graph, goal)
    if greedy.reachable:
        replay(greedy.tree, graph)
        assert greedy.cost >= result.cost - 1e-9


@settings(max_examples=200, deadline=None)
@given(random_graphs(), st.integers(1, 6))
def test_k_cheapest_equal_brute_force(case: RandomCase, k: int) -> None:
    known = graph_and_brute_force(case)
    if known is None:
        return
    graph, goal, expected = known
    result = retrieve_k_cheapest_trees(graph, goal, k)
    assert [t.cost for t in result.trees] == pytest.approx(expected[:k], abs=1e-9)
    assert len({frozenset(t.units) for t in result.trees}) == len(result.trees)
    for tree in result.trees:
        replay(tree, graph)


@settings(max_examples=300, deadline=None)
@given(random_graphs())
def test_landmarks_are_admissible_and_the_search_with_them_is_exact(case: RandomCase) -> None:
    import foonplan.search.cheapest as cheapest

    known = graph_and_brute_force(case)
    if known is None or not known[2]:
        return
    graph, goal, expected = known
    local = graph.local([obj(goal)])
    assert math.fsum(c for _, c in landmark_cut(local, local.object_ids[obj(goal)])) <= expected[0] + 1e-9
    quick = cheapest.QUICK_EXPANSIONS
    cheapest.QUICK_EXPANSIONS = 0  # landmarks from the first decision on
    try:
        result = retrieve_cheapest_tree(graph, goal)
    finally:
        cheapest.QUICK_EXPANSIONS = quick
    assert result.cost == pytest.approx(expected[0], abs=1e-9)
    replay(result.tree, graph)
