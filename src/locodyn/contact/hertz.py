"""Hertz normal contact of two elastic bodies with an elliptic contact area.

Gap between the undeformed surfaces ``z = 1/2 (kx x^2 + ky y^2)`` with ``kx``, ``ky`` the sums of
both bodies' principal curvatures [1/m] (so Johnson's A = kx/2, B = ky/2); x is the rolling
direction, a the semi-axis along x, b along y.  Equal materials: E* = G/(1 - nu).

Johnson, *Contact Mechanics*, §4.2, written for the major semi-axis ``am`` (along the direction of
the smaller curvature Amin) and the minor semi-axis ``bm``, with g = bm/am, m = e^2 = 1 - g^2 and
the complete elliptic integrals K(m), E(m):

- curvature ratio  Amax/Amin = ((am/bm)^2 E - K) / (K - E)
- major semi-axis  am^3 = 3 N (K - E) / (2 pi Amin E* e^2)
- peak pressure    p0 = 3 N / (2 pi a b)
- approach         delta = p0 bm K / E*

(K - E)/m is evaluated as R_D(0, 1 - m, 1)/3 (Carlson), which is exact and free of the
cancellation of K - E near a circular contact.

:func:`hertz` is exact but Python.  For compiled right-hand sides, :func:`hertz_table` tabulates
the dimensionless Hertz factors once, and the ``@njit`` kernels :func:`hertz_kernel`,
:func:`hertz_stiffness_kernel` and :func:`hertz_from_approach_kernel` interpolate them (relative
error below :data:`TABLE_RELATIVE_ERROR`).
"""

from __future__ import annotations

import functools
import math
from collections import namedtuple
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq
from scipy.special import ellipkm1, elliprd

from .checks import ContactInputError, array, show
from .kalker import MAX_AXIS_RATIO


def _broadcast(**arrays):
    """The arrays broadcast against each other, or an error naming their shapes."""
    try:
        return np.broadcast_arrays(*arrays.values())
    except ValueError:
        shapes = ", ".join(f"{name} {np.shape(v)}" for name, v in arrays.items())
        raise ContactInputError(f"the arguments' shapes do not broadcast: {shapes}") from None

__all__ = [
    "HertzContact", "HertzTable", "e_star_of", "hertz", "hertz_from_approach_kernel",
    "hertz_inverse", "hertz_kernel", "hertz_stiffness_kernel", "hertz_table",
    "normal_force_from_approach",
]


@dataclass(frozen=True)
class HertzContact:
    """Hertz solution; floats for one contact, arrays for several.

    Attributes
    ----------
    a : semi-axis along the rolling direction x [m]
    b : lateral semi-axis [m]
    max_pressure : peak contact pressure p0 [Pa]
    approach : mutual approach of distant points of the two bodies delta [m]
    """

    a: float | np.ndarray
    b: float | np.ndarray
    max_pressure: float | np.ndarray
    approach: float | np.ndarray


def _elliptic_terms(g):
    """K(m) and D(m) = (K - E)/m for m = 1 - g^2, g = minor/major semi-axis ratio in (0, 1]."""
    g2 = g * g
    return float(ellipkm1(g2)), float(elliprd(0.0, g2, 1.0)) / 3.0


def _curvature_ratio(g):
    """Amax/Amin for semi-axis ratio g = bm/am (Johnson 4.2, rewritten without cancellation)."""
    k, d = _elliptic_terms(g)
    return (k - d) / (g * g * d)


def _axis_ratio_from_curvature_ratio(curvature_ratio):
    """Solve Amax/Amin = curvature_ratio for g = bm/am in (0, 1]."""
    if curvature_ratio <= 1.0 + 1e-14:
        return 1.0
    lower = 0.5
    while _curvature_ratio(lower) < curvature_ratio:
        lower *= 0.5
    return brentq(
        lambda g: _curvature_ratio(g) - curvature_ratio, lower, 1.0, xtol=1e-15, rtol=1e-14
    )


