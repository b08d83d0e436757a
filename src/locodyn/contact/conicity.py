"""Equivalent conicity by the kinematic-oscillation method of EN 15302.

The rolling-radius difference Δr(y) = r_left − r_right is tabulated on a fine lateral grid
(``resolution``, default 0.01 mm) and interpolated linearly.  A wheelset rolling without
slip follows Klingel's kinematic equation along the track, y'' = −Δr(y) / (e r0) (x the
distance run, e the lateral distance between the contact points of the centred wheelset, r0
the nominal wheel radius).  It is integrated with ``scipy.integrate.solve_ivp`` from a turning
point of amplitude ŷ; the wavelength λ is the distance between two successive maxima, and the
equivalent conicity is the cone angle of the linear profile pair with the same wavelength:
tan γe = 2 e r0 (π/λ)².  (The result does not depend on e·r0: rescaling x absorbs it.)

For a profile pair that is not symmetric, the oscillation is centred on the equilibrium
Δr(y0) = 0 and ŷ is half the peak-to-peak amplitude; the turning points are matched through
the potential S(y) = ∫ Δr dy (energy conservation) before the integration.

Geometry: by default each wheel is lowered onto its own rail with the wheelset level
(``constrain_roll=False``): this reproduces the Δr functions tabulated in EN 15302 for its
reference cases (E1: to 0.04 mm rms); the rigid wheelset's roll coupling
(``constrain_roll=True``) shifts the E1 conicities by up to +0.03.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq

from .checks import ContactInputError, array, flag, number, work_limit
from .geometry import QUANTITY_INDEX, solve_wheelset
from .mounting import MountedWheelset, Mounting, mount
from .spline import DEFAULT_SPACING

DEFAULT_RESOLUTION = 1.0e-5
"""Lateral step of the tabulated Δr function [m]."""
MIN_RESOLUTION = 1.0e-6
"""Finest Δr step [m]: EN 15302 tabulates Δr at 0.01 mm and the profiles are smoothed to 0.3 µm,
so 1 µm resolves Δr far beyond the profiles' accuracy; the largest amplitude then needs some
80 000 wheelset positions (under a minute)."""
MAX_AMPLITUDE = 0.02
"""Largest amplitude [m]: flange contact limits the wheelset's excursion to about 10 mm."""
MAX_AMPLITUDES = 1000
"""Most amplitudes per call (each integrates one oscillation)."""


def _amplitudes(amplitudes, maximum):
    amps = np.atleast_1d(array("amplitudes", amplitudes, minimum=0.0, strict_minimum=True,
                               maximum=maximum, unit="m"))
    if amps.ndim != 1:
        raise ContactInputError(f"amplitudes must be a number or a 1-d array, got shape "
                                f"{amps.shape}")
    work_limit("amplitudes: number of amplitudes", amps.size, MAX_AMPLITUDES,
               "each integrates one oscillation")
    return amps


@dataclass(frozen=True)
class ConicityResult:
    """Equivalent conicity per amplitude with what it was computed from.

    ``amplitude`` ŷ [m]; ``conicity`` tan γe [1]; ``wavelength`` λ [m]; ``lateral_displacement``
    [m] and ``rolling_radius_difference`` [m] the tabulated Δr function; ``contact_distance`` e
    [m] and ``nominal_radius`` r0 [m]; ``equilibrium`` y0 [m] where Δr = 0.
    """

    amplitude: np.ndarray
    conicity: np.ndarray
    wavelength: np.ndarray
    lateral_displacement: np.ndarray
    rolling_radius_difference: np.ndarray
    contact_distance: float
    nominal_radius: float
    equilibrium: float
    wheelset: MountedWheelset | None = None
    """The mounted wheelset it was computed for (None for a given Δr function)."""


def rolling_radius_difference(wheelset, lateral_displacement, constrain_roll=False,
                              on_failure="raise"):
    """Δr [m] and contact distance e [m] of a mounted wheelset at lateral displacements [m]."""
    geo = solve_wheelset(wheelset, lateral_displacement, max_contacts=1,
                         constrain_roll=constrain_roll, on_failure=on_failure)
    y = geo.contacts[..., 0, QUANTITY_INDEX["lateral_position"]]
    return geo.rolling_radius_difference, y[..., 0] - y[..., 1]


