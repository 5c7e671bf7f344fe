"""Merging: the mini-FOON of N sampled trees, and the super-FOON with node consolidation."""

from foonplan.merge.mini_foon import (
    DROP_PREFIXES,
    PAPER_DROP_PREFIXES,
    MiniFoon,
    RejectedUnit,
    Sample,
    build_mini_foon,
    normalise_object,
    normalise_unit,
)
from foonplan.merge.super_foon import Consolidation, Consolidator, SuperFoon, build_super_foon

__all__ = [
    "DROP_PREFIXES",
    "PAPER_DROP_PREFIXES",
    "Consolidation",
    "Consolidator",
    "MiniFoon",
    "RejectedUnit",
    "Sample",
    "SuperFoon",
    "build_mini_foon",
    "build_super_foon",
    "normalise_object",
    "normalise_unit",
]
