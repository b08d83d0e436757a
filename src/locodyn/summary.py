"""A short text summary of a results Dataset: what a traction engineer looks at first."""

from __future__ import annotations

import numpy as np
import xarray as xr

from .results import is_multibody


def _run_figures(ds: xr.Dataset) -> dict:
    return {
        "complete": bool(ds.attrs.get("complete", 1)),
        "message": ds.attrs.get("message", ""),
        "simulated_time": float(ds.time[-1]),
        "final_speed": float(ds.speed[-1]),
        "final_distance": float(ds.distance[-1]),
        "wall_time": float(ds.attrs.get("wall_time", float("nan"))),
        "compile_time": float(ds.attrs.get("compile_time", float("nan"))),
        "real_time_factor": float(ds.attrs.get("real_time_factor", float("nan"))),
        "safe_envelope": ds.attrs.get("safe_envelope", "kept"),
        "envelope_violations": [v for v in ds.attrs.get("envelope_violations", "").splitlines() if v],
        "protection_events": [v for v in ds.attrs.get("protection_events", "").splitlines() if v],
    }


SUMMARY_VARIABLES = ("speed", "distance", "armature_current", "line_current", "contact_force_longitudinal",
                     "macro_slip", "slip_velocity")
"""What :func:`summarize` reads of a longitudinal run (the others it takes when they are there)."""
MULTIBODY_SUMMARY_VARIABLES = ("speed", "distance", "wheel_vertical_force", "derailment_quotient",
                               "contact_angle", "contact_force_normal", "wheel_lateral_force",
                               "track_shift_force", "wheelset_lateral_displacement")
"""What :func:`summarize_multibody` reads."""


def missing_for_summary(ds: xr.Dataset) -> list[str]:
    """The variables :func:`summarize` needs that the results lack (e.g. left out by the
    scenario's output_variables)."""
    needed = MULTIBODY_SUMMARY_VARIABLES if is_multibody(ds) else SUMMARY_VARIABLES
    return [name for name in needed if name not in ds]


FLANGE_ANGLE = 0.5
"""[rad] a contact angle above this (about 29°) is on the flange, not the tread."""


def _operation_figures(ds: xr.Dataset) -> dict:
    """What the operation took and gave, in either model: in-train forces, energy from the line
    (per km travelled), from the substations, into the brakes, and what did not go to plan."""
    travelled = float(ds.distance[-1] - ds.distance[0])
    return {
        # in-train forces: every coupler of a train of vehicle groups, tension (+) and compression (-)
        "peak_in_train_tension": _extreme(ds, "group_coupler_force", max),
        "peak_in_train_compression": _extreme(ds, "group_coupler_force", min),
        "line_energy": float(ds.line_energy[-1]) if "line_energy" in ds else 0.0,
        "line_energy_per_km": (float(ds.line_energy[-1]) / (travelled / 1e3)
                               if "line_energy" in ds and travelled > 1.0 else float("nan")),
        "substation_energy": float(ds.substation_energy[-1]) if "substation_energy" in ds else None,
        "brake_energy": float(ds.brake_loss[-1]) if "brake_loss" in ds else 0.0,
        # while the train draws current (at position 0 the circuit is disconnected and shows 0 V)
        "minimum_pantograph_voltage": (float(ds.line_voltage.where(np.abs(ds.line_current) > 1.0).min())
                                       if "line_voltage" in ds else None),
        "operation_notes": [v for v in ds.attrs.get("operation_notes", "").splitlines() if v],
    }


def _operation_lines(ds: xr.Dataset, s: dict) -> list[str]:
    lines = []
    if "group_coupler_force" in ds:
        lines.append(f"in-train forces       {s['peak_in_train_tension'] / 1e3:8.1f} kN tension, "
                     f"{-s['peak_in_train_compression'] / 1e3:.1f} kN compression (peaks)")
    if s["line_energy"] or "brake_loss" in ds:
        per_km = s["line_energy_per_km"]
        lines.append(f"energy from the line  {s['line_energy'] / 3.6e6:8.1f} kWh"
                     + (f" ({per_km / 3.6e6:.2f} kWh/km)" if np.isfinite(per_km) else ""))
    if s["substation_energy"] is not None:
        lines.append(f"from the substations  {s['substation_energy'] / 3.6e6:8.1f} kWh; lowest pantograph "
                     f"voltage {s['minimum_pantograph_voltage']:.0f} V")
    if "brake_loss" in ds:
        lines.append(f"friction brake energy {s['brake_energy'] / 3.6e6:8.1f} kWh")
    return lines + [f"operation             {line}" for line in s["operation_notes"]]


