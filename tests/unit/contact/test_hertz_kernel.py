"""Compiled Hertz kernels (a table of the dimensionless factors) against the exact solution.

References: the exact :func:`hertz` (Johnson, *Contact Mechanics* §4.2, scipy's elliptic integrals
and a root finder); Johnson's closed forms for a circular contact (eqs. 4.22-4.24); CONTACT's
printed Hertz cases (reference/contact.md §2).

Tolerances: the table's interpolation error is bounded by TABLE_RELATIVE_ERROR (1e-8, worst
measured 7.5e-9; test_table_error_below_its_bound samples every interval), and :func:`hertz`
itself is exact to about 1e-11 (its root finder's tolerance on the semi-axis ratio), so the
kernels must agree with it to TABLE_RELATIVE_ERROR.  Where the kernels are compared with
themselves (round trip, scaling, symmetry) the spline values cancel and only rounding is left.
"""

import math

import numpy as np
import pytest
from numba import njit

from locodyn.contact.checks import ContactInputError
from locodyn.contact.hertz import (
    MAX_CURVATURE_RATIO,
    TABLE_INTERVALS,
    TABLE_RELATIVE_ERROR,
    _factors,
    e_star_of,
    hertz,
    hertz_from_approach_kernel,
    hertz_inverse,
    hertz_kernel,
    hertz_stiffness_kernel,
    hertz_table,
)

G = 82e9
NU = 0.28
E_STAR = G / (1 - NU)
TABLE = hertz_table()
ROUNDING = 1e-13  # a few tens of ulps: cube roots, square roots and divisions of one value


def random_contacts(count, seed):
    """Curvature sums across the whole accepted ratio range (ln-uniform from 1 to the table's
    end), the smaller sum ln-uniform in 0.05-50 1/m, either direction the smaller; loads
    ln-uniform in 1-200 kN; plus the two ends of the range."""
    rng = np.random.default_rng(seed)
    smaller = np.exp(rng.uniform(math.log(0.05), math.log(50.0), count))
    ratio = np.exp(rng.uniform(0.0, math.log(MAX_CURVATURE_RATIO), count))
    ratio[:2] = 1.0, MAX_CURVATURE_RATIO
    larger = smaller * ratio
    swap = rng.random(count) < 0.5
    kx, ky = np.where(swap, larger, smaller), np.where(swap, smaller, larger)
    force = np.exp(rng.uniform(math.log(1e3), math.log(200e3), count))
    return force, kx, ky


def test_table_error_below_its_bound():
    """Every interval sampled at 32 points (the error is a smooth bump per interval: 128 points
    change its maximum by 0.1 %) against the exact factors, for every result a kernel forms of
    them: F_a, F_b, F_delta (force in); F_delta^-1.5 (force from an approach, stiffness);
    F_a / F_delta^0.5 and F_b / F_delta^0.5 (semi-axes from an approach)."""
    step, c = TABLE.log_ratio_step, TABLE.coefficients
    u = ((np.arange(TABLE_INTERVALS)[:, None] + (np.arange(32) + 0.5) / 32) * step).ravel()
    i = (u / step).astype(int)
    t = (u - i * step)[:, None]
    table = ((c[i, :, 0] * t + c[i, :, 1]) * t + c[i, :, 2]) * t + c[i, :, 3]
    exact = np.array([_factors(x) for x in u])

    def results(f):
        return np.column_stack([f, f[:, 2] ** -1.5, f[:, :2] / np.sqrt(f[:, 2:])])

    assert np.abs(results(table) / results(exact) - 1).max() < TABLE_RELATIVE_ERROR


def test_table_is_built_once_and_read_only():
    assert hertz_table() is TABLE
    assert TABLE.coefficients.shape == (TABLE_INTERVALS, 3, 4)
    assert TABLE.max_curvature_ratio == MAX_CURVATURE_RATIO
    with pytest.raises(ValueError):
        TABLE.coefficients[0, 0, 0] = 0.0


