"""The driver's decisions (operation/driver.py), on a route whose numbers are easy by hand.

Braking curve: v_allow = √(v_j² + 2 a (s_j − s − v t_r)). With a table of constant deceleration
a_full per full level, the level that brakes from v to v_j within d on a grade i is
ℓ = ((v² − v_j²)/(2 d) − g i)/a_full: a falling grade (i < 0) needs more. The table's distance is
a trapezoid sum over a linear integrand, exact up to rounding, hence rel 1e-9.
"""

import math

import pytest

from locodyn.operation.driver import BrakingTable, Driver, DriverAction, DriverSettings
from locodyn.operation.route import load_route

G = 9.80665
KMH = 1 / 3.6


@pytest.fixture()
def route():
    return load_route({
        "elements": [{"type": "straight", "length": 10000.0}],
        "speed_limits": [{"start": 0.0, "limit": 100.0}, {"start": 5000.0, "limit": 60.0},
                         {"start": 6000.0, "limit": 100.0}],
        "stops": [{"position": 8000.0, "dwell": 45.0}],
    })


SETTINGS = DriverSettings(planned_deceleration=0.5, response_time=4.0, full_service_deceleration=0.8)


def test_the_target_follows_the_braking_curve_by_hand(route):
    """Front at 4000 m at 100 km/h: the 60 km/h limit at 5000 m allows
    √((60/3.6)² + 2 × 0.5 × (1000 − 27.78 × 4)) = 34.05 m/s, above the line speed: the target is
    the 100 km/h limit; at 4600 m it is the curve's √(16.67² + 400 − 111.1) = 23.67 m/s."""
    driver = Driver(route, 400.0, SETTINGS)
    v = 100 * KMH
    target, governing = driver.target(4000.0, 3600.0, v)
    assert target == pytest.approx(100 * KMH) and governing is None
    target, governing = driver.target(4600.0, 4200.0, v)
    assert target == pytest.approx(math.sqrt((60 * KMH) ** 2 + 2 * 0.5 * (400.0 - v * 4.0)), rel=1e-12)
    assert governing == (5000.0, pytest.approx(60 * KMH), "limit")


def test_a_lower_limit_holds_until_the_rear_has_passed(route):
    driver = Driver(route, 400.0, SETTINGS)
    assert driver.target(6200.0, 5800.0, 50 * KMH)[0] == pytest.approx(60 * KMH)
    assert driver.target(6500.0, 6100.0, 50 * KMH)[0] > 60 * KMH


def test_level_for_a_stop_on_level_track_by_hand():
    """A table of constant 0.8 m/s² per full level: 20 m/s to 0 within 500 m needs
    400/(2 × 500 × 0.8) = 0.5."""
    table = BrakingTable(SETTINGS)
    assert table.level_for(20.0, 0.0, 500.0) == pytest.approx(0.5, rel=1e-9)


def test_level_for_a_stop_on_a_falling_grade_by_hand():
    """Downhill 5 ‰ the grade takes g × 0.005 = 0.049 m/s² off every level:
    ℓ = (0.4 + 0.04903)/0.8 = 0.5613."""
    table = BrakingTable(SETTINGS)
    assert table.level_for(20.0, 0.0, 500.0, grade=-0.005) == pytest.approx((0.4 + G * 0.005) / 0.8,
                                                                           rel=1e-9)


def test_holding_level_on_a_falling_grade():
    table = BrakingTable(SETTINGS)
    assert table.holding_level(20.0, G * 0.008) == pytest.approx(G * 0.008 / 0.8, rel=1e-9)


def test_decisions_from_standstill_to_a_stop_and_on(route):
    driver = Driver(route, 400.0, SETTINGS)
    first = driver.decide(0.0, 0.0, 0.0)
    assert first.action == DriverAction.POWER
    assert first.speed_above == pytest.approx(100 * KMH - SETTINGS.off_band)
    braking = driver.decide(500.0, 7600.0, 20.0)  # 400 m before the stop at 72 km/h
    assert braking.action == DriverAction.BRAKE and 0.0 < braking.brake_level <= 1.0
    standing = driver.decide(540.0, 7990.0, 0.01)
    assert standing.action == DriverAction.STAND and standing.look_at == pytest.approx(585.0)
    assert driver.decide(585.0, 7990.0, 0.0).action == DriverAction.POWER  # dwell over: departs
    assert driver.next_stop == 1


def test_an_overrun_end_is_noted_and_the_train_held(route):
    driver = Driver(route, 400.0, SETTINGS)
    driver.next_stop = 1
    command = driver.decide(900.0, 10040.0, 8.0)
    assert driver.finished and command.brake_level == 1.0
    assert any("overran the end at 10000 m by 40.0 m" in text for _, text in driver.notes)


@pytest.mark.parametrize("side", [-1e-9, 1e-9])
def test_a_decision_on_its_own_events_threshold_sees_it_crossed(route, side):
    """An event stops the integration with the speed on the threshold it watches, to within the
    root finder's error on either side. The decision there must take the crossing: a coasting
    driver whose speed has fallen to target − on_band powers, a powering one at target − off_band
    coasts, a braking one at the release speed releases. Otherwise the event, re-armed on its own
    root, would never fire again (the root finder ignores a root it starts on)."""
    driver = Driver(route, 400.0, SETTINGS)
    driver.decide(0.0, 1000.0, 99.5 * KMH)  # coasting: above target − off_band
    assert driver.action == DriverAction.COAST
    power = driver.decide(10.0, 1200.0, 100 * KMH - SETTINGS.on_band + side)
    assert power.action == DriverAction.POWER
    cut = driver.decide(20.0, 1400.0, power.speed_above + side)
    assert cut.action == DriverAction.COAST
    brake = driver.decide(30.0, 1600.0, cut.speed_above + side)
    assert brake.action == DriverAction.BRAKE
    released = driver.decide(40.0, 1800.0, brake.speed_below + side)
    assert released.action == DriverAction.COAST
