"""Component kind ``wheelset_rotation``: an unpowered wheelset turning under its contact forces.

J dω/dt = −r (F_left + F_right) − T_b: the longitudinal creep forces, forward positive on the
wheel, act at the rolling radius; T_b is a friction brake's torque. A powered wheelset's rotation
belongs to its drive (``rigid_drive``, ``flexible_drive``), because the gear couples it
algebraically to the rotor.
"""

from numba import njit

from ..constants import SIDES
from .base import Kind, Output, Parameter, Port, State, Stage, kind_columns

PARAMETERS = (
    Parameter("inertia", "kg m^2", "polar inertia of the wheelset"),
    Parameter("wheel_radius", "m", "rolling radius of both wheels"),
)
STATES = (State("angular_speed", "rad/s", 1.0, "wheelset angular speed"),)
PORTS = (
    Port("contact_force", "N", "in", "longitudinal contact force on each wheel (forward positive)", count=2),
    Port("brake_torque", "N m", "in", "friction brake torque, opposing the rotation when positive",
         optional=True),
    Port("wheel_speed", "m/s", "out", "circumferential speed ω r of each wheel", count=2),
    Port("wheel_angular_speed", "rad/s", "out", "angular speed of each wheel", count=2),
    Port("wheelset_angular_speed", "rad/s", "out", "wheelset angular speed"),
    Port("kinetic_energy", "J", "add", "rotational kinetic energy", optional=True),
)
P, L, _ = kind_columns(PARAMETERS, PORTS)


@njit(cache=True)
def speeds(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        omega = y[x[i]]
        for side in range(2):
            s[l[i, L.wheel_angular_speed] + side] = omega
            s[l[i, L.wheel_speed] + side] = omega * p[i, P.wheel_radius]
        s[l[i, L.wheelset_angular_speed]] = omega
        s[l[i, L.kinetic_energy]] += 0.5 * p[i, P.inertia] * omega * omega


@njit(cache=True)
def rates(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        load = (s[l[i, L.contact_force]] + s[l[i, L.contact_force] + 1]) * p[i, P.wheel_radius]
        load += s[l[i, L.brake_torque]]
        dydt[x[i]] = -load / p[i, P.inertia]


KIND = Kind(
    name="wheelset_rotation",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    stages=(
        Stage("speeds", speeds, rates=(), writes=("wheel_speed", "wheel_angular_speed", "wheelset_angular_speed",
                                        "kinetic_energy")),
        Stage("rates", rates, reads=("contact_force", "brake_torque")),
    ),
    outputs=(
        Output("wheelset_angular_speed", "wheelset_angular_speed", "rad/s",
               "wheelset angular speed (mean of its wheels)"),
        Output("wheel_angular_speed", "wheel_angular_speed", "rad/s", "wheel angular speed",
               (("side", SIDES),)),
    ),
)
