"""``foonplan generate`` (a dish request to task tree 7 with an LLM) and ``foonplan demo``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from foonplan.cli.common import (
    AliasesOption,
    CostsOption,
    DataOption,
    JsonOption,
    RobotOption,
    aliases_from_option,
    console,
    cost_model_from_options,
    errors,
    one_of,
    print_json,
)
from foonplan.demo import run_demo
from foonplan.kb import default_cache_dir, load_knowledge_base
from foonplan.llm import TREE_STYLES, DishSpec, LLMSettings, OpenAIChatClient
from foonplan.pipeline import generate as run_generate
from foonplan.pipeline import generate_report_json, generate_report_markdown, write_generate_run
from foonplan.search import load_kitchen


def generate(
    dish: Annotated[str, typer.Argument(help="What to make, e.g. 'greek salad'.")],
    include: Annotated[list[str] | None, typer.Option("--include", help="An ingredient to use (repeatable).")] = None,
    exclude: Annotated[
        list[str] | None, typer.Option("--exclude", help="An ingredient to leave out (repeatable).")
    ] = None,
    diet: Annotated[
        list[str] | None, typer.Option("--diet", help="vegetarian, vegan, gluten-free, dairy-free, nut-free, egg-free.")
    ] = None,
    samples: Annotated[int, typer.Option(min=1, max=50, help="Task trees to sample.")] = 5,
    model: Annotated[str | None, typer.Option(help="Model name (default: $FOONPLAN_LLM_MODEL).")] = None,
    base_url: Annotated[
        str | None, typer.Option(help="OpenAI-compatible API (default: $FOONPLAN_LLM_BASE_URL, else OpenAI).")
    ] = None,
    style: Annotated[
        str, typer.Option(callback=one_of(TREE_STYLES), help=f"Task-tree prompt: {', '.join(TREE_STYLES)}.")
    ] = "few-shot",
    kitchen_file: Annotated[
        Path | None, typer.Option("--kitchen", help="Kitchen file (its objects go into the prompt).", exists=True)
    ] = None,
    costs_file: CostsOption = None,
    robot: RobotOption = None,
    aliases_file: AliasesOption = None,
    out: Annotated[Path | None, typer.Option(help="Write prompts, answers, trees, reports and pictures here.")] = None,
    data: DataOption = None,
    cache_dir: Annotated[Path | None, typer.Option(help="Answer cache (default: the user cache dir).")] = None,
    no_cache: Annotated[bool, typer.Option("--no-cache", help="Ask the model again even for cached answers.")] = False,
    timeout: Annotated[float, typer.Option(help="Seconds per request.")] = 120.0,
    max_retries: Annotated[int, typer.Option(min=0, help="Retries on 429, 5xx and connection errors.")] = 5,
    recipe_attempts: Annotated[int, typer.Option(min=1, help="Recipe answers to try against the request.")] = 3,
    as_json: JsonOption = False,
) -> None:
    """From a dish request to a robot task tree: recipe → N task trees → mini-FOON → TT6 → super-FOON → TT7.

    The API key comes from $OPENAI_API_KEY (local servers need none). Answers are cached, so a rerun
    costs nothing and an interrupted run resumes.
    """
    kb = load_knowledge_base(data)
    spec = DishSpec(dish, tuple(include or ()), tuple(exclude or ()), tuple(diet or ()))
    settings = LLMSettings.from_env(
        model=model,
        base_url=base_url,
        timeout=timeout,
        max_retries=max_retries,
        cache_dir=None if no_cache else (cache_dir or default_cache_dir() / "llm"),
    )
    client = OpenAIChatClient(settings)
    kitchen = load_kitchen(kitchen_file, utensils=kb.utensils) if kitchen_file is not None else None
    costs = cost_model_from_options(kb, costs_file, robot)
    printer = errors if as_json else console
    with printer.status("starting", spinner="dots") as status:

        def progress(stage: str, message: str) -> None:
            status.update(f"[bold]{stage}[/]: {escape(message)}")
            printer.print(f"[green]✓[/] {stage}: {escape(message)}", highlight=False)

        result = run_generate(
            spec,
            kb,
            client,
            samples=samples,
            style=style,
            kitchen=kitchen,
            costs=costs,
            max_recipe_attempts=recipe_attempts,
            aliases=aliases_from_option(aliases_file),
            progress=progress,
        )
    if out is not None:
        write_generate_run(result, out, utensils=kb.utensils)
    if as_json:
        print_json(generate_report_json(result))
    else:
        console.print(escape(generate_report_markdown(result)), highlight=False)
        if out is not None:
            console.print(f"written to {out}")
    if not result.recipe.ok:
        errors.print(f"[yellow]the recipe still breaks the request: {escape(result.recipe.final.check.describe())}[/]")


def demo(
    out: Annotated[Path, typer.Option(help="Where the demo run is written.")] = Path("demo-out"),
    data: DataOption = None,
    latency: Annotated[float, typer.Option(min=0, help="Seconds the local server waits before each answer.")] = 0.0,
) -> None:
    """Run `generate` end to end against a local OpenAI-compatible server answering from recorded outputs."""
    run = run_demo(
        out,
        data=data,
        latency=latency,
        progress=lambda s, m: console.print(f"[green]✓[/] {s}: {escape(m)}", highlight=False),
    )
    if run.packaged:
        console.print("[bold yellow]DEMO DATA[/]: no FOON data configured, so this used foonplan's made-up demo data.")
    console.print(escape(generate_report_markdown(run.result)), highlight=False)
    console.print(f"{run.server_requests} requests to the local server; {len(run.files)} files written to {out}")