def test_kernel_matches_exact_hertz():
    force, kx, ky = random_contacts(1500, seed=1)
    exact = hertz(force, kx, ky, G, NU)
    kernel = np.array([hertz_kernel(n, x, y, E_STAR, TABLE) for n, x, y in zip(force, kx, ky)])
    np.testing.assert_allclose(kernel[:, 0], exact.a, rtol=TABLE_RELATIVE_ERROR, atol=0)
    np.testing.assert_allclose(kernel[:, 1], exact.b, rtol=TABLE_RELATIVE_ERROR, atol=0)
    np.testing.assert_allclose(kernel[:, 2], exact.approach, rtol=TABLE_RELATIVE_ERROR, atol=0)


def test_approach_kernels_match_exact_hertz():
    """Force from the exact approach, ellipse, and C_h = N / delta^1.5 of the exact solution."""
    force, kx, ky = random_contacts(1500, seed=2)
    exact = hertz(force, kx, ky, G, NU)
    kernel = np.array([hertz_from_approach_kernel(d, x, y, E_STAR, TABLE)
                       for d, x, y in zip(exact.approach, kx, ky)])
    np.testing.assert_allclose(kernel[:, 0], force, rtol=TABLE_RELATIVE_ERROR, atol=0)
    np.testing.assert_allclose(kernel[:, 1], exact.a, rtol=TABLE_RELATIVE_ERROR, atol=0)
    np.testing.assert_allclose(kernel[:, 2], exact.b, rtol=TABLE_RELATIVE_ERROR, atol=0)
    stiffness = [hertz_stiffness_kernel(x, y, E_STAR, TABLE) for x, y in zip(kx, ky)]
    np.testing.assert_allclose(stiffness, force / exact.approach**1.5,
                               rtol=TABLE_RELATIVE_ERROR, atol=0)


def test_round_trip_approach_force_approach():
    """approach -> (force, a, b) -> hertz_kernel -> (a, b, approach): the same table values, so
    only rounding separates them."""
    _, kx, ky = random_contacts(300, seed=3)
    approaches = np.exp(np.random.default_rng(4).uniform(math.log(1e-6), math.log(2e-4), 300))
    for delta, x, y in zip(approaches, kx, ky):
        force, a, b = hertz_from_approach_kernel(delta, x, y, E_STAR, TABLE)
        assert hertz_kernel(force, x, y, E_STAR, TABLE) == pytest.approx((a, b, delta),
                                                                          rel=ROUNDING)
        stiffness = hertz_stiffness_kernel(x, y, E_STAR, TABLE)
        assert stiffness * delta**1.5 == pytest.approx(force, rel=ROUNDING)


@pytest.mark.parametrize("radius", [0.01, 0.3, 10.0])
def test_circular_contact_matches_sphere_formulas(radius):
    """Equal curvature sums k: gap z = k r^2 / 2 = r^2 / (2R), so R = 1/k is Johnson's relative
    radius 1/R = 1/R1 + 1/R2 (eq. 4.22), not 2/k (that would be the sum of Johnson's A and B).
    Then a^3 = 3NR/(4E*), delta = a^2/R (eq. 4.23), N = (4/3) E* R^(1/2) delta^(3/2) (eq. 4.24).
    The table's first node is the circular contact itself, so only rounding remains."""
    force, k = 50e3, 1.0 / radius
    a = (3 * force * radius / (4 * E_STAR)) ** (1 / 3)
    assert hertz_kernel(force, k, k, E_STAR, TABLE) == pytest.approx((a, a, a**2 / radius),
                                                                     rel=ROUNDING)
    assert hertz_stiffness_kernel(k, k, E_STAR, TABLE) == pytest.approx(
        4 / 3 * E_STAR * math.sqrt(radius), rel=ROUNDING)
    assert hertz_from_approach_kernel(a**2 / radius, k, k, E_STAR, TABLE) == pytest.approx(
        (force, a, a), rel=ROUNDING)


