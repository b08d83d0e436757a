"""Text tables of a durability analysis."""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .duty import KILOMETRE, YEAR


def format_number(value: float, scale: float = 1.0, digits: int = 3) -> str:
    if value is None or math.isnan(value):
        return "n/a"
    if math.isinf(value):
        return "inf"
    return f"{value / scale:.{digits}g}"


def worst_wheelset(ds: xr.Dataset) -> dict[str, int | None]:
    """The wheelset with the largest damage per year of each component (None if not computed).

    Where no wheelset has damage, the one with the smallest reserve factor.
    """
    out = {}
    for name in ds.component.values:
        row = ds.damage_per_year.sel(component=name).values
        if np.isnan(row).all():
            out[str(name)] = None
            continue
        index = int(np.nanargmax(row))
        if row[index] == 0 and "reserve_factor" in ds:  # no damage anywhere: the smallest reserve
            reserve = ds.reserve_factor.sel(component=name).values
            if not np.isnan(reserve).all():
                index = int(np.nanargmin(reserve))
        out[str(name)] = int(ds.wheelset.values[index])
    return out


def durability_rows(ds: xr.Dataset) -> list[dict]:
    """One row per component at its worst wheelset, in table units (years, km)."""
    rows = []
    for name, wheelset in worst_wheelset(ds).items():
        row = {"component": name, "wheelset": wheelset}
        if wheelset is None:
            row.update(damage_per_year=float("nan"), life_years=float("nan"), life_km=float("nan"),
                       interval_km=float("nan"), reference_damage=float("nan"), reserve=float("nan"))
        else:
            at = ds.sel(component=name, wheelset=wheelset)
            row.update(
                damage_per_year=float(at.damage_per_year),
                life_years=float(at.life_time) / YEAR,
                life_km=float(at.life_distance) / KILOMETRE,
                interval_km=float(at.interval_distance) / KILOMETRE,
                reference_damage=float(at.damage_at_reference_interval) if "damage_at_reference_interval" in ds else float("nan"),
                reserve=float(at.reserve_factor) if "reserve_factor" in ds else float("nan"),
            )
        rows.append(row)
    return rows


def dynamic_factor_lines(ds: xr.Dataset) -> list[str]:
    """Which ISO 6336 dynamic factor K_v rated each run's teeth, and why (one line, or none)."""
    if "dynamic_factor" not in ds or np.isnan(ds.dynamic_factor.values).all():
        return []
    runs = {}
    for entry, factor, mesh in zip(ds.entry.values, ds.dynamic_factor.values, ds.mesh_excitation.values):
        runs.setdefault((float(factor), bool(mesh)), []).append(str(entry))
    parts = [f"{factor:g} for {', '.join(entries)} ("
             + ("mesh excitation simulated, so not counted again" if mesh else "the vehicle's data") + ")"
             for (factor, mesh), entries in runs.items()]
    return ["tooth stresses with the dynamic factor K_v = " + "; ".join(parts)]


HEADER = ("component", "wheelset", "damage/year", "life [years]", "life [km]", "interval [km]",
          "D at reference", "reserve factor")


def format_durability(ds: xr.Dataset) -> str:
    """The durability table: per component its worst wheelset, damage per year, life and interval."""
    fraction = ds.attrs.get("damage_fraction", float("nan"))
    reference = ds.attrs.get("reference_interval_km", 0.0)
    lines = [f"durability set {ds.attrs.get('durability_set', '')}, {ds.attrs.get('km_per_year', 0):.0f} km/year, "
             f"interval at damage fraction {fraction:g}"]
    lines.append("runs: " + "; ".join(f"{e} {n:g}/year" for e, n in zip(ds.entry.values, ds.runs_per_year.values)))
    rows = durability_rows(ds)
    table = [HEADER] + [(
        r["component"], "-" if r["wheelset"] is None else str(r["wheelset"]), format_number(r["damage_per_year"]),
        format_number(r["life_years"]), format_number(r["life_km"]), format_number(r["interval_km"]),
        format_number(r["reference_damage"]), format_number(r["reserve"]),
    ) for r in rows]
    widths = [max(len(row[k]) for row in table) for k in range(len(HEADER))]
    for row in table:
        lines.append("  ".join(cell.ljust(w) if k == 0 else cell.rjust(w) for k, (cell, w) in enumerate(zip(row, widths))))
    computed = [r for r in rows if not math.isnan(r["interval_km"])]
    if computed:
        governing = min(computed, key=lambda r: r["interval_km"])
        if math.isinf(governing["interval_km"]):
            verdict = "no component accumulates fatigue damage under this duty: no fatigue-limited interval"
        else:
            verdict = (f"governing: {governing['component']} (wheelset {governing['wheelset']}), interval "
                       f"{governing['interval_km']:.3g} km")
        if reference:
            verdict += f"; reference interval {reference:.0f} km"
        lines.append(verdict)
    lines += dynamic_factor_lines(ds)
    if "reserve_factor" in ds:
        lines.append(f"reserve factor: factor on every cycle's stress (or torque) level that would use the "
                     f"damage fraction {fraction:g} within the reference interval")
    if ds.attrs.get("missing"):
        lines.append(f"not computed (a run lacks the load; flexible drive trains only): {ds.attrs['missing']}")
    return "\n".join(lines)
