"""The knowledge base: the universal FOON built from the recipe subgraphs, and the tables beside it."""

from __future__ import annotations

import hashlib
import logging
import os
import pickle
import tempfile
import time
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

from foonplan import __version__
from foonplan.errors import FoonFormatError
from foonplan.formats import parse_foon_json_string_lenient, parse_foon_text_string_lenient, read_json_file
from foonplan.formats.foon_json import decode_object
from foonplan.kb.layout import DataLayout, default_cache_dir, resolve_data_dir
from foonplan.model import Foon, FunctionalUnit, Motion, ObjectNode, Source, TaskTree, TextState

logger = logging.getLogger(__name__)

SubgraphFormat = Literal["txt", "json"]

# Bump when the pickled structure changes, so old caches are never read.
_CACHE_SCHEMA = 1


@dataclass(frozen=True)
class Transitions:
    """Sequences seen in FOON: physical states an ingredient goes through, its locations, its motions."""

    physical_state: tuple[tuple[str, ...], ...] = ()
    location: tuple[tuple[str, ...], ...] = ()
    motion: tuple[tuple[str, ...], ...] = ()


@dataclass(frozen=True)
class DishCategory:
    """A dish category (``salad,salads,coleslaw,…``) and FOON objects that are dishes of it."""

    names: tuple[str, ...]
    goals: tuple[ObjectNode, ...]


@dataclass(frozen=True)
class KnowledgeBaseStats:
    recipes: int
    units: int
    objects: int
    motions: int
    states: int
    utensils: int
    rejected_units: int


@dataclass(frozen=True)
class KnowledgeBase:
    """Everything foonplan knows before any LLM speaks.

    ``foon`` is the universal FOON (all recipe subgraphs merged, each unit's provenance kept);
    ``recipes`` the subgraphs by name; ``load_errors`` the units of the subgraph files that could not be
    read (the data has a few; they are reported, the rest of each file is kept). ``missing`` names the
    optional files this data directory lacks.
    """

    data_dir: Path
    subgraph_format: SubgraphFormat
    foon: Foon
    recipes: Mapping[str, TaskTree]
    load_errors: tuple[FoonFormatError, ...]
    motion_costs: Mapping[str, float]
    utensils: frozenset[str]
    transitions: Transitions
    kitchen: tuple[ObjectNode, ...]
    default_kitchen_items: tuple[ObjectNode, ...]
    categories: tuple[DishCategory, ...]
    missing: tuple[str, ...] = ()
    digest: str = ""
    loaded_from_cache: bool = field(default=False, compare=False)

    @property
    def layout(self) -> DataLayout:
        return DataLayout(self.data_dir)

    def stats(self) -> KnowledgeBaseStats:
        objects = self.foon.objects()
        return KnowledgeBaseStats(
            recipes=len(self.recipes),
            units=len(self.foon),
            objects=len(objects),
            motions=len(self.foon.motions()),
            states=len({state for node in objects for state in node.states}),
            utensils=len(self.utensils),
            rejected_units=len(self.load_errors),
        )

    def dish_goals(self) -> dict[str, ObjectNode]:
        """The final output of each recipe (its dish), by recipe name."""
        goals: dict[str, ObjectNode] = {}
        for name, tree in self.recipes.items():
            marked = [n for unit in tree.units for n in unit.outputs if n.category is not None]
            finals = tree.final_outputs
            if marked:
                goals[name] = marked[-1]
            elif finals:
                goals[name] = finals[-1]
        return goals


def _subgraph_folder(layout: DataLayout, fmt: SubgraphFormat | Literal["auto"]) -> tuple[SubgraphFormat, Path]:
    if fmt == "auto":
        fmt = "txt" if layout.subgraphs_txt.is_dir() and any(layout.subgraphs_txt.glob("*.txt")) else "json"
    folder = layout.subgraphs_txt if fmt == "txt" else layout.subgraphs_json
    return fmt, folder


