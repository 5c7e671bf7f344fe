"""The data model: equality, hashing, invariants, graph indexes and provenance."""

from __future__ import annotations

import pickle
from dataclasses import FrozenInstanceError

import pytest

from examples import CUCUMBER_SALAD, SLICED_TOMATO
from foonplan.errors import FoonModelError
from foonplan.model import Foon, FunctionalUnit, Motion, ObjectNode, Source, TaskTree, TextState

TOMATO = ObjectNode("tomato", ("whole",))
SLICED = ObjectNode("tomato", ("sliced",), container="cutting board")
KNIFE = ObjectNode("knife")


def test_objects_equal_whatever_the_order_of_states_and_ingredients() -> None:
    a = ObjectNode("bowl", ("clean", "empty"), ("salt", "sugar"), "table")
    b = ObjectNode("bowl", ("empty", "clean"), ("sugar", "salt"), "table", in_motion=True, category=3)
    assert a == b and hash(a) == hash(b)
    assert a.states == ("clean", "empty")  # order is kept for writing


def test_objects_differ_by_label_state_ingredient_or_container() -> None:
    base = ObjectNode("bowl", ("empty",), (), "table")
    assert base != ObjectNode("plate", ("empty",), (), "table")
    assert base != ObjectNode("bowl", ("full",), (), "table")
    assert base != ObjectNode("bowl", ("empty",), ("salt",), "table")
    assert base != ObjectNode("bowl", ("empty",), (), None)


def test_duplicate_states_and_ingredients_collapse() -> None:
    node = ObjectNode("glass", ("cold", "cold"), ("ice", "milk", "ice"))
    assert node.states == ("cold",) and node.ingredients == ("ice", "milk")


@pytest.mark.parametrize(
    ("kwargs", "code"),
    [
        ({"label": ""}, "model.empty-name"),
        ({"label": " tomato"}, "model.untrimmed-name"),
        ({"label": "to\tmato"}, "model.bad-character"),
        ({"label": "tomato", "states": ("in [bowl]",)}, "model.bad-character"),
        ({"label": "salad", "ingredients": ("salt, pepper",)}, "model.bad-character"),
        ({"label": "salad", "container": ""}, "model.empty-name"),
        ({"label": "salad", "category": -1}, "model.type"),
        ({"label": "line\u2028break"}, "model.bad-character"),
    ],
)
def test_object_invariants(kwargs: dict[str, object], code: str) -> None:
    with pytest.raises(FoonModelError) as caught:
        ObjectNode(**kwargs)  # type: ignore[arg-type]
    assert caught.value.code == code


def test_text_states_must_agree_with_the_fields() -> None:
    lines = (TextState("in", relative="bowl"), TextState("sliced"))
    node = ObjectNode.from_text_states("tomato", lines)
    assert (node.states, node.container) == (("sliced",), "bowl")
    with pytest.raises(FoonModelError, match="disagree"):
        ObjectNode("tomato", ("diced",), container="bowl", text_states=lines)


def test_last_bracket_is_the_container_and_last_brace_the_ingredients() -> None:
    node = ObjectNode.from_text_states(
        "blender jar",
        (
            TextState("covered", ingredients=("blender lid",)),
            TextState("contains", ingredients=("basil",)),
            TextState("attached to", relative="blender"),
        ),
    )
    assert node.ingredients == ("basil",) and node.container == "blender"
    assert node.relations == (("attached to", "blender"),)


def test_units_equal_whatever_the_order_and_annotations() -> None:
    a = FunctionalUnit((TOMATO, KNIFE), Motion("slice", time="0:01-0:02"), (SLICED,), source=Source("a.txt"))
    b = FunctionalUnit((KNIFE, TOMATO), Motion("slice"), (SLICED,), source=Source("b.txt"))
    assert a == b and hash(a) == hash(b)
    assert a != FunctionalUnit((TOMATO, KNIFE), Motion("dice"), (SLICED,))


@pytest.mark.parametrize(
    ("inputs", "outputs", "match"),
    [((), (SLICED,), "no input objects"), ((TOMATO,), (), "no output objects")],
)
def test_unit_invariants(inputs: tuple[ObjectNode, ...], outputs: tuple[ObjectNode, ...], match: str) -> None:
    with pytest.raises(FoonModelError, match=match):
        FunctionalUnit(inputs, Motion("slice"), outputs)


def test_motion_time_must_be_writable() -> None:
    with pytest.raises(FoonModelError, match="time stamp"):
        Motion("slice", time="<1:00>")


def test_model_values_are_frozen() -> None:
    with pytest.raises(FrozenInstanceError):
        TOMATO.label = "potato"  # type: ignore[misc]


def test_foon_deduplicates_and_keeps_every_source() -> None:
    foon = Foon()
    first = FunctionalUnit((TOMATO, KNIFE), Motion("slice"), (SLICED,), source=Source("sample-1", 0))
    again = FunctionalUnit((KNIFE, TOMATO), Motion("slice"), (SLICED,), source=Source("sample-2", 3))
    assert foon.add(first) and not foon.add(again)
    assert len(foon) == 1
    assert foon.sources(again) == (Source("sample-1", 0), Source("sample-2", 3))
    assert foon.support(first) == 2
    assert foon.canonical(again) is first
    assert foon.producers(SLICED) == (first,)
    assert foon.consumers(TOMATO) == (first,) and foon.consumers(SLICED) == ()


def test_merge_keeps_provenance_and_is_a_set_union() -> None:
    tomato = Foon(SLICED_TOMATO.tree().units, name="tomato")
    salad = Foon(CUCUMBER_SALAD.tree().units, name="salad")
    both = tomato.merge(salad, tomato)
    assert len(both) == len(tomato) + len(salad)
    assert set(both) == set(tomato) | set(salad)
    assert len(tomato) == SLICED_TOMATO.units  # the operands are untouched
    unit = SLICED_TOMATO.tree().units[0]
    assert [s.document for s in both.sources(unit)] == ["sliced_tomato.txt"]
    assert both == salad.merge(tomato)


def test_model_pickles_without_losing_annotations() -> None:
    tree = SLICED_TOMATO.tree()
    again = pickle.loads(pickle.dumps(tree))
    assert again == tree
    node = again.units[1].outputs[0]
    assert node.category == 15 and node.text_states == tree.units[1].outputs[0].text_states
    assert again.units[1].motion.time == "0:04-0:10"


def test_task_tree_dependencies_and_layers() -> None:
    tree = CUCUMBER_SALAD.tree()
    assert tree.dependencies == (frozenset(), frozenset({0}), frozenset({1}), frozenset({2}))
    assert tree.parallel_layers == ((0,), (1,), (2,), (3,))
    assert [node.label for node in tree.final_outputs] == ["cucumber", "olive oil", "salad"]


def test_independent_steps_share_a_layer() -> None:
    a = FunctionalUnit((ObjectNode("egg", ("whole",)),), Motion("crack"), (ObjectNode("egg", ("cracked",)),))
    b = FunctionalUnit((ObjectNode("onion", ("whole",)),), Motion("chop"), (ObjectNode("onion", ("chopped",)),))
    c = FunctionalUnit(
        (ObjectNode("egg", ("cracked",)), ObjectNode("onion", ("chopped",))),
        Motion("mix"),
        (ObjectNode("omelette mix"),),
    )
    assert TaskTree((a, b, c)).parallel_layers == ((0, 1), (2,))
