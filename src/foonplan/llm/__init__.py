"""The LLM stages: the client (openai SDK, retries, cache), prompts, recipe and task-tree generation,
and a recorded-answers server for running without a model."""

from foonplan.llm.client import (
    API_KEY_ENV,
    BASE_URL_ENV,
    MODEL_ENV,
    Completion,
    LLMClient,
    LLMSettings,
    OpenAIChatClient,
    ResponseCache,
    SamplingParameters,
    Usage,
    redact,
)
from foonplan.llm.prompts import TREE_STYLES, few_shot_tree_messages, fine_tuned_tree_messages, load_prompt
from foonplan.llm.recipe import (
    DietRules,
    DishSpec,
    RecipeCheck,
    RecipeResult,
    check_recipe,
    generate_recipe,
    parse_numbered_steps,
    recipe_messages,
)
from foonplan.llm.recorded_server import Faults, RecordedAnswers, RecordedLLMServer, serving
from foonplan.llm.trees import TreeSample, extract_tree_text, generate_tree_samples, parse_tree_answer

__all__ = [
    "API_KEY_ENV",
    "BASE_URL_ENV",
    "MODEL_ENV",
    "TREE_STYLES",
    "Completion",
    "DietRules",
    "DishSpec",
    "Faults",
    "LLMClient",
    "LLMSettings",
    "OpenAIChatClient",
    "RecipeCheck",
    "RecipeResult",
    "RecordedAnswers",
    "RecordedLLMServer",
    "ResponseCache",
    "SamplingParameters",
    "TreeSample",
    "Usage",
    "check_recipe",
    "extract_tree_text",
    "few_shot_tree_messages",
    "fine_tuned_tree_messages",
    "generate_recipe",
    "generate_tree_samples",
    "load_prompt",
    "parse_numbered_steps",
    "parse_tree_answer",
    "recipe_messages",
    "redact",
    "serving",
]