def _input_files(layout: DataLayout, folder: Path, fmt: SubgraphFormat) -> list[Path]:
    files = sorted(folder.glob(f"*.{fmt}"))
    for optional in (
        layout.motion_costs,
        layout.utensils,
        layout.kitchen,
        layout.default_kitchen_items,
        layout.recipe_categories,
        layout.transitions / "physical_state.json",
        layout.transitions / "location.json",
        layout.transitions / "motion.json",
    ):
        if optional.is_file():
            files.append(optional)
    return files


def _model_fingerprint() -> str:
    """The pickled layout of the model classes: a change to them misses every older cache."""
    classes = (ObjectNode, TextState, FunctionalUnit, Motion, Source, TaskTree, Foon)
    return ";".join(
        f"{c.__name__}:{','.join(getattr(c, '__slots__', ()) or sorted(c.__annotations__))}" for c in classes
    )


def _digest(layout: DataLayout, files: list[Path], fmt: SubgraphFormat) -> str:
    digest = hashlib.sha256(f"foonplan {__version__} schema {_CACHE_SCHEMA} {_model_fingerprint()} {fmt}\n".encode())
    for path in files:
        digest.update(str(path.relative_to(layout.root)).encode() + b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


def load_knowledge_base(
    data_dir: str | Path | None = None,
    *,
    subgraph_format: SubgraphFormat | Literal["auto"] = "auto",
    cache: bool = True,
    cache_dir: str | Path | None = None,
) -> KnowledgeBase:
    """Load the universal FOON and its tables from a data directory.

    Parameters
    ----------
    data_dir
        The data directory; when None, ``$FOONPLAN_DATA`` or the user data dir (see
        :func:`~foonplan.kb.layout.resolve_data_dir`).
    subgraph_format
        Build the FOON from the ``txt`` or the ``json`` subgraphs; ``auto`` prefers text, which keeps
        more detail (relation words, motion flags).
    cache
        Reuse (and write) a pickled copy keyed by a SHA-256 of every input file and of this version
        of foonplan, so a second load skips parsing; any change to the inputs misses the cache.
    cache_dir
        Where cached copies live (default: ``$FOONPLAN_CACHE_DIR`` or the user cache dir).
    """
    root = resolve_data_dir(data_dir)
    layout = DataLayout(root)
    fmt, folder = _subgraph_folder(layout, subgraph_format)
    files = _input_files(layout, folder, fmt)
    digest = _digest(layout, files, fmt)
    cache_path = Path(cache_dir or default_cache_dir()) / f"kb-{digest[:32]}.pickle"
    if cache and cache_path.is_file():
        try:
            with cache_path.open("rb") as stream:
                cached = pickle.load(stream)
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError, ValueError, TypeError) as error:
            logger.warning("ignoring unreadable knowledge-base cache %s: %s", cache_path, error)
        else:
            if isinstance(cached, KnowledgeBase) and cached.digest == digest:
                logger.debug("knowledge base loaded from cache %s", cache_path)
                return KnowledgeBase(**{**cached.__dict__, "data_dir": root, "loaded_from_cache": True})
    started = time.perf_counter()
    kb = _build(layout, folder, fmt, digest)
    logger.info(
        "knowledge base built in %.2f s: %d units from %d recipes, %d malformed unit(s) skipped "
        "(see KnowledgeBase.load_errors)",
        time.perf_counter() - started,
        len(kb.foon),
        len(kb.recipes),
        len(kb.load_errors),
    )
    if cache:
        _write_cache(kb, cache_path)
    return kb


def _write_cache(kb: KnowledgeBase, path: Path) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=".kb-", suffix=".tmp")
        with os.fdopen(handle, "wb") as stream:
            pickle.dump(kb, stream, protocol=pickle.HIGHEST_PROTOCOL)
        Path(temporary).replace(path)
    except OSError as error:
        # A read-only cache dir costs speed, not correctness.
        logger.warning("could not write the knowledge-base cache %s: %s", path, error)


