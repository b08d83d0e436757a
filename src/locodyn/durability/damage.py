"""Palmgren–Miner damage and damage-equivalent loads, on arrays and on a run's results.

Miner: D = Σ nᵢ / N(Sᵢ), with N from the S–N curve at the cycle's level Sᵢ (the curve says
whether that is the cycle's amplitude = range/2 or its range). Damage-equivalent load
(wind-energy practice; NREL pyFAST ``tools/fatigue.py``, MHKiT ``loads/general.py``):
DEL = (Σ nᵢ Sᵢ^m / N_eq)^(1/m) for a chosen slope m and number of equivalent cycles N_eq.

Gear teeth: a tooth is loaded once per revolution of its wheel, a 0 → σ pulse at the stress the
mesh torque gives at that moment; between engagements it is unloaded. The rainflow count of a
tooth's stress history is therefore its engagement pulses, not the cycles of the continuous mesh
torque. :func:`engagement_loads` samples the load at every tooth engagement (z per revolution,
evenly spread over the revolution), and the damage per tooth is the Miner sum over these pulses
divided by z: the mean damage of the wheel's teeth (ISO 6336-6 counts load cycles the same way,
one per revolution at the level of the load spectrum).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..fatigue.errors import DurabilityError
from ..fatigue.parameters import Component, DurabilityParameters, GearPair
from ..fatigue.sn import SNCurve
from .data import rated_parameters
from .spectra import Cycles, load_history, rainflow_cycles, shaft_speed


# a variable carried by each member's shaft, to find that shaft's speed (spectra.SHAFT_OF)
MEMBER_LOAD = {"pinion": "pinion_torque", "gear": "gear_mesh_torque"}


def cycle_damage(levels, counts, curve: SNCurve) -> np.ndarray:
    """Damage nᵢ / N(Sᵢ) of each cycle [1]; S in the curve's measure and units."""
    return np.asarray(counts, dtype=float) / curve.cycles_to_failure(levels)


def miner_damage(levels, counts, curve: SNCurve) -> float:
    """Palmgren–Miner damage D = Σ nᵢ / N(Sᵢ) [1]."""
    return float(np.sum(cycle_damage(levels, counts, curve)))


def cycles_damage(cycles: Cycles, curve: SNCurve) -> float:
    """Miner damage of rainflow cycles, each at the curve's level (amplitude or range)."""
    return miner_damage(curve.levels(cycles), cycles.count, curve)


def rainflow_damage(history, curve: SNCurve) -> float:
    """Miner damage of a load history: rainflow cycles (ASTM E1049) against an S–N curve."""
    return cycles_damage(rainflow_cycles(history), curve)


def damage_equivalent_load(levels, counts, slope: float, equivalent_cycles: float) -> float:
    """DEL = (Σ nᵢ Sᵢ^m / N_eq)^(1/m), in the units and measure of the levels Sᵢ."""
    if not slope > 0:
        raise DurabilityError(f"slope = {slope!r}: must be > 0")
    if not equivalent_cycles > 0:
        raise DurabilityError(f"equivalent_cycles = {equivalent_cycles!r}: must be > 0")
    levels = np.abs(np.asarray(levels, dtype=float))
    return float((np.sum(np.asarray(counts, dtype=float) * levels ** slope) / equivalent_cycles) ** (1.0 / slope))


def revolutions(time, angular_speed) -> np.ndarray:
    """Cumulative revolutions ∫|ω| dt / 2π [1] at each sample (trapezoidal rule), from 0."""
    speed = np.abs(np.asarray(angular_speed, dtype=float))
    turns = 0.5 * (speed[1:] + speed[:-1]) * np.diff(np.asarray(time, dtype=float)) / (2 * math.pi)
    return np.concatenate(([0.0], np.cumsum(turns)))


def engagement_loads(load, time, angular_speed, teeth: int) -> np.ndarray:
    """The load at every tooth engagement of a wheel with ``teeth`` teeth.

    Engagements happen at the cumulative revolutions (k + ½)/z, k = 0, 1, …; the load there is
    interpolated linearly between the samples on either side.
    """
    load = np.asarray(load, dtype=float)
    turns = revolutions(time, angular_speed)
    count = int(math.floor(turns[-1] * teeth - 0.5)) + 1 if turns[-1] * teeth >= 0.5 else 0
    if count == 0:
        return np.zeros(0)
    at = (np.arange(count) + 0.5) / teeth
    after = np.clip(np.searchsorted(turns, at, side="left"), 1, len(turns) - 1)
    before = after - 1
    span = turns[after] - turns[before]
    fraction = np.where(span > 0, (at - turns[before]) / np.where(span > 0, span, 1.0), 1.0)
    return load[before] + fraction * (load[after] - load[before])


def pulse_history(peaks) -> np.ndarray:
    """0, |p₁|, 0, |p₂|, …, 0: a tooth's stress history of unloaded gaps and engagement pulses."""
    history = np.zeros(2 * len(peaks) + 1)
    history[1::2] = np.abs(peaks)
    return history


def _level_history(load: np.ndarray, component: Component, gear_pair: GearPair | None) -> np.ndarray:
    if component.stress == "load":
        return load
    return np.asarray(gear_pair.stress(load, component.stress, component.member))


