"""The driver: follows a route's speed limits with power, coasting and the brake.

Between integration segments the driver looks at the train's speed v and the chainages of its
front and rear, and chooses one of

- **power**: the controller notches up (automatic notching at the current limit) to its final
  position and field weakening;
- **coast**: the controller returns to 0 through its contactor sequence, brakes released;
- **brake**: the controller at 0, the brake applied at a level (a fraction of a full service
  application) chosen from the deceleration the next restriction needs;
- **stand**: stopped at a timetable stop (brake held for the dwell time) or at the route's end.

The target speed is the lowest limit under the whole train (a lower limit holds until the rear
has passed its end) and, for every restriction ahead — a lower limit, a stop, the end — the speed
its braking curve allows at the front's position:

.. math:: v_{allow} = \\sqrt{v_j^2 + 2 a_{plan} \\max(0, s_j - s_f - v t_r)}

with the planned deceleration a_plan and the brake's response time t_r (pipe propagation plus
cylinder filling). Power is taken below target − on_band and cut above target − off_band (a
hysteresis that keeps the contactors from hunting); above target + brake_band the brake is
applied. Decisions follow the compiled events of the driver's kind (the speed crossing a band, the
front reaching a braking curve or the rear clearing a limit) and a periodic look while braking.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from .route import Route

STOPPED_SPEED = 0.05
"""[m/s] below this the train counts as standing."""
ROOT_TOLERANCE = 1e-6
"""[m/s] a speed this close to an event's threshold is on it: far above the root finder's
location error, far below any of the driver's bands."""

STANDARD_GRAVITY = 9.80665
HOLDING_TIME = 20.0
"""[s] a driver holding the speed on a falling grade takes back an overspeed over about this."""


def _above(speed: float, threshold: float) -> bool:
    """Whether the speed [m/s] has risen to the threshold: an event stops the integration on it,
    to within the root finder's error on either side, and the decision there must see it crossed
    (else the event, re-armed on its own root, would never fire again)."""
    return speed > threshold - ROOT_TOLERANCE


def _below(speed: float, threshold: float) -> bool:
    """Whether the speed [m/s] has fallen to the threshold (see :func:`_above`)."""
    return speed < threshold + ROOT_TOLERANCE


class DriverAction(IntEnum):
    """What the driver does (the results' ``driver_action``)."""

    COAST = 0
    POWER = 1
    BRAKE = 2
    STAND = 3


@dataclass(frozen=True)
class DriverSettings:
    """The driver's habits, SI units.

    planned_deceleration [m/s²] of the braking curves; response_time [s] of the brake, counted at
    the initial speed; on_band, off_band [m/s]: power below target − on_band, cut at target −
    off_band; brake_band [m/s]: brake above target + brake_band; look_interval [s] while braking;
    stop_tolerance [m]: how far short of a stop the train may stand; minimum_brake: the lowest
    brake level applied [1]; full_service_deceleration [m/s²]: what a full service application
    gives, the driver's estimate to choose the level; heartbeat [s]: the longest time between two
    looks.
    """

    planned_deceleration: float = 0.5
    response_time: float = 4.0
    on_band: float = 8.0 / 3.6
    off_band: float = 1.0 / 3.6
    brake_band: float = 3.0 / 3.6
    look_interval: float = 1.0
    stop_tolerance: float = 5.0
    minimum_brake: float = 0.2
    full_service_deceleration: float = 0.7
    heartbeat: float = 30.0
    full_service_table: tuple = ()  # ((speed [m/s], deceleration [m/s²] per level), ...)
    levels: tuple = ()  # the brake levels [1] of the table's columns, increasing

    def deceleration(self, level: float, speed: float) -> float:
        """The deceleration [m/s²] a brake level [1] gives at a speed [m/s] (the table, or the
        constant estimate times the level)."""
        if not self.full_service_table:
            return level * self.full_service_deceleration
        speeds = [row[0] for row in self.full_service_table]
        column = [float(np.interp(level, self.levels, row[1])) for row in self.full_service_table]
        return float(np.interp(speed, speeds, column))