def _build(layout: DataLayout, folder: Path, fmt: SubgraphFormat, digest: str) -> KnowledgeBase:
    parse = parse_foon_text_string_lenient if fmt == "txt" else parse_foon_json_string_lenient
    foon = Foon(name="universal FOON")
    recipes: dict[str, TaskTree] = {}
    errors: list[FoonFormatError] = []
    interned = _Interner()
    for path in sorted(folder.glob(f"*.{fmt}")):
        result = parse(path.read_text(encoding="utf-8"), source=str(path))
        for error in result.errors:
            logger.debug("skipped a unit of %s: %s", path.name, error)
        errors.extend(result.errors)
        tree = interned.tree(result.tree)
        recipes[path.stem] = tree
        foon.add_all(tree.units)
    missing: list[str] = []

    def optional(path: Path) -> Any:
        if not path.is_file():
            missing.append(str(path.relative_to(layout.root)))
            return None
        return read_json_file(path)

    costs_data = optional(layout.motion_costs) or {}
    motion_costs = {str(k): float(v) for k, v in costs_data.items()}
    utensils: frozenset[str] = frozenset()
    if layout.utensils.is_file():
        utensils = frozenset(
            line.strip() for line in layout.utensils.read_text(encoding="utf-8").splitlines() if line.strip()
        )
    else:
        missing.append(str(layout.utensils.relative_to(layout.root)))
    transitions = Transitions(
        *(
            tuple(tuple(str(item) for item in seq) for seq in (optional(layout.transitions / f"{n}.json") or []))
            for n in ("physical_state", "location", "motion")
        )
    )
    kitchen = _objects(optional(layout.kitchen), layout.kitchen)
    defaults = _objects(optional(layout.default_kitchen_items), layout.default_kitchen_items)
    categories_data = optional(layout.recipe_categories) or {}
    categories = tuple(
        DishCategory(
            tuple(name.strip() for name in key.split(",") if name.strip()),
            _objects(value, layout.recipe_categories, path_prefix=f"$[{key!r}]"),
        )
        for key, value in categories_data.items()
    )
    return KnowledgeBase(
        data_dir=layout.root,
        subgraph_format=fmt,
        foon=foon,
        recipes=recipes,
        load_errors=tuple(errors),
        motion_costs=motion_costs,
        utensils=utensils,
        transitions=transitions,
        kitchen=kitchen,
        default_kitchen_items=defaults,
        categories=categories,
        missing=tuple(missing),
        digest=digest,
    )


class _Interner:
    """Shares one instance among equal values (annotations included) across all recipes.

    The 111 recipes repeat the same objects and states thousands of times; sharing them shrinks the
    graph in memory and makes the cached copy several times faster to load.
    """

    def __init__(self) -> None:
        self.states: dict[TextState, TextState] = {}
        self.nodes: dict[tuple[object, ...], ObjectNode] = {}

    def node(self, node: ObjectNode) -> ObjectNode:
        identity = (node.key, node.in_motion, node.category, node.text_states)
        known = self.nodes.get(identity)
        if known is None:
            if node.text_states is not None:
                shared = tuple(self.states.setdefault(s, s) for s in node.text_states)
                node = replace(node, text_states=shared)
            known = self.nodes.setdefault(identity, node)
        return known

    def tree(self, tree: TaskTree) -> TaskTree:
        units = tuple(
            FunctionalUnit(
                tuple(self.node(n) for n in unit.inputs),
                unit.motion,
                tuple(self.node(n) for n in unit.outputs),
                source=unit.source,
            )
            for unit in tree.units
        )
        return replace(tree, units=units)


def _objects(data: Any, path: Path, *, path_prefix: str = "$") -> tuple[ObjectNode, ...]:
    """Object nodes from a JSON list (kitchen files); extra bookkeeping keys such as ``id`` are ignored."""
    if data is None:
        return ()
    if not isinstance(data, list):
        raise FoonFormatError("expected a list of objects", code="json.type", source=str(path), json_path=path_prefix)
    return tuple(
        decode_object(
            {k: v for k, v in item.items() if k != "id"} if isinstance(item, dict) else item,
            json_path=f"{path_prefix}[{i}]",
            source=str(path),
        )
        for i, item in enumerate(data)
    )
