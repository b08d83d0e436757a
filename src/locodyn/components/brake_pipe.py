"""The brake pipe between segments: a brake command reaching each braked unit after its delay.

The driver's brake valve (or a travel program's brake entry) commands a level ℓ ∈ [0, 1] of a full
service application, or an emergency application. The pressure change travels along the brake
pipe at the propagation speed of a service or an emergency application (UIC 540), so a unit at
distance x behind the brake valve acts at t + x / c: its cylinder's target pressure becomes
ℓ p_max, approached with the application time constant when it rises and with the release time
constant when it falls (:mod:`locodyn.mechanics.braking`). The compiled stages integrate the
cylinder pressure; this Python part only sets targets and time constants between segments.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

from .base import Hybrid


@dataclass(frozen=True)
class BrakeUnit:
    """One braked unit: its distance behind the brake valve [m], the propagation speeds [m/s] of
    a service and an emergency application, the largest cylinder pressure [Pa] and the time
    constants [s] of filling and emptying its cylinder."""

    distance: float
    service_speed: float
    emergency_speed: float
    maximum_pressure: float
    application_constant: float
    release_constant: float

    def delay(self, emergency: bool) -> float:
        return self.distance / (self.emergency_speed if emergency else self.service_speed)


class BrakePipeHybrid(Hybrid):
    """Commands travelling to the units of a brake kind; subclasses read and set the cylinders."""

    units: list  # BrakeUnit per unit

    def __init__(self, system, tables):
        self.system = system
        self.tables = tables
        self._pending: list = []  # (time, sequence, unit, level)
        self._sequence = 0
        self.commanded = [0.0] * len(self.units)  # the level each unit has received
        self.entries: list = []

    # --- what subclasses provide -----------------------------------------------------------------
    def pressure(self, unit: int, y) -> float:
        raise NotImplementedError

    def set_target(self, unit: int, target: float, time_constant: float) -> None:
        raise NotImplementedError

    # --- commands ------------------------------------------------------------------------------
    def command(self, t: float, level: float, emergency: bool, y) -> None:
        """The brake valve commands level [1] (or an emergency application) at t [s]."""
        level = 1.0 if emergency else min(max(float(level), 0.0), 1.0)
        for unit, data in enumerate(self.units):
            self._sequence += 1
            heapq.heappush(self._pending, (t + data.delay(emergency), self._sequence, unit, level))
        self._apply_due(t, y)

    def _apply_due(self, t: float, y) -> None:
        while self._pending and self._pending[0][0] <= t + 1e-12:
            _, _, unit, level = heapq.heappop(self._pending)
            self.commanded[unit] = level
            self.apply(unit, y)

    def apply(self, unit: int, y) -> None:
        """Set the unit's cylinder towards its commanded level."""
        data = self.units[unit]
        target = self.commanded[unit] * data.maximum_pressure
        rising = target > self.pressure(unit, y)
        self.set_target(unit, target, data.application_constant if rising else data.release_constant)

    def start(self, y) -> None:
        self._pending = []
        self.commanded = [0.0] * len(self.units)
        self.entries = []
        for unit in range(len(self.units)):
            self.apply(unit, y)

    def next_time(self, t: float) -> float:
        later = [entry[0] for entry in self._pending if entry[0] > t + 1e-12]
        return min(later) if later else math.inf

    def at_time(self, t: float, y) -> None:
        self._apply_due(t, y)

    def log(self) -> list:
        return list(self.entries)
