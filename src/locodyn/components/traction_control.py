"""Component kind ``traction_control``: main controller, contactor program and protection relays.

The compiled part is the relays' root functions, each crossing zero when its relay acts:
overcurrent (largest branch current reaches the trip setting), notching (the current falls below
the limit while a step waits for it), motor overspeed, and the wheel-slip relay's pick-up and
drop-out (spread of the motor speeds of the drives' rigid rotation, so torsional vibration does not
trip it). The Python part (:class:`ControlHybrid`) is the controller of
:mod:`locodyn.traction.controller`: between integration segments it acts on those events and on
its own schedule and sets the circuit's discrete parameters (supply voltage, branch resistance,
connection, shunt), keeping the inductor currents continuous across every change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ..traction.circuit import switched_currents
from ..traction.controller import AutomaticPlan, ContactorDelays, Controller, DriverPlan, TablePlan
from .base import Event, Hybrid, Kind, Output, Parameter, Port, Stage, kind_columns
from .traction_circuit import L as CIRCUIT_LINKS, P as CIRCUIT

PARAMETERS = (
    Parameter("branches", "1", "branches of the controlled circuit"),
    Parameter("motors", "1", "motors of the controlled circuit"),
    Parameter("overcurrent_trip", "A", "overcurrent relay setting"),
    Parameter("maximum_motor_speed", "rad/s", "motor overspeed limit"),
    Parameter("slip_relay_pickup", "rad/s", "motor speed spread at which the slip relay picks up"),
    Parameter("slip_relay_dropout", "rad/s", "spread at which it drops out"),
    Parameter("current_limit", "A", "notching current limit (automatic program)", discrete=True),
    Parameter("notch_armed", "1", "a step waits for the current to fall", discrete=True),
    Parameter("overspeed_armed", "1", "overspeed relay armed", discrete=True),
    Parameter("slip_relay_armed", "1", "slip relay in service", discrete=True),
    Parameter("slip_relay_picked", "1", "slip relay picked up", discrete=True),
    Parameter("controller_position", "1", "main controller position", discrete=True),
    Parameter("field_weakening_step", "1", "field-weakening step", discrete=True),
    Parameter("line_breaker_closed", "1", "line breaker closed (1) or open (0)", discrete=True),
    Parameter("peak_branch_current", "A", "largest branch current met in this segment", discrete=True),
    Parameter("peak_branch_time", "s", "when it was met", discrete=True),
    Parameter("peak_line_current", "A", "largest line current met in this segment", discrete=True),
    Parameter("peak_line_time", "s", "when it was met", discrete=True),
    Parameter("step_back_current", "A", "a driver steps back above this current (0: never)",
              discrete=True),
)
PORTS = (
    Port("branch_current", "A", "in", "current of each branch", count="branches"),
    Port("motor_speed", "rad/s", "in", "rotor speed of each drive's rigid rotation", count="motors"),
    Port("controller_position", "1", "out", "main controller position"),
    Port("field_weakening_step", "1", "out", "field-weakening step"),
    Port("line_breaker_closed", "1", "out", "line breaker closed"),
)
EVENTS = (
    Event("overcurrent", -1, "largest branch current reaches the trip setting"),
    Event("notch", 1, "motor current falls below the notching limit"),
    Event("overspeed", -1, "a motor reaches its maximum speed"),
    Event("slip_pickup", -1, "motor speed spread reaches the slip relay's pick-up"),
    Event("slip_dropout", -1, "motor speed spread falls to the drop-out"),
    Event("step_back", -1, "largest branch current rises through a driver's step-back current"),
)
P, L, _ = kind_columns(PARAMETERS, PORTS)


@njit(cache=True)
def status(t, y, dydt, s, p, l, x, d):
    """The controller's discrete state as signals, for the results."""
    for i in range(p.shape[0]):
        s[l[i, L.controller_position]] = p[i, P.controller_position]
        s[l[i, L.field_weakening_step]] = p[i, P.field_weakening_step]
        s[l[i, L.line_breaker_closed]] = p[i, P.line_breaker_closed]


