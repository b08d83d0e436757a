"""Component kind ``flexible_drive``: a wheelset's drive train as a reduced hybrid FE model.

The drive from rotor to wheels (DESIGN §4.2, paper §2) is the reduced modal model of
:mod:`locodyn.drivetrain.reduction`: the rigid rotation (its coordinate is the reference wheel's
angle, so its velocity is the wheelset speed) plus the elastic modes up to a cut-off, with a static
correction. The motor's EMF sees the rotor's own speed, each wheel its own speed, so torsional
vibration, the series-motor coupling and adhesion interact; the relays see the rigid rotation.

Data blob per instance: the packed model (``ReducedDrivetrain.pack()``), then work room for its
inputs (motor torque, left and right contact force), its outputs and its modal accelerations.
The wheel speeds do not depend on the inputs (the static correction acts on displacement outputs
only), so they are evaluated from the output rows C_q, C_v alone before the motor torque is
known; the rigid rotation's motor speed, which the relays watch, is a stage of its own, so the
event function evaluates nothing else of the drive. The energies feed only the results and are
evaluated with the outputs.

For the Jacobian the rates are split: the part linear in the modal states (η̇, −Λ η − D η̇) is
a linear stage adding into a sum (a constant block), and the speeds and the mesh see the modal
states only through modal sums that are hub signals linear in the states; so the finite
differences need no column per mode.

A friction brake's torque T on the wheelset enters as T/(2r) added to each wheel's contact-force
input: the same torque about the axle, as the tangential force of a tread brake block at the rim
(its reaction on the wheel's bearings is then taken at the contact point, an approximation for
bearing forces; the torsional loads are exact).
"""

import numpy as np
from numba import njit

from ..drivetrain.reduced_rhs import (
    input_rates,
    mesh_projections,
    modal_rates,
    packed_offsets,
    reduced_drivetrain_energy,
    reduced_drivetrain_outputs,
    unpack,
)
from .base import Kind, Output, Parameter, Port, State, Stage, kind_columns
from .ports import DRIVE_OUTPUTS, DRIVE_PORTS

PARAMETERS = (
    Parameter("modes", "1", "modes of the reduced model, the rigid rotation first"),
    Parameter("inputs", "1", "inputs of the reduced model"),
    Parameter("outputs", "1", "outputs of the reduced model"),
    Parameter("packed_size", "1", "length of the packed model in the data blob"),
    Parameter("output_rotor", "1", "output index of the rotor speed"),
    Parameter("output_wheel_left", "1", "output index of the left wheel speed"),
    Parameter("output_wheel_right", "1", "output index of the right wheel speed"),
    Parameter("output_gear_mesh", "1", "output index of the gear-mesh torque (gear side)"),
    Parameter("output_pinion", "1", "output index of the gear-mesh torque on the pinion side"),
    Parameter("output_coupling", "1", "output index of the coupling torque"),
    Parameter("speed_ratio", "1", "rotor speed over wheel speed in the rigid rotation"),
    Parameter("reflected_inertia", "kg m^2", "modal mass of the rigid rotation"),
    Parameter("wheel_radius", "m", "rolling radius of both wheels"),
)
STATES = (
    State("modal_displacement", "1", 1.0, "modal coordinates η (rigid rotation in rad)", count="modes"),
    State("modal_velocity", "1", 1.0, "modal velocities η̇ (rigid rotation in rad/s)", count="modes"),
)
PORTS = DRIVE_PORTS + (
    Port("mesh_projection", "1", "out", "modal sums of the mesh state: s_q·η [m], s_q·η̇ [m/s], "
         "w_g·η [rad], w_p·η̇, w_g·η̇ [rad/s]", count=5),
    Port("modal_rate", "1", "sum", "the part of (η̇, η̈) linear in the modal states: η̇ and "
         "−Λ η − D η̇", count="modal_rates"),
    Port("coupling_torque", "N m", "out", "torque in the hollow-shaft-wheelset coupling"),
    Port("drivetrain_output", "1", "out", "every output of the reduced model", count="outputs"),
    Port("elastic_energy", "J", "add", "strain energy of the drive train", optional=True),
)
P, L, _ = kind_columns(PARAMETERS, PORTS, uses_data=True)


@njit(cache=True)
def rigid_speed(t, y, dydt, s, p, l, x, d):
    """The rigid rotation's motor speed [rad/s] (what the relays see)."""
    for i in range(p.shape[0]):
        s[l[i, L.motor_speed_rigid]] = y[x[i] + int(p[i, P.modes])] * p[i, P.speed_ratio]