def _period(dr_of_y, start, centre, scale, guess):
    """Distance between two successive downward passes through ``centre`` of
    y'' = −Δr(y)/scale started at rest at ``start`` (a maximum)."""
    # imported here, not with the module: scipy.integrate costs every locodyn start 0.3 s
    from scipy.integrate import solve_ivp

    def rhs(_, state):
        return (state[1], -dr_of_y(state[0]) / scale)

    def downward(_, state):
        return state[0] - centre

    downward.direction = -1.0
    downward.terminal = 2
    sol = solve_ivp(rhs, (0.0, 20.0 * guess), (start, 0.0), method="RK45", events=downward,
                    rtol=1e-8, atol=1e-13, max_step=guess / 50.0)
    hits = sol.t_events[0]
    if hits.size < 2:
        return np.inf  # no restoring Δr: the wheelset runs straight, tan γe = 0
    return float(hits[1] - hits[0])


def conicity_from_rolling_radius_difference(lateral_displacement, rolling_radius_difference,
                                            amplitudes, contact_distance=1.5,
                                            nominal_radius=0.46) -> ConicityResult:
    """Equivalent conicity from a tabulated Δr function (see module docstring).

    ``lateral_displacement`` [m] increasing, ``rolling_radius_difference`` [m] (left minus
    right, increasing through zero), ``amplitudes`` [m] > 0.
    """
    from scipy.integrate import cumulative_trapezoid  # see _period
    y = array("lateral_displacement", lateral_displacement, ndim=1, unit="m")
    dr = array("rolling_radius_difference", rolling_radius_difference, ndim=1, unit="m")
    amps = _amplitudes(amplitudes, maximum=None)
    if y.shape != dr.shape or y.size < 3 or not np.all(np.diff(y) > 0):
        raise ContactInputError(
            f"lateral_displacement must be increasing with at least 3 values and match "
            f"rolling_radius_difference in shape; got shapes {y.shape} and {dr.shape}")
    contact_distance = number("contact_distance", contact_distance, minimum=0.0,
                              strict_minimum=True, maximum=5.0, unit="m")
    nominal_radius = number("nominal_radius", nominal_radius, minimum=0.0, strict_minimum=True,
                            maximum=5.0, unit="m")
    sign = np.sign(dr)
    crossings = np.nonzero((sign[:-1] <= 0) & (sign[1:] > 0))[0]
    if crossings.size == 0:
        raise ContactInputError("rolling_radius_difference never rises through zero: no "
                                "equilibrium")
    k = crossings[np.argmin(np.abs(y[crossings]))]
    y0 = float(y[k] - dr[k] * (y[k + 1] - y[k]) / (dr[k + 1] - dr[k])) if dr[k] != 0 else y[k]
    potential = cumulative_trapezoid(dr, y, initial=0.0)
    potential -= np.interp(y0, y, potential)

    def other_turning_point(y_max):
        s_max = np.interp(y_max, y, potential)
        below = y <= y0
        # on the other side the potential rises again away from y0
        ys, ss = y[below][::-1], potential[below][::-1]
        j = np.nonzero(ss >= s_max)[0]
        if j.size == 0:
            return -np.inf
        j = j[0]
        if j == 0:
            return float(ys[0])
        return float(np.interp(s_max, [ss[j - 1], ss[j]], [ys[j - 1], ys[j]]))

    def dr_of_y(v):
        return np.interp(v, y, dr)

    scale = contact_distance * nominal_radius
    waves = np.full(amps.shape, np.nan)
    for n, amp in enumerate(amps):
        if y0 + amp > y[-1] or y0 - amp < y[0]:
            raise ContactInputError(f"amplitude {amp * 1e3:g} mm exceeds the tabulated Δr range "
                                    f"{y[0] * 1e3:g} … {y[-1] * 1e3:g} mm")

        def width_error(y_max, amp=amp):
            return 0.5 * (y_max - other_turning_point(y_max)) - amp

        lo, hi = y0 + 1e-3 * amp, min(y0 + 2.0 * amp, y[-1])
        e_lo, e_hi = width_error(lo), width_error(hi)
        if e_lo >= 0.0:  # inside a band where Δr = 0: no restoring force, no oscillation
            waves[n] = np.inf
            continue
        if not e_hi > 0.0:
            raise ContactInputError(f"amplitude {amp * 1e3:g} mm: the turning points of the "
                                    f"oscillation leave the tabulated Δr range {y[0] * 1e3:g} … "
                                    f"{y[-1] * 1e3:g} mm")
        y_max = brentq(width_error, lo, hi, xtol=1e-12)
        slope = max(dr_of_y(y_max) / max(y_max - y0, 1e-9), 1e-4)
        guess = 2.0 * np.pi * np.sqrt(scale / slope)
        waves[n] = _period(dr_of_y, y_max, y0, scale, guess)
    conicity = 2.0 * scale * (np.pi / waves) ** 2
    return ConicityResult(amps, conicity, waves, y, dr, float(contact_distance),
                          float(nominal_radius), y0)