class BrakingTable:
    """What each brake level of the settings' table does: the deceleration a(ℓ, v) [m/s²] on
    level track, and the distance ∫ u / (a(ℓ, u) + g i) du [m] it takes between two speeds on a
    grade i."""

    def __init__(self, settings: DriverSettings):
        if settings.full_service_table:
            self.speeds = np.array([row[0] for row in settings.full_service_table])
            self.decelerations = np.array([row[1] for row in settings.full_service_table]).T
            self.levels = np.asarray(settings.levels, float)
        else:
            self.speeds = np.linspace(0.0, 50.0, 51)
            self.levels = np.linspace(0.0, 1.0, 11)
            self.decelerations = np.outer(self.levels, np.full(self.speeds.size,
                                                               settings.full_service_deceleration))

    def distances(self, speed: float, target: float, grade: float = 0.0) -> np.ndarray:
        """[m] at each table level from speed to target [m/s] on a grade [1] (inf where the level
        does not slow the train there)."""
        grid = np.linspace(target, speed, 33)
        rows = np.array([np.interp(grid, self.speeds, row) for row in self.decelerations])
        net = rows + STANDARD_GRAVITY * grade
        with np.errstate(divide="ignore"):
            integrand = np.where(net > 1e-3, grid[None, :] / np.maximum(net, 1e-3), np.inf)
        steps = 0.5 * (integrand[:, 1:] + integrand[:, :-1]) * np.diff(grid)[None, :]
        return steps.sum(axis=1)

    def level_for(self, speed: float, target: float, room: float, grade: float = 0.0) -> float:
        """The constant level [1] that brakes from speed to target [m/s] within room [m]."""
        if speed <= target:
            return 0.0
        reach = 1.0 / np.maximum(self.distances(speed, target, grade), 1e-9)  # rises with ℓ
        reach = np.maximum.accumulate(reach)
        return float(np.clip(np.interp(1.0 / max(room, 1e-9), reach, self.levels), 0.0, 1.0))

    def holding_level(self, speed: float, deceleration: float) -> float:
        """The level [1] whose deceleration on level track at speed [m/s] is the one given."""
        column = np.array([np.interp(speed, self.speeds, row) for row in self.decelerations])
        column = np.maximum.accumulate(column)
        return float(np.clip(np.interp(deceleration, column, self.levels), 0.0, 1.0))


@dataclass
class Command:
    """The driver's decision: action, brake level [1] and the events to arm."""

    action: DriverAction
    brake_level: float = 0.0
    speed_above: float = math.inf  # [m/s] look again when v rises through this
    speed_below: float = -math.inf  # [m/s] ... or falls through this
    curve: tuple = ()  # (s_j [m], v_j [m/s], offset [m/s]): look when v reaches v_allow − offset
    clear: float = math.inf  # [m] look when the rear passes this chainage
    look_at: float = math.inf  # [s] look again at this time at the latest


