"""Running resistance and grade force on a vehicle or train."""

import math

from numba import njit

from ..constants import STANDARD_GRAVITY


@njit(cache=True)
def running_resistance(mass, speed, coefficient_a, coefficient_b, coefficient_c, creep_speed):
    """Davis running resistance [N], opposing the motion: m g (a + b|v| + c v²) · tanh(v / v_c).

    mass [kg]; speed [m/s]; a [1], b [s/m], c [s²/m²] per unit weight. The tanh over
    creep_speed [m/s] makes the resistance of a train at rest a stiff but finite static friction
    instead of a force that would push it backwards.
    """
    v = abs(speed)
    magnitude = mass * STANDARD_GRAVITY * (coefficient_a + coefficient_b * v + coefficient_c * v * v)
    return magnitude * math.tanh(speed / creep_speed)


@njit(cache=True)
def grade_force(mass, grade):
    """Gravity component along the track [N] (positive opposes forward motion uphill).

    grade [1] is rise over run (‰ / 1000); sin(atan(grade)) for steep grades too.
    """
    return mass * STANDARD_GRAVITY * grade / math.sqrt(1.0 + grade * grade)


# --- train resistance by type: Davis (1926) in SI, and Röckl's curve resistance -----------------

POUND_FORCE_PER_SHORT_TON = 0.0005
"""1 lbf per short ton (2000 lb) as a force per unit weight [1]: exactly 1/2000."""
SHORT_TON = 907.18474
"""[kg] one short ton (2000 lb)."""
MILE_PER_HOUR = 0.44704
"""[m/s] one mile per hour."""
SQUARE_FOOT = 0.09290304
"""[m²] one square foot."""


def davis_1926_coefficients(vehicle_mass, axles, linear, air, frontal_area):
    """Davis's resistance of one rail vehicle as per-unit-weight Davis coefficients in SI.

    Davis (1926), The tractive resistance of electric locomotives and cars, General Electric
    Review 29, 685-708, in US units (reproduced in W. W. Hay, Railroad Engineering, 2nd ed. 1982):

    .. math:: R/W = 1.3 + 29/w + b V + C A V^2 / (w n)  \\quad [\\mathrm{lbf/short\\ ton}]

    with w the axle load [short tons], n the axles, V [mph], A the frontal area [ft²]. Here
    vehicle_mass [kg], axles [1], linear b [lbf/(short ton mph)], air C [lbf/(ft² mph²)],
    frontal_area A [m²]; returns (a [1], b [s/m], c [s²/m²]) of R = m g (a + b v + c v²).
    """
    if not (vehicle_mass > 0.0 and axles > 0 and frontal_area >= 0.0):
        raise ValueError(f"vehicle_mass = {vehicle_mass} kg, axles = {axles}, frontal_area = "
                         f"{frontal_area} m²: need a positive mass, axles and a non-negative area")
    axle_tons = vehicle_mass / SHORT_TON / axles
    area_ft2 = frontal_area / SQUARE_FOOT
    a = POUND_FORCE_PER_SHORT_TON * (1.3 + 29.0 / axle_tons)
    b = POUND_FORCE_PER_SHORT_TON * linear / MILE_PER_HOUR
    c = POUND_FORCE_PER_SHORT_TON * air * area_ft2 / (axle_tons * axles) / MILE_PER_HOUR ** 2
    return a, b, c


ROCKL_MINIMUM_RADIUS = 50.0
"""[m] Röckl's formula is for radii well above its 30 m pole; smaller radii are held here."""


@njit(cache=True)
def curve_resistance(mass, curvature, speed, creep_speed):
    """Curve resistance [N] by Röckl's formula for standard gauge, opposing the motion.

    .. math:: w_c = 650/(R - 55)\\ (R \\ge 300\\ \\mathrm{m}),\\quad 500/(R - 30)\\ (R < 300\\ \\mathrm{m})
              \\quad [\\mathrm{N/kN}]

    (Röckl; as quoted in the curve-resistance literature, e.g. Wikipedia "Curve resistance
    (railroad)"). mass [kg], curvature [1/m] (either sign), speed [m/s]; faded in over
    creep_speed [m/s] like the running resistance.
    """
    kappa = abs(curvature)
    if kappa < 1e-9:
        return 0.0
    radius = max(1.0 / kappa, ROCKL_MINIMUM_RADIUS)
    per_weight = 0.65 / (radius - 55.0) if radius >= 300.0 else 0.5 / (radius - 30.0)
    return mass * STANDARD_GRAVITY * per_weight * math.tanh(speed / creep_speed)
