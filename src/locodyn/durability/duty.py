"""Duty cycle → damage per year, expected life and the overhaul or inspection interval.

A duty file (TOML; every key checked, unknown keys are errors)::

    description = "EU07 in mixed service"
    km_per_year = 150000.0        # [km] distance run per year
    days_per_year = 300.0         # [d] days in service per year (needed by per_day entries)
    damage_fraction = 0.5         # overhaul / inspection when this fraction of the damage sum is used
    reference_interval = 720000.0 # [km] optional: an interval to set the result beside (EU07 P4)
    vehicle = "eu07"              # optional: the vehicle description (built-in name or TOML path)
                                  # whose durability tables rate every run; default: each run's own
                                  # vehicle, its scenario's overrides applied

    [[entries]]
    name = "passenger start"      # optional, default the scenario's or file's name
    scenario = "eu07-startup"     # a built-in scenario or a scenario file, run here ...
    per_1000_km = 5.0             # ... this many times per 1000 km, or
    [[entries]]
    results = "freight.nc"        # ... a results file of 'locodyn run'
    per_day = 4.0                 # this many times per day in service

Paths are relative to the duty file. Every run is rated against the same components and S–N
curves; its gear pair is its vehicle's, with K_v = 1 where the run simulated the mesh excitation
(:func:`locodyn.durability.data.rated_parameters`). Damage per year D_y = Σₑ nₑ Dₑ (nₑ runs per year, Dₑ the
damage of one run); life = 1/D_y years and km_per_year/D_y km; the interval is damage_fraction
times the life. Each component's damage is per wheelset; the table reports the worst wheelset.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Callable

import numpy as np
import xarray as xr
from pydantic import Field, model_validator

from ..fatigue.errors import DurabilityError
from ..fatigue.parameters import DurabilityParameters
from ..fatigue.schema import Strict, read_toml, validate
from .damage import component_damage
from .data import load_durability_parameters, mesh_dynamics_simulated, rated_parameters, run_durability_parameters
from .spectra import DEFAULT_LEVEL_BINS, DEFAULT_MEAN_BINS, DEFAULT_RANGE_BINS, bin_edges, \
    load_duration, load_history, rainflow_cycles, range_mean_matrix, shaft_speed

KILOMETRE = 1000.0          # [m]
YEAR = 365.25 * 86400.0     # [s] Julian year
SPECTRUM_QUANTITY = "gear_mesh_torque"
# loads only flexible drive trains have: a run without them leaves their components out
FLEXIBLE_ONLY = ("coupling_torque", "drivetrain_")

NonNegative = Annotated[float, Field(ge=0.0)]
Positive = Annotated[float, Field(gt=0.0)]


class Entry(Strict):
    """One kind of run in the duty: what to run or read, and how often."""

    name: str = ""
    scenario: Annotated[str, Field(min_length=1)] | None = None
    """A built-in scenario name or a scenario TOML file, simulated by the analysis."""
    results: Annotated[str, Field(min_length=1)] | None = None
    """A results file (netCDF) written by 'locodyn run'."""
    per_day: NonNegative | None = None
    """Runs per day in service."""
    per_1000_km: NonNegative | None = None
    """Runs per 1000 km."""

    @model_validator(mode="after")
    def _one_each(self):
        if (self.scenario is None) == (self.results is None):
            raise ValueError("give exactly one of 'scenario' and 'results'")
        if (self.per_day is None) == (self.per_1000_km is None):
            raise ValueError("give exactly one of 'per_day' and 'per_1000_km'")
        return self

    @property
    def label(self) -> str:
        return self.name or Path(self.scenario or self.results).stem


class Duty(Strict):
    """A duty cycle: the runs a vehicle makes, how often, and its yearly mileage."""

    description: str = ""
    km_per_year: Positive
    days_per_year: Annotated[float, Field(gt=0.0, le=366.0)] | None = None
    damage_fraction: Annotated[float, Field(gt=0.0, le=1.0)]
    reference_interval: Positive | None = None
    vehicle: Annotated[str, Field(min_length=1)] | None = None
    """The vehicle description whose durability tables rate the runs; default each run's own."""
    entries: Annotated[list[Entry], Field(min_length=1)]

    @model_validator(mode="after")
    def _days_given(self):
        daily = [e.label for e in self.entries if e.per_day is not None]
        if daily and self.days_per_year is None:
            raise ValueError(f"entries {', '.join(daily)} count per_day: give days_per_year")
        return self

    def runs_per_year(self, entry: Entry) -> float:
        if entry.per_day is not None:
            return entry.per_day * self.days_per_year
        return entry.per_1000_km * self.km_per_year / 1000.0


