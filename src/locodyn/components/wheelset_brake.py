"""Component kind ``wheelset_brake``: a locomotive's friction brake on one wheelset, with optional
wheel-slide protection.

The wheelset's brake cylinder fills and empties with a first-order lag (:mod:`.brake_pipe`,
:mod:`locodyn.mechanics.braking`); its blocks (pads) press with N = N_max p / p_max and give the
torque T = μ N r_f tanh(ω r / v_c) against the wheelset's rotation, μ by Karwatzki at the force per
block and the tread's speed ω r under the block (cast iron) or the pads' constant friction (disc,
r_f = radius_ratio r). The torque acts on the wheelset (its drive's ``brake_torque``), so a brake
stronger than the adhesion slows the wheel below the vehicle's speed and the transient creep
contacts slide; the brake loss is T ω.

Wheel-slide protection (``slide_protection`` = 1): when the wheelset's slip (v − ω r)/v rises
through ``slide_on`` the dump valve vents its cylinder (time constant ``vent_time_constant``);
when the slip falls back through ``slide_off`` the cylinder refills towards the commanded
pressure. The slip is taken over max(v, minimum_speed), so the protection does not act on a train
standing with its brakes applied.
"""

from __future__ import annotations

from numba import njit

from ..mechanics.braking import brake_force, cylinder_pressure_rate
from .base import Event, Kind, Output, Parameter, Port, State, Stage, kind_columns
from .brake_pipe import BrakePipeHybrid

PARAMETERS = (
    Parameter("maximum_pressure", "Pa", "brake-cylinder pressure of a full application"),
    Parameter("maximum_normal_force", "N", "block (pad) normal force on the wheelset at full pressure"),
    Parameter("blocks", "1", "blocks (pads) on the wheelset, sharing its normal force"),
    Parameter("material", "1", "0 cast-iron blocks (Karwatzki), 1 disc pads (constant friction)"),
    Parameter("pad_friction", "1", "friction coefficient of disc pads"),
    Parameter("radius_ratio", "1", "friction radius over wheel radius (1 for tread blocks)"),
    Parameter("wheel_radius", "m", "rolling radius"),
    Parameter("creep_speed", "m/s", "tread speed over which the brake torque fades in"),
    Parameter("slide_protection", "1", "1: wheel-slide protection in service"),
    Parameter("slide_on", "1", "slip at which the protection vents the cylinder"),
    Parameter("slide_off", "1", "slip at which it lets the cylinder refill"),
    Parameter("minimum_speed", "m/s", "speed below which the slip is taken over this speed"),
    Parameter("vent_time_constant", "s", "time constant of the dump valve venting the cylinder"),
    Parameter("target_pressure", "Pa", "pressure the cylinder approaches", discrete=True),
    Parameter("time_constant", "s", "time constant of the present filling or emptying",
              discrete=True, default=1.0),
    Parameter("sliding", "1", "1 while the protection vents the cylinder", discrete=True),
)
STATES = (State("cylinder_pressure", "Pa", 1e5, "brake-cylinder pressure"),)
PORTS = (
    Port("wheelset_angular_speed", "rad/s", "in", "angular speed of the wheelset"),
    Port("vehicle_speed", "m/s", "in", "speed of the vehicle"),
    Port("brake_torque", "N m", "out", "brake torque on the wheelset, opposing its rotation"),
    Port("cylinder_pressure", "Pa", "out", "brake-cylinder pressure"),
    Port("slip", "1", "out", "slip (v − ω r)/v of the wheelset, as the protection sees it"),
    Port("brake_loss", "W", "add", "power dissipated by the brake", optional=True),
)
EVENTS = (
    Event("slide_start", -1, "the wheelset's slip rises through the protection's slide_on"),
    Event("slide_end", -1, "the slip falls back through slide_off"),
)
P, L, _ = kind_columns(PARAMETERS, PORTS)


