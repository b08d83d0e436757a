"""Quasi-static curving of the 3-D EU07 (its own file: the locomotive's held-speed system is
compiled once for it, in parallel with the other analyses).

Newton's second law for the whole vehicle in the track plane (reference vehicle.md §4): in a
steady curve the wheels' lateral forces carry the vehicle's mass times the uncompensated
acceleration, ΣΣY = M a_q, a_q = V²/R cos φ − g sin φ.
"""

from pathlib import Path

import numpy as np
import pytest

from locodyn.analysis.curving import curving

SCENARIO = Path(__file__).parents[2] / "benchmarks" / "eu07-3d-straight.toml"


@pytest.fixture(scope="module")
def grid():
    return curving(SCENARIO, [600.0, 1200.0], [25.0, 33.0], [0.1])


def test_every_point_of_the_grid_has_a_steady_state(grid):
    """R 600 and 1200 m, 90 and 120 km/h, 100 mm cant: all within what the EU07 runs in
    service (125 km/h, curves of 600 m at 100 mm cant and more), so each has a steady state."""
    assert grid.steady_state_found.values.all(), grid.attrs["no_steady_state"]
    assert np.isfinite(grid.wheel_lateral_force.values).all()


def test_the_lateral_forces_carry_mass_times_uncompensated_acceleration(grid):
    """ΣΣY against M a_q at each point. What the balance leaves out: the lateral component of
    the held-speed force along the curved path and the creep forces' tilt with the contact
    angles, both a small share of the forces themselves: 1 % of M a_q (a_q from −0.13 to
    1.16 m/s² on this grid: 0.5 to 4 % of the weight), as for Manchester vehicle 1. The EU07's 80 t: the grid's total_mass."""
    assert grid.attrs["total_mass"] == pytest.approx(80e3, rel=0.1)
    np.testing.assert_allclose(grid.lateral_force_sum.values, grid.lateral_force_balance.values, rtol=0.01)


def test_the_leading_outer_wheel_carries_the_largest_guiding_force(grid):
    """In a left curve at a cant deficiency (600 m, 120 km/h, 178 mm) the leading wheelset of
    each bogie runs with its flange side towards the outer (right) rail at an angle of attack
    that steers it outwards, and the leading wheelset's outer wheel has the vehicle's largest
    Y/Q (the classical result for a two-axle bogie in a curve, e.g. Wickens, Fundamentals of
    Rail Vehicle Dynamics, ch. 6); the trailing wheelsets run nearly radial."""
    point = grid.sel(radius=600.0, speed=33.0, cant=0.1)
    quotient = point.derailment_quotient.transpose("wheelset", "side").values
    assert list(point.side.values) == ["left", "right"]
    assert np.unravel_index(np.argmax(quotient), quotient.shape) == (0, 1)
    attack = np.abs(point.angle_of_attack.values)
    assert attack[0] > 3 * attack[1] and attack[2] > 3 * attack[3]