def load_duty(source: str | Path) -> tuple[Duty, Path]:
    """A duty file → (Duty, its folder); every problem reported with its key and value."""
    path = Path(source)
    data = read_toml(path, "duty file")
    duty = validate(Duty, data, f"duty file {path}")
    folder = path.parent
    if duty.vehicle is not None:  # data that do not load stop the analysis before any run
        try:
            load_durability_parameters(duty.vehicle, relative_to=folder)
        except DurabilityError as exc:
            raise DurabilityError(f"duty file {path}: 'vehicle' = {duty.vehicle!r}: {exc}") from None
    for i, entry in enumerate(duty.entries):
        target = _results_path(entry, folder)
        if target is not None and not target.is_file():
            raise DurabilityError(f"duty file {path}: 'entries[{i}].results' = {entry.results!r}: "
                                  f"no such file ({target})")
        if entry.scenario is not None:
            _check_scenario(entry, folder, f"duty file {path}: 'entries[{i}].scenario'",
                            needs_data=duty.vehicle is None)
    return duty, folder


def _results_path(entry: Entry, folder: Path) -> Path | None:
    if entry.results is None:
        return None
    path = Path(entry.results)
    return path if path.is_absolute() else folder / path


def _scenario_source(entry: Entry, folder: Path) -> str:
    from ..scenario import builtin_scenarios

    if entry.scenario in builtin_scenarios():
        return entry.scenario
    path = Path(entry.scenario)
    return str(path if path.is_absolute() else folder / path)


def _check_scenario(entry: Entry, folder: Path, key: str, needs_data: bool) -> None:
    """The scenario loads, and (``needs_data``) its vehicle has durability data, before any run."""
    from ..scenario import load_scenario

    try:
        scenario, _ = load_scenario(_scenario_source(entry, folder))
        if needs_data:
            scenario.vehicle_description().durability_parameters()
    except ValueError as exc:
        raise DurabilityError(f"{key} = {entry.scenario!r}: {exc}") from None


@dataclass
class _RunDamage:
    """What one entry contributes: its damage and the cycle levels behind it."""

    label: str
    source: str
    runs_per_year: float
    dynamic_factor: float              # K_v the run's teeth were rated with (nan: no gear pair)
    mesh_excitation: bool              # the run simulated the mesh-stiffness variation
    damage: np.ndarray                 # (component, wheelset)
    cycles: np.ndarray
    peak: np.ndarray
    duration: float
    distance: float
    levels: dict = field(default_factory=dict)   # (component, wheelset index) → (levels, counts)
    spectrum: dict = field(default_factory=dict)  # wheelset index → (load, time, speed)


def required_variables(parameters: DurabilityParameters) -> list[str]:
    """Result variables every run must have for this durability set (flexible-only loads aside)."""
    needed = {"wheelset_angular_speed"}
    for component in parameters.durability.values():
        if not component.load.startswith(FLEXIBLE_ONLY):
            needed.add(component.load)
        if component.cycles == "engagements":
            needed.add("motor_speed" if component.member == "pinion" else "wheelset_angular_speed")
    return sorted(needed)


def check_results(ds: xr.Dataset, parameters: DurabilityParameters, origin: str) -> None:
    """Refuse results that lack what the analysis needs, or that did not complete."""
    if "time" not in ds.coords or ds.sizes.get("time", 0) < 2:
        raise DurabilityError(f"{origin}: not a locodyn results file (no 'time' with two samples or more)")
    missing = [name for name in required_variables(parameters) if name not in ds]
    if missing:
        raise DurabilityError(f"{origin}: results lack {', '.join(missing)}, needed for the durability "
                              f"analysis (components {', '.join(parameters.durability)})")
    if not int(ds.attrs.get("complete", 1)):
        raise DurabilityError(f"{origin}: the run did not complete ({ds.attrs.get('message', '')}); "
                              "its loads stop early and would understate the damage")


