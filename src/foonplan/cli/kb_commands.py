"""``foonplan kb``: the knowledge base."""

from __future__ import annotations

from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from foonplan.cli.common import DataOption, JsonOption, console, print_json
from foonplan.kb import compare_subgraph_formats, load_knowledge_base

kb_app = typer.Typer(help="Inspect the FOON knowledge base.", no_args_is_help=True)

FormatOption = Annotated[
    str, typer.Option("--format", help="Build from the 'txt' or 'json' subgraphs ('auto' prefers txt).")
]


@kb_app.command("stats")
def stats(
    data: DataOption = None,
    subgraph_format: FormatOption = "auto",
    no_cache: Annotated[bool, typer.Option("--no-cache", help="Rebuild instead of using the cache.")] = False,
    as_json: JsonOption = False,
) -> None:
    """Counts of the universal FOON: recipes, units, objects, motions, states, utensils."""
    if subgraph_format not in {"auto", "txt", "json"}:
        raise typer.BadParameter("must be auto, txt or json", param_hint="--format")
    kb = load_knowledge_base(data, subgraph_format=subgraph_format, cache=not no_cache)  # type: ignore[arg-type]
    counts = kb.stats()
    payload = {
        "data_dir": str(kb.data_dir),
        "subgraph_format": kb.subgraph_format,
        **counts.__dict__,
        "motion_costs": len(kb.motion_costs),
        "rejected": [str(error) for error in kb.load_errors],
        "missing_files": list(kb.missing),
        "from_cache": kb.loaded_from_cache,
    }
    if as_json:
        print_json(payload)
        return
    table = Table(title=f"Universal FOON ({kb.subgraph_format} subgraphs in {kb.data_dir})", show_header=False)
    for name in ("recipes", "units", "objects", "motions", "states", "utensils"):
        table.add_row(name, f"{getattr(counts, name):,}")
    table.add_row("motion costs", f"{len(kb.motion_costs):,}")
    console.print(table)
    if kb.load_errors:
        console.print(
            f"[yellow]{len(kb.load_errors)} unit(s) of the subgraph files could not be read and were skipped:[/]"
        )
        for error in kb.load_errors:
            console.print(f"  • {error}", markup=False, highlight=False)
    for path in kb.missing:
        console.print(f"[yellow]missing optional file:[/] {path}")


@kb_app.command("check")
def check(data: DataOption = None, as_json: JsonOption = False) -> None:
    """Compare the text and JSON subgraph of each recipe, unit by unit."""
    results = compare_subgraph_formats(data)
    if as_json:
        print_json(
            [
                {
                    "recipe": r.recipe,
                    "same": r.same,
                    "text_units": r.text_units,
                    "json_units": r.json_units,
                    "text_errors": [str(e) for e in r.text_errors],
                    "json_errors": [str(e) for e in r.json_errors],
                    "differences": [
                        {
                            "kind": d.kind,
                            "text_units": list(d.text_range),
                            "json_units": list(d.json_range),
                            "text": [str(u) for u in d.text_units],
                            "json": [str(u) for u in d.json_units],
                        }
                        for d in r.differences
                    ],
                }
                for r in results
            ]
        )
        return
    agree = sum(r.same for r in results)
    console.print(f"{agree} of {len(results)} recipes: text and JSON describe the same units.")
    for r in results:
        if r.same:
            continue
        console.print(f"\n[bold]{r.recipe}[/]: {r.text_units} units in text, {r.json_units} in JSON")
        for error in (*r.text_errors, *r.json_errors):
            console.print(f"  [red]unreadable[/] {escape(str(error))}", highlight=False)
        for d in r.differences:
            console.print(
                f"  [yellow]{d.kind}[/] text units {d.text_range[0]}–{d.text_range[1]}, "
                f"JSON units {d.json_range[0]}–{d.json_range[1]}"
            )
            for unit in d.text_units:
                console.print(f"    text: {unit}", markup=False, highlight=False)
            for unit in d.json_units:
                console.print(f"    json: {unit}", markup=False, highlight=False)
