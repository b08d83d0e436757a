"""Gravity and curving of a body of some length on a route, from the compiled track lookup.

A body (the locomotive, or one group of a train's vehicles) of length L whose front is at chainage
s_f spans [s_f − L, s_f]. With its mass spread evenly over that length, the gravity component
along the track is the mean grade under it, and its potential energy that of its mean elevation:

.. math:: F_g = m g \\frac{z(s_f) - z(s_f - L)}{L}, \\qquad
          E_p = m g \\frac{Z(s_f) - Z(s_f - L)}{L}, \\quad Z(s) = \\int z \\, ds

with z the track's elevation over the chainage (:func:`locodyn.track.track_at`, continuous and
piecewise linear), so dE_p/dt = F_g ds_f/dt exactly and the force changes continuously as a body
passes a change of grade. The chainage is the plan length (the track library's convention), so
the force per unit of it is m g dz/ds: the grade itself, not its sine. The curvature is taken at
the body's centre for the curve resistance.
"""

import numpy as np
from numba import njit

from ..track.lookup import (CURVATURE, ELEVATION, LAYOUT_VERSION, N_TRACK_OUTPUTS, SEGMENT_COLUMNS,
                            track_at)

WORKSPACE = N_TRACK_OUTPUTS
"""Floats of scratch space :func:`body_on_route` needs for the track lookup."""


def elevation_integrals(packed: np.ndarray) -> np.ndarray:
    """Z at every breakpoint of a packed track (Z = 0 at the first): the table
    :func:`elevation_integral` needs, n + 1 values for n segments."""
    if packed[0] != LAYOUT_VERSION:
        raise ValueError(f"packed track of layout {packed[0]}: this module reads layout {LAYOUT_VERSION}")
    n = int(packed[1])
    breaks = packed[int(packed[9]):int(packed[9]) + n + 1]
    rows = packed[int(packed[10]):int(packed[10]) + SEGMENT_COLUMNS * n].reshape(n, SEGMENT_COLUMNS)
    lengths = np.diff(breaks)
    integrals = np.zeros(n + 1)
    integrals[1:] = np.cumsum(rows[:, 6] * lengths + 0.5 * rows[:, 4] * lengths ** 2)
    return integrals


@njit(cache=True)
def elevation_integral(packed, integrals, s):
    """Z(s) = ∫ z ds [m²] from the track's start to chainage s [m] (linear extrapolation of z
    beyond the ends, as :func:`locodyn.track.track_at` continues the elevation)."""
    n = int(packed[1])
    o_breaks = int(packed[9])
    lo = 0
    hi = n
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if packed[o_breaks + mid] <= s:
            lo = mid
        else:
            hi = mid
    row = int(packed[10]) + SEGMENT_COLUMNS * lo
    u = s - packed[o_breaks + lo]
    return integrals[lo] + packed[row + 6] * u + 0.5 * packed[row + 4] * u * u


@njit(cache=True)
def body_on_route(packed, integrals, front, length, work):
    """(mean grade [1], curvature at the centre [1/m], mean elevation [m]) of a body of length [m]
    whose front is at chainage front [m]; work: N_TRACK_OUTPUTS floats of scratch space."""
    rear = front - length
    track_at(packed, front, work)
    elevation_front = work[ELEVATION]
    track_at(packed, rear, work)
    grade = (elevation_front - work[ELEVATION]) / length
    track_at(packed, front - 0.5 * length, work)
    curvature = work[CURVATURE]
    mean_elevation = (elevation_integral(packed, integrals, front)
                      - elevation_integral(packed, integrals, rear)) / length
    return grade, curvature, mean_elevation