def _entry_damage(ds: xr.Dataset, parameters: DurabilityParameters, label: str, source: str,
                  runs_per_year: float) -> _RunDamage:
    names = list(parameters.durability)
    n_wheelsets = ds.sizes["wheelset"]
    shape = (len(names), n_wheelsets)
    damage, cycles, peak = (np.full(shape, np.nan) for _ in range(3))
    levels = {}
    for i, name in enumerate(names):
        component = parameters.durability[name]
        if component.load not in ds:
            continue
        result = component_damage(ds, component, parameters.gear_pair)
        damage[i], cycles[i], peak[i] = result["damage"], result["cycles"], result["peak_level"]
        levels.update({(i, w): pair for w, pair in enumerate(result["counted"])})
    time = ds.time.values
    load = load_history(ds, SPECTRUM_QUANTITY)
    speed, _ = shaft_speed(ds, SPECTRUM_QUANTITY)
    spectrum = {w: (load.isel(wheelset=w).values, time, speed.isel(wheelset=w).values)
                for w in range(n_wheelsets)}
    distance = float(ds.distance[-1] - ds.distance[0]) if "distance" in ds else float("nan")
    factor = parameters.gear_pair.v("dynamic_factor") if parameters.gear_pair is not None else float("nan")
    return _RunDamage(label, source, runs_per_year, factor, mesh_dynamics_simulated(ds), damage, cycles, peak, float(time[-1] - time[0]),
                      distance, levels, spectrum)


def _reserve_factor(runs: list[_RunDamage], component, i: int, w: int, years: float, fraction: float) -> float:
    """The factor k on every cycle's level with Σ damage over ``years`` = ``fraction``."""
    pairs = [(run.runs_per_year * years, run.levels[(i, w)]) for run in runs if (i, w) in run.levels]
    pairs = [(weight, lv) for weight, lv in pairs if weight > 0 and len(lv[0])]
    if not pairs:
        return float("nan")

    def damage(k):
        return sum(weight * np.sum(counts / component.curve.cycles_to_failure(k * lv))
                   for weight, (lv, counts) in pairs)

    low, high = 1e-3, 1e3
    if damage(high) < fraction:
        return float("inf")
    if damage(low) >= fraction:
        return low
    for _ in range(60):  # bisection in log k: the damage never falls as the levels grow
        middle = np.sqrt(low * high)
        if damage(middle) >= fraction:
            high = middle
        else:
            low = middle
    return float(np.sqrt(low * high))


def durability_analysis(duty, progress: Callable[[str], None] | None = None) -> xr.Dataset:
    """Damage per run and per year, life and interval of every component under a duty.

    ``duty``: a duty file path, or a (Duty, folder) pair. ``progress`` receives one line per run
    or file read. Returns a Dataset over (entry, component, wheelset); see the README's duty
    section for its variables.
    """
    from .. import run as simulate
    from ..results import open_results

    duty, folder = load_duty(duty) if isinstance(duty, (str, Path)) else duty
    say = progress or (lambda message: None)
    named = (load_durability_parameters(duty.vehicle, relative_to=folder) if duty.vehicle else None)
    first: DurabilityParameters | None = None
    runs: list[_RunDamage] = []
    simulated: dict[str, xr.Dataset] = {}
    for i, entry in enumerate(duty.entries):
        origin = f"entries[{i}] ({entry.label})"
        if entry.results is not None:
            path = _results_path(entry, folder)
            say(f"reading {path}")
            try:
                ds = open_results(path)
            except (OSError, ValueError) as exc:
                raise DurabilityError(f"{origin}: cannot read '{path}' as a results file: {exc}") from None
            source = str(path)
        else:
            source = _scenario_source(entry, folder)
            if source not in simulated:
                say(f"running {source}")
                simulated[source] = simulate(source)
            ds = simulated[source]
        parameters = named or run_durability_parameters(ds, f"{origin}, {source}")
        if first is None:
            first = parameters
        elif parameters.durability != first.durability:
            raise DurabilityError(
                f"{origin}, {source}: vehicle {parameters.name!r} rates other components or S-N curves "
                f"than entries[0] ({first.name!r}); the runs of one duty share them (name one "
                "vehicle with vehicle = \"...\" in the duty file)")
        check_results(ds, parameters, f"{origin}, {source}")
        rated = rated_parameters(parameters, ds)
        runs.append(_entry_damage(ds, rated, entry.label, source, duty.runs_per_year(entry)))
    return _assemble(duty, first, runs)


