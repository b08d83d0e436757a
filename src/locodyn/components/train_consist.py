"""Component kind ``train_consist``: a trailing train of vehicle groups on spring–damper couplers.

The train is split into n equal groups of its vehicles (each a mass m/n of length L/n), one behind
the other, the first on the locomotive's coupler. States per group k: the extension e_k of the
coupler at its front (to the locomotive for k = 1, else to group k − 1) and its speed v_k:

.. math::
    F_k = c_k e_k + d_k (v_{k-1} - v_k), \\qquad \\dot e_k = v_{k-1} - v_k,

    m_k \\dot v_k = F_k - F_{k+1} - R_k - G_k - C_k - B_k

with the Davis running resistance R_k, the gravity component G_k (a constant grade, or the mean
grade under the group on a route, :mod:`locodyn.mechanics.route_forces`), Röckl's curve
resistance C_k on a route and the brake force B_k of the group's air brake (``brake_force``, from
``train_brake``). The locomotive feels −F_1. With one group and no route it is the
``trailing_train`` kind's model (DESIGN §4.3).

Group k's front is at chainage route_start + x − L_loco − (k − 1) L/n − Σ_{j≤k} e_j, x the
locomotive's distance. Data blob on a route: scratch space for the lookup, the packed track, the
table of elevation integrals.
"""

import math

from numba import njit

from ..constants import STANDARD_GRAVITY
from ..mechanics.resistance import curve_resistance, grade_force, running_resistance
from ..mechanics.route_forces import WORKSPACE, body_on_route
from .base import Kind, Output, Parameter, Port, State, Stage, kind_columns

MAX_GROUPS = 50
GROUP_DIMS = (("group", tuple(range(1, MAX_GROUPS + 1))),)

PARAMETERS = (
    Parameter("groups", "1", "number of vehicle groups"),
    Parameter("mass", "kg", "mass of the whole train"),
    Parameter("length", "m", "length of the whole train"),
    Parameter("locomotive_length", "m", "length of the locomotive ahead of it"),
    Parameter("coefficient_a", "1", "Davis a of the train"),
    Parameter("coefficient_b", "s/m", "Davis b of the train"),
    Parameter("coefficient_c", "s^2/m^2", "Davis c of the train"),
    Parameter("grade", "1", "rise over run, positive uphill (without a route)"),
    Parameter("creep_speed", "m/s", "speed over which the resistances fade in from standstill"),
    Parameter("coupler_stiffness", "N/m", "stiffness of each coupler (draw gear)"),
    Parameter("coupler_damping", "N s/m", "damping of each coupler"),
    Parameter("route", "1", "1: grade and curvature from the packed track in the data blob", default=0.0),
    Parameter("route_start", "m", "chainage of the locomotive's front at distance 0", default=0.0),
    Parameter("packed_size", "1", "length of the packed track in the data blob", default=0.0),
    Parameter("curve_resistance", "1", "1: Röckl's curve resistance on a route", default=0.0),
    Parameter("elevation_reference", "m", "the train's mean elevation at distance 0", default=0.0),
)
STATES = (
    State("coupler_extension", "m", 1e-3, "extension of the coupler at each group's front",
          count="groups"),
    State("speed", "m/s", 1.0, "speed of each group", count="groups"),
)
PORTS = (
    Port("locomotive_speed", "m/s", "in", "speed of the locomotive"),
    Port("locomotive_distance", "m", "in", "distance travelled by the locomotive"),
    Port("brake_force", "N", "in", "retarding force of each group's brake", count="groups",
         optional=True),
    Port("coupler_force", "N", "out", "force of the locomotive's coupler (positive pulling)"),
    Port("speed", "m/s", "out", "speed of the first group"),
    Port("group_speed", "m/s", "out", "speed of each group", count="groups"),
    Port("group_coupler_force", "N", "out", "force of the coupler at each group's front",
         count="groups"),
    Port("locomotive_force", "N", "add", "into the locomotive's external force"),
    Port("resistance_work", "W", "add", "power against the running resistance", optional=True),
    Port("curve_work", "W", "add", "power against the curve resistance", optional=True),
    Port("coupler_damping_loss", "W", "add", "power dissipated in the coupler dampers", optional=True),
    Port("kinetic_energy", "J", "add", "kinetic energy of the train", optional=True),
    Port("potential_energy", "J", "add", "potential energy of the train", optional=True),
    Port("elastic_energy", "J", "add", "strain energy of the coupler springs", optional=True),
)
P, L, X = kind_columns(PARAMETERS, PORTS, uses_data=True, states=STATES)