def counted_cycles(ds: xr.Dataset, component: Component, gear_pair: GearPair | None = None):
    """Per wheelset: (S–N levels of the counted cycles, their counts), and the counts' weight.

    Levels are in the curve's measure and units; for engagement counting the counts are per
    tooth (all engagements of the wheel divided by its teeth).
    """
    if component.load not in ds:
        raise DurabilityError(f"results lack '{component.load}', the load of this component")
    loads = load_history(ds, component.load)
    if component.stress == "load":
        have = loads.attrs.get("units", "")
        if have and have != component.curve.units:
            raise DurabilityError(f"'{component.load}' is in {have!r} but its curve.units = "
                                  f"{component.curve.units!r}")
    time = ds.time.values
    speed, teeth = None, 1
    if component.cycles == "engagements":
        speed, _ = shaft_speed(ds, MEMBER_LOAD[component.member])
        teeth = int(gear_pair.v(f"{component.member}_teeth"))
    out = []
    for w in loads.wheelset.values:
        history = loads.sel(wheelset=w).values
        if component.cycles == "engagements":
            at = engagement_loads(history, time, speed.sel(wheelset=w).values, teeth)
            cycles = rainflow_cycles(pulse_history(_level_history(at, component, gear_pair)))
        else:
            cycles = rainflow_cycles(_level_history(history, component, gear_pair))
        out.append((component.curve.levels(cycles), cycles.count / teeth))
    return out


def component_damage(ds: xr.Dataset, component: Component, gear_pair: GearPair | None = None,
                     equivalent_cycles: float | None = None) -> dict[str, np.ndarray]:
    """Damage of one component in one run, per wheelset.

    Returns arrays over the wheelsets: ``damage`` [1] (per tooth for engagement counting),
    ``cycles`` [1] counted (per tooth), ``peak_level`` and ``equivalent_level`` (DEL with the
    curve's slope m₁; at ``equivalent_cycles`` if given, else over one cycle per second of the run
    for rainflow counting and over the tooth's own engagements for teeth), both in the curve's
    measure and units; and ``counted``, the (levels, counts) pairs behind them.
    """
    counted = counted_cycles(ds, component, gear_pair)
    time = ds.time.values
    duration = float(time[-1] - time[0]) if len(time) > 1 else 0.0
    curve = component.curve
    out = {key: [] for key in ("damage", "cycles", "peak_level", "equivalent_level")}
    for levels, counts in counted:
        total = float(counts.sum())
        if equivalent_cycles is not None:
            n_eq = equivalent_cycles
        else:  # teeth: the constant pulse over the same engagements; shafts: one cycle per second
            n_eq = max(total if component.cycles == "engagements" else duration, 1.0)
        out["damage"].append(miner_damage(levels, counts, curve))
        out["cycles"].append(total)
        out["peak_level"].append(float(levels.max()) if len(levels) else 0.0)
        out["equivalent_level"].append(
            damage_equivalent_load(levels, counts, curve.slope.value, n_eq) if len(levels) else 0.0)
    result = {key: np.array(values) for key, values in out.items()}
    result["counted"] = counted
    return result


def run_damage(ds: xr.Dataset, parameters: DurabilityParameters) -> xr.Dataset:
    """Damage of every component of a durability set in one run: (component, wheelset).

    A component whose load the run lacks (``coupling_torque`` of a rigid drive) gets NaN and its
    name in ``attrs["missing"]``. The teeth are rated with K_v = 1 if the run simulated the mesh
    excitation (:func:`locodyn.durability.data.rated_parameters`); ``attrs["dynamic_factor"]``.
    """
    parameters = rated_parameters(parameters, ds)
    names = list(parameters.durability)
    wheelsets = ds.wheelset.values
    shape = (len(names), len(wheelsets))
    values = {key: np.full(shape, np.nan) for key in ("damage", "cycles", "peak_level", "equivalent_level")}
    missing = []
    for i, name in enumerate(names):
        component = parameters.durability[name]
        if component.load not in ds:
            missing.append(f"{name} ({component.load})")
            continue
        result = component_damage(ds, component, parameters.gear_pair)
        for key in values:
            values[key][i] = result[key]
    knee = np.array([parameters.durability[n].curve.knee_level.value for n in names])[:, None]
    dims = ("component", "wheelset")
    data = {
        "damage": (dims, values["damage"], {"units": "1", "long_name": "Palmgren-Miner damage in the run"}),
        "cycles": (dims, values["cycles"], {"units": "1", "long_name": "load cycles counted (per tooth for gear teeth)"}),
        "peak_level_ratio": (dims, values["peak_level"] / knee,
                             {"units": "1", "long_name": "largest cycle level over the S-N knee level"}),
        "equivalent_level_ratio": (dims, values["equivalent_level"] / knee,
                                   {"units": "1", "long_name": "damage-equivalent level (slope m1; teeth: over their engagements, shafts: 1 cycle per second) over the S-N knee level"}),
    }
    coords = {"component": ("component", names, {"long_name": "drive-train component"}),
              "wheelset": ("wheelset", wheelsets, {"long_name": "wheelset, from the front"})}
    attrs = {"missing": "; ".join(missing)}
    if parameters.gear_pair is not None:
        attrs["dynamic_factor"] = parameters.gear_pair.v("dynamic_factor")
        attrs["dynamic_factor_source"] = parameters.gear_pair.dynamic_factor.source
    return xr.Dataset(data, coords=coords, attrs=attrs)
