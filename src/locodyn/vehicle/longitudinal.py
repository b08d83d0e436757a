"""The longitudinal model: a vehicle description → component instances and their connections.

The locomotive moves along the track as one mass (``longitudinal_body``); each wheelset turns on
its own, driven by its motor through a rigid or a flexible drive; each wheel rolls on its rail
with transient creep; the normal loads follow the quasi-static load transfer of its bogies; the
traction circuit, its motors and its controller with the relays; a trailing train on the coupler;
running resistance and grade; the energy balance (DESIGN §4.1–4.4).

What the scenario decides comes in as plain data (:class:`Operation`): the components never see
the scenario schema.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..components import (
    bogie_load_transfer,
    driver,
    energy,
    flexible_drive,
    line_supply,
    longitudinal_body,
    rigid_drive,
    rolling_contact,
    route_status,
    running_resistance,
    traction_circuit,
    traction_control,
    traction_motor,
    trailing_train,
    train_brake,
    train_consist,
    wheelset_brake,
    wheelset_rotation,
)
from ..components.brake_pipe import BrakeUnit
from ..constants import SIDES, STANDARD_GRAVITY
from ..contact.hertz import hertz
from ..contact.kalker import kalker_coefficients
from ..contact.transient_creep import relaxation_length_factor
from ..drivetrain.check import check_description
from ..drivetrain.reduction import ReducedDrivetrain
from ..mechanics.braking import MATERIALS, application_time_constant, release_time_constant
from ..mechanics.route_forces import WORKSPACE, body_on_route, elevation_integrals
from ..operation.driver import Driver, DriverSettings
from ..operation.route import Route
from ..system.assembler import SystemBuilder
from ..traction.controller import AutomaticPlan, ContactorDelays, DriverPlan, TablePlan
from .description import Vehicle, VehicleError

CREEP_SPEED = 0.02  # [m/s] speed below which running resistance fades to a static friction
REFERENCE_MOTOR_TORQUE = 10e3  # [N·m] near the EU07's largest, for tolerance scales
REFERENCE_CONTACT_FORCE = 35e3  # [N] per wheel

# accumulated energies [J] of the balance: name → long name; line_energy is the source
ENERGY_FLOWS = {
    "line_energy": "energy taken from the line",
    "rheostat_loss": "ohmic loss in starting rheostat, fixed and discharge resistors",
    "winding_loss": "ohmic loss in armature and field windings",
    "shunt_loss": "ohmic loss in field-weakening shunts",
    "conversion_loss": "motor iron and mechanical loss (EMF power less shaft power)",
    "gear_loss": "gear loss (rigid drive) or drive-train damping loss (flexible drive)",
    "slip_loss": "wheel-rail slip loss (creep force times slip velocity)",
    "running_resistance_work": "work against running resistance",
    "coupler_damping_loss": "coupler damper loss",
    "switching_loss": "energy of the inductive currents lost in the contactors' arcs at a switching",
    "brake_loss": "friction brake loss of locomotive and train (brake force times sliding speed)",
    "curve_resistance_work": "work against the curve resistance on a route",
}
# with a line supply, upstream of the pantograph: substation_energy = line_energy + supply_loss
SUPPLY_FLOWS = {
    "substation_energy": "energy delivered by the substations",
    "supply_loss": "ohmic loss in substations, catenary and rail return",
}
DEFAULT_LOCOMOTIVE_LENGTH = 16.0  # [m] for a vehicle description without body.length
ENERGY_STORES = {
    "kinetic_energy": "kinetic energy of all masses and rotors",
    "potential_energy": "potential energy of locomotive and train on the grade",
    "stored_energy": "magnetic energy of the windings and elastic energy of coupler and drive trains",
}


@dataclass(frozen=True)
class TrainData:
    """The trailing train: mass [kg], Davis a [1], b [s/m], c [s²/m²], coupler [N/m], [N·s/m];
    length [m] over buffers and groups of vehicles (for a route and for its brake)."""

    mass: float
    coefficient_a: float
    coefficient_b: float
    coefficient_c: float
    coupler_stiffness: float
    coupler_damping: float
    length: float = 0.0
    groups: int = 1


@dataclass(frozen=True)
class TrainBrakeSetup:
    """The train's air brake: block (pad) normal force at full pressure [N] and blocks per group
    of its vehicles, material ("cast-iron" or "disc"), pad friction and friction radius ratio [1],
    cylinder time constants [s] of its brake position."""

    normal_force: float
    blocks: float
    material: str
    pad_friction: float
    radius_ratio: float
    application_time: float
    release_time: float


@dataclass(frozen=True)
class BrakeSetup:
    """The air brake of a run: the brake pipe (largest cylinder pressure [Pa], propagation speeds
    of a service and an emergency application [m/s], static-friction creep speed [m/s]), the
    train's brake (None: none), whether the locomotive's own brake is in use and its wheel-slide
    protection."""

    maximum_pressure: float
    service_speed: float
    emergency_speed: float
    creep_speed: float
    train: TrainBrakeSetup | None = None
    locomotive: bool = True
    slide_protection: bool = False


@dataclass(frozen=True)
class SupplyData:
    """The line supply: substations' chainages [m], no-load voltage [V], internal resistance [Ω],
    catenary and rail resistance [Ω/m], pantograph behind the locomotive's front [m]."""

    substations: tuple
    voltage: float
    internal_resistance: float
    resistance_per_metre: float
    pantograph_offset: float


