"""Kitchens: what is available before the first step."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from foonplan.errors import FoonFormatError
from foonplan.formats import read_json_file
from foonplan.formats.foon_json import decode_object
from foonplan.model import ObjectNode, TaskTree
from foonplan.names import NameNormaliser, state_key

ObjectMatchKey = tuple[str, frozenset[str], frozenset[str], str | None]


def _match_key(node: ObjectNode, names: NameNormaliser) -> ObjectMatchKey:
    return (
        names.key(node.label),
        frozenset(state_key(s) for s in node.states),
        frozenset(names.key(i) for i in node.ingredients),
        names.key(node.container) if node.container is not None else None,
    )


@dataclass(frozen=True)
class Kitchen:
    """What a robot has at the start.

    An object is available when it is one of ``objects`` (compared after name normalisation: same
    label, same states, same ingredients, same container), or when it is a utensil (a label in
    ``utensils``, not in ``missing_utensils``) holding no ingredients (an empty bowl, a knife: a bowl
    of salt is something to make), or, when ``leaves_available`` is set, when no unit of the graph
    produces it and it holds at most ``leaf_max_ingredients`` ingredients (no limit when None). An
    LLM tree that forgets a step leaves a mixture ("a bowl of banana, milk and yogurt") that nothing
    makes; with a limit of 1 such a leaf is not taken as given, while an item in its packaging
    ("a carton of cream") still is.

    Examples
    --------
    >>> kitchen = Kitchen(objects=(ObjectNode("tomato", ("whole",)),), utensils=frozenset({"knife", "bowl"}))
    >>> kitchen.has(ObjectNode("Tomatoes", ("whole",))), kitchen.has(ObjectNode("bowl", ingredients=("salt",)))
    (True, False)
    """

    objects: tuple[ObjectNode, ...] = ()
    utensils: frozenset[str] = frozenset()
    missing_utensils: frozenset[str] = frozenset()
    leaves_available: bool = True
    normaliser: NameNormaliser = field(default_factory=NameNormaliser, compare=False, repr=False)
    leaf_max_ingredients: int | None = None
    _keys: frozenset[ObjectMatchKey] = field(init=False, repr=False, compare=False)
    _label_keys: frozenset[str] = field(init=False, repr=False, compare=False)
    _utensil_keys: frozenset[str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "objects", tuple(self.objects))
        names = self.normaliser
        keys = frozenset(_match_key(node, names) for node in self.objects)
        object.__setattr__(self, "_keys", keys)
        object.__setattr__(self, "_label_keys", frozenset(key[0] for key in keys))
        missing = {names.key(label) for label in self.missing_utensils}
        object.__setattr__(self, "_utensil_keys", frozenset(names.key(label) for label in self.utensils) - missing)

    def has(self, node: ObjectNode) -> bool:
        """Whether ``node`` is available from the start (``leaves_available`` aside, which needs a graph)."""
        label = self.normaliser.key(node.label)
        if not node.ingredients and label in self._utensil_keys:
            return True
        return label in self._label_keys and _match_key(node, self.normaliser) in self._keys

    def leaf_available(self, node: ObjectNode) -> bool:
        """Whether ``node``, if no unit makes it, counts as available."""
        if not self.leaves_available:
            return False
        return self.leaf_max_ingredients is None or len(node.ingredients) <= self.leaf_max_ingredients

    def with_objects(self, extra: Iterable[ObjectNode]) -> Kitchen:
        """This kitchen with more objects available (duplicates dropped)."""
        return replace(self, objects=tuple(dict.fromkeys((*self.objects, *extra))))


def kitchen_from_data(data: Any, *, source: str = "<data>", utensils: Iterable[str] = ()) -> Kitchen:
    """A kitchen from decoded JSON: a list of objects, or ``{"objects": [...], "missing_utensils": [...],
    "leaves_available": bool}``. ``utensils`` (usually the knowledge base's) are available unless missing.

    A kitchen file lists what there is, so objects no unit produces are *not* available unless the file
    says ``"leaves_available": true``.
    """
    options: dict[str, Any] = {}
    if isinstance(data, list):
        items = data
    elif isinstance(data, dict):
        unknown = sorted(set(data) - {"objects", "missing_utensils", "leaves_available", "utensils"})
        if unknown:
            raise FoonFormatError(
                f"unexpected key(s) {unknown} in kitchen; expected objects, utensils, missing_utensils, "
                "leaves_available",
                code="kitchen.unknown-key",
                source=source,
                json_path="$",
            )
        items = data.get("objects", [])
        options = data
    else:
        raise FoonFormatError("a kitchen must be a JSON list or object", code="kitchen.shape", source=source)
    objects = tuple(
        decode_object(
            {k: v for k, v in item.items() if k != "id"} if isinstance(item, dict) else item,
            json_path=f"$.objects[{i}]" if isinstance(data, dict) else f"$[{i}]",
            source=source,
        )
        for i, item in enumerate(items)
    )
    return Kitchen(
        objects,
        utensils=frozenset(utensils) | frozenset(options.get("utensils", [])),
        missing_utensils=frozenset(options.get("missing_utensils", [])),
        leaves_available=bool(options.get("leaves_available", False)),
    )


def load_kitchen(path: str | Path, *, utensils: Iterable[str] = ()) -> Kitchen:
    path = Path(path)
    data = read_json_file(path)
    return kitchen_from_data(data, source=str(path), utensils=utensils)


def starting_objects(trees: Iterable[TaskTree]) -> tuple[ObjectNode, ...]:
    """Objects each tree starts from: inputs of a step that no earlier step of the same tree made.

    For the FOON recipes these are what each video's cook had at hand (produce in its packet, a pan on
    the stove); together they make the default kitchen of the universal FOON.
    """
    return tuple(dict.fromkeys(node for tree in trees for node in tree.starting_objects))


def recipe_kitchen(trees: Iterable[TaskTree], utensils: Iterable[str] = ()) -> Kitchen:
    """The kitchen in which every given recipe can be cooked: their starting objects, the utensils,
    and (as always by default) anything no unit makes."""
    return Kitchen(starting_objects(trees), utensils=frozenset(utensils), leaves_available=True)
