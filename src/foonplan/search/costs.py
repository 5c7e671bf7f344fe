"""Robot cost models: a cost in [0, 1] per motion (higher = harder for this robot to execute).

A cost model is a motion → cost table plus an explicit policy for motions the table lacks: price
them at ``missing_cost`` (default 1.0, the hardest, so an unknown motion is never preferred), or
refuse them (``missing_cost=None``: a :class:`~foonplan.errors.SearchError` names the motion).
Retrievals report every motion that was priced by the policy rather than by the table.

Motion names are looked up exactly first, then by a key that ignores case, spaces, hyphens,
underscores and FOON's trailing ``*`` marker, so ``pour*`` and ``scoop and pour`` find ``pour`` and
``scoop-and-pour``.
"""

from __future__ import annotations

import functools
import json
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from foonplan.errors import FoonFormatError, SearchError
from foonplan.formats import read_json_file

_KEY_DROPS = re.compile(r"[\s\-_*]+")

#: Robot profiles shipped with foonplan: name → file in ``foonplan/search/profiles``.
ROBOT_PROFILES: dict[str, str] = {
    "one-arm": "one_arm.json",
    "two-arms": "two_arms.json",
    "appliance-cell": "appliance_cell.json",
}


def motion_key(motion: str) -> str:
    """The lookup key of a motion name.

    Examples
    --------
    >>> motion_key("Pick-and-Place*") == motion_key("pick and place")
    True
    """
    return _KEY_DROPS.sub("", motion.lower())


@dataclass(frozen=True)
class CostLookup:
    """How one motion was priced: its cost and the table entry used (None: the missing-motion policy)."""

    motion: str
    cost: float
    entry: str | None


@dataclass(frozen=True)
class CostModel:
    """A motion → cost table for one robot, with a policy for motions it lacks.

    Examples
    --------
    >>> model = CostModel({"pour": 0.1, "slice": 0.85}, name="demo")
    >>> model.cost("pour*"), model.cost("juggle")
    (0.1, 1.0)
    >>> CostModel({"pour": 0.1}, missing_cost=None).cost("juggle")
    Traceback (most recent call last):
    ...
    foonplan.errors.SearchError: motion 'juggle' has no cost in cost model 'custom' and its policy refuses unknown \
motions (missing_cost=None)
    """

    costs: Mapping[str, float]
    name: str = "custom"
    description: str = ""
    missing_cost: float | None = 1.0
    _index: dict[str, str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for motion, value in self.costs.items():
            _check_cost(value, f"cost of motion {motion!r} in cost model {self.name!r}")
        if self.missing_cost is not None:
            _check_cost(self.missing_cost, f"missing-motion cost of cost model {self.name!r}")
        index: dict[str, str] = {}
        for motion in self.costs:
            index.setdefault(motion_key(motion), motion)
        object.__setattr__(self, "_index", index)

    def lookup(self, motion: str) -> CostLookup:
        if motion in self.costs:
            return CostLookup(motion, float(self.costs[motion]), motion)
        entry = self._index.get(motion_key(motion))
        if entry is not None:
            return CostLookup(motion, float(self.costs[entry]), entry)
        if self.missing_cost is None:
            raise SearchError(
                f"motion {motion!r} has no cost in cost model {self.name!r} and its policy refuses "
                "unknown motions (missing_cost=None)"
            )
        return CostLookup(motion, self.missing_cost, None)

    def cost(self, motion: str) -> float:
        return self.lookup(motion).cost


def _check_cost(value: object, what: str) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise SearchError(f"{what} must be a number, got {value!r}")
    if not 0.0 <= float(value) <= 1.0:
        raise SearchError(f"{what} must be in [0, 1], got {value}")


@functools.cache
def _packaged_motion_classes() -> Mapping[str, str]:
    text = resources.files("foonplan.search").joinpath("profiles/motion_classes.json").read_text(encoding="utf-8")
    classes: dict[str, str] = {}
    for name, motions in json.loads(text).items():
        if not name.startswith("_"):
            for motion in motions:
                classes[motion] = name
    return MappingProxyType(classes)


def motion_classes() -> Mapping[str, str]:
    """foonplan's grouping of FOON motions by what they ask of a robot: motion → class (``transfer``,
    ``pour``, ``mix``, ``cut``, …). Robot profiles price classes; the PDDL compiler expands them."""
    return _packaged_motion_classes()


def cost_model_from_data(data: Any, *, source: str = "<data>") -> CostModel:
    """A cost model from decoded JSON: a flat ``{motion: cost}`` table, or a profile.

    A profile is ``{"name", "description", "classes": {class: cost}, "overrides": {motion: cost},
    "costs": {motion: cost}, "missing": cost | null}``; classes are those of foonplan's
    ``motion_classes.json``, and ``costs``/``overrides`` win over class costs.
    """
    if not isinstance(data, dict):
        raise FoonFormatError("a cost file must be a JSON object", code="costs.shape", source=source, json_path="$")
    try:
        if "classes" not in data and "costs" not in data:
            return CostModel({str(k): v for k, v in data.items()}, name=Path(source).stem)
        table: dict[str, float] = {}
        classes = data.get("classes", {})
        known = set(motion_classes().values())
        unknown = sorted(set(classes) - known)
        if unknown:
            raise FoonFormatError(
                f"unknown motion class(es) {unknown}; expected some of {sorted(known)}",
                code="costs.class",
                source=source,
                json_path="$.classes",
            )
        for motion, motion_class in motion_classes().items():
            if motion_class in classes:
                table[motion] = classes[motion_class]
        table.update(data.get("costs", {}))
        table.update(data.get("overrides", {}))
        return CostModel(
            table,
            name=str(data.get("name", Path(source).stem)),
            description=str(data.get("description", "")),
            missing_cost=data.get("missing", 1.0),
        )
    except SearchError as error:
        raise FoonFormatError(str(error), code="costs.value", source=source) from error


def load_cost_model(path: str | Path) -> CostModel:
    """Read a cost file (flat table or profile)."""
    path = Path(path)
    data = read_json_file(path)
    return cost_model_from_data(data, source=str(path))


def robot_profile(name: str) -> CostModel:
    """One of the shipped :data:`ROBOT_PROFILES`."""
    try:
        filename = ROBOT_PROFILES[name]
    except KeyError:
        raise SearchError(f"unknown robot profile {name!r}; expected one of {', '.join(ROBOT_PROFILES)}") from None
    text = resources.files("foonplan.search").joinpath(f"profiles/{filename}").read_text(encoding="utf-8")
    return cost_model_from_data(json.loads(text), source=filename)


def uniform_costs(cost: float = 1.0) -> CostModel:
    """Every motion costs the same: retrieval then minimises the number of steps."""
    return CostModel({}, name=f"uniform-{cost:g}", missing_cost=cost)
