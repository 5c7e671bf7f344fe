"""FOON-like synthetic graphs for the benchmarks.

A graph of N units is about N/20 recipes. Each recipe takes 3 to 6 ingredients from a shared
vocabulary, moves each from its packet to the cutting board, takes it through one or two state
changes (peel, slice, dice, ...; several recipes may reach the same state by different paths),
pours it into the recipe's bowl one by one (the bowl's contents grow), and mixes the bowl into the
dish. Recipes that use the same ingredient the same way share objects and units, which is what makes
the graph an AND/OR graph with real choices; the vocabulary grows with the number of recipes (about
one new ingredient per two recipes), as it does when more cuisines are annotated, so an ingredient
has about the same number of makers at every size.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from foonplan.model import Foon, FunctionalUnit, Motion, ObjectNode
from foonplan.search import CostModel, Kitchen

# State chains: an ingredient starts in the first state and may go through the others.
CHAINS = (
    ("whole", "peeled", "sliced", "diced"),
    ("whole", "sliced", "diced"),
    ("whole", "halved", "sliced"),
    ("raw", "chopped", "minced"),
    ("raw", "sliced", "chopped"),
    ("whole", "peeled", "grated"),
)
TRANSFORMS = {
    "peeled": "peel",
    "sliced": "slice",
    "diced": "dice",
    "halved": "cut",
    "chopped": "chop",
    "minced": "mince",
    "grated": "grate",
}
BOWLS = ("bowl", "mixing bowl", "salad bowl", "pot", "blender")
COSTS = CostModel(
    {
        "pick-and-place": 0.2,
        "pour": 0.1,
        "mix": 0.2,
        "peel": 0.9,
        "slice": 0.85,
        "dice": 0.85,
        "cut": 0.85,
        "chop": 0.9,
        "mince": 0.85,
        "grate": 0.9,
    },
    name="synthetic",
)
UTENSILS = frozenset({"knife", "cutting board", "peeler", "grater", "spoon", *BOWLS})


@dataclass
class SyntheticFoon:
    foon: Foon
    dishes: list[ObjectNode]
    kitchen: Kitchen
    costs: CostModel


def synthetic_foon(units: int, *, seed: int = 0) -> SyntheticFoon:
    rng = random.Random(seed)
    recipes = max(1, units // 20)
    vocabulary = [f"ingredient {i}" for i in range(max(40, recipes // 2))]
    interned: dict[ObjectNode, ObjectNode] = {}

    def node(
        label: str, states: tuple[str, ...] = (), ingredients: tuple[str, ...] = (), container: str | None = None
    ) -> ObjectNode:
        made = ObjectNode(label, states, ingredients, container)
        return interned.setdefault(made, made)

    foon = Foon(name=f"synthetic {units}")
    dishes: list[ObjectNode] = []
    knife, board = node("knife"), node("cutting board")
    recipe = 0
    while len(foon) < units:
        bowl_label = rng.choice(BOWLS)
        contents: tuple[str, ...] = ()
        bowl = node(bowl_label)
        for ingredient in rng.sample(vocabulary, rng.randint(3, 6)):
            chain = rng.choice(CHAINS)
            start = node(ingredient, (chain[0],), container="packet")
            here = node(ingredient, (chain[0],), container="cutting board")
            foon.add(FunctionalUnit((start, board), Motion("pick-and-place"), (here,)))
            steps = rng.randint(1, len(chain) - 1)
            for state in chain[1 : 1 + steps]:
                after = node(ingredient, (state,), container="cutting board")
                foon.add(FunctionalUnit((here, knife), Motion(TRANSFORMS[state]), (after,)))
                here = after
            contents = (*contents, ingredient)
            filled = node(bowl_label, ingredients=contents)
            inside = node(ingredient, here.states, container=bowl_label)
            foon.add(FunctionalUnit((here, bowl), Motion("pour"), (filled, inside)))
            bowl = filled
        dish = node(f"dish {recipe}", ("mixed",), contents, bowl_label)
        foon.add(FunctionalUnit((bowl, node("spoon")), Motion("mix"), (dish,)))
        dishes.append(dish)
        recipe += 1
    return SyntheticFoon(foon, dishes, Kitchen(utensils=UTENSILS, leaves_available=True), COSTS)
