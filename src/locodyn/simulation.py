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
from .results import StreamingWriter, build_dataset
from .scenario import Scenario, ScenarioError, load_scenario, parse_scenario
from .solver.segments import integrate, readonly, warm_up
from .system.assembler import System
from .system.codegen import Compiled, compile_system, fill_linear_block, userdata
from .mechanics.braking import MATERIALS, application_time_constant, brake_friction
from .mechanics.resistance import davis_1926_coefficients
from .operation.driver import DriverSettings
from .scenario import DriverProgram
from .vehicle.longitudinal import (
    BrakeSetup,
    FlexibleDriveChoice,
    Operation,
    SupplyData,
    TrainBrakeSetup,
    TrainData,
    build_longitudinal,
    rolling_start,
    locomotive_length,
)
from .vehicle.trains import train_data
from .solver.equilibrium import EquilibriumError, steady_state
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
    return tomli_w.dumps(_with_infinities(data, scenario.model_dump(mode="python", exclude_none=True)))


def _with_infinities(data, python):
    """The JSON-mode dump with the infinite floats it turned into None put back (TOML has inf)."""
    if isinstance(python, float) and not math.isfinite(python):
        return python
    if isinstance(data, dict) and isinstance(python, dict):
        return {k: _with_infinities(data.get(k), v) for k, v in python.items() if k in data or
                (isinstance(v, float) and not math.isfinite(v))}
    if isinstance(data, list) and isinstance(python, (list, tuple)) and len(data) == len(python):
        return [_with_infinities(d, v) for d, v in zip(data, python)]
    return data


def train_setup(scenario: Scenario) -> TrainData | None:
    """The trailing train as plain data: its type's resistance (Davis 1926 per vehicle, or the
    scenario's a, b, c for "mixed"), its length and groups."""
    train = scenario.train
    if not train.mass > 0.0:
        return None
    kind = train_data(f"types.{train.type}")
    vehicle_mass = train.vehicle_mass or kind["vehicle_mass"]
    axles = train.axles_per_vehicle or kind["axles"]
    if train.type == "mixed":
        a, b, c = train.running_resistance.a, train.running_resistance.b, train.running_resistance.c
    else:
        a, b, c = davis_1926_coefficients(vehicle_mass, axles, kind["davis_linear"], kind["davis_air"],
                                          kind["frontal_area"])
    vehicles = train.mass / vehicle_mass
    length = vehicles * (train.vehicle_length or kind["vehicle_length"])
    return TrainData(train.mass, a, b, c, train.coupler_stiffness, train.coupler_damping,
                     length=length, groups=train.groups)


def brake_setup(scenario: Scenario) -> BrakeSetup | None:
    """The air brake as plain data, for a run that brakes."""
    if not scenario.braking():
        return None
    pipe = train_data("brake_pipe")
    train = scenario.train
    train_brake = None
    if train.mass > 0.0:
        kind = train_data(f"types.{train.type}")
        choice = train.brake
        position = train_data(f"brake_positions.{choice.position or kind['brake_position']}")
        vehicle_mass = train.vehicle_mass or kind["vehicle_mass"]
        groups = train.groups
        blocks = (choice.blocks_per_vehicle or kind["blocks_per_vehicle"]) * train.mass / vehicle_mass
        train_brake = TrainBrakeSetup(
            normal_force=(choice.force_ratio or kind["brake_force_ratio"]) * train.mass
            * 9.80665 / groups,
            blocks=blocks / groups,
            material=choice.material or kind["brake_material"],
            pad_friction=choice.pad_friction,
            radius_ratio=1.0 if (choice.material or kind["brake_material"]) == "cast-iron"
            else choice.friction_radius_ratio,
            application_time=position["application_time"],
            release_time=position["release_time"])
    return BrakeSetup(pipe["maximum_cylinder_pressure"], pipe["service_speed"], pipe["emergency_speed"],
                      pipe["creep_speed"], train_brake, scenario.brake.locomotive,
                      scenario.brake.slide_protection)


