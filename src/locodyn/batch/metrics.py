"""Scalar figures of one run, for the rows of a study's summary.

A metric is a function of a results Dataset returning one number in SI units, registered with
its units and meaning::

    @register_metric("peak_line_voltage", units="V", long_name="highest line voltage")
    def peak_line_voltage(ds):
        return float(ds.line_voltage.max())

Keyword parameters with defaults (SI units) can be set per study entry, e.g. ``time_to_speed``
with ``speed = 16.667``. A quantity the results do not hold gives NaN, never a made-up number.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import xarray as xr

from ..validation import suggestion


@dataclass(frozen=True)
class Metric:
    name: str
    units: str
    long_name: str
    function: Callable[..., float]
    parameters: dict = field(default_factory=dict)  # name -> (default, units)

    def __call__(self, ds: xr.Dataset, **parameters) -> float:
        return float(self.function(ds, **parameters))


METRICS: dict[str, Metric] = {}


def register_metric(name: str, units: str, long_name: str, parameter_units: dict | None = None):
    """Register ``function(ds, **parameters) -> float`` as the metric ``name`` [units].

    parameter_units: units of each keyword parameter (all must have defaults).
    """
    parameter_units = dict(parameter_units or {})

    def decorate(function):
        signature = inspect.signature(function)
        parameters = {}
        for key, parameter in list(signature.parameters.items())[1:]:
            if parameter.default is inspect.Parameter.empty:
                raise TypeError(f"metric {name}: parameter '{key}' needs a default")
            parameters[key] = (parameter.default, parameter_units.get(key, ""))
        METRICS[name] = Metric(name, units, long_name, function, parameters)
        return function

    return decorate


def get_metric(name: str) -> Metric:
    try:
        return METRICS[name]
    except KeyError:
        raise ValueError(f"no metric '{name}'{suggestion(name, METRICS)} "
                         f"(metrics: {', '.join(METRICS)})") from None


def _peak_magnitude(ds: xr.Dataset, variable: str) -> float:
    if variable not in ds:
        return math.nan
    return float(np.abs(ds[variable]).max())


@register_metric("final_speed", "m/s", "locomotive speed at the end of the run")
def final_speed(ds):
    return float(ds.speed[-1])


@register_metric("final_distance", "m", "distance travelled by the end of the run")
def final_distance(ds):
    return float(ds.distance[-1])


@register_metric("time_to_speed", "s", "time to reach the given speed", {"speed": "m/s"})
def time_to_speed(ds, speed=60.0 / 3.6):
    """First time the locomotive reaches ``speed`` [m/s], linear between samples; NaN if never.

    t* = t_k + (v* − v_k) (t_{k+1} − t_k) / (v_{k+1} − v_k) for the first sample k+1 at or above v*.
    """
    v = ds.speed.values
    t = ds.time.values
    reached = np.flatnonzero(v >= speed)
    if reached.size == 0:
        return math.nan
    k = int(reached[0])
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (speed - v[k - 1]) * (t[k] - t[k - 1]) / (v[k] - v[k - 1]))


@register_metric("peak_gear_mesh_torque", "N m", "largest gear-mesh torque magnitude, any wheelset")
def peak_gear_mesh_torque(ds):
    return _peak_magnitude(ds, "gear_mesh_torque")


@register_metric("peak_coupling_torque", "N m",
                 "largest hollow-shaft-wheelset coupling torque magnitude (flexible drive trains)")
def peak_coupling_torque(ds):
    return _peak_magnitude(ds, "coupling_torque")


@register_metric("peak_motor_current", "A", "largest armature current magnitude, any motor")
def peak_motor_current(ds):
    return _peak_magnitude(ds, "armature_current")


@register_metric("peak_line_current", "A", "largest line current magnitude")
def peak_line_current(ds):
    return _peak_magnitude(ds, "line_current")


@register_metric("peak_tractive_effort", "N", "largest sum of the wheels' longitudinal contact forces")
def peak_tractive_effort(ds):
    return float(ds.contact_force_longitudinal.sum(["wheelset", "side"]).max())


@register_metric("peak_slip_velocity", "m/s", "largest wheel-rail slip velocity magnitude")
def peak_slip_velocity(ds):
    return _peak_magnitude(ds, "slip_velocity")


@register_metric("slip_duration", "s", "time with at least one wheel in macro-slip")
def slip_duration(ds):
    """∫ s(t) dt with s = 1 while any contact is beyond its adhesion maximum, by the trapezoid rule
    over the output samples (so a slip shorter than one output interval is counted partly)."""
    slipping = (ds.macro_slip > 0.5).any([d for d in ds.macro_slip.dims if d != "time"])
    return float(np.trapezoid(slipping.values.astype(float), ds.time.values))


@register_metric("line_energy", "J", "energy taken from the line over the run")
def line_energy(ds):
    return float(ds.line_energy[-1] - ds.line_energy[0])


@register_metric("peak_coupler_force", "N", "largest pulling coupler force (0 for a light engine)")
def peak_coupler_force(ds):
    # a light engine has no trailing train, so nothing loads its coupler
    if "coupler_force" not in ds:
        return 0.0
    return float(ds.coupler_force.max())


DEFAULT_METRICS = ("final_speed", "time_to_speed", "peak_gear_mesh_torque", "peak_motor_current",
                   "slip_duration", "line_energy", "peak_coupler_force")
