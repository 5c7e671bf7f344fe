"""Findings: what a validator found, with a stable code, a severity, the unit and a message."""

from __future__ import annotations

import enum
from collections import Counter
from dataclasses import dataclass

from foonplan.errors import FoonFormatError
from foonplan.model import Source


class Severity(enum.StrEnum):
    ERROR = "error"  # the unit cannot be used (the mini-FOON drops it)
    WARNING = "warning"  # usable, but worth a look (an invented name, an unused output)


#: Every finding code, with its severity and what it means. Codes are stable: reports, tests and
#: scripts may rely on them.
CODES: dict[str, tuple[Severity, str]] = {
    "syntax.unreadable": (Severity.ERROR, "the unit (or the rest of the answer) could not be read at all"),
    "syntax.no-inputs": (Severity.ERROR, "the unit has no input objects"),
    "syntax.no-outputs": (Severity.ERROR, "the unit has no output objects"),
    "syntax.no-motion": (Severity.ERROR, "the unit has no motion, or more than one"),
    "syntax.no-label": (Severity.ERROR, "an object has no label"),
    "syntax.bad-field": (Severity.ERROR, "a field has the wrong type or an unexpected key"),
    "syntax.missing-state": (Severity.ERROR, "an object that is not a utensil has no state"),
    "logic.impossible-transition": (Severity.ERROR, "an ingredient changes state in a way never seen in FOON"),
    "logic.ingredient-from-nowhere": (
        Severity.ERROR,
        "an output holds an ingredient that no input is, holds, or this unit makes (a drink from an empty glass)",
    ),
    "tree.input-made-later": (Severity.ERROR, "an input is only made by a later step"),
    "tree.unavailable-input": (Severity.ERROR, "an input is neither in the kitchen nor made by an earlier step"),
    "tree.goal-not-made": (Severity.ERROR, "no step makes the goal"),
    "tree.unused-output": (Severity.WARNING, "an output no later step uses (and not the goal)"),
    "unknown.label": (Severity.WARNING, "a label FOON does not know"),
    "unknown.state": (Severity.WARNING, "a state FOON does not know"),
    "unknown.motion": (Severity.WARNING, "a motion FOON does not know"),
}

# Format-reader codes (foonplan.formats) and the finding each becomes.
_FORMAT_CODES = {
    "no-inputs": "syntax.no-inputs",
    "no-outputs": "syntax.no-outputs",
    "no-motion": "syntax.no-motion",
    "two-motions": "syntax.no-motion",
    "empty-motion": "syntax.no-motion",
    "missing-label": "syntax.no-label",
    "empty-label": "syntax.no-label",
    "empty": "syntax.no-label",
}


@dataclass(frozen=True)
class Finding:
    """One problem: ``code`` (see :data:`CODES`), the unit's index in its tree (None for the whole
    tree), a message naming the objects involved, and where the unit was read."""

    code: str
    message: str
    unit_index: int | None = None
    source: Source | None = None
    detail: str = ""

    def __post_init__(self) -> None:
        if self.code not in CODES:
            raise ValueError(f"unknown finding code {self.code!r}")

    @property
    def severity(self) -> Severity:
        return CODES[self.code][0]

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    def __str__(self) -> str:
        where = f"unit {self.unit_index}" if self.unit_index is not None else "tree"
        return f"{self.severity}: {self.code} ({where}): {self.message}"


def finding_from_format_error(error: FoonFormatError) -> Finding:
    """The finding for a unit the reader could not build (it never reached the model)."""
    kind = error.code.split(".", 1)[-1]
    code = _FORMAT_CODES.get(kind)
    if code is None:
        code = "syntax.unreadable" if kind in {"syntax", "not-a-list"} else "syntax.bad-field"
    source = Source(error.source or "<string>", error.unit_index, error.line) if error.source else None
    return Finding(code, error.message, error.unit_index, source, detail=f"{error.location} [{error.code}]")


@dataclass(frozen=True)
class ValidationReport:
    """All findings for one tree (or one unit), in unit order."""

    findings: tuple[Finding, ...] = ()
    units: int = 0

    @property
    def errors(self) -> tuple[Finding, ...]:
        return tuple(f for f in self.findings if f.is_error)

    @property
    def warnings(self) -> tuple[Finding, ...]:
        return tuple(f for f in self.findings if not f.is_error)

    @property
    def ok(self) -> bool:
        return not self.errors

    def rejected_units(self, *, codes: frozenset[str] | None = None) -> frozenset[int]:
        """Indexes of units with an error finding (restricted to ``codes`` when given)."""
        return frozenset(
            f.unit_index for f in self.errors if f.unit_index is not None and (codes is None or f.code in codes)
        )

    def counts(self) -> Counter[str]:
        return Counter(f.code for f in self.findings)

    def for_unit(self, index: int) -> tuple[Finding, ...]:
        return tuple(f for f in self.findings if f.unit_index == index)

    def merged(self, other: ValidationReport) -> ValidationReport:
        findings = sorted((*self.findings, *other.findings), key=_order)
        return ValidationReport(tuple(findings), max(self.units, other.units))


def _order(finding: Finding) -> tuple[int, int]:
    return (finding.unit_index if finding.unit_index is not None else 1 << 30, 0)
