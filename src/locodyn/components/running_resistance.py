"""Component kind ``running_resistance``: Davis running resistance and the grade on a body.

R = m g (a + b|v| + c v²) tanh(v / v_c) opposes the motion, and the grade's gravity component
m g sin(atan i) pulls back uphill (:mod:`locodyn.mechanics.resistance`). Both act on the body's
external force; their work and the potential energy m g sin(atan i) x are energy terms.

On a route (``route`` = 1) the grade and the curvature come from the packed track in the data
blob instead (:mod:`locodyn.mechanics.route_forces`): the mean grade under the body's length,
whose front is at chainage route_start + x, and Röckl's curve resistance at its centre
(``curve_resistance`` = 1); the potential energy counts from the mean elevation at distance 0.
Data blob: scratch space for the track lookup, the packed track, the
table of elevation integrals.
"""

import math

from numba import njit

from ..constants import STANDARD_GRAVITY
from ..mechanics.resistance import curve_resistance, grade_force, running_resistance
from ..mechanics.route_forces import WORKSPACE, body_on_route
from .base import Kind, Parameter, Port, Stage, kind_columns

PARAMETERS = (
    Parameter("mass", "kg", "mass the resistance acts on"),
    Parameter("coefficient_a", "1", "Davis a: constant term per unit weight"),
    Parameter("coefficient_b", "s/m", "Davis b: linear term per unit weight"),
    Parameter("coefficient_c", "s^2/m^2", "Davis c: quadratic term per unit weight"),
    Parameter("grade", "1", "rise over run, positive uphill"),
    Parameter("creep_speed", "m/s", "speed over which the resistance fades in from standstill"),
    Parameter("route", "1", "1: grade and curvature from the packed track in the data blob", default=0.0),
    Parameter("route_start", "m", "chainage of the body's front at distance 0", default=0.0),
    Parameter("length", "m", "length of the body over which its mass is spread", default=1.0),
    Parameter("packed_size", "1", "length of the packed track in the data blob", default=0.0),
    Parameter("curve_resistance", "1", "1: Röckl's curve resistance on a route", default=0.0),
    Parameter("elevation_reference", "m", "mean elevation at distance 0 (potential energy zero)",
              default=0.0),
)
PORTS = (
    Port("speed", "m/s", "in", "speed of the body"),
    Port("distance", "m", "in", "distance travelled by the body"),
    Port("force", "N", "add", "into the body's external force"),
    Port("work", "W", "add", "power against the running resistance", optional=True),
    Port("potential_energy", "J", "add", "potential energy on the grade", optional=True),
    Port("curve_work", "W", "add", "power against the curve resistance", optional=True),
)
P, L, _ = kind_columns(PARAMETERS, PORTS, uses_data=True)


@njit(cache=True)
def forces(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        speed = s[l[i, L.speed]]
        mass = p[i, P.mass]
        resistance = running_resistance(mass, speed, p[i, P.coefficient_a], p[i, P.coefficient_b],
                                        p[i, P.coefficient_c], p[i, P.creep_speed])
        if p[i, P.route] != 0.0:
            o = int(l[i, L.data])
            size = int(p[i, P.packed_size])
            packed = d[o + WORKSPACE:o + WORKSPACE + size]
            integrals = d[o + WORKSPACE + size:o + WORKSPACE + size + int(packed[1]) + 1]
            front = p[i, P.route_start] + s[l[i, L.distance]]
            grade, curvature, elevation = body_on_route(packed, integrals, front, p[i, P.length],
                                                        d[o:o + WORKSPACE])
            curving = 0.0
            if p[i, P.curve_resistance] != 0.0:
                curving = curve_resistance(mass, curvature, speed, p[i, P.creep_speed])
            s[l[i, L.force]] -= resistance + mass * STANDARD_GRAVITY * grade + curving
            s[l[i, L.work]] += resistance * speed
            s[l[i, L.curve_work]] += curving * speed
            s[l[i, L.potential_energy]] += STANDARD_GRAVITY * mass * (elevation - p[i, P.elevation_reference])
            continue
        grade = p[i, P.grade]
        s[l[i, L.force]] -= resistance + grade_force(p[i, P.mass], grade)
        s[l[i, L.work]] += resistance * speed
        slope = grade / math.sqrt(1.0 + grade * grade)
        s[l[i, L.potential_energy]] += STANDARD_GRAVITY * slope * p[i, P.mass] * s[l[i, L.distance]]


KIND = Kind(
    name="running_resistance",
    description=__doc__,
    parameters=PARAMETERS,
    ports=PORTS,
    uses_data=True,
    stages=(Stage("forces", forces, reads=("speed", "distance"),
                  writes=("force", "work", "potential_energy", "curve_work")),),
)