@dataclass(frozen=True)
class FlexibleDriveChoice:
    """The flexible drive train: description (empty: the vehicle's), cut-off [Hz], options;
    folder: where a relative description path is (the scenario file's)."""

    model: str = ""
    max_frequency: float = 200.0
    static_correction: bool = True
    backlash: bool = False
    mesh_variation: bool = False
    folder: str | None = None


@dataclass(frozen=True)
class Operation:
    """What a run decides besides the vehicle, as plain data.

    line_voltage [V]; grade [1] rise over run; train None for a light engine; static_friction
    μ0 [1], creep_law id and creep_settings of the contact library; plan of the controller;
    overcurrent_trip [A] (None: the vehicle's); drive "rigid" or a :class:`FlexibleDriveChoice`;
    slip_protection: the wheel-slip relay in service; initial_speed [m/s] of the run's start;
    brakes: the air brake (None: no brake in the model); brake_entries: a travel program's brake
    commands; route: the line run over (grade and curvature from its packed track);
    curve_resistance on a route; supply: the line supply (None: the controller's constant line
    voltage); driver: the driver's settings for a route (the plan is then a DriverPlan).
    """

    line_voltage: float
    grade: float
    train: TrainData | None
    static_friction: float
    creep_law: int
    creep_settings: np.ndarray
    plan: TablePlan | AutomaticPlan
    overcurrent_trip: float | None = None
    drive: str | FlexibleDriveChoice = "rigid"
    slip_protection: bool = True
    initial_speed: float = 0.0
    brakes: BrakeSetup | None = None
    brake_entries: tuple = ()  # ((t [s], level [1], emergency), ...) of a travel program
    route: Route | None = None
    curve_resistance: bool = True
    supply: SupplyData | None = None
    driver: DriverSettings | None = None
    light_engine_resistance: tuple | None = None  # Davis (a, b, c) replacing the vehicle's


@dataclass(frozen=True)
class ReferenceContact:
    """Hertz contact of one wheel at its static load; the model scales a, b with N^(1/3)."""

    normal_force: float  # [N]
    a: float  # [m]
    b: float  # [m]
    c11: float
    c22: float
    c23: float
    shear_modulus: float  # [Pa]
    poisson_ratio: float  # [1]


def reference_contact(vehicle: Vehicle, radius: float | None = None) -> ReferenceContact:
    """The reference ellipse of a wheel of radius [m] (default the first wheelset's)."""
    shear_modulus = vehicle["contact.shear_modulus"]
    poisson = vehicle["contact.poisson_ratio"]
    wheelsets = vehicle.count("wheelset")
    wheel_load = vehicle["body.mass"] * STANDARD_GRAVITY / (2 * wheelsets)
    radius = radius if radius is not None else vehicle.per_instance("wheelset.radius")[0]
    curvature_y = 1.0 / vehicle["contact.rail_crown_radius"] + 1.0 / vehicle["contact.wheel_transverse_radius"]
    ellipse = hertz(wheel_load, 1.0 / radius, curvature_y, shear_modulus, poisson)
    c11, c22, c23 = kalker_coefficients(ellipse.a / ellipse.b, poisson)
    return ReferenceContact(wheel_load, float(ellipse.a), float(ellipse.b), c11, c22, c23,
                            shear_modulus, poisson)


def reduced_drive_train(source: str, choice: FlexibleDriveChoice, gear_efficiency: float, key: str):
    """Reduced drive-train model (checked for the coupled simulation: one free rotation, the
    inputs and outputs it needs) and the typical scales of its modal states (for tolerances)."""
    reduced = check_description(source, key=key, max_frequency=choice.max_frequency,
                                static_correction=choice.static_correction, backlash=choice.backlash,
                                mesh_variation=choice.mesh_variation, gear_efficiency=gear_efficiency,
                                relative_to=choice.folder)
    reference = np.array([REFERENCE_MOTOR_TORQUE, REFERENCE_CONTACT_FORCE, REFERENCE_CONTACT_FORCE])
    forcing = np.abs(reduced.input_matrix) @ reference
    omega2 = reduced.omega_squared
    displacement = np.where(omega2 > 0, forcing / np.where(omega2 > 0, omega2, 1.0), 1.0)
    velocity = np.where(omega2 > 0, displacement * np.sqrt(omega2), 1.0)
    return reduced, np.maximum(displacement, 1e-12), np.maximum(velocity, 1e-12)