@njit(cache=True)
def kinematics(t, y, dydt, s, p, l, x, d):
    """Each group's speed as a signal (for its brake)."""
    for i in range(p.shape[0]):
        n = int(p[i, P.groups])
        for k in range(n):
            s[l[i, L.group_speed] + k] = y[x[i] + n + k]
        s[l[i, L.speed]] = y[x[i] + n]


@njit(cache=True)
def forces(t, y, dydt, s, p, l, x, d):
    """Coupler forces, resistances, grade, brakes: every group's rates and energy terms."""
    for i in range(p.shape[0]):
        n = int(p[i, P.groups])
        mass = p[i, P.mass] / n
        length = p[i, P.length] / n
        stiffness = p[i, P.coupler_stiffness]
        damping = p[i, P.coupler_damping]
        route = p[i, P.route] != 0.0
        o = int(l[i, L.data])
        size = int(p[i, P.packed_size])
        front = p[i, P.route_start] + s[l[i, L.locomotive_distance]] - p[i, P.locomotive_length]
        distance = s[l[i, L.locomotive_distance]]
        shift = 0.0  # Σ_{j≤k} e_j: how far group k has fallen back behind its nominal place
        for k in range(n):
            shift += y[x[i] + k]
        behind = 0.0  # force of the coupler at the rear of the group being evaluated
        for k in range(n - 1, -1, -1):  # rear first: each group needs the coupler behind it
            ahead = s[l[i, L.locomotive_speed]] if k == 0 else y[x[i] + n + k - 1]
            extension = y[x[i] + k]
            speed = y[x[i] + n + k]
            relative = ahead - speed
            coupler = stiffness * extension + damping * relative
            s[l[i, L.group_coupler_force] + k] = coupler
            resistance = running_resistance(mass, speed, p[i, P.coefficient_a], p[i, P.coefficient_b],
                                            p[i, P.coefficient_c], p[i, P.creep_speed])
            brake = s[l[i, L.brake_force] + k]
            dydt[x[i] + k] = relative
            s[l[i, L.resistance_work]] += resistance * speed
            s[l[i, L.coupler_damping_loss]] += damping * relative * relative
            s[l[i, L.kinetic_energy]] += 0.5 * mass * speed * speed
            s[l[i, L.elastic_energy]] += 0.5 * stiffness * extension * extension
            if route:
                group_front = front - k * length - shift
                grade, curvature, elevation = body_on_route(
                    d[o + WORKSPACE:o + WORKSPACE + size],
                    d[o + WORKSPACE + size:o + WORKSPACE + size + int(d[o + WORKSPACE + 1]) + 1],
                    group_front, length, d[o:o + WORKSPACE])
                gravity = mass * STANDARD_GRAVITY * grade
                curving = 0.0
                if p[i, P.curve_resistance] != 0.0:
                    curving = curve_resistance(mass, curvature, speed, p[i, P.creep_speed])
                s[l[i, L.curve_work]] += curving * speed
                s[l[i, L.potential_energy]] += STANDARD_GRAVITY * mass * elevation
                dydt[x[i] + n + k] = (coupler - behind - resistance - gravity - curving - brake) / mass
            else:
                grade = p[i, P.grade]
                slope = grade / math.sqrt(1.0 + grade * grade)
                s[l[i, L.potential_energy]] += STANDARD_GRAVITY * slope * mass * (distance - shift)
                dydt[x[i] + n + k] = (coupler - behind - resistance - grade_force(mass, grade)
                                      - brake) / mass
            behind = coupler
            shift -= extension
        s[l[i, L.coupler_force]] = behind
        s[l[i, L.locomotive_force]] -= behind
        if route:
            s[l[i, L.potential_energy]] -= STANDARD_GRAVITY * p[i, P.mass] * p[i, P.elevation_reference]


KIND = Kind(
    name="train_consist",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    uses_data=True,
    stages=(
        Stage("kinematics", kinematics, rates=(), writes=("group_speed", "speed"),
              depends={"group_speed": ("speed",), "speed": ("speed",)}),
        Stage("forces", forces, reads=("locomotive_speed", "locomotive_distance", "brake_force"),
              writes=("coupler_force", "group_coupler_force", "locomotive_force", "resistance_work",
                      "curve_work", "coupler_damping_loss", "kinetic_energy", "potential_energy",
                      "elastic_energy")),
    ),
    outputs=(
        Output("coupler_force", "coupler_force", "N",
               "coupler force between locomotive and train (positive pulling)"),
        Output("train_speed", "speed", "m/s", "speed of the trailing train (its first group)"),
        Output("group_speed", "group_speed", "m/s", "speed of each vehicle group", GROUP_DIMS),
        Output("group_coupler_force", "group_coupler_force", "N",
               "force of the coupler at each group's front (positive pulling)", GROUP_DIMS),
    ),
)
