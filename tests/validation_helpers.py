"""A small validation context written for the tests (no shared data needed)."""

from __future__ import annotations

from examples import CUCUMBER_SALAD, SLICED_TOMATO
from foonplan.names import NameNormaliser, Vocabulary, state_key
from foonplan.validate import TransitionModel, ValidationContext

UTENSILS = frozenset({"knife", "bowl", "cutting board", "spoon", "bottle", "glass", "blender"})


def example_context() -> ValidationContext:
    names = NameNormaliser()
    trees = [SLICED_TOMATO.tree(), CUCUMBER_SALAD.tree()]
    units = [u for tree in trees for u in tree.units]
    objects = [n for u in units for n in (*u.inputs, *u.outputs)]
    transitions = TransitionModel.from_foon_units(units, utensils=UTENSILS, normaliser=names).combined(
        TransitionModel.from_state_sequences([("whole", "peeled", "sliced", "diced"), ("raw", "cooked")])
    )
    words = [n.label for n in objects] + [i for n in objects for i in n.ingredients] + sorted(UTENSILS)
    words += ["strawberry", "milk", "banana", "smoothie", "olive oil"]
    return ValidationContext(
        utensils=frozenset(names.key(u) for u in UTENSILS),
        utensil_labels=UTENSILS,
        transitions=transitions,
        labels=Vocabulary(words, names),
        states=frozenset(state_key(s) for n in objects for s in n.states) | {"whole", "sliced", "liquid", "mixed"},
        motions=frozenset({"pickandplace", "slice", "dice", "pour", "mix", "blend", "peel"}),
        normaliser=names,
    )
