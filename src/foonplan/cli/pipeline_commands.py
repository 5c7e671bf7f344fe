"""``foonplan validate``, ``merge``, ``replay``, ``progress`` and ``eval``: the paper's pipeline on files."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markup import escape
from rich.table import Table

from foonplan.cli.common import (
    AliasesOption,
    CostsOption,
    DataOption,
    JsonOption,
    RobotOption,
    aliases_from_option,
    console,
    cost_model_from_options,
    print_json,
    utensils_if_any,
)
from foonplan.evaluation import (
    ALTERNATIVES,
    evaluate_cost_optimization,
    evaluate_progress_lines,
    plot_cost_optimization,
)
from foonplan.formats import read_tree, read_tree_lenient, write_tree
from foonplan.kb import load_knowledge_base
from foonplan.merge import DROP_PREFIXES, PAPER_DROP_PREFIXES, Sample, build_mini_foon
from foonplan.pipeline import replay_recorded, result_to_json, result_to_markdown, write_run
from foonplan.pipeline.report import K_VALUES, shown_cost
from foonplan.progress import draw_progress_lines, progress_lines, progress_lines_to_json, progress_lines_to_text
from foonplan.search import GoalPattern, load_kitchen
from foonplan.validate import ValidationContext, validate_answer

eval_app = typer.Typer(help="Re-run the paper's experiments.", no_args_is_help=True)

TreeArgument = Annotated[
    Path, typer.Argument(help="A task tree file (.json or FOON text).", exists=True, dir_okay=False)
]


def validate(
    tree: TreeArgument,
    data: DataOption = None,
    goal: Annotated[str | None, typer.Option(help="Label of the dish the tree must make.")] = None,
    kitchen_file: Annotated[
        Path | None, typer.Option("--kitchen", help="Kitchen file: inputs must be in it.", exists=True)
    ] = None,
    as_json: JsonOption = False,
) -> None:
    """Check a task tree: syntax, state changes FOON has seen, step order, unknown names.

    Exit status 1 when there is an error finding.
    """
    kb = load_knowledge_base(data)
    context = ValidationContext.from_knowledge_base(kb)
    read = read_tree_lenient(tree)
    kitchen = load_kitchen(kitchen_file, utensils=kb.utensils) if kitchen_file is not None else None
    report = validate_answer(
        read, context, goal=GoalPattern(goal) if goal else None, is_available=kitchen.has if kitchen else None
    )
    if as_json:
        print_json(
            {
                "file": str(tree),
                "units": report.units,
                "ok": report.ok,
                "counts": dict(report.counts()),
                "findings": [
                    {"code": f.code, "severity": str(f.severity), "unit": f.unit_index, "message": f.message}
                    for f in report.findings
                ],
            }
        )
    else:
        table = Table(
            title=f"{tree.name}: {report.units} units, {len(report.errors)} errors, {len(report.warnings)} warnings"
        )
        for column in ("unit", "severity", "code", "message"):
            table.add_column(column)
        for f in report.findings:
            style = "red" if f.is_error else "yellow"
            unit = "tree" if f.unit_index is None else str(f.unit_index)
            table.add_row(unit, f"[{style}]{f.severity}[/]", f.code, escape(f.message))
        console.print(table)
    if not report.ok:
        raise typer.Exit(1)


def merge(
    trees: Annotated[list[Path], typer.Argument(help="The sampled trees of one recipe.", exists=True, dir_okay=False)],
    output: Annotated[Path, typer.Option("-o", "--output", help="Where to write the mini-FOON (.json or .txt).")],
    data: DataOption = None,
    as_json: JsonOption = False,
) -> None:
    """Merge sampled trees into a mini-FOON: units with syntax or logic errors left out, duplicates merged."""
    kb = load_knowledge_base(data)
    context = ValidationContext.from_knowledge_base(kb)
    samples = [Sample(path.name, read_tree_lenient(path)) for path in trees]
    mini = build_mini_foon(samples, context)
    write_tree(mini.foon, output)
    payload: dict[str, Any] = {
        "output": str(output),
        "units": len(mini.foon),
        "units_read": mini.read_units,
        "rejected": [
            {
                "sample": r.sample,
                "unit": r.unit_index,
                "codes": list(r.codes),
                "reasons": list(r.reasons),
            }
            for r in mini.rejected
        ],
        "support": {str(u): mini.support(u) for u in mini.foon},
    }
    if as_json:
        print_json(payload)
        return
    console.print(f"mini-FOON: {len(mini.foon)} units from {mini.read_units} read in {len(trees)} trees → {output}")
    for r in mini.rejected:
        reasons = "; ".join(r.reasons)
        console.print(
            f"  [yellow]left out[/] {escape(r.sample)} unit {r.unit_index}: {escape(reasons)}", highlight=False
        )
    agreed = sum(1 for u in mini.foon if mini.support(u) > 1)
    console.print(f"{agreed} units are in more than one tree.")


def replay(
    recipe_id: Annotated[str, typer.Argument(help="A recorded recipe id (e.g. 00a9331933).")],
    data: DataOption = None,
    out: Annotated[Path | None, typer.Option(help="Write the seven trees, reports and pictures here.")] = None,
    costs_file: CostsOption = None,
    robot: RobotOption = None,
    aliases_file: AliasesOption = None,
    as_json: JsonOption = False,
) -> None:
    """Task trees 1–7 from the recorded LLM answers of a recipe: validation, mini-FOON, TT6, super-FOON, TT7."""
    kb = load_knowledge_base(data)
    recipe, result = replay_recorded(
        recipe_id, kb, costs=cost_model_from_options(kb, costs_file, robot), aliases=aliases_from_option(aliases_file)
    )
    if out is not None:
        raw = {f"sample-{p.parent.name}": p.read_text(encoding="utf-8") for p in recipe.sample_files}
        prompts = {"recipe": recipe.prompt} if recipe.prompt else None
        write_run(result, out, utensils=kb.utensils, instructions=recipe.instructions, raw_answers=raw, prompts=prompts)
    if as_json:
        print_json(result_to_json(result))
    else:
        console.print(escape(result_to_markdown(result)), highlight=False)
        if out is not None:
            console.print(f"written to {out}")


def progress(
    tree: TreeArgument,
    data: DataOption = None,
    png: Annotated[Path | None, typer.Option(help="Draw the progress lines to this PNG.")] = None,
    svg: Annotated[Path | None, typer.Option(help="Draw the progress lines to this SVG.")] = None,
    as_json: JsonOption = False,
) -> None:
    """The progress lines of a task tree: per ingredient, its states, places and motions."""
    utensils = utensils_if_any(data, "every object gets a line")
    task = read_tree(tree)
    lines = progress_lines(task, utensils=utensils)
    for path in (png, svg):
        if path is not None:
            draw_progress_lines(lines, path, title=f"{tree.name}: progress lines")
    if as_json:
        print_json(progress_lines_to_json(lines))
    else:
        console.print(escape(progress_lines_to_text(lines)), highlight=False)


@eval_app.command("cost-optimization")
def cost_optimization(
    data: DataOption = None,
    costs_file: CostsOption = None,
    robot: RobotOption = None,
    plot: Annotated[Path | None, typer.Option(help="Draw the paper's bar chart to this file (.png/.svg).")] = None,
    paper_checks: Annotated[
        bool, typer.Option("--paper-checks", help="Drop units for the paper's checks only (syntax, transitions).")
    ] = False,
    as_json: JsonOption = False,
) -> None:
    """The paper's cost experiment on every recorded recipe: TT1–TT7 and how often each beats TT1."""
    kb = load_knowledge_base(data)
    drop = PAPER_DROP_PREFIXES if paper_checks else DROP_PREFIXES
    report = evaluate_cost_optimization(kb, costs=cost_model_from_options(kb, costs_file, robot), drop=drop)
    if plot is not None:
        plot_cost_optimization(report, plot)
    shares = {a: report.share(a) for a in ALTERNATIVES}
    shares_valid = {f"best_of_{k}": report.share_valid(k) for k in K_VALUES}
    if as_json:
        print_json(
            {
                "cost_model": report.cost_model,
                "recipes": len(report.rows),
                "share_cheaper_than_tt1": shares,
                "share_cheaper_than_tt1_valid_samples": shares_valid,
                "rejected_by_code": dict(report.counts()),
                "rows": [row.__dict__ for row in report.rows],
            }
        )
        return
    table = Table(title=f"Cost optimisation on {len(report.rows)} recorded recipes ({report.cost_model})")
    for column in (
        "recipe",
        "dish",
        "units",
        "rejected",
        "mini",
        *[f"TT{i}" for i in range(1, 8)],
        *[f"best{k}" for k in K_VALUES],
    ):
        table.add_column(column, justify="right")
    for row in report.rows:
        table.add_row(
            row.recipe,
            escape(row.dish),
            "/".join(map(str, row.units)),
            "/".join(map(str, row.rejected)),
            str(row.mini_units),
            *[shown_cost(row.costs[i]) for i in range(1, 8)],
            *[shown_cost(row.best_of_k[k]) for k in K_VALUES],
        )
    console.print(table)
    console.print(
        "cheaper than TT1: "
        + ", ".join(f"{a.replace('_', ' ')} {100 * s:.0f}%" for a, s in shares.items())
        + "; valid samples only: "
        + ", ".join(f"best of {k} {100 * report.share_valid(k):.0f}%" for k in K_VALUES)
    )
    console.print("units left out, by reason: " + json.dumps(dict(report.counts())), highlight=False)


@eval_app.command("progress-lines")
def progress_lines_command(data: DataOption = None, as_json: JsonOption = False) -> None:
    """Progress lines extracted from the FOON subgraphs against the gold files."""
    kb = load_knowledge_base(data)
    evaluation = evaluate_progress_lines(kb)
    fields = ("ingredients_gold", "ingredients_found", "exact", "states", "locations", "motions", "end_products")
    totals = {name: evaluation.total(name) for name in fields}
    if as_json:
        print_json({"recipes": evaluation.recipes, **totals})
        return
    found = totals["ingredients_found"] or 1
    console.print(
        f"{evaluation.recipes} recipes, {totals['ingredients_gold']} gold lines, {totals['ingredients_found']} found; "
        f"of those, exact {100 * totals['exact'] / found:.0f}%, states {100 * totals['states'] / found:.0f}%, "
        f"locations {100 * totals['locations'] / found:.0f}%, motions {100 * totals['motions'] / found:.0f}%, "
        f"end products {100 * totals['end_products'] / found:.0f}%"
    )
