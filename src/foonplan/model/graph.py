"""The FOON graph: a set of functional units with indexes from objects to the units around them."""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence

from foonplan.model.objects import ObjectNode
from foonplan.model.units import FunctionalUnit, Source

_NONE: tuple[int, ...] = ()


class Foon:
    """A functional object-oriented network: functional units, deduplicated, with provenance.

    Adding a unit equal to one already present (see :class:`FunctionalUnit` for what equal means)
    keeps the first copy and records the new copy's :class:`Source`, so each unit knows every file or
    sample it came from; :meth:`support` counts those documents. Objects are indexed to the units that
    produce them (have them as output) and consume them (have them as input).

    Units and objects are immutable values; a ``Foon`` is the container that grows as they are added.

    Examples
    --------
    >>> from foonplan.model import Motion
    >>> whole = ObjectNode("onion", ("whole",))
    >>> chopped = ObjectNode("onion", ("chopped",))
    >>> foon = Foon()
    >>> foon.add(FunctionalUnit((whole,), Motion("chop"), (chopped,), source=Source("sample 1")))
    True
    >>> foon.add(FunctionalUnit((whole,), Motion("chop"), (chopped,), source=Source("sample 2")))
    False
    >>> len(foon), foon.support(foon.units[0])
    (1, 2)
    >>> [str(unit.motion) for unit in foon.producers(chopped)]
    ['chop']
    """

    __slots__ = ("_consumers", "_index", "_producers", "_sources", "_units", "name")

    def __init__(self, units: Iterable[FunctionalUnit] = (), *, name: str | None = None) -> None:
        self.name = name
        self._units: list[FunctionalUnit] = []
        self._index: dict[FunctionalUnit, int] = {}
        self._sources: list[list[Source]] = []
        self._producers: dict[ObjectNode, list[int]] = {}
        self._consumers: dict[ObjectNode, list[int]] = {}
        self.add_all(units)

    # -- building -------------------------------------------------------------------------------
    def add(self, unit: FunctionalUnit, *, sources: Iterable[Source] = ()) -> bool:
        """Add ``unit``; return True when it was new. ``unit.source`` and ``sources`` join its provenance."""
        extra = list(sources)
        if unit.source is not None:
            extra.insert(0, unit.source)
        return self._add_with_sources(unit, extra)

    def _add_with_sources(self, unit: FunctionalUnit, extra: list[Source]) -> bool:
        index = self._index.get(unit)
        if index is not None:
            known = self._sources[index]
            known.extend(source for source in extra if source not in known)
            return False
        index = len(self._units)
        self._units.append(unit)
        self._index[unit] = index
        self._sources.append(list(dict.fromkeys(extra)))
        for node in unit.inputs:
            bucket = self._consumers.setdefault(node, [])
            if not bucket or bucket[-1] != index:
                bucket.append(index)
        for node in unit.outputs:
            bucket = self._producers.setdefault(node, [])
            if not bucket or bucket[-1] != index:
                bucket.append(index)
        return True

    def add_all(self, units: Iterable[FunctionalUnit]) -> int:
        """Add every unit; return how many were new."""
        return sum(self.add(unit) for unit in units)

    def update(self, other: Foon) -> int:
        """Add every unit of ``other`` with all of its sources; return how many were new."""
        added = 0
        for unit, sources in zip(other._units, other._sources, strict=True):
            added += self._add_with_sources(unit, list(sources))
        return added

    def merge(self, *others: Foon, name: str | None = None) -> Foon:
        """A new graph with the units of this one, then of each other one, provenance combined."""
        merged = self.copy(name=name if name is not None else self.name)
        for other in others:
            merged.update(other)
        return merged

    def copy(self, *, name: str | None = None) -> Foon:
        copied = Foon(name=name if name is not None else self.name)
        copied.update(self)
        return copied

    # -- reading --------------------------------------------------------------------------------
    @property
    def units(self) -> Sequence[FunctionalUnit]:
        """The units in the order they were first added (a read-only view)."""
        return tuple(self._units)

    def objects(self) -> list[ObjectNode]:
        """Every object that is an input or an output of some unit, in order of first appearance."""
        seen: dict[ObjectNode, None] = {}
        for unit in self._units:
            seen.update(dict.fromkeys(unit.inputs))
            seen.update(dict.fromkeys(unit.outputs))
        return list(seen)

    def producers(self, node: ObjectNode) -> tuple[FunctionalUnit, ...]:
        """Units that have ``node`` among their outputs, in insertion order."""
        return tuple(self._units[i] for i in self._producers.get(node, ()))

    def consumers(self, node: ObjectNode) -> tuple[FunctionalUnit, ...]:
        """Units that have ``node`` among their inputs, in insertion order."""
        return tuple(self._units[i] for i in self._consumers.get(node, ()))

    def unit_at(self, position: int) -> FunctionalUnit:
        """The unit at ``position`` in :attr:`units` (without copying the list)."""
        return self._units[position]

    def producer_indices(self, node: ObjectNode) -> Sequence[int]:
        """Positions in :attr:`units` of the units producing ``node``: a live, read-only view (no copy)."""
        return self._producers.get(node, _NONE)

    def consumer_indices(self, node: ObjectNode) -> Sequence[int]:
        """Positions in :attr:`units` of the units consuming ``node``: a live, read-only view (no copy)."""
        return self._consumers.get(node, _NONE)

    def is_produced(self, node: ObjectNode) -> bool:
        return node in self._producers

    def index_of(self, unit: FunctionalUnit) -> int:
        """Position of ``unit`` (or an equal one) in :attr:`units`; raises KeyError when absent."""
        return self._index[unit]

    def canonical(self, unit: FunctionalUnit) -> FunctionalUnit:
        """The stored copy of a unit equal to ``unit`` (the first one added)."""
        return self._units[self._index[unit]]

    def sources(self, unit: FunctionalUnit) -> tuple[Source, ...]:
        """Every source the unit (or an equal one) was added from, first one first."""
        return tuple(self._sources[self._index[unit]])

    def support(self, unit: FunctionalUnit) -> int:
        """How many distinct documents (files, samples) contain this unit."""
        return len({source.document for source in self._sources[self._index[unit]]})

    def motions(self) -> set[str]:
        return {unit.motion.label for unit in self._units}

    def __contains__(self, unit: object) -> bool:
        return unit in self._index

    def __len__(self) -> int:
        return len(self._units)

    def __iter__(self) -> Iterator[FunctionalUnit]:
        return iter(self._units)

    def __eq__(self, other: object) -> bool:
        """Graphs are equal when they hold the same set of units (order and provenance aside)."""
        if not isinstance(other, Foon):
            return NotImplemented
        return self._index.keys() == other._index.keys()

    __hash__ = None  # type: ignore[assignment]  # mutable container

    def __repr__(self) -> str:
        name = f" {self.name!r}" if self.name else ""
        objects = len(set(self._producers) | set(self._consumers))
        return f"<Foon{name}: {len(self._units)} units, {objects} objects>"
