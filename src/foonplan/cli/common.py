"""What every command shares: the console, the ``--data`` and ``--json`` options, JSON output."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from foonplan.errors import DataNotFoundError
from foonplan.formats import encode_object, encode_unit
from foonplan.kb import KnowledgeBase, load_knowledge_base
from foonplan.model import ObjectNode, TaskTree
from foonplan.names import AliasTable, load_alias_file
from foonplan.search import ROBOT_PROFILES, CostModel, load_cost_model, robot_profile

console = Console()
errors = Console(stderr=True)

DataOption = Annotated[
    Path | None,
    typer.Option(
        "--data", help="Data directory (default: $FOONPLAN_DATA, then the user data dir).", show_default=False
    ),
]
JsonOption = Annotated[bool, typer.Option("--json", help="Print machine-readable JSON to stdout.")]
CostsOption = Annotated[Path | None, typer.Option("--costs", help="Motion-cost file or profile.", exists=True)]
RobotOption = Annotated[str | None, typer.Option(help=f"Robot profile: {', '.join(ROBOT_PROFILES)}.")]
AliasesOption = Annotated[
    Path | None,
    typer.Option("--aliases", help="Alias file for name consolidation (alias<TAB>name lines, or JSON).", exists=True),
]


def one_of(choices: Iterable[str]) -> Callable[[str], str]:
    """A typer callback that refuses a value not among ``choices`` (a registry's names), listing them."""
    names = tuple(choices)

    def check(value: str) -> str:
        if value not in names:
            raise typer.BadParameter(f"{value!r} is not one of {', '.join(names)}")
        return value

    return check


def chosen_cost_model(costs_file: Path | None, robot: str | None) -> CostModel | None:
    """The cost model --costs FILE or --robot NAME asks for; None when neither is given."""
    if costs_file is not None and robot is not None:
        raise typer.BadParameter("give --costs or --robot, not both", param_hint="--robot")
    if costs_file is not None:
        return load_cost_model(costs_file)
    if robot is not None:
        return robot_profile(robot)
    return None


def cost_model_from_options(kb: KnowledgeBase, costs_file: Path | None, robot: str | None) -> CostModel:
    """--costs FILE, --robot NAME, or the knowledge base's motion costs."""
    return chosen_cost_model(costs_file, robot) or CostModel(kb.motion_costs, name="motion_cost.json")


def utensils_if_any(data: Path | None, without: str) -> frozenset[str]:
    """The knowledge base's utensils; with no data, none, after a warning that says what that means."""
    try:
        return load_knowledge_base(data).utensils
    except DataNotFoundError as error:
        errors.print(f"[yellow]no FOON data, so no utensil list: {without}[/] ({escape(str(error))})")
        return frozenset()


def aliases_from_option(path: Path | None) -> AliasTable | None:
    return load_alias_file(path) if path is not None else None


def print_json(payload: Any) -> None:
    """JSON to stdout with nothing else on it, so scripts can pipe it."""
    sys.stdout.write(json.dumps(payload, indent=2, ensure_ascii=False, default=str) + "\n")


def _objects(nodes: tuple[ObjectNode, ...]) -> str:
    return "\n".join(("* " if node.in_motion else "  ") + escape(str(node)) for node in nodes)


def tree_table(tree: TaskTree, title: str, costs: list[float] | None = None) -> Table:
    """A task tree as a table: step, inputs (* = moved or used), motion, outputs, steps it waits for."""
    table = Table(title=title, show_lines=True)
    table.add_column("#", justify="right")
    table.add_column("inputs (* = moved or used)")
    table.add_column("motion", style="bold red")
    if costs is not None:
        table.add_column("cost", justify="right")
    table.add_column("outputs")
    table.add_column("after")
    for index, (unit, deps) in enumerate(zip(tree.units, tree.dependencies, strict=True)):
        row = [str(index + 1), _objects(unit.inputs), escape(unit.motion.label)]
        if costs is not None:
            row.append(f"{costs[index]:.2f}")
        row += [_objects(unit.outputs), ", ".join(str(d + 1) for d in sorted(deps))]
        table.add_row(*row)
    return table


def tree_json(tree: TaskTree, positions: list[int] | None = None) -> dict[str, Any]:
    """A task tree for ``--json``: cost, goal, units in executable order, their dependencies."""
    payload: dict[str, Any] = {
        "cost": tree.cost,
        "goal": encode_object(tree.goal) if tree.goal is not None else None,
        "units": [encode_unit(unit) for unit in tree.units],
        "depends_on": [sorted(deps) for deps in tree.dependencies],
        "parallel_layers": [list(layer) for layer in tree.parallel_layers],
    }
    if positions is not None:
        payload["order"] = positions
    return payload