@njit(cache=True)
def _velocity_output(y, first, m, packed, o_cq, o_cv, index):
    """Output ``index`` of the reduced model that has no input or friction feedthrough (a
    speed): C_q η + C_v η̇, summed as :func:`reduced_drivetrain_output` sums it."""
    value = 0.0
    row_q = o_cq + index * m
    row_v = o_cv + index * m
    for j in range(m):
        value += packed[row_q + j] * y[first + j] + packed[row_v + j] * y[first + m + j]
    return value


@njit(cache=True)
def speeds(t, y, dydt, s, p, l, x, d):
    """Rotor and wheel speeds (they do not depend on the inputs: the speed rows have no
    feedthrough, which :func:`check_speed_rows` verifies when the instance is made)."""
    for i in range(p.shape[0]):
        m = int(p[i, P.modes])
        o = int(l[i, L.data])
        offsets = packed_offsets(m, int(p[i, P.inputs]), int(p[i, P.outputs]))
        o_cq = o + offsets[3]
        o_cv = o + offsets[4]
        rotor = _velocity_output(y, x[i], m, d, o_cq, o_cv, int(p[i, P.output_rotor]))
        left = _velocity_output(y, x[i], m, d, o_cq, o_cv, int(p[i, P.output_wheel_left]))
        right = _velocity_output(y, x[i], m, d, o_cq, o_cv, int(p[i, P.output_wheel_right]))
        s[l[i, L.motor_speed]] = rotor
        s[l[i, L.wheel_angular_speed]] = left
        s[l[i, L.wheel_angular_speed] + 1] = right
        s[l[i, L.wheel_speed]] = left * p[i, P.wheel_radius]
        s[l[i, L.wheel_speed] + 1] = right * p[i, P.wheel_radius]
        s[l[i, L.wheelset_angular_speed]] = 0.5 * (left + right)


def check_speed_rows(model, rows) -> None:
    """The speed outputs (rotor, wheels) must not depend on the inputs or on the tooth friction,
    as :func:`speeds` evaluates them from the modal states alone."""
    arrays = unpack(np.asarray(model, float))
    for row in rows:
        if (np.any(arrays["output_feedthrough"][row] != 0.0)
                or np.any(arrays["friction_feedthrough"][row] != 0.0)):
            raise ValueError(f"flexible_drive: output {row} (a speed) has an input or friction "
                             f"feedthrough; the speed stage evaluates it from the modal states only")


@njit(cache=True)
def _inputs(i, s, p, l, d):
    o = int(l[i, L.data]) + int(p[i, P.packed_size])
    inputs = d[o:o + int(p[i, P.inputs])]
    brake = 0.5 * s[l[i, L.brake_torque]] / p[i, P.wheel_radius]
    inputs[0] = s[l[i, L.motor_torque]]
    inputs[1] = s[l[i, L.contact_force]] + brake
    inputs[2] = s[l[i, L.contact_force] + 1] + brake
    return inputs


@njit(cache=True)
def projections(t, y, dydt, s, p, l, x, d):
    """The modal sums the mesh state needs (see :func:`mesh_projections`)."""
    for i in range(p.shape[0]):
        m = int(p[i, P.modes])
        o = int(l[i, L.data])
        packed = d[o:o + int(p[i, P.packed_size])]
        first = l[i, L.mesh_projection]
        mesh_projections(y[x[i]:x[i] + m], y[x[i] + m:x[i] + 2 * m], packed, s[first:first + 5])


@njit(cache=True)
def modal(t, y, dydt, s, p, l, x, d):
    """η̇ and −Λ η − D η̇ into the modal-rate sum: the linear part of the rates, a constant block
    of the Jacobian."""
    for i in range(p.shape[0]):
        m = int(p[i, P.modes])
        o = int(l[i, L.data])
        packed = d[o:o + int(p[i, P.packed_size])]
        first = l[i, L.modal_rate]
        work = o + int(p[i, P.packed_size]) + int(p[i, P.inputs]) + int(p[i, P.outputs])
        accelerations = d[work:work + m]
        modal_rates(y[x[i]:x[i] + m], y[x[i] + m:x[i] + 2 * m], packed, accelerations)
        for k in range(m):
            s[first + k] += y[x[i] + m + k]
            s[first + m + k] += accelerations[k]


