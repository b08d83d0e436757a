"""Line supply (traction/supply.py) against Ohm's law on the feeding paths.

One substation: R_th = R_i + r' |x − a|. Two substations a < x < b: the paths R_1 = R_i + r'(x − a)
and R_2 = R_i + r'(b − x) in parallel, R_th = R_1 R_2/(R_1 + R_2); U_p = U_0 − R_th I.
Hand values with R_i = 0.06 Ω, r' = 0.047 Ω/km, U_0 = 3300 V, I = 2000 A. Exact arithmetic up
to rounding: rel 1e-12.
"""

import numpy as np
import pytest

from locodyn.traction.supply import pantograph_voltage, supply_resistance

R_I = 0.06
R_PER_M = 0.047e-3
U_0 = 3300.0


def test_one_substation_by_hand():
    """12 km from it: R_th = 0.06 + 0.564 = 0.624 Ω; U_p = 3300 − 1248 = 2052 V."""
    subs = np.array([0.0])
    assert supply_resistance(12000.0, subs, R_I, R_PER_M) == pytest.approx(0.624, rel=1e-12)
    assert pantograph_voltage(12000.0, 2000.0, subs, U_0, R_I, R_PER_M) == pytest.approx(2052.0, rel=1e-12)
    assert supply_resistance(-3000.0, subs, R_I, R_PER_M) == pytest.approx(0.06 + 0.141, rel=1e-12)


def test_two_substations_in_parallel_by_hand():
    """5 km from a, 15 km from b: R_1 = 0.295, R_2 = 0.765 Ω, R_th = 0.225684 Ω,
    U_p = 3300 − 451.37 V."""
    subs = np.array([0.0, 20000.0])
    r1, r2 = 0.06 + 0.235, 0.06 + 0.705
    expected = r1 * r2 / (r1 + r2)
    assert supply_resistance(5000.0, subs, R_I, R_PER_M) == pytest.approx(expected, rel=1e-12)
    assert pantograph_voltage(5000.0, 2000.0, subs, U_0, R_I, R_PER_M) == pytest.approx(
        U_0 - 2000.0 * expected, rel=1e-12)


def test_the_drop_is_largest_midway_and_vanishes_at_a_substation_without_internal_resistance():
    subs = np.array([0.0, 20000.0, 40000.0])
    x = np.linspace(0.0, 20000.0, 201)
    r = np.array([supply_resistance(p, subs, R_I, R_PER_M) for p in x])
    assert np.argmax(r) == 100  # symmetric between two substations
    assert supply_resistance(20000.0, subs, 0.0, R_PER_M) == 0.0


def test_beyond_the_last_substation_it_feeds_alone():
    subs = np.array([0.0, 20000.0])
    assert supply_resistance(26000.0, subs, R_I, R_PER_M) == pytest.approx(0.06 + 0.282, rel=1e-12)


def test_regeneration_raises_the_voltage():
    """A negative line current (fed back) raises the pantograph voltage: Ohm's law either way."""
    subs = np.array([0.0])
    assert pantograph_voltage(10000.0, -500.0, subs, U_0, R_I, R_PER_M) > U_0
