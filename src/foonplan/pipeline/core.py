"""From N sampled task trees to task trees 1–7: validation, mini-FOON, TT6, super-FOON, TT7.

Shared by :func:`~foonplan.pipeline.replay.replay_recorded` (recorded LLM answers) and the LLM-driven
``generate``. The stages, and what each guarantees:

1. every sample is read leniently and validated; its cost is the sum of its units' costs as generated;
2. the mini-FOON merges the samples' units without syntax or logic errors (names normalised);
3. the goal is the dish the samples end in (the final-output label most samples agree on);
4. TT6 is the cheapest tree for it in the mini-FOON, from the mini-FOON's leaves (plus any kitchen);
5. the super-FOON is the universal FOON plus the mini-FOON with names consolidated onto FOON's;
6. TT7 is the cheapest tree for the same dish in the super-FOON, from the same kitchen (so FOON can
   only add ways to make things). TT7 never costs more than TT6: the super-FOON holds TT6 (renamed),
   and TT6 is handed to the search as the tree to beat.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from foonplan.kb import KnowledgeBase
from foonplan.merge import (
    DROP_PREFIXES,
    MiniFoon,
    Sample,
    SuperFoon,
    build_mini_foon,
    build_super_foon,
    normalise_object,
)
from foonplan.model import ObjectNode, TaskTree
from foonplan.names import AliasTable
from foonplan.search import (
    AnyOf,
    CostModel,
    GoalPattern,
    Kitchen,
    Retrieval,
    compile_search_graph,
    first_unexecutable_step,
    retrieve_cheapest_tree,
)
from foonplan.validate import ValidationContext, ValidationReport


@dataclass(frozen=True)
class SampleResult:
    """One sampled tree as generated: its readable units, validation, cost, and whether it is usable."""

    name: str
    tree: TaskTree
    report: ValidationReport
    cost: float
    units: int  # units in the answer, readable or not
    valid: bool  # no unit has an error the mini-FOON drops units for
    executable: bool  # readable, in order, and it makes the dish


@dataclass(frozen=True)
class Dish:
    """The goal: a label, and the objects of the mini-FOON (as the samples end) that are this dish."""

    label: str
    votes: dict[str, int]
    objects: tuple[ObjectNode, ...]

    @property
    def why_no_goal(self) -> str | None:
        """Why there is nothing to retrieve (None when there is): no final object, or none left."""
        if self.objects:
            return None
        if not self.label:
            return "no dish to search for: no sample ends in an object"
        return f"no dish to search for: no unit left in the mini-FOON makes '{self.label}' (its units were rejected)"


@dataclass(frozen=True)
class PipelineResult:
    name: str
    dish: Dish
    samples: tuple[SampleResult, ...]
    mini: MiniFoon
    super_foon: SuperFoon
    tt6: Retrieval | None
    tt7: Retrieval | None
    costs: CostModel
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def tt1(self) -> SampleResult | None:
        return self.samples[0] if self.samples else None

    def best_of(self, k: int, *, valid_only: bool = False) -> float | None:
        """The cheapest of the first ``k`` samples (only the valid ones with ``valid_only``)."""
        costs = [s.cost for s in self.samples[:k] if s.valid or not valid_only]
        return min(costs) if costs else None

    def tree_cost(self, which: int) -> float | None:
        """Cost of TT``which`` (1-5: the samples as generated; 6, 7: the retrieved trees)."""
        if which <= 5:
            return self.samples[which - 1].cost if which <= len(self.samples) else None
        retrieval = self.tt6 if which == 6 else self.tt7
        return retrieval.cost if retrieval is not None and retrieval.reachable else None


def _final_dish_object(tree: TaskTree, context: ValidationContext) -> ObjectNode | None:
    """The object a sample ends with: of the last step's outputs, a non-utensil, else a utensil holding
    something (a glass of smoothie), the fullest first; None when it ends with empty utensils only."""
    if not tree.units:
        return None
    outputs = tree.units[-1].outputs
    dishes = [n for n in outputs if not context.is_utensil(n)] or [n for n in outputs if n.ingredients]
    return max(dishes, key=lambda n: len(n.ingredients)) if dishes else None


def select_dish(samples: Sequence[Sample], mini: MiniFoon, context: ValidationContext, kitchen: Kitchen) -> Dish:
    """The dish most samples end in, and the objects that are it: each sample's final object of that
    label (normalised), as far as the mini-FOON holds it.

    A sample's final object is, of its last step's outputs, a non-utensil (else any) with the most
    ingredients; the vote is on its normalised label. Ties go to the earlier sample.
    """
    names = context.normaliser
    finals: list[ObjectNode] = []
    for sample in samples:
        node = _final_dish_object(sample.read.tree, context)
        if node is not None:
            finals.append(normalise_object(node, names))
    votes = Counter(names.key(node.label) for node in finals)
    if not votes:
        return Dish("", {}, ())
    top = max(votes.values())
    winner = next(n for n in finals if votes[names.key(n.label)] == top)
    key = names.key(winner.label)
    objects = tuple(
        dict.fromkeys(
            n for n in finals if names.key(n.label) == key and mini.foon.is_produced(n) and not kitchen.has(n)
        )
    )
    shown = {n.label: votes[names.key(n.label)] for n in finals}
    return Dish(winner.label, shown, objects)


def _sample_cost(tree: TaskTree, costs: CostModel) -> float:
    return math.fsum(costs.cost(unit.motion.label) for unit in tree.units)


def run_samples(
    name: str,
    samples: Sequence[Sample],
    kb: KnowledgeBase,
    *,
    context: ValidationContext | None = None,
    costs: CostModel | None = None,
    kitchen: Kitchen | None = None,
    aliases: AliasTable | None = None,
    leaf_max_ingredients: int | None = 1,
    drop: tuple[str, ...] = DROP_PREFIXES,
) -> PipelineResult:
    """Steps 2–6 of the pipeline on already generated samples (see the module docstring).

    Parameters
    ----------
    name
        What the run is about (a recipe id, a dish request), for reports.
    samples
        The sampled answers, read leniently.
    kb
        The knowledge base (the universal FOON, utensils, transitions).
    context
        Validation context; built from ``kb`` when None.
    costs
        The robot's motion costs (default: the knowledge base's table).
    kitchen
        Objects available besides the mini-FOON's leaves (a kitchen file); its utensil rules apply.
    aliases
        Extra name aliases for consolidation.
    leaf_max_ingredients
        Objects no unit makes are taken as given when they hold at most this many ingredients (1: an
        item in its packaging is given, a mixture an LLM forgot to make is not); None for any leaf.
    drop
        Finding-code prefixes that keep a unit out of the mini-FOON and make a sample invalid
        (:data:`~foonplan.merge.PAPER_DROP_PREFIXES` for the paper's checks only).
    """
    timings: dict[str, float] = {}
    clock = time.perf_counter()

    def lap(stage: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        timings[stage] = now - clock
        clock = now

    context = context or ValidationContext.from_knowledge_base(kb)
    costs = costs or CostModel(kb.motion_costs, name="motion_cost.json")
    base = kitchen or Kitchen(utensils=kb.utensils)
    start = replace(base, leaves_available=True, leaf_max_ingredients=leaf_max_ingredients)
    mini = build_mini_foon(samples, context, drop=drop)
    lap("validate+mini-foon")
    dish = select_dish(samples, mini, context, start)
    goal = GoalPattern(dish.label) if dish.label else None
    results: list[SampleResult] = []
    for sample in samples:
        report = mini.reports[sample.name]
        if goal is not None:
            dish_objects = {normalise_object(n, context.normaliser) for u in sample.read.tree.units for n in u.outputs}
            makes_dish = any(goal.matches(n) for n in dish_objects)
        else:
            makes_dish = False
        tree = sample.read.tree
        made = {n for unit in tree.units for n in unit.outputs}

        def given(node: ObjectNode, made: set[ObjectNode] = made) -> bool:
            return start.has(node) or (node not in made and start.leaf_available(node))

        in_order = first_unexecutable_step(tree, given) is None
        units = len(sample.read.tree) + sum(1 for e in sample.read.errors if e.unit_index is not None)
        results.append(
            SampleResult(
                sample.name,
                sample.read.tree,
                report,
                _sample_cost(sample.read.tree, costs),
                units,
                valid=not any(f.code.startswith(drop) for f in report.errors),
                executable=not sample.read.errors and in_order and makes_dish,
            )
        )
    lap("sample costs")
    tt6: Retrieval | None = None
    if dish.objects:
        mini_graph = compile_search_graph(mini.foon, start, costs, preference=mini.support)
        tt6 = retrieve_cheapest_tree(mini_graph, AnyOf.of(dish.objects))
    lap("tt6")
    super_foon = build_super_foon(
        mini.foon, kb.foon, utensils=kb.utensils, aliases=aliases, normaliser=context.normaliser
    )
    consolidate = super_foon.consolidator.object
    # The mini-FOON's starting objects stay available in the super-FOON even where FOON makes them.
    given_in_mini = [n for n in mini.leaves() if start.has(n) or start.leaf_available(n)]
    super_kitchen = start.with_objects(consolidate(n) for n in given_in_mini)
    lap("super-foon")
    tt7: Retrieval | None = None
    if dish.objects:
        super_graph = compile_search_graph(super_foon.foon, super_kitchen, costs)
        incumbent = super_foon.consolidator.tree(tt6.tree) if tt6 is not None and tt6.reachable else None
        tt7 = retrieve_cheapest_tree(super_graph, AnyOf.of(consolidate(n) for n in dish.objects), incumbent=incumbent)
    lap("tt7")
    return PipelineResult(name, dish, tuple(results), mini, super_foon, tt6, tt7, costs, timings)
