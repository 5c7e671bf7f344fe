"""``foonplan convert`` and ``foonplan show``: files of units."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from foonplan.cli.common import JsonOption, console, errors, print_json, tree_table
from foonplan.formats import TextDialect, encode_unit, read_tree, read_tree_lenient, write_tree
from foonplan.model import TaskTree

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
    table = tree_table(tree, f"{tree.name or source.name}: {len(tree)} units")
    console.print(table)
    if tree.final_outputs:
        console.print("final outputs: " + "; ".join(str(node) for node in tree.final_outputs), highlight=False)