def _equilibrium(wheelset, constrain_roll):
    """Lateral displacement [m] where Δr = 0 (within ±5 mm; 0 if Δr does not change sign)."""
    def dr(y):
        return float(rolling_radius_difference(wheelset, np.array([y]), constrain_roll)[0][0])

    lo, hi = -5e-3, 5e-3
    if dr(lo) < 0.0 < dr(hi):
        return float(brentq(dr, lo, hi, xtol=1e-8))
    return 0.0


def conicity_analysis(wheel, rail, amplitudes, gauge: float = 1.435,
                      wheel_radius: float = 0.46, *, constrain_roll: bool = False,
                      resolution: float = DEFAULT_RESOLUTION, spacing: float = DEFAULT_SPACING,
                      **mounting) -> ConicityResult:
    """:func:`equivalent_conicity` with the wavelengths and the Δr function it used."""
    amps = _amplitudes(amplitudes, MAX_AMPLITUDE)
    resolution = number("resolution", resolution, minimum=MIN_RESOLUTION, maximum=1e-4,
                        unit="m")
    constrain_roll = flag("constrain_roll", constrain_roll)
    wheelset = mount(wheel, rail, Mounting.from_kwargs(gauge=gauge, wheel_radius=wheel_radius,
                                                       **mounting), spacing)
    centre_y = _equilibrium(wheelset, constrain_roll)
    reach = 2.0 * float(np.max(amps)) + 0.5e-3  # an asymmetric pair swings further one way
    count = int(np.ceil(reach / resolution))
    y = np.round(centre_y / resolution) * resolution + resolution * np.arange(-count, count + 1)
    dr, distance = rolling_radius_difference(wheelset, y, constrain_roll, on_failure="nan")
    centre = int(np.argmin(np.abs(y - centre_y)))
    bad = np.nonzero(~np.isfinite(dr))[0]  # beyond flange climbing no contact is found
    first = bad[bad < centre].max() + 1 if np.any(bad < centre) else 0
    last = bad[bad > centre].min() if np.any(bad > centre) else y.size
    y, dr, distance = y[first:last], dr[first:last], distance[first:last]
    centre -= first
    result = conicity_from_rolling_radius_difference(y, dr, amps, float(distance[centre]),
                                                     wheelset.nominal_radius)
    return replace(result, wheelset=wheelset)


def equivalent_conicity(wheel, rail, amplitudes, gauge: float = 1.435,
                        wheel_radius: float = 0.46, **mounting) -> np.ndarray:
    """Equivalent conicity tan γe [1] per amplitude ``amplitudes`` [m] (EN 15302).

    ``wheel``, ``rail``: profiles, names or paths, or (left, right) pairs; ``gauge`` [m];
    ``wheel_radius`` [m] (one value or (left, right)); further keywords: mounting parameters
    (``flange_back`` default 1.360 m, ``rail_inclination`` default None = rail as loaded,
    ``gauge_depth`` 14 mm), ``constrain_roll`` (default False, see module docstring),
    ``resolution`` [m] of the Δr table.

    The defaults reproduce EN 15302's reference case E1 (R-UIC519-A wheels on S-UIC519-A,
    920 mm wheels, gauge 1435.16 mm): its rail file is already inclined 1:20, so it is used as
    loaded, with a back-to-back distance of 1360 mm.
    """
    return conicity_analysis(wheel, rail, amplitudes, gauge, wheel_radius, **mounting).conicity