@njit(cache=True)
def rates(t, y, dydt, s, p, l, x, d):
    """Modal rates: the linear part from the modal-rate sum, the motor torque's, the contact
    forces' and the mesh's terms; the drive's losses (modal damping and tooth friction)."""
    for i in range(p.shape[0]):
        m = int(p[i, P.modes])
        o = int(l[i, L.data])
        packed = d[o:o + int(p[i, P.packed_size])]
        inputs = _inputs(i, s, p, l, d)
        first = l[i, L.mesh_projection]
        linear = l[i, L.modal_rate]
        accelerations = dydt[x[i] + m:x[i] + 2 * m]
        s[l[i, L.gear_loss]] += input_rates(s[first:first + 5], y[x[i] + m:x[i] + 2 * m], inputs,
                                            packed, accelerations)
        for k in range(m):
            dydt[x[i] + k] = s[linear + k]
            accelerations[k] += s[linear + m + k]


@njit(cache=True)
def outputs(t, y, dydt, s, p, l, x, d):
    """Every output of the reduced model (pair torques and forces) and the drive's kinetic and
    strain energy, for the results."""
    for i in range(p.shape[0]):
        m = int(p[i, P.modes])
        o = int(l[i, L.data])
        size = int(p[i, P.packed_size])
        packed = d[o:o + size]
        inputs = _inputs(i, s, p, l, d)
        n_out = int(p[i, P.outputs])
        values = d[o + size + int(p[i, P.inputs]):o + size + int(p[i, P.inputs]) + n_out]
        reduced_drivetrain_outputs(y[x[i]:x[i] + m], y[x[i] + m:x[i] + 2 * m], inputs, packed, values)
        for k in range(n_out):
            s[l[i, L.drivetrain_output] + k] = values[k]
        s[l[i, L.gear_mesh_torque]] = values[int(p[i, P.output_gear_mesh])]
        s[l[i, L.reaction_moment]] -= values[int(p[i, P.output_gear_mesh])]
        s[l[i, L.pinion_torque]] = values[int(p[i, P.output_pinion])]
        coupling = int(p[i, P.output_coupling])
        s[l[i, L.coupling_torque]] = values[coupling] if coupling >= 0 else 0.0
        kinetic, elastic = reduced_drivetrain_energy(y[x[i]:x[i] + m], y[x[i] + m:x[i] + 2 * m], inputs, packed)
        s[l[i, L.kinetic_energy]] += kinetic
        s[l[i, L.elastic_energy]] += elastic


KIND = Kind(
    name="flexible_drive",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    uses_data=True,
    stages=(
        Stage("rigid_speed", rigid_speed, writes=("motor_speed_rigid",), rates=(),
              depends={"motor_speed_rigid": ("modal_velocity",)}),
        Stage("speeds", speeds, writes=("motor_speed", "wheel_speed", "wheel_angular_speed",
                                        "wheelset_angular_speed"),
              rates=(), depends={port: ("modal_velocity",) for port in (
                  "motor_speed", "wheel_speed", "wheel_angular_speed", "wheelset_angular_speed")},
              # sums over all modes, read by the circuit, the contacts and the brakes
              hubs={"motor_speed": 1.0, "wheel_speed": 1.0, "wheel_angular_speed": 1.0,
                    "wheelset_angular_speed": 1.0}, hubs_linear=True),
        Stage("projections", projections, writes=("mesh_projection",), rates=(),
              depends={"mesh_projection": ("modal_displacement", "modal_velocity")},
              hubs={"mesh_projection": (1e-6, 1e-4, 1.0, 1.0, 1.0)}, hubs_linear=True),
        Stage("modal", modal, writes=("modal_rate",), rates=(), linear=True),
        Stage("rates", rates, reads=("motor_torque", "contact_force", "brake_torque",
                                     "mesh_projection", "modal_rate"),
              writes=("gear_loss",),
              depends={"rate:modal_displacement": ("modal_rate",),
                       "rate:modal_velocity": ("motor_torque", "contact_force", "brake_torque",
                                               "mesh_projection", "modal_rate")}),
        Stage("outputs", outputs, reads=("motor_torque", "contact_force", "brake_torque"),
              writes=("drivetrain_output", "gear_mesh_torque", "pinion_torque", "coupling_torque",
                      "reaction_moment", "kinetic_energy", "elastic_energy"),
              role="output"),
    ),
    outputs=DRIVE_OUTPUTS + (
        Output("coupling_torque", "coupling_torque", "N m", "torque in the hollow-shaft-wheelset coupling"),
        Output("drivetrain_{entry}", "drivetrain_output", "{units}", "{long_name}"),
    ),
)
