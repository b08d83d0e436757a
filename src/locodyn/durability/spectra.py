"""Load spectra: rainflow cycles, range–mean matrices and load-duration distributions.

Cycle counting follows ASTM E1049-85 (2011) §5.4.4 (rainflow counting) through the maintained
``rainflow`` package; this module only extracts the reversal points with numpy first, so that the
package's counting loop sees the reversals and not every sample. The result is the same as calling
``rainflow.extract_cycles`` on the raw samples (tested).

Load-duration distributions (time and revolutions at each load level) are what gear rating uses
(ISO 6336-6: the load spectrum as torque against load cycles, one tooth-load cycle per revolution).
Which shaft's speed counts the revolutions of which torque is fixed in :data:`SHAFT_OF`.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import rainflow
import xarray as xr

from ..fatigue.errors import DurabilityError

DEFAULT_RANGE_BINS = 32
DEFAULT_MEAN_BINS = 16
DEFAULT_LEVEL_BINS = 32
DEFAULT_QUANTITIES = ("gear_mesh_torque", "coupling_torque")

# The shaft whose revolutions count the load cycles of a result variable's torque or force.
# The gear sits on the hollow shaft, which turns with its wheelset (the coupling's twist is
# bounded, so over a run the two differ by less than a revolution); the pinion on the rotor.
SHAFT_OF = {
    "gear_mesh_torque": "wheelset",
    "coupling_torque": "wheelset",
    "drivetrain_gear_mesh_force": "wheelset",
    "pinion_torque": "motor",
    "motor_torque": "motor",
}
SHAFT_PREFIXES = {
    "drivetrain_hollow_shaft_": "wheelset",
    "drivetrain_axle_": "wheelset",
    "drivetrain_rotor_shaft_": "motor",
}
SPEED_VARIABLES = {"wheelset": "wheelset_angular_speed", "motor": "motor_speed"}


@dataclass(frozen=True)
class Cycles:
    """Rainflow cycles of one history; arrays of equal length, one entry per (half) cycle.

    ``range`` is the peak-to-valley range (twice the amplitude), ``mean`` the mean of peak and
    valley, both in the units of the history; ``count`` is 1.0 for a full and 0.5 for a half cycle;
    ``start`` and ``end`` are the sample indices of the cycle's two reversals.
    """

    range: np.ndarray
    mean: np.ndarray
    count: np.ndarray
    start: np.ndarray
    end: np.ndarray

    @property
    def amplitude(self) -> np.ndarray:
        """Cycle amplitude = range / 2."""
        return 0.5 * self.range

    @property
    def total(self) -> float:
        """Number of cycles, half cycles counting one half."""
        return float(self.count.sum())


def _history(values, name="history") -> np.ndarray:
    x = np.asarray(values, dtype=float)
    if x.ndim != 1:
        raise DurabilityError(f"{name}: a one-dimensional array is allowed, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        bad = int(np.flatnonzero(~np.isfinite(x))[0])
        raise DurabilityError(f"{name}[{bad}] = {float(x[bad])!r}: only finite values are allowed")
    return x


def reversals(values) -> np.ndarray:
    """Sample indices of the reversal points (peaks and valleys) of a history.

    As ASTM E1049 and ``rainflow.reversals``: the first and the last sample are reversals; a
    plateau counts once, at its last sample; a point where the slope keeps its sign is dropped.
    """
    x = _history(values)
    n = len(x)
    if n < 2:
        return np.arange(n)
    changes = np.flatnonzero(x[1:] != x[:-1])  # last sample of every plateau but the final one
    ends = np.append(changes, n - 1)
    if len(ends) < 2:
        return np.array([0, n - 1])
    levels = x[ends]
    step = np.diff(levels)
    interior = np.flatnonzero(step[:-1] * step[1:] < 0) + 1
    return np.concatenate(([0], ends[interior], [n - 1]))


def rainflow_cycles(values) -> Cycles:
    """Rainflow cycles of a history (ASTM E1049-85 §5.4.4, via the ``rainflow`` package)."""
    x = _history(values)
    points = reversals(x)
    # (range, mean, count, start, end) rows streamed into one array without a list of tuples
    flat = itertools.chain.from_iterable(rainflow.extract_cycles(x[points]))
    table = np.fromiter(flat, dtype=float).reshape(-1, 5)
    return Cycles(
        range=table[:, 0], mean=table[:, 1], count=table[:, 2],
        start=points[table[:, 3].astype(int)], end=points[table[:, 4].astype(int)],
    )


def bin_edges(low: float, high: float, bins, name: str) -> np.ndarray:
    """Edges from a bin count over [low, high], or given edges (checked increasing)."""
    if isinstance(bins, (int, np.integer)) and not isinstance(bins, bool):
        if bins < 1:
            raise DurabilityError(f"{name} = {bins}: a positive number of bins is allowed")
        if not high > low:  # a constant history still gets one finite bin around its value
            half = 0.5 * max(abs(low), 1.0)
            low, high = low - half, high + half
        return np.linspace(low, high, int(bins) + 1)
    edges = np.asarray(bins, dtype=float)
    if edges.ndim != 1 or len(edges) < 2 or not np.all(np.isfinite(edges)) or np.any(np.diff(edges) <= 0):
        raise DurabilityError(
            f"{name} = {bins!r}: a bin count or at least two finite, strictly increasing edges are allowed"
        )
    return edges


def range_mean_matrix(cycles: Cycles, range_bins=DEFAULT_RANGE_BINS, mean_bins=DEFAULT_MEAN_BINS):
    """Cycle counts binned by range (rows) and mean (columns).

    Returns (counts, range_edges, mean_edges). Automatic bins span 0 … largest range and
    smallest … largest mean; cycles outside given edges are not counted.
    """
    high = float(cycles.range.max()) if len(cycles.range) else 1.0
    range_edges = bin_edges(0.0, high, range_bins, "range_bins")
    means = cycles.mean if len(cycles.mean) else np.zeros(1)
    mean_edges = bin_edges(float(means.min()), float(means.max()), mean_bins, "mean_bins")
    counts, _, _ = np.histogram2d(cycles.range, cycles.mean, bins=[range_edges, mean_edges],
                                  weights=cycles.count)
    return counts, range_edges, mean_edges


def load_duration(load, time, angular_speed=None, level_bins=DEFAULT_LEVEL_BINS):
    """Time and revolutions spent at each load level.

    Each sampling interval [tᵢ, tᵢ₊₁] is taken at the level ½(Lᵢ + Lᵢ₊₁) for Δt = tᵢ₊₁ − tᵢ [s];
    its revolutions are ∫|ω| dt / 2π over the interval by the trapezoidal rule, with ω [rad/s] the
    speed of the shaft that carries the load (a tooth is loaded once per revolution of its wheel).

    Returns (time_at_level [s], revolutions_at_level [1] or None, level_edges).
    Levels outside given edges are not counted.
    """
    load = _history(load, "load")
    time = _history(time, "time")
    if len(time) != len(load):
        raise DurabilityError(f"time has {len(time)} samples but the load has {len(load)}")
    if len(time) < 2:
        raise DurabilityError(f"a load history needs at least two samples, got {len(time)}")
    dt = np.diff(time)
    if np.any(dt <= 0):
        bad = int(np.flatnonzero(dt <= 0)[0])
        raise DurabilityError(f"time[{bad + 1}] = {float(time[bad + 1])!r} does not follow time[{bad}] = "
                              f"{float(time[bad])!r}: times must increase strictly")
    level = 0.5 * (load[1:] + load[:-1])
    edges = bin_edges(float(load.min()), float(load.max()), level_bins, "level_bins")
    time_at_level, _ = np.histogram(level, bins=edges, weights=dt)
    revolutions_at_level = None
    if angular_speed is not None:
        speed = np.abs(_history(angular_speed, "angular_speed"))
        if len(speed) != len(load):
            raise DurabilityError(f"angular_speed has {len(speed)} samples but the load has {len(load)}")
        turns = 0.5 * (speed[1:] + speed[:-1]) * dt / (2 * np.pi)
        revolutions_at_level, _ = np.histogram(level, bins=edges, weights=turns)
    return time_at_level, revolutions_at_level, edges


def carrying_shaft(quantity: str) -> str | None:
    """'wheelset' or 'motor': whose revolutions count the cycles of a result variable, or None."""
    if quantity in SHAFT_OF:
        return SHAFT_OF[quantity]
    for prefix, shaft in SHAFT_PREFIXES.items():
        if quantity.startswith(prefix):
            return shaft
    return None


def _per_wheelset(ds: xr.Dataset, name: str, what: str) -> xr.DataArray:
    """A (time, wheelset) or (time, motor) variable with motor Sk taken as wheelset k."""
    if name not in ds:
        raise DurabilityError(f"results lack '{name}', needed for {what}")
    array = ds[name]
    if array.dims == ("time", "wheelset"):
        return array
    if array.dims == ("time", "motor"):
        if "wheelset" in ds.coords and ds.sizes["motor"] == ds.sizes["wheelset"]:
            # motor Sk drives wheelset k (README, Results)
            return array.rename(motor="wheelset").assign_coords(wheelset=ds.wheelset.values)
        return array.rename(motor="wheelset")
    raise DurabilityError(
        f"'{name}' has dimensions {array.dims}; allowed: (time, wheelset) or (time, motor)"
    )


def load_history(ds: xr.Dataset, quantity: str) -> xr.DataArray:
    """A load result variable as (time, wheelset)."""
    return _per_wheelset(ds, quantity, "its load spectrum")


def shaft_speed(ds: xr.Dataset, quantity: str) -> tuple[xr.DataArray | None, str]:
    """Angular speed [rad/s] (time, wheelset) of the shaft carrying a quantity, and its variable name."""
    shaft = carrying_shaft(quantity)
    if shaft is None:
        return None, ""
    name = SPEED_VARIABLES[shaft]
    if shaft == "motor" and quantity.startswith("drivetrain_") and "drivetrain_rotor_angular_speed" in ds:
        name = "drivetrain_rotor_angular_speed"
    return _per_wheelset(ds, name, f"the revolutions of {quantity}"), name


def _check_results(ds: xr.Dataset, quantities) -> None:
    if "time" not in ds.coords:
        raise DurabilityError("results lack the coordinate 'time'")
    missing = [q for q in quantities if q not in ds]
    if missing:
        present = sorted(n for n in ds.data_vars if carrying_shaft(n))
        raise DurabilityError(
            f"quantities: results lack {', '.join(map(repr, missing))} "
            f"(load variables present: {', '.join(present) or 'none'})"
        )


def load_spectra(ds: xr.Dataset, quantities=DEFAULT_QUANTITIES, range_bins=DEFAULT_RANGE_BINS,
                 mean_bins=DEFAULT_MEAN_BINS, level_bins=DEFAULT_LEVEL_BINS,
                 skip_missing: bool = True) -> xr.Dataset:
    """Rainflow range–mean matrices and load-duration distributions of result variables.

    For every quantity ``q`` (a (time, wheelset) or (time, motor) variable of a results Dataset)
    the Dataset has, per wheelset: ``q_cycle_count`` (q_range, q_mean) rainflow cycles,
    ``q_range_spectrum`` (q_range) cycles by range, ``q_time_at_level`` [s] and
    ``q_revolutions_at_level`` [1] (q_level), with the bin centres as coordinates and the edges as
    ``q_range_edges``, ``q_mean_edges``, ``q_level_edges``. Bins are common to all wheelsets.
    A default quantity the results lack (``coupling_torque`` of a rigid drive) is skipped when
    ``skip_missing``; one asked for by name must exist.
    """
    quantities = tuple(quantities)
    if skip_missing and quantities == DEFAULT_QUANTITIES:
        quantities = tuple(q for q in quantities if q in ds)
    _check_results(ds, quantities)
    time = ds.time.values
    data, coords = {}, {}
    for q in quantities:
        load = load_history(ds, q)
        units = load.attrs.get("units", "")
        label = load.attrs.get("long_name", q)
        wheelsets = load.wheelset.values
        cycles = [rainflow_cycles(load.sel(wheelset=w).values) for w in wheelsets]
        high = max((float(c.range.max()) for c in cycles if len(c.range)), default=1.0)
        means = np.concatenate([c.mean for c in cycles] + [np.zeros(0)])
        range_edges = bin_edges(0.0, high, range_bins, "range_bins")
        mean_edges = bin_edges(float(means.min()) if len(means) else 0.0,
                               float(means.max()) if len(means) else 0.0, mean_bins, "mean_bins")
        level_edges = bin_edges(float(load.min()), float(load.max()), level_bins, "level_bins")
        matrices = np.stack([range_mean_matrix(c, range_edges, mean_edges)[0] for c in cycles])
        speed, speed_name = shaft_speed(ds, q)
        times, turns = [], []
        for w in wheelsets:
            omega = None if speed is None else speed.sel(wheelset=w).values
            at_level, revolutions, _ = load_duration(load.sel(wheelset=w).values, time, omega, level_edges)
            times.append(at_level)
            turns.append(revolutions)
        for axis, edges, what in ((f"{q}_range", range_edges, "cycle range"),
                                  (f"{q}_mean", mean_edges, "cycle mean"),
                                  (f"{q}_level", level_edges, "load level")):
            coords[axis] = (axis, 0.5 * (edges[1:] + edges[:-1]),
                            {"units": units, "long_name": f"{what} of {label} (bin centre)"})
            data[f"{axis}_edges"] = xr.Variable(f"{axis}_edge", edges,
                                                {"units": units, "long_name": f"{what} bin edges of {label}"})
        data[f"{q}_cycle_count"] = xr.Variable(
            ("wheelset", f"{q}_range", f"{q}_mean"), matrices,
            {"units": "1", "long_name": f"rainflow cycles of {label} by range and mean (half cycles count 0.5)"})
        data[f"{q}_range_spectrum"] = xr.Variable(
            ("wheelset", f"{q}_range"), matrices.sum(axis=2),
            {"units": "1", "long_name": f"rainflow cycles of {label} by range"})
        data[f"{q}_time_at_level"] = xr.Variable(
            ("wheelset", f"{q}_level"), np.stack(times),
            {"units": "s", "long_name": f"time at each level of {label}"})
        if speed is not None:
            data[f"{q}_revolutions_at_level"] = xr.Variable(
                ("wheelset", f"{q}_level"), np.stack(turns),
                {"units": "1", "long_name": f"revolutions at each level of {label}",
                 "shaft_speed": speed_name})
        coords["wheelset"] = ("wheelset", wheelsets, {"long_name": "wheelset, from the front"})
    attrs = {"title": "locodyn load spectra", "quantities": " ".join(quantities),
             "counting": "rainflow, ASTM E1049-85 (2011) 5.4.4, package rainflow " + rainflow.__version__}
    return xr.Dataset(data, coords=coords, attrs=attrs)
