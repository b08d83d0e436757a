"""Commands on durability: the duty-cycle analysis and the run report."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import typer

from . import app
from .common import check_target, fail


@app.command()
def durability(
    duty: Path = typer.Argument(..., help="duty-cycle TOML file"),
    out: Path = typer.Option(Path("durability"), "--out", "-o", help="folder for the figures and durability.nc"),
):
    """Fatigue damage, life and overhaul interval of the drive train under a duty cycle."""
    from ..durability.duty import durability_analysis, load_duty
    from ..durability import DurabilityError
    from ..durability.plots import save_durability_figures
    from ..durability.tables import format_durability
    from ..results import write_netcdf

    check_target(out / "durability.nc")
    # progress lines on a terminal only, so a refused input leaves one message on stderr
    progress = (lambda line: typer.echo(line, err=True)) if sys.stderr.isatty() else None
    try:
        loaded = load_duty(duty)
        dataset = durability_analysis(loaded, progress=progress)
    except DurabilityError as exc:
        fail(str(exc))
    typer.echo(format_durability(dataset))
    for path in save_durability_figures(dataset, out):
        typer.echo(f"figure: {path}")
    typer.echo(f"results: {write_netcdf(dataset, out / 'durability.nc')}")


@app.command()
def report(
    file: Path = typer.Argument(..., help="results file written by 'locodyn run'"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="HTML file (default: FILE with .html)"),
    duty: Optional[Path] = typer.Option(None, "--durability", help="duty-cycle TOML file: add the durability table"),
):
    """One self-contained HTML page of a run: scenario, parameters, events, summary, figures."""
    from ..durability import DurabilityError
    from ..report import ReportError, write_report

    target = out or file.with_suffix(".html")
    check_target(target)
    if target.suffix.lower() not in (".html", ".htm"):
        fail(f"--out {target}: the report is HTML; give a file ending in .html")
    try:
        write_report(file, target, duty=duty)
    except (ReportError, DurabilityError) as exc:
        fail(str(exc))
    typer.echo(f"report: {target}")
