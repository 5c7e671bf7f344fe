"""``foonplan convert`` and ``foonplan show``: files of units."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from foonplan.cli.common import JsonOption, console, errors, print_json
from foonplan.formats import TextDialect, encode_unit, read_tree, read_tree_lenient, write_tree
from foonplan.model import ObjectNode, TaskTree

LenientOption = Annotated[
    bool, typer.Option("--lenient", help="Skip malformed units (reported on stderr) instead of failing.")
]


def load_tree(path: Path, lenient: bool) -> TaskTree:
    if not lenient:
        return read_tree(path)
    result = read_tree_lenient(path)
    for error in result.errors:
        errors.print(f"[yellow]skipped[/] {escape(str(error))}", highlight=False)
    return result.tree


def convert(
    source: Annotated[Path, typer.Argument(help="Input file (.txt/.foon text or .json).", exists=True, dir_okay=False)],
    target: Annotated[Path, typer.Argument(help="Output file; format from its extension.")],
    dialect: Annotated[
        TextDialect, typer.Option(help="Dialect of FOON text output.", case_sensitive=False)
    ] = TextDialect.SUBGRAPH,
    lenient: LenientOption = False,
) -> None:
    """Convert a file of functional units between FOON text (any dialect) and JSON."""
    tree = load_tree(source, lenient)
    write_tree(tree, target, dialect=dialect)
    console.print(f"wrote {len(tree)} units to {target}")


def _objects(nodes: tuple[ObjectNode, ...]) -> str:
    return "\n".join(("* " if node.in_motion else "  ") + escape(str(node)) for node in nodes)


def show(
    source: Annotated[Path, typer.Argument(help="A task tree or subgraph file.", exists=True, dir_okay=False)],
    lenient: LenientOption = False,
    as_json: JsonOption = False,
) -> None:
    """List a task tree step by step: inputs, motion, outputs, and which steps each depends on."""
    tree = load_tree(source, lenient)
    if as_json:
        print_json(
            {
                "name": tree.name,
                "units": [encode_unit(unit) for unit in tree.units],
                "depends_on": [sorted(deps) for deps in tree.dependencies],
                "final_outputs": [str(node) for node in tree.final_outputs],
            }
        )
        return
    table = Table(title=f"{tree.name or source.name}: {len(tree)} units", show_lines=True)
    table.add_column("#", justify="right")
    table.add_column("inputs (* = moved or used)")
    table.add_column("motion", style="bold red")
    table.add_column("outputs")
    table.add_column("after")
    for index, (unit, deps) in enumerate(zip(tree.units, tree.dependencies, strict=True), start=1):
        table.add_row(
            str(index),
            _objects(unit.inputs),
            escape(unit.motion.label),
            _objects(unit.outputs),
            ", ".join(str(d + 1) for d in sorted(deps)),
        )
    console.print(table)
    if tree.final_outputs:
        console.print("final outputs: " + "; ".join(str(node) for node in tree.final_outputs), highlight=False)
