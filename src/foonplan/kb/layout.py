"""Where things are inside a FOON data directory, and how to find that directory."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import platformdirs

from foonplan.errors import DataNotFoundError

#: Environment variable naming the data directory.
DATA_ENV = "FOONPLAN_DATA"


@dataclass(frozen=True)
class DataLayout:
    """The files of a data directory (the layout of ``../shared/data`` and of ``foonplan data fetch``)."""

    root: Path

    @property
    def subgraphs_txt(self) -> Path:
        return self.root / "foon" / "subgraphs" / "txt"

    @property
    def subgraphs_json(self) -> Path:
        return self.root / "foon" / "subgraphs" / "json"

    @property
    def progress_lines(self) -> Path:
        return self.root / "foon" / "progress_lines"

    @property
    def transitions(self) -> Path:
        return self.root / "foon" / "transitions"

    @property
    def motion_costs(self) -> Path:
        return self.root / "foon" / "motion_cost.json"

    @property
    def utensils(self) -> Path:
        return self.root / "foon" / "utensils.txt"

    @property
    def kitchen(self) -> Path:
        return self.root / "foon" / "kitchen.json"

    @property
    def default_kitchen_items(self) -> Path:
        return self.root / "foon" / "default_kitchen_items.json"

    @property
    def recipe_categories(self) -> Path:
        return self.root / "foon" / "recipe_categories.json"

    @property
    def llm_recorded(self) -> Path:
        return self.root / "llm_recorded"

    @property
    def recorded_recipe_prompts(self) -> Path:
        return self.llm_recorded / "recipe_prompts.json"

    @property
    def recorded_recipe_instructions(self) -> Path:
        return self.llm_recorded / "recipe_responses.json"

    @property
    def recorded_task_trees(self) -> Path:
        return self.llm_recorded / "task_trees"

    def recorded_sample_folders(self) -> list[Path]:
        """``task_trees/1``, ``task_trees/2``…: one folder per sample, in number order."""
        if not self.recorded_task_trees.is_dir():
            return []
        folders = [p for p in self.recorded_task_trees.iterdir() if p.is_dir() and p.name.isdigit()]
        return sorted(folders, key=lambda p: int(p.name))

    @property
    def recipe1m_ingredients(self) -> Path:
        return self.root / "recipe1m" / "ingredients"

    def has_subgraphs(self) -> bool:
        return any(folder.is_dir() and any(folder.iterdir()) for folder in (self.subgraphs_txt, self.subgraphs_json))


def default_data_dir() -> Path:
    """Where ``foonplan data fetch`` puts the data: the user data directory of the platform."""
    return Path(platformdirs.user_data_dir("foonplan")) / "data"


def default_cache_dir() -> Path:
    override = os.environ.get("FOONPLAN_CACHE_DIR")
    return Path(override) if override else Path(platformdirs.user_cache_dir("foonplan"))


def how_to_get_data() -> str:
    return (
        f"Get the data with `foonplan data fetch` (downloads the MIT-licensed FOON material of "
        f"github.com/sadman3/consolidating-task-trees into {default_data_dir()}), or point "
        f"{DATA_ENV} or --data at an existing copy (e.g. `export {DATA_ENV}=../shared/data`)."
    )


def resolve_data_dir(explicit: str | Path | None = None) -> Path:
    """The data directory: ``explicit`` (``--data``), else ``$FOONPLAN_DATA``, else the user data dir.

    Raises :class:`DataNotFoundError`, saying where it looked and how to get the data, when the chosen
    place holds no FOON subgraphs. An explicit or environment choice that is wrong is an error, never a
    reason to look elsewhere: a typo must not silently load other data.
    """
    if explicit is not None:
        candidates = [("--data", Path(explicit))]
    elif os.environ.get(DATA_ENV):
        candidates = [(DATA_ENV, Path(os.environ[DATA_ENV]))]
    else:
        candidates = [("the user data directory", default_data_dir())]
    origin, path = candidates[0]
    layout = DataLayout(path)
    if layout.has_subgraphs():
        return path
    if not path.exists():
        problem = "does not exist"
    elif not path.is_dir():
        problem = "is not a directory"
    else:
        problem = f"has no FOON subgraphs in {layout.subgraphs_txt} or {layout.subgraphs_json}"
    raise DataNotFoundError(f"No FOON data: {path} (from {origin}) {problem}. {how_to_get_data()}")