def supply_setup(scenario: Scenario) -> SupplyData | None:
    supply = scenario.line.supply
    if supply is None:
        return None
    defaults = train_data("supply")
    return SupplyData(
        tuple(supply.substations),
        supply.voltage if supply.voltage is not None else defaults["voltage"],
        supply.internal_resistance if supply.internal_resistance is not None
        else defaults["internal_resistance"],
        supply.resistance_per_metre if supply.resistance_per_metre is not None
        else defaults["resistance_per_metre"],
        defaults["pantograph_offset"])


def driver_settings(scenario: Scenario, train: TrainData | None, brakes: BrakeSetup) -> DriverSettings:
    """The driver's habits from the program, with braking curves that fit the train's brake."""
    program: DriverProgram = scenario.program
    goods = brakes.train is not None and brakes.train.application_time > 10.0
    deceleration = program.planned_deceleration or (0.3 if goods else 0.5)
    if program.response_time is not None:
        response = program.response_time
    else:
        length = locomotive_length(scenario.traction_vehicle()) + (train.length if train else 0.0)
        filling = (brakes.train.application_time if brakes.train is not None
                   else scenario.traction_vehicle()["brake.application_time"])
        # the pipe's propagation to the rear, then the cylinder to 63 % (one time constant)
        response = length / brakes.service_speed + application_time_constant(filling)
    kmh = 1.0 / 3.6
    return DriverSettings(planned_deceleration=deceleration, response_time=response,
                          on_band=program.power_band * kmh, off_band=program.coast_band * kmh,
                          brake_band=program.brake_band * kmh,
                          full_service_deceleration=max(1.5 * deceleration, 0.4),
                          full_service_table=full_service_table(scenario, train, brakes),
                          levels=BRAKE_LEVELS)


BRAKE_LEVELS = (0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)


def full_service_table(scenario: Scenario, train: TrainData | None, brakes: BrakeSetup) -> tuple:
    """((speed [m/s], deceleration [m/s²] at each of BRAKE_LEVELS), ...) as the driver reckons it on
    level track: every block's friction at the speed and its force (Karwatzki), or the pads', and
    the running resistance, over the train's mass with the locomotive's rotating parts."""
    vehicle = scenario.traction_vehicle()
    ratio = [w / p for w, p in zip(vehicle.per_instance("drive.gear_teeth_wheel"),
                                   vehicle.per_instance("drive.gear_teeth_pinion"))]
    rotating = sum((j + e * i * i * m) / r ** 2 for j, e, i, m, r in zip(
        vehicle.per_instance("wheelset.inertia"), vehicle.per_instance("drive.gear_efficiency"), ratio,
        vehicle.per_instance("drive.rotor_inertia"), vehicle.per_instance("wheelset.radius")))
    mass = vehicle["body.mass"] + (train.mass if train is not None else 0.0)
    table = []
    for speed in np.linspace(0.0, 45.0, 46):
        resistance = vehicle["body.mass"] * 9.80665 * (
            vehicle["running_resistance.a"] + vehicle["running_resistance.b"] * speed
            + vehicle["running_resistance.c"] * speed ** 2)
        if train is not None:
            resistance += train.mass * 9.80665 * (train.coefficient_a + train.coefficient_b * speed
                                                  + train.coefficient_c * speed ** 2)
        row = []
        for level in BRAKE_LEVELS:
            force = resistance
            if brakes.locomotive and vehicle.has("brake"):
                material = MATERIALS[vehicle["brake.material"]]
                ratio = 1.0 if material == MATERIALS["cast-iron"] else vehicle["brake.friction_radius_ratio"]
                block = level * vehicle["brake.block_force"]
                force += (vehicle.count("wheelset") * vehicle["brake.blocks_per_wheelset"] * block * ratio
                          * brake_friction(material, block, speed, vehicle["brake.pad_friction"]))
            if brakes.train is not None and train is not None:
                t = brakes.train
                block = level * t.normal_force / t.blocks
                force += train.groups * level * t.normal_force * t.radius_ratio * brake_friction(
                    MATERIALS[t.material], block, speed, t.pad_friction)
            row.append(force / (mass + rotating))
        table.append((float(speed), tuple(row)))
    return tuple(table)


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
    consist = train_setup(scenario)
    brakes = brake_setup(scenario)
    light_engine = None
    if train.type == "light-engine":
        vehicle = scenario.traction_vehicle()
        engine = train_data("light_engine")
        light_engine = davis_1926_coefficients(vehicle["body.mass"], vehicle.count("wheelset"),
                                               engine["davis_linear"], engine["davis_air"],
                                               vehicle.get("body.frontal_area", 10.0))
    return Operation(
        line_voltage=scenario.line.voltage,
        grade=(train.grade / 1000.0 if scenario.model == "longitudinal"
               else _grade_at_start(scenario)),
        train=consist,
        static_friction=scenario.rail.polach_parameters()["static_friction"],
        creep_law=law,
        creep_settings=np.asarray(settings, float),
        plan=scenario.plan(),
        overcurrent_trip=scenario.protection.overcurrent_trip,
        drive=drive,
        slip_protection=scenario.protection.slip_relay != "off",
        initial_speed=scenario.start.speed,
        brakes=brakes,
        brake_entries=scenario.program.brake_entries(),
        route=scenario.route_description(),
        curve_resistance=scenario.curve_resistance,
        supply=supply_setup(scenario),
        driver=driver_settings(scenario, consist, brakes) if isinstance(scenario.program, DriverProgram)
        else None,
        light_engine_resistance=light_engine,
    )


