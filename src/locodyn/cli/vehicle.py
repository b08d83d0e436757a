"""Commands on a multibody vehicle: eigen, critical-speed, curving, evaluate."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import numpy as np
import typer

from . import app
from .common import check_target, fail, read_results_or_fail


def _values(text: str, key: str, low_open: bool = True):
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        fail(f"{key} = {text!r}: give a comma list of numbers")
    if not values:
        fail(f"{key}: empty; give at least one value")
    bad = [v for v in values if (v <= 0 if low_open else v < 0) or not np.isfinite(v)]
    if bad:
        fail(f"{key} = {bad[0]:g}: must be {'> 0' if low_open else '≥ 0'}")
    return values


def _speeds(text: str):
    from ..analysis.modes import parse_speeds

    try:
        return parse_speeds(text)
    except ValueError as exc:
        fail(str(exc))


def _save(ds, out: Optional[Path]):
    if out is not None:
        from ..results import write_netcdf

        write_netcdf(ds, out)
        typer.echo(f"results: {out}")


@app.command()
def eigen(
    scenario: str = typer.Argument(..., help="multibody scenario (built-in name or TOML file)"),
    speeds: str = typer.Option("10:80:10", "--speeds", help="speeds [m/s]: start:stop:step or a comma list"),
    max_frequency: float = typer.Option(30.0, "--max-frequency", help="highest mode frequency kept [Hz]"),
    as_json: bool = typer.Option(False, "--json", help="print the modes as JSON"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="netCDF file for the modes Dataset"),
    figure: Optional[Path] = typer.Option(None, "--figure", help="PNG file for the root locus"),
):
    """Eigenvalues and named modes of the linearised vehicle over speed (straight track, speed held)."""
    from ..analysis.linear import prepare
    from ..analysis.modes import eigen_sweep

    values = _speeds(speeds)
    for target in (out, figure):
        if target is not None:
            check_target(target)
    try:
        ds = eigen_sweep(prepare(scenario), values, max_frequency)
    except ValueError as exc:
        fail(str(exc))
    except RuntimeError as exc:  # no steady state at a speed: said, not a traceback
        fail(str(exc), code=1)
    if as_json:
        typer.echo(json.dumps(_modes_json(ds), indent=1))
    else:
        typer.echo(format_modes(ds))
    _save(ds, out)
    if figure is not None:
        from ..analysis.figures import root_locus

        root_locus(ds).savefig(figure, dpi=110)
        typer.echo(f"figure: {figure}")


def _modes_json(ds):
    rows = []
    for s, v in enumerate(ds.speed.values):
        for m in ds.mode.values:
            f = float(ds.frequency.values[s, m])
            if np.isfinite(f):
                rows.append({"speed": float(v), "mode": int(m), "name": str(ds.mode_name_at_speed.values[s, m]),
                             "frequency": f, "damping_ratio": float(ds.damping_ratio.values[s, m])})
    return {"units": {"speed": "m/s", "frequency": "Hz", "damping_ratio": "1"}, "modes": rows}


def format_modes(ds) -> str:
    lines = [f"{'speed':>7} {'f [Hz]':>8} {'zeta':>7}  mode", f"{'[m/s]':>7}"]
    for s, v in enumerate(ds.speed.values):
        f = ds.frequency.values[s]
        for m in np.argsort(np.nan_to_num(f, nan=np.inf)):
            if np.isfinite(f[m]):
                lines.append(f"{v:7.2f} {f[m]:8.3f} {ds.damping_ratio.values[s, m]:7.4f}  "
                             f"{ds.mode_name_at_speed.values[s, m]}")
    return "\n".join(lines)


@app.command("critical-speed")
def critical_speed(
    scenario: str = typer.Argument(..., help="multibody scenario (built-in name or TOML file)"),
    speeds: str = typer.Option("20:120:10", "--speeds", help="speeds of the linear search [m/s]"),
    nonlinear: bool = typer.Option(False, "--nonlinear", help="also the nonlinear critical speed "
                                   "(time-domain runs, slow)"),
    step: float = typer.Option(10.0, "--step", help="speed step of the nonlinear search [m/s]"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="netCDF file of the linear search"),
):
    """Linear critical speed (a damping ratio crosses zero) and, with --nonlinear, the speed at
    which a hunting limit cycle dies."""
    from ..analysis.critical_speed import linear_critical_speed, nonlinear_critical_speed
    from ..analysis.linear import prepare

    values = _speeds(speeds)
    if out is not None:
        check_target(out)
    try:
        ds = linear_critical_speed(prepare(scenario), values)
        typer.echo(f"linear critical speed: {float(ds.critical_speed):.2f} m/s "
                   f"({ds.critical_speed.attrs['note']}; mode {ds.critical_speed.attrs['mode'] or '-'})")
        if nonlinear:
            nd = nonlinear_critical_speed(scenario, float(values[-1]), float(values[0]), step=step)
            typer.echo(f"nonlinear critical speed: {float(nd.critical_speed):.2f} m/s "
                       f"({nd.critical_speed.attrs['note']})")
            for v, amplitude, complete in zip(nd.run_speed.values, nd.lateral_amplitude.values,
                                              nd.run_complete.values):
                verdict = ("ended early (derailment): hunting" if not complete else
                           "hunting" if amplitude > nd.attrs["hunting_amplitude"] else "quiet")
                typer.echo(f"  run at {v:6.2f} m/s: largest wheelset lateral displacement in its "
                           f"last second {amplitude * 1e3:6.2f} mm, {verdict}")
    except ValueError as exc:
        fail(str(exc))
    except RuntimeError as exc:
        fail(str(exc), code=1)
    _save(ds, out)


@app.command()
def curving(
    scenario: str = typer.Argument(..., help="multibody scenario (built-in name or TOML file)"),
    radius: str = typer.Option(..., "--radius", help="curve radii [m], comma list"),
    speed: str = typer.Option(..., "--speed", help="speeds [m/s]: start:stop:step or a comma list"),
    cant: str = typer.Option("0", "--cant", help="cants [m], comma list"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="netCDF file for the curving Dataset"),
    figure: Path = typer.Option(Path("curving.png"), "--figure", help="PNG file"),
):
    """Quasi-static curving over radius × speed × cant: Y, Q, Y/Q, SumY, angle of attack, flange contact."""
    from ..analysis.curving import MAX_POINTS, curving as run_curving, format_curving
    from ..analysis.figures import curving_figure

    radii = _values(radius, "--radius")
    cants = _values(cant, "--cant", low_open=False)
    speeds = _speeds(speed)
    points = len(radii) * len(speeds) * len(cants)
    if points > MAX_POINTS:
        fail(f"the curving grid has {len(radii)} radii × {len(speeds)} speeds × {len(cants)} cants = "
             f"{points} points; at most {MAX_POINTS}")
    for target in (out, figure):
        if target is not None:
            check_target(target)
    try:
        ds = run_curving(scenario, radii, speeds, cants)
    except ValueError as exc:
        fail(str(exc))
    except RuntimeError as exc:
        fail(str(exc), code=1)
    typer.echo(format_curving(ds))
    _save(ds, out)
    curving_figure(ds).savefig(figure, dpi=110)
    typer.echo(f"figure: {figure}")
    missing = int((ds.steady_state_found == 0).sum())
    if missing:
        typer.echo(f"warning: no steady state at {missing} of {ds.steady_state_found.size} points "
                   f"(their values are NaN; the reasons are in the table)", err=True)
        raise typer.Exit(3)


@app.command()
def evaluate(
    file: Path = typer.Argument(..., help="multibody results file written by 'locodyn run'"),
    friction: Optional[float] = typer.Option(None, "--friction", help="friction at the flange [1] "
                                             "(default: the run's static friction)"),
):
    """Running safety (EN 14363: Y/Q with Nadal, SumY with Prud'homme, wheel unloading) and ride
    comfort (EN 12299, Sperling) of a multibody results file."""
    from ..analysis.running import format_running, running_evaluation

    dataset = read_results_or_fail(file)
    try:
        typer.echo(format_running(running_evaluation(dataset, friction=friction)))
    except ValueError as exc:
        fail(f"'{file}': {exc}")