MAX_SEMI_AXIS = 1.0
"""Largest contact semi-axis [m] accepted: wheel–rail contacts are some millimetres; a metre
means a curvature or a modulus in the wrong unit."""
MAX_CURVATURE_RATIO = float(_curvature_ratio(1.0 / MAX_AXIS_RATIO))
"""Largest ratio of the curvature sums: the one giving the most slender ellipse accepted,
semi-axis ratio 1/MAX_AXIS_RATIO (about 1.04e7)."""


def _hertz_one(normal_force, curvature_x, curvature_y, e_star):
    if normal_force == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    a_min = 0.5 * min(curvature_x, curvature_y)
    a_max = 0.5 * max(curvature_x, curvature_y)
    inputs = (f"normal_force = {show(normal_force)} N, curvature_x = {show(curvature_x)} 1/m, "
              f"curvature_y = {show(curvature_y)} 1/m")
    with np.errstate(over="ignore"):
        ratio = a_max / a_min
    if not ratio <= MAX_CURVATURE_RATIO:
        raise ContactInputError(
            f"{inputs}: curvature ratio {ratio:.3g} is above {MAX_CURVATURE_RATIO:.3g}, "
            f"the contact ellipse would be more slender than 1:{MAX_AXIS_RATIO:g}")
    g = _axis_ratio_from_curvature_ratio(ratio)
    k, d = _elliptic_terms(g)
    # logarithms: the inputs' products may leave the float range even where the result is sane
    log_major = (math.log(3.0 * d / (2.0 * math.pi)) + math.log(normal_force) - math.log(a_min)
                 - math.log(e_star)) / 3.0
    if log_major > math.log(MAX_SEMI_AXIS):
        raise ContactInputError(
            f"{inputs}: the contact semi-axis would be {math.exp(min(log_major, 700.0)):.3g} m, "
            f"above {MAX_SEMI_AXIS:g} m — not a wheel–rail contact (units?)")
    log_minor = math.log(g) + log_major
    log_pressure = math.log(3.0 / (2.0 * math.pi)) + math.log(normal_force) - log_major - log_minor
    log_approach = log_pressure + log_minor + math.log(k) - math.log(e_star)
    if max(log_pressure, log_approach) > 700.0 or min(log_major, log_minor) < -700.0:
        raise ContactInputError(f"{inputs}: the contact's size or pressure is outside the range "
                                f"of floating-point numbers — not a wheel–rail contact")
    major, minor = math.exp(log_major), math.exp(log_minor)
    max_pressure, approach = math.exp(log_pressure), math.exp(log_approach)
    # the major axis lies along the direction of the smaller curvature
    if curvature_x <= curvature_y:
        return major, minor, max_pressure, approach
    return minor, major, max_pressure, approach


def _material(shear_modulus, poisson_ratio):
    g = array("shear_modulus", shear_modulus, minimum=0.0, strict_minimum=True, unit="Pa")
    nu = array("poisson_ratio", poisson_ratio, minimum=-1.0, maximum=0.5, strict_minimum=True)
    return g / (1.0 - nu)


def _pack(values, shape):
    if shape == ():
        return tuple(float(v[0]) for v in values)
    return tuple(np.asarray(v).reshape(shape) for v in values)


def hertz(normal_force, curvature_x, curvature_y, shear_modulus, poisson_ratio) -> HertzContact:
    """Hertz contact ellipse, peak pressure and approach for a given normal force.

    Parameters
    ----------
    normal_force : normal force N [N], >= 0 (0 gives a point contact with zero values)
    curvature_x : sum of both bodies' curvatures in the rolling direction [1/m], > 0
    curvature_y : sum of both bodies' lateral curvatures [1/m], > 0
    shear_modulus : G [Pa] of both bodies, > 0
    poisson_ratio : nu [1] of both bodies, -1 < nu <= 0.5

    Scalars or arrays (broadcast against each other); a loop, not for the hot path.
    """
    force = array("normal_force", normal_force, minimum=0.0, unit="N")
    kx = array("curvature_x", curvature_x, minimum=0.0, strict_minimum=True, unit="1/m")
    ky = array("curvature_y", curvature_y, minimum=0.0, strict_minimum=True, unit="1/m")
    e_star = _material(shear_modulus, poisson_ratio)
    arrays = _broadcast(force=force, curvature_x=kx, curvature_y=ky, elastic_modulus=e_star)
    shape = arrays[0].shape
    flat = [np.ravel(x) for x in arrays]
    results = np.array([_hertz_one(*row) for row in zip(*flat)]).T
    return HertzContact(*_pack(results, shape))