@njit(cache=True)
def events(t, y, g, s, p, l, x, d):
    """Root functions of the relays (order of EVENTS); an unarmed relay's is constant 1. Also
    keeps the largest branch and line currents met, for the run's summary."""
    for i in range(p.shape[0]):
        largest = 0.0
        line = 0.0
        for b in range(int(p[i, P.branches])):
            largest = max(largest, abs(s[l[i, L.branch_current] + b]))
            line += s[l[i, L.branch_current] + b]
        # the root function is evaluated at every step the integrator takes: it sees the peaks
        # (the hybrid keeps them only where the step was not beyond the segment's end)
        if largest > p[i, P.peak_branch_current]:
            p[i, P.peak_branch_current] = largest
            p[i, P.peak_branch_time] = t
        if p[i, P.line_breaker_closed] != 0.0 and abs(line) > p[i, P.peak_line_current]:
            p[i, P.peak_line_current] = abs(line)
            p[i, P.peak_line_time] = t
        fastest = 0.0
        slowest = math.inf
        for k in range(int(p[i, P.motors])):
            speed = abs(s[l[i, L.motor_speed] + k])
            fastest = max(fastest, speed)
            slowest = min(slowest, speed)
        spread = fastest - slowest
        picked = p[i, P.slip_relay_picked] != 0.0
        o = i * 6
        g[o] = p[i, P.overcurrent_trip] - largest
        g[o + 1] = p[i, P.current_limit] - largest if p[i, P.notch_armed] != 0.0 else 1.0
        g[o + 2] = p[i, P.maximum_motor_speed] - fastest if p[i, P.overspeed_armed] != 0.0 else 1.0
        g[o + 3] = (p[i, P.slip_relay_pickup] - spread
                    if p[i, P.slip_relay_armed] != 0.0 and not picked else 1.0)
        g[o + 4] = spread - p[i, P.slip_relay_dropout] if picked else 1.0
        g[o + 5] = p[i, P.step_back_current] - largest if p[i, P.step_back_current] > 0.0 else 1.0


@dataclass(frozen=True)
class CircuitProgram:
    """What the controller switches, as plain data.

    line_voltage [V]; rheostat [Ω] per position 1..N; position_connection: the connection of each
    position (index into connections); connections: per connection, the branch (0-based) of each
    field group; shunts [Ω] per field-weakening step 1..; fixed_resistance, discharge_resistance [Ω]
    per branch; plan and delays of the travel program; circuit: the controlled circuit's label.
    """

    line_voltage: float
    rheostat: tuple
    position_connection: tuple
    connections: tuple
    shunts: tuple
    fixed_resistance: float
    discharge_resistance: float
    plan: TablePlan | AutomaticPlan | DriverPlan
    delays: ContactorDelays
    circuit: str
    motor_group: tuple = ()  # field group (0-based) of each motor
    armature_inductance: tuple = ()  # [H] per motor
    field_inductance: tuple = ()  # [H] per motor
    switching_loss: str = ""  # label of the energy term the contactors' arc energy goes to
    slip_protection: bool = True  # the wheel-slip relay acts (in every travel program)