def _check_topology(vehicle: Vehicle) -> None:
    wheelsets = vehicle.count("wheelset")
    bogies = vehicle.per_instance("wheelset.bogie")
    if wheelsets != 4 or bogies != [1, 1, 2, 2]:
        raise VehicleError(
            f"vehicle '{vehicle.name}': the longitudinal model's load transfer is for two bogies of "
            f"two wheelsets (Bo'Bo'); this vehicle has {wheelsets} wheelsets in bogies {bogies}")


def _connections(vehicle: Vehicle):
    """(per position its connection index, per connection each group's branch, branch count)."""
    connections = vehicle.schema.circuit.connections
    positions = len(vehicle["circuit.rheostat_resistance"])
    position_connection = [0] * positions
    maps = []
    for index, connection in enumerate(connections.values()):
        first, last = connection.positions.value
        for p in range(int(first), int(last) + 1):
            position_connection[p - 1] = index
        groups = connection.groups.value
        branch_of = {}
        for b, members in enumerate(groups):
            for g in members:
                branch_of[g - 1] = b
        maps.append(tuple(branch_of[g] for g in range(len(branch_of))))
    return tuple(position_connection), tuple(maps), max(len(c.groups.value) for c in connections.values())


def energy_terms(b: SystemBuilder, flows: dict, stores: dict, absent=()):
    """The energy balance's instances: an accumulating flow per ``flows`` entry and a store per
    ``stores`` entry (name → long name); returns the two dicts of instances. A flow named in
    ``absent`` is one this run cannot have: it is carried as zero, without a state, so every run
    has every term of the balance (and is not among the returned flows)."""
    for name in absent:
        b.add(energy.STORE_KIND, name, entries={"energy": [(name, "J", flows[name])]})
    return ({name: b.add(energy.FLOW_KIND, name, entries={"energy": [(name, "J", long)]})
             for name, long in flows.items() if name not in absent},
            {name: b.add(energy.STORE_KIND, name, entries={"energy": [(name, "J", long)]})
             for name, long in stores.items()})


