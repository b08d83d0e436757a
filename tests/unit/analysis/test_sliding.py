"""Sliding means over distance against hand calculations and analytic means."""

import math

import numpy as np
import pytest

from locodyn.analysis.errors import EvaluationError
from locodyn.analysis.safety import sliding_mean_percentiles, sliding_rms
from locodyn.analysis.sliding import DISTANCE_JITTER, check_distance, evaluation_points, running_integral, sliding_mean

# A run of 20 m sampled every 10 mm; a force steps from 0 to 1 between 9.99 m and 10.00 m.
DISTANCE = np.arange(2001) * 0.01
STEP = (np.arange(2001) >= 1000).astype(float)


def test_step_gives_the_hand_computed_two_metre_means():
    """Windows [c − 1, c + 1] at c = 1, 1.5, …, 19 m (37 points). The linear ramp from 9.99 to
    10.00 m holds 0.005 of area, so a window wholly past 10 m has mean 1 and a window ending at
    e > 10 m (starting before 9.99 m) has (e − 10 + 0.005)/2: c = 9 → 0.0025, 9.5 → 0.2525,
    10 → 0.5025, 10.5 → 0.7525, c ≥ 11 → 1; c ≤ 8.5 → 0. Exact in floating point to 1e-12."""
    at = evaluation_points(DISTANCE, 2.0, 0.5)
    np.testing.assert_allclose(at, np.arange(2, 39) * 0.5, rtol=0, atol=1e-12)
    expected = np.concatenate([np.zeros(16), [0.0025, 0.2525, 0.5025, 0.7525], np.ones(17)])
    np.testing.assert_allclose(sliding_mean(DISTANCE, STEP, 2.0, at), expected, atol=1e-12)


def test_step_percentiles_by_hand():
    """Of the 37 means above, sorted: 16 zeros, 0.0025, 0.2525, 0.5025, 0.7525, 17 ones. Linear
    interpolation at p % sits at rank p/100 × 36: 50 % → rank 18 → 0.5025; 0.15 % → rank 0.054,
    between two zeros → 0; 99.85 % → rank 35.946, between two ones → 1; 45 % → rank 16.2 →
    0.0025 + 0.2 × 0.25 = 0.0525."""
    values = sliding_mean_percentiles(DISTANCE, STEP, [0.15, 45.0, 50.0, 99.85])
    np.testing.assert_allclose(values, [0.0, 0.0525, 0.5025, 1.0], atol=1e-12)


def test_mean_of_a_sine_is_its_amplitude_times_the_window_sinc():
    """The mean of A sin(2π s/λ) over a window L centred at c is A sin(2π c/λ) × sin(πL/λ)/(πL/λ)
    (analytic). The samples every 10 mm make the signal piecewise linear, which misses the sine by
    at most (2π × 0.01/λ)²/8 ≈ 1.2e-6 of A at λ = 20 m: atol 2e-6."""
    s = np.arange(100_001) * 0.01
    wavelength = 20.0
    x = np.sin(2 * math.pi * s / wavelength)
    at = evaluation_points(s, 2.0, 0.5)
    factor = math.sin(math.pi * 2.0 / wavelength) / (math.pi * 2.0 / wavelength)
    np.testing.assert_allclose(sliding_mean(s, x, 2.0, at),
                               factor * np.sin(2 * math.pi * at / wavelength), atol=2e-6)


def test_standstill_and_uneven_sampling_do_not_bias_the_mean():
    """A vehicle that stops (distance repeats) while the force changes adds no distance, so the
    mean over distance of x = s stays the window centre, exactly, for every window, also those
    holding the standstill (the force is back to x = s when the vehicle moves off)."""
    s = np.concatenate([np.linspace(0.0, 5.0, 37), np.full(50, 5.0), np.linspace(5.0, 12.0, 211)[1:]])
    x = s.copy()
    x[37:86] = np.linspace(-100.0, 100.0, 49)  # while standing: no distance, no weight
    at = evaluation_points(s, 2.0, 0.5)
    np.testing.assert_allclose(sliding_mean(s, x, 2.0, at), at, atol=1e-12)
    assert running_integral(s, np.ones_like(s), np.array([12.0]))[0] == pytest.approx(12.0)


def test_sliding_rms_of_a_sine_over_whole_periods():
    """r.m.s. of A sin over a window of whole wavelengths is A/√2 (analytic); piecewise-linear
    sampling error as above, so rel 1e-5. Shorter than the window: the whole run is used."""
    s = np.arange(100_001) * 0.01
    x = 3.0 * np.sin(2 * math.pi * s / 10.0)
    values, window = sliding_rms(s, x, 100.0)
    assert window == 100.0
    np.testing.assert_allclose(values, 3.0 / math.sqrt(2.0), rtol=1e-5)
    values, window = sliding_rms(s[:5001], x[:5001], 100.0)
    assert window == pytest.approx(50.0)
    np.testing.assert_allclose(values, 3.0 / math.sqrt(2.0), rtol=1e-5)


def test_decreasing_distance_is_refused():
    s = np.array([0.0, 1.0, 2.0, 1.5, 3.0])
    with pytest.raises(EvaluationError, match="must not decrease.*2 m to 1.5 m at sample 3"):
        sliding_mean(s, np.ones(5), 2.0, [1.0])


def test_a_standstill_roll_back_below_the_jitter_is_standing_still():
    """A vehicle rocking back by a fraction of a millimetre at standstill (the 3-D start-up:
    0.25 mm) is taken as standing at the furthest distance reached: the means are those of the
    same samples with that distance, and a roll-back just past the limit is still refused."""
    s = np.array([0.0, 0.0, -2e-4, 1e-4, 1.0, 2.0, 3.0, 4.0])
    x = np.arange(8.0)
    np.testing.assert_array_equal(check_distance(s), [0.0, 0.0, 0.0, 1e-4, 1.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(sliding_mean(s, x, 2.0, [2.0]),
                                  sliding_mean(np.maximum.accumulate(s), x, 2.0, [2.0]))
    with pytest.raises(EvaluationError, match="must not decrease"):
        check_distance(np.array([0.0, 1.0, 1.0 - 1.001 * DISTANCE_JITTER, 2.0]))


def test_run_shorter_than_a_window_is_refused():
    with pytest.raises(EvaluationError, match="less than one 2 m window"):
        evaluation_points(np.linspace(0.0, 1.5, 10), 2.0, 0.5)
