"""Scenario files: schema, loading and validation messages.

A scenario is a TOML file (or a built-in name). It is validated completely before anything runs;
every problem is reported with its key, its value and what is allowed.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    Strict,
    ValidationError,
    ValidationInfo,
    field_validator,
    model_validator,
)

from .contact.creep import CREEP_LAWS, creep_settings
from .contact.polach import POLACH_2005_PARAMETERS
from .drivetrain.check import check_description
from .operation.route import Route, RouteDescription, RouteError, load_route
from .tomlfile import read_toml
from .traction.controller import AutomaticPlan, DriverPlan, TablePlan
from .validation import error_lines, suggestion
from .track.errors import TrackError
from .track.schema import Track, TrackDescription
from .vehicle.description import Vehicle, VehicleError, load_vehicle, resolve_vehicle
from .vehicle.multibody_description import MultibodyVehicle, is_multibody, load_multibody
from .components.train_consist import MAX_GROUPS
from .vehicle.trains import TRAIN_TYPES

MAX_POSITION = 99  # the schema's bound; a vehicle's own table sets the real one
MAX_FIELD_WEAKENING = 20
MAX_SAMPLES = 10_000_000  # output times per run (each holds some 100 values)

POLACH_2005_KEYS = ("k_a", "k_s", "ratio_a", "coefficient_b")
# Polach 2005 parameter sets by rail condition (contact.polach, the one home of the values).
RAIL_CONDITIONS = {condition: {k: v for k, v in values.items() if k != "source"}
                   for condition, values in POLACH_2005_PARAMETERS.items()}


class ScenarioError(ValueError):
    """A scenario that cannot be run; the message names every offending key."""


class _Section(BaseModel):
    # strict: a TOML boolean or string is not a number; finite: inf and nan are not values
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


NonNegative = Annotated[float, Field(ge=0.0)]
Positive = Annotated[float, Field(gt=0.0)]


class LineSupply(_Section):
    """Substations feeding the catenary: the pantograph voltage falls with the line current and
    the distance to them (locodyn.traction.supply). Defaults in data/trains.toml [supply]."""

    substations: Annotated[list[float], Field(min_length=1, max_length=1000)]
    """[m] chainages of the substations along the line, increasing; a train between two is fed
    from both, beyond the last (or before the first) from that one alone."""
    voltage: Annotated[float, Field(gt=0.0, le=5000.0)] | None = None
    """[V] no-load voltage of the substations (default 3300 V)."""
    internal_resistance: Annotated[float, Field(ge=0.0, le=10.0)] | None = None
    """[Ω] internal resistance of each substation (default 0.06 Ω)."""
    resistance_per_metre: Annotated[float, Field(gt=0.0, le=1e-2)] | None = None
    """[Ω/m] catenary and rail return per metre of line (default 4.7e-5 Ω/m = 0.047 Ω/km)."""

    @field_validator("substations")
    @classmethod
    def _increasing(cls, value):
        for k in range(1, len(value)):
            if not value[k] > value[k - 1]:
                raise ValueError(f"substations[{k}] = {value[k]} m is not after substations[{k - 1}] = "
                                 f"{value[k - 1]} m; give their chainages in increasing order")
        return value


class Line(_Section):
    voltage: Annotated[float, Field(gt=0.0, le=5000.0)] = 3000.0
    """Line voltage at the pantograph [V] (without a supply)."""
    supply: LineSupply | None = None
    """Substations and catenary; the pantograph voltage then follows from them."""


class RunningResistance(_Section):
    """Davis running resistance per unit weight, R = m g (a + b v + c v²), v in m/s."""

    a: NonNegative = 0.002
    """Constant term [1] (N per N of weight)."""
    b: NonNegative = 0.0
    """Term linear in speed [s/m]."""
    c: NonNegative = 5.2e-6
    """Term quadratic in speed [s²/m²]."""


class TrainBrake(_Section):
    """The trailing train's air brake; each value left out is the train type's (data/trains.toml)."""

    position: Literal["G", "P"] | None = None
    """Brake position: G (goods: slow filling and release) or P (passenger), UIC 540."""
    material: Literal["cast-iron", "disc"] | None = None
    """Cast-iron blocks (Karwatzki's friction) or disc pads (constant friction)."""
    force_ratio: Annotated[float, Field(gt=0.0, le=2.0)] | None = None
    """Block (pad) normal force at full cylinder pressure over the train's weight [1]."""
    blocks_per_vehicle: Annotated[int, Strict(), Field(ge=1, le=64)] | None = None
    pad_friction: Annotated[float, Field(gt=0.0, le=1.0)] = 0.35
    """Friction coefficient of disc pads [1] (assumed: organic pads)."""
    friction_radius_ratio: Annotated[float, Field(gt=0.0, le=1.0)] = 0.6
    """Disc friction radius over wheel radius [1] (assumed)."""


class Train(_Section):
    mass: NonNegative = 0.0
    """Mass of the trailing train [kg]; 0 = light engine."""
    type: Literal[TRAIN_TYPES] = "mixed"
    """Running resistance by train type: "mixed" (running_resistance a, b, c below), "passenger",
    "freight-loaded", "freight-empty" (Davis 1926 per vehicle), "light-engine" (no train: the
    locomotive with Davis's locomotive formula)."""
    vehicle_mass: Annotated[float, Field(gt=0.0, le=5e5)] | None = None
    """[kg] mass of one vehicle of the train (default the type's)."""
    vehicle_length: Annotated[float, Field(gt=0.0, le=100.0)] | None = None
    """[m] length of one vehicle over buffers (default the type's)."""
    axles_per_vehicle: Annotated[int, Strict(), Field(ge=1, le=16)] | None = None
    groups: Annotated[int, Strict(), Field(ge=1, le=MAX_GROUPS)] = 1
    """The train as this many groups of its vehicles on couplers (in-train forces, the brake
    pipe's propagation along it)."""
    brake: TrainBrake = TrainBrake()
    grade: Annotated[float, Field(ge=-60.0, le=60.0)] = 0.0
    """Track grade [‰], positive uphill."""
    running_resistance: RunningResistance = RunningResistance()
    """Default: 2 N/kN + Strahl's quadratic term with k = 0.04 (mixed train); assumed."""
    coupler_stiffness: Positive = 1.0e7
    """[N/m] lumped draw gear of the train; assumed."""
    coupler_damping: NonNegative = 5.0e5
    """[N·s/m] about 30 % of critical for a 1000 t train; assumed."""

    @model_validator(mode="after")
    def _type_fits(self):
        if self.type == "light-engine" and self.mass > 0.0:
            raise ValueError(f"type = 'light-engine' runs the locomotive alone: give mass = 0, not "
                             f"{self.mass}")
        if self.type not in ("mixed", "light-engine") and "running_resistance" in self.model_fields_set:
            raise ValueError(f"running_resistance: the coefficients a, b, c go with type = 'mixed'; "
                             f"type = {self.type!r} has its own formula (Davis 1926)")
        return self


class Rail(_Section):
    condition: Literal["dry", "wet"] | None = None
    """Rail condition: Polach 2005's parameter set (μ0, k_A, k_S, A, B) for dry or wet rail."""
    creep_law: Literal[CREEP_LAWS] = "polach-2005"
    """Creep-force law by name (locodyn.contact.CREEP_LAWS)."""
    creep_options: dict = {}
    """Options of the law, e.g. grid = [nx, ny] and bound = "elliptic" for FASTSIM."""
    static_friction: Annotated[float, Field(gt=0.0, le=1.5)] | None = None
    """Friction coefficient μ0 [1] (Polach 2005: at zero slip velocity); default the condition's."""
    k_a: Annotated[float, Field(gt=0.0, le=1.0)] | None = None
    """Polach 2005 reduction factor in the area of adhesion k_A [1]; default the condition's."""
    k_s: Annotated[float, Field(gt=0.0, le=1.0)] | None = None
    """Polach 2005 reduction factor in the area of slip k_S [1]; default the condition's."""
    ratio_a: Annotated[float, Field(gt=0.0, le=1.0)] | None = None
    """Polach 2005 ratio A [1] of the friction at infinite slip velocity to μ0."""
    coefficient_b: NonNegative | None = None
    """Polach 2005 exponential friction decrease rate B [s/m]."""

    @model_validator(mode="after")
    def _complete(self):
        polach_only = [k for k in POLACH_2005_KEYS if getattr(self, k) is not None]
        if self.creep_law != "polach-2005" and polach_only:
            raise ValueError(
                f"{', '.join(polach_only)}: Polach 2005 parameters, unused by creep_law = "
                f"{self.creep_law!r}" + (" (give the law's own k_a, k_s in creep_options)"
                                          if self.creep_law == "polach" else ""))
        if self.creep_law == "polach-2005":
            doubled = [k for k in self.creep_options if k in POLACH_2005_KEYS + ("conditions", "slip_velocity")]
            if doubled:
                raise ValueError(
                    f"creep_options {doubled}: for polach-2005 these come from the rail: give "
                    f"condition or the keys k_a, k_s, ratio_a, coefficient_b of [rail] itself")
            missing = [k for k in RAIL_CONDITIONS["dry"] if getattr(self, k) is None]
        else:
            missing = [] if self.static_friction is not None else ["static_friction"]
        if self.condition is None and missing:
            raise ValueError(
                "give condition = \"dry\" or \"wet\", or the friction parameters "
                f"(missing: {', '.join(missing)})"
            )
        self.creep_settings()
        return self

    def creep_settings(self):
        """(law id, settings array) for the compiled creep law; Polach 2005 takes the rail's set."""
        options = dict(self.creep_options)
        if self.creep_law == "polach-2005":
            polach = self.polach_parameters()
            options.update({k: polach[k] for k in ("k_a", "k_s", "ratio_a", "coefficient_b")})
        try:
            return creep_settings(self.creep_law, **options)
        except ValueError as exc:
            raise ValueError(f"creep_options: {exc}") from None

    def polach_parameters(self) -> dict[str, float]:
        """The Polach 2005 set: the condition's values with explicit keys overriding them."""
        base = dict(RAIL_CONDITIONS[self.condition]) if self.condition else {}
        for key in RAIL_CONDITIONS["dry"]:
            value = getattr(self, key)
            if value is not None:
                base[key] = value
        return base


Time = Annotated[float, Strict(), Field(ge=0.0)]
# TOML gives [t, n] as an array: accept it as a pair (lax), its items stay strict
PositionEntry = Annotated[tuple[Time, Annotated[int, Strict(), Field(ge=0, le=MAX_POSITION)]], Strict(False)]
WeakeningEntry = Annotated[
    tuple[Time, Annotated[int, Strict(), Field(ge=0, le=MAX_FIELD_WEAKENING)]], Strict(False)
]


def _increasing(entries):
    times = [e[0] for e in entries]
    for before, after in zip(times, times[1:]):
        if after <= before:
            raise ValueError(f"times must increase strictly, but t = {after} follows t = {before}")
    return entries


BrakeEntry = Annotated[tuple[Time, Annotated[float, Strict(False), Field(ge=0.0, le=1.0)]], Strict(False)]


class _Braking(_Section):
    brake: list[BrakeEntry] = []
    """[[t, level], ...]: from time t [s] the brake valve commands level (0 release … 1 full
    service application); the controller first returns to 0 and stays off."""
    emergency_brake: Time | None = None
    """[s] an emergency application at this time (controller off)."""

    def brake_entries(self) -> tuple:
        entries = [(float(t), float(level), False) for t, level in self.brake]
        if self.emergency_brake is not None:
            entries.append((float(self.emergency_brake), 1.0, True))
        return tuple(sorted(entries))


def notching_problems(final_position: int | None, field_weakening: int, vehicle: Vehicle) -> list[str]:
    """What the vehicle's controller cannot do of automatic notching to ``final_position`` (None:
    its highest) with ``field_weakening`` steps there."""
    last, running, steps = controller_range(vehicle)
    final = final_position or last
    found = []
    if final > last:
        found.append(f"'program.final_position' = {final}: Input should be less than or equal to "
                     f"{last} (the highest controller position of vehicle '{vehicle.name}')")
    if field_weakening > steps:
        found.append(f"'program.field_weakening' = {field_weakening}: Input should be less than "
                     f"or equal to {steps} (the field-weakening steps of vehicle '{vehicle.name}')")
    if field_weakening > 0 and final not in running:
        found.append(f"'program.field_weakening' = {field_weakening} needs final_position in "
                     f"{running}, not {final}")
    return found


class TableProgram(_Braking):
    mode: Literal["table"]
    """A timetable of controller positions and field-weakening steps."""
    positions: Annotated[list[PositionEntry], Field(min_length=1)]
    """[[t, position], ...]: controller position held from time t [s] (0 = off)."""
    field_weakening: list[WeakeningEntry] = []
    """[[t, step], ...]: field-weakening step held from time t [s] (0 = full field)."""

    _times_increase = field_validator("positions", "field_weakening", "brake")(_increasing)

    def position_at(self, t: float) -> int:
        return self.plan().position_at(t)

    def weakening_at(self, t: float) -> int:
        return self.plan().weakening_at(t)

    def plan(self) -> TablePlan:
        return TablePlan(tuple(tuple(e) for e in self.positions),
                         tuple(tuple(e) for e in self.field_weakening))

    def problems(self, vehicle: Vehicle) -> list[str]:
        """What the vehicle's controller cannot do of this table."""
        last, running, steps = controller_range(vehicle)
        found = []
        for k, (t, position) in enumerate(self.positions):
            if position > last:
                found.append(f"'program.positions[{k}][1]' = {position}: Input should be less than or "
                             f"equal to {last} (the highest controller position of vehicle "
                             f"'{vehicle.name}')")
        for k, (t, step) in enumerate(self.field_weakening):
            if step > steps:
                found.append(f"'program.field_weakening[{k}][1]' = {step}: Input should be less than "
                             f"or equal to {steps} (the field-weakening steps of vehicle '{vehicle.name}')")
        plan = self.plan()
        for t, step in self.field_weakening:
            position = plan.position_at(t)
            if step > 0 and position not in running:
                found.append(f"'program.field_weakening': step {step} at t = {t} s needs a resistorless "
                             f"running position {running}, but the controller is at {position}")
        for t, position in self.positions:
            step = plan.weakening_at(t)
            if step > 0 and position not in running:
                found.append(f"'program.positions': position {position} at t = {t} s while field-weakening "
                             f"step {step} is on; field weakening needs position {running}")
        return found


class AutomaticProgram(_Braking):
    mode: Literal["automatic"]
    """Automatic notching under a current limit, as a driver notches by the ammeter."""
    current_limit: Annotated[float, Field(gt=0.0, le=2000.0)]
    """[A] advance one position whenever the motor current is below this limit."""
    final_position: Annotated[int, Field(ge=1, le=MAX_POSITION)] | None = None
    """Last position to notch to; default the vehicle's highest."""
    field_weakening: Annotated[int, Field(ge=0, le=MAX_FIELD_WEAKENING)] = 0
    """Highest field-weakening step to reach once at the final position."""
    start_time: Time = 0.0
    """[s] when the driver moves the controller to position 1."""

    _times_increase = field_validator("brake")(_increasing)

    def plan(self, vehicle: Vehicle) -> AutomaticPlan:
        last, _, _ = controller_range(vehicle)
        return AutomaticPlan(self.current_limit, self.final_position or last, self.field_weakening,
                             self.start_time)

    def problems(self, vehicle: Vehicle) -> list[str]:
        return notching_problems(self.final_position, self.field_weakening, vehicle)


class DriverProgram(_Section):
    """A driver runs the route ([route]): power, hold, coast, brake for the limits, stop."""

    mode: Literal["driver"]
    current_limit: Annotated[float, Field(gt=0.0, le=2000.0)]
    """[A] automatic notching current limit when powering."""
    final_position: Annotated[int, Field(ge=1, le=MAX_POSITION)] | None = None
    """Last position to notch to; default the vehicle's highest."""
    field_weakening: Annotated[int, Field(ge=0, le=MAX_FIELD_WEAKENING)] = 0
    """Highest field-weakening step at the final position."""
    planned_deceleration: Annotated[float, Field(gt=0.0, le=3.0)] | None = None
    """[m/s²] deceleration of the driver's braking curves; default 0.3 for G-braked trains, 0.5
    otherwise."""
    response_time: Annotated[float, Field(ge=0.0, le=120.0)] | None = None
    """[s] brake response the braking curves allow for; default from the brake position: the
    pipe's propagation to the rear plus the cylinder's time to 63 % pressure."""
    power_band: Annotated[float, Field(gt=0.0, le=50.0)] = 8.0
    """[km/h] power again when the speed has fallen this far below the target."""
    coast_band: Annotated[float, Field(ge=0.0, le=20.0)] = 1.0
    """[km/h] shut off this far below the target."""
    brake_band: Annotated[float, Field(ge=0.0, le=20.0)] = 3.0
    """[km/h] brake when the speed is this far above the target (downhill, or for a restriction)."""

    def plan(self, vehicle: Vehicle) -> DriverPlan:
        last, _, _ = controller_range(vehicle)
        return DriverPlan(self.current_limit, self.final_position or last, self.field_weakening)

    def problems(self, vehicle: Vehicle) -> list[str]:
        return notching_problems(self.final_position, self.field_weakening, vehicle)

    def brake_entries(self) -> tuple:
        return ()


class Brake(_Section):
    """The air brake in a run that brakes (a brake entry, an emergency application, a driver)."""

    locomotive: bool = True
    """The locomotive's own brake on its wheelsets (needs the vehicle's [brake] section)."""
    slide_protection: bool = False
    """Wheel-slide protection on the locomotive's wheelsets (the EU07 has none)."""


def controller_range(vehicle: Vehicle) -> tuple[int, tuple[int, ...], int]:
    """(highest position, resistorless running positions, field-weakening steps) of a vehicle."""
    rheostat = vehicle["circuit.rheostat_resistance"]
    running = tuple(p for p, r in enumerate(rheostat, start=1) if r == 0.0)
    return len(rheostat), running, len(vehicle["circuit.field_weakening_shunt_resistance"])


class Protection(_Section):
    overcurrent_trip: Annotated[float, Field(gt=0.0, le=5000.0)] | None = None
    """[A] overcurrent relay setting; default from the vehicle (EU07: 600 A)."""
    slip_relay: Literal["step-down", "off"] = "step-down"
    """The wheel-slip relay steps the controller down while the motor speeds spread apart, in
    every travel program; "off" takes it out of service (as its cut-out switch on the vehicle)."""


class Solver(_Section):
    rtol: Annotated[float, Field(ge=1e-12, le=1e-2)] = 1e-6
    """Relative tolerance; each state's absolute tolerance is 100 rtol times its typical scale."""
    max_step: Annotated[float, Field(ge=0.0)] = 0.0
    """[s] largest internal step, 0 = unbounded."""
    max_order: Annotated[int, Field(ge=1, le=5)] | None = None
    """Highest BDF order; default 5 with rigid gears and 2 with flexible drive trains, whose
    lightly damped modes lie near the imaginary axis where only BDF orders 1-2 are stable."""
    linear_solver: Literal["auto", "dense", "sparse"] = "auto"
    """The Newton iterations' linear solver: "dense" LU, or "sparse" LU (SuperLU_MT) over the
    Jacobian's declared pattern; "auto" takes sparse from 300 states on (the 3-D locomotive with
    flexible drives, 345 states: 1.24 times faster) and dense below (0.83-0.88 times as fast
    with sparse at 151-205 states)."""


class DrivetrainOptions(_Section):
    """Options of the flexible drive train (used with drivetrain = "flexible")."""

    model: str = ""
    """Drive-train description: a built-in name or a TOML path; default the vehicle's own."""
    max_frequency: Annotated[float, Field(gt=0.0, le=5000.0)] = 200.0
    """[Hz] elastic modes kept in the reduced model (static correction for the rest)."""
    static_correction: bool = True
    """Static correction for the modes above max_frequency (their static flexibility kept)."""
    backlash: bool = False
    """Gear-mesh backlash as a dead zone (needs a mesh with backlash > 0 in the description)."""
    mesh_stiffness_variation: bool = False
    """Mesh stiffness varying with the gear angle between single- and double-tooth contact at the
    tooth-pass frequency (needs the mesh's stiffness_variation data in the description). For the
    mesh's own resonance keep max_frequency above the mesh mode (EU07: 2.7 kHz); the solver then
    resolves every tooth pass, and output_interval must too."""


class Start(_Section):
    """How a run starts."""

    speed: Annotated[float, Field(ge=0.0, le=150.0)] = 0.0
    """Speed at t = 0 [m/s] of locomotive and train: the longitudinal model starts rolling with the
    controller off; the multibody vehicle starts in its equilibrium at that speed."""
    hold_speed: bool = False
    """Multibody: keep the speed constant (a test run at a set speed); the force that takes is
    reported. Not with a brake or a driver, which could not act."""
    position: Annotated[float, Field(ge=0.0)] | None = None
    """Multibody on a [track]: arc length of the carbody's centre at t = 0 [m]; default the
    vehicle's front half length plus 5 m past the track's start (on a [route] the front starts
    at route.start)."""


class Scenario(_Section):
    duration: Annotated[float, Field(gt=0.0, le=86400.0)]
    """Simulated time [s]."""
    output_interval: Annotated[float, Field(gt=0.0)] = 0.01
    """Sampling interval of the results [s]."""
    model: Literal["longitudinal", "multibody"] = "longitudinal"
    """The vehicle model: "longitudinal", the locomotive as one mass along a straight track with its
    wheelsets' rotation; "multibody", the 3-D vehicle (bodies, suspension, profile contact) on the
    [track] or a [route] (a multibody vehicle description, e.g. "eu07-3d")."""
    vehicle: str = "eu07"
    """A built-in vehicle description or a path to one (relative to the scenario file)."""
    overrides: dict[str, Any] = {}
    """Vehicle values replaced by dotted name, e.g. "wheelset[3].radius" = 0.6125 [m]."""
    drivetrain: Literal["rigid", "flexible"] = "rigid"
    """Rigid gears, or each wheelset's flexible drive train (hybrid FE model, reduced)."""
    drivetrain_options: DrivetrainOptions = DrivetrainOptions()
    line: Line = Line()
    train: Train = Train()
    rail: Rail = Rail(condition="dry")
    program: Annotated[TableProgram | AutomaticProgram | DriverProgram, Field(discriminator="mode")] | None = None
    """The travel program (a vehicle with traction needs one)."""
    track: TrackDescription | None = None
    """The track of a multibody run: alignment and irregularities (locodyn.track); or give a
    [route], whose alignment is then the (ideal) track."""
    start: Start = Start()
    """Initial speed (and, multibody, position and a held speed) of the run."""
    output_variables: list[str] = []
    """Result variables to keep (default: all); unknown names are refused."""
    protection: Protection = Protection()
    solver: Solver = Solver()
    description: str = ""
    """What the scenario shows, in a sentence (kept in the results' attributes)."""
    route: RouteDescription | None = None
    """The line run over: alignment (grade, curvature), speed limits, timetable stops; in the
    multibody model also the track (ideal, without irregularities)."""
    brake: Brake = Brake()
    curve_resistance: bool = True
    """Röckl's curve resistance on a route's curves."""

    _vehicle: Vehicle | MultibodyVehicle | None = PrivateAttr(default=None)
    _folder: str | None = PrivateAttr(default=None)
    _route: Route | None = PrivateAttr(default=None)

    @model_validator(mode="after")
    def _sampling(self):
        if self.output_interval > self.duration:
            raise ValueError(
                f"output_interval = {self.output_interval} s must not exceed duration = "
                f"{self.duration} s"
            )
        samples = self.duration / self.output_interval
        if samples > MAX_SAMPLES:
            raise ValueError(
                f"output_interval = {self.output_interval} s gives {samples:.3g} samples over "
                f"duration = {self.duration} s; at most {MAX_SAMPLES:.0e} are allowed"
            )
        return self

    @model_validator(mode="after")
    def _vehicle_fits(self, info: ValidationInfo):
        folder = (info.context or {}).get("folder")
        try:
            path = resolve_vehicle(self.vehicle, folder)
            data = read_toml(path, f"vehicle {self.vehicle!r}", VehicleError)
            multibody = is_multibody(data)
            if multibody != (self.model == "multibody"):
                raise VehicleError(
                    f"a {'multibody' if multibody else 'longitudinal'} vehicle description; "
                    f"model = {self.model!r} needs a {self.model} one"
                    + (" (e.g. 'eu07-3d', 'manchester-1')" if self.model == "multibody" else " (e.g. 'eu07')"))
            vehicle = (load_multibody(path, dict(self.overrides), folder, data) if multibody
                       else load_vehicle(self.vehicle, overrides=dict(self.overrides), relative_to=folder))
        except VehicleError as exc:
            key = "'overrides'" if self.overrides and "override" in str(exc) else f"'vehicle' = {self.vehicle!r}"
            raise ValueError(f"{key}: {exc}") from None
        traction = vehicle.traction if isinstance(vehicle, MultibodyVehicle) else vehicle
        if traction is not None:
            if self.program is None:
                raise ValueError(f"'program': vehicle {vehicle.name!r} has traction; give a travel "
                                 f"program ([program] with mode = \"table\" or \"automatic\")")
            problems = self.program.problems(traction)
            if problems:
                raise ValueError("\n  ".join(problems))
            if self.drivetrain == "flexible":
                self._check_drive_trains(traction, folder)
        elif self.program is not None:
            raise ValueError(f"'program': vehicle {vehicle.name!r} has no traction to program")
        if self.route is not None:
            try:
                self._route = load_route(self.route, folder)
            except RouteError as exc:
                raise ValueError(str(exc)) from None
        self._vehicle = vehicle
        if self.model == "multibody":
            self._check_multibody(vehicle)
        else:
            if self.track is not None:
                raise ValueError("'track': only for model = \"multibody\" (the longitudinal "
                                 "model runs on straight track at train.grade, or on a [route])")
        self._folder = None if folder is None else str(folder)
        self._check_operation(vehicle)
        return self

    def braking(self) -> bool:
        """Whether the run uses the brake (a brake entry, an emergency application, a driver)."""
        if self.program is None:
            return False
        return bool(self.program.brake_entries()) or isinstance(self.program, DriverProgram)

    def _check_operation(self, vehicle: Vehicle | MultibodyVehicle) -> None:
        """The route fits; a driver has a route; a brake the vehicle can apply. In the multibody
        model a held speed leaves nothing for a brake or a driver to do."""
        traction = self.traction_vehicle()
        if self.model == "multibody":
            if traction is None:
                for key, on in (("route", self.route is not None),
                                ("line.supply", self.line.supply is not None),
                                ("train.mass", self.train.mass > 0.0)):
                    if on:
                        raise ValueError(f"'{key}': vehicle {vehicle.name!r} has no traction, so "
                                         f"it runs alone at start.speed on a [track]; a route, a "
                                         f"line supply and a train need a powered vehicle")
            if self.start.hold_speed:
                for key, on in (("program.mode", isinstance(self.program, DriverProgram)),
                                ("program.brake", self.braking())):
                    if on:
                        raise ValueError(f"'{key}': start.hold_speed = true holds the speed, so "
                                         f"a brake or a driver could not act; leave one out")
        else:
            for key, on in (("start.hold_speed", self.start.hold_speed),
                            ("start.position", self.start.position is not None)):
                if on:
                    raise ValueError(f"'{key}': only for model = \"multibody\" (the longitudinal model "
                                     f"starts at start.speed at the route's start or at distance 0)")
        supply = self.line.supply
        if supply is not None and self._route is not None:
            first, last = self._route.alignment.start, self._route.end
            for k, chainage in enumerate(supply.substations):
                if not first <= chainage <= last:
                    raise ValueError(f"'line.supply.substations[{k}]' = {chainage:g} m: beyond the route "
                                     f"'{self._route.label}'; a substation must stand on it, between "
                                     f"{first:g} m and {last:g} m")
        if isinstance(self.program, DriverProgram) and self.route is None:
            raise ValueError("'program.mode' = 'driver': the driver needs a [route] to drive")
        if self.braking() and self.brake.locomotive and not traction.has("brake"):
            raise ValueError(f"vehicle '{traction.name}' has no [brake] section, so its own brake "
                             "cannot be applied; add one to the description or set "
                             "brake.locomotive = false")
        if self.route is not None and self.start.speed > 0.0:
            start = self._route.limit_at(self._route.start)
            if self.start.speed > start + 1e-9:
                raise ValueError(f"'start.speed' = {self.start.speed} m/s: above the route's limit "
                                 f"at its start, {start:.4g} m/s")

    def route_description(self) -> Route | None:
        """The built route, if the scenario runs over one."""
        if self.route is None:
            return None
        return self._route if self._route is not None else load_route(self.route, self.folder())

    def _check_multibody(self, vehicle: MultibodyVehicle) -> None:
        if self.route is not None and self.track is not None:
            raise ValueError("'track': with a [route] the multibody vehicle runs on the route's "
                             "alignment; give the line once, as a [route] or as a [track]")
        if self.route is None and self.track is None:
            raise ValueError("'track': model = \"multibody\" runs on a track; give a [track] "
                             "section (elements, irregularities) or a [route]")
        if self.route is not None and self.start.position is not None:
            raise ValueError("'start.position': on a [route] the locomotive's front starts at "
                             "route.start; give that instead")
        if self.train.grade != 0.0:
            raise ValueError(f"'train.grade' = {self.train.grade}: in model = \"multibody\" the "
                             f"grade is the track's (its elements' grade)")
        if self.drivetrain == "flexible" and self.start.speed > 0.0:
            raise ValueError(f"'start.speed' = {self.start.speed}: a flexible drive train starts from "
                             f"standstill (its modal states have no rolling equilibrium yet)")
        if self.route is not None:
            return  # the track lookup holds the route's ends beyond them, as the longitudinal model
        alignment = self.track.alignment()
        length = alignment.end - alignment.start
        reach = vehicle_reach(vehicle)
        position = self.start.position if self.start.position is not None else alignment.start + reach[0] + 5.0
        if not alignment.start + reach[0] <= position <= alignment.end - reach[1]:
            raise ValueError(
                f"'start.position' = {position:g} m: the vehicle ({reach[0]:.2f} m ahead of and "
                f"{reach[1]:.2f} m behind the carbody's centre) must stand on the track "
                f"[{alignment.start:g}, {alignment.end:g}] m ({length:g} m long)")

    def alignment(self):
        """The multibody run's alignment: the [track]'s, or the [route]'s."""
        if self.route is not None:
            return self.route_description().alignment
        return self.track.alignment()

    def multibody_track(self):
        """The multibody run's built track: the [track] (with its irregularities), or the
        [route]'s alignment as an ideal track."""
        if self.route is not None:
            return Track(self.route_description().alignment, None)
        return self.track.build(self.folder())

    def front_offset(self) -> float:
        """[m] how far the locomotive's front is ahead of the carbody's centre (multibody): half
        its length over buffers (body.length of its traction), else the wheelsets' reach."""
        traction = self.traction_vehicle()
        if traction is not None and traction.has("body.length"):
            return 0.5 * float(traction["body.length"])
        return vehicle_reach(self.vehicle_description())[0]

    def start_position(self) -> float:
        """Arc length of the carbody's centre at t = 0 [m] (multibody): on a route, the front at
        route.start."""
        if self.route is not None:
            return self.route_description().start - self.front_offset()
        if self.start.position is not None:
            return self.start.position
        return self.track.alignment().start + vehicle_reach(self.vehicle_description())[0] + 5.0

    def traction_vehicle(self) -> Vehicle | None:
        """The description of the traction circuit, motors and drives (None: unpowered)."""
        vehicle = self.vehicle_description()
        return vehicle.traction if isinstance(vehicle, MultibodyVehicle) else vehicle

    def _check_drive_trains(self, vehicle: Vehicle, folder) -> None:
        """Every flexible drive-train description loads and fits the coupled simulation."""
        options = self.drivetrain_options
        efficiencies = vehicle.per_instance("drive.gear_efficiency")
        if options.model:
            sources = {(options.model, "drivetrain_options.model", efficiencies[0])}
        else:
            sources = {(source, f"drive[{k + 1}].flexible_model", efficiencies[k])
                       for k, source in enumerate(vehicle.per_instance("drive.flexible_model"))}
        for source, key, efficiency in sorted(sources):
            check_description(source, key=key, max_frequency=options.max_frequency,
                              static_correction=options.static_correction, backlash=options.backlash,
                              mesh_variation=options.mesh_stiffness_variation,
                              gear_efficiency=efficiency, relative_to=folder)

    def model_copy(self, *, update: dict | None = None, deep: bool = False) -> "Scenario":
        """A copy with ``update``'s keys replaced, checked like a new scenario (pydantic's own copy
        would skip validation and keep the vehicle this scenario was checked with)."""
        if not update:
            return super().model_copy(deep=deep)
        data = self.model_dump(mode="python", exclude_none=True)
        for key, value in update.items():
            data[key] = value.model_dump(mode="python", exclude_none=True) if isinstance(value, BaseModel) else value
        return parse_scenario(data, origin="scenario copy", folder=self._folder)

    def folder(self) -> str | None:
        """The folder of the scenario file (where relative paths in it are), if it came from one."""
        return self._folder

    def vehicle_description(self) -> Vehicle | MultibodyVehicle:
        """The validated vehicle with the scenario's overrides applied."""
        if self._vehicle is not None:
            return self._vehicle
        if self.model == "multibody":
            return load_multibody(self.vehicle, dict(self.overrides))
        return load_vehicle(self.vehicle, dict(self.overrides))

    def plan(self):
        """The travel program as the controller's plain data (None without a program)."""
        if self.program is None:
            return None
        if isinstance(self.program, (AutomaticProgram, DriverProgram)):
            return self.program.plan(self.traction_vehicle())
        return self.program.plan()


def vehicle_reach(vehicle: MultibodyVehicle) -> tuple[float, float]:
    """How far the vehicle's wheelsets reach ahead of and behind the carbody's centre [m]."""
    bodies = vehicle.schema.bodies
    centre = bodies[vehicle.body_names("carbody")[0]].position.value[0]
    xs = [bodies[n].position.value[0] - centre for n in vehicle.wheelsets()]
    return max(xs) + 1.0, -min(xs) + 1.0


def builtin_scenarios() -> dict[str, Path]:
    """Names and files of the built-in scenarios."""
    folder = resources.files("locodyn") / "data" / "scenarios"
    return {p.name.removesuffix(".toml"): Path(str(p)) for p in folder.iterdir() if p.name.endswith(".toml")}


def parse_scenario(data: dict, origin: str = "scenario", folder: Path | None = None) -> Scenario:
    """Validate a scenario given as a dictionary; raise ScenarioError listing every problem.

    folder: where a vehicle path is resolved (the scenario file's folder); None for the current one.
    """
    if not isinstance(data, dict):
        raise ScenarioError(f"{origin}: a scenario is a table of keys, not {type(data).__name__}")
    try:
        return Scenario.model_validate(data, context={"folder": folder})
    except ValidationError as exc:
        lines = error_lines(exc, Scenario)
        raise ScenarioError(f"{origin}: invalid scenario\n  " + "\n  ".join(lines)) from None


def load_scenario(source: str | Path) -> tuple[Scenario, str]:
    """A scenario and its TOML text from a built-in name or a file path."""
    builtins = builtin_scenarios()
    if isinstance(source, str) and source in builtins:
        path = builtins[source]
    else:
        path = Path(source)
        if not path.is_file():
            hint = suggestion(str(source), builtins) if isinstance(source, str) else ""
            raise ScenarioError(
                f"scenario '{source}': no such file and no built-in scenario of that name{hint} "
                f"(built-in: {', '.join(sorted(builtins))})"
            )
    data = read_toml(path, f"scenario '{source}'", ScenarioError)
    text = path.read_text(encoding="utf-8")
    return parse_scenario(data, origin=str(source), folder=path.parent), text
