"""Component kind ``traction_circuit``: DC series motors in field groups and parallel branches.

Topology as data (DESIGN §4.1, paper Fig. 3): each motor belongs to a field group (whose field
windings one field-weakening shunt bridges); each field group belongs, in the present connection,
to one of the parallel branches (EU07: series = one branch of both groups, series-parallel = one
branch per group). The controller sets between segments the supply voltage, the branch resistance
(rheostat + fixed, + discharge path once the line breaker is open), the connection (which branch
each group is in, how many branches are active) and the shunt.

The equations are those of :mod:`locodyn.traction.circuit`. Data blob per instance: each motor's
group (0-based), then each group's branch in the present connection (0-based, set by the
controller).
"""

from numba import njit

from ..traction.circuit import circuit_rates, motor_currents
from .base import Kind, Output, Parameter, Port, State, Stage, kind_columns

PARAMETERS = (
    Parameter("motors", "1", "number of motors"),
    Parameter("groups", "1", "number of field groups"),
    Parameter("branches", "1", "largest number of parallel branches of any connection"),
    Parameter("supply_voltage", "V", "voltage at the branch terminals", discrete=True),
    Parameter("branch_resistance", "ohm", "external resistance per branch", discrete=True),
    Parameter("shunt_resistance", "ohm", "field-weakening shunt of each group", discrete=True),
    Parameter("shunted", "1", "1 while field weakening is on", discrete=True),
    Parameter("active_branches", "1", "branches of the present connection", discrete=True),
    Parameter("voltage_from_signal", "1", "1: the terminals see the pantograph voltage signal",
              default=0.0),
)
STATES = (
    State("branch_current", "A", 100.0, "current of each parallel branch", count="branches"),
    State("field_group_current", "A", 100.0, "field current of each group (shunted)", count="groups"),
)
PORTS = (
    Port("armature_current", "A", "out", "armature current of each motor", count="motors"),
    Port("field_current", "A", "out", "field current of each motor", count="motors"),
    Port("branch_current", "A", "out", "current of each branch", count="branches"),
    Port("line_current", "A", "out", "line current at the pantograph"),
    Port("line_voltage", "V", "out", "voltage at the pantograph"),
    Port("motor_emf", "V", "in", "EMF of each motor", count="motors"),
    Port("motor_armature_resistance", "ohm", "in", "of each motor", count="motors"),
    Port("motor_armature_inductance", "H", "in", "of each motor", count="motors"),
    Port("motor_field_resistance", "ohm", "in", "of each motor", count="motors"),
    Port("motor_field_inductance", "H", "in", "of each motor", count="motors"),
    Port("pantograph_voltage", "V", "in", "voltage at the pantograph from the line supply",
         optional=True),
    Port("line_power", "W", "add", "power taken from the line", optional=True),
    Port("rheostat_loss", "W", "add", "loss in rheostat, fixed and discharge resistors", optional=True),
    Port("shunt_loss", "W", "add", "loss in the field-weakening shunts", optional=True),
)
P, L, X = kind_columns(PARAMETERS, PORTS, uses_data=True, states=STATES)


@njit(cache=True)
def currents(t, y, dydt, s, p, l, x, d):
    """Each motor's armature and field current, the line current and the ohmic losses."""
    for i in range(p.shape[0]):
        motors = int(p[i, P.motors])
        groups = int(p[i, P.groups])
        branches = int(p[i, P.branches])
        active = int(p[i, P.active_branches])
        shunted = p[i, P.shunted] != 0.0
        o = int(l[i, L.data])
        branch_current = y[x[i]:x[i] + branches]
        group_branch = d[o + motors:o + motors + groups]
        first = l[i, L.armature_current]
        field = l[i, L.field_current]
        motor_currents(branch_current, y[x[i] + branches:x[i] + branches + groups], d[o:o + motors],
                       group_branch, shunted, s[first:first + motors], s[field:field + motors])
        line_current = 0.0
        rheostat = 0.0
        for b in range(branches):
            current = branch_current[b] if b < active else 0.0
            s[l[i, L.branch_current] + b] = current
            line_current += current
            rheostat += p[i, P.branch_resistance] * current * current
        s[l[i, L.line_current]] = line_current if p[i, P.supply_voltage] > 0.0 else 0.0
        s[l[i, L.rheostat_loss]] += rheostat
        if shunted:
            shunt = 0.0
            for g in range(groups):
                difference = branch_current[int(group_branch[g])] - y[x[i] + branches + g]
                shunt += p[i, P.shunt_resistance] * difference * difference
            s[l[i, L.shunt_loss]] += shunt


@njit(cache=True)
def terminal(t, y, dydt, s, p, l, x, d):
    """Voltage at the branch terminals (the controller's supply voltage, or the pantograph's
    while the line breaker connects it) and the power taken from the line."""
    for i in range(p.shape[0]):
        supply = p[i, P.supply_voltage]
        if p[i, P.voltage_from_signal] != 0.0:
            supply = s[l[i, L.pantograph_voltage]] if supply > 0.0 else 0.0
        s[l[i, L.line_voltage]] = supply
        line_current = 0.0
        for b in range(int(p[i, P.branches])):
            line_current += s[l[i, L.branch_current] + b]
        s[l[i, L.line_power]] += supply * line_current


@njit(cache=True)
def rates(t, y, dydt, s, p, l, x, d):
    """dI/dt [A/s] of every branch and field group from the motors' EMFs and windings."""
    for i in range(p.shape[0]):
        motors = int(p[i, P.motors])
        groups = int(p[i, P.groups])
        branches = int(p[i, P.branches])
        o = int(l[i, L.data])
        first = x[i] + branches
        circuit_rates(
            y[x[i]:first], y[first:first + groups],
            s[l[i, L.motor_emf]:l[i, L.motor_emf] + motors],
            s[l[i, L.motor_armature_resistance]:l[i, L.motor_armature_resistance] + motors],
            s[l[i, L.motor_armature_inductance]:l[i, L.motor_armature_inductance] + motors],
            s[l[i, L.motor_field_resistance]:l[i, L.motor_field_resistance] + motors],
            s[l[i, L.motor_field_inductance]:l[i, L.motor_field_inductance] + motors],
            d[o:o + motors], d[o + motors:o + motors + groups], int(p[i, P.active_branches]),
            s[l[i, L.line_voltage]], p[i, P.branch_resistance], p[i, P.shunt_resistance],
            p[i, P.shunted] != 0.0, dydt[x[i]:first], dydt[first:first + groups],
        )


KIND = Kind(
    name="traction_circuit",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    uses_data=True,
    stages=(
        Stage("currents", currents, rates=(),
              writes=("armature_current", "field_current", "branch_current", "line_current",
                      "rheostat_loss", "shunt_loss")),
        Stage("terminal", terminal, rates=(), reads=("pantograph_voltage", "branch_current"),
              writes=("line_voltage", "line_power")),
        Stage("rates", rates,
              reads=("motor_emf", "motor_armature_resistance", "motor_armature_inductance",
                     "motor_field_resistance", "motor_field_inductance", "line_voltage")),
    ),
    outputs=(
        Output("line_voltage", "line_voltage", "V", "line voltage at the pantograph"),
        Output("line_current", "line_current", "A", "line current at the pantograph"),
    ),
)


def topology_data(motor_groups, group_branches) -> list[float]:
    """The data blob: each motor's group, then each group's branch (all 0-based)."""
    return [float(g) for g in motor_groups] + [float(b) for b in group_branches]