def _spectra(runs: list[_RunDamage]):
    """Per-year gear-mesh-torque spectra on common bins, wheelset by wheelset."""
    all_cycles = {(r, w): rainflow_cycles(load) for r, run in enumerate(runs)
                  for w, (load, _, _) in run.spectrum.items()}
    ranges = np.concatenate([c.range for c in all_cycles.values()] + [np.zeros(1)])
    means = np.concatenate([c.mean for c in all_cycles.values()] + [np.zeros(1)])
    loads = np.concatenate([load for run in runs for load, _, _ in run.spectrum.values()])
    range_edges = bin_edges(0.0, float(ranges.max()), DEFAULT_RANGE_BINS, "range_bins")
    mean_edges = bin_edges(float(means.min()), float(means.max()), DEFAULT_MEAN_BINS, "mean_bins")
    level_edges = bin_edges(float(loads.min()), float(loads.max()), DEFAULT_LEVEL_BINS, "level_bins")
    n_wheelsets = len(runs[0].spectrum)
    matrix = np.zeros((n_wheelsets, len(range_edges) - 1, len(mean_edges) - 1))
    time_at = np.zeros((n_wheelsets, len(level_edges) - 1))
    turns_at = np.zeros_like(time_at)
    for r, run in enumerate(runs):
        for w, (load, time, speed) in run.spectrum.items():
            matrix[w] += run.runs_per_year * range_mean_matrix(all_cycles[(r, w)], range_edges, mean_edges)[0]
            at_level, turns, _ = load_duration(load, time, speed, level_edges)
            time_at[w] += run.runs_per_year * at_level
            turns_at[w] += run.runs_per_year * turns
    return matrix, time_at, turns_at, range_edges, mean_edges, level_edges


