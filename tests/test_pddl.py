"""PDDL compilation, planner checks, the tree's own order, and names."""

from __future__ import annotations

from pathlib import Path

import pytest

from examples import CUCUMBER_SALAD, SLICED_TOMATO
from foonplan.errors import PlanningError
from foonplan.model import FunctionalUnit, Motion, ObjectNode, TaskTree
from foonplan.pddl import (
    NameMap,
    available_planners,
    check_order,
    compile_object_level,
    compile_primitive_level,
    read_pddl,
    sanitise,
    solve,
    write_pddl,
)

UTENSILS = {"knife", "bowl", "cutting board", "spoon", "bottle"}


@pytest.mark.parametrize(
    ("text", "name"),
    [
        ("cutting board", "cutting_board"),
        ("pick-and-place", "pick_and_place"),
        ("not", "not_"),
        ("either", "either_"),
        ("2 eggs", "n2_eggs"),
        ("  Olive   Oil ", "olive_oil"),
        ("(½) cup", "cup"),
        ("", "x"),
    ],
)
def test_sanitise(text: str, name: str) -> None:
    assert sanitise(text) == name


def test_names_stay_distinct_and_map_back() -> None:
    names = NameMap()
    assert [names("bowl"), names("Bowl!"), names("bowl")] == ["bowl", "bowl_2", "bowl"]
    assert names.original("bowl_2") == "Bowl!"


def test_planners_are_installed() -> None:
    assert available_planners()[0] == "fast-downward"


def test_object_level_plan_reads_as_units() -> None:
    tree = CUCUMBER_SALAD.tree()
    task = compile_object_level(tree)
    check = solve(task)
    assert check.solved and check.planner == "fast-downward"
    assert [step.unit for step in check.steps] == [0, 1, 2, 3]
    assert check.unreachable == ()
    assert check_order(task).valid


def test_an_essential_unit_removed_gives_no_plan() -> None:
    tree = CUCUMBER_SALAD.tree()
    broken = TaskTree(tree.units[:1] + tree.units[2:], goal=tree.final_outputs[-1])
    # Without the pour into the bowl, the bowl never holds the cucumber; give the leaves of the full tree.
    check = solve(compile_object_level(broken, kitchen=tree.starting_objects))
    assert not check.solved and check.status.startswith("UNSOLVABLE")
    # Even ignoring deletions nothing makes the salad: every goal fact is named.
    assert check.unreachable == (
        "(holds salad cucumber)",
        "(holds salad olive oil)",
        "(in salad bowl)",
        "(in-state salad mixed)",
    )


def test_the_trees_own_order_is_replayed() -> None:
    tree = SLICED_TOMATO.tree()
    swapped = TaskTree((tree.units[1], tree.units[0]))
    order = check_order(
        compile_object_level(
            swapped,
            kitchen=[ObjectNode("tomato", ("whole",)), ObjectNode("cutting board", ("empty",)), ObjectNode("knife")],
            goal=tree.final_outputs[-1],
        )
    )
    assert not order.valid and order.first_failing_step == 0
    assert "(in tomato cutting board)" in order.missing


def test_pddl_round_trip_solves_to_the_same_plan(tmp_path: Path) -> None:
    task = compile_object_level(CUCUMBER_SALAD.tree())
    domain, problem = write_pddl(task, tmp_path)
    assert "(:action u000_dice" in domain.read_text() and "(:goal" in problem.read_text()
    again = read_pddl(domain, problem)
    from unified_planning.shortcuts import OneshotPlanner

    with OneshotPlanner(name="fast-downward") as planner:
        plan = planner.solve(again).plan
    assert [a.action.name for a in plan.actions] == [s.action for s in solve(task).steps]


def chop_then_carry() -> TaskTree:
    knife = ObjectNode("knife")
    whole = ObjectNode("onion", ("whole",), container="cutting board")
    chopped = ObjectNode("onion", ("chopped",), container="cutting board")
    bowl = ObjectNode("bowl", ("empty",))
    in_bowl = ObjectNode("onion", ("chopped",), container="bowl")
    full = ObjectNode("bowl", ingredients=("onion",))
    return TaskTree(
        (
            FunctionalUnit((whole, knife), Motion("chop"), (chopped,)),
            FunctionalUnit((chopped, bowl), Motion("pick-and-place"), (in_bowl, full)),
        )
    )


def test_primitive_level_inserts_putting_the_knife_down() -> None:
    tree = chop_then_carry()
    one_hand = solve(compile_primitive_level(tree, hands=1, utensils=UTENSILS))
    assert one_hand.solved
    actions = [s.action for s in one_hand.steps]
    assert "put_down_knife_hand_1" in actions
    assert actions.index("put_down_knife_hand_1") < actions.index("u001_grasp_pick_and_place")
    two_hands = solve(compile_primitive_level(tree, hands=2, utensils=UTENSILS))
    assert two_hands.solved and not two_hands.inserted  # a second hand carries the onion


def test_a_bimanual_motion_needs_two_hands() -> None:
    egg = ObjectNode("egg", ("whole",))
    cracked = ObjectNode("egg", ("cracked",), container="bowl")
    tree = TaskTree((FunctionalUnit((egg, ObjectNode("bowl", ("empty",))), Motion("crack"), (cracked,)),))
    assert solve(compile_primitive_level(tree, hands=2, utensils=UTENSILS)).solved
    one = solve(compile_primitive_level(tree, hands=1, utensils=UTENSILS))
    assert not one.solved and one.unreachable  # no action can ever crack the egg
    with pytest.raises(PlanningError, match="at least one hand"):
        compile_primitive_level(tree, hands=0)


def test_a_poured_container_must_stand_upright_again() -> None:
    jug_of_milk, milk_in_jug = (
        ObjectNode("jug", ingredients=("milk",)),
        ObjectNode("milk", ("liquid",), container="jug"),
    )
    glass, jug = ObjectNode("glass", ("empty",)), ObjectNode("jug", ("empty",))
    pour_milk = FunctionalUnit(
        (jug_of_milk, milk_in_jug, glass),
        Motion("pour"),
        (ObjectNode("glass", ingredients=("milk",)), ObjectNode("milk", ("liquid",), container="glass"), jug),
    )
    water_in_jug = ObjectNode("water", ("liquid",), container="jug")
    pour_water = FunctionalUnit(
        (ObjectNode("bottle", ingredients=("water",)), ObjectNode("water", ("liquid",), container="bottle"), jug),
        Motion("pour"),
        (ObjectNode("jug", ingredients=("water",)), water_in_jug),
    )
    tree = TaskTree((pour_milk, pour_water), goal=water_in_jug)
    check = solve(compile_primitive_level(tree, hands=1, utensils={"glass", "jug", "bottle"}))
    assert check.solved
    actions = [s.action for s in check.steps]
    # Pouring the milk left the jug tilted; it must stand upright before the water goes in.
    assert "set_upright_jug_hand_1" in actions
    assert (
        actions.index("u000_pour_from_pour")
        < actions.index("set_upright_jug_hand_1")
        < actions.index("u001_pour_from_pour")
    )


def test_pyperplan_solves_the_same_tasks() -> None:
    # The fallback planner: the compiled tasks use plain STRIPS (positive preconditions only).
    tree = CUCUMBER_SALAD.tree()
    for task in (compile_object_level(tree), compile_primitive_level(chop_then_carry(), hands=1, utensils=UTENSILS)):
        check = solve(task, planner="pyperplan")
        assert check.planner == "pyperplan" and check.solved
