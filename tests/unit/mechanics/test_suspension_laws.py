"""The suspension elements' force laws (mechanics/suspension.py) against hand calculations and
their analytic solutions.

- damper with series stiffness (Maxwell element): stretched at a constant rate v from rest, its
  force is −c v (1 − e^(−t k_s / c)) (by hand: c u̇ = k_s (v t − u), u(0) = 0, a first-order
  lag with time constant c/k_s); integrated here from the law's own du/dt at rtol 1e-10, so the
  force agrees to 1e-7 of c v;
- bump stop: Manchester benchmark vehicle 1's lateral table (reference vehicle.md §1), linear
  between its points (hand interpolation), odd, zero inside the clearance, extrapolated with the
  last slope; its energy's derivative is the force (central difference, 1e-6 relative);
- friction damper: −F0 tanh(ḋ/v0), i.e. ±F0 in sliding, slope F0/v0 through zero, never producing
  power;
- traction rod: a rod turned about its end without stretching carries no force (a rigid motion);
  stretched along its axis, −k δ − c δ̇ along it.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from locodyn.mechanics.suspension import (bump_stop, bump_stop_energy, friction_damper,
                                          series_damper, spring_damper, traction_rod)

# Manchester benchmark vehicle 1, lateral bump stop between carbody and bogie (vehicle.md §1)
DEFLECTIONS = np.array([0.0, 0.025, 0.030, 0.035, 0.040, 0.045, 0.050, 0.055, 0.060, 0.065])
FORCES = np.array([0.0, 0.0, 600.0, 1760.0, 3730.0, 6870.0, 11580.0, 17170.0, 29200.0, 230000.0])


def test_spring_damper_opposes_deflection_and_rate():
    """k = 2e5 N/m, c = 3e3 N·s/m at d = 0.01 m, ḋ = 0.2 m/s: −(2000 + 600) N."""
    assert spring_damper(0.01, 0.2, 2e5, 3e3) == pytest.approx(-2600.0, rel=1e-15)


def test_maxwell_element_stretched_at_constant_rate():
    stiffness, damping, rate = 4.0e6, 2.0e4, 0.05  # k_s/c = 200 1/s: a 5 ms lag

    def rhs(t, u):
        return [series_damper(rate * t, u[0], stiffness, damping)[1]]

    times = np.linspace(0.0, 0.03, 31)
    solution = solve_ivp(rhs, (0.0, 0.03), [0.0], t_eval=times, rtol=1e-10, atol=1e-14)
    forces = np.array([series_damper(rate * t, u, stiffness, damping)[0]
                       for t, u in zip(times, solution.y[0])])
    expected = -damping * rate * (1.0 - np.exp(-times * stiffness / damping))
    assert forces == pytest.approx(expected, abs=1e-7 * damping * rate)
    # after six lags the element is the plain damper
    assert forces[-1] == pytest.approx(-damping * rate, rel=3e-3)


@pytest.mark.parametrize("deflection, force", [
    (0.0, 0.0), (0.010, 0.0), (0.025, 0.0),  # the clearance
    (0.027, 240.0),  # 2/5 of the way from 0 to 600 N
    (0.0375, 1760.0 + 0.5 * (3730.0 - 1760.0)),
    (0.065, 230000.0),
    (0.066, 230000.0 + 0.001 * (230000.0 - 29200.0) / 0.005),  # past the table: its last slope
])
def test_bump_stop_interpolates_the_table_and_is_odd(deflection, force):
    assert bump_stop(deflection, DEFLECTIONS, FORCES) == pytest.approx(-force, rel=1e-12, abs=1e-9)
    assert bump_stop(-deflection, DEFLECTIONS, FORCES) == pytest.approx(force, rel=1e-12, abs=1e-9)


@pytest.mark.parametrize("deflection", [0.0262, 0.0331, 0.0449, 0.0599, 0.0655, -0.041])
def test_bump_stop_energy_is_the_integral_of_its_force(deflection):
    h = 1e-7
    slope = (bump_stop_energy(deflection + h, DEFLECTIONS, FORCES)
             - bump_stop_energy(deflection - h, DEFLECTIONS, FORCES)) / (2.0 * h)
    assert slope == pytest.approx(-bump_stop(deflection, DEFLECTIONS, FORCES), rel=1e-6)
    # energy up to 30 mm by hand: the triangle from 25 to 30 mm under 600 N
    assert bump_stop_energy(0.030, DEFLECTIONS, FORCES) == pytest.approx(0.5 * 600.0 * 0.005, rel=1e-12)


def test_friction_damper_slides_at_its_force_and_never_gives_power():
    friction, reference = 2500.0, 0.01
    assert friction_damper(1.0, friction, reference) == pytest.approx(-friction, rel=1e-12)
    assert friction_damper(-1.0, friction, reference) == pytest.approx(friction, rel=1e-12)
    small = 1e-6
    assert friction_damper(small, friction, reference) / small == pytest.approx(-friction / reference, rel=1e-8)
    rates = np.linspace(-0.1, 0.1, 41)
    assert all(friction_damper(v, friction, reference) * v <= 0.0 for v in rates)


def test_traction_rod_turned_without_stretch_carries_no_force():
    """A 1.2 m rod along x turned by 0.1 rad about its end A: B has moved on the circle, its
    velocity is tangential (ω × r), so neither stretch nor stretch rate: no force."""
    length, angle, omega = 1.2, 0.1, 0.7
    dx, dy = length * math.cos(angle), length * math.sin(angle)
    vx, vy = -omega * dy, omega * dx
    fx, fy, fz, stretch, rate = traction_rod(dx, dy, 0.0, vx, vy, 0.0, length, 5e6, 2e4)
    assert stretch == pytest.approx(0.0, abs=1e-15)
    assert rate == pytest.approx(0.0, abs=1e-15)
    assert max(abs(fx), abs(fy), abs(fz)) < 1e-7


def test_traction_rod_stretched_along_its_axis():
    """Along z: stretched 2 mm, opening at 0.1 m/s: −(5e6·0.002 + 2e4·0.1) = −12 kN along z."""
    fx, fy, fz, stretch, rate = traction_rod(0.0, 0.0, 1.002, 0.0, 0.0, 0.1, 1.0, 5e6, 2e4)
    assert (fx, fy) == (0.0, 0.0)
    assert fz == pytest.approx(-12000.0, rel=1e-9)
    assert stretch == pytest.approx(0.002, rel=1e-9)
    assert rate == pytest.approx(0.1, rel=1e-12)