def hertz_inverse(a, b, normal_force, shear_modulus, poisson_ratio):
    """Curvature sums (curvature_x, curvature_y) [1/m] that give semi-axes a, b [m] under N [N].

    Inverse of :func:`hertz` for a prescribed contact ellipse (a along x); N > 0.
    """
    semi_a = array("a", a, minimum=0.0, strict_minimum=True, maximum=MAX_SEMI_AXIS, unit="m")
    semi_b = array("b", b, minimum=0.0, strict_minimum=True, maximum=MAX_SEMI_AXIS, unit="m")
    force = array("normal_force", normal_force, minimum=0.0, strict_minimum=True, unit="N")
    e_star = _material(shear_modulus, poisson_ratio)
    arrays = _broadcast(a=semi_a, b=semi_b, normal_force=force, elastic_modulus=e_star)
    shape = arrays[0].shape
    out = []
    for sa, sb, n, es in zip(*[np.ravel(x) for x in arrays]):
        major, minor = max(sa, sb), min(sa, sb)
        g = minor / major
        if g < 1.0 / MAX_AXIS_RATIO:
            raise ContactInputError(f"a = {show(sa)} m, b = {show(sb)} m: the ellipse is more "
                                    f"slender than 1:{MAX_AXIS_RATIO:g}")
        _, d = _elliptic_terms(g)
        a_min = 3.0 * n * d / (2.0 * math.pi * es * major**3)
        a_max = _curvature_ratio(g) * a_min
        # the direction of the major axis carries the smaller curvature
        a_x, a_y = (a_min, a_max) if sa >= sb else (a_max, a_min)
        if not (np.isfinite(a_x) and np.isfinite(a_y) and a_x > 0.0 and a_y > 0.0):
            raise ContactInputError(f"a = {show(sa)} m, b = {show(sb)} m, normal_force = "
                                    f"{show(n)} N: the curvatures are outside the range of "
                                    f"floating-point numbers")
        out.append((2.0 * a_x, 2.0 * a_y))
    return _pack(np.array(out).T, shape)


def normal_force_from_approach(approach, curvature_x, curvature_y, shear_modulus, poisson_ratio):
    """Normal force N [N] that produces the approach delta [m]; 0 for delta <= 0 (no contact).

    Uses delta proportional to N^(2/3) at fixed curvatures: N = (delta / delta(1 N))^(3/2).
    """
    delta = array("approach", approach, unit="m")
    unit = hertz(1.0, curvature_x, curvature_y, shear_modulus, poisson_ratio).approach
    delta, unit = _broadcast(approach=delta, unit_approach=np.asarray(unit, dtype=float))
    force = np.where(delta > 0.0, np.maximum(delta, 0.0) / unit, 0.0) ** 1.5
    return float(force) if force.ndim == 0 else force


def e_star_of(shear_modulus, poisson_ratio):
    """Contact modulus E* [Pa] of two bodies of one material: E* = G / (1 - nu).

    From 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2 with E = 2 G (1 + nu) for both bodies.

    Parameters
    ----------
    shear_modulus : G [Pa], > 0
    poisson_ratio : nu [1], -1 < nu <= 0.5

    A float for scalars, an array for arrays (broadcast against each other).
    """
    g = array("shear_modulus", shear_modulus, minimum=0.0, strict_minimum=True, unit="Pa")
    nu = array("poisson_ratio", poisson_ratio, minimum=-1.0, maximum=0.5, strict_minimum=True)
    g, nu = _broadcast(shear_modulus=g, poisson_ratio=nu)
    e_star = g / (1.0 - nu)
    return float(e_star) if e_star.ndim == 0 else e_star


