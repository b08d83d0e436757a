"""Friction brakes (mechanics/braking.py) against hand calculations of their formulas.

Karwatzki's formula for cast-iron blocks, μ = 0.6 (16K + 100)/(80K + 100) · (V + 100)/(5V + 100),
K in tonnes-force, V in km/h, evaluated by hand; the first-order cylinder lag's time constants
from the UIC 540 definitions (95 % of the pressure at the end of the application time; 0.4 bar at
the end of the release time). Exact arithmetic up to rounding, hence rel 1e-12.
"""

import math

import pytest

from locodyn.mechanics.braking import (
    CAST_IRON,
    DISC,
    application_time_constant,
    brake_force,
    braking_distance,
    karwatzki_friction,
    release_time_constant,
)

TONNE_FORCE = 9806.65  # [N]


def test_karwatzki_by_hand():
    """K = 2 t, V = 50 km/h: 0.6 × 132/260 × 150/350 = 0.130549..."""
    mu = karwatzki_friction(2.0 * TONNE_FORCE, 50.0 / 3.6)
    assert mu == pytest.approx(0.6 * 132.0 / 260.0 * 150.0 / 350.0, rel=1e-12)
    assert mu == pytest.approx(0.130549, abs=1e-6)


def test_karwatzki_at_standstill_and_its_limits():
    """V = 0: 0.6 (16K + 100)/(80K + 100); a vanishing block force tends to 0.6 (V+100)/(5V+100);
    the friction falls with speed and with the block force (the formula's whole point)."""
    assert karwatzki_friction(3.0 * TONNE_FORCE, 0.0) == pytest.approx(0.6 * 148.0 / 340.0, rel=1e-12)
    assert karwatzki_friction(0.0, 100.0 / 3.6) == pytest.approx(0.6 * 200.0 / 600.0, rel=1e-12)
    speeds = [0.0, 5.0, 15.0, 30.0, 45.0]
    values = [karwatzki_friction(20e3, v) for v in speeds]
    assert all(a > b for a, b in zip(values, values[1:]))
    assert karwatzki_friction(10e3, 10.0) > karwatzki_friction(40e3, 10.0)


def test_karwatzki_is_even_in_the_sliding_direction():
    assert karwatzki_friction(20e3, -12.0) == karwatzki_friction(20e3, 12.0)


def test_brake_force_of_blocks_and_pads():
    """Blocks: μ(N/blocks, v) N tanh(v/v_c); pads: μ_pad N r_f/r. 16 blocks sharing 320 kN (20 kN
    each) at 20 m/s; pads of μ 0.35 at half the wheel radius."""
    force = brake_force(320e3, 16.0, CAST_IRON, 0.35, 1.0, 20.0, 0.02)
    assert force == pytest.approx(karwatzki_friction(20e3, 20.0) * 320e3 * math.tanh(1000.0), rel=1e-12)
    assert brake_force(100e3, 8.0, DISC, 0.35, 0.5, 20.0, 0.02) == pytest.approx(17.5e3, rel=1e-12)


def test_brake_force_opposes_the_motion_and_holds_at_rest():
    """The force changes sign with the sliding direction and vanishes (smoothly) at standstill."""
    ahead = brake_force(100e3, 8.0, DISC, 0.35, 1.0, 3.0, 0.02)
    assert brake_force(100e3, 8.0, DISC, 0.35, 1.0, -3.0, 0.02) == pytest.approx(-ahead, rel=1e-15)
    assert brake_force(100e3, 8.0, DISC, 0.35, 1.0, 0.0, 0.02) == 0.0
    assert brake_force(0.0, 8.0, DISC, 0.35, 1.0, 3.0, 0.02) == 0.0


def test_time_constants_meet_the_uic_540_definitions():
    """1 − e^(−T/τ) = 0.95 at the application time; p_max e^(−T/τ) = 0.4 bar at the release time."""
    tau = application_time_constant(4.0)
    assert 1.0 - math.exp(-4.0 / tau) == pytest.approx(0.95, rel=1e-12)
    tau = release_time_constant(17.5, 3.8e5)
    assert 3.8e5 * math.exp(-17.5 / tau) == pytest.approx(0.4e5, rel=1e-12)


def test_braking_curve_by_hand():
    """30 m/s to 10 m/s at 0.5 m/s² after 4 s: 120 m + (900 − 100)/1 = 920 m; none when slower."""
    assert braking_distance(30.0, 10.0, 0.5, 4.0) == pytest.approx(920.0, rel=1e-14)
    assert braking_distance(8.0, 10.0, 0.5, 4.0) == 0.0