def summarize_multibody(ds: xr.Dataset) -> dict:
    """Key figures of a multibody run (SI units): the largest wheel-rail forces and quotients as
    sampled (unfiltered; the EN 14363 evaluation filters and averages them), the wheelsets'
    lateral excursion and whether any wheel ran on its flange."""
    figures = _run_figures(ds)
    static = ds.wheel_vertical_force.isel(time=0)
    unloading = 1.0 - ds.wheel_vertical_force / static
    angle = ds.contact_angle.where(ds.contact_force_normal > 0.0)
    figures.update({
        "start_position": float(ds.distance[0]),
        "peak_wheel_lateral_force": float(np.abs(ds.wheel_lateral_force).max()),
        "peak_derailment_quotient": float(ds.derailment_quotient.where(np.isfinite(ds.derailment_quotient)).max()),
        "peak_track_shift_force": float(np.abs(ds.track_shift_force).max()),
        "peak_wheel_unloading": float(unloading.max()),
        "peak_lateral_displacement": float(np.abs(ds.wheelset_lateral_displacement).max()),
        "flange_contact": bool((angle > FLANGE_ANGLE).any()),
        "peak_wheel_vertical_force": float(ds.wheel_vertical_force.max()),
    })
    if "armature_current" in ds:
        figures["peak_armature_current"] = max(float(np.abs(ds.armature_current).max()),
                                               float(ds.attrs.get("peak_armature_current", 0.0)))
    if "coupler_force" in ds:
        figures["peak_coupler_force"] = float(ds.coupler_force.max())
    if "line_energy" in ds:  # a powered vehicle: what its operation took
        figures.update(_operation_figures(ds))
    if "route_position" in ds:
        figures["final_route_position"] = float(ds.route_position[-1])
    return figures


def summarize(ds: xr.Dataset) -> dict:
    """Key figures of a run as plain Python values (SI units)."""
    if is_multibody(ds):
        return summarize_multibody(ds)
    effort = ds.contact_force_longitudinal.sum(["wheelset", "side"])
    slip = ds.macro_slip.max("side")
    slipped = bool(slip.any())
    first = None
    if slipped:
        index = int(np.argmax(slip.any("wheelset").values))
        wheelsets = [int(w) for w in ds.wheelset.values[slip.isel(time=index).values.astype(bool)]]
        first = {"time": float(ds.time[index]), "distance": float(ds.distance[index]),
                 "wheelsets": wheelsets}
    return _run_figures(ds) | {
        # the samples' peaks, or the integrator's between them (its relays see every step)
        "peak_armature_current": max(float(np.abs(ds.armature_current).max()),
                                     float(ds.attrs.get("peak_armature_current", 0.0))),
        "peak_line_current": max(float(np.abs(ds.line_current).max()),
                                 float(ds.attrs.get("peak_line_current", 0.0))),
        "peak_tractive_effort": float(effort.max()),
        "peak_coupler_force": float(ds.coupler_force.max()) if "coupler_force" in ds else 0.0,
        **_operation_figures(ds),
        "slipped": slipped,
        "first_slip": first,
        "slip_time_fraction": {int(w): float(slip.sel(wheelset=w).mean()) for w in ds.wheelset.values},
        "peak_slip_velocity": float(np.abs(ds.slip_velocity).max()),
    }


def _extreme(ds: xr.Dataset, name: str, which) -> float:
    if name not in ds:
        return 0.0
    values = ds[name].values
    return float(which(0.0, float(values.max() if which is max else values.min())))


def _factor(value: float) -> str:
    """A real-time factor as a reader takes it in: whole numbers from 10 up, two digits below."""
    return f"{value:.0f}" if value >= 10 else f"{value:.2g}"