# ---- compiled kernels: a cubic spline of the dimensionless factors in u = ln(Amax/Amin) ----
#
# With Amin = min(kx, ky)/2 and s = (3 N / (2 pi Amin E*))^(1/3), Johnson §4.2 gives
#   am = s D^(1/3),  bm = g am,  delta = 3 N K / (2 pi E* am) = Amin s^2 K D^(-1/3).
# The table holds three factors that vary slowly with u (slender ellipses have D ~ ln(4/g) ~ u/2,
# so like small powers of u), so a cubic in u keeps a small *relative* error over the range:
#   F_a = D^(1/3),  F_b = g D^(1/3) e^(u/2),  F_delta = K D^(-1/3),
# where e^(u/2) takes out the trend g ~ (r D)^(-1/2) of slender ellipses (r = Amax/Amin) and is
# put back as sqrt(Amin/Amax), a square root instead of an exponential.  Then
#   am = s F_a,  bm = s F_b sqrt(Amin/Amax),  delta = Amin s^2 F_delta,
# and at fixed curvatures, for an approach delta (q = sqrt(delta/Amin), s = q / sqrt(F_delta)):
#   N = (2 pi E*/3) delta q F_delta^(-3/2),  am = q F_a / sqrt(F_delta).
# Both directions use the same three values, so force -> approach -> force is exact to rounding.

TABLE_INTERVALS = 128
"""Intervals of the table's uniform grid in u = ln(Amax/Amin) over [0, ln MAX_CURVATURE_RATIO]
(step 0.126, 129 nodes, 12 kB of coefficients).  The spline's error falls as step^4; the worst
relative error of any kernel result, sampled on 32 points per interval against the exact
solution, is 1.9e-6 with 32 intervals, 1.2e-7 with 64, 7.5e-9 with 128 and 4.7e-10 with 256.
128 puts it two orders of magnitude below the 1e-6 asked of the kernels, so they stand in for
:func:`hertz` at any tolerance an integrator is run with."""

TABLE_RELATIVE_ERROR = 1e-8
"""Bound [1] on the relative interpolation error of every result of the kernels (a, b, approach,
normal force, stiffness) against :func:`hertz` at the same inputs, from the factors' errors
sampled on 32 points of every interval (test_hertz_kernel.py).  The worst measured is 7.5e-9
(the minor semi-axis at Amax/Amin = 1.07); the approach 3.0e-9, force and stiffness 4.5e-9.
Sampling 128 instead of 32 points per interval moves the worst by 0.1 %."""

# The factors' slopes dF/du at u = 0, from the series K = pi/2 (1 + m/4 + ...),
# E = pi/2 (1 - m/4 - ...): Amax/Amin = 1 + 3m/4 + O(m^2), D = pi/4 (1 + 3m/8 + ...) and
# g^2 = 1 - m, so with u = 3m/4 + O(m^2): ln F_a = u/6, ln F_b = -2u/3 + u/6 + u/2 = 0,
# ln F_delta = u/3 - u/6 = u/6.  Clamping the spline's end slopes to these cuts its error at
# the circular end about tenfold against a free end.
_LOG_SLOPES_AT_CIRCLE = np.array([1.0 / 6.0, 0.0, 1.0 / 6.0])

HertzTable = namedtuple("HertzTable", ["log_ratio_step", "max_curvature_ratio", "coefficients"])
HertzTable.__doc__ = """Table of the Hertz kernels (from :func:`hertz_table`).

log_ratio_step : grid step h in u = ln(Amax/Amin) [1]
max_curvature_ratio : the ratio Amax/Amin at the table's end [1] (:data:`MAX_CURVATURE_RATIO`)
coefficients : (TABLE_INTERVALS, 3, 4) float64; on interval i, factor q (F_a, F_b, F_delta of
    the module's comment) is ((c0 t + c1) t + c2) t + c3 with t = u - i h
"""


def _factors(log_ratio):
    """Exact (F_a, F_b, F_delta) at u = ln(Amax/Amin), from the functions :func:`hertz` uses."""
    g = _axis_ratio_from_curvature_ratio(math.exp(log_ratio))
    k, d = _elliptic_terms(g)
    cube_root_d = d ** (1.0 / 3.0)
    return cube_root_d, g * cube_root_d * math.exp(0.5 * log_ratio), k / cube_root_d


