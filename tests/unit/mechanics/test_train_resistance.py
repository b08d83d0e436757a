"""Train resistance by type (mechanics/resistance.py): Davis (1926) converted to SI, and Röckl's
curve resistance, against hand calculations in the formulas' own units.

Davis: R/W = 1.3 + 29/w + b V + C A V²/(w n) [lbf per short ton], w axle load [short tons], V [mph],
A [ft²] (W. J. Davis, General Electric Review 29, 1926; Hay, Railroad Engineering 1982). The test
evaluates it in US units and converts the force with 1 lbf = 4.4482216 N; the function gives SI
per-unit-weight coefficients a, b, c. Exact conversion factors, so rel 1e-12.
Röckl: w_c = 650/(R − 55) N/kN for R ≥ 300 m, 500/(R − 30) N/kN below.
"""

import math

import pytest

from locodyn.mechanics.resistance import curve_resistance, davis_1926_coefficients

G = 9.80665
POUND_FORCE = 4.4482216152605  # [N]
SHORT_TON = 907.18474  # [kg]
MPH = 0.44704  # [m/s]
FT2 = 0.09290304  # [m²]


def davis_by_hand(mass, axles, b, c, area_ft2, speed):
    """Resistance [N] of one vehicle by Davis's formula in US units."""
    w = mass / SHORT_TON / axles
    mph = speed / MPH
    per_ton = 1.3 + 29.0 / w + b * mph + c * area_ft2 * mph ** 2 / (w * axles)
    return per_ton * (mass / SHORT_TON) * POUND_FORCE


@pytest.mark.parametrize("speed", [5.0, 19.444, 34.72])
def test_davis_freight_car_loaded_by_hand(speed):
    """A loaded four-axle wagon of 80 t: b = 0.045, C = 0.0005, A = 88 ft²."""
    a, b, c = davis_1926_coefficients(80000.0, 4, 0.045, 0.0005, 88.0 * FT2)
    model = 80000.0 * G * (a + b * speed + c * speed ** 2)
    assert model == pytest.approx(davis_by_hand(80000.0, 4, 0.045, 0.0005, 88.0, speed), rel=1e-12)


def test_davis_per_weight_is_larger_for_an_empty_wagon():
    """The per-axle constant 29/w and the air term over w n weigh more on a light wagon: at 70 km/h
    an empty wagon (22 t) has about 1.9 times the resistance per unit weight of a loaded one."""
    speed = 70.0 / 3.6
    loaded = davis_1926_coefficients(80000.0, 4, 0.045, 0.0005, 88.0 * FT2)
    empty = davis_1926_coefficients(22000.0, 4, 0.045, 0.0005, 88.0 * FT2)
    per_weight = [a + b * speed + c * speed ** 2 for a, b, c in (loaded, empty)]
    ratio = per_weight[1] / per_weight[0]
    expected = (davis_by_hand(22000.0, 4, 0.045, 0.0005, 88.0, speed) / 22000.0) / (
        davis_by_hand(80000.0, 4, 0.045, 0.0005, 88.0, speed) / 80000.0)
    assert ratio == pytest.approx(expected, rel=1e-12)
    assert 1.7 < ratio < 2.1


def test_davis_refuses_a_vehicle_without_mass():
    with pytest.raises(ValueError, match="positive mass"):
        davis_1926_coefficients(0.0, 4, 0.03, 0.00034, 11.0)


@pytest.mark.parametrize("radius, per_mille", [(500.0, 650.0 / 445.0), (300.0, 650.0 / 245.0),
                                               (250.0, 500.0 / 220.0), (1200.0, 650.0 / 1145.0)])
def test_rockl_by_hand(radius, per_mille):
    """400 t at speed (tanh = 1) in a curve of either hand."""
    for curvature in (1.0 / radius, -1.0 / radius):
        force = curve_resistance(400000.0, curvature, 20.0, 0.02)
        assert force == pytest.approx(400000.0 * G * per_mille * 1e-3, rel=1e-12)


def test_rockl_straight_track_and_direction():
    assert curve_resistance(400000.0, 0.0, 20.0, 0.02) == 0.0
    ahead = curve_resistance(400000.0, 1 / 600.0, 5.0, 0.02)
    assert curve_resistance(400000.0, 1 / 600.0, -5.0, 0.02) == pytest.approx(-ahead, rel=1e-15)
    assert curve_resistance(400000.0, 1 / 600.0, 0.0, 0.02) == 0.0
    assert math.isfinite(curve_resistance(1000.0, 1 / 20.0, 5.0, 0.02))  # held at 50 m, no pole
