"""The search's view of a FOON: an AND/OR graph for one kitchen and one robot.

Objects are OR nodes (having one producer suffices), units are AND nodes (every input is needed).
A :class:`SearchGraph` fixes the kitchen, the costs and the tie-breaking preference over a
:class:`~foonplan.model.Foon`; it does no work up front beyond a label index. Each retrieval then
extracts the part of the graph its goal can depend on (backwards through producers, stopping at what
the kitchen has) into a small integer-indexed :class:`LocalGraph` and searches that, so its cost
follows the size of that part, not of the whole FOON.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field

from foonplan.model import Foon, FunctionalUnit, ObjectNode, TaskTree
from foonplan.search.costs import CostLookup, CostModel
from foonplan.search.kitchen import Kitchen

Preference = Mapping[FunctionalUnit, float] | Callable[[FunctionalUnit], float]


@dataclass
class LocalGraph:
    """The units and objects relevant to some goals, renumbered from 0.

    ``units[i]`` is the graph's unit at position ``positions[i]``; ``inputs``, ``outputs``,
    ``producers`` and ``consumers`` hold local ids; ``producers`` and ``consumers`` only list relevant
    units.
    """

    objects: list[ObjectNode] = field(default_factory=list)
    object_ids: dict[ObjectNode, int] = field(default_factory=dict)
    available: list[bool] = field(default_factory=list)
    units: list[FunctionalUnit] = field(default_factory=list)
    positions: list[int] = field(default_factory=list)
    inputs: list[tuple[int, ...]] = field(default_factory=list)
    outputs: list[tuple[int, ...]] = field(default_factory=list)
    unit_cost: list[float] = field(default_factory=list)
    preference: list[float] = field(default_factory=list)
    producers: list[list[int]] = field(default_factory=list)
    consumers: list[list[int]] = field(default_factory=list)

    def object_id(self, node: ObjectNode, available: bool) -> int:
        index = self.object_ids.get(node)
        if index is None:
            index = self.object_ids[node] = len(self.objects)
            self.objects.append(node)
            self.available.append(available)
            self.producers.append([])
            self.consumers.append([])
        return index


class SearchGraph:
    """A FOON ready for retrieval from one kitchen with one robot's costs.

    Parameters
    ----------
    foon
        The graph to search.
    kitchen
        What is available at the start (default: objects no unit produces).
    costs
        Motion costs (default: every motion costs 1, so the cheapest tree is the shortest).
    preference
        A secondary score per unit, maximised among trees of equal cost (the mini-FOON passes each
        unit's support, so units more LLM samples agree on win ties).
    """

    def __init__(
        self,
        foon: Foon,
        kitchen: Kitchen | None = None,
        costs: CostModel | None = None,
        *,
        preference: Preference | None = None,
    ) -> None:
        self.foon = foon
        self.kitchen = kitchen if kitchen is not None else Kitchen()
        self.costs = costs if costs is not None else CostModel({}, name="uniform", missing_cost=1.0)
        self._preference = preference
        self.motion_lookups: dict[str, CostLookup] = {}
        self._available: dict[ObjectNode, bool] = {}
        self._by_label: dict[str, list[ObjectNode]] | None = None

    # -- per object and unit --------------------------------------------------------------------
    def is_available(self, node: ObjectNode) -> bool:
        """Whether ``node`` is there at the start: in the kitchen, a free utensil, or (when the kitchen
        says so) an object no unit makes."""
        known = self._available.get(node)
        if known is None:
            known = self.kitchen.has(node) or (self.kitchen.leaf_available(node) and not self.foon.is_produced(node))
            self._available[node] = known
        return known

    def lookup(self, motion: str) -> CostLookup:
        found = self.motion_lookups.get(motion)
        if found is None:
            found = self.motion_lookups[motion] = self.costs.lookup(motion)
        return found

    def unit_cost(self, unit: FunctionalUnit) -> float:
        return self.lookup(unit.motion.label).cost

    def preference(self, unit: FunctionalUnit) -> float:
        if self._preference is None:
            return 0.0
        if callable(self._preference):
            return float(self._preference(unit))
        return float(self._preference.get(unit, 0.0))

    @property
    def uses_preference(self) -> bool:
        return self._preference is not None

    def candidates(self, label: str) -> list[ObjectNode]:
        """Objects whose label may name the same thing as ``label`` (by normaliser keys), graph order."""
        names = self.kitchen.normaliser
        if self._by_label is None:
            by_text: dict[str, dict[ObjectNode, None]] = {}
            for unit in self.foon:
                for node in (*unit.inputs, *unit.outputs):
                    by_text.setdefault(node.label, {})[node] = None
            index: dict[str, list[ObjectNode]] = {}
            for text, nodes in by_text.items():
                for key in names.keys(text):
                    index.setdefault(key, []).extend(nodes)
            self._by_label = index
        found: dict[ObjectNode, None] = {}
        for key in names.keys(label):
            found.update(dict.fromkeys(self._by_label.get(key, ())))
        return list(found)

    # -- the part a goal depends on -------------------------------------------------------------
    def local(self, goals: Iterable[ObjectNode]) -> LocalGraph:
        """The objects and units ``goals`` may depend on, backwards through producers, stopping at
        available objects."""
        local = LocalGraph()
        foon = self.foon
        unit_ids: dict[int, int] = {}
        stack = [local.object_id(node, self.is_available(node)) for node in goals]
        expanded: set[int] = set()
        while stack:
            obj = stack.pop()
            if obj in expanded or local.available[obj]:
                continue
            expanded.add(obj)
            for position in foon.producer_indices(local.objects[obj]):
                if position in unit_ids:
                    continue
                unit = foon.unit_at(position)
                index = unit_ids[position] = len(local.units)
                local.units.append(unit)
                local.positions.append(position)
                ins = tuple(dict.fromkeys(local.object_id(n, self.is_available(n)) for n in unit.inputs))
                outs = tuple(dict.fromkeys(local.object_id(n, self.is_available(n)) for n in unit.outputs))
                local.inputs.append(ins)
                local.outputs.append(outs)
                local.unit_cost.append(self.unit_cost(unit))
                local.preference.append(self.preference(unit))
                for i in ins:
                    local.consumers[i].append(index)
                    stack.append(i)
                for o in outs:
                    local.producers[o].append(index)
        return local

    def uncosted_motions(self, units: Iterable[FunctionalUnit]) -> tuple[str, ...]:
        """Motions of these units priced by the missing-motion policy rather than by the table."""
        return tuple(sorted({u.motion.label for u in units if self.lookup(u.motion.label).entry is None}))


def compile_search_graph(
    foon: Foon,
    kitchen: Kitchen | None = None,
    costs: CostModel | None = None,
    *,
    preference: Preference | None = None,
) -> SearchGraph:
    """A :class:`SearchGraph` over ``foon``, with its label index built (one pass over the graph) and
    every motion priced, so a cost model that refuses unknown motions fails here rather than in the
    middle of a search."""
    graph = SearchGraph(foon, kitchen, costs, preference=preference)
    for motion in foon.motions():
        graph.lookup(motion)
    graph.candidates("")
    return graph


def first_unexecutable_step(tree: TaskTree, is_available: Callable[[ObjectNode], bool]) -> int | None:
    """The index of the first step with an input neither available nor made by an earlier step, or None.

    Examples
    --------
    >>> from foonplan.model import Motion
    >>> whole, sliced = ObjectNode("bread", ("whole",)), ObjectNode("bread", ("sliced",))
    >>> tree = TaskTree((FunctionalUnit((sliced,), Motion("toast"), (ObjectNode("toast"),)),
    ...                  FunctionalUnit((whole,), Motion("slice"), (sliced,))))
    >>> first_unexecutable_step(tree, lambda node: node == whole)
    0
    """
    made: set[ObjectNode] = set()
    for index, unit in enumerate(tree.units):
        if any(node not in made and not is_available(node) for node in unit.inputs):
            return index
        made.update(unit.outputs)
    return None
