"""Component kind ``route_status``: where the locomotive is on its route, for the results.

At the locomotive's front (chainage route_start + distance): the chainage and the speed limit;
at its centre the grade and the curvature from the packed track (:func:`locodyn.track.track_at`).
Data blob: the speed-limit table (count, starts [m], limits [m/s]), scratch space for the track
lookup, the packed track.
"""

import numpy as np
from numba import njit

from ..mechanics.route_forces import WORKSPACE
from ..track.lookup import CURVATURE, GRADE, track_at
from .base import Kind, Output, Parameter, Port, Stage, kind_columns

PARAMETERS = (
    Parameter("route_start", "m", "chainage of the locomotive's front at distance 0"),
    Parameter("locomotive_length", "m", "length of the locomotive"),
    Parameter("packed_size", "1", "length of the packed track in the data blob"),
)
PORTS = (
    Port("distance", "m", "in", "distance travelled by the locomotive"),
    Port("position", "m", "out", "chainage of the locomotive's front"),
    Port("speed_limit", "m/s", "out", "speed limit at the locomotive's front"),
    Port("grade", "1", "out", "grade at the locomotive's centre"),
    Port("curvature", "1/m", "out", "curvature at the locomotive's centre"),
)
P, L, _ = kind_columns(PARAMETERS, PORTS, uses_data=True)


@njit(cache=True)
def status(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        front = p[i, P.route_start] + s[l[i, L.distance]]
        s[l[i, L.position]] = front
        o = int(l[i, L.data])
        count = int(d[o])
        limit = d[o + 1 + count]
        for k in range(count):
            if d[o + 1 + k] <= front:
                limit = d[o + 1 + count + k]
        s[l[i, L.speed_limit]] = limit
        first = o + 1 + 2 * count
        work = d[first:first + WORKSPACE]
        packed = d[first + WORKSPACE:first + WORKSPACE + int(p[i, P.packed_size])]
        track_at(packed, front - 0.5 * p[i, P.locomotive_length], work)
        s[l[i, L.grade]] = work[GRADE]
        s[l[i, L.curvature]] = work[CURVATURE]


KIND = Kind(
    name="route_status",
    description=__doc__,
    parameters=PARAMETERS,
    ports=PORTS,
    uses_data=True,
    stages=(Stage("status", status, reads=("distance",),
                  writes=("position", "speed_limit", "grade", "curvature"), role="output"),),
    outputs=(
        Output("route_position", "position", "m", "chainage of the locomotive's front on the route"),
        Output("speed_limit", "speed_limit", "m/s", "speed limit at the locomotive's front"),
        Output("route_grade", "grade", "1", "grade at the locomotive's centre (rise over run)"),
        Output("route_curvature", "curvature", "1/m",
               "track curvature at the locomotive's centre (positive to the left)"),
    ),
)


def route_data(limit_starts, limits, packed):
    """The data blob: the limit table, scratch space, the packed track."""
    return np.concatenate([[float(len(limits))], np.asarray(limit_starts, float),
                           np.asarray(limits, float), np.zeros(WORKSPACE), packed])
