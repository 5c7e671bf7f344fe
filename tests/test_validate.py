"""Validation: one hand-written case per finding code."""

from __future__ import annotations

import json

import pytest

from examples import CUCUMBER_SALAD, SLICED_TOMATO
from foonplan.formats import parse_foon_json_string_lenient
from foonplan.model import FunctionalUnit, Motion, ObjectNode, TaskTree
from foonplan.search import GoalPattern
from foonplan.validate import CODES, Severity, TransitionModel, validate_answer, validate_tree, validate_unit
from validation_helpers import example_context

CONTEXT = example_context()


def codes_of(unit: FunctionalUnit) -> set[str]:
    return {f.code for f in validate_unit(unit, CONTEXT)}


def tomato(*states: str, container: str | None = "cutting board") -> ObjectNode:
    return ObjectNode("tomato", states, container=container)


def test_examples_are_clean() -> None:
    for example in (SLICED_TOMATO, CUCUMBER_SALAD):
        assert validate_tree(example.tree(), CONTEXT).ok


def test_state_transitions() -> None:
    knife = ObjectNode("knife")
    assert codes_of(FunctionalUnit((tomato("whole"), knife), Motion("slice"), (tomato("sliced"),))) == set()
    backwards = FunctionalUnit((tomato("sliced"), knife), Motion("slice"), (tomato("whole"),))
    assert codes_of(backwards) == {"logic.impossible-transition"}
    (finding,) = validate_unit(backwards, CONTEXT)
    assert "'tomato' goes from sliced to whole" in finding.message and finding.severity is Severity.ERROR
    assert (
        codes_of(FunctionalUnit((tomato("sliced"), knife), Motion("pour"), (tomato("sliced", container="bowl"),)))
        == set()
    )
    # A step the sequences skip is still a seen transition.
    assert codes_of(FunctionalUnit((tomato("whole"), knife), Motion("dice"), (tomato("diced"),))) == set()


def test_transition_model_sources_are_kept_apart() -> None:
    model = TransitionModel.from_state_sequences([("whole", "sliced")])
    assert model.from_sequences == {("whole", "sliced")} and not model.from_subgraphs
    assert model.explains(frozenset({"whole", "fresh"}), frozenset({"sliced", "fresh"}))
    assert model.explains(frozenset({"sliced"}), frozenset())  # losing a state is fine
    assert not model.explains(frozenset(), frozenset({"sliced"}))  # gaining one from nothing is not seen here


def test_missing_state() -> None:
    unit = FunctionalUnit(
        (ObjectNode("milk"), ObjectNode("glass")), Motion("pour"), (ObjectNode("milk", ("liquid",), container="glass"),)
    )
    findings = [f for f in validate_unit(unit, CONTEXT) if f.code == "syntax.missing-state"]
    assert [f.message for f in findings] == ["input 'milk' has no state and is not a utensil"]  # the glass is a utensil


def test_ingredient_from_nowhere() -> None:
    conjured = FunctionalUnit(
        (ObjectNode("glass", ("empty",)),),
        Motion("pour"),
        (ObjectNode("smoothie", ("mixed",), ("banana", "milk"), "glass"),),
    )
    assert "logic.ingredient-from-nowhere" in codes_of(conjured)
    made = FunctionalUnit(
        (ObjectNode("bowl", ingredients=("banana", "milk")),),
        Motion("mix"),
        (ObjectNode("smoothie", ("mixed",), ("banana", "milk"), "bowl"), ObjectNode("bowl", ingredients=("smoothie",))),
    )
    assert "logic.ingredient-from-nowhere" not in codes_of(made)


def test_unknown_names_are_warnings() -> None:
    unit = FunctionalUnit(
        (ObjectNode("dragonfruit", ("whole",)), ObjectNode("knife")),
        Motion("julienne"),
        (ObjectNode("dragonfruit", ("glittery",)),),
    )
    findings = validate_unit(unit, CONTEXT)
    assert {f.code for f in findings} >= {"unknown.label", "unknown.motion", "unknown.state"}
    assert all(f.severity is Severity.WARNING for f in findings if f.code.startswith("unknown."))


def test_tree_level_findings() -> None:
    slice_it = FunctionalUnit((tomato("whole"), ObjectNode("knife")), Motion("slice"), (tomato("sliced"),))
    serve = FunctionalUnit(
        (tomato("sliced"), ObjectNode("bowl")), Motion("pour"), (tomato("sliced", container="bowl"),)
    )
    out_of_order = validate_tree(TaskTree((serve, slice_it)), CONTEXT)
    assert [f.code for f in out_of_order.errors] == ["tree.input-made-later"]
    assert out_of_order.errors[0].unit_index == 0
    kitchen_lacks = validate_tree(
        TaskTree((slice_it, serve)), CONTEXT, is_available=lambda n: n.label in {"knife", "bowl"}
    )
    assert {(f.code, f.unit_index) for f in kitchen_lacks.errors} == {("tree.unavailable-input", 0)}
    wrong_goal = validate_tree(TaskTree((slice_it,)), CONTEXT, goal=GoalPattern("salad"))
    assert "tree.goal-not-made" in wrong_goal.counts()
    unused = validate_tree(TaskTree((slice_it, serve)), CONTEXT)
    assert unused.ok and "tree.unused-output" not in unused.counts()  # the last step's outputs are the dish
    dead_end = FunctionalUnit(
        (ObjectNode("onion", ("whole",)), ObjectNode("knife")), Motion("slice"), (ObjectNode("onion", ("sliced",)),)
    )
    assert validate_tree(TaskTree((dead_end, slice_it, serve)), CONTEXT).counts()["tree.unused-output"] == 1


UNIT = {
    "input_nodes": [{"label": "banana", "states": ["whole"], "ingredients": [], "container": None}, {"label": "knife"}],
    "motion_node": "peel",
    "output_nodes": [{"label": "banana", "states": ["peeled"]}],
}

BROKEN = {
    "syntax.no-inputs": {**UNIT, "input_nodes": []},
    "syntax.no-outputs": {k: v for k, v in UNIT.items() if k != "output_nodes"},
    "syntax.no-motion": {**UNIT, "motion_node": None},
    "syntax.no-label": {**UNIT, "input_nodes": [{"states": ["whole"]}]},
    "syntax.bad-field": {**UNIT, "input_nodes": [{"label": "banana", "states": ["whole"], "liquid": "water"}]},
}


@pytest.mark.parametrize(("code", "unit"), BROKEN.items(), ids=BROKEN)
def test_unreadable_units_become_syntax_findings(code: str, unit: dict[str, object]) -> None:
    read = parse_foon_json_string_lenient(json.dumps([UNIT, unit, UNIT]), source="answer.json")
    report = validate_answer(read, CONTEXT)
    assert [(f.code, f.unit_index) for f in report.errors] == [(code, 1)]
    assert report.units == 3 and report.rejected_units() == {1}


def test_unreadable_answer() -> None:
    report = validate_answer(parse_foon_json_string_lenient("Sorry, I cannot help with that."), CONTEXT)
    assert [f.code for f in report.errors] == ["syntax.unreadable"]


def test_every_code_is_documented() -> None:
    assert all(message for _, message in CODES.values())
    assert {code.split(".")[0] for code in CODES} == {"syntax", "logic", "tree", "unknown"}
