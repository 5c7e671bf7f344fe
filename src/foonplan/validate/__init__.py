"""Validation: findings with stable codes for units and trees, and the state-transition model.

Validation reports; it never drops anything itself (the mini-FOON decides what to keep).
"""

from foonplan.validate.checks import (
    ValidationContext,
    foon_vocabulary,
    validate_answer,
    validate_tree,
    validate_unit,
)
from foonplan.validate.findings import CODES, Finding, Severity, ValidationReport, finding_from_format_error
from foonplan.validate.transitions import TransitionModel, same_object_pairs

__all__ = [
    "CODES",
    "Finding",
    "Severity",
    "TransitionModel",
    "ValidationContext",
    "ValidationReport",
    "finding_from_format_error",
    "foon_vocabulary",
    "same_object_pairs",
    "validate_answer",
    "validate_tree",
    "validate_unit",
]