@functools.cache
def hertz_table() -> HertzTable:
    """The table for the compiled Hertz kernels, built once (some ms) and shared.

    A cubic spline (scipy's ``CubicSpline``; end slopes at the circular contact from the series
    of K and E, not-a-knot at the slender end) through the exact factors of :func:`hertz` at
    ``TABLE_INTERVALS + 1`` ratios Amax/Amin spaced evenly in logarithm from 1 to
    :data:`MAX_CURVATURE_RATIO`.  Its arrays are read-only.
    """
    log_max = math.log(MAX_CURVATURE_RATIO)
    nodes = np.linspace(0.0, log_max, TABLE_INTERVALS + 1)
    values = np.array([_factors(u) for u in nodes])
    spline = CubicSpline(nodes, values, axis=0,
                         bc_type=((1, _LOG_SLOPES_AT_CIRCLE * values[0]), "not-a-knot"))
    coefficients = np.ascontiguousarray(np.transpose(spline.c, (1, 2, 0)))
    coefficients.flags.writeable = False
    return HertzTable(log_max / TABLE_INTERVALS, MAX_CURVATURE_RATIO, coefficients)


@njit(cache=True)
def _table_factors(curvature_x, curvature_y, table):
    """(Amin [1/m], F_a, F_b sqrt(Amin/Amax), F_delta, whether x carries the major axis) for
    curvature sums whose larger one is > 0.  A ratio beyond the table, or a smaller sum <= 0,
    is clamped to the table's end ratio at the same larger sum."""
    if curvature_x <= curvature_y:
        k_min, k_max, x_major = curvature_x, curvature_y, True
    else:
        k_min, k_max, x_major = curvature_y, curvature_x, False
    max_ratio = table.max_curvature_ratio
    if not k_min * max_ratio > k_max:
        k_min = k_max / max_ratio
    ratio = k_max / k_min
    c = table.coefficients
    step = table.log_ratio_step
    u = math.log(ratio)
    i = min(int(u / step), c.shape[0] - 1)
    t = u - i * step
    f_a = ((c[i, 0, 0] * t + c[i, 0, 1]) * t + c[i, 0, 2]) * t + c[i, 0, 3]
    f_b = ((c[i, 1, 0] * t + c[i, 1, 1]) * t + c[i, 1, 2]) * t + c[i, 1, 3]
    f_d = ((c[i, 2, 0] * t + c[i, 2, 1]) * t + c[i, 2, 2]) * t + c[i, 2, 3]
    return 0.5 * k_min, f_a, f_b / math.sqrt(ratio), f_d, x_major


@njit(cache=True)
def _not_a_contact(load, curvature_x, curvature_y, e_star):
    """True for NaN in any argument or a curvature sum that is not finite (which would leave
    the table's index undefined)."""
    return load != load or e_star != e_star or not (
        math.isfinite(curvature_x) and math.isfinite(curvature_y))


@njit(cache=True)
def _undefined(curvature_x, curvature_y, e_star):
    """True where no elliptic contact exists: no positive curvature sum, or E* <= 0."""
    return not (e_star > 0.0 and (curvature_x > 0.0 or curvature_y > 0.0))


