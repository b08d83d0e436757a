"""Component kind ``train_brake``: the air brake of a trailing train's vehicle groups.

Per group k a brake-cylinder pressure p_k (state) approaches its target with a first-order lag
(:mod:`locodyn.mechanics.braking`); the groups' targets and time constants are set between
segments as the brake pipe's command reaches each group (:mod:`.brake_pipe`). The blocks' (pads')
normal force is proportional to the pressure, N_k = N_max p_k / p_max, and the retarding force
B_k = μ N_k r_f/r tanh(v_k/v_c) opposes the group's motion, with Karwatzki's friction of
cast-iron blocks at the force per block and the group's speed, or a constant pad friction. Its
power B_k v_k is the brake loss.

Data blob: per group its target pressure [Pa] and time constant [s], set by the hybrid.
"""

from __future__ import annotations

from dataclasses import dataclass

from numba import njit

from ..mechanics.braking import brake_force, cylinder_pressure_rate
from .base import Kind, Output, Parameter, Port, State, Stage, kind_columns
from .brake_pipe import BrakePipeHybrid, BrakeUnit
from .train_consist import GROUP_DIMS

PARAMETERS = (
    Parameter("groups", "1", "number of vehicle groups"),
    Parameter("maximum_pressure", "Pa", "brake-cylinder pressure of a full application"),
    Parameter("maximum_normal_force", "N", "block (pad) normal force of one group at full pressure"),
    Parameter("blocks", "1", "blocks (pads) of one group, sharing its normal force"),
    Parameter("material", "1", "0 cast-iron blocks (Karwatzki), 1 disc pads (constant friction)"),
    Parameter("pad_friction", "1", "friction coefficient of disc pads"),
    Parameter("radius_ratio", "1", "friction radius over wheel radius (1 for tread blocks)"),
    Parameter("creep_speed", "m/s", "speed over which the brake force fades in from standstill"),
)
STATES = (State("cylinder_pressure", "Pa", 1e5, "brake-cylinder pressure of each group",
                count="groups"),)
PORTS = (
    Port("speed", "m/s", "in", "speed of each group", count="groups"),
    Port("brake_force", "N", "out", "retarding force of each group's brake", count="groups"),
    Port("cylinder_pressure", "Pa", "out", "brake-cylinder pressure of each group", count="groups"),
    Port("brake_loss", "W", "add", "power dissipated by the brake", optional=True),
)
P, L, _ = kind_columns(PARAMETERS, PORTS, uses_data=True)


@njit(cache=True)
def forces(t, y, dydt, s, p, l, x, d):
    """Cylinder pressure rates, brake forces and their power."""
    for i in range(p.shape[0]):
        n = int(p[i, P.groups])
        o = int(l[i, L.data])
        for k in range(n):
            pressure = y[x[i] + k]
            dydt[x[i] + k] = cylinder_pressure_rate(pressure, d[o + 2 * k], d[o + 2 * k + 1])
            normal = p[i, P.maximum_normal_force] * max(pressure, 0.0) / p[i, P.maximum_pressure]
            speed = s[l[i, L.speed] + k]
            force = brake_force(normal, p[i, P.blocks], p[i, P.material], p[i, P.pad_friction],
                                p[i, P.radius_ratio], speed, p[i, P.creep_speed])
            s[l[i, L.brake_force] + k] = force
            s[l[i, L.cylinder_pressure] + k] = pressure
            s[l[i, L.brake_loss]] += force * speed


@dataclass(frozen=True)
class TrainBrakeData:
    """Plain data of a train's brake: a :class:`BrakeUnit` per group (distance of its centre
    behind the brake valve, propagation speeds, pressures and time constants)."""

    units: tuple


class TrainBrakeHybrid(BrakePipeHybrid):
    """Sets each group's cylinder target as the brake pipe's command reaches it."""

    def __init__(self, system, tables):
        self.rows = []
        self.units = []
        for instance in tables.instances:
            for k, unit in enumerate(instance.extra.units):
                self.rows.append((instance.row, k))
                self.units.append(unit)
        super().__init__(system, tables)

    def pressure(self, unit, y) -> float:
        row, k = self.rows[unit]
        return float(y[self.tables.x[row] + k])

    def set_target(self, unit, target, time_constant) -> None:
        row, k = self.rows[unit]
        o = int(self.tables.l[row, L.data])
        self.tables.d[o + 2 * k] = target
        self.tables.d[o + 2 * k + 1] = time_constant


KIND = Kind(
    name="train_brake",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    uses_data=True,
    stages=(Stage("forces", forces, reads=("speed",),
                  writes=("brake_force", "cylinder_pressure", "brake_loss")),),
    outputs=(
        Output("train_brake_cylinder_pressure", "cylinder_pressure", "Pa",
               "brake-cylinder pressure of each vehicle group of the train", GROUP_DIMS),
        Output("train_brake_force", "brake_force", "N",
               "retarding force of the brake of each vehicle group of the train", GROUP_DIMS),
    ),
    hybrid=TrainBrakeHybrid,
)