def _grade_at_start(scenario: Scenario) -> float:
    """[1] the multibody track's grade under the carbody's centre at t = 0 (the alignment's end
    grade where the vehicle starts beyond it, as the track lookup holds it)."""
    alignment = scenario.alignment()
    position = min(max(scenario.start_position(), alignment.start), alignment.end)
    return float(alignment.grade(position))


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

    def sparsity(self) -> np.ndarray | None:
        """The Jacobian's pattern when the sparse linear solver is used, else None."""
        return _sparsity(self.scenario, self.system)

    def max_order(self) -> int:
        if self.scenario.solver.max_order is not None:
            return self.scenario.solver.max_order
        return 2 if self.scenario.drivetrain == "flexible" else 5


SPARSE_FROM_STATES = 300  # solver.linear_solver = "auto": the sparse LU from this state count on


def _sparsity(scenario: Scenario, system: System) -> np.ndarray | None:
    chosen = scenario.solver.linear_solver
    if chosen == "auto":
        chosen = "sparse" if system.state_count >= SPARSE_FROM_STATES else "dense"
    return system.pattern if chosen == "sparse" else None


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
    rates = np.zeros(system.state_count)
    system.evaluator = lambda t, y: compiled.rhs(float(t), readonly(np.asarray(y, dtype=float)), rates, data)
    fill_linear_block(compiled, system, data)
    system.keep_initial()
    warm_up(compiled.rhs, compiled.events, system.event_directions, compiled.jacobian, compiled.sample,
            data, system.state_count, system.output_indices.size, _sparsity(parsed, system))
    compile_time = time.perf_counter() - started
    initial = initial_state(parsed, system, compiled, data)
    system.reset()
    return Simulation(parsed, text, system, compiled, data, compile_time, initial)


def track_run(scenario: Scenario) -> TrackRun:
    """What the multibody model needs of a scenario: the packed track, the start, the traction's
    operation (or the rail's friction and creep law for an unpowered vehicle)."""
    track = scenario.multibody_track()
    law, settings = scenario.rail.creep_settings()
    return TrackRun(track=track.pack(), start=scenario.start_position(), front=scenario.front_offset(),
                    initial_speed=scenario.start.speed, hold_speed=scenario.start.hold_speed,
                    operation=operation(scenario),
                    static_friction=scenario.rail.polach_parameters()["static_friction"],
                    creep_law=law, creep_settings=np.asarray(settings, float))