def add_traction(b: SystemBuilder, vehicle: Vehicle, operation: Operation, flows: dict, stores: dict,
                 radii: list | None = None) -> dict:
    """The traction circuit, its motors, the controller with its relays and each motor's drive,
    connected among themselves and to the energy balance; returns {wheelset: drive}.

    radii: each wheelset's rolling radius [m] (default the vehicle's). The drives' loads
    (``contact_force``) and their kinetic energy are the caller's to connect.
    """
    motors = vehicle.count("motor")
    motor_names = [f"S{k + 1}" for k in range(motors)]
    groups = vehicle.per_instance("motor.field_group")
    position_connection, maps, branches = _connections(vehicle)
    circuit = b.add(traction_circuit.KIND, "circuit",
                    {"motors": motors, "groups": max(groups), "branches": branches,
                     "active_branches": max(maps[position_connection[0]]) + 1},
                    sizes={"motors": motors, "groups": max(groups), "branches": branches},
                    data=traction_circuit.topology_data([g - 1 for g in groups], maps[position_connection[0]]))
    driven = vehicle.per_instance("motor.wheelset")
    drives = [_drive(b, vehicle, operation, w, radii) for w in driven]
    motor_instances = []
    for k in range(motors):
        parameters = {key: vehicle.per_instance(f"motor.{key}")[k] for key in (
            "emf_constant", "torque_constant", "saturation_current", "flux_offset",
            "flux_offset_current", "armature_resistance", "field_resistance", "armature_inductance",
            "field_inductance")}
        motor_instances.append(b.add(traction_motor.KIND, motor_names[k], parameters,
                                     coords={"motor": motor_names[k]}))
    control = b.add(traction_control.KIND, "controller", {
        "branches": branches, "motors": motors,
        "overcurrent_trip": operation.overcurrent_trip or vehicle["circuit.overcurrent_trip"],
        "maximum_motor_speed": min(vehicle.per_instance("motor.maximum_speed")),
        "slip_relay_pickup": vehicle["circuit.slip_relay_pickup"],
        "slip_relay_dropout": vehicle["circuit.slip_relay_dropout"],
    }, sizes={"branches": branches, "motors": motors}, extra=traction_control.CircuitProgram(
        line_voltage=operation.line_voltage,
        rheostat=tuple(vehicle["circuit.rheostat_resistance"]),
        position_connection=position_connection, connections=maps,
        shunts=tuple(vehicle["circuit.field_weakening_shunt_resistance"]),
        fixed_resistance=vehicle["circuit.fixed_resistance"],
        discharge_resistance=vehicle["circuit.discharge_resistance"],
        plan=operation.plan,
        delays=ContactorDelays(first=vehicle["circuit.contactor_delay_first"],
                               step=vehicle["circuit.contactor_delay"],
                               down=vehicle["circuit.contactor_delay_down"]),
        circuit="circuit",
        motor_group=tuple(g - 1 for g in groups),
        armature_inductance=tuple(vehicle.per_instance("motor.armature_inductance")),
        field_inductance=tuple(vehicle.per_instance("motor.field_inductance")),
        switching_loss="switching_loss",
        slip_protection=operation.slip_protection,
    ))
    for k, motor in enumerate(motor_instances):
        b.connect(motor, "armature_current", (circuit, "armature_current", k))
        b.connect(motor, "field_current", (circuit, "field_current", k))
        b.connect(motor, "speed", (drives[k], "motor_speed"))
        b.connect(motor, "winding_loss", (flows["winding_loss"], "power"))
        b.connect(motor, "conversion_loss", (flows["conversion_loss"], "power"))
        b.connect(motor, "magnetic_energy", (stores["stored_energy"], "energy"))
    for port, source in (("motor_emf", "emf"), ("motor_armature_resistance", "armature_resistance"),
                         ("motor_armature_inductance", "armature_inductance"),
                         ("motor_field_resistance", "field_resistance"),
                         ("motor_field_inductance", "field_inductance")):
        b.connect(circuit, port, *[(m, source) for m in motor_instances])
    b.connect(circuit, "line_power", (flows["line_energy"], "power"))
    b.connect(circuit, "rheostat_loss", (flows["rheostat_loss"], "power"))
    b.connect(circuit, "shunt_loss", (flows["shunt_loss"], "power"))
    b.connect(control, "branch_current", *[(circuit, "branch_current", k) for k in range(branches)])
    b.connect(control, "motor_speed", *[(drive, "motor_speed_rigid") for drive in drives])
    for k, drive in enumerate(drives):
        b.connect(drive, "motor_torque", (motor_instances[k], "torque"))
        b.connect(drive, "gear_loss", (flows["gear_loss"], "power"))
        if drive.kind is flexible_drive.KIND:
            b.connect(drive, "elastic_energy", (stores["stored_energy"], "energy"))
    return dict(zip(driven, drives))


