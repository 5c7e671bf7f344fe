"""Which physical-state changes FOON has seen: the logic check on LLM units.

The model is a set of (from state, to state) pairs, built from two sources:

* the 111 FOON subgraphs themselves: in each unit, an object of the same label in the inputs and the
  outputs whose states differ contributes every (removed state, added state) pair, and
  (None, added state) when it gained a state without losing one;
* ``foon/transitions/physical_state.json``: sequences of states one ingredient went through; every
  ordered pair of a sequence (earlier, later) is a seen transition (a unit may skip steps).

The pairs are not closed transitively: FOON's sequences, chained, lead from nearly any state to any
other (``sliced`` back to ``whole`` among them), so only transitions seen as such count.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from foonplan.model import FunctionalUnit, ObjectNode
from foonplan.names import NameNormaliser, state_key

Pair = tuple[str | None, str]


@dataclass(frozen=True)
class TransitionModel:
    """Seen state changes, by source; ``allowed`` is their union.

    Examples
    --------
    >>> model = TransitionModel.from_state_sequences([("whole", "sliced", "diced")])
    >>> model.explains(frozenset({"whole"}), frozenset({"diced"}))
    True
    >>> model.explains(frozenset({"sliced"}), frozenset({"whole"}))
    False
    >>> model.explains(frozenset({"sliced"}), frozenset({"sliced"}))
    True
    """

    from_subgraphs: frozenset[Pair] = frozenset()
    from_sequences: frozenset[Pair] = frozenset()
    allowed: frozenset[Pair] = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "allowed", self.from_subgraphs | self.from_sequences)

    @classmethod
    def from_state_sequences(cls, sequences: Iterable[Iterable[str]]) -> TransitionModel:
        pairs: set[Pair] = set()
        for sequence in sequences:
            states = [state_key(s) for s in sequence]
            for i, earlier in enumerate(states):
                for later in states[i + 1 :]:
                    if earlier != later:
                        pairs.add((earlier, later))
        return cls(from_sequences=frozenset(pairs))

    @classmethod
    def from_foon_units(
        cls, units: Iterable[FunctionalUnit], *, utensils: frozenset[str], normaliser: NameNormaliser
    ) -> TransitionModel:
        pairs: set[Pair] = set()
        for unit in units:
            for before, after in same_object_pairs(unit, utensils, normaliser):
                removed, added = state_change(before, after)
                sources: set[str | None] = set(removed) if removed else {None}
                pairs.update((old, new) for new in added for old in sources)
        return cls(from_subgraphs=frozenset(pairs))

    def combined(self, other: TransitionModel) -> TransitionModel:
        return TransitionModel(self.from_subgraphs | other.from_subgraphs, self.from_sequences | other.from_sequences)

    def explains(self, before: frozenset[str], after: frozenset[str]) -> bool:
        """Whether going from states ``before`` to ``after`` is a change FOON has seen.

        An unchanged set of states is always fine, and so is losing states. Every state gained must
        come from one of the states lost (or from nothing, when none was lost) by a seen transition.
        """
        removed = {state_key(s) for s in before} - {state_key(s) for s in after}
        added = {state_key(s) for s in after} - {state_key(s) for s in before}
        sources: set[str | None] = set(removed) if removed else {None}
        return all(any((old, new) in self.allowed for old in sources) for new in added)

    def unexplained(self, before: frozenset[str], after: frozenset[str]) -> list[str]:
        """The gained states no seen transition explains (see :meth:`explains`)."""
        removed = {state_key(s) for s in before} - {state_key(s) for s in after}
        added = sorted({state_key(s) for s in after} - {state_key(s) for s in before})
        sources: set[str | None] = set(removed) if removed else {None}
        return [new for new in added if not any((old, new) in self.allowed for old in sources)]


def state_change(before: ObjectNode, after: ObjectNode) -> tuple[set[str], set[str]]:
    old = {state_key(s) for s in before.states}
    new = {state_key(s) for s in after.states}
    return old - new, new - old


def same_object_pairs(
    unit: FunctionalUnit, utensils: frozenset[str], normaliser: NameNormaliser
) -> list[tuple[ObjectNode, ObjectNode]]:
    """(input, output) pairs that are the same ingredient before and after the motion.

    Utensils are left out. When a label occurs more than once on a side, each input is paired with
    the output of that label sharing most of its states.
    """
    pairs: list[tuple[ObjectNode, ObjectNode]] = []
    utensil_keys = {normaliser.key(u) for u in utensils}
    for before in unit.inputs:
        key = normaliser.key(before.label)
        if key in utensil_keys:
            continue
        candidates = [after for after in unit.outputs if normaliser.key(after.label) == key]
        if candidates:
            best = max(candidates, key=lambda after: len(set(after.states) & set(before.states)))
            pairs.append((before, best))
    return pairs