def initial_state(scenario: Scenario, system: System, compiled: Compiled, data) -> np.ndarray:
    """The state at t = 0: for the longitudinal model zero, or rolling at the initial speed; for the
    multibody model the vehicle in its steady state at the start speed (bodies settled on their
    springs, wheels rolling). Rolling, it has no steady state on irregular rails (they move under
    it): the ideal track's is placed onto them (:func:`~locodyn.vehicle.multibody.follow_rails`).
    Standing still, it settles on the real rails, searched from that placement; where that search
    fails (Manchester vehicle 1 standing on ORE B176 high track), the placement is kept as at
    speed."""
    if scenario.model != "multibody":
        y = np.zeros(system.state_count)
        rolling_start(system, scenario.start.speed, y)
        return y
    run = track_run(scenario)
    y0, unknowns, equations, scales, rate_scales = steady_state_problem(system, run)
    rails = rail_irregularities(system)
    measured = rails.copy()
    hold = speed_holds(system)
    held = hold.copy()
    hold[:] = 1.0  # rolling steadily at the start speed, whatever then drives or brakes it

    def settle(guess):
        return steady_state(compiled.rhs, data, guess, unknowns, equations, scales, rate_scales,
                            describe=system.describe_state)
    try:
        if run.initial_speed == 0.0 and measured.any():
            guess = y0.copy()
            follow_rails(system, guess)
            try:
                return settle(guess)
            except EquilibriumError:
                pass
        rails[:] = 0.0
        y = settle(y0)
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


class HybridDispatch:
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

    def done(self, t, y):
        return any(h.done(t, y) for h in self.system.hybrids if hasattr(h, "done"))


def run(scenario="eu07-startup", progress=None, overrides: dict | None = None, extend=None) -> xr.Dataset:
    """Simulate a scenario (or a built :class:`Simulation`) and return the results.

    progress: a callable taking the simulated time [s], called after every segment; overrides and
    extend as in :func:`build`. A run that fails keeps what it computed up to the failure; then
    ``attrs["complete"]`` is 0 and ``attrs["message"]`` says why.
    """
    simulation = scenario if isinstance(scenario, Simulation) else build(scenario, overrides, extend)
    return integrate_simulation(simulation, progress)


def run_to_netcdf(scenario, path, progress=None, overrides: dict | None = None, extend=None):
    """Simulate and stream the results to a netCDF-4 file as they go; return its path.

    The samples go to a temporary file in the target's folder in chunks (memory stays bounded
    whatever the duration), its attributes saying ``complete = 0`` until the run has ended; then
    the final attributes are written and the file is renamed into place. A run that fails part-way
    leaves everything up to the failure under the name, marked incomplete. ``scenario`` may be a
    built :class:`Simulation`.
    """
    simulation = scenario if isinstance(scenario, Simulation) else build(scenario, overrides, extend)
    writer = StreamingWriter(path, _outputs(simulation), _static_variables(simulation),
                             {**_attributes(simulation, None), "complete": 0,
                              "message": "incomplete: the run was still being written"})
    try:
        result = _integrate(simulation, progress, sink=writer)
    except BaseException as exc:
        message = f"the run stopped with an error: {type(exc).__name__}: {exc}"
        writer.finish({"complete": 0, "message": message}, keep=writer.rows > 0)
        raise
    attrs = _attributes(simulation, result)
    with writer.reader() as partial:
        attrs |= _envelope(partial, simulation, result.message)
    return writer.finish(attrs)


def integrate_simulation(simulation: Simulation, progress=None) -> xr.Dataset:
    result = _integrate(simulation, progress)
    return _dataset(simulation, result)


def _integrate(simulation: Simulation, progress=None, sink=None):
    system, scenario = simulation.system, simulation.scenario
    system.reset()
    y = np.zeros(system.state_count) if simulation.initial is None else simulation.initial.copy()
    for hybrid in system.hybrids:
        hybrid.start(y)
    compiled = simulation.compiled
    return integrate(
        compiled.rhs, compiled.events, system.event_directions, compiled.sample, simulation.userdata,
        y, HybridDispatch(system), scenario.duration, scenario.output_interval, system.output_indices.size,
        scenario.solver.rtol, simulation.atol(), max_step=scenario.solver.max_step,
        max_order=simulation.max_order(), jacobian=compiled.jacobian, progress=progress,
        describe_state=system.describe_state, sink=sink, sparsity=simulation.sparsity(),
    )


