"""The 3-D contact point's steady creep is the limit of its transient creep.

Reference: the transient formulation itself (locodyn.contact.wheel_rail): L dξ/dt = w − V ξ has
its fixed point at ξ = w/V, where the deformation's damping vanishes, so there the transient
contact's forces are the steady law's at the kinematic creepages. The steady kernel must give
exactly those forces; what is compared is the same arithmetic, so the tolerance is rounding.
"""

import math

import pytest

from locodyn.contact.creep import creep_settings
from locodyn.contact.wheel_rail import steady_tangential_contact, tangential_contact

SHEAR, NU, MU = 8.2e10, 0.28, 0.4
A, B, N = 6.0e-3, 4.0e-3, 80.0e3
RELAXATION, DAMPING = 1.7, 1.0e-3


@pytest.mark.parametrize("law", ["kalker-linear", "fastsim", "polach-2005"])
@pytest.mark.parametrize("slip", [(0.01, -0.004, 0.02), (0.3, 0.2, -0.5), (-2.0, 1.0, 0.0)])
@pytest.mark.parametrize("rolling_speed", [12.0, 55.0])
def test_steady_contact_is_the_transient_contacts_fixed_point(law, slip, rolling_speed):
    """From micro-slip (creepages 1e-3) to sliding at the friction bound (0.04 and more)."""
    law_id, settings = creep_settings(law)
    slip_x, slip_y, spin_slip = slip
    steady = steady_tangential_contact(law_id, settings, A, B, N, slip_x, slip_y, spin_slip,
                                       rolling_speed, MU, SHEAR, NU)
    fx, fy, mz, xi_x, xi_y, phi, friction = steady
    assert (xi_x, xi_y, phi) == pytest.approx(
        (slip_x / rolling_speed, slip_y / rolling_speed, spin_slip / rolling_speed), rel=1e-15)
    transient = tangential_contact(law_id, settings, A, B, N, xi_x, xi_y, phi, slip_x, slip_y,
                                   spin_slip, rolling_speed, RELAXATION, DAMPING, MU, SHEAR, NU)
    rates = transient[3:6]
    assert max(abs(r) for r in rates) < 1e-12 * rolling_speed / (RELAXATION * math.sqrt(A * B))
    assert transient[:3] == pytest.approx((fx, fy, mz), rel=1e-12, abs=1e-9)
    assert transient[6] == friction
    assert math.hypot(fx, fy) <= friction * N * (1.0 + 1e-12)


def test_a_steady_point_without_load_carries_no_force_but_reports_its_creepages():
    law_id, settings = creep_settings("polach-2005")
    fx, fy, mz, xi_x, xi_y, phi, _ = steady_tangential_contact(
        law_id, settings, 0.0, 0.0, 0.0, 0.02, -0.01, 0.05, 20.0, MU, SHEAR, NU)
    assert (fx, fy, mz) == (0.0, 0.0, 0.0)
    assert (xi_x, xi_y, phi) == pytest.approx((1e-3, -5e-4, 2.5e-3), rel=1e-15)
