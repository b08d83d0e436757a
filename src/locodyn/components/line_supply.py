"""Component kind ``line_supply``: substations and catenary feeding the pantograph.

The pantograph at chainage x = route_start + distance − pantograph_offset sees
U_p = U_0 − R_th(x) I (:mod:`locodyn.traction.supply`): the no-load voltage of the substations
less the drop of the train's line current I over the Thévenin resistance of the one or two
substations feeding it. The traction circuit reads U_p as its terminal voltage while its line
breaker is closed. Energy terms: the substations deliver U_0 I, the supply's resistances take
R_th I². Data blob: the substations' chainages, increasing.
"""

from numba import njit

from ..traction.supply import supply_resistance
from .base import Kind, Output, Parameter, Port, Stage, kind_columns

PARAMETERS = (
    Parameter("voltage", "V", "no-load voltage of the substations"),
    Parameter("internal_resistance", "ohm", "internal resistance of each substation"),
    Parameter("resistance_per_metre", "ohm/m", "catenary and rail return per metre of line"),
    Parameter("substations", "1", "number of substations"),
    Parameter("route_start", "m", "chainage of the locomotive's front at distance 0"),
    Parameter("pantograph_offset", "m", "distance of the pantograph behind the locomotive's front"),
)
PORTS = (
    Port("line_current", "A", "in", "line current of the train"),
    Port("distance", "m", "in", "distance travelled by the locomotive"),
    Port("pantograph_voltage", "V", "out", "voltage at the pantograph"),
    Port("supply_resistance", "ohm", "out", "Thévenin resistance of the supply at the pantograph"),
    Port("substation_power", "W", "add", "power the substations deliver", optional=True),
    Port("supply_loss", "W", "add", "loss in substations, catenary and rail return", optional=True),
)
P, L, _ = kind_columns(PARAMETERS, PORTS, uses_data=True)


@njit(cache=True)
def voltage(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        o = int(l[i, L.data])
        position = p[i, P.route_start] + s[l[i, L.distance]] - p[i, P.pantograph_offset]
        resistance = supply_resistance(position, d[o:o + int(p[i, P.substations])],
                                       p[i, P.internal_resistance], p[i, P.resistance_per_metre])
        current = s[l[i, L.line_current]]
        s[l[i, L.supply_resistance]] = resistance
        s[l[i, L.pantograph_voltage]] = p[i, P.voltage] - resistance * current
        s[l[i, L.substation_power]] += p[i, P.voltage] * current
        s[l[i, L.supply_loss]] += resistance * current * current


KIND = Kind(
    name="line_supply",
    description=__doc__,
    parameters=PARAMETERS,
    ports=PORTS,
    uses_data=True,
    stages=(Stage("voltage", voltage, reads=("line_current", "distance"),
                  writes=("pantograph_voltage", "supply_resistance", "substation_power",
                          "supply_loss")),),
    outputs=(
        Output("supply_resistance", "supply_resistance", "ohm",
               "Thévenin resistance of substations and catenary at the pantograph"),
    ),
)
