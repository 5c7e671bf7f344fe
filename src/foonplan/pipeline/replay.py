"""Replaying recorded LLM answers: the paper's task trees 1–7 without calling any model."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from foonplan.errors import DataNotFoundError
from foonplan.formats import parse_foon_json_string_lenient, read_json_file
from foonplan.kb import DataLayout, KnowledgeBase
from foonplan.merge import DROP_PREFIXES, Sample
from foonplan.names import AliasTable
from foonplan.pipeline.core import PipelineResult, run_samples
from foonplan.search import CostModel, Kitchen
from foonplan.validate import ValidationContext


@dataclass(frozen=True)
class RecordedRecipe:
    """What the data holds for one recipe id: its prompt, ChatGPT's instructions, the sampled trees."""

    recipe_id: str
    prompt: str | None
    instructions: str | None
    sample_files: tuple[Path, ...]


def recorded_recipe_ids(layout: DataLayout) -> list[str]:
    """Ids of the recipes with at least one recorded task tree, sorted."""
    return sorted({path.stem for path in layout.recorded_task_trees.glob("*/*.json")})


def load_recorded_recipe(layout: DataLayout, recipe_id: str) -> RecordedRecipe:
    folders = layout.recorded_sample_folders()
    files = tuple(folder / f"{recipe_id}.json" for folder in folders if (folder / f"{recipe_id}.json").is_file())
    if not files:
        known = recorded_recipe_ids(layout)
        hint = f"; recorded recipes: {', '.join(known[:8])}…" if known else ""
        raise DataNotFoundError(
            f"no recorded task trees for recipe {recipe_id!r} in {layout.recorded_task_trees}{hint}"
        )
    prompt = instructions = None
    if layout.recorded_recipe_prompts.is_file():
        prompt = read_json_file(layout.recorded_recipe_prompts).get(recipe_id)
    if layout.recorded_recipe_instructions.is_file():
        instructions = read_json_file(layout.recorded_recipe_instructions).get(recipe_id)
    return RecordedRecipe(recipe_id, prompt, instructions, files)


def recorded_samples(recipe: RecordedRecipe) -> list[Sample]:
    """The recorded answers read leniently, named ``sample K`` after their folder."""
    return [
        Sample(
            f"sample {path.parent.name}",
            parse_foon_json_string_lenient(path.read_text(encoding="utf-8"), source=str(path)),
        )
        for path in recipe.sample_files
    ]


def replay_recorded(
    recipe_id: str,
    kb: KnowledgeBase,
    *,
    context: ValidationContext | None = None,
    costs: CostModel | None = None,
    kitchen: Kitchen | None = None,
    aliases: AliasTable | None = None,
    drop: tuple[str, ...] = DROP_PREFIXES,
) -> tuple[RecordedRecipe, PipelineResult]:
    """Run the pipeline (from the samples on) on the recorded trees of ``recipe_id``."""
    recipe = load_recorded_recipe(kb.layout, recipe_id)
    result = run_samples(
        recipe_id,
        recorded_samples(recipe),
        kb,
        context=context,
        costs=costs,
        kitchen=kitchen,
        aliases=aliases,
        drop=drop,
    )
    return recipe, result
