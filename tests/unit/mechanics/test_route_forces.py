"""A body of some length on a route (mechanics/route_forces.py), against independent quadrature.

The track's elevation z(s) is piecewise linear (locodyn.track.track_at); its integral Z is
checked against scipy's adaptive quadrature of z from the track lookup, the mean grade of a body
straddling a change of grade against its hand value, and dE/ds of the mean elevation against
the mean grade (the consistency that makes the energy balance close). Exact piecewise formulas,
so rel 1e-10 against quadrature (its own tolerance), 1e-12 against hand values.
"""

import numpy as np
import pytest
from scipy.integrate import quad

from locodyn import track
from locodyn.mechanics.route_forces import WORKSPACE, body_on_route, elevation_integral, elevation_integrals


@pytest.fixture(scope="module")
def line():
    alignment = track.Alignment([
        track.straight(1000.0, 0.006),
        *track.curve(800.0, "left", 0.08, arc_length=300.0, entry_transition=100.0,
                     exit_transition=100.0, grade=-0.004),
        track.straight(500.0, 0.0),
    ], start=200.0)
    packed = track.pack_track(alignment)
    return alignment, packed, elevation_integrals(packed)


def test_elevation_integral_against_quadrature(line):
    alignment, packed, integrals = line
    out = np.zeros(WORKSPACE)

    def z(s):
        track.track_at(packed, s, out)
        return out[track.lookup.ELEVATION]

    for s in (450.0, 1200.0, 1650.0, 2150.0, 2400.0):
        expected, _ = quad(z, alignment.start, s, points=[1200.0, 1300.0, 1600.0, 1700.0], limit=200,
                           epsabs=1e-10, epsrel=1e-12)
        assert elevation_integral(packed, integrals, s) == pytest.approx(expected, rel=1e-10)


def test_mean_grade_straddling_a_change_of_grade_by_hand(line):
    """A 100 m body with 30 m on the −4 ‰ curve and 70 m on the +6 ‰ straight:
    (70 × 0.006 − 30 × 0.004)/100 = 0.003."""
    _, packed, integrals = line
    grade, curvature, _ = body_on_route(packed, integrals, 1230.0, 100.0, np.zeros(WORKSPACE))
    assert grade == pytest.approx(0.003, rel=1e-12)
    assert curvature == 0.0  # the centre, at 1180 m, is on the straight


def test_curvature_at_the_centre(line):
    _, packed, integrals = line
    _, curvature, _ = body_on_route(packed, integrals, 1460.0, 20.0, np.zeros(WORKSPACE))
    assert curvature == pytest.approx(1.0 / 800.0, rel=1e-12)  # centre at 1450 m, in the arc


def test_mean_elevation_changes_at_the_mean_grade(line):
    """d(mean elevation)/ds_front = mean grade, by a central difference of step 1e-3 m (the
    functions are piecewise quadratic: the difference is exact up to rounding, ~1e-9)."""
    _, packed, integrals = line
    work = np.zeros(WORKSPACE)
    for front in (650.0, 1240.0, 1555.0, 2050.0, 2600.0):  # no joint at front or rear; the last beyond the end
        grade, _, _ = body_on_route(packed, integrals, front, 300.0, work)
        up = body_on_route(packed, integrals, front + 1e-3, 300.0, work)[2]
        down = body_on_route(packed, integrals, front - 1e-3, 300.0, work)[2]
        assert (up - down) / 2e-3 == pytest.approx(grade, abs=1e-9)


def test_a_packed_layout_it_does_not_know_is_refused(line):
    _, packed, _ = line
    bad = packed.copy()
    bad[0] = 99.0
    with pytest.raises(ValueError, match="layout"):
        elevation_integrals(bad)
