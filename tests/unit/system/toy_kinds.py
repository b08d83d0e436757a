"""Small component kinds for testing the assembler: point masses, linear springs, a cubic damper.

Equations (1-D): m ẍ = Σ F; spring F_a = −k (x_a − x_b) − c (v_a − v_b), F_b = −F_a (linear, so
declared ``linear``); damper F_a = −c3 (v_a − v_b)³, F_b = −F_a (nonlinear).
"""

import numpy as np
from numba import njit

from locodyn.components.base import Kind, Output, Parameter, Port, State, Stage, kind_columns

MASS_PARAMETERS = (Parameter("mass", "kg", "mass"),)
MASS_STATES = (State("position", "m", 1.0, "position"), State("velocity", "m/s", 1.0, "velocity"))
MASS_PORTS = (
    Port("position", "m", "out", "position"),
    Port("velocity", "m/s", "out", "velocity"),
    Port("force", "N", "sum", "forces on the mass"),
)
MP, ML, MX = kind_columns(MASS_PARAMETERS, MASS_PORTS, states=MASS_STATES)


@njit(cache=True)
def mass_kinematics(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        s[l[i, ML.position]] = y[x[i] + MX.position]
        s[l[i, ML.velocity]] = y[x[i] + MX.velocity]


@njit(cache=True)
def mass_rates(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        dydt[x[i] + MX.position] = y[x[i] + MX.velocity]
        dydt[x[i] + MX.velocity] = s[l[i, ML.force]] / p[i, MP.mass]


POINT_MASS = Kind(
    name="toy_point_mass", description="a point mass on a line", parameters=MASS_PARAMETERS,
    states=MASS_STATES, ports=MASS_PORTS,
    stages=(Stage("kinematics", mass_kinematics, writes=("position", "velocity")),
            Stage("rates", mass_rates, reads=("force",))),
    outputs=(Output("position", "position", "m", "position"),),
)

PAIR_PORTS = (
    Port("position_a", "m", "in", "position of body a"),
    Port("velocity_a", "m/s", "in", "velocity of body a"),
    Port("position_b", "m", "in", "position of body b"),
    Port("velocity_b", "m/s", "in", "velocity of body b"),
    Port("force_a", "N", "add", "force on body a"),
    Port("force_b", "N", "add", "force on body b"),
)
SPRING_PARAMETERS = (Parameter("stiffness", "N/m", "k"), Parameter("damping", "N s/m", "c"))
SP, SL, _ = kind_columns(SPRING_PARAMETERS, PAIR_PORTS)


@njit(cache=True)
def spring_forces(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        f = (-p[i, SP.stiffness] * (s[l[i, SL.position_a]] - s[l[i, SL.position_b]])
             - p[i, SP.damping] * (s[l[i, SL.velocity_a]] - s[l[i, SL.velocity_b]]))
        s[l[i, SL.force_a]] += f
        s[l[i, SL.force_b]] -= f


PAIR_READS = ("position_a", "velocity_a", "position_b", "velocity_b")
LINEAR_SPRING = Kind(
    name="toy_linear_spring", description="a linear spring-damper", parameters=SPRING_PARAMETERS,
    ports=PAIR_PORTS, stages=(Stage("forces", spring_forces, reads=PAIR_READS,
                                    writes=("force_a", "force_b"), linear=True),),
)

DAMPER_PARAMETERS = (Parameter("coefficient", "N s^3/m^3", "c3"),)
DP, DL, _ = kind_columns(DAMPER_PARAMETERS, PAIR_PORTS)


@njit(cache=True)
def damper_forces(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        dv = s[l[i, DL.velocity_a]] - s[l[i, DL.velocity_b]]
        f = -p[i, DP.coefficient] * dv * dv * dv
        s[l[i, DL.force_a]] += f
        s[l[i, DL.force_b]] -= f


CUBIC_DAMPER = Kind(
    name="toy_cubic_damper", description="a cubic damper", parameters=DAMPER_PARAMETERS,
    ports=PAIR_PORTS, stages=(Stage("forces", damper_forces, reads=PAIR_READS,
                                    writes=("force_a", "force_b")),),
)


def connect_pair(builder, element, a, b):
    builder.connect(element, "position_a", (a, "position"))
    builder.connect(element, "velocity_a", (a, "velocity"))
    builder.connect(element, "position_b", (b, "position"))
    builder.connect(element, "velocity_b", (b, "velocity"))
    builder.connect(element, "force_a", (a, "force"))
    builder.connect(element, "force_b", (b, "force"))


# A rotor of ``modes`` modal coordinates whose speed (a weighted sum over all of them) drives a
# shared line that feeds a torque back to every rotor: without hubs every rate depends on every
# state of both rotors; with the speed and the line's torque as hubs, each rate on its own states.
ROTOR_PARAMETERS = (Parameter("damping", "1/s", "decay rate of the first mode"),
                    Parameter("modes", "1", "number of modal coordinates"))
ROTOR_STATES = (State("coordinate", "1", 1.0, "modal coordinate", count="modes"),)
ROTOR_PORTS = (
    Port("speed", "rad/s", "out", "Σ_k w_k q_k, w_k = 1/(k + 1)"),
    Port("torque", "N m", "in", "torque from the line"),
)
RP, RL, _ = kind_columns(ROTOR_PARAMETERS, ROTOR_PORTS)


@njit(cache=True)
def rotor_speed(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        total = 0.0
        for k in range(int(p[i, RP.modes])):
            total += y[x[i] + k] / (k + 1.0)
        s[l[i, RL.speed]] = total


@njit(cache=True)
def rotor_rates(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        for k in range(int(p[i, RP.modes])):
            q = y[x[i] + k]
            dydt[x[i] + k] = -p[i, RP.damping] * (k + 1.0) * q - 0.1 * q * q * q + s[l[i, RL.torque]] / (k + 1.0)


def rotor_kind(hubs: bool) -> Kind:
    """The rotor, its speed a linear hub or a plain signal."""
    return Kind(
        name="toy_rotor" + ("_hub" if hubs else ""), description="modal coordinates summed into a speed",
        parameters=ROTOR_PARAMETERS, states=ROTOR_STATES, ports=ROTOR_PORTS,
        stages=(Stage("speed", rotor_speed, writes=("speed",), rates=(),
                      hubs={"speed": 1.0} if hubs else {}, hubs_linear=hubs),
                Stage("rates", rotor_rates, reads=("torque",),
                      depends={"rate:coordinate": ("torque", "coordinate")})),
    )


LINE_PORTS = (
    Port("speed_a", "rad/s", "in", "speed of rotor a"),
    Port("speed_b", "rad/s", "in", "speed of rotor b"),
    Port("torque", "N m", "out", "tanh(speed_a + speed_b) − speed_a speed_b"),
)
LP, LL, _ = kind_columns((), LINE_PORTS)


@njit(cache=True)
def line_torque(t, y, dydt, s, p, l, x, d):
    for i in range(l.shape[0]):
        a = s[l[i, LL.speed_a]]
        b = s[l[i, LL.speed_b]]
        s[l[i, LL.torque]] = np.tanh(a + b) - a * b


def line_kind(hubs: bool) -> Kind:
    """The line, its torque (computed from the rotors' speeds) a nonlinear hub or a signal."""
    return Kind(
        name="toy_line" + ("_hub" if hubs else ""), description="a nonlinear coupling of two speeds",
        parameters=(), ports=LINE_PORTS,
        stages=(Stage("torque", line_torque, reads=("speed_a", "speed_b"), writes=("torque",),
                      hubs={"torque": 1.0} if hubs else {}),),
    )
