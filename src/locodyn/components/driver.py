"""Component kind ``driver``: the driver's hands on the main controller and the brake valve.

The Python part (:class:`DriverHybrid`) either drives a route (:class:`locodyn.operation.Driver`:
power, coast, brake for the next restriction, stop at timetable stops and at the end) or plays a
travel program's brake entries (a brake level or an emergency application at a time). Before it
brakes it shuts the controller off, which returns to 0 through its contactor sequence.

The compiled part is the driver's attention: root functions crossing zero when the speed rises or
falls through the bands of the present decision, when the front reaches the braking curve of the
restriction ahead

.. math:: g = \\sqrt{v_j^2 + 2 a \\max(0, s_j - s_f - v t_r)} - v - \\delta

or when the train's rear clears a lower limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ..operation.driver import STOPPED_SPEED, Command, Driver, DriverAction
from .base import Event, Hybrid, Kind, Output, Parameter, Port, Stage, kind_columns
from .brake_pipe import BrakePipeHybrid
from .traction_control import ControlHybrid

PARAMETERS = (
    Parameter("route_start", "m", "chainage of the locomotive's front at distance 0"),
    Parameter("train_length", "m", "locomotive and train, front to rear"),
    Parameter("locomotive_length", "m", "length of the locomotive"),
    Parameter("planned_deceleration", "m/s2", "deceleration of the driver's braking curves"),
    Parameter("response_time", "s", "brake response time of the braking curves"),
    Parameter("speed_above", "m/s", "look again when the speed rises through this (≥ 1e9: never)",
              discrete=True, default=1e10),
    Parameter("speed_below", "m/s", "look again when the speed falls through this (≤ −1e9: never)",
              discrete=True, default=-1e10),
    Parameter("curve_armed", "1", "1: watch the braking curve of a restriction", discrete=True),
    Parameter("curve_position", "m", "chainage of the watched restriction", discrete=True),
    Parameter("curve_speed", "m/s", "speed at the watched restriction", discrete=True),
    Parameter("curve_offset", "m/s", "look when the speed exceeds the curve by this", discrete=True),
    Parameter("clear_position", "m", "look when the train's rear passes this chainage (≥ 1e9: never)",
              discrete=True, default=1e10),
    Parameter("action", "1", "0 coast, 1 power, 2 brake, 3 stand", discrete=True),
    Parameter("brake_demand", "1", "commanded brake level (1 full service or emergency)",
              discrete=True),
)
PORTS = (
    Port("speed", "m/s", "in", "speed of the locomotive"),
    Port("distance", "m", "in", "distance travelled by the locomotive"),
    Port("action", "1", "out", "what the driver does"),
    Port("brake_demand", "1", "out", "commanded brake level"),
)
EVENTS = (
    Event("speed_above", -1, "the speed rises through the present band's upper edge"),
    Event("speed_below", -1, "the speed falls through the band's lower edge"),
    Event("curve", -1, "the speed exceeds the braking curve of the restriction ahead"),
    Event("clear", -1, "the train's rear passes the end of a lower limit"),
)
P, L, _ = kind_columns(PARAMETERS, PORTS)


@njit(cache=True)
def events(t, y, g, s, p, l, x, d):
    """Root functions of the driver's attention (order of EVENTS); unarmed: constant 1."""
    for i in range(p.shape[0]):
        speed = s[l[i, L.speed]]
        front = p[i, P.route_start] + s[l[i, L.distance]]
        o = 4 * i
        g[o] = p[i, P.speed_above] - speed if p[i, P.speed_above] < 1e9 else 1.0
        g[o + 1] = speed - p[i, P.speed_below] if p[i, P.speed_below] > -1e9 else 1.0
        if p[i, P.curve_armed] != 0.0:
            room = max(0.0, p[i, P.curve_position] - front - speed * p[i, P.response_time])
            allowed = math.sqrt(p[i, P.curve_speed] ** 2 + 2.0 * p[i, P.planned_deceleration] * room)
            g[o + 2] = allowed - speed - p[i, P.curve_offset]
        else:
            g[o + 2] = 1.0
        rear = front - p[i, P.train_length]
        g[o + 3] = p[i, P.clear_position] - rear if p[i, P.clear_position] < 1e9 else 1.0


@njit(cache=True)
def status(t, y, dydt, s, p, l, x, d):
    """The driver's action and brake demand, for the results."""
    for i in range(p.shape[0]):
        s[l[i, L.action]] = p[i, P.action]
        s[l[i, L.brake_demand]] = p[i, P.brake_demand]


@dataclass(frozen=True)
class DriverSetup:
    """Plain data of the driver: a :class:`~locodyn.operation.Driver` for a route, or a
    program's brake entries ((t [s], level [1], emergency), ...); body: the label of the
    instance whose first state is the locomotive's distance [m] and state ``speed_state`` its
    speed [m/s]."""

    body: str
    driver: Driver | None = None
    brake_entries: tuple = ()
    speed_state: int = 1


