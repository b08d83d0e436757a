"""The moving track frame's inertial terms and the rigid body's Newton–Euler rows
(mechanics/track_frame.py, mechanics/rigid_body.py) against hand calculations and a
conservation law.

- A body riding the frame round a curve of radius R at speed V is accelerated V²/R towards the
  centre; offset by y towards the centre its path has radius R − y and it turns at V/R, so
  (V/R)² (R − y).
- On a canted curve at the equilibrium speed, V²/R = g tan β, the specific force has no lateral
  component in the track plane and presses the body onto it with g / cos β (the balance of
  gravity and centripetal acceleration behind the equilibrium cant h_eq = G V² / (g R),
  reference vehicle.md).
- A wheelset rolling forward (spin V/r about y) and yawing at ψ̇ with no moment on it rolls with
  q̈_x = (I_y − I_z) Ω_y ψ̇ / I_x: the gyroscopic couple I_y Ω ψ̇ of a spinning wheelset (the
  sign: dL/dt = ψ̇ e_z × I_y Ω_y e_y = −I_y Ω_y ψ̇ e_x must come from a moment, so without one
  the roll rate grows the other way).
- Torque-free, the angular momentum R I Ω of an asymmetric body stays fixed in space while the
  body tumbles (its Euler equations integrated with its orientation, rtol 1e-11: the momentum
  keeps its components to 1e-8 of its magnitude; with the gyroscopic term's sign flipped it
  would swing by order one).
- Forward, a force F_x on a body offset y towards the centre of a curve accelerates it along its
  own path, of speed V (1 − κ y): V̇ (1 − κ y) = F_x / m.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from locodyn.constants import STANDARD_GRAVITY
from locodyn.mechanics.rigid_body import rotational_accelerations, translational_accelerations
from locodyn.mechanics.track_frame import frame_rates, gravity, transport_acceleration


def _transport(speed, curvature, bank, y=0.0, z=0.0):
    wx, wy, wz, _, _, _, a2x, a2y, a2z = frame_rates(speed, curvature, 0.0, bank, 0.0)
    return transport_acceleration(speed, curvature, bank, wx, wy, wz, a2x, a2y, a2z, y, z, 0.0, 0.0)


def test_centripetal_acceleration_on_a_flat_curve():
    speed, radius = 30.0, 600.0
    assert _transport(speed, 1.0 / radius, 0.0) == pytest.approx((0.0, speed ** 2 / radius, 0.0),
                                                                   abs=1e-12)
    offset = 0.75  # towards the centre of a left curve
    expected = (speed / radius) ** 2 * (radius - offset)
    assert _transport(speed, 1.0 / radius, 0.0, y=offset) == pytest.approx((0.0, expected, 0.0), abs=1e-12)


def test_at_the_equilibrium_speed_of_a_canted_curve_the_track_plane_feels_no_lateral_force():
    radius, cant, gauge = 1200.0, 0.150, 1.5  # a left curve: the right rail raised, bank β < 0
    bank = -math.asin(cant / gauge)
    speed = math.sqrt(STANDARD_GRAVITY * math.tan(-bank) * radius)
    ax, ay, az = _transport(speed, 1.0 / radius, bank)
    gx, gy, gz = gravity(0.0, bank)
    assert ay - gy == pytest.approx(0.0, abs=1e-12)
    assert az - gz == pytest.approx(STANDARD_GRAVITY / math.cos(bank), rel=1e-12)
    assert ax - gx == pytest.approx(0.0, abs=1e-15)


def test_a_yawing_wheelset_feels_the_gyroscopic_couple():
    """Manchester vehicle 1's wheelset (I_x = I_z = 1120, I_y = 112 kg m², r0 = 0.46 m) at
    55 m/s yawing at 0.1 rad/s: q̈_x = (112 − 1120) · (55/0.46) · 0.1 / 1120 rad/s²."""
    ix, iy, iz = 1120.0, 112.0, 1120.0
    spin, yaw_rate = 55.0 / 0.46, 0.1
    accelerations = rotational_accelerations(ix, iy, iz, 0.0, 0.0, 0.0, 0.0, spin, yaw_rate, 0.0, 0.0, 0.0)
    assert accelerations == pytest.approx(((iy - iz) * spin * yaw_rate / ix, 0.0, 0.0), abs=1e-12)
    # the moment that holds it level is the couple −(I_y − I_z) Ω ψ̇ about x
    held = rotational_accelerations(ix, iy, iz, -(iy - iz) * spin * yaw_rate, 0.0, 0.0, 0.0, spin,
                                    yaw_rate, 0.0, 0.0, 0.0)
    assert held == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)


def _skew(x, y, z):
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def test_torque_free_tumbling_keeps_the_angular_momentum_fixed_in_space():
    inertia = np.array([1.0, 2.0, 3.0])

    def rhs(_, state):
        omega, rotation = state[:3], state[3:].reshape(3, 3)
        rates = rotational_accelerations(*inertia, 0.0, 0.0, 0.0, *omega, 0.0, 0.0, 0.0)
        return np.concatenate((rates, (rotation @ _skew(*omega)).ravel()))

    omega0 = np.array([0.3, 2.0, 0.1])  # near the unstable middle axis: it tumbles
    state0 = np.concatenate((omega0, np.eye(3).ravel()))
    solution = solve_ivp(rhs, (0.0, 20.0), state0, rtol=1e-11, atol=1e-13, t_eval=np.linspace(0, 20, 201))
    momenta = np.array([s[3:].reshape(3, 3) @ (inertia * s[:3]) for s in solution.y.T])
    start = inertia * omega0
    assert np.abs(momenta - start).max() < 1e-8 * np.linalg.norm(start)
    # the body did tumble: its spin about y reversed
    assert solution.y[1].min() < -1.0


def test_a_forward_force_accelerates_the_body_along_its_own_path():
    mass, force, radius, offset = 2000.0, 1000.0, 300.0, 0.5
    kappa = 1.0 / radius
    rates = translational_accelerations(mass, force, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                                        0.0, 0.0, kappa, offset, 0.0)
    assert rates[0] * (1.0 - kappa * offset) == pytest.approx(force / mass, rel=1e-12)