def build_longitudinal(vehicle: Vehicle, operation: Operation) -> SystemBuilder:
    """Instances and connections of the longitudinal model of ``vehicle`` under ``operation``.

    Every motor drives its wheelset (``motor.wheelset``) through a rigid or flexible drive;
    wheelsets without a motor turn freely (``wheelset_rotation``).
    """
    _check_topology(vehicle)
    b = SystemBuilder()
    wheelsets = vehicle.count("wheelset")
    flows, stores = energy_terms(b, ENERGY_FLOWS, ENERGY_STORES,
                                 absent=[n for n in ENERGY_FLOWS if not _needs_flow(n, operation)])
    body = b.add(longitudinal_body.KIND, "locomotive", {"mass": vehicle["body.mass"]})
    by_wheelset = add_traction(b, vehicle, operation, flows, stores)
    radii = vehicle.per_instance("wheelset.radius")
    for w in range(1, wheelsets + 1):  # unpowered wheelsets turn under their contact forces alone
        if w not in by_wheelset:
            by_wheelset[w] = b.add(wheelset_rotation.KIND, f"wheelset {w}", {
                "inertia": vehicle.per_instance("wheelset.inertia")[w - 1], "wheel_radius": radii[w - 1],
            }, coords={"wheelset": w})

    contacts = []
    for w in range(1, wheelsets + 1):
        reference = reference_contact(vehicle, radii[w - 1])
        for side in SIDES:
            parameters = {
                "reference_load": reference.normal_force, "reference_a": reference.a,
                "reference_b": reference.b, "c11": reference.c11, "c22": reference.c22,
                "c23": reference.c23, "shear_modulus": reference.shear_modulus,
                "relaxation_factor": relaxation_length_factor(reference.c11, reference.poisson_ratio),
                "damping_time": vehicle["contact.tangential_damping_time"],
                "static_friction": operation.static_friction, "creep_law": operation.creep_law,
                "wheel_radius": radii[w - 1],
            }
            parameters |= {f"creep_setting_{k}": v for k, v in enumerate(operation.creep_settings)}
            contacts.append(b.add(rolling_contact.KIND, f"wheel {w} {side}", parameters,
                                  coords={"wheelset": w, "side": side}))
    load_transfer = b.add(bogie_load_transfer.KIND, "load transfer", {
        "static_axle_load": vehicle["body.mass"] * STANDARD_GRAVITY / wheelsets,
        "carbody_mass": vehicle["body.carbody_mass"], "coupler_height": vehicle["body.coupler_height"],
        "linkage_height": vehicle["body.traction_linkage_height"],
        "carbody_centre_of_gravity_height": vehicle["body.carbody_centre_of_gravity_height"],
        "pivot_distance": vehicle["body.bogie_pivot_distance"], "wheelbase": vehicle["body.bogie_wheelbase"],
    }, data=np.zeros(2))
    route = route_parts(operation.route) if operation.route is not None else None
    train = add_train(b, operation, flows, stores, vehicle, route)
    davis = operation.light_engine_resistance or (
        vehicle["running_resistance.a"], vehicle["running_resistance.b"], vehicle["running_resistance.c"])
    resistance_parameters = {
        "mass": vehicle["body.mass"], "coefficient_a": davis[0], "coefficient_b": davis[1],
        "coefficient_c": davis[2], "grade": operation.grade, "creep_speed": CREEP_SPEED,
    }
    resistance_data = None
    if route is not None:
        length = locomotive_length(vehicle)
        resistance_parameters |= {
            "route": 1.0, "route_start": route.start, "length": length,
            "packed_size": route.packed.size, "curve_resistance": float(operation.curve_resistance),
            "elevation_reference": route.mean_elevation(route.start, length),
        }
        resistance_data = route.blob
    resistance = b.add(running_resistance.KIND, "locomotive resistance", resistance_parameters,
                       data=resistance_data)

    for w, wheelset in by_wheelset.items():
        b.connect(wheelset, "contact_force", (contacts[2 * (w - 1)], "force"), (contacts[2 * (w - 1) + 1], "force"))
        b.connect(wheelset, "kinetic_energy", (stores["kinetic_energy"], "energy"))
    for index, contact in enumerate(contacts):
        w, s = divmod(index, 2)
        b.connect(contact, "wheel_speed", (by_wheelset[w + 1], "wheel_speed", s))
        b.connect(contact, "vehicle_speed", (body, "speed"))
        b.connect(contact, "normal_force", (load_transfer, "normal_force", index))
        b.connect(contact, "rail_force", (body, "rail_force"))
        b.connect(contact, "slip_loss", (flows["slip_loss"], "power"))
    b.connect(load_transfer, "contact_force", *[(c, "force") for c in contacts])
    b.connect(load_transfer, "acceleration", (body, "acceleration"))
    b.connect(body, "kinetic_energy", (stores["kinetic_energy"], "energy"))
    b.connect(resistance, "speed", (body, "speed"))
    b.connect(resistance, "distance", (body, "distance"))
    b.connect(resistance, "force", (body, "external_force"))
    b.connect(resistance, "work", (flows["running_resistance_work"], "power"))
    b.connect(resistance, "potential_energy", (stores["potential_energy"], "energy"))
    if "curve_resistance_work" in flows:
        b.connect(resistance, "curve_work", (flows["curve_resistance_work"], "power"))
    if train is not None:
        b.connect(load_transfer, "coupler_force", (train, "coupler_force"))
        b.connect(train, "locomotive_speed", (body, "speed"))
        b.connect(train, "locomotive_distance", (body, "distance"))
        b.connect(train, "locomotive_force", (body, "external_force"))
    add_operating_parts(b, vehicle, operation, train, by_wheelset, flows, route, body=body,
                        speed_state=1, speed=(body, "speed"), distance=(body, "distance"),
                        front=route.start if route is not None else 0.0)
    return b


def _needs_flow(name: str, operation: Operation) -> bool:
    """The brake loss with a brake, the curve resistance's work on a route; every other always
    (a run without them carries them as zero, so every run has every term of the balance)."""
    if name == "brake_loss":
        return operation.brakes is not None
    if name == "curve_resistance_work":
        return operation.route is not None
    return True


def locomotive_length(vehicle: Vehicle) -> float:
    """[m] length over buffers (body.length), or a default for a description without it."""
    return float(vehicle.get("body.length", DEFAULT_LOCOMOTIVE_LENGTH))


@dataclass(frozen=True)
class RouteParts:
    """A route packed for the compiled kinds: the packed track, its elevation integrals and the
    data blob (scratch space, packed track, integrals) of the kinds that look it up."""

    route: Route
    packed: np.ndarray
    integrals: np.ndarray

    @property
    def start(self) -> float:
        return self.route.start

    @property
    def blob(self) -> np.ndarray:
        return np.concatenate([np.zeros(WORKSPACE), self.packed, self.integrals])

    def mean_elevation(self, front: float, length: float) -> float:
        """[m] mean elevation of a body of that length with its front at chainage front [m]."""
        return float(body_on_route(self.packed, self.integrals, front, length, np.zeros(WORKSPACE))[2])


