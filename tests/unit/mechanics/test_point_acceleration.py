"""The specific force at a point of a rigid body, f_P = f_G + α × r + Ω × (Ω × r), by hand.

Reference: rigid-body kinematics (Shabana, Dynamics of Multibody Systems, 4th ed., §2.7): a point
at r from the centre of gravity of a body turning at Ω with angular acceleration α has the
centripetal acceleration −|Ω|² r for Ω ⊥ r and the tangential α × r. The values are exact in
floating point (products and sums of small integers), so the comparison is to 1e-12.
"""

import pytest

from locodyn.mechanics.rigid_body import point_specific_force


def test_a_point_on_a_spinning_body_feels_the_centripetal_acceleration():
    """Ω = 2 rad/s about z, r = 3 m along x: −Ω² r = −12 m/s² along x, nothing else."""
    assert point_specific_force(0, 0, 0, 0, 0, 2.0, 0, 0, 0, 3.0, 0, 0) == pytest.approx((-12.0, 0, 0), abs=1e-12)


def test_an_angular_acceleration_gives_the_tangential_acceleration():
    """α = 0.5 rad/s² about x (roll), r = −0.55 m along z (a floor below the centre of gravity):
    α × r = (0, 0.275, 0) m/s², added to the centre of gravity's (0.1, 0.2, −0.3)."""
    f = point_specific_force(0.1, 0.2, -0.3, 0, 0, 0, 0.5, 0, 0, 0, 0, -0.55)
    assert f == pytest.approx((0.1, 0.475, -0.3), abs=1e-12)


def test_angular_velocity_along_the_lever_arm_gives_nothing():
    """Ω parallel to r: Ω × r = 0, so the point reads the centre of gravity's value."""
    assert point_specific_force(1.0, 2.0, 3.0, 4.0, 0, 0, 0, 0, 0, 2.0, 0, 0) == (1.0, 2.0, 3.0)


def test_at_the_centre_of_gravity_the_reading_is_the_bodys_own():
    """r = 0: every lever-arm term vanishes exactly, whatever Ω and α."""
    assert point_specific_force(0.3, -0.2, 0.1, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0, 0, 0) == (0.3, -0.2, 0.1)
