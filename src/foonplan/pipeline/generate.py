"""``generate``: from a dish request to task tree 7, every stage kept.

recipe (LLM, checked against the request) → N task trees (LLM, concurrent) → validation → mini-FOON
→ TT6 → super-FOON → TT7. Progress goes to an optional callback (the CLI shows it); nothing is
printed.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from foonplan.kb import KnowledgeBase
from foonplan.llm import DishSpec, LLMClient, RecipeResult, SamplingParameters, TreeSample, Usage, generate_recipe
from foonplan.llm.prompts import numbered
from foonplan.llm.trees import generate_tree_samples
from foonplan.merge import Sample
from foonplan.names import AliasTable
from foonplan.pipeline.core import PipelineResult, run_samples
from foonplan.pipeline.report import result_to_json, result_to_markdown, write_run
from foonplan.search import CostModel, Kitchen
from foonplan.validate import ValidationContext

Progress = Callable[[str, str], None]


@dataclass(frozen=True)
class GenerateResult:
    spec: DishSpec
    recipe: RecipeResult
    trees: tuple[TreeSample, ...]
    pipeline: PipelineResult
    usage: Usage
    requests: int
    model: str
    timings: dict[str, float] = field(default_factory=dict)


def generate(
    spec: DishSpec,
    kb: KnowledgeBase,
    client: LLMClient,
    *,
    samples: int = 5,
    style: str = "few-shot",
    kitchen: Kitchen | None = None,
    costs: CostModel | None = None,
    aliases: AliasTable | None = None,
    context: ValidationContext | None = None,
    max_recipe_attempts: int = 3,
    recipe_sampling: SamplingParameters | None = None,
    tree_sampling: SamplingParameters | None = None,
    progress: Progress | None = None,
) -> GenerateResult:
    """Run the whole pipeline for ``spec`` with ``client``.

    The kitchen's objects (or the knowledge base's default kitchen items) go into the task-tree prompt.
    A recipe that still breaks the request after ``max_recipe_attempts`` is used anyway and reported;
    a sample that fails or holds no tree is reported and the run goes on with the others.
    """

    def say(stage: str, message: str) -> None:
        if progress is not None:
            progress(stage, message)

    timings: dict[str, float] = {}
    started = time.perf_counter()
    usage_before, requests_before = client.usage, client.requests
    say("recipe", f"asking {client.model} for a recipe: {spec.describe()}")
    recipe = generate_recipe(client, spec, max_attempts=max_recipe_attempts, sampling=recipe_sampling)
    timings["recipe"] = time.perf_counter() - started
    verdict = "respects the request" if recipe.ok else f"still breaks it: {recipe.final.check.describe()}"
    say("recipe", f"{len(recipe.steps)} steps after {len(recipe.attempts)} attempt(s); {verdict}")
    clock = time.perf_counter()
    shown_kitchen = list(kitchen.objects) if kitchen is not None and kitchen.objects else list(kb.default_kitchen_items)
    say("trees", f"sampling {samples} task trees ({style})")
    trees = generate_tree_samples(
        client,
        recipe.steps,
        samples=samples,
        style=style,
        kitchen=shown_kitchen,
        sampling=tree_sampling or SamplingParameters(temperature=1.0, max_tokens=4096),
    )
    timings["trees"] = time.perf_counter() - clock
    readable = sum(len(t.read.tree) for t in trees)
    failed = sum(t.failed for t in trees)
    say("trees", f"{readable} units read from {samples} samples" + (f", {failed} failed" if failed else ""))
    clock = time.perf_counter()
    say("merge", "validating, building the mini-FOON and the super-FOON, retrieving TT6 and TT7")
    result = run_samples(
        spec.describe(),
        [Sample(t.name, t.read) for t in trees],
        kb,
        context=context,
        costs=costs,
        kitchen=kitchen,
        aliases=aliases,
    )
    timings["pipeline"] = time.perf_counter() - clock
    timings.update({f"pipeline: {k}": v for k, v in result.timings.items()})
    timings["total"] = time.perf_counter() - started
    tt7 = result.tt7
    say("done", f"TT7 costs {tt7.cost:.2f}" if tt7 is not None and tt7.reachable else "no TT7")
    usage = client.usage
    spent = Usage(
        usage.prompt_tokens - usage_before.prompt_tokens, usage.completion_tokens - usage_before.completion_tokens
    )
    return GenerateResult(
        spec, recipe, tuple(trees), result, spent, client.requests - requests_before, client.model, timings
    )


def generate_report_json(result: GenerateResult) -> dict[str, Any]:
    """The pipeline report with the LLM stages: request, recipe attempts, samples, usage, timings."""
    report = result_to_json(result.pipeline)
    report["request"] = {
        "dish": result.spec.dish,
        "include": list(result.spec.include),
        "exclude": list(result.spec.exclude),
        "diets": list(result.spec.diets),
    }
    report["model"] = result.model
    report["recipe"] = {
        "steps": list(result.recipe.steps),
        "respects_request": result.recipe.ok,
        "attempts": [
            {"problems": a.check.describe(), "cached": a.answer.cached, "steps": len(a.steps)}
            for a in result.recipe.attempts
        ],
    }
    report["tree_samples"] = [
        {
            "name": t.name,
            "cached": t.answer.cached,
            "truncated": t.answer.truncated,
            "failed": t.answer.error,
            "units_read": len(t.read.tree),
            "unreadable": [str(e) for e in t.read.errors],
        }
        for t in result.trees
    ]
    report["usage"] = {
        "prompt_tokens": result.usage.prompt_tokens,
        "completion_tokens": result.usage.completion_tokens,
        "total_tokens": result.usage.total_tokens,
        "requests": result.requests,
    }
    report["timings_ms"] = {stage: round(seconds * 1000, 3) for stage, seconds in result.timings.items()}
    return report


def write_generate_run(
    result: GenerateResult, out: str | Path, *, utensils: frozenset[str] = frozenset()
) -> list[Path]:
    """Everything of a ``generate`` run in ``out`` (see :func:`~foonplan.pipeline.report.write_run`),
    with the prompts and raw answers of both LLM stages and the report including them."""
    root = Path(out)
    prompts = {f"recipe-{i}": _messages_text(a.messages) for i, a in enumerate(result.recipe.attempts, start=1)}
    raw = {f"recipe-{i}": a.answer.text for i, a in enumerate(result.recipe.attempts, start=1)}
    if result.trees:
        prompts["trees"] = _messages_text(result.trees[0].messages)
    for tree in result.trees:
        raw[tree.name.replace(" ", "-")] = tree.answer.text if tree.answer.ok else f"(failed: {tree.answer.error})"
    return write_run(
        result.pipeline,
        root,
        utensils=utensils,
        instructions=numbered(result.recipe.steps),
        raw_answers=raw,
        prompts=prompts,
        report=generate_report_json(result),
        report_markdown=generate_report_markdown(result),
    )


def generate_report_markdown(result: GenerateResult) -> str:
    report = generate_report_json(result)
    head = [
        f"Request: {result.spec.describe()} — model `{result.model}`, {report['usage']['requests']} requests, "
        f"{report['usage']['total_tokens']} tokens.",
        "",
        "Recipe: "
        + (
            "respects the request"
            if result.recipe.ok
            else f"**breaks the request**: {result.recipe.final.check.describe()}"
        )
        + f" ({len(result.recipe.attempts)} attempt(s)).",
        "",
    ]
    body = result_to_markdown(result.pipeline)
    title, _, rest = body.partition("\n")
    return "\n".join([title, "", *head, rest.lstrip("\n")])


def _messages_text(messages: tuple[dict[str, str], ...]) -> str:
    return "\n\n".join(f"[{m['role']}]\n{m['content']}" for m in messages) + "\n"