@njit(cache=True)
def hertz_kernel(normal_force, curvature_x, curvature_y, e_star, table):
    """Hertz semi-axes and approach for a normal force, from compiled code.

    .. math:: a_m = s D^{1/3},\\quad b_m = s\\,g\\,D^{1/3},\\quad
              \\delta = \\frac{3 N K}{2 \\pi E^* a_m},\\quad
              s = \\left(\\frac{3 N}{2 \\pi A_{min} E^*}\\right)^{1/3}

    (Johnson, *Contact Mechanics*, §4.2; A_min = min(kx, ky)/2, the major semi-axis a_m along
    the direction of the smaller curvature; g, K, D = (K - E)/m from ``table``).

    Parameters
    ----------
    normal_force : N [N]; <= 0 gives (0, 0, 0)
    curvature_x, curvature_y : sums of both bodies' principal curvatures in the rolling and the
        lateral direction [1/m], as in :func:`hertz`
    e_star : contact modulus E* [Pa] (:func:`e_star_of`)
    table : :func:`hertz_table`

    Returns
    -------
    (a, b, approach) : semi-axis along x [m], along y [m], mutual approach delta [m]; within
    :data:`TABLE_RELATIVE_ERROR` of :func:`hertz`.

    Never raises.  A ratio of the curvature sums above the table's (:data:`MAX_CURVATURE_RATIO`),
    or a smaller sum <= 0 (a conformal contact), gives the contact at the table's end ratio with
    the same larger sum, which joins the exact solution continuously.  NaN in any argument, or an
    infinite curvature sum, gives NaN; so do both sums <= 0 or E* <= 0 (no elliptic contact
    exists) with a positive force.
    """
    nan = math.nan
    if _not_a_contact(normal_force, curvature_x, curvature_y, e_star):
        return nan, nan, nan
    if normal_force <= 0.0:
        return 0.0, 0.0, 0.0
    if _undefined(curvature_x, curvature_y, e_star):
        return nan, nan, nan
    a_min, f_a, f_b, f_d, x_major = _table_factors(curvature_x, curvature_y, table)
    s = np.cbrt(3.0 * normal_force / (2.0 * math.pi * a_min * e_star))
    major = s * f_a
    minor = s * f_b
    approach = a_min * s * s * f_d
    if x_major:
        return major, minor, approach
    return minor, major, approach


@njit(cache=True)
def hertz_stiffness_kernel(curvature_x, curvature_y, e_star, table):
    """Hertz constant C_h [N/m^1.5] of N = C_h delta^1.5 at these curvature sums.

    .. math:: C_h = \\frac{2 \\pi E^*}{3 \\sqrt{A_{min}}}\\,
              \\left(\\frac{D^{1/3}}{K}\\right)^{3/2}

    from delta = 3 N K / (2 pi E* a_m) and a_m^3 = 3 N D / (2 pi A_min E*) (Johnson §4.2).
    Arguments and clamping as :func:`hertz_kernel`; NaN where it gives NaN.
    """
    if _not_a_contact(0.0, curvature_x, curvature_y, e_star) or \
            _undefined(curvature_x, curvature_y, e_star):
        return math.nan
    a_min, _, _, f_d, _ = _table_factors(curvature_x, curvature_y, table)
    return 2.0 * math.pi * e_star / (3.0 * f_d * math.sqrt(f_d * a_min))


@njit(cache=True)
def hertz_from_approach_kernel(approach, curvature_x, curvature_y, e_star, table):
    """Hertz normal force and semi-axes for a mutual approach (penetration), in one lookup.

    .. math:: N = C_h \\delta^{3/2},\\quad a_m = \\sqrt{\\delta / A_{min}}\\,
              D^{1/3} \\left(\\frac{D^{1/3}}{K}\\right)^{1/2},\\quad b_m = g\\,a_m

    (the inverse of :func:`hertz_kernel` at fixed curvatures; Johnson §4.2).

    Parameters
    ----------
    approach : mutual approach delta [m]; <= 0 (no contact) gives (0, 0, 0)
    curvature_x, curvature_y, e_star, table : as :func:`hertz_kernel`

    Returns
    -------
    (normal_force, a, b) : [N], semi-axis along x [m], along y [m]; clamping and NaN as
    :func:`hertz_kernel`.
    """
    nan = math.nan
    if _not_a_contact(approach, curvature_x, curvature_y, e_star):
        return nan, nan, nan
    if approach <= 0.0:
        return 0.0, 0.0, 0.0
    if _undefined(curvature_x, curvature_y, e_star):
        return nan, nan, nan
    a_min, f_a, f_b, f_d, x_major = _table_factors(curvature_x, curvature_y, table)
    q = math.sqrt(approach / a_min)
    root_f_d = math.sqrt(f_d)
    force = 2.0 * math.pi * e_star / 3.0 * approach * q / (f_d * root_f_d)
    major = q * f_a / root_f_d
    minor = q * f_b / root_f_d
    if x_major:
        return force, major, minor
    return force, minor, major