def route_parts(route: Route) -> RouteParts:
    packed = route.packed()
    return RouteParts(route, packed, elevation_integrals(packed))


def _uses_consist(operation: Operation) -> bool:
    """The train needs groups, a route or a brake: the ``train_consist`` kind."""
    t = operation.train
    return t.groups > 1 or operation.route is not None or operation.brakes is not None


def add_train(b: SystemBuilder, operation: Operation, flows: dict, stores: dict,
              vehicle: Vehicle | None = None, route: RouteParts | None = None,
              front: float | None = None):
    """The trailing train, if the operation has one, with its energy terms connected; the caller
    connects it to the locomotive (speed, distance, force). One mass (``trailing_train``), or
    groups of vehicles on couplers (``train_consist``) when the operation has groups, a route or
    a brake (then ``vehicle`` gives the locomotive's length). front: the chainage [m] of the
    locomotive's front at its distance 0 (default the route's start)."""
    if operation.train is None or not operation.train.mass > 0.0:
        return None
    t = operation.train
    if not _uses_consist(operation):
        train = b.add(trailing_train.KIND, "train", {
            "mass": t.mass, "coefficient_a": t.coefficient_a, "coefficient_b": t.coefficient_b,
            "coefficient_c": t.coefficient_c, "grade": operation.grade, "creep_speed": CREEP_SPEED,
            "coupler_stiffness": t.coupler_stiffness, "coupler_damping": t.coupler_damping,
        })
    else:
        loco = locomotive_length(vehicle)
        parameters = {
            "groups": t.groups, "mass": t.mass, "length": t.length, "locomotive_length": loco,
            "coefficient_a": t.coefficient_a, "coefficient_b": t.coefficient_b,
            "coefficient_c": t.coefficient_c, "grade": operation.grade, "creep_speed": CREEP_SPEED,
            "coupler_stiffness": t.coupler_stiffness, "coupler_damping": t.coupler_damping,
        }
        data = None
        if route is not None:
            group = t.length / t.groups
            reference = np.mean([route.mean_elevation(route.start - loco - k * group, group)
                                 for k in range(t.groups)])
            parameters |= {"route": 1.0, "route_start": route.start if front is None else front,
                           "packed_size": route.packed.size,
                           "curve_resistance": float(operation.curve_resistance),
                           "elevation_reference": float(reference)}
            data = route.blob
        train = b.add(train_consist.KIND, "train", parameters, sizes={"groups": t.groups}, data=data)
        if "curve_resistance_work" in flows:
            b.connect(train, "curve_work", (flows["curve_resistance_work"], "power"))
    b.connect(train, "resistance_work", (flows["running_resistance_work"], "power"))
    b.connect(train, "coupler_damping_loss", (flows["coupler_damping_loss"], "power"))
    b.connect(train, "kinetic_energy", (stores["kinetic_energy"], "energy"))
    b.connect(train, "potential_energy", (stores["potential_energy"], "energy"))
    b.connect(train, "elastic_energy", (stores["stored_energy"], "energy"))
    return train


def add_operating_parts(b: SystemBuilder, vehicle: Vehicle, operation: Operation, train, by_wheelset: dict,
                        flows: dict, route: RouteParts | None, *, body, speed_state: int, speed: tuple,
                        distance: tuple, front: float) -> None:
    """What the operation adds to either model: the brakes, the driver, the route's status and the
    line supply. body: the instance whose first state is the locomotive's distance [m], and
    its state speed_state the speed [m/s]; speed, distance: their signals; front: the chainage
    [m] of the locomotive's front at distance 0."""
    if operation.brakes is not None:
        _add_brakes(b, vehicle, operation, train, by_wheelset, speed, flows)
    if operation.driver is not None or operation.brake_entries:
        _add_driver(b, vehicle, operation, body, speed_state, speed, distance, front)
    if route is not None:
        status = b.add(route_status.KIND, "route", {
            "route_start": front, "locomotive_length": locomotive_length(vehicle),
            "packed_size": route.packed.size,
        }, data=route_status.route_data(route.route.limit_starts, route.route.limits, route.packed))
        b.connect(status, "distance", distance)
    if operation.supply is not None:
        circuit = next(i for i in b.instances if i.kind is traction_circuit.KIND)
        _add_supply(b, operation, circuit, distance, front)


