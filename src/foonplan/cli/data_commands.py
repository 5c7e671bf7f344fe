"""``foonplan data``: where the data is, and fetching it."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.progress import BarColumn, DownloadColumn, Progress, TransferSpeedColumn

from foonplan.cli.common import DataOption, JsonOption, console, print_json
from foonplan.kb import DEFAULT_ARCHIVE_URL, default_data_dir, fetch_foon_data, resolve_data_dir

data_app = typer.Typer(help="Find or fetch the FOON data.", no_args_is_help=True)


@data_app.command("fetch")
def fetch(
    dest: Annotated[
        Path | None, typer.Option("--dest", help="Where to put the data (default: the user data dir).")
    ] = None,
    url: Annotated[str, typer.Option(help="Zip archive to download.")] = DEFAULT_ARCHIVE_URL,
    sha256: Annotated[str | None, typer.Option(help="Expected SHA-256 of the archive.")] = None,
    timeout: Annotated[float, typer.Option(help="Network timeout in seconds.")] = 60.0,
    as_json: JsonOption = False,
) -> None:
    """Download the public FOON material (MIT licence) and lay it out as a data directory."""
    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        DownloadColumn(),
        TransferSpeedColumn(),
        console=console,
        transient=True,
        disable=as_json,
    ) as bar:
        task = bar.add_task("downloading", total=None)

        def advance(done: int, total: int | None) -> None:
            bar.update(task, completed=done, total=total)

        report = fetch_foon_data(dest, url=url, sha256=sha256, timeout=timeout, progress=advance)
    if as_json:
        print_json(report.__dict__)
        return
    console.print(
        f"[green]Fetched[/] {report.files} files ({report.bytes:,} bytes, sha256 {report.sha256[:16]}…) "
        f"into [bold]{report.destination}[/] in {report.seconds:.1f} s"
        + (f"; {report.unmapped} archive files were not needed" if report.unmapped else "")
    )
    if dest is not None and dest.resolve() != default_data_dir().resolve():
        console.print(f"Use it with [bold]--data {dest}[/] or [bold]export FOONPLAN_DATA={dest}[/].")


@data_app.command("where")
def where(data: DataOption = None, as_json: JsonOption = False) -> None:
    """Print the data directory foonplan would use, or how to get one."""
    path = resolve_data_dir(data)
    if as_json:
        print_json({"data_dir": str(path)})
    else:
        console.print(str(path))
