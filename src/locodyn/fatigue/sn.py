"""S–N (Wöhler) curves: cycles to failure at a load level.

A curve is given by its slope m₁, its knee point (N_D, S_D), and below the knee either a second
slope m₂ (with an optional cut-off N_L, beyond which the curve is flat) or an endurance limit (no
damage below S_D):

.. math::

    N(S) = N_D (S_D / S)^{m_1}             \\quad S \\ge S_D

    N(S) = N_D (S_D / S)^{m_2}             \\quad S_L \\le S < S_D, \\; S_L = S_D (N_D / N_L)^{1/m_2}

    N(S) = \\infty                          \\quad S < S_L \\text{ (or } S < S_D \\text{ without } m_2)

S is a stress [Pa] or a torque [N·m], and the curve says which cycle measure it is: the
**amplitude** (half the rainflow range, as for a shaft's fully reversed torsion) or the
**range** (as for a gear tooth's pulsating 0 → σ load, whose allowable stress numbers σ_Flim,
σ_Hlim of ISO 6336 are the peak of the pulse, i.e. its range).
Two-slope shapes as in Eurocode 3-1-9 (Haibach's m₂ = 2m₁ − 1 is a common choice for m₂).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import model_validator

from .schema import Strict, measured

MEASURES = ("amplitude", "range")
LEVEL_UNITS = ("Pa", "N m")


def cycles_to_failure(level, slope, knee_cycles, knee_level, slope_after_knee=None, cutoff_cycles=None):
    """Cycles to failure N [1] at load levels S (same units as knee_level); ∞ where no damage."""
    s = np.abs(np.asarray(level, dtype=float))
    n = np.full(s.shape, np.inf)
    above = s >= knee_level
    with np.errstate(divide="ignore"):
        n[above] = knee_cycles * (knee_level / s[above]) ** slope
        if slope_after_knee is not None:
            floor = 0.0
            if cutoff_cycles is not None:
                floor = knee_level * (knee_cycles / cutoff_cycles) ** (1.0 / slope_after_knee)
            below = (~above) & (s >= floor) & (s > 0)
            n[below] = knee_cycles * (knee_level / s[below]) ** slope_after_knee
    return n


def level_at(cycles, slope, knee_cycles, knee_level, slope_after_knee=None, cutoff_cycles=None):
    """The load level S at which the curve gives N cycles (for plots); flat beyond the last branch."""
    n = np.asarray(cycles, dtype=float)
    upper = knee_level * (knee_cycles / n) ** (1.0 / slope)
    if slope_after_knee is None:
        return np.where(n <= knee_cycles, upper, knee_level)
    lower = knee_level * (knee_cycles / np.minimum(n, cutoff_cycles or np.inf)) ** (1.0 / slope_after_knee)
    return np.where(n <= knee_cycles, upper, lower)


class SNCurve(Strict):
    """A Wöhler curve as data; every number is ``{ value, units, source }``.

    ``measure``: whether S is the cycle's "amplitude" (range/2) or its "range".
    ``units``: the units of S, "Pa" (stress) or "N m" (torque); knee_level must carry them.
    """

    measure: Literal[MEASURES]
    units: Literal[LEVEL_UNITS]
    slope: measured("1")
    knee_cycles: measured("1")
    knee_level: measured(*LEVEL_UNITS)
    slope_after_knee: measured("1") | None = None
    cutoff_cycles: measured("1") | None = None
    description: str = ""

    @model_validator(mode="after")
    def _consistent(self):
        if self.knee_level.units != self.units:
            raise ValueError(
                f"knee_level.units = {self.knee_level.units!r} but the curve's units = {self.units!r}: "
                "they must agree"
            )
        if self.cutoff_cycles is not None:
            if self.slope_after_knee is None:
                raise ValueError("cutoff_cycles needs slope_after_knee (without it the knee is "
                                 "already an endurance limit)")
            if self.cutoff_cycles.value <= self.knee_cycles.value:
                raise ValueError(f"cutoff_cycles = {self.cutoff_cycles.value:g} must exceed "
                                 f"knee_cycles = {self.knee_cycles.value:g}")
        return self

    def _parameters(self):
        return (self.slope.value, self.knee_cycles.value, self.knee_level.value,
                None if self.slope_after_knee is None else self.slope_after_knee.value,
                None if self.cutoff_cycles is None else self.cutoff_cycles.value)

    def cycles_to_failure(self, level):
        """N [1] at levels S (in the curve's measure and units)."""
        return cycles_to_failure(level, *self._parameters())

    def level_at(self, cycles):
        """S at N cycles."""
        return level_at(cycles, *self._parameters())

    def levels(self, cycles) -> np.ndarray:
        """The curve's S of each rainflow cycle (``durability.spectra.Cycles``): its amplitude
        (range/2) or its range."""
        return cycles.amplitude if self.measure == "amplitude" else cycles.range

    def range_factor(self) -> float:
        """S = factor × range: ½ for an amplitude curve, 1 for a range curve."""
        return 0.5 if self.measure == "amplitude" else 1.0
