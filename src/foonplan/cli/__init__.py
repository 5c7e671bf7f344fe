"""The ``foonplan`` command line (typer + rich). Commands talk; the library does the work."""

from __future__ import annotations

import logging
import sys
from typing import Annotated

import typer
from rich.logging import RichHandler
from rich.markup import escape

from foonplan import __version__
from foonplan.cli.common import errors
from foonplan.cli.data_commands import data_app
from foonplan.cli.generate_commands import demo, generate
from foonplan.cli.kb_commands import kb_app
from foonplan.cli.pipeline_commands import eval_app, merge, progress, replay, validate
from foonplan.cli.plan_commands import pddl, render_command
from foonplan.cli.retrieve_command import retrieve
from foonplan.cli.tree_commands import convert, show
from foonplan.errors import FoonplanError

app = typer.Typer(
    name="foonplan",
    help="From a meal request to a correct, cheap robot task tree (FOON).",
    no_args_is_help=True,
    pretty_exceptions_show_locals=False,
)
app.add_typer(kb_app, name="kb")
app.add_typer(data_app, name="data")
app.command("convert")(convert)
app.command("show")(show)
app.command("retrieve")(retrieve)
app.command("validate")(validate)
app.command("merge")(merge)
app.command("replay")(replay)
app.command("progress")(progress)
app.add_typer(eval_app, name="eval")
app.command("generate")(generate)
app.command("demo")(demo)
app.command("pddl")(pddl)
app.command("render")(render_command)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"foonplan {__version__}")
        raise typer.Exit()


@app.callback()
def configure(
    verbose: Annotated[int, typer.Option("--verbose", "-v", count=True, help="More log output (-v, -vv).")] = 0,
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print the version.")
    ] = False,
) -> None:
    level = logging.WARNING if verbose == 0 else logging.INFO if verbose == 1 else logging.DEBUG
    logging.basicConfig(
        level=level, format="%(message)s", handlers=[RichHandler(console=errors, show_path=False)], force=True
    )


def main() -> None:
    """Console entry point: library errors become one readable message and exit status 1."""
    try:
        app()
    except FoonplanError as error:
        errors.print(f"[red]error:[/] {escape(str(error))}", highlight=False)
        sys.exit(1)
