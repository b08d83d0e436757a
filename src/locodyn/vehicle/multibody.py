"""The 3-D multibody model: a multibody description → component instances and connections.

Bodies (``rigid_body``) in frames that follow the track, suspension elements between them at
their points (``suspension_element``, ``torsion_element``), each wheelset on its rails through
its profiles' contact table (``wheelset_contact``), the traction circuit with its motors and
drives from the traction description (the drives' reactions on the motor bodies), or free
wheelset rotation for an unpowered vehicle; running resistance on the carbody, a trailing train
on its coupler; the energy balance (DESIGN §4.3–4.5); an accelerometer (``floor_point``) at each
of the carbody's floor points.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..components import (
    floor_point,
    rigid_body,
    running_resistance,
    suspension_element,
    torsion_element,
    wheelset_contact,
    wheelset_rotation,
)
from ..contact.hertz import hertz, hertz_table
from ..contact.kalker import kalker_coefficients
from ..contact.tables import pack_table
from ..contact.transient_creep import relaxation_length_factor
from ..contact.geometry import N_QUANTITIES, QUANTITY_INDEX
from ..constants import STANDARD_GRAVITY
from ..mechanics.suspension import FORCE_LAWS, TORSION_LAWS
from ..system.assembler import SystemBuilder
from ..track.lookup import LEFT_LATERAL, LEFT_VERTICAL, RIGHT_LATERAL, RIGHT_VERTICAL, TRACK_OUTPUTS, track_at
from .contact_tables import wheelset_table
from .description import VehicleError
from .longitudinal import (
    CREEP_SPEED,
    ENERGY_FLOWS,
    ENERGY_STORES,
    Operation,
    add_operating_parts,
    add_traction,
    add_train,
    energy_terms,
    route_parts,
)
from .multibody_description import AXES, MultibodyVehicle, quantity

MULTIBODY_FLOWS = {
    **ENERGY_FLOWS,
    "suspension_loss": "energy dissipated in the suspension's dampers and friction",
    "contact_loss": "energy dissipated in the damping of the wheel-rail normal contacts",
    "holding_work": "work of the force holding the vehicle's speed (constant-speed runs)",
}


@dataclass(frozen=True)
class TrackRun:
    """What the multibody model needs of the scenario besides the traction's :class:`Operation`:
    the packed track (``locodyn.track.pack_track``), the carbody's start arc length [m], how far
    the locomotive's front is ahead of the carbody's centre [m] (where a route, a driver and the
    pantograph place it), the initial speed [m/s], whether the speed is held, and for an
    unpowered vehicle the friction and creep law (else the operation's)."""

    track: np.ndarray
    start: float = 0.0
    front: float = 0.0
    initial_speed: float = 0.0
    hold_speed: bool = False
    operation: Operation | None = None
    static_friction: float = 0.55
    creep_law: int = 4
    creep_settings: np.ndarray = field(default_factory=lambda: np.zeros(0))


def _v(entry, units, shape="scalar"):
    return quantity(entry, units, shape)


def build_multibody(vehicle: MultibodyVehicle, run: TrackRun) -> SystemBuilder:
    """Instances and connections of the 3-D model of ``vehicle`` on ``run.track``."""
    schema = vehicle.schema
    b = SystemBuilder()
    flows, stores = energy_terms(b, MULTIBODY_FLOWS, ENERGY_STORES)
    reference_name = vehicle.body_names("carbody")[0]
    reference_position = _v(schema.bodies[reference_name].position, "m", "vector")
    wheelsets = vehicle.wheelsets()
    number_of = {name: k + 1 for k, name in enumerate(wheelsets)}
    bodies = {}
    order = [reference_name] + [n for n in schema.bodies if n != reference_name]
    for name in order:
        body = schema.bodies[name]
        position = _v(body.position, "m", "vector")
        inertia = _v(body.inertia, "kg m^2", "vector")
        is_reference = name == reference_name
        coords = {"body": name}
        entries = {
            "frame": [("distance", "m", "distance travelled by the carbody"),
                      ("speed", "m/s", "carbody speed")] if is_reference else [None, None],
            "frame_acceleration": [("acceleration", "m/s2", "carbody acceleration along the track")]
            if is_reference else [None],
            "holding_force": [("holding_force", "N", "force holding the vehicle's speed")]
            if is_reference and run.hold_speed else [None],
        }
        scales = {"x": 1.0, "vx": 1.0} if is_reference else {}
        bodies[name] = b.add(rigid_body.KIND, name, {
            "mass": _v(body.mass, "kg"), "inertia_roll": inertia[0], "inertia_pitch": inertia[1],
            "inertia_yaw": inertia[2], "offset": position[0] - reference_position[0],
            "height": position[2], "lateral": position[1], "reference": 1.0 if is_reference else 0.0,
            "pitch_free": 0.0 if body.type == "wheelset" else 1.0,
            "hold_speed": 1.0 if (is_reference and run.hold_speed) else 0.0,
        }, coords=coords, data=run.track if is_reference else None,
            shares_data=None, entries=entries, scales=scales)
    reference = bodies[reference_name]
    for name, offset in vehicle.floor_points().items():
        # the description's vehicle axes are the carbody's axes at rest (small rotations)
        sensor = b.add(floor_point.KIND, f"floor point {name}",
                       {f"point_{axis}": offset[j] for j, axis in enumerate(AXES)},
                       coords={"floor_point": name})
        b.connect(sensor, "body_acceleration", *[(reference, "acceleration", j) for j in range(3)])
        b.connect(sensor, "body_motion", *[(reference, "motion", j) for j in range(rigid_body.N_MOTION)])
        b.connect(sensor, "body_angular_acceleration",
                  *[(reference, "angular_acceleration", j) for j in range(3)])
    for name, instance in bodies.items():
        if instance is not reference:
            instance.shares_data = reference
            b.connect(instance, "reference_frame", (reference, "frame", 0), (reference, "frame", 1))
            b.connect(instance, "reference_acceleration", (reference, "frame_acceleration"))
        b.connect(instance, "kinetic_energy", (stores["kinetic_energy"], "energy"))
        b.connect(instance, "potential_energy", (stores["potential_energy"], "energy"))
    b.connect(reference, "holding_work", (flows["holding_work"], "power"))

    for group, element in schema.elements.items():
        _add_elements(b, group, element, schema, bodies, flows, stores)

    # wheel-rail contact and each wheelset's rotation
    operation = run.operation
    traction = vehicle.traction
    radii = [_v(schema.bodies[w].radius, "m") for w in wheelsets]
    if traction is not None:
        if operation is None:
            raise VehicleError(f"vehicle '{vehicle.name}' has traction: a travel program is needed")
        rotations = add_traction(b, traction, operation, flows, stores, radii)
    else:
        rotations = {}
    for k, name in enumerate(wheelsets, start=1):
        if k not in rotations:
            inertia = _v(schema.bodies[name].inertia, "kg m^2", "vector")[1]
            rotations[k] = b.add(wheelset_rotation.KIND, f"wheelset {k} rotation",
                                 {"inertia": inertia, "wheel_radius": radii[k - 1]},
                                 coords={"wheelset": k})
        rotation = rotations[k]
        b.connect(rotation, "kinetic_energy", (stores["kinetic_energy"], "energy"))
    friction = operation.static_friction if operation is not None else run.static_friction
    law = operation.creep_law if operation is not None else run.creep_law
    settings = operation.creep_settings if operation is not None else run.creep_settings
    wheel_rail = schema.wheel_rail
    shear = _v(wheel_rail.shear_modulus, "Pa")
    nu = _v(wheel_rail.poisson_ratio, "1")
    hertz = wheelset_contact.pack_hertz(hertz_table())
    static_load = vehicle.total_mass() * STANDARD_GRAVITY / (2 * len(wheelsets))
    for k, name in enumerate(wheelsets, start=1):
        table = wheelset_table(wheel_rail, radii[k - 1], vehicle.path.parent)
        packed = pack_table(table.arrays())
        # a nominal ellipse for the relaxation length: a/b ≈ 1 on a worn-in tread
        c11 = kalker_coefficients(1.0, nu)[0]
        mass = _v(schema.bodies[name].mass, "kg")
        parameters = {
            "wheel_radius": radii[k - 1], "contact_modulus": shear / (1.0 - nu), "shear_modulus": shear,
            "poisson_ratio": nu, "relaxation_factor": relaxation_length_factor(c11, nu),
            "damping_time": _v(wheel_rail.tangential_damping_time, "s"),
            "normal_damping": normal_damping(static_load, mass, _v(wheel_rail.normal_damping_ratio, "1"),
                                             table, shear, nu),
            "static_friction": friction, "creep_law": law,
            "lift_limit": _v(wheel_rail.lift_limit, "m"),
            "steady_creep_speed": wheel_rail.steady_creep(),
            "max_separation": table.max_separation,
            "table_start": float(table.lateral_displacement[0]),
            "table_end": float(table.lateral_displacement[-1]),
            "hertz_size": hertz.size, "table_size": packed.size,
        } | {f"creep_setting_{j}": v for j, v in enumerate(settings)}
        contact = b.add(wheelset_contact.KIND, f"contact {k}", parameters, coords={"wheelset": k},
                        data=np.concatenate([hertz, packed, np.zeros(2 * wheelset_contact.SLOTS * N_QUANTITIES + 2)]),
                        extra=table)
        body = bodies[name]
        rotation = rotations[k]
        b.connect(contact, "motion", *[(body, "motion", j) for j in range(rigid_body.N_MOTION)])
        b.connect(contact, "track", *[(body, "track", j) for j in range(15)])
        b.connect(contact, "wheel_angular_speed", (rotation, "wheel_angular_speed", 0),
                  (rotation, "wheel_angular_speed", 1))
        b.connect(contact, "force", (body, "force", 0))
        b.connect(contact, "moment", (body, "moment", 0))
        b.connect(contact, "slip_loss", (flows["slip_loss"], "power"))
        b.connect(contact, "contact_loss", (flows["contact_loss"], "power"))
        b.connect(contact, "elastic_energy", (stores["stored_energy"], "energy"))
        b.connect(rotation, "contact_force", (contact, "axle_force", 0), (contact, "axle_force", 1))
        b.connect(body, "spin", (rotation, "wheelset_angular_speed"))
        if traction is not None and k in {m.drives for m in schema.bodies.values() if m.type == "motor"}:
            carrier = next(n for n, m in schema.bodies.items() if m.type == "motor" and m.drives == k)
            b.connect(rotation, "reaction_moment", (bodies[carrier], "moment", 1))

    mass = vehicle.total_mass()
    resistance = schema.running_resistance
    davis = (_v(resistance.a, "1"), _v(resistance.b, "s/m"), _v(resistance.c, "s^2/m^2"))
    if operation is not None and operation.light_engine_resistance is not None:
        davis = operation.light_engine_resistance
    drag = b.add(running_resistance.KIND, "vehicle resistance", {
        "mass": mass, "coefficient_a": davis[0], "coefficient_b": davis[1],
        "coefficient_c": davis[2], "grade": 0.0, "creep_speed": CREEP_SPEED,
    })  # the grade acts on every body through the track, and so do curves; the resistance is Davis' alone
    speed, distance = (reference, "frame", 1), (reference, "frame", 0)
    b.connect(drag, "speed", speed)
    b.connect(drag, "distance", distance)
    b.connect(drag, "force", (reference, "force", 0))
    b.connect(drag, "work", (flows["running_resistance_work"], "power"))
    if operation is not None:
        route = route_parts(operation.route) if operation.route is not None else None
        train = add_train(b, operation, flows, stores, traction, route, front=run.front)
        if train is not None:
            b.connect(train, "locomotive_speed", speed)
            b.connect(train, "locomotive_distance", distance)
            b.connect(train, "locomotive_force", (reference, "force", 0))
        # the carbody's arc length is its centre's chainage: the front is run.front ahead of it
        add_operating_parts(b, traction, operation, train, rotations, flows, route, body=reference,
                            speed_state=6, speed=speed, distance=distance, front=run.front)
    return b


def normal_damping(load, wheelset_mass, ratio, table, shear_modulus, poisson_ratio) -> float:
    """Hunt–Crossley χ [s/m] that gives the damping ratio ``ratio`` [1] to a wheelset [kg]
    bouncing on its two contacts at the static wheel load [N]: the linearised Hertz stiffness
    1.5 N/δ per contact at the centred wheelset's tread curvatures, damping χ N per contact."""
    row = table.values[0, table.lateral_displacement.size // 2, 0, 0]
    curvature_x = row[QUANTITY_INDEX["wheel_longitudinal_curvature"]]
    curvature_y = row[QUANTITY_INDEX["wheel_curvature"]] + row[QUANTITY_INDEX["rail_curvature"]]
    approach = float(hertz(load, curvature_x, curvature_y, shear_modulus, poisson_ratio).approach)
    stiffness = 1.5 * load / approach
    critical = 2.0 * np.sqrt(2.0 * stiffness * wheelset_mass)
    return float(ratio * critical / (2.0 * load))


def _add_elements(b, group, element, schema, bodies, flows, stores):
    kind = element.type
    points = quantity(element.points, "m", "points") if element.points is not None else None
    points_b = quantity(element.points_b, "m", "points") if element.points_b is not None else None
    for k, (name_a, name_b) in enumerate(element.connects):
        label = f"{group}_{k + 1}"
        a, bb = bodies[name_a], bodies[name_b]
        if kind in TORSION_LAWS:
            stiffness = quantity(element.stiffness, "N m/rad")
            damping = quantity(element.damping, "N m s/rad") if element.damping is not None else 0.0
            axis = 0 if kind == "anti_roll_bar" else AXES.index(element.axis)
            inst = b.add(torsion_element.KIND, label, {"axis": axis, "stiffness": stiffness,
                                                       "damping": damping},
                         coords={"torsion_element": label})
            moment_ports = (("moment_a", a), ("moment_b", bb))
            force_ports = ()
        else:
            pos_a = quantity(schema.bodies[name_a].position, "m", "vector")
            pos_b = quantity(schema.bodies[name_b].position, "m", "vector")
            p_a = points[k]
            p_b = points_b[k] if points_b is not None else p_a
            parameters = {"law": FORCE_LAWS.index(kind)}
            for j, axis in enumerate(AXES):
                parameters[f"point_a_{axis}"] = p_a[j] - pos_a[j]
                parameters[f"point_b_{axis}"] = p_b[j] - pos_b[j]
                parameters[f"separation_{axis}"] = p_b[j] - p_a[j]
            data = np.zeros(0)
            internal = 0
            if kind == "spring_damper":
                stiffness = quantity(element.stiffness, "N/m", "vector")
                damping = quantity(element.damping, "N s/m", "vector") if element.damping is not None else [0.0] * 3
                for j, axis in enumerate(AXES):
                    parameters[f"stiffness_{axis}"] = stiffness[j]
                    parameters[f"damping_{axis}"] = damping[j]
            elif kind == "traction_rod":
                parameters["rod_stiffness"] = quantity(element.stiffness, "N/m")
                parameters["rod_damping"] = quantity(element.damping, "N s/m") if element.damping is not None else 0.0
            else:
                parameters["axis"] = AXES.index(element.axis)
                if kind == "series_damper":
                    parameters["series_stiffness"] = quantity(element.series_stiffness, "N/m")
                    parameters["series_damping"] = quantity(element.damping, "N s/m")
                    internal = 1
                elif kind == "bump_stop":
                    deflections = quantity(element.deflections, "m", "list")
                    forces = quantity(element.forces, "N", "list")
                    data = np.array([len(deflections), *deflections, *forces], dtype=float)
                elif kind == "friction_damper":
                    parameters["friction_force"] = quantity(element.friction_force, "N")
                    parameters["friction_speed"] = quantity(element.friction_speed, "m/s")
            inst = b.add(suspension_element.KIND, label, parameters, coords={"element": label},
                         sizes={"internal": internal}, data=data)
            force_ports = (("force_a", a), ("force_b", bb))
            moment_ports = (("moment_a", a), ("moment_b", bb))
        b.connect(inst, "motion_a", *[(a, "motion", j) for j in range(rigid_body.N_MOTION)])
        b.connect(inst, "motion_b", *[(bb, "motion", j) for j in range(rigid_body.N_MOTION)])
        for port, body in force_ports:
            b.connect(inst, port, (body, "force", 0))
        for port, body in moment_ports:
            b.connect(inst, port, (body, "moment", 0))
        b.connect(inst, "elastic_energy", (stores["stored_energy"], "energy"))
        b.connect(inst, "loss", (flows["suspension_loss"], "power"))


# rigid_body state offsets: positions 0..5, their rates 6..11
_POSITION_SCALE = np.array([1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3])
_ACCELERATION_SCALE = np.array([1e-2, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2])


def steady_state_problem(system, run: TrackRun):
    """The first state of a multibody run and its steady-state problem.

    Returns (y0, unknowns, equations, scales, rate_scales): y0 with the carbody at its start
    position and speed and every wheel rolling (spin V/r); the unknowns are every body's
    position but the carbody's arc length, the contacts' creep states, the series dampers'
    elongations and the wheelsets' spin (when rolling); the equations the rates that vanish in
    a steady state: the bodies' accelerations relative to the carbody's frame, the creep rates,
    the elongations' and the spin's rates.
    """
    y0 = np.zeros(system.state_count)
    unknowns, equations, scales, rate_scales = [], [], [], []
    total_mass = sum(i.parameters["mass"] for i in system.instances if i.kind.name == "rigid_body")
    contacts = [i for i in system.instances if i.kind.name == "wheelset_contact"]
    rolling = run.initial_speed > 0.0
    for instance in system.instances:
        o = instance.state_offset
        kind = instance.kind.name
        if kind == "rigid_body":
            p = instance.parameters
            if p["reference"] > 0.5:
                y0[o] = run.start
                y0[o + 6] = run.initial_speed
                coordinates = range(1, 6)
            else:
                coordinates = range(6)
            for c in coordinates:
                if c == 4 and p["pitch_free"] < 0.5:
                    continue
                unknowns.append(o + c)
                equations.append(o + 6 + c)
                scales.append(_POSITION_SCALE[c])
                rate_scales.append(_ACCELERATION_SCALE[c])
        elif kind == "wheelset_contact":
            # first guess: the wheelset pressed into its rails by its share of the weight
            body = instance.links["motion"][0][0]
            table, p = instance.extra, instance.parameters
            load = total_mass * STANDARD_GRAVITY / (2 * len(contacts))
            row = table.values[0, table.lateral_displacement.size // 2, 0, 0]
            approach = float(hertz(load, row[QUANTITY_INDEX["wheel_longitudinal_curvature"]],
                                   row[QUANTITY_INDEX["wheel_curvature"]] + row[QUANTITY_INDEX["rail_curvature"]],
                                   p["shear_modulus"], p["poisson_ratio"]).approach)
            middle = table.lateral_displacement.size // 2
            y0[body.state_offset + 2] = (table.vertical_displacement[0, middle]
                                         - approach / np.cos(row[QUANTITY_INDEX["contact_angle"]]))
            if not rolling:  # at rest the contacts hold what they have
                continue
            n = 3 * wheelset_contact.POINTS
            unknowns += range(o, o + n)
            equations += range(o, o + n)
            scales += [1e-4] * n
            rate_scales += [1e-4] * n
        elif kind == "suspension_element" and instance.sizes.get("internal", 0):
            unknowns.append(o)
            equations.append(o)
            scales.append(1e-3)
            rate_scales.append(1e-3)
        elif kind == "trailing_train":
            y0[o + 1] = run.initial_speed
            if rolling:  # the coupler stretched to pull the train at its resistance
                unknowns.append(o)
                equations.append(o + 1)
                scales.append(1e-3)
                rate_scales.append(1e-3)
        elif kind == "train_consist":
            groups = instance.count("groups")
            y0[o + groups:o + 2 * groups] = run.initial_speed
            if rolling:  # each coupler stretched to pull the groups behind it
                unknowns += range(o, o + groups)
                equations += range(o + groups, o + 2 * groups)
                scales += [1e-3] * groups
                rate_scales += [1e-3] * groups
        elif kind == "flexible_drive" and rolling:
            raise VehicleError("a multibody run from a start speed with flexible drives is not "
                               "available: start from standstill, or use drivetrain = \"rigid\"")
        elif kind in ("rigid_drive", "wheelset_rotation"):
            radius = instance.parameters["wheel_radius"]
            y0[o] = run.initial_speed / radius
            if rolling:
                unknowns.append(o)
                equations.append(o)
                scales.append(1e-3 * max(run.initial_speed / radius, 1.0))
                rate_scales.append(1e-2)
    return y0, np.array(unknowns), np.array(equations), np.array(scales), np.array(rate_scales)


def rail_irregularities(system) -> np.ndarray:
    """A view of the packed track's rail-irregularity table inside the system (its values and
    slopes; zeroing it gives the ideal track)."""
    track = system.table("rigid_body").d
    first, samples = int(track[11]), int(track[2])
    return track[first:first + 8 * samples]


def speed_holds(system) -> np.ndarray:
    """A view of the bodies' hold_speed flags inside the system (1 holds the reference's speed)."""
    bodies = system.table("rigid_body")
    return bodies.p[:, rigid_body.P.hold_speed]


def follow_rails(system, y: np.ndarray) -> None:
    """Move every body onto the irregular rails at its place: its lateral and vertical position
    by the rails' mean lateral and vertical displacement there, its roll by the cross level.

    At speed the vehicle has no steady state on irregular rails (they move under it), so a run
    starts from the steady state on the ideal track, placed onto the real one this way; what
    is left of the start is the vehicle's response to the short waves. Standing still it has
    one, and this placement is the first guess of its search (``simulation.initial_state``)."""
    tables = system.table("rigid_body")
    track = tables.d
    out = np.zeros(len(TRACK_OUTPUTS))
    reference = next(i for i in tables.instances if i.parameters["reference"] > 0.5)
    start = y[reference.state_offset]
    distance = track[3]
    for instance in tables.instances:
        o = instance.state_offset
        sigma = start if instance is reference else start + instance.parameters["offset"] + y[o]
        track_at(track, sigma, out)
        left, right = out[LEFT_LATERAL], out[RIGHT_LATERAL]
        low, high = out[LEFT_VERTICAL], out[RIGHT_VERTICAL]
        y[o + 1] += 0.5 * (left + right)
        y[o + 2] += 0.5 * (low + high)
        y[o + 3] -= (high - low) / distance