@njit(cache=True)
def forces(t, y, dydt, s, p, l, x, d):
    """Cylinder pressure rate, brake torque and its power; the slip the protection watches."""
    for i in range(p.shape[0]):
        pressure = y[x[i]]
        dydt[x[i]] = cylinder_pressure_rate(pressure, p[i, P.target_pressure], p[i, P.time_constant])
        normal = p[i, P.maximum_normal_force] * max(pressure, 0.0) / p[i, P.maximum_pressure]
        omega = s[l[i, L.wheelset_angular_speed]]
        radius = p[i, P.wheel_radius]
        rim = brake_force(normal, p[i, P.blocks], p[i, P.material], p[i, P.pad_friction],
                          p[i, P.radius_ratio], omega * radius, p[i, P.creep_speed])
        torque = rim * radius
        speed = s[l[i, L.vehicle_speed]]
        s[l[i, L.brake_torque]] = torque
        s[l[i, L.cylinder_pressure]] = pressure
        s[l[i, L.slip]] = (speed - omega * radius) / max(abs(speed), p[i, P.minimum_speed])
        s[l[i, L.brake_loss]] += torque * omega


@njit(cache=True)
def events(t, y, g, s, p, l, x, d):
    """Root functions of the wheel-slide protection (order of EVENTS); unarmed: constant 1."""
    for i in range(p.shape[0]):
        slip = s[l[i, L.slip]]
        armed = p[i, P.slide_protection] != 0.0
        sliding = p[i, P.sliding] != 0.0
        g[2 * i] = p[i, P.slide_on] - slip if armed and not sliding else 1.0
        g[2 * i + 1] = slip - p[i, P.slide_off] if armed and sliding else 1.0


class WheelsetBrakeHybrid(BrakePipeHybrid):
    """The locomotive's brake cylinders: the brake pipe's command, and the slide protection."""

    def __init__(self, system, tables):
        self.units = [instance.extra for instance in tables.instances]
        self.labels = [instance.label for instance in tables.instances]
        super().__init__(system, tables)
        self.protection_entries: list = []

    def start(self, y) -> None:
        self.protection_entries = []
        for q in self.tables.p:
            q[P.sliding] = 0.0
        super().start(y)

    def pressure(self, unit, y) -> float:
        return float(y[self.tables.x[unit]])

    def set_target(self, unit, target, time_constant) -> None:
        q = self.tables.p[unit]
        if q[P.sliding] != 0.0:
            return  # venting: the command waits for the slide to end
        q[P.target_pressure] = target
        q[P.time_constant] = time_constant

    def at_event(self, row: int, event: str, t: float, y) -> None:
        q = self.tables.p[row]
        if event == "slide_start":
            q[P.sliding] = 1.0
            q[P.target_pressure] = 0.0
            q[P.time_constant] = q[P.vent_time_constant]
            self.entries.append((t, f"wheel-slide protection vents the brake of {self.labels[row]}"))
            self.protection_entries.append((t, f"wheel-slide protection acted on {self.labels[row]}"))
        elif event == "slide_end":
            q[P.sliding] = 0.0
            self.entries.append((t, f"wheel-slide protection refills the brake of {self.labels[row]}"))
            self.apply(row, y)

    def protection_log(self) -> list:
        return list(self.protection_entries)


KIND = Kind(
    name="wheelset_brake",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    stages=(Stage("forces", forces, reads=("wheelset_angular_speed", "vehicle_speed"),
                  writes=("brake_torque", "cylinder_pressure", "slip", "brake_loss")),),
    events=EVENTS,
    event_kernel=events,
    event_reads=("slip",),
    outputs=(
        Output("brake_cylinder_pressure", "cylinder_pressure", "Pa",
               "brake-cylinder pressure of the locomotive's brake on each wheelset"),
        Output("brake_torque", "brake_torque", "N m",
               "friction brake torque on each wheelset of the locomotive (opposing its rotation)"),
    ),
    hybrid=WheelsetBrakeHybrid,
)