def test_force_grows_as_approach_to_the_power_one_and_a_half():
    """At fixed curvatures N = C_h delta^1.5 exactly, a, b ~ delta^1/2 (and delta ~ N^(2/3))."""
    for kx, ky in [(2.2, 0.9), (2.2, 60.0), (1e-3, 5.0)]:
        f1 = hertz_from_approach_kernel(2e-5, kx, ky, E_STAR, TABLE)
        f4 = hertz_from_approach_kernel(8e-5, kx, ky, E_STAR, TABLE)
        assert (f4[0] / f1[0], f4[1] / f1[1], f4[2] / f1[2]) == pytest.approx((8, 2, 2),
                                                                            rel=ROUNDING)
        n1 = hertz_kernel(10e3, kx, ky, E_STAR, TABLE)
        n8 = hertz_kernel(80e3, kx, ky, E_STAR, TABLE)
        assert (n8[0] / n1[0], n8[1] / n1[1], n8[2] / n1[2]) == pytest.approx((2, 2, 4),
                                                                            rel=ROUNDING)


def test_swapping_curvatures_swaps_axes():
    a, b, delta = hertz_kernel(80e3, 1.6, 0.56, E_STAR, TABLE)
    assert hertz_kernel(80e3, 0.56, 1.6, E_STAR, TABLE) == (b, a, delta)
    force, a, b = hertz_from_approach_kernel(1e-4, 1.6, 0.56, E_STAR, TABLE)
    assert hertz_from_approach_kernel(1e-4, 0.56, 1.6, E_STAR, TABLE) == (force, b, a)


@pytest.mark.parametrize("value", [0.0, -0.0, -1.0, -math.inf])
def test_no_force_or_no_approach_gives_zeros(value):
    assert hertz_kernel(value, 1.6, 0.56, E_STAR, TABLE) == (0.0, 0.0, 0.0)
    assert hertz_from_approach_kernel(value * 1e-6, 1.6, 0.56, E_STAR, TABLE) == (0.0, 0.0, 0.0)


@pytest.mark.parametrize("position", range(4))
def test_nan_propagates(position):
    for first in (1e4, 0.0):  # NaN wins over the zero of an absent contact
        args = [first, 1.6, 0.56, E_STAR]
        args[position] = math.nan
        assert all(math.isnan(v) for v in hertz_kernel(*args, TABLE))
        assert all(math.isnan(v) for v in hertz_from_approach_kernel(*args, TABLE))
        if position > 0:
            assert math.isnan(hertz_stiffness_kernel(*args[1:], TABLE))


def test_ratio_beyond_the_table_is_clamped_to_its_end():
    """A smaller sum below larger/MAX_CURVATURE_RATIO, zero or negative (a conformal contact)
    gives the exact contact at the end ratio with the same larger sum; continuous there."""
    force, ky = 20e3, 200.0  # a semi-axis below hertz()'s 1 m limit at the end ratio
    end = ky / MAX_CURVATURE_RATIO
    exact = hertz(force, end, ky, G, NU)
    for kx in (end, end * 0.5, 0.0, -3.0):
        assert hertz_kernel(force, kx, ky, E_STAR, TABLE) == pytest.approx(
            (exact.a, exact.b, exact.approach), rel=TABLE_RELATIVE_ERROR)
        assert hertz_stiffness_kernel(kx, ky, E_STAR, TABLE) == pytest.approx(
            force / exact.approach**1.5, rel=TABLE_RELATIVE_ERROR)
        assert hertz_from_approach_kernel(exact.approach, ky, kx, E_STAR, TABLE) == pytest.approx(
            (force, exact.b, exact.a), rel=TABLE_RELATIVE_ERROR)
    inside = hertz(force, end * (1 + 1e-9), ky, G, NU)
    assert hertz_kernel(force, end * (1 + 1e-9), ky, E_STAR, TABLE)[0] == pytest.approx(
        inside.a, rel=TABLE_RELATIVE_ERROR)


@pytest.mark.parametrize("kx, ky, e_star", [(0.0, 0.0, E_STAR), (-1.0, -2.0, E_STAR),
                                            (1.6, 0.56, 0.0), (1.6, 0.56, -E_STAR),
                                            (math.inf, 0.56, E_STAR), (1.6, -math.inf, E_STAR)])