def _attributes(simulation: Simulation, result) -> dict:
    """The results' global attributes (those of the run's end: after it)."""
    system, scenario = simulation.system, simulation.scenario
    vehicle = scenario.vehicle_description()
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
        # 1: the gear-mesh stiffness varied at the tooth-pass frequency, so the mesh dynamics are
        # in the loads (the ISO 6336 dynamic factor must not count them again)
        "mesh_stiffness_variation": int(scenario.drivetrain == "flexible"
                                        and scenario.drivetrain_options.mesh_stiffness_variation),
        "compile_time": simulation.compile_time,
        "state_count": system.state_count,
    }
    if result is None:
        return attrs
    log = sorted(entry for hybrid in system.hybrids for entry in hybrid.log())
    duration = result.end_time if result.rows else 0.0
    notes = sorted(entry for hybrid in system.hybrids if hasattr(hybrid, "notes")
                   for entry in hybrid.notes())
    attrs |= {
        "complete": int(result.complete),
        "message": result.message,
        "simulated_time": duration,
        "wall_time": result.wall_time,
        "real_time_factor": duration / result.wall_time if result.wall_time > 0 else 0.0,
        "events": "\n".join(f"{t:.3f} s: {what}" for t, what in log),
        "rhs_evaluations": int(result.statistics.get("rhs_evaluations", 0)),
        "jacobian_evaluations": system.jacobian_evaluations,
    }
    if notes:
        attrs["operation_notes"] = "\n".join(f"{t:.3f} s: {what}" for t, what in notes)
    for hybrid in system.hybrids:
        if hasattr(hybrid, "extremes"):
            attrs.update(hybrid.extremes())
    if scenario.model == "multibody":
        steady = scenario.vehicle_description().schema.wheel_rail.steady_creep()
        creep = ("transient creepage and spin" if steady == math.inf else
                 f"transient creepage and spin below {steady:g} m/s, steady above")
        attrs["model"] = (f"multibody (3-D bodies on the track), {scenario.drivetrain} drive train, "
                          f"{law} creep law with {creep}")
        attrs["hold_speed"] = int(scenario.start.hold_speed)
    return attrs


def _outputs(simulation: Simulation) -> list:
    """The result variables kept (the scenario's output_variables, default all)."""
    outputs = simulation.system.outputs
    if simulation.scenario.output_variables:
        outputs = [o for o in outputs if o.variable in simulation.scenario.output_variables]
    return outputs


def _static_variables(simulation: Simulation) -> dict:
    """Variables without a time axis: the wheels' nominal radii."""
    scenario = simulation.scenario
    vehicle = scenario.vehicle_description()
    if scenario.model == "multibody":
        radii = [float(vehicle.schema.bodies[n].radius.value) for n in vehicle.wheelsets()]
    else:
        radii = vehicle.per_instance("wheelset.radius")
    static = {"wheel_radius": xr.Variable(("wheelset",), np.asarray(radii, float),
                                          attrs={"units": "m", "long_name": "nominal rolling radius"})}
    points = vehicle.floor_points() if scenario.model == "multibody" else {}
    if points and any(o.variable == "floor_acceleration" for o in _outputs(simulation)):
        static["floor_point_position"] = xr.DataArray(
            np.asarray(list(points.values()), float), dims=("floor_point", "axis"),
            coords={"floor_point": list(points), "axis": ["x", "y", "z"]},
            attrs={"units": "m", "long_name": "position of the floor point relative to the "
                   "carbody's centre of gravity, carbody axes"})
    return static


def _envelope(ds, simulation: Simulation, message: str) -> dict:
    """Protection events and what took the run out of the safe envelope, as attributes."""
    system = simulation.system
    protection = sorted(entry for hybrid in system.hybrids if hasattr(hybrid, "protection_log")
                        for entry in hybrid.protection_log())
    traction = simulation.scenario.traction_vehicle()
    left = envelope_violations(ds, traction, protection) if traction is not None else []
    if message.startswith("derailment"):
        left.append(message)
    return {"protection_events": "\n".join(f"{t:.3f} s: {what}" for t, what in protection),
            "safe_envelope": "left" if left else "kept",
            "envelope_violations": "\n".join(left)}


def _dataset(simulation: Simulation, result) -> xr.Dataset:
    ds = build_dataset(_outputs(simulation), result.times, result.samples,
                       _attributes(simulation, result))
    for name, variable in _static_variables(simulation).items():
        ds[name] = variable
    ds.attrs.update(_envelope(ds, simulation, result.message))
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
