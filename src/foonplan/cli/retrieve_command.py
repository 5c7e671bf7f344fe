"""``foonplan retrieve``: the cheapest (or greedy, or k cheapest) task trees for a goal."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markup import escape

from foonplan.cli.common import (
    CostsOption,
    DataOption,
    JsonOption,
    RobotOption,
    chosen_cost_model,
    console,
    one_of,
    print_json,
    tree_json,
    tree_table,
)
from foonplan.formats import encode_object, read_tree
from foonplan.kb import load_knowledge_base
from foonplan.model import Foon
from foonplan.search import (
    METHODS,
    CostModel,
    GoalPattern,
    Kitchen,
    Retrieval,
    compile_search_graph,
    load_kitchen,
    recipe_kitchen,
    retrieve_cheapest_tree,
    retrieve_k_cheapest_trees,
)


def retrieve(
    goal: Annotated[str, typer.Option("--goal", help="Label of the object to make (e.g. 'salad').")],
    state: Annotated[list[str] | None, typer.Option("--state", help="A state the goal must have (repeatable).")] = None,
    ingredient: Annotated[
        list[str] | None, typer.Option("--ingredient", help="An ingredient the goal must contain (repeatable).")
    ] = None,
    container: Annotated[str | None, typer.Option(help="The container the goal must be in.")] = None,
    graph_file: Annotated[
        Path | None, typer.Option("--graph", help="Search this FOON file instead of the knowledge base.", exists=True)
    ] = None,
    data: DataOption = None,
    kitchen_file: Annotated[Path | None, typer.Option("--kitchen", help="JSON kitchen file.", exists=True)] = None,
    costs_file: CostsOption = None,
    robot: RobotOption = None,
    k: Annotated[int, typer.Option("--k", min=1, help="Return the k cheapest distinct trees.")] = 1,
    method: Annotated[
        str, typer.Option(callback=one_of(METHODS), help=f"Search method: {', '.join(METHODS)}.")
    ] = "cheapest",
    max_expansions: Annotated[int, typer.Option(min=1, help="Cap on search decisions.")] = 200_000,
    as_json: JsonOption = False,
) -> None:
    """Find the task tree that makes a goal from the kitchen at least cost for the robot.

    Without --graph the universal FOON of the knowledge base is searched, from the kitchen in which
    every FOON recipe can be cooked (their starting objects, utensils and anything no unit makes).
    Exit status 1 when the goal cannot be made.
    """
    chosen_costs = chosen_cost_model(costs_file, robot)
    pattern = GoalPattern(goal, tuple(state or ()), tuple(ingredient or ()), container)
    if graph_file is not None:
        foon = Foon(read_tree(graph_file).units, name=graph_file.name)
        utensils: frozenset[str] = frozenset()
        kitchen = Kitchen()
        costs = CostModel({}, name="uniform", missing_cost=1.0)
    else:
        kb = load_knowledge_base(data)
        foon, utensils = kb.foon, kb.utensils
        kitchen = recipe_kitchen(kb.recipes.values(), utensils)
        costs = CostModel(kb.motion_costs, name="motion_cost.json")
    if kitchen_file is not None:
        kitchen = load_kitchen(kitchen_file, utensils=utensils)
    costs = chosen_costs or costs
    graph = compile_search_graph(foon, kitchen, costs)
    if k > 1:
        if method != "cheapest":
            raise typer.BadParameter("--k needs --method cheapest", param_hint="--k")
        result = retrieve_k_cheapest_trees(graph, pattern, k, max_expansions=max_expansions)
    elif method == "cheapest":
        result = retrieve_cheapest_tree(graph, pattern, max_expansions=max_expansions)
    else:
        result = METHODS[method](graph, pattern)
    if as_json:
        print_json(_payload(result, foon, costs))
    else:
        _show(result, graph.unit_cost)
    if not result.reachable:
        raise typer.Exit(1)


def _payload(result: Retrieval, foon: Foon, costs: CostModel) -> dict[str, Any]:
    return {
        "goal": str(result.goal),
        "method": result.method,
        "cost_model": costs.name,
        "reachable": result.reachable,
        "proven_optimal": result.proven_optimal,
        "matched": [encode_object(node) for node in result.matched],
        "trees": [tree_json(tree, [foon.index_of(u) for u in tree.units]) for tree in result.trees],
        "missing": [encode_object(node) for node in result.missing],
        "reason": result.reason,
        "uncosted_motions": list(result.uncosted_motions),
        "stats": result.stats.__dict__ if result.stats else None,
    }


def _show(result: Retrieval, unit_cost: Any) -> None:
    if not result.reachable:
        console.print(f"[red]{escape(str(result.goal))} cannot be made[/]: {escape(result.reason)}")
        for node in result.missing:
            console.print(f"  missing: {escape(str(node))}", highlight=False)
        return
    for rank, tree in enumerate(result.trees, start=1):
        title = f"{result.method} tree {rank}: {escape(str(tree.goal))}, cost {tree.cost:.2f}, {len(tree)} steps"
        console.print(tree_table(tree, title, [unit_cost(u) for u in tree.units]))
    if len(result.matched) > 1:
        console.print(f"{len(result.matched)} objects matched the goal; the tree makes the cheapest of them.")
    if result.uncosted_motions:
        console.print(
            "[yellow]priced by the cost model's missing-motion policy:[/] " + ", ".join(result.uncosted_motions)
        )
    if not result.proven_optimal:
        console.print("[yellow]the search stopped at its decision cap: the best tree found is shown[/]")
    if result.stats is not None:
        console.print(
            f"searched {result.stats.relevant_units} relevant units in {result.stats.seconds * 1000:.1f} ms",
            style="dim",
        )