class ControlHybrid(Hybrid):
    """The controllers of all control instances, each acting on its circuit."""

    def __init__(self, system, tables):
        self.tables = tables
        self.circuits = system.table("traction_circuit")
        self.units = []
        for instance in tables.instances:
            program: CircuitProgram = instance.extra
            circuit_row = self.circuits.row(program.circuit)
            controller = Controller(program=program.plan, delays=program.delays,
                                    slip_protection=program.slip_protection)
            self.units.append((instance.row, program, circuit_row, controller))
        self.switching_state = {
            program.switching_loss: system.find(program.switching_loss).state_offset
            for _, program, _, _ in self.units if program.switching_loss}

    def _largest_current(self, circuit_row, y) -> float:
        p = self.circuits.p[circuit_row]
        first = self.circuits.x[circuit_row]
        return float(np.max(np.abs(y[first:first + int(p[CIRCUIT.active_branches])])))

    def _apply(self, unit, y) -> None:
        row, program, circuit_row, c = unit
        p = self.circuits.p[circuit_row]
        d = self.circuits.d
        motors = int(p[CIRCUIT.motors])
        groups = int(p[CIRCUIT.groups])
        branch_base = int(self.circuits.l[circuit_row, CIRCUIT_LINKS.data]) + motors
        first = int(self.circuits.x[circuit_row])
        field = first + int(p[CIRCUIT.branches])
        connected = c.breaker_closed and c.position > 0
        old_map = [int(d[branch_base + g]) for g in range(groups)]
        old_active = int(p[CIRCUIT.active_branches])
        if c.position > 0:
            new_map = list(program.connections[program.position_connection[c.position - 1]])
        else:
            new_map = old_map
        active = max(new_map) + 1
        rheostat = program.rheostat[c.position - 1] if c.position > 0 else 0.0
        p[CIRCUIT.supply_voltage] = program.line_voltage if connected else 0.0
        p[CIRCUIT.branch_resistance] = rheostat + program.fixed_resistance + (
            0.0 if connected else program.discharge_resistance)
        shunted = c.weakening > 0
        if shunted:
            p[CIRCUIT.shunt_resistance] = program.shunts[c.weakening - 1]
        was_shunted = bool(p[CIRCUIT.shunted])
        if new_map != old_map or active != old_active or shunted != was_shunted:
            branches = int(p[CIRCUIT.branches])
            branch, fields, dissipated = switched_currents(
                y[first:first + branches], y[field:field + groups], program.motor_group, old_map,
                new_map, was_shunted, shunted, program.armature_inductance, program.field_inductance)
            y[first:first + branches] = branch
            y[field:field + groups] = fields
            if program.switching_loss:
                y[self.switching_state[program.switching_loss]] += dissipated
            for g in range(groups):
                d[branch_base + g] = new_map[g]
            p[CIRCUIT.active_branches] = active
            p[CIRCUIT.shunted] = float(shunted)
        q = self.tables.p[row]
        q[P.current_limit] = getattr(program.plan, "current_limit", 0.0)
        q[P.notch_armed] = float(c.notch_armed)
        q[P.slip_relay_armed] = float(c.slip_relay_active)
        q[P.slip_relay_picked] = float(c.slip_relay_picked)
        q[P.controller_position] = c.position
        q[P.field_weakening_step] = c.weakening
        q[P.line_breaker_closed] = float(c.breaker_closed)
        # a driver steps back half-way between the notching limit and the trip
        q[P.step_back_current] = (0.5 * (q[P.current_limit] + q[P.overcurrent_trip])
                                  if c.step_back_armed else 0.0)

    def start(self, y) -> None:
        self.peaks = {"peak_armature_current": 0.0, "peak_line_current": 0.0}
        for unit in self.units:
            q = self.tables.p[unit[0]]
            q[P.overspeed_armed] = 1.0
            self._apply(unit, y)
        self._reset_peaks()

    def _reset_peaks(self) -> None:
        for unit in self.units:
            q = self.tables.p[unit[0]]
            q[P.peak_branch_current] = q[P.peak_line_current] = 0.0
            q[P.peak_branch_time] = q[P.peak_line_time] = -math.inf

    def _keep_peaks(self, t: float, y) -> None:
        """At a segment's end t [s]: keep the peaks the root function met up to t. A step the
        integrator took beyond t (to locate an event, or past the segment's end) was not part of
        the run; then the value at t stands in for the segment."""
        for row, _, circuit_row, _ in self.units:
            q = self.tables.p[row]
            first = int(self.circuits.x[circuit_row])
            branches = y[first:first + int(self.circuits.p[circuit_row, CIRCUIT.active_branches])]
            now = float(np.max(np.abs(branches))) if branches.size else 0.0
            for name, peak, when, value in (
                    ("peak_armature_current", P.peak_branch_current, P.peak_branch_time, now),
                    ("peak_line_current", P.peak_line_current, P.peak_line_time,
                     abs(float(np.sum(branches))) if q[P.line_breaker_closed] else 0.0)):
                kept = q[peak] if q[when] <= t + 1e-12 else value
                self.peaks[name] = max(self.peaks[name], kept)
        self._reset_peaks()

    def finish(self, t: float, y) -> None:
        self._keep_peaks(t, y)

    def next_time(self, t: float) -> float:
        return min((unit[3].next_time(t) for unit in self.units), default=math.inf)

    def at_time(self, t: float, y) -> None:
        self._keep_peaks(t, y)
        for unit in self.units:
            unit[3].at_time(t, self._largest_current(unit[2], y))
            self._apply(unit, y)

    def at_event(self, row: int, event: str, t: float, y) -> None:
        self._keep_peaks(t, y)
        unit = self.units[row]
        controller = unit[3]
        if event == "overcurrent":
            controller.trip(t, self._largest_current(unit[2], y))
        elif event == "notch":
            controller.current_fell_below_limit(t)
        elif event == "slip_pickup":
            controller.slip_detected(t)
        elif event == "slip_dropout":
            controller.slip_ended(t)
        elif event == "overspeed":
            self.tables.p[row, P.overspeed_armed] = 0.0
            controller.overspeed(t, float(self.tables.p[row, P.maximum_motor_speed]))
        elif event == "step_back":
            controller.current_too_high(t)
        self._apply(unit, y)

    def command_power(self, t: float, y) -> None:
        """A driver asks for power at t [s] (see :meth:`Controller.command_power`)."""
        self._keep_peaks(t, y)
        for unit in self.units:
            unit[3].command_power(t)
            self._apply(unit, y)

    def command_off(self, t: float, y) -> None:
        """Shut off at t [s]: every controller back to 0 through its contactor sequence."""
        self._keep_peaks(t, y)
        for unit in self.units:
            unit[3].command_off(t)
            self._apply(unit, y)

    def log(self) -> list:
        return [entry for unit in self.units for entry in unit[3].log]

    def protection_log(self) -> list:
        return [entry for unit in self.units for entry in unit[3].protection_log]

    def extremes(self) -> dict:
        """Peaks the integrator met between the samples: largest branch and line current [A]."""
        return dict(self.peaks)


KIND = Kind(
    name="traction_control",
    description=__doc__,
    parameters=PARAMETERS,
    ports=PORTS,
    stages=(Stage("status", status, writes=("controller_position", "field_weakening_step",
                                              "line_breaker_closed"), role="output"),),
    events=EVENTS,
    event_kernel=events,
    event_reads=("branch_current", "motor_speed"),
    outputs=(
        Output("controller_position", "controller_position", "1", "main controller position (0 = off)"),
        Output("field_weakening_step", "field_weakening_step", "1", "field-weakening step (0 = full field)"),
        Output("line_breaker_closed", "line_breaker_closed", "1", "line breaker closed (1) or open (0)"),
    ),
    hybrid=ControlHybrid,
)
