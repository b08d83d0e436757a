"""Property-based tests of the creep laws: for every finite input in the documented domain the
saturating laws give finite forces with |(Fx, Fy)| <= mu N — with the law's own mu, Polach
2005's friction falling with the slip velocity — and the only exception is the documented
ContactInputError.  The linear law does not saturate: finite, or an error when its force is
beyond the float range.

The bound is the physical one (no traction bounded by mu p can add up to more than mu N); the
tolerance 1e-12 relative allows the round-off of the final scaling (plus 1e-300 N absolute for
subnormal loads, whose floats carry fewer digits).  Besides the random
search, the cases that gave NaN or forces above mu N before are pinned down as examples.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from locodyn.contact import CREEP_LAWS, creep_forces
from locodyn.contact.checks import ContactInputError
from locodyn.contact.creep import MAX_FRICTION, MAX_NORMAL_FORCE
from locodyn.contact.kalker import MAX_AXIS_RATIO
from locodyn.contact.polach import POLACH_2005_PARAMETERS, falling_friction

SATURATING = [law for law in CREEP_LAWS if law != "kalker-linear"]
FINITE = st.floats(allow_nan=False, allow_infinity=False)
DRY = POLACH_2005_PARAMETERS["dry"]


@st.composite
def ellipses(draw):
    """Semi-axes (a, b) [m] anywhere in (0, 1] with a ratio within the accepted 1:1e4."""
    a = draw(st.floats(min_value=5e-324, max_value=1.0))
    ratio = 10.0 ** draw(st.floats(min_value=-math.log10(MAX_AXIS_RATIO),
                                   max_value=math.log10(MAX_AXIS_RATIO)))
    b = min(1.0, a * ratio)
    # a product in the subnormal range keeps few digits: its ratio may land just past 1:1e4
    if not (b > 0.0 and max(a, b) / min(a, b) <= MAX_AXIS_RATIO):
        b = a
    return a, b


FASTSIM_OPTIONS = st.fixed_dictionaries({
    "grid": st.tuples(st.integers(1, 12), st.integers(1, 12)),
    "bound": st.sampled_from(["parabolic", "elliptic"]),
    "grid_type": st.sampled_from(["strips", "rectangular"]),
    "conventions": st.sampled_from(["kalker", "contact"]),
    "rolling_direction": st.sampled_from([1, -1]),
})


def _options(law, data, slip_velocity):
    if law == "fastsim":
        return data.draw(FASTSIM_OPTIONS)
    if law == "polach":
        return {"k_a": data.draw(st.floats(1e-3, 1.0)), "k_s": data.draw(st.floats(1e-3, 1.0))}
    if law == "polach-2005":
        return {"conditions": data.draw(st.sampled_from(["dry", "wet"])),
                "slip_velocity": slip_velocity}
    return {}


def _friction_used(law, friction, options):
    if law != "polach-2005":
        return friction
    p = POLACH_2005_PARAMETERS[options["conditions"]]
    return falling_friction(friction, options["slip_velocity"], p["ratio_a"], p["coefficient_b"])


@settings(max_examples=600, deadline=None)
@given(law=st.sampled_from(SATURATING), ellipse=ellipses(),
       normal_force=st.floats(0.0, MAX_NORMAL_FORCE), creepage_x=FINITE, creepage_y=FINITE,
       spin=FINITE, friction=st.floats(0.0, MAX_FRICTION),
       shear_modulus=st.floats(min_value=5e-324, max_value=1e300), poisson_ratio=st.floats(0, 0.5),
       slip_velocity=FINITE, data=st.data())
@example(law="polach", ellipse=(5e-3, 5e-3), normal_force=1e5, creepage_x=1e200,
         creepage_y=1e200, spin=0.0, friction=0.3, shear_modulus=8e10, poisson_ratio=0.28,
         slip_velocity=0.0, data=None)  # NaN before
@example(law="fastsim", ellipse=(1e-300, 1e-300), normal_force=1e5, creepage_x=0.01,
         creepage_y=0.0, spin=0.0, friction=0.3, shear_modulus=8e10, poisson_ratio=0.28,
         slip_velocity=0.0, data=None)  # ZeroDivisionError before
def test_saturating_laws_are_finite_and_bounded(law, ellipse, normal_force, creepage_x,
                                                creepage_y, spin, friction, shear_modulus,
                                                poisson_ratio, slip_velocity, data):
    a, b = ellipse
    options = _options(law, data, slip_velocity) if data is not None else {}
    fx, fy, mz = creep_forces(law, a, b, normal_force, creepage_x, creepage_y, spin, friction,
                              shear_modulus, poisson_ratio, **options)
    assert all(math.isfinite(v) for v in (fx, fy, mz))
    mu = _friction_used(law, friction, options)
    # subnormal loads (below 2.2e-308 N) have fewer digits: an absolute 1e-300 N on top
    assert math.hypot(fx, fy) <= mu * normal_force * (1.0 + 1e-12) + 1e-300


@settings(max_examples=300, deadline=None)
@given(ellipse=ellipses(), normal_force=st.floats(0.0, MAX_NORMAL_FORCE), creepage_x=FINITE,
       creepage_y=FINITE, spin=FINITE, shear_modulus=st.floats(min_value=5e-324, max_value=1e300),
       poisson_ratio=st.floats(0, 0.5))
def test_linear_law_is_finite_or_says_it_overflows(ellipse, normal_force, creepage_x,
                                                   creepage_y, spin, shear_modulus,
                                                   poisson_ratio):
    a, b = ellipse
    try:
        forces = creep_forces("kalker-linear", a, b, normal_force, creepage_x, creepage_y, spin,
                              0.3, shear_modulus, poisson_ratio)
    except ContactInputError as error:
        assert "beyond the range" in str(error)
        return
    assert all(math.isfinite(v) for v in forces)


def test_huge_creepage_gives_full_slip_not_nan():
    """Creepages of 1e200 (Polach, Polach 2005) or 1e300 (FASTSIM, Shen–Hedrick–Elkins) used to
    give NaN (or 0 for SHE); in full slip every law gives mu N (P2005: the falling mu at the
    slip velocity) along its full-slip direction: the creepage's for Polach and SHE at equal
    C11 = C22 (a circular ellipse has C11 ≠ C22, so only the magnitude is checked for FASTSIM)."""
    a = b = 5e-3
    n, mu = 1e5, 0.3
    for law, s in (("polach", 1e200), ("fastsim", 1e300), ("shen-hedrick-elkins", 1e300),
                   ("polach-2005", 1e200)):
        options = {"slip_velocity": 50.0} if law == "polach-2005" else {}
        fx, fy, _ = creep_forces(law, a, b, n, s, s, 0.0, mu, 8.2e10, 0.28, **options)
        bound = _friction_used(law, mu, {"conditions": "dry", **options}) * n
        assert math.hypot(fx, fy) == pytest.approx(bound, rel=1e-9), law
        assert fx < 0 and fy < 0
        if law in ("polach", "polach-2005"):
            assert fx == pytest.approx(fy, rel=1e-12)


def test_polach_spin_cannot_carry_the_force_above_mu_n():
    """P2005's reduction factors (wet: k_A = 0.3, k_S = 0.1) reduce the creep force but not
    P1999's spin term added to it; at s_y = -5.74e-3 and spin 1.419 1/m on the 8 × 4 mm
    ellipse the resultant reached 1.062 mu N.  Now it is held at mu N (the bound every traction
    distribution obeys), in the direction the law gives."""
    a, b, n, mu = 8e-3, 4e-3, 82e3, 0.3
    fx, fy, _ = creep_forces("polach-2005", a, b, n, 0.0, -5.736e-3, 1.4187, mu, 82e9, 0.28,
                             conditions="wet", slip_velocity=0.0)
    assert math.hypot(fx, fy) == pytest.approx(mu * n, rel=1e-12)
    assert fx == 0.0 and fy < 0  # the spin term -G c^3 C23 phi dominates


def test_fastsim_full_slip_is_not_above_mu_n():
    """The 44 × 44 strip grid's quadrature of the traction bound exceeds N by about 3e-4, and
    the command's creep table showed F/(mu N) = -1.0003 at creepage 0.01; the resultant is held
    at mu N."""
    fx, fy, _ = creep_forces("fastsim", 7.19e-3, 5.41e-3, 1e5, 0.01, 0.0, 0.0, 0.3, 8.2e10, 0.28)
    assert -fx <= 0.3 * 1e5 * (1 + 1e-12)
    assert -fx == pytest.approx(0.3 * 1e5, rel=1e-3)  # full slip (test_fastsim's tolerance)


@pytest.mark.parametrize("law", CREEP_LAWS)
def test_laws_agree_with_the_previous_formulation_in_the_ordinary_range(law):
    """The scaled formulations change nothing in the ordinary range: a sweep of creepages and
    spins on the FASTSIM reference ellipse against the Kalker linear limit and the mu N bound
    (small creepage: slope -G ab C11 within 1e-6, contact.md §3/§4)."""
    a, b, n, mu, g, nu = 8e-3, 4e-3, 82e3, 0.3, 82e9, 0.28
    from locodyn.contact.kalker import kalker_coefficients

    c11 = kalker_coefficients(a / b, nu)[0]
    fx, _, _ = creep_forces(law, a, b, n, 1e-10, 0.0, 0.0, mu, g, nu)
    expected = -g * a * b * c11 * 1e-10
    if law == "polach-2005":
        expected *= (DRY["k_a"] + DRY["k_s"]) / 2  # P2005 initial slope (k_A + k_S)/2
    assert fx == pytest.approx(expected, rel=1e-6)
    sweep = np.linspace(-0.02, 0.02, 41)
    fx, fy, _ = creep_forces(law, a, b, n, sweep, 0.3 * sweep, 0.5, mu, g, nu)
    assert np.all(np.isfinite(fx)) and np.all(np.isfinite(fy))
    if law != "kalker-linear":
        assert np.all(np.hypot(fx, fy) <= mu * n * (1 + 1e-12))