def _add_brakes(b, vehicle, operation, train, by_wheelset, speed, flows) -> None:
    """The locomotive's brake on each wheelset and the train's on each of its groups."""
    brakes = operation.brakes
    if brakes.locomotive:
        if not vehicle.has("brake"):
            raise VehicleError(f"vehicle '{vehicle.name}' has no [brake] section: its own brake "
                               "cannot be used (set brake.locomotive = false in the scenario)")
        pressure = vehicle["brake.maximum_cylinder_pressure"]
        unit = BrakeUnit(0.0, brakes.service_speed, brakes.emergency_speed, pressure,
                         application_time_constant(vehicle["brake.application_time"]),
                         release_time_constant(vehicle["brake.release_time"], pressure))
        material = vehicle["brake.material"]
        radii = vehicle.per_instance("wheelset.radius")
        for w, wheelset in sorted(by_wheelset.items()):
            blocks = vehicle["brake.blocks_per_wheelset"]
            brake = b.add(wheelset_brake.KIND, f"brake {w}", {
                "maximum_pressure": pressure,
                "maximum_normal_force": blocks * vehicle["brake.block_force"], "blocks": blocks,
                "material": MATERIALS[material], "pad_friction": vehicle["brake.pad_friction"],
                "radius_ratio": 1.0 if material == "cast-iron" else vehicle["brake.friction_radius_ratio"],
                "wheel_radius": radii[w - 1], "creep_speed": brakes.creep_speed,
                "slide_protection": float(brakes.slide_protection),
                "slide_on": vehicle["brake.slide_on"], "slide_off": vehicle["brake.slide_off"],
                "minimum_speed": 1.0, "vent_time_constant": vehicle["brake.vent_time_constant"],
            }, coords={"wheelset": w}, extra=unit)
            b.connect(brake, "wheelset_angular_speed", (wheelset, "wheelset_angular_speed"))
            b.connect(brake, "vehicle_speed", speed)
            b.connect(brake, "brake_loss", (flows["brake_loss"], "power"))
            b.connect(wheelset, "brake_torque", (brake, "brake_torque"))
    if brakes.train is not None and train is not None:
        t, setup = operation.train, brakes.train
        loco = locomotive_length(vehicle)
        group = t.length / t.groups
        pressure = brakes.maximum_pressure
        units = tuple(BrakeUnit(loco + (k + 0.5) * group, brakes.service_speed, brakes.emergency_speed,
                                pressure, application_time_constant(setup.application_time),
                                release_time_constant(setup.release_time, pressure))
                      for k in range(t.groups))
        data = np.tile([0.0, units[0].application_constant], t.groups)
        brake = b.add(train_brake.KIND, "train brake", {
            "groups": t.groups, "maximum_pressure": pressure,
            "maximum_normal_force": setup.normal_force, "blocks": setup.blocks,
            "material": MATERIALS[setup.material], "pad_friction": setup.pad_friction,
            "radius_ratio": setup.radius_ratio, "creep_speed": brakes.creep_speed,
        }, sizes={"groups": t.groups}, data=data, extra=train_brake.TrainBrakeData(units))
        b.connect(brake, "speed", *[(train, "group_speed", k) for k in range(t.groups)])
        b.connect(brake, "brake_loss", (flows["brake_loss"], "power"))
        b.connect(train, "brake_force", *[(brake, "brake_force", k) for k in range(t.groups)])


def _add_driver(b, vehicle, operation, body, speed_state, speed, distance, front) -> None:
    loco = locomotive_length(vehicle)
    train_length = operation.train.length if operation.train is not None else 0.0
    settings = operation.driver
    route_driver = None
    if settings is not None:
        route_driver = Driver(operation.route, loco + train_length, settings)
    hands = b.add(driver.KIND, "driver", {
        "route_start": front,
        "train_length": loco + train_length, "locomotive_length": loco,
        "planned_deceleration": settings.planned_deceleration if settings else 1.0,
        "response_time": settings.response_time if settings else 0.0,
    }, extra=driver.DriverSetup(body.label, route_driver, tuple(operation.brake_entries),
                                speed_state=speed_state))
    b.connect(hands, "speed", speed)
    b.connect(hands, "distance", distance)


def _add_supply(b, operation, circuit, distance, front) -> None:
    supply = operation.supply
    line = b.add(line_supply.KIND, "line supply", {
        "voltage": supply.voltage, "internal_resistance": supply.internal_resistance,
        "resistance_per_metre": supply.resistance_per_metre, "substations": len(supply.substations),
        "route_start": front, "pantograph_offset": supply.pantograph_offset,
    }, data=np.asarray(supply.substations, float))
    flows = {name: b.add(energy.FLOW_KIND, name, entries={"energy": [(name, "J", long)]})
             for name, long in SUPPLY_FLOWS.items()}
    circuit.parameters["voltage_from_signal"] = 1.0
    b.connect(line, "line_current", (circuit, "line_current"))
    b.connect(line, "distance", distance)
    b.connect(line, "substation_power", (flows["substation_energy"], "power"))
    b.connect(line, "supply_loss", (flows["supply_loss"], "power"))
    b.connect(circuit, "pantograph_voltage", (line, "pantograph_voltage"))


