"""Commands on simulations: run, plot, scenarios, validate, characteristic."""

from __future__ import annotations

import shutil
import textwrap
from pathlib import Path
from typing import Optional

import typer

from . import app
from .common import check_folder, check_target, fail, preparing, progress_bar, read_results_or_fail

SCENARIO_NAME_COLUMN = 20


@app.command()
def run(
    scenario: str = typer.Argument("eu07-startup", help="built-in scenario name or TOML file"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="netCDF file to write"),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="no progress bar"),
):
    """Simulate a scenario and write the results as netCDF-4, streamed to the file as they go."""
    import xarray as xr

    from ..simulation import build, run_to_netcdf
    from ..summary import format_summary, missing_for_summary

    from ..scenario import load_scenario

    target = out or Path(f"{Path(scenario).stem}.nc")
    try:
        parsed, _ = load_scenario(scenario)
    except ValueError as exc:
        fail(str(exc))
    check_target(target, inputs=[scenario, parsed.vehicle_description().path])
    try:
        with preparing(quiet):
            simulation = build(scenario)
    except ValueError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        fail("interrupted while preparing the run; nothing was written", code=130)
    with progress_bar(simulation.scenario.duration, quiet) as progress:
        written = run_to_netcdf(simulation, target, progress=progress)
    if written is None:
        fail("the run produced no results; nothing was written", code=1)
    with xr.open_dataset(written, engine="h5netcdf") as dataset:
        missing = missing_for_summary(dataset)
        if missing:
            typer.echo(f"summary not printed: the results keep only output_variables = "
                       f"{simulation.scenario.output_variables}, and the summary needs {', '.join(missing)} "
                       f"too; the file holds what was kept")
        else:
            typer.echo(format_summary(dataset))
        attrs = dict(dataset.attrs)
        if simulation.scenario.model == "multibody":
            from ..analysis.running import format_running, running_evaluation

            try:
                typer.echo("\n" + format_running(running_evaluation(dataset.load())))
            except ValueError as exc:
                typer.echo(f"\nrunning safety and ride not evaluated: {exc}")
    typer.echo(f"results: {target}")
    if not attrs["complete"]:
        raise typer.Exit(130 if "interrupted" in attrs["message"] else 1)
    if attrs.get("safe_envelope") == "left":
        raise typer.Exit(3)


@app.command()
def plot(
    file: Path = typer.Argument(..., help="results file written by 'locodyn run'"),
    out: Path = typer.Option(Path("figures"), "--out", "-o", help="folder for the PNG figures"),
):
    """Write the figures of a results file as PNG: travel program, speed, currents, motor torque,
    contact forces, traction torque, adhesion, a zoom on the largest event, pair torques and, for
    flexible drive trains, the gear-mesh torque spectrum. Multibody results: wheelset lateral
    displacement, lateral forces, derailment quotient, contact positions and ellipses, body motion,
    suspension forces, and those of the others their variables allow."""
    from ..plots import missing_for_plots, save_figures
    from ..plots_multibody import is_multibody

    dataset = read_results_or_fail(file)
    missing = missing_for_plots(dataset)
    if missing and is_multibody(dataset):
        fail(f"'{file}': multibody results without {', '.join(missing)}, which their figures need")
    if missing:
        fail(f"'{file}' is not a locodyn simulation results file: it lacks {', '.join(missing)}")
    check_folder(out)
    for path in save_figures(dataset, out):
        typer.echo(str(path))


@app.command()
def characteristic(
    vehicle: Optional[str] = typer.Option(None, help="built-in vehicle or vehicle description file "
                                          "(default: the run's with --results, else eu07)"),
    voltage: Optional[float] = typer.Option(None, help="line voltage [V] (default: the run's "
                                            "with --results, else the vehicle's nominal)"),
    results: Optional[Path] = typer.Option(None, "--results", help="results file whose tractive "
                                           "effort and current are drawn over the diagram"),
    out: Path = typer.Option(Path("characteristic.png"), "--out", "-o", help="PNG file"),
):
    """Steady-state tractive effort and current versus speed for every running position."""
    from ..analysis.characteristic import format_characteristic
    from ..plots import REQUIRED_FOR_CHARACTERISTIC, traction_diagram

    check_target(out)
    run = None
    if results is not None:
        run = read_results_or_fail(results)
        missing = [name for name in REQUIRED_FOR_CHARACTERISTIC if name not in run]
        if missing:
            fail(f"--results {results}: not locodyn simulation results, it lacks {', '.join(missing)}")
    try:
        diagram, figure = traction_diagram(vehicle, voltage, run)
    except ValueError as exc:
        fail(str(exc))
    try:
        figure.savefig(out, dpi=110)
    except OSError as exc:
        fail(f"--out {out}: cannot write: {exc.strerror or exc}")
    typer.echo(format_characteristic(diagram))
    typer.echo(f"figure: {out}")


@app.command()
def scenarios():
    """List the built-in scenarios: name, what each simulates, duration and drive train."""
    from ..scenario import builtin_scenarios, load_scenario

    width = max(60, min(shutil.get_terminal_size((100, 24)).columns, 120))
    entries = [format_scenario_entry(name, load_scenario(name)[0], width)
               for name in sorted(builtin_scenarios())]
    typer.echo("\n\n".join(entries))


def run_facts(parsed) -> str:
    """The model, drive train, rail and program of a scenario in a few words."""
    model = (f"multibody {parsed.vehicle}, {parsed.start.speed:g} m/s start"
             + (" held" if parsed.start.hold_speed else "")) if parsed.model == "multibody" else "longitudinal"
    rail = f"{parsed.rail.condition or 'explicit'} rail"
    if parsed.program is None:
        return f"{model}, {rail}, unpowered"
    return f"{model}, {parsed.drivetrain} drive train, {rail}, program {parsed.program.mode}"


def format_scenario_entry(name: str, parsed, width: int = 100) -> str:
    """The name, then the whole description wrapped beside it, then the run's key figures."""
    indent = " " * (SCENARIO_NAME_COLUMN + 1)
    # the TOML text breaks lines where its author did; paragraphs are blank-line separated
    paragraphs = [" ".join(p.split()) for p in parsed.description.split("\n\n") if p.strip()]
    facts = f"{parsed.duration:g} s, {run_facts(parsed)}"
    lines = []
    for paragraph in paragraphs + [f"({facts})"]:
        lines += textwrap.wrap(paragraph, width=width, initial_indent=indent, subsequent_indent=indent,
                               break_on_hyphens=False)
    first = f"{name:{SCENARIO_NAME_COLUMN}s} "
    lines[0] = first + lines[0][len(indent):] if len(name) <= SCENARIO_NAME_COLUMN else first.rstrip() + "\n" + lines[0]
    return "\n".join(lines)


@app.command()
def validate(file: str = typer.Argument(..., help="scenario TOML file")):
    """Check a scenario file, and everything it names, without running it."""
    from ..scenario import load_scenario
    from ..simulation import assemble

    try:
        parsed, _ = load_scenario(file)
        assemble(parsed)
    except ValueError as exc:
        fail(str(exc))
    typer.echo(f"{file}: valid ({parsed.duration:g} s, {run_facts(parsed)})")