def _assemble(duty: Duty, parameters: DurabilityParameters, runs: list[_RunDamage]) -> xr.Dataset:
    names = list(parameters.durability)
    per_run = np.stack([run.damage for run in runs])                 # (entry, component, wheelset)
    rate = np.array([run.runs_per_year for run in runs])
    per_year = np.einsum("e,ecw->cw", rate, per_run)
    distance_per_year = duty.km_per_year * KILOMETRE
    with np.errstate(divide="ignore"):
        life_years = np.where(per_year > 0, 1.0 / per_year, np.inf)
    life_years = np.where(np.isnan(per_year), np.nan, life_years)
    reference = duty.reference_interval * KILOMETRE if duty.reference_interval else None
    reserve = np.full(per_year.shape, np.nan)
    if reference is not None:
        years = reference / distance_per_year
        for i, name in enumerate(names):
            for w in range(per_year.shape[1]):
                if not np.isnan(per_year[i, w]):
                    reserve[i, w] = _reserve_factor(runs, parameters.durability[name], i, w, years,
                                                    duty.damage_fraction)
    matrix, time_at, turns_at, range_edges, mean_edges, level_edges = _spectra(runs)
    entry_dims, cw = ("entry",), ("component", "wheelset")
    q = SPECTRUM_QUANTITY
    data = {
        "runs_per_year": (entry_dims, rate, {"units": "1/year", "long_name": "runs per year"}),
        "mesh_excitation": (entry_dims, [int(r.mesh_excitation) for r in runs], {"units": "1", "long_name": "1: the run simulated the gear-mesh stiffness variation (mesh excitation)"}),
        "dynamic_factor": (entry_dims, [r.dynamic_factor for r in runs], {"units": "1", "long_name": "ISO 6336 dynamic factor K_v the run's gear teeth were rated with (1: the run simulated the mesh excitation)"}),
        "run_duration": (entry_dims, [r.duration for r in runs], {"units": "s", "long_name": "simulated time of one run"}),
        "run_distance": (entry_dims, [r.distance for r in runs], {"units": "m", "long_name": "distance of one run"}),
        "damage_per_run": (("entry",) + cw, per_run, {"units": "1", "long_name": "Palmgren-Miner damage of one run (per tooth for gear teeth)"}),
        "cycles_per_run": (("entry",) + cw, np.stack([r.cycles for r in runs]), {"units": "1", "long_name": "load cycles of one run (per tooth for gear teeth)"}),
        "peak_level_ratio": (("entry",) + cw, np.stack([r.peak for r in runs]) / np.array(
            [parameters.durability[n].curve.knee_level.value for n in names])[None, :, None],
            {"units": "1", "long_name": "largest cycle level of one run over the S-N knee level"}),
        "damage_per_year": (cw, per_year, {"units": "1/year", "long_name": "damage per year of the duty"}),
        "life_time": (cw, life_years * YEAR, {"units": "s", "long_name": "expected life (damage sum 1); infinite: no damage"}),
        "life_distance": (cw, life_years * distance_per_year, {"units": "m", "long_name": "distance run in the expected life"}),
        "interval_time": (cw, duty.damage_fraction * life_years * YEAR, {"units": "s", "long_name": f"overhaul interval: damage fraction {duty.damage_fraction:g} used"}),
        "interval_distance": (cw, duty.damage_fraction * life_years * distance_per_year, {"units": "m", "long_name": f"overhaul interval in distance: damage fraction {duty.damage_fraction:g} used"}),
        f"{q}_cycle_count_per_year": (("wheelset", "range_bin", "mean_bin"), matrix, {"units": "1/year", "long_name": "rainflow cycles of the gear-mesh torque per year by range and mean"}),
        f"{q}_time_at_level_per_year": (("wheelset", "level_bin"), time_at, {"units": "s/year", "long_name": "time per year at each gear-mesh torque level"}),
        f"{q}_revolutions_at_level_per_year": (("wheelset", "level_bin"), turns_at, {"units": "1/year", "long_name": "gear (wheelset) revolutions per year at each gear-mesh torque level"}),
        "range_edges": (("range_edge",), range_edges, {"units": "N m", "long_name": "gear-mesh torque range bin edges"}),
        "mean_edges": (("mean_edge",), mean_edges, {"units": "N m", "long_name": "gear-mesh torque mean bin edges"}),
        "level_edges": (("level_edge",), level_edges, {"units": "N m", "long_name": "gear-mesh torque level bin edges"}),
    }
    if reference is not None:
        data["damage_at_reference_interval"] = (cw, per_year * reference / distance_per_year, {
            "units": "1", "long_name": f"damage used in the reference interval of {duty.reference_interval:g} km"})
        data["reserve_factor"] = (cw, reserve, {
            "units": "1", "long_name": f"factor on every cycle's S-N level (stress or torque) that would use the damage fraction {duty.damage_fraction:g} in the reference interval"})
    wheelsets = np.arange(1, per_year.shape[1] + 1)
    coords = {
        "entry": ("entry", [r.label for r in runs], {"long_name": "duty entry"}),
        "component": ("component", names, {"long_name": "drive-train component"}),
        "wheelset": ("wheelset", wheelsets, {"long_name": "wheelset, from the front"}),
        "range_bin": ("range_bin", 0.5 * (range_edges[1:] + range_edges[:-1]), {"units": "N m", "long_name": "gear-mesh torque range (bin centre)"}),
        "mean_bin": ("mean_bin", 0.5 * (mean_edges[1:] + mean_edges[:-1]), {"units": "N m", "long_name": "gear-mesh torque mean (bin centre)"}),
        "level_bin": ("level_bin", 0.5 * (level_edges[1:] + level_edges[:-1]), {"units": "N m", "long_name": "gear-mesh torque level (bin centre)"}),
    }
    attrs = {
        "title": "locodyn durability analysis",
        "description": duty.description,
        "durability_set": parameters.name,
        "dynamic_factor_source": parameters.gear_pair.dynamic_factor.source if parameters.gear_pair else "",
        "km_per_year": duty.km_per_year,
        "damage_fraction": duty.damage_fraction,
        "reference_interval_km": duty.reference_interval or 0.0,
        "sources": "\n".join(f"{r.label}: {r.source}" for r in runs),
        "component_descriptions": "\n".join(f"{n}: {c.description}" for n, c in parameters.durability.items()),
        "level_units": " ".join(f"{n}={parameters.durability[n].curve.units.replace(' ', '')}" for n in names),
        "missing": "; ".join(sorted({f"{n} ({parameters.durability[n].load})" for r in runs
                                     for i, n in enumerate(names) if np.isnan(r.damage[i]).all()})),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)