def test_no_elliptic_contact_gives_nan(kx, ky, e_star):
    """No positive curvature sum or no positive modulus: no Hertz contact exists; an infinite
    curvature sum has no place in the table."""
    assert all(math.isnan(v) for v in hertz_kernel(1e4, kx, ky, e_star, TABLE))
    assert all(math.isnan(v) for v in hertz_from_approach_kernel(1e-5, kx, ky, e_star, TABLE))
    assert math.isnan(hertz_stiffness_kernel(kx, ky, e_star, TABLE))


def test_contact_traction_curve_case():
    """CONTACT traction-curve case (reference/contact.md §2, row 1): N = 106 700 N,
    A = 0.8000e-3 /mm, B = 0.2814e-3 /mm, G = 82 000 MPa, nu = 0.28 -> a = 6.304 mm,
    b = 12.61 mm, p0 = 641.0 MPa, approach 0.07651 mm.  One unit of the last printed digit
    (as tests/validation/test_contact_reference_values.py)."""
    force = 106_700.0
    a, b, delta = hertz_kernel(force, 2 * 0.8000e3 * 1e-3, 2 * 0.2814e3 * 1e-3,
                               e_star_of(G, NU), TABLE)
    assert a * 1e3 == pytest.approx(6.304, abs=1e-3)
    assert b * 1e3 == pytest.approx(12.61, abs=1e-2)
    assert 3 * force / (2 * math.pi * a * b) * 1e-6 == pytest.approx(641.0, abs=0.1)
    assert delta * 1e3 == pytest.approx(0.07651, abs=1e-5)


def test_contact_fastsim_case():
    """CONTACT examples/fastsim (contact.md §2, row 2): the curvatures that give a = 8 mm,
    b = 4 mm under 82 kN give them back, with approach 0.09266 mm (one unit of the last digit)."""
    kx, ky = hertz_inverse(8e-3, 4e-3, 82_000.0, G, NU)
    a, b, delta = hertz_kernel(82_000.0, kx, ky, E_STAR, TABLE)
    assert (a, b) == pytest.approx((8e-3, 4e-3), rel=TABLE_RELATIVE_ERROR)
    assert delta * 1e3 == pytest.approx(0.09266, abs=1e-5)
    force, a, b = hertz_from_approach_kernel(delta, kx, ky, E_STAR, TABLE)
    assert (force, a, b) == pytest.approx((82_000.0, 8e-3, 4e-3), rel=TABLE_RELATIVE_ERROR)


@njit
def _wheelset_contacts(approach, curvature_x, curvature_y, e_star, table, out):
    for i in range(approach.size):
        out[i] = hertz_from_approach_kernel(approach[i], curvature_x[i], curvature_y[i],
                                            e_star, table)


def test_kernels_are_callable_from_compiled_code():
    """The kernels' purpose: a compiled loop over the contact points (table as one argument)."""
    approach = np.array([5e-5, 0.0, 1e-4, -1e-5])
    kx, ky = np.array([2.2, 2.2, 2.0, 2.2]), np.array([0.9, 0.9, 40.0, 1.0])
    out = np.empty((4, 3))
    _wheelset_contacts(approach, kx, ky, E_STAR, TABLE, out)
    for row, d, x, y in zip(out, approach, kx, ky):
        assert tuple(row) == hertz_from_approach_kernel(d, x, y, E_STAR, TABLE)
    assert out[0, 0] > 0 and tuple(out[1]) == (0, 0, 0) and tuple(out[3]) == (0, 0, 0)


def test_e_star_of():
    """E* = G/(1 - nu), i.e. E/(2(1 - nu^2)) with E = 2G(1 + nu) for two equal bodies."""
    young = 2 * G * (1 + NU)
    assert e_star_of(G, NU) == pytest.approx(young / (2 * (1 - NU**2)), rel=1e-15)
    assert isinstance(e_star_of(G, NU), float)
    np.testing.assert_allclose(e_star_of([G, 2 * G], NU), [E_STAR, 2 * E_STAR], rtol=1e-15)
    with pytest.raises(ContactInputError, match="poisson_ratio"):
        e_star_of(G, 0.6)
    with pytest.raises(ContactInputError, match="shear_modulus"):
        e_star_of(-G, NU)