def rolling_start(system, speed: float, y) -> None:
    """Set y to the train rolling at speed [m/s]: the locomotive, every group of the train and
    every wheelset at that speed (rolling without creep), currents and pressures zero."""
    if speed == 0.0:
        return
    for instance in system.instances:
        kind = instance.kind
        if kind is longitudinal_body.KIND:
            y[instance.state_offset + 1] = speed
        elif kind is trailing_train.KIND:
            y[instance.state_offset + 1] = speed
        elif kind is train_consist.KIND:
            n = instance.count("groups")
            y[instance.state_offset + n:instance.state_offset + 2 * n] = speed
        elif kind in (rigid_drive.KIND, wheelset_rotation.KIND):
            y[instance.state_offset] = speed / instance.parameters["wheel_radius"]
        elif kind is flexible_drive.KIND:
            modes = instance.count("modes")
            y[instance.state_offset + modes] = speed / instance.parameters["wheel_radius"]


_REDUCED_CACHE: dict = {}


def _drive(b: SystemBuilder, vehicle: Vehicle, operation: Operation, wheelset: int, radii=None):
    """The drive of one wheelset, rigid or flexible."""
    w = wheelset - 1
    radius = (radii or vehicle.per_instance("wheelset.radius"))[w]
    label = f"drive {wheelset}"
    coords = {"wheelset": wheelset}
    if operation.drive == "rigid":
        ratio = vehicle.per_instance("drive.gear_teeth_wheel")[w] / vehicle.per_instance("drive.gear_teeth_pinion")[w]
        return b.add(rigid_drive.KIND, label, {
            "gear_ratio": ratio, "gear_efficiency": vehicle.per_instance("drive.gear_efficiency")[w],
            "rotor_inertia": vehicle.per_instance("drive.rotor_inertia")[w],
            "wheelset_inertia": vehicle.per_instance("wheelset.inertia")[w], "wheel_radius": radius,
        }, coords=coords)
    choice: FlexibleDriveChoice = operation.drive
    efficiency = vehicle.per_instance("drive.gear_efficiency")[w]
    source, key = ((choice.model, "drivetrain_options.model") if choice.model else
                   (vehicle.per_instance("drive.flexible_model")[w], f"drive[{wheelset}].flexible_model"))
    cached = (source, choice, efficiency)
    if cached not in _REDUCED_CACHE:
        _REDUCED_CACHE[cached] = reduced_drive_train(source, choice, efficiency, key)
    reduced, displacement, velocity = _REDUCED_CACHE[cached]
    packed = reduced.pack(backlash=choice.backlash)
    n_in, n_out = len(reduced.input_names), len(reduced.output_names)
    names = reduced.output_names
    entries = [None if name in ("gear_mesh_torque", "coupling_torque", "gear_mesh_pinion_torque") else
               (name, reduced.output_units[k], reduced.output_long_names[k]) for k, name in enumerate(names)]
    flexible_drive.check_speed_rows(packed, [reduced.output_index(name) for name in (
        "rotor_angular_speed", "wheel_left_angular_speed", "wheel_right_angular_speed")])
    return b.add(flexible_drive.KIND, label, {
        "modes": reduced.mode_count, "inputs": n_in, "outputs": n_out, "packed_size": packed.size,
        "output_rotor": reduced.output_index("rotor_angular_speed"),
        "output_wheel_left": reduced.output_index("wheel_left_angular_speed"),
        "output_wheel_right": reduced.output_index("wheel_right_angular_speed"),
        "output_gear_mesh": reduced.output_index("gear_mesh_torque"),
        "output_pinion": reduced.output_index("gear_mesh_pinion_torque"),
        "output_coupling": reduced.output_index("coupling_torque") if "coupling_torque" in names else -1,
        "speed_ratio": reduced.speed_ratio,
        "reflected_inertia": reduced.reflected_inertia, "wheel_radius": radius,
    }, coords=coords, sizes={"modes": reduced.mode_count, "outputs": n_out,
                             "modal_rates": 2 * reduced.mode_count},
        data=np.concatenate([packed, np.zeros(n_in + n_out + reduced.mode_count)]),
        scales={"modal_displacement": displacement, "modal_velocity": velocity},
        entries={"drivetrain_output": entries}, extra=reduced)


def reduced_model(system, wheelset: int) -> ReducedDrivetrain | None:
    """The reduced drive-train model of a wheelset's flexible drive in an assembled system."""
    if not system.has("flexible_drive"):
        return None
    for instance in system.table("flexible_drive").instances:
        if instance.coords.get("wheelset") == wheelset:
            return instance.extra
    return None
