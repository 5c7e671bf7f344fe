"""foonplan's data model: plain, immutable, hashable values and the graph that holds them.

This package imports nothing from foonplan except :mod:`foonplan.errors`.
"""

from foonplan.model.graph import Foon
from foonplan.model.objects import ObjectKey, ObjectNode, TextState, describe_object
from foonplan.model.tree import TaskTree
from foonplan.model.units import FunctionalUnit, Motion, Source, UnitKey

__all__ = [
    "Foon",
    "FunctionalUnit",
    "Motion",
    "ObjectKey",
    "ObjectNode",
    "Source",
    "TaskTree",
    "TextState",
    "UnitKey",
    "describe_object",
]
