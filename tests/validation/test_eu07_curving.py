"""Quasi-static curving and steady states of the 3-D EU07 with a 400 t trailing train, speed
held (its own file: the system is compiled for it, in parallel with the other analyses).

Newton's second law for the locomotive in the track plane (reference vehicle.md §4): in a
steady curve its wheels' lateral forces carry its mass times the uncompensated acceleration,
ΣΣY = M a_q, a_q = V²/R cos φ − g sin φ (the train's lateral forces act on its own wheels).
"""

from pathlib import Path

import numpy as np
import pytest

from locodyn.analysis.curving import curving

SCENARIO = Path(__file__).parents[1] / "data" / "eu07-3d-train-straight.toml"


@pytest.fixture(scope="module")
def grid():
    return curving(SCENARIO, [600.0, 1200.0], [28.0, 33.0], [0.1])


def test_every_point_of_the_grid_has_a_steady_state(grid):
    """R 600 and 1200 m, 100 and 120 km/h, 100 mm cant: within what the EU07 runs in service
    (125 km/h; curves of 600 m at 100 mm cant), so each has a steady state."""
    assert grid.steady_state_found.values.all(), grid.attrs["no_steady_state"]
    assert np.isfinite(grid.wheel_lateral_force.values).all()


def test_the_lateral_forces_carry_mass_times_uncompensated_acceleration(grid):
    """ΣΣY against M a_q at each point (M the locomotive's 80 t: the grid's total_mass). What
    the balance leaves out: the creep forces' tilt with the contact angles, a small share of
    the forces (0.5 % of M a_q), and the lateral component of the pull along the curved path
    (the held speed pulls the train through the locomotive, about 20 kN, at the bodies' yaw
    relative to the track, < 5e-3 rad: < 100 N), which matters where a_q is near zero
    (R 1200 m at 28 m/s: a_q = −0.002 m/s², ΣΣY ≈ −0.15 kN)."""
    assert grid.attrs["total_mass"] == pytest.approx(80e3, rel=0.1)
    np.testing.assert_allclose(grid.lateral_force_sum.values, grid.lateral_force_balance.values,
                               rtol=0.005, atol=100.0)


def test_the_leading_outer_wheel_carries_the_largest_guiding_force(grid):
    """In a left curve at a cant deficiency (600 m, 120 km/h, 178 mm) the leading wheelset of
    each bogie runs at an angle of attack that steers it outwards, and the leading wheelset's
    outer (right) wheel has the vehicle's largest Y/Q (the classical result for a two-axle
    bogie in a curve, e.g. Wickens, Fundamentals of Rail Vehicle Dynamics, ch. 6); the
    trailing wheelsets run nearly radial."""
    point = grid.sel(radius=600.0, speed=33.0, cant=0.1)
    quotient = point.derailment_quotient.transpose("wheelset", "side").values
    assert list(point.side.values) == ["left", "right"]
    assert np.unravel_index(np.argmax(quotient), quotient.shape) == (0, 1)
    attack = np.abs(point.angle_of_attack.values)
    assert attack[0] > 3 * attack[1] and attack[2] > 3 * attack[3]


def test_a_steady_state_carried_to_another_speed_takes_the_train_with_it():
    """The state at 25 m/s carried to 33 m/s by Newton's method (as the curving grid carries a
    state to the next speed) is the steady state found there directly: the train runs at the
    locomotive's speed (its coupler neither stretching nor closing) and the coupler is
    stretched to pull the train's resistance at 33 m/s. Both are solved to 1e-3 of the rates'
    scales: the coupler's extension within 0.1 %."""
    from locodyn.analysis.linear import prepare

    linearisation = prepare(SCENARIO)
    train = next(i for i in linearisation.system.instances if i.kind.name == "trailing_train")
    carried = linearisation.newton(33.0, linearisation.steady(25.0))
    direct = linearisation.steady(33.0)
    assert carried[train.state_offset + 1] == 33.0
    assert carried[train.state_offset] == pytest.approx(direct[train.state_offset], rel=1e-3)
    assert direct[train.state_offset] > 0.0  # stretched: the coupler pulls
