"""Commands on parameter studies: sweep (run a study), sweep-plot (figures of its summary)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import typer

from . import app
from .common import check_target, fail


class _case_progress:
    """A rich progress bar over a study's cases with the expected time left (terminals only)."""

    def __init__(self, quiet: bool):
        self.enabled = not quiet and sys.stderr.isatty()
        self._task = None

    def __enter__(self):
        if not self.enabled:
            return None
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self._bar = Progress(TextColumn("cases"), BarColumn(), MofNCompleteColumn(),
                             TextColumn("{task.fields[failed]} not complete"), TimeElapsedColumn(),
                             TextColumn("left"), TimeRemainingColumn(), transient=True,
                             console=Console(stderr=True))
        self._bar.start()
        return self._update

    def _update(self, state):
        if self._task is None:
            self._task = self._bar.add_task("sweep", total=state.total, failed=0)
        self._bar.update(self._task, completed=state.done, failed=state.failed)

    def __exit__(self, *exc):
        if self.enabled:
            self._bar.stop()
        return False


@app.command()
def sweep(
    study: Path = typer.Argument(..., help="study description (TOML)"),
    out: Optional[Path] = typer.Option(None, "--out", "-o",
                                       help="output folder (default: the study file's name, here)"),
    workers: Optional[int] = typer.Option(None, "--workers", "-w",
                                          help="local worker processes (default: one per core)"),
    scheduler: Optional[str] = typer.Option(None, "--scheduler",
                                            help="address (tcp://host:port) or scheduler file of a "
                                                 "running dask scheduler, instead of local workers"),
    worker_timeout: float = typer.Option(120.0, "--worker-timeout",
                                         help="[s] stop the study when the scheduler has had no worker "
                                              "this long"),
    yes: bool = typer.Option(False, "--yes", "-y", help="run a study of more than 1 000 000 cases"),
    check: bool = typer.Option(False, "--check", help="check the study and count its cases; run nothing"),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="no progress bar"),
):
    """Run a parameter study: every case on dask workers, one results file per case, a summary."""
    from ..batch import SweepAborted, check_study
    from ..batch import sweep as run_sweep

    if check:
        try:
            checked = check_study(study, allow_large=yes)
        except ValueError as exc:
            fail(str(exc))
        axes = ", ".join(f"{a.name} ({a.source})" for a in checked.axes) or "none"
        typer.echo(f"{study}: valid, {checked.case_count} cases; axes: {axes}")
        return
    target = out if out is not None else Path(study.stem)
    try:
        with _case_progress(quiet) as progress:
            result = run_sweep(study, target, workers, scheduler, progress=progress, allow_large=yes,
                               worker_timeout=worker_timeout)
    except ValueError as exc:
        fail(str(exc))
    except SweepAborted as exc:
        fail(str(exc), 1)
    except KeyboardInterrupt:
        fail(f"interrupted; the finished cases are kept in {target}: run the same command again to "
             f"run the others", 130)
    total = result.summary.sizes["case"]
    typer.echo(f"{total} cases: {total - len(result.failed)} complete, {len(result.failed)} not; "
               f"{len(result.ran)} run now, {total - len(result.ran)} were done already")
    for number in result.failed[:10]:
        message = str(result.summary.message.sel(case=number).values).splitlines()
        typer.echo(f"  case {number}: {result.summary.status.sel(case=number).values}: "
                   f"{message[0] if message else ''}")
    if len(result.failed) > 10:
        typer.echo(f"  … and {len(result.failed) - 10} more (see {result.metrics_path})")
    typer.echo(f"summary: {result.summary_path}\nmetrics: {result.metrics_path}")
    for path in result.figures:
        typer.echo(f"figure: {path}")
    if result.failed:
        raise typer.Exit(1)


@app.command("sweep-plot")
def sweep_plot(
    folder: Path = typer.Argument(..., help="output folder of 'locodyn sweep' (or its summary.nc)"),
    x: Optional[str] = typer.Option(None, "--x", help="axis along x (lines, or a heat map with --y)"),
    y: Optional[str] = typer.Option(None, "--y", help="second axis: a heat map over x and y"),
    metric: Optional[list[str]] = typer.Option(None, "--metric", "-m", help="metric to plot (repeatable; "
                                               "default: all)"),
    scatter: bool = typer.Option(False, "--scatter", help="a scatter matrix of random axes and metrics"),
    out: Path = typer.Option(Path("sweep.png"), "--out", "-o", help="PNG file"),
):
    """A figure of a study's summary: metrics against one or two axes, or a scatter matrix."""
    from ..batch.plots import plot_metrics, plot_scatter_matrix
    from ..results import open_results

    path = folder / "summary.nc" if folder.is_dir() else folder
    if not path.is_file():
        fail(f"'{folder}': no study summary there (run 'locodyn sweep' first)")
    try:
        summary = open_results(path)
    except (OSError, ValueError) as exc:
        fail(f"cannot read '{path}' as a study summary: {exc}")
    if "axes" not in summary.attrs:
        fail(f"'{path}' is not a study summary written by 'locodyn sweep'")
    if not scatter and x is None:
        fail("give --x AXIS (and --y AXIS for a heat map), or --scatter")
    check_target(out)
    try:
        if scatter:
            variables = None if not metric else [*metric]
            figure = plot_scatter_matrix(summary, variables)
        else:
            figure = plot_metrics(summary, x, y, list(metric) if metric else None)
    except ValueError as exc:
        fail(str(exc))
    figure.savefig(out, dpi=110)
    typer.echo(f"figure: {out}")