class DriverHybrid(Hybrid):
    """Decides between segments and acts on the controller and the brakes."""

    def __init__(self, system, tables):
        self.system = system
        self.tables = tables
        instance = tables.instances[0]
        self.setup: DriverSetup = instance.extra
        self.driver = self.setup.driver
        self.row = instance.row
        body = system.find(self.setup.body)
        self.distance_state = body.state_offset
        self.speed_state = body.state_offset + self.setup.speed_state
        self.entries = list(self.setup.brake_entries)
        self.look_at = math.inf
        self.level = 0.0
        self.emergency = False
        self.entries_log: list = []

    # --- the parts it acts on --------------------------------------------------------------------
    def _controls(self):
        controls = [h for h in self.system.hybrids if isinstance(h, ControlHybrid)]
        brakes = [h for h in self.system.hybrids if isinstance(h, BrakePipeHybrid)]
        return controls, brakes

    def _brake(self, t, level, emergency, y) -> None:
        if emergency == self.emergency and abs(level - self.level) < 0.05 and not (
                level == 0.0 and self.level > 0.0):
            return
        self.level, self.emergency = (1.0 if emergency else level), emergency
        for brake in self._controls()[1]:
            brake.command(t, level, emergency, y)
        what = "emergency brake" if emergency else (f"brake {level:.2f}" if level > 0 else "brake released")
        self.entries_log.append((t, what))
        self.tables.p[self.row, P.brake_demand] = self.level

    def _state(self, y):
        return float(y[self.distance_state]), float(y[self.speed_state])

    # --- route driving -------------------------------------------------------------------------
    def _decide(self, t, y) -> None:
        distance, speed = self._state(y)
        front = self.tables.p[self.row, P.route_start] + distance
        command: Command = self.driver.decide(t, front, speed)
        controls, _ = self._controls()
        for control in controls:
            if command.action == DriverAction.POWER:
                control.command_power(t, y)
            else:
                control.command_off(t, y)
        if command.action in (DriverAction.BRAKE, DriverAction.STAND):
            self._brake(t, command.brake_level, False, y)
        else:
            self._brake(t, 0.0, False, y)
        q = self.tables.p[self.row]
        q[P.action] = float(command.action)
        q[P.speed_above] = command.speed_above if math.isfinite(command.speed_above) else 1e10
        q[P.speed_below] = command.speed_below if math.isfinite(command.speed_below) else -1e10
        q[P.curve_armed] = 1.0 if command.curve else 0.0
        if command.curve:
            q[P.curve_position], q[P.curve_speed], q[P.curve_offset] = command.curve
        q[P.clear_position] = command.clear if math.isfinite(command.clear) else 1e10
        self.look_at = command.look_at

    # --- the hybrid's calls ---------------------------------------------------------------------
    def start(self, y) -> None:
        q = self.tables.p[self.row]
        q[P.speed_above], q[P.speed_below], q[P.clear_position] = 1e10, -1e10, 1e10
        q[P.curve_armed] = q[P.action] = q[P.brake_demand] = 0.0
        self.entries = list(self.setup.brake_entries)
        self.level, self.emergency, self.look_at = 0.0, False, math.inf
        self.entries_log = []
        if self.setup.driver is not None:  # a fresh driver for every run
            model = self.setup.driver
            self.driver = Driver(model.route, model.train_length, model.settings)
            self._decide(0.0, y)

    def next_time(self, t: float) -> float:
        times = [entry[0] for entry in self.entries if entry[0] > t + 1e-12]
        if self.driver is not None and self.look_at > t + 1e-12:
            times.append(self.look_at)
        return min(times, default=math.inf)

    def at_time(self, t: float, y) -> None:
        due = [entry for entry in self.entries if entry[0] <= t + 1e-12]
        for entry in due:
            self.entries.remove(entry)
            _, level, emergency = entry
            if level > 0.0 or emergency:
                for control in self._controls()[0]:
                    control.command_off(t, y)
            self._brake(t, level, emergency, y)
        if self.driver is not None and t >= self.look_at - 1e-9:
            self._decide(t, y)

    def at_event(self, row: int, event: str, t: float, y) -> None:
        if self.driver is not None:
            self._decide(t, y)

    def done(self, t: float, y) -> bool:
        """The route is driven: the train stands at its end."""
        return (self.driver is not None and self.driver.finished
                and abs(self._state(y)[1]) < STOPPED_SPEED)

    def log(self) -> list:
        own = self.driver.log if self.driver is not None else []
        return list(own) + list(self.entries_log)

    def notes(self) -> list:
        """(t, text) of what did not go to plan: overruns, overspeed, a stop short."""
        return list(self.driver.notes) if self.driver is not None else []


KIND = Kind(
    name="driver",
    description=__doc__,
    parameters=PARAMETERS,
    ports=PORTS,
    stages=(Stage("status", status, writes=("action", "brake_demand"), role="output"),),
    events=EVENTS,
    event_kernel=events,
    event_reads=("speed", "distance"),
    outputs=(
        Output("driver_action", "action", "1", "driver's action: 0 coast, 1 power, 2 brake, 3 stand"),
        Output("brake_demand", "brake_demand", "1",
               "brake level commanded at the brake valve (1: full service or emergency)"),
    ),
    hybrid=DriverHybrid,
)
