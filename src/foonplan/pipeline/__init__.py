"""The pipeline: samples → validation → mini-FOON → TT6 → super-FOON → TT7, and its reports."""

from foonplan.pipeline.core import Dish, PipelineResult, SampleResult, run_samples, select_dish
from foonplan.pipeline.generate import (
    GenerateResult,
    generate,
    generate_report_json,
    generate_report_markdown,
    write_generate_run,
)
from foonplan.pipeline.replay import (
    RecordedRecipe,
    load_recorded_recipe,
    recorded_recipe_ids,
    recorded_samples,
    replay_recorded,
)
from foonplan.pipeline.report import beats, result_to_json, result_to_markdown, write_run

__all__ = [
    "Dish",
    "GenerateResult",
    "PipelineResult",
    "RecordedRecipe",
    "SampleResult",
    "beats",
    "generate",
    "generate_report_json",
    "generate_report_markdown",
    "load_recorded_recipe",
    "recorded_recipe_ids",
    "recorded_samples",
    "replay_recorded",
    "result_to_json",
    "result_to_markdown",
    "run_samples",
    "select_dish",
    "write_generate_run",
    "write_run",
]
