"""Component kind ``rigid_drive``: a wheelset driven by its motor through a rigid, lossy gear.

The rotor and the wheelset turn together (ω_m = i ω), so the gear's efficiency and the reflected
rotor inertia couple them algebraically and the kind owns the wheelset's rotation: one state, the
wheelset angular speed ω (:mod:`locodyn.drivetrain.rigid`; DESIGN §4.2). Loads: the motor torque,
the longitudinal contact forces of both wheels at the wheel radius and a friction brake's torque
on the wheelset.
"""

from numba import njit

from ..drivetrain.rigid import gear_loss_power, gear_side_torque, rigid_drive_acceleration
from .base import Kind, Parameter, State, Stage, kind_columns
from .ports import DRIVE_OUTPUTS, DRIVE_PORTS

PARAMETERS = (
    Parameter("gear_ratio", "1", "rotor speed over wheelset speed, z_gear / z_pinion"),
    Parameter("gear_efficiency", "1", "gear efficiency in the direction power flows"),
    Parameter("rotor_inertia", "kg m^2", "rotor inertia with the pinion"),
    Parameter("wheelset_inertia", "kg m^2", "wheelset polar inertia with gear and coupling"),
    Parameter("wheel_radius", "m", "rolling radius of both wheels"),
)
STATES = (State("angular_speed", "rad/s", 1.0, "wheelset angular speed"),)
PORTS = DRIVE_PORTS
P, L, _ = kind_columns(PARAMETERS, PORTS)


@njit(cache=True)
def speeds(t, y, dydt, s, p, l, x, d):
    """Rotor and wheel speeds from the wheelset's; its rotating parts' kinetic energy."""
    for i in range(p.shape[0]):
        omega = y[x[i]]
        ratio = p[i, P.gear_ratio]
        s[l[i, L.motor_speed]] = ratio * omega
        s[l[i, L.motor_speed_rigid]] = ratio * omega
        for side in range(2):
            s[l[i, L.wheel_angular_speed] + side] = omega
            s[l[i, L.wheel_speed] + side] = omega * p[i, P.wheel_radius]
        s[l[i, L.wheelset_angular_speed]] = omega
        inertia = p[i, P.wheelset_inertia] + p[i, P.rotor_inertia] * ratio ** 2
        s[l[i, L.kinetic_energy]] += 0.5 * inertia * omega ** 2


@njit(cache=True)
def rates(t, y, dydt, s, p, l, x, d):
    """dω/dt [rad/s²] from the motor torque and the contact forces; gear torques and loss."""
    for i in range(p.shape[0]):
        ratio = p[i, P.gear_ratio]
        efficiency = p[i, P.gear_efficiency]
        load = (s[l[i, L.contact_force]] + s[l[i, L.contact_force] + 1]) * p[i, P.wheel_radius]
        load += s[l[i, L.brake_torque]]
        acceleration, pinion = rigid_drive_acceleration(
            s[l[i, L.motor_torque]], load, ratio, efficiency, p[i, P.rotor_inertia],
            p[i, P.wheelset_inertia],
        )
        dydt[x[i]] = acceleration
        s[l[i, L.pinion_torque]] = pinion
        gear = gear_side_torque(pinion, ratio, efficiency)
        s[l[i, L.gear_mesh_torque]] = gear
        s[l[i, L.reaction_moment]] -= gear
        s[l[i, L.gear_loss]] += gear_loss_power(pinion, s[l[i, L.motor_speed]], efficiency)


KIND = Kind(
    name="rigid_drive",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    stages=(
        Stage("speeds", speeds, rates=(), writes=("motor_speed", "motor_speed_rigid", "wheel_speed",
                                        "wheel_angular_speed", "wheelset_angular_speed",
                                        "kinetic_energy")),
        Stage("rates", rates, reads=("motor_torque", "contact_force", "motor_speed", "brake_torque"),
              writes=("pinion_torque", "gear_mesh_torque", "gear_loss", "reaction_moment")),
    ),
    outputs=DRIVE_OUTPUTS,
)