def _closing_lines(s: dict) -> list[str]:
    lines = []
    if s["envelope_violations"]:
        lines.append("SAFE ENVELOPE LEFT    " + "\n                      ".join(s["envelope_violations"]))
    lines.append(
        f"wall time             {s['wall_time']:8.2f} s  (real-time factor {_factor(s['real_time_factor'])}; "
        f"set-up and compile {s['compile_time']:.1f} s apart)"
    )
    return lines


def format_multibody_summary(ds: xr.Dataset) -> str:
    s = summarize_multibody(ds)
    lines = [
        f"simulated {s['simulated_time']:.2f} s"
        + ("" if s["complete"] else f"  INCOMPLETE: {s['message']}"),
        f"final speed           {s['final_speed'] * 3.6:8.1f} km/h at {s['final_distance']:.0f} m "
        f"(started at {s['start_position']:.0f} m)"
        + (f"; the front at {s['final_route_position']:.0f} m of the route"
           if "final_route_position" in s else ""),
    ]
    if "peak_armature_current" in s:
        lines.append(f"peak motor current    {s['peak_armature_current']:8.0f} A")
    if "peak_coupler_force" in s:
        lines.append(f"peak coupler force    {s['peak_coupler_force'] / 1e3:8.1f} kN")
    if "line_energy" in s:
        lines += _operation_lines(ds, s)
    lines += [
        f"peak wheel Y          {s['peak_wheel_lateral_force'] / 1e3:8.1f} kN   (sampled, unfiltered)",
        f"peak wheel Q          {s['peak_wheel_vertical_force'] / 1e3:8.1f} kN",
        f"peak Y/Q              {s['peak_derailment_quotient']:8.2f}",
        f"peak ΣY per wheelset  {s['peak_track_shift_force'] / 1e3:8.1f} kN",
        f"peak wheel unloading  {100 * s['peak_wheel_unloading']:8.0f} % of the start's wheel load",
        f"wheelset lateral      {s['peak_lateral_displacement'] * 1e3:8.1f} mm at most; "
        + ("flange contact" if s["flange_contact"] else "tread contact only"),
    ]
    return "\n".join(lines + _closing_lines(s))


def format_summary(ds: xr.Dataset) -> str:
    if is_multibody(ds):
        return format_multibody_summary(ds)
    s = summarize(ds)
    lines = [
        f"simulated {s['simulated_time']:.2f} s"
        + ("" if s["complete"] else f"  INCOMPLETE: {s['message']}"),
        f"final speed           {s['final_speed'] * 3.6:8.1f} km/h after {s['final_distance']:.0f} m",
        f"peak motor current    {s['peak_armature_current']:8.0f} A",
        f"peak line current     {s['peak_line_current']:8.0f} A",
        f"peak tractive effort  {s['peak_tractive_effort'] / 1e3:8.1f} kN",
        f"peak coupler force    {s['peak_coupler_force'] / 1e3:8.1f} kN",
    ]
    lines += _operation_lines(ds, s)
    if s["slipped"]:
        first = s["first_slip"]
        shares = ", ".join(
            f"{w}: {100 * share:.0f} %" for w, share in s["slip_time_fraction"].items() if share > 0
        )
        lines.append(
            f"wheel slip            yes: first at t = {first['time']:.2f} s, {first['distance']:.1f} m, "
            f"wheelset(s) {', '.join(map(str, first['wheelsets']))}; time slipping per wheelset {shares}; "
            f"peak slip speed {s['peak_slip_velocity']:.2f} m/s"
        )
    else:
        lines.append("wheel slip            no (every contact stayed below the adhesion maximum)")
    events = ds.attrs.get("events", "").splitlines()
    slip_relay = [line for line in events if "wheel-slip relay picked up" in line]
    if slip_relay:
        lines.append(f"wheel-slip relay      picked up {len(slip_relay)} times, first {slip_relay[0].split(':')[0]}")
    lines += [f"protection            {line}" for line in s["protection_events"]
              if "wheel-slip relay" not in line]
    return "\n".join(lines + _closing_lines(s))
