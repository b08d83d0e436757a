r"""Sliding means over distance, evaluated on a regular grid of distance.

A quantity x sampled at the distances s_i of a run (non-decreasing; a standstill repeats a
distance) is taken as piecewise linear in s. Its running integral

.. math:: C(s) = \int_{s_0}^{s} x\, ds'

is exact for that interpolant (a quadratic within each interval), so the mean over a window of
length L centred at c is

.. math:: \bar x_L(c) = \frac{C(c + L/2) - C(c - L/2)}{L}

with no resampling error, whatever the speed profile. EN 14363 evaluates 2 m means every 0.5 m
(reference/ride.md §3).
"""

from __future__ import annotations

import numpy as np

from .errors import EvaluationError

__all__ = ["DISTANCE_JITTER", "check_distance", "evaluation_points", "running_integral", "sliding_mean"]

# [m] a vehicle at standstill on its suspension and coupler rocks back and forth by a fraction
# of a millimetre (0.25 mm in the 3-D start-up before the first notch); below this, far under
# the 0.5 m evaluation step, such a roll-back is not a run in the other direction
DISTANCE_JITTER = 0.01


def check_distance(distance):
    """``distance`` [m] as a float array, or an error unless finite and non-decreasing.

    A roll-back by at most :data:`DISTANCE_JITTER` from the furthest distance reached is
    taken as standing at that distance (the running maximum is returned)."""
    s = np.asarray(distance, dtype=float)
    if s.ndim != 1 or s.size < 2:
        raise EvaluationError(f"distance: needs at least two samples, got {s.size}")
    if not np.all(np.isfinite(s)):
        raise EvaluationError("distance: has values that are not finite")
    furthest = np.maximum.accumulate(s)
    back = furthest - s > DISTANCE_JITTER
    if np.any(back):
        index = int(np.argmax(back))
        raise EvaluationError(
            f"distance: must not decrease, but falls from {furthest[index]:.6g} m to {s[index]:.6g} m "
            f"at sample {index}; evaluate a run in one direction")
    return furthest


def evaluation_points(distance, window, step):
    """Centres [m] of the windows of length ``window`` [m] that lie wholly inside the run:
    the multiples of ``step`` [m] from s_0 + window/2 to s_end − window/2."""
    s = check_distance(distance)
    first = np.ceil((s[0] + 0.5 * window) / step - 1e-9)
    last = np.floor((s[-1] - 0.5 * window) / step + 1e-9)
    if last < first:
        raise EvaluationError(
            f"distance: the run covers {s[-1] - s[0]:.3g} m, less than one {window:g} m window")
    return np.arange(first, last + 1) * step


def running_integral(distance, values, at):
    """C(at) = ∫ x ds from the first sample to each distance ``at`` [m] for ``values`` x sampled
    at ``distance`` [m] (last axis), x piecewise linear in s; units of x times m."""
    s = check_distance(distance)
    x = np.asarray(values, dtype=float)
    h = np.diff(s)
    cumulative = np.concatenate(
        [np.zeros(x.shape[:-1] + (1,)), np.cumsum(0.5 * h * (x[..., 1:] + x[..., :-1]), axis=-1)],
        axis=-1)
    q = np.asarray(at, dtype=float)
    j = np.clip(np.searchsorted(s, q, side="right") - 1, 0, s.size - 2)
    d = q - s[j]
    width = h[j]
    slope = np.divide(x[..., j + 1] - x[..., j], width, out=np.zeros(x.shape[:-1] + q.shape),
                      where=width > 0)
    return cumulative[..., j] + x[..., j] * d + 0.5 * slope * d * d


def sliding_mean(distance, values, window, at):
    """Mean over distance of ``values`` (last axis sampled at ``distance`` [m]) in windows of
    length ``window`` [m] centred at ``at`` [m]; units of the values."""
    half = 0.5 * window
    upper = running_integral(distance, values, np.asarray(at) + half)
    lower = running_integral(distance, values, np.asarray(at) - half)
    return (upper - lower) / window
