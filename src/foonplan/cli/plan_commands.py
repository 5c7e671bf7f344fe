"""``foonplan pddl`` (compile, and optionally solve, a task tree) and ``foonplan render`` (pictures)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markup import escape

from foonplan.cli.common import DataOption, JsonOption, console, one_of, print_json, utensils_if_any
from foonplan.formats import read_tree
from foonplan.pddl import LEVELS, check_order, compile_object_level, compile_primitive_level, solve, write_pddl
from foonplan.render import RENDERERS, render
from foonplan.search import load_kitchen


def pddl(
    tree_file: Annotated[Path, typer.Argument(help="A task tree (.json or FOON text).", exists=True, dir_okay=False)],
    kitchen_file: Annotated[
        Path | None, typer.Option("--kitchen", help="Initial state (default: the tree's leaves).", exists=True)
    ] = None,
    level: Annotated[
        str, typer.Option(callback=one_of(LEVELS), help=f"Compilation level: {', '.join(LEVELS)}.")
    ] = "object",
    hands: Annotated[int, typer.Option(min=1, help="Robot hands (primitive level).")] = 2,
    out: Annotated[Path | None, typer.Option(help="Write domain.pddl and problem.pddl here.")] = None,
    do_solve: Annotated[bool, typer.Option("--solve", help="Run a planner (Fast Downward, else pyperplan).")] = False,
    data: DataOption = None,
    as_json: JsonOption = False,
) -> None:
    """Compile a task tree to PDDL; with --solve, check it with a planner and replay the tree's own order.

    Exit status 1 when --solve finds no plan.
    """
    tree = read_tree(tree_file)
    utensils = utensils_if_any(data, "no object counts as a tool")
    kitchen = list(load_kitchen(kitchen_file, utensils=utensils).objects) if kitchen_file else None
    name = tree_file.stem
    if level == "object":
        task = compile_object_level(tree, kitchen=kitchen, name=name)
    else:
        task = compile_primitive_level(tree, hands=hands, utensils=utensils, kitchen=kitchen, name=name)
    payload: dict[str, Any] = {
        "level": task.level,
        "actions": len(task.problem.actions),
        "facts_initial": len(task.initial),
        "goal": sorted(f"({p} {a} {b})" for p, a, b in task.goal),
    }
    if out is not None:
        domain, problem = write_pddl(task, out)
        payload["files"] = [str(domain), str(problem)]
    solved = True
    if do_solve:
        check = solve(task)
        solved = check.solved
        payload["planner"] = {
            "name": check.planner,
            "status": check.status,
            "plan": [step.describe(task) for step in check.steps],
            "inserted_steps": [step.action for step in check.inserted],
            "unreachable_goal_facts": list(check.unreachable),
            "seconds": check.seconds,
        }
        order = check_order(compile_object_level(tree, kitchen=kitchen, name=name))
        payload["tree_order"] = {
            "valid": order.valid,
            "first_failing_step": order.first_failing_step,
            "missing_facts": list(order.missing),
            "unmet_goal_facts": list(order.unmet_goals),
        }
    if as_json:
        print_json(payload)
    else:
        console.print(
            f"{task.level}-level task: {payload['actions']} actions, {payload['facts_initial']} initial facts"
        )
        for path in payload.get("files", []):
            console.print(f"  wrote {path}")
        if do_solve:
            planner = payload["planner"]
            verdict = "[green]plan found[/]" if solved else "[red]no plan[/]"
            console.print(f"{escape(planner['name'])}: {verdict} ({planner['status']}, {planner['seconds']:.2f} s)")
            for step in planner["plan"]:
                console.print(f"  {escape(step)}", highlight=False)
            for fact in planner["unreachable_goal_facts"]:
                console.print(f"  [red]unreachable goal fact[/] {escape(fact)}")
            order = payload["tree_order"]
            if order["valid"]:
                console.print("the tree's own order is a valid plan")
            elif order["first_failing_step"] is not None:
                console.print(
                    f"[yellow]the tree's own order fails at step {order['first_failing_step']}[/]: missing "
                    + escape(", ".join(order["missing_facts"]))
                )
            else:
                console.print(
                    "[yellow]the tree's own order ends without the goal[/]: "
                    + escape(", ".join(order["unmet_goal_facts"]))
                )
    if not solved:
        raise typer.Exit(1)


def render_command(
    tree_file: Annotated[Path, typer.Argument(help="A task tree or FOON file.", exists=True, dir_okay=False)],
    output: Annotated[Path, typer.Option("-o", "--output", help=f"Picture to write: {', '.join(RENDERERS)}.")],
    title: Annotated[str | None, typer.Option(help="Title (default: the file name).")] = None,
) -> None:
    """Draw a task tree as the FOON papers do: objects as green circles, motions as red squares."""
    render(read_tree(tree_file), output, title=title if title is not None else tree_file.name)
    console.print(f"wrote {output}")