@dataclass
class Driver:
    """The driver's state and decisions over a route (plain Python; see the module docstring)."""

    route: Route
    train_length: float  # [m] locomotive and train, front to rear
    settings: DriverSettings = field(default_factory=DriverSettings)
    action: DriverAction = DriverAction.COAST
    next_stop: int = 0
    departure: float = math.inf  # [s] when a standing train departs
    finished: bool = False
    log: list = field(default_factory=list)  # (t, text)
    notes: list = field(default_factory=list)  # (t, text) of what did not go to plan
    _overspeed_noted: float = -math.inf

    def __post_init__(self):
        self.table = BrakingTable(self.settings)

    # --- what is ahead -------------------------------------------------------------------------
    def restrictions(self, front: float):
        """(chainage [m], speed [m/s], kind) of every restriction ahead of the front."""
        found = []
        starts, limits = self.route.limit_starts, self.route.limits
        for k in range(1, len(starts)):
            if starts[k] > front and limits[k] < limits[k - 1]:
                found.append((float(starts[k]), float(limits[k]), "limit"))
        if self.next_stop < len(self.route.stops):
            found.append((float(self.route.stops[self.next_stop][0]), 0.0, "stop"))
        else:
            found.append((float(self.route.end), 0.0, "end"))
        return found

    def allowed(self, front: float, speed: float, position: float, target: float) -> float:
        """The speed [m/s] a restriction (position [m], target [m/s]) allows at the front."""
        s = self.settings
        room = max(0.0, position - front - speed * s.response_time)
        return math.sqrt(target * target + 2.0 * s.planned_deceleration * room)

    def target(self, front: float, rear: float, speed: float):
        """(target speed [m/s], governing restriction or None) at this position and speed."""
        best = self.route.lowest_limit(rear, front)
        governing = None
        for position, limit, kind in self.restrictions(front):
            allowed = self.allowed(front, speed, position, limit)
            if allowed < best:
                best, governing = allowed, (position, limit, kind)
        return best, governing

    def _clear_point(self, rear: float, front: float) -> float:
        """The chainage the rear must pass for the limit under the train to rise."""
        starts, limits = self.route.limit_starts, self.route.limits
        lowest = self.route.lowest_limit(rear, front)
        for k in range(len(starts)):
            end = starts[k + 1] if k + 1 < len(starts) else math.inf
            if end > rear and starts[k] <= front and limits[k] == lowest and end < math.inf:
                return float(end)
        return math.inf

    # --- deciding ------------------------------------------------------------------------------
    def decide(self, t: float, front: float, speed: float) -> Command:
        """The decision at time t [s] with the front at chainage front [m] and speed [m/s]."""
        s = self.settings
        rear = front - self.train_length
        if self.finished:  # at or past the end: hold the train with the brake
            return Command(DriverAction.STAND if _below(speed, STOPPED_SPEED) else DriverAction.BRAKE, 1.0,
                           speed_below=STOPPED_SPEED, look_at=t + s.look_interval)
        if self.action == DriverAction.STAND:
            return self._standing(t, front, speed)
        target, governing = self.target(front, rear, speed)
        limit_here = self.route.lowest_limit(rear, front)
        if speed > limit_here + s.brake_band and t > self._overspeed_noted + 30.0:
            self._overspeed_noted = t
            self.notes.append((t, f"speed {speed * 3.6:.1f} km/h above the limit "
                                  f"{limit_here * 3.6:.0f} km/h at {front:.0f} m"))
        if governing is not None and governing[2] in ("stop", "end"):
            position = governing[0]
            if _below(speed, STOPPED_SPEED) and position - front < s.stop_tolerance + 50.0:
                return self._arrive(t, front, governing)
            if _below(speed, STOPPED_SPEED) and self.action == DriverAction.BRAKE:
                self.notes.append((t, f"stopped {position - front:.0f} m short of the "
                                      f"{governing[2]} at {position:.0f} m: draws up to it"))
                self._set(t, DriverAction.COAST, "brake released to draw up")
            if front > position + s.stop_tolerance:
                self.notes.append((t, f"overran the {'stop' if governing[2] == 'stop' else 'end'} at "
                                      f"{position:.0f} m by {front - position:.1f} m at "
                                      f"{speed * 3.6:.1f} km/h"))
                if governing[2] == "end":
                    self.finished = True
                    return Command(DriverAction.BRAKE, 1.0)
                self.next_stop += 1
                return self.decide(t, front, speed)
        stopping = governing is not None and governing[2] in ("stop", "end")
        if self.action == DriverAction.BRAKE:
            # keep braking down to a stop; for a limit, until the speed is down to it
            release = limit_here - s.off_band if governing is None else governing[1] + s.off_band
            if stopping or not _below(speed, release):
                return self._brake(t, front, speed, governing, release)
        if _above(speed, target + s.brake_band):
            release = limit_here - s.off_band if governing is None else governing[1] + s.off_band
            return self._brake(t, front, speed, governing, release)
        if _above(speed, target - s.off_band):
            action = DriverAction.COAST
        elif _below(speed, target - s.on_band):
            action = DriverAction.POWER
        else:
            action = self.action if self.action in (DriverAction.POWER, DriverAction.COAST) else DriverAction.COAST
        self._set(t, action, f"{action.name.lower()} at {speed * 3.6:.1f} km/h, target "
                             f"{target * 3.6:.1f} km/h, at {front:.0f} m")
        coasting = action == DriverAction.COAST
        command = Command(action, speed_above=limit_here + (s.brake_band if coasting else -s.off_band),
                          speed_below=target - s.on_band if coasting else -math.inf,
                          clear=self._clear_point(rear, front), look_at=t + s.heartbeat)
        ahead = self.restrictions(front)
        if ahead:
            nearest = min(ahead, key=lambda r: self.allowed(front, speed, r[0], r[1]))
            # the event fires as v reaches v_allow − offset: braking above the curve's band when
            # coasting, shutting off just below it when powering
            command.curve = (nearest[0], nearest[1], -s.brake_band if coasting else s.off_band)
        return command

    def _set(self, t: float, action: DriverAction, why: str) -> None:
        if action != self.action:
            self.log.append((t, f"driver: {why}"))
        self.action = action

    def grade_under(self, rear: float, front: float) -> float:
        """The mean grade [1] under the train (its elevation rise over its length)."""
        line = self.route.alignment
        low, high = max(rear, line.start), min(front, line.end)
        if high - low < 1.0:
            return float(line.grade(min(max(front, line.start), line.end)))
        return float((line.elevation(high) - line.elevation(low)) / (high - low))

    def _brake(self, t, front, speed, governing, release) -> Command:
        """Brake at the level the restriction needs on the grade under the train (the constant
        level that reaches its speed in the room left), or, above the limit without one, the level
        that holds the speed on the grade and takes back the overspeed; down to the release speed
        [m/s] (for a stop: to the stop)."""
        s = self.settings
        stopping = governing is not None and governing[2] in ("stop", "end")
        grade = self.grade_under(front - self.train_length, front)
        if not stopping and _below(speed, release):
            self._set(t, DriverAction.COAST, f"brake released at {speed * 3.6:.1f} km/h")
            return Command(DriverAction.COAST, speed_above=speed + s.brake_band,
                           speed_below=speed - s.on_band, look_at=t + s.look_interval)
        if governing is not None:
            position, limit, _ = governing
            lag = s.response_time if self.action != DriverAction.BRAKE else 0.5 * s.response_time
            room = max(position - front - speed * lag, 1.0)
            level = self.table.level_for(speed, limit, room, grade)
        else:
            wanted = -STANDARD_GRAVITY * grade + (speed - release) / HOLDING_TIME
            level = self.table.holding_level(speed, wanted)
        if self.action != DriverAction.BRAKE:
            level = max(level, s.minimum_brake)  # a first application is a real one
        self._set(t, DriverAction.BRAKE, f"brake at {speed * 3.6:.1f} km/h for "
                                         f"{(governing[1] if governing else release) * 3.6:.1f} km/h"
                                         f", at {front:.0f} m")
        return Command(DriverAction.BRAKE, level,
                       speed_below=STOPPED_SPEED if stopping else release,
                       look_at=t + s.look_interval)

    def _arrive(self, t, front, governing) -> Command:
        position, _, kind = governing
        short = position - front
        if kind == "end":
            self.finished = True
            self._set(t, DriverAction.STAND, f"stopped at the route's end, {short:+.1f} m short")
            if short > self.settings.stop_tolerance:
                self.notes.append((t, f"stopped {short:.1f} m short of the route's end"))
            return Command(DriverAction.STAND, 1.0)
        dwell = self.route.stops[self.next_stop][1]
        self.departure = t + dwell
        self._set(t, DriverAction.STAND, f"stopped at the stop at {position:.0f} m "
                                         f"({short:+.1f} m short), dwell {dwell:g} s")
        if short > self.settings.stop_tolerance:
            self.notes.append((t, f"stopped {short:.1f} m short of the stop at {position:.0f} m"))
        return Command(DriverAction.STAND, 1.0, look_at=self.departure)

    def _standing(self, t, front, speed) -> Command:
        if self.finished or t < self.departure - 1e-9:
            return Command(DriverAction.STAND, 1.0, look_at=self.departure)
        self.next_stop += 1
        self.departure = math.inf
        self._set(t, DriverAction.POWER, f"departs at {front:.0f} m")
        return self.decide(t, front, speed)
