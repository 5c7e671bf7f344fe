"""Task trees: functional units in an order a robot can execute them."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

from foonplan.errors import FoonModelError
from foonplan.model.objects import LINE_BREAKS, ObjectNode
from foonplan.model.units import FunctionalUnit


@dataclass(frozen=True)
class TaskTree:
    """An ordered list of functional units: a recipe subgraph, an LLM's answer, or a search result.

    ``goal`` is the object the tree is for and ``cost`` its total cost, when known (search results set
    both). ``name`` and ``comments`` (e.g. the ``# Source:`` lines of a text file) are annotation and
    take no part in equality.

    Examples
    --------
    >>> from foonplan.model import Motion
    >>> whole, sliced = ObjectNode("bread", ("whole",)), ObjectNode("bread", ("sliced",))
    >>> toasted = ObjectNode("bread", ("toasted",))
    >>> tree = TaskTree((FunctionalUnit((whole,), Motion("slice"), (sliced,)),
    ...                  FunctionalUnit((sliced,), Motion("toast"), (toasted,))))
    >>> tree.dependencies
    (frozenset(), frozenset({0}))
    >>> tree.parallel_layers
    ((0,), (1,))
    >>> tree.starting_objects == (whole,)
    True
    """

    units: tuple[FunctionalUnit, ...]
    goal: ObjectNode | None = None
    cost: float | None = None
    name: str | None = field(default=None, compare=False)
    comments: tuple[str, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.units, tuple):
            object.__setattr__(self, "units", tuple(self.units))
        if not isinstance(self.comments, tuple):
            object.__setattr__(self, "comments", tuple(self.comments))
        for comment in self.comments:
            if set(comment) & LINE_BREAKS:
                raise FoonModelError(f"a comment cannot span lines: {comment!r}", code="model.bad-comment")

    def __len__(self) -> int:
        return len(self.units)

    @cached_property
    def dependencies(self) -> tuple[frozenset[int], ...]:
        """For each step, the earlier steps that produce one of its inputs (the latest producer of each).

        Steps with no dependency path between them may run in parallel.
        """
        last_producer: dict[ObjectNode, int] = {}
        result: list[frozenset[int]] = []
        for index, unit in enumerate(self.units):
            result.append(frozenset(last_producer[n] for n in unit.inputs if n in last_producer))
            for node in unit.outputs:
                last_producer[node] = index
        return tuple(result)

    @cached_property
    def parallel_layers(self) -> tuple[tuple[int, ...], ...]:
        """Steps grouped by depth in the dependency DAG: every step of a layer may run at the same time."""
        depth: list[int] = []
        for deps in self.dependencies:
            depth.append(1 + max((depth[d] for d in deps), default=-1))
        layers: dict[int, list[int]] = {}
        for index, level in enumerate(depth):
            layers.setdefault(level, []).append(index)
        return tuple(tuple(layers[level]) for level in sorted(layers))

    @cached_property
    def objects(self) -> frozenset[ObjectNode]:
        return frozenset(n for unit in self.units for n in (*unit.inputs, *unit.outputs))

    @cached_property
    def starting_objects(self) -> tuple[ObjectNode, ...]:
        """Inputs that no earlier step makes, in order of first use: what the tree starts from."""
        made: set[ObjectNode] = set()
        found: dict[ObjectNode, None] = {}
        for unit in self.units:
            found.update((node, None) for node in unit.inputs if node not in made)
            made.update(unit.outputs)
        return tuple(found)

    @cached_property
    def final_outputs(self) -> tuple[ObjectNode, ...]:
        """Outputs that no later step consumes, in order of appearance (the dishes, usually)."""
        consumed_later: set[ObjectNode] = set()
        finals: list[ObjectNode] = []
        for unit in reversed(self.units):
            for node in reversed(unit.outputs):
                if node not in consumed_later and node not in finals:
                    finals.append(node)
            consumed_later.update(unit.inputs)
        return tuple(reversed(finals))
