"""mini-FOON merging (duplicates, plurals, support) and super-FOON consolidation."""

from __future__ import annotations

import json

from examples import CUCUMBER_SALAD, SLICED_TOMATO
from foonplan.formats import foon_json_to_string, parse_foon_json_string_lenient
from foonplan.merge import Consolidator, Sample, build_mini_foon, build_super_foon
from foonplan.model import Foon, FunctionalUnit, Motion, ObjectNode
from foonplan.names import AliasTable, NameNormaliser, Vocabulary
from validation_helpers import example_context

CONTEXT = example_context()


def sample(name: str, units: list[dict[str, object]]) -> Sample:
    return Sample(name, parse_foon_json_string_lenient(json.dumps(units), source=f"{name}.json"))


def obj(
    label: str, states: list[str], container: str | None = None, ingredients: list[str] | None = None
) -> dict[str, object]:
    return {"label": label, "states": states, "ingredients": ingredients or [], "container": container}


SLICE = {
    "input_nodes": [obj("tomato", ["whole"], "cutting board"), obj("knife", [])],
    "motion_node": "slice",
    "output_nodes": [obj("tomato", ["sliced"], "cutting board")],
}
SLICE_PLURAL = {
    "input_nodes": [obj("Tomatoes", ["whole"], "cutting board"), obj("knife", [])],
    "motion_node": "Slice",
    "output_nodes": [obj("tomatoes", ["Sliced"], "cutting board")],
}
BACKWARDS = {
    "input_nodes": [obj("tomato", ["sliced"], "cutting board"), obj("knife", [])],
    "motion_node": "slice",
    "output_nodes": [obj("tomato", ["whole"], "cutting board")],
}


def test_duplicates_and_plurals_merge_with_support() -> None:
    mini = build_mini_foon([sample("sample 1", [SLICE]), sample("sample 2", [SLICE_PLURAL, BACKWARDS])], CONTEXT)
    assert len(mini.foon) == 1
    (unit,) = mini.foon
    assert mini.support(unit) == 2 and unit.inputs[0].label == "tomato"
    assert [(r.sample, r.unit_index, r.codes) for r in mini.rejected] == [
        ("sample 2", 1, ("logic.impossible-transition",))
    ]
    assert mini.read_units == 3


def test_unreadable_units_are_rejected_with_their_reason() -> None:
    broken = {"input_nodes": [], "motion_node": "slice", "output_nodes": [obj("tomato", ["sliced"])]}
    mini = build_mini_foon([sample("sample 1", [broken, SLICE])], CONTEXT)
    assert len(mini.foon) == 1
    (rejected,) = mini.rejected
    assert rejected.unit is None and rejected.codes == ("syntax.no-inputs",)


def test_support_breaks_ties_in_retrieval() -> None:
    from foonplan.search import CostModel, GoalPattern, compile_search_graph, retrieve_cheapest_tree

    dice = {**SLICE, "motion_node": "dice", "output_nodes": [obj("tomato", ["sliced"], "cutting board")]}
    mini = build_mini_foon([sample("s1", [dice]), sample("s2", [SLICE]), sample("s3", [SLICE])], CONTEXT)
    graph = compile_search_graph(mini.foon, costs=CostModel({"slice": 0.5, "dice": 0.5}), preference=mini.support)
    result = retrieve_cheapest_tree(graph, GoalPattern("tomato", states=("sliced",)))
    assert [u.motion.label for u in result.tree.units] == ["slice"]  # two samples against one


def consolidator() -> Consolidator:
    words = ["cutting board", "strawberry", "milk", "olive oil", "pepper", "knife", "green onion"]
    return Consolidator(
        labels=Vocabulary(words, NameNormaliser()),
        states={"liquid", "ground", "sliced", "roughly chopped"},
        motions={"pick-and-place", "pour", "pour*"},
        aliases=AliasTable.from_pairs([("scallion", "green onion")]),
    )


def test_consolidation_rules() -> None:
    c = consolidator()
    assert c.label("cuttingboard") == ("cutting board", None)
    assert c.label("strawberries") == ("strawberry", None)
    assert c.label("oliveoil") == ("olive oil", None)
    assert c.label("liquidmilk") == ("milk", "liquid")
    assert c.label("groundpepper") == ("pepper", "ground")
    assert c.label("scallions") == ("green onion", None)
    assert c.label("knife") == ("knife", None)
    assert c.label("dragonfruit") == ("dragonfruit", None)
    assert c.state("roughlychopped") == "roughly chopped"
    assert c.motion("pick and place") == "pick-and-place" and c.motion("pour") == "pour"
    rules = {(x.original, x.rule) for x in c.consolidations}
    assert rules >= {
        ("cuttingboard", "spelling"),
        ("strawberries", "spelling"),
        ("liquidmilk", "glued-state"),
        ("oliveoil", "spelling"),
        ("scallions", "alias"),
        ("roughlychopped", "state"),
        ("pick and place", "motion"),
    }
    assert c.unmatched == {"dragonfruit": None}


def test_glued_state_joins_the_object_and_leaves_ingredient_lists() -> None:
    c = consolidator()
    node = c.object(ObjectNode("liquidmilk", (), container="cuttingboard"))
    assert (node.label, node.states, node.container) == ("milk", ("liquid",), "cutting board")
    holder = c.object(ObjectNode("glass", ingredients=("liquidmilk", "strawberries")))
    assert holder.ingredients == ("milk", "strawberry")


def test_super_foon_contains_both_and_keeps_provenance() -> None:
    universal = Foon(SLICED_TOMATO.tree().units + CUCUMBER_SALAD.tree().units)
    mini = build_mini_foon([sample("sample 1", [SLICE_PLURAL])], CONTEXT)
    merged = build_super_foon(mini.foon, universal, utensils=["knife", "cutting board"])
    assert set(universal) <= set(merged.foon)
    consolidated = next(iter(merged.mini))
    # The sample's unit, once renamed, is the FOON recipe's own: one unit, both sources.
    assert [s.document for s in merged.foon.sources(consolidated)] == ["sliced_tomato.txt", "sample 1"]


def test_mini_foon_json_is_a_unit_file() -> None:
    mini = build_mini_foon([sample("sample 1", [SLICE])], CONTEXT)
    assert json.loads(foon_json_to_string(mini.foon))[0]["motion_node"] == "slice"
    assert isinstance(next(iter(mini.foon)), FunctionalUnit) and Motion("slice") == next(iter(mini.foon)).motion
