"""Main controller, contactor program and protection relays, acting between integration segments.

The controller holds the discrete state (position 0-43, field-weakening step 0-6, line breaker) and
decides when it changes: at the times of a table program, or in automatic notching one position at a
time whenever the motor current is below the limit and the contactor delay has passed. The
overcurrent relay opens the line breaker; the controller then returns to position 0 and stays there.
In automatic notching the wheel-slip relay (motor speeds differing by more than its pick-up value)
stops notching and steps the controller down, one step per down-delay, until the relay drops out;
notching resumes a step delay later.

A driver (:class:`DriverPlan`) commands the controller instead of a fixed program: ``command_power``
notches up automatically to the plan's final position, ``command_off`` returns the controller to 0
through its contactor sequence, one step per down-delay (field weakening first). ``command_off``
also stops a table or automatic program for good, as a brake application does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field



@dataclass(frozen=True)
class TablePlan:
    """A time table of controller positions and field-weakening steps.

    positions, field_weakening: ((t [s], value), ...) with increasing times; each value holds from
    its time until the next entry.
    """

    positions: tuple
    field_weakening: tuple = ()

    def position_at(self, t: float) -> int:
        return _held(self.positions, t)

    def weakening_at(self, t: float) -> int:
        return _held(self.field_weakening, t)


def _held(entries, t: float) -> int:
    current = 0
    for start, value in entries:
        if start <= t:
            current = value
    return current


@dataclass(frozen=True)
class AutomaticPlan:
    """Automatic notching: one position up whenever the motor current is below the limit.

    current_limit [A]; final_position 1-43; field_weakening: the highest step to reach at the final
    position; start_time [s]: when the driver moves the controller to position 1.
    """

    current_limit: float
    final_position: int
    field_weakening: int = 0
    start_time: float = 0.0


BACK_OFF_TIME = 20.0
"""[s] after stepping back for a high current, a driver waits this long before notching up again
(assumed: long enough for the speed to change, so the controller does not hunt between steps)."""


@dataclass(frozen=True)
class DriverPlan:
    """A driver's control: notching up at current_limit [A] to final_position and
    field_weakening when told to power, back to 0 when told to shut off."""

    current_limit: float
    final_position: int
    field_weakening: int = 0


@dataclass
class ContactorDelays:
    first: float  # [s] from the driver's command to the first position
    step: float  # [s] between successive steps up
    down: float  # [s] for a step down


@dataclass
class Controller:
    """The main controller with its contactor program and the protection it obeys.

    slip_protection: whether the wheel-slip relay acts (in every program: it steps the controller
    down while the motor speeds spread apart; afterwards an automatic program resumes notching and
    a table program climbs back to its commanded position one contactor step at a time).
    The overcurrent and overspeed relays open the line breaker in every program.
    """

    program: TablePlan | AutomaticPlan | DriverPlan
    delays: ContactorDelays
    slip_protection: bool = True
    position: int = 0
    weakening: int = 0
    breaker_closed: bool = True
    log: list = field(default_factory=list)
    protection_log: list = field(default_factory=list)  # (t, what) of every protection acting
    _ready_time: float = math.inf
    waiting_for_current: bool = False
    slip_relay_picked: bool = False
    _next_down: float = math.inf
    _recovering: bool = False  # a table program climbing back after the slip relay
    powering: bool = True  # notching up (automatic, driver) or following the table
    _shutting_off: bool = False  # returning to 0 through the contactor sequence
    _next_off: float = math.inf

    def __post_init__(self):
        if isinstance(self.program, AutomaticPlan):
            self._ready_time = self.program.start_time + self.delays.first
        elif isinstance(self.program, DriverPlan):
            self.powering = False
        else:
            self.position = self.program.position_at(0.0)
            self.weakening = self.program.weakening_at(0.0)

    @property
    def automatic(self) -> bool:
        return isinstance(self.program, (AutomaticPlan, DriverPlan))

    def next_time(self, t: float) -> float:
        """The next time after t [s] at which the controller acts by itself (inf if none)."""
        if not self.breaker_closed:
            return math.inf
        if self._shutting_off:
            return self._next_off if self._next_off > t else math.inf
        if not self.powering:
            return math.inf
        if self.slip_relay_picked:
            return self._next_down if self._next_down > t else math.inf
        if self.automatic:
            return self._ready_time if (self._ready_time > t and not self.waiting_for_current) else math.inf
        times = [entry[0] for entry in self.program.positions + self.program.field_weakening]
        if self._recovering:
            times.append(self._ready_time)
        later = [time for time in times if time > t]
        return min(later) if later else math.inf

    def _finished(self) -> bool:
        program = self.program
        return self.position >= program.final_position and self.weakening >= program.field_weakening

    def _advance(self, t: float) -> None:
        if self.position < self.program.final_position:
            self.position += 1
        else:
            self.weakening += 1
        self.log.append((t, f"position {self.position}, field weakening {self.weakening}"))
        self._ready_time = t + self.delays.step
        self.waiting_for_current = False

    def _follow_table(self, t: float) -> None:
        """The table's position; after a slip, one contactor step up per step delay back to it."""
        target = (self.program.position_at(t), self.program.weakening_at(t))
        if self._recovering and target > (self.position, self.weakening):
            if t < self._ready_time:
                return
            if self.position < target[0]:
                self.position += 1
            else:
                self.weakening += 1
            self.log.append((t, f"position {self.position}, field weakening {self.weakening} "
                                "(back to the table after the slip)"))
            self._ready_time = t + self.delays.step
            self._recovering = (self.position, self.weakening) < target
            return
        self._recovering = False
        self.position, self.weakening = target
        self.log.append((t, f"position {self.position}, field weakening {self.weakening}"))

    def at_time(self, t: float, largest_current: float) -> None:
        """Act at a scheduled time t [s]; largest_current [A] is the largest motor current now."""
        if not self.breaker_closed:
            return
        if self._shutting_off:
            if t >= self._next_off - 1e-12:
                self._step_off(t)
            return
        if not self.powering:
            return
        if self.slip_relay_picked:
            if t >= self._next_down:
                self._step_down(t)
            return
        if not self.automatic:
            self._follow_table(t)
            return
        if t < self._ready_time or self._finished():
            return
        if self.position == 0 or largest_current < self.program.current_limit:
            self._advance(t)
        else:
            self.waiting_for_current = True

    def command_power(self, t: float) -> None:
        """The driver asks for power at t [s]: notch up automatically from where the controller is
        (a driver plan only; the first step after the first-step delay from position 0)."""
        if not isinstance(self.program, DriverPlan) or not self.breaker_closed:
            return
        if self.powering and not self._shutting_off:
            return
        self.powering = True
        self._shutting_off = False
        self._next_off = math.inf
        self.waiting_for_current = False
        self._ready_time = t + (self.delays.first if self.position == 0 else self.delays.step)
        self.log.append((t, "driver: power"))

    @property
    def step_back_armed(self) -> bool:
        """A driver watches the ammeter while notching up or running on power."""
        return (isinstance(self.program, DriverPlan) and self.powering and self.breaker_closed
                and not self._shutting_off and not self.slip_relay_picked
                and (self.position > 1 or self.weakening > 0))

    def current_too_high(self, t: float) -> None:
        """The current rose well above the notching limit (a driver's plan): one step back, field
        weakening first; notching resumes after BACK_OFF_TIME once the current is below the limit."""
        if not self.step_back_armed:
            return
        if self.weakening > 0:
            self.weakening -= 1
        else:
            self.position -= 1
        self.waiting_for_current = False
        self._ready_time = t + BACK_OFF_TIME
        self.log.append((t, f"driver: current high, back to position {self.position}, field "
                            f"weakening {self.weakening}"))

    def command_off(self, t: float) -> None:
        """Shut off at t [s]: back to 0 through the contactor sequence, one step now and one per
        down-delay after it. A table or automatic program stays off from now on."""
        if not self.powering and not self._shutting_off and self.position == 0 and self.weakening == 0:
            return
        self.powering = False
        self.waiting_for_current = False
        self._recovering = False
        self.log.append((t, "controller shut off"))
        if self.position > 0 or self.weakening > 0:
            self._shutting_off = True
            self._step_off(t)

    def _step_off(self, t: float) -> None:
        if self.weakening > 0:
            self.weakening -= 1
        elif self.position > 0:
            self.position -= 1
        self.log.append((t, f"position {self.position}, field weakening {self.weakening}"))
        if self.position == 0 and self.weakening == 0:
            self._shutting_off = False
            self._next_off = math.inf
        else:
            self._next_off = t + self.delays.down

    def _step_down(self, t: float) -> None:
        if self.weakening > 0:
            self.weakening -= 1
        elif self.position > 1:
            self.position -= 1
        self.log.append((t, f"slip: down to position {self.position}, field weakening {self.weakening}"))
        self._next_down = t + self.delays.down

    def slip_detected(self, t: float) -> None:
        """The wheel-slip relay picked up at t [s]."""
        if not (self.slip_protection and self.breaker_closed):
            return
        if not self.powering:  # shutting off, or off: the relay has nothing to step down
            self.protection_log.append((t, "wheel-slip relay picked up"))
            return
        self.slip_relay_picked = True
        self.waiting_for_current = False
        self.log.append((t, "wheel-slip relay picked up"))
        self.protection_log.append((t, "wheel-slip relay picked up"))
        self._step_down(t)

    def slip_ended(self, t: float) -> None:
        """The wheel-slip relay dropped out at t [s]."""
        if not self.slip_relay_picked:
            return
        self.slip_relay_picked = False
        self._next_down = math.inf
        self._ready_time = t + self.delays.step
        self._recovering = not self.automatic
        self.log.append((t, "wheel-slip relay dropped out"))

    def current_fell_below_limit(self, t: float) -> None:
        """The notching relay dropped out at t [s]: take the pending step."""
        if self.waiting_for_current and self.breaker_closed and not self._finished():
            self._advance(t)

    @property
    def notch_armed(self) -> bool:
        return self.automatic and self.waiting_for_current and self.breaker_closed and self.powering

    @property
    def slip_relay_active(self) -> bool:
        return self.slip_protection and self.breaker_closed

    def _open_breaker(self, t: float, why: str) -> None:
        self.breaker_closed = False
        self._shutting_off = False
        self._next_off = math.inf
        self.position = 0
        self.weakening = 0
        self.waiting_for_current = False
        self.slip_relay_picked = False
        self._recovering = False
        self.log.append((t, why))
        self.protection_log.append((t, why))

    def trip(self, t: float, current: float) -> None:
        """The overcurrent relay opened the line breaker at t [s] with current [A]."""
        self._open_breaker(t, f"overcurrent relay tripped at {current:.0f} A: line breaker open")

    def overspeed(self, t: float, speed: float) -> None:
        """A motor reached its maximum speed [rad/s] at t [s]: the line breaker opens."""
        self._open_breaker(t, f"motor overspeed at {speed:.1f} rad/s: line breaker open")
