"""Scenario → system → integration → xarray.Dataset.

:func:`build` turns a scenario into an assembled, compiled system (:class:`Simulation`) without
running it; :func:`run` integrates it and returns the results. A scenario is a built-in name, a
TOML path, a dict in the scenario format or a :class:`~locodyn.scenario.Scenario`; ``overrides``
replace vehicle values by dotted name on top of the scenario's own.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import tomli_w
import xarray as xr

from ._version import __version__
from .contact.creep import CREEP_LAWS
from .results import build_dataset
from .scenario import Scenario, ScenarioError, load_scenario, parse_scenario
from .solver.segments import integrate, warm_up
from .system.assembler import System
from .system.codegen import Compiled, compile_system, fill_linear_block, userdata
from .solver.equilibrium import EquilibriumError, steady_state
from .vehicle.longitudinal import FlexibleDriveChoice, Operation, TrainData, build_longitudinal
from .vehicle.multibody import (TrackRun, build_multibody, follow_rails, rail_irregularities, speed_holds,
                                steady_state_problem)

ABSOLUTE_TOLERANCE_FACTOR = 100.0  # atol_i = factor · rtol · typical scale of state i


def resolve_scenario(scenario, overrides: dict | None = None) -> tuple[Scenario, str]:
    """A validated scenario and its TOML text from a name, a path, a dict or a Scenario."""
    from pathlib import Path

    if scenario is None:
        raise ScenarioError("scenario: None given; give a built-in name, a TOML path, a dict or a Scenario")
    folder = None
    if isinstance(scenario, Scenario):
        if not overrides:
            return scenario, scenario_text(scenario)
        data, folder = scenario.model_dump(mode="python"), scenario.folder()
    elif isinstance(scenario, dict):
        data = scenario
    elif isinstance(scenario, (str, bytes)) or hasattr(scenario, "__fspath__"):
        parsed, text = load_scenario(scenario)
        if not overrides:
            return parsed, text
        data, folder = parsed.model_dump(mode="python"), parsed.folder()
    else:
        raise ScenarioError(f"scenario: a {type(scenario).__name__} is not a scenario; give a built-in "
                            f"name, a TOML path, a dict or a Scenario")
    if overrides:
        data = dict(data)
        data["overrides"] = {**dict(data.get("overrides") or {}), **overrides}
    parsed = parse_scenario(data, folder=Path(folder) if folder else None)
    return parsed, scenario_text(parsed)


def scenario_text(scenario: Scenario) -> str:
    """The scenario as TOML text (for a scenario given as a dict or object)."""
    data = scenario.model_dump(mode="json", exclude_none=True)
    return tomli_w.dumps(data)


def operation(scenario: Scenario) -> Operation | None:
    """What the scenario decides besides the vehicle, as the components' plain data (None for an
    unpowered multibody vehicle: it has no traction to operate)."""
    if scenario.traction_vehicle() is None:
        return None
    train = scenario.train
    law, settings = scenario.rail.creep_settings()
    drive = "rigid"
    if scenario.drivetrain == "flexible":
        options = scenario.drivetrain_options
        drive = FlexibleDriveChoice(options.model, options.max_frequency, options.static_correction,
                                    options.backlash, options.mesh_stiffness_variation,
                                    scenario.folder())
    return Operation(
        line_voltage=scenario.line.voltage,
        grade=(train.grade / 1000.0 if scenario.model == "longitudinal"
               else float(scenario.track.alignment().grade(scenario.start_position()))),
        train=TrainData(train.mass, train.running_resistance.a, train.running_resistance.b,
                        train.running_resistance.c, train.coupler_stiffness, train.coupler_damping)
        if train.mass > 0.0 else None,
        static_friction=scenario.rail.polach_parameters()["static_friction"],
        creep_law=law,
        creep_settings=np.asarray(settings, float),
        plan=scenario.plan(),
        overcurrent_trip=scenario.protection.overcurrent_trip,
        drive=drive,
        slip_protection=scenario.protection.slip_relay != "off",
    )


@dataclass
class Simulation:
    """An assembled and compiled system, ready to integrate."""

    scenario: Scenario
    text: str
    system: System
    compiled: Compiled
    userdata: tuple
    compile_time: float  # [s] generating and compiling (or loading from the cache)
    initial: np.ndarray | None = None  # the state at t = 0 (None: zero)

    def atol(self) -> np.ndarray:
        return self.system.scales() * ABSOLUTE_TOLERANCE_FACTOR * self.scenario.solver.rtol

    def max_order(self) -> int:
        if self.scenario.solver.max_order is not None:
            return self.scenario.solver.max_order
        return 2 if self.scenario.drivetrain == "flexible" else 5


def assemble(scenario: Scenario, extend=None) -> System:
    """The assembled (not yet compiled) system of a validated scenario.

    extend: a function given the :class:`~locodyn.system.assembler.SystemBuilder` with the model's
    instances, to add and connect instances of further kinds before assembly.
    """
    if scenario.model == "multibody":
        builder = build_multibody(scenario.vehicle_description(), track_run(scenario))
    else:
        builder = build_longitudinal(scenario.vehicle_description(), operation(scenario))
    if extend is not None:
        extend(builder)
    return builder.build()


def build(scenario="eu07-startup", overrides: dict | None = None, extend=None) -> Simulation:
    """Validate, assemble and compile a scenario without running it (see :func:`assemble`)."""
    parsed, text = resolve_scenario(scenario, overrides)
    system = assemble(parsed, extend)
    started = time.perf_counter()
    compiled = compile_system(system)
    data = userdata(system)
    fill_linear_block(compiled, system, data)
    system.keep_initial()
    warm_up(compiled.rhs, compiled.events, system.event_directions, compiled.jacobian, compiled.sample,
            data, system.state_count, system.output_indices.size)
    compile_time = time.perf_counter() - started
    initial = initial_state(parsed, system, compiled, data)
    system.reset()
    return Simulation(parsed, text, system, compiled, data, compile_time, initial)


def track_run(scenario: Scenario) -> TrackRun:
    """What the multibody model needs of a scenario: the packed track, the start, the traction's
    operation (or the rail's friction and creep law for an unpowered vehicle)."""
    track = scenario.track.build(scenario.folder())
    law, settings = scenario.rail.creep_settings()
    return TrackRun(track=track.pack(), start=scenario.start_position(),
                    initial_speed=scenario.start.speed, hold_speed=scenario.start.hold_speed,
                    operation=operation(scenario),
                    static_friction=scenario.rail.polach_parameters()["static_friction"],
                    creep_law=law, creep_settings=np.asarray(settings, float))


def initial_state(scenario: Scenario, system: System, compiled: Compiled, data) -> np.ndarray:
    """The state at t = 0: zero for the longitudinal model; for the multibody model the vehicle in
    its steady state at the start speed (bodies settled on their springs, wheels rolling)."""
    if scenario.model != "multibody":
        return np.zeros(system.state_count)
    y0, unknowns, equations, scales, rate_scales = steady_state_problem(system, track_run(scenario))
    rails = rail_irregularities(system)
    measured = rails.copy()
    rails[:] = 0.0  # the steady state on the ideal track, then placed onto the real rails
    hold = speed_holds(system)
    held = hold.copy()
    hold[:] = 1.0  # rolling steadily at the start speed, whatever then drives or brakes it
    try:
        y = steady_state(compiled.rhs, data, y0, unknowns, equations, scales, rate_scales,
                         describe=system.describe_state)
    except EquilibriumError as error:
        raise EquilibriumError(
            f"start: the vehicle does not settle at start.speed = {scenario.start.speed:g} m/s at "
            f"chainage {scenario.start_position():g} m: {error}; start on straight track before the "
            f"curve (the run then enters it), or at a lower speed") from None
    finally:
        rails[:] = measured
        hold[:] = held
    follow_rails(system, y)
    return y


class _Hybrid:
    """Dispatches the integrator's discrete calls to the kinds' Python parts."""

    def __init__(self, system: System):
        self.system = system
        self.parts = {id(tables.kind): hybrid for tables, hybrid in zip(
            [t for t in system.tables if t.kind.hybrid is not None], system.hybrids)}

    def next_time(self, t):
        return min((h.next_time(t) for h in self.system.hybrids), default=math.inf)

    def at_time(self, t, y):
        for h in self.system.hybrids:
            h.at_time(t, y)

    def at_event(self, index, t, y):
        k, row, name = self.system.describe_event(index)
        self.parts[id(self.system.kinds[k])].at_event(row, name, t, y)

    def finish(self, t, y):
        for h in self.system.hybrids:
            h.finish(t, y)


def run(scenario="eu07-startup", progress=None, overrides: dict | None = None, extend=None) -> xr.Dataset:
    """Simulate a scenario (or a built :class:`Simulation`) and return the results.

    progress: a callable taking the simulated time [s], called after every segment; overrides and
    extend as in :func:`build`. A run that fails keeps what it computed up to the failure; then
    ``attrs["complete"]`` is 0 and ``attrs["message"]`` says why.
    """
    simulation = scenario if isinstance(scenario, Simulation) else build(scenario, overrides, extend)
    return integrate_simulation(simulation, progress)


def integrate_simulation(simulation: Simulation, progress=None) -> xr.Dataset:
    system, scenario = simulation.system, simulation.scenario
    system.reset()
    y = np.zeros(system.state_count) if simulation.initial is None else simulation.initial.copy()
    for hybrid in system.hybrids:
        hybrid.start(y)
    compiled = simulation.compiled
    result = integrate(
        compiled.rhs, compiled.events, system.event_directions, compiled.sample, simulation.userdata,
        y, _Hybrid(system), scenario.duration, scenario.output_interval, system.output_indices.size,
        scenario.solver.rtol, simulation.atol(), max_step=scenario.solver.max_step,
        max_order=simulation.max_order(), jacobian=compiled.jacobian, progress=progress,
        describe_state=system.describe_state,
    )
    return _dataset(simulation, result)


def _dataset(simulation: Simulation, result) -> xr.Dataset:
    system, scenario = simulation.system, simulation.scenario
    vehicle = scenario.vehicle_description()
    log = sorted(entry for hybrid in system.hybrids for entry in hybrid.log())
    duration = float(result.times[-1]) if len(result.times) else 0.0
    law = CREEP_LAWS[int(scenario.rail.creep_settings()[0])]
    attrs = {
        "title": "locodyn simulation results",
        "locodyn_version": __version__,
        "scenario": simulation.text,
        "vehicle": vehicle.name,
        "vehicle_file": str(vehicle.path),
        "model": f"{scenario.model}, {scenario.drivetrain} drive train, {law} creep law with transient "
                 f"creepage",
        "drivetrain": scenario.drivetrain,
        "complete": int(result.complete),
        "message": result.message,
        "simulated_time": duration,
        "wall_time": result.wall_time,
        "compile_time": simulation.compile_time,
        "real_time_factor": duration / result.wall_time if result.wall_time > 0 else 0.0,
        "events": "\n".join(f"{t:.3f} s: {what}" for t, what in log),
        "state_count": system.state_count,
        "rhs_evaluations": int(result.statistics.get("rhs_evaluations", 0)),
        "jacobian_evaluations": system.jacobian_evaluations,
    }
    protection = sorted(entry for hybrid in system.hybrids if hasattr(hybrid, "protection_log")
                        for entry in hybrid.protection_log())
    for hybrid in system.hybrids:
        if hasattr(hybrid, "extremes"):
            attrs.update(hybrid.extremes())
    if scenario.model == "multibody":
        attrs["model"] = (f"multibody (3-D bodies on the track), {scenario.drivetrain} drive train, "
                          f"{law} creep law with transient creepage and spin")
        attrs["hold_speed"] = int(scenario.start.hold_speed)
    outputs = system.outputs
    if scenario.output_variables:
        outputs = [o for o in outputs if o.name in scenario.output_variables]
    ds = build_dataset(outputs, result.times, result.samples, attrs)
    if scenario.model == "multibody":
        radii = [float(vehicle.schema.bodies[n].radius.value) for n in vehicle.wheelsets()]
    else:
        radii = vehicle.per_instance("wheelset.radius")
    ds["wheel_radius"] = xr.Variable(("wheelset",), np.asarray(radii, float),
                                     attrs={"units": "m", "long_name": "nominal rolling radius"})
    traction = scenario.traction_vehicle()
    left = envelope_violations(ds, traction, protection) if traction is not None else []
    if result.message.startswith("derailment"):
        left.append(result.message)
    ds.attrs["protection_events"] = "\n".join(f"{t:.3f} s: {what}" for t, what in protection)
    ds.attrs["safe_envelope"] = "left" if left else "kept"
    ds.attrs["envelope_violations"] = "\n".join(left)
    return ds


def envelope_violations(ds: xr.Dataset, vehicle, protection) -> list[str]:
    """What took the run out of the vehicle's safe envelope: a protective trip of the line breaker,
    or a motor above its maximum speed (from the integrator's relays and from the samples)."""
    found = [f"{t:.3f} s: {what}" for t, what in protection if "line breaker open" in what]
    if "motor_speed" in ds:
        limits = vehicle.per_instance("motor.maximum_speed")
        for k, motor in enumerate(ds.motor.values):
            speed = np.abs(ds.motor_speed.sel(motor=motor).values)
            if speed.max() > limits[k] * (1.0 + 1e-9):
                first = float(ds.time.values[np.argmax(speed > limits[k])])
                found.append(f"{first:.3f} s: motor {motor} above its maximum speed {limits[k]:g} rad/s "
                             f"(up to {speed.max():.1f} rad/s)")
    return found
