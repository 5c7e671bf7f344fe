"""The mini-FOON: the valid units of N sampled task trees for one recipe, merged, with their support."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

from foonplan.formats import LenientRead
from foonplan.model import Foon, FunctionalUnit, Motion, ObjectNode, Source
from foonplan.names import NameNormaliser, state_key
from foonplan.validate import Finding, ValidationContext, ValidationReport, validate_answer

#: Finding codes (by prefix) that keep a unit out of the mini-FOON: every syntax and logic error. Tree
#: findings (order, unused outputs) do not: the mini-FOON is a graph, searched again anyway.
DROP_PREFIXES: tuple[str, ...] = ("syntax.", "logic.")
#: The paper's own checks only: syntax errors and impossible state transitions.
PAPER_DROP_PREFIXES: tuple[str, ...] = ("syntax.", "logic.impossible-transition")


@dataclass(frozen=True)
class Sample:
    """One sampled answer: its name (``sample 1``…) and what could be read from it."""

    name: str
    read: LenientRead


@dataclass(frozen=True)
class RejectedUnit:
    """A unit kept out of the mini-FOON: which sample, which unit, and every reason."""

    sample: str
    unit_index: int | None
    unit: FunctionalUnit | None  # None when the unit could not even be read
    findings: tuple[Finding, ...]
    drop: tuple[str, ...] = DROP_PREFIXES

    @property
    def codes(self) -> tuple[str, ...]:
        """The codes that kept the unit out (other findings about it are in ``findings`` too)."""
        return tuple(dict.fromkeys(f.code for f in self.findings if f.is_error and f.code.startswith(self.drop)))

    @property
    def reasons(self) -> tuple[str, ...]:
        """What is wrong with the unit, one message per error finding."""
        return tuple(f.message for f in self.findings if f.is_error)


def normalise_object(node: ObjectNode, names: NameNormaliser) -> ObjectNode:
    """The object with normalised label, ingredients and container, and lower-cased states."""
    return ObjectNode(
        names.normalise(node.label),
        tuple(state_key(s) for s in node.states),
        tuple(names.normalise(i) for i in node.ingredients),
        names.normalise(node.container) if node.container is not None else None,
        in_motion=node.in_motion,
        category=node.category,
    )


def normalise_unit(unit: FunctionalUnit, names: NameNormaliser) -> FunctionalUnit:
    """The unit with every object normalised (so that samples spelling a name differently agree)."""
    return FunctionalUnit(
        tuple(normalise_object(n, names) for n in unit.inputs),
        Motion(" ".join(unit.motion.label.lower().split()), time=unit.motion.time),
        tuple(normalise_object(n, names) for n in unit.outputs),
        source=unit.source,
    )


@dataclass(frozen=True)
class MiniFoon:
    """The merged graph of the samples' valid units.

    ``foon`` holds each distinct unit once; its sources are the samples it came from, so
    :meth:`support` is how many samples agree on it. ``reports`` has each sample's validation,
    ``rejected`` every unit left out and why.
    """

    foon: Foon
    samples: tuple[str, ...]
    reports: dict[str, ValidationReport]
    rejected: tuple[RejectedUnit, ...]
    read_units: int

    def support(self, unit: FunctionalUnit) -> int:
        return self.foon.support(unit)

    def rejected_by_code(self) -> dict[str, int]:
        """How many units each finding code kept out (a unit with two codes counts for both)."""
        return dict(Counter(code for r in self.rejected for code in r.codes))

    def leaves(self) -> list[ObjectNode]:
        """Objects no unit of the mini-FOON makes: what its trees start from."""
        return [node for node in self.foon.objects() if not self.foon.is_produced(node)]


def build_mini_foon(
    samples: Sequence[Sample],
    context: ValidationContext,
    *,
    normaliser: NameNormaliser | None = None,
    drop: tuple[str, ...] = DROP_PREFIXES,
) -> MiniFoon:
    """Merge the samples: validate each, keep the units without errors whose codes start with one of
    ``drop`` (default: every syntax and logic error; :data:`PAPER_DROP_PREFIXES` for the paper's
    checks only), normalise their names, and add them to one graph (duplicates merge; each unit
    remembers its samples).

    Examples
    --------
    See ``tests/test_merge.py``: two samples that differ only in plural forms give one unit with
    support 2.
    """
    names = normaliser or context.normaliser
    foon = Foon(name="mini-FOON")
    reports: dict[str, ValidationReport] = {}
    rejected: list[RejectedUnit] = []
    read_units = 0
    for sample in samples:
        report = validate_answer(sample.read, context)
        reports[sample.name] = report
        dropping = {f.unit_index for f in report.errors if f.code.startswith(drop)}
        unreadable = [e.unit_index for e in sample.read.errors]
        for index in sorted(i for i in unreadable if i is not None):
            rejected.append(RejectedUnit(sample.name, index, None, report.for_unit(index), drop))
        if None in unreadable:
            rejected.append(
                RejectedUnit(sample.name, None, None, tuple(f for f in report.findings if f.unit_index is None), drop)
            )
        for position, unit in enumerate(sample.read.tree.units):
            read_units += 1
            index = unit.source.unit_index if unit.source and unit.source.unit_index is not None else position
            if index in dropping:
                rejected.append(RejectedUnit(sample.name, index, unit, report.for_unit(index), drop))
                continue
            normal = normalise_unit(unit, names)
            foon.add(
                FunctionalUnit(
                    normal.inputs,
                    normal.motion,
                    normal.outputs,
                    source=Source(sample.name, index, unit.source.line if unit.source else None),
                )
            )
    return MiniFoon(foon, tuple(s.name for s in samples), reports, tuple(rejected), read_units)
