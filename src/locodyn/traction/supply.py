"""DC line supply: substations with an internal resistance feeding the catenary.

Each substation is a source of the no-load voltage U_0 behind its internal resistance R_i
(rectifier group and feeder); the catenary with its rail return has the resistance r' per metre of
line. A train at chainage x between two substations a < x < b is fed from both ends, the two paths
R_1 = R_i + r'(x − a) and R_2 = R_i + r'(b − x) in parallel; beyond the first or the last
substation it is fed from that one alone. By Thévenin (Ohm's law on the two paths):

.. math:: U_p = U_0 - R_{th} I, \\quad R_{th} = \\frac{R_1 R_2}{R_1 + R_2}

with I the train's line current. The substations give U_0 I, the supply's resistances take
R_th I² (the sum of I_1² R_1 + I_2² R_2 over the two paths). Other trains on the section and the
substations' no-load regulation are not modelled.
"""

from numba import njit


@njit(cache=True)
def supply_resistance(position, substations, internal_resistance, resistance_per_metre):
    """Thévenin resistance R_th [Ω] of the supply seen from a train at position [m].

    substations [m]: their chainages, increasing (at least one); internal_resistance [Ω] of each;
    resistance_per_metre [Ω/m] of catenary and rail return together.
    """
    n = substations.shape[0]
    if position <= substations[0]:
        return internal_resistance + resistance_per_metre * (substations[0] - position)
    if position >= substations[n - 1]:
        return internal_resistance + resistance_per_metre * (position - substations[n - 1])
    k = 0
    while substations[k + 1] < position:
        k += 1
    behind = internal_resistance + resistance_per_metre * (position - substations[k])
    ahead = internal_resistance + resistance_per_metre * (substations[k + 1] - position)
    return behind * ahead / (behind + ahead)


@njit(cache=True)
def pantograph_voltage(position, current, substations, voltage, internal_resistance,
                       resistance_per_metre):
    """Voltage at the pantograph [V]: U_0 − R_th I for a line current [A] at position [m]."""
    return voltage - supply_resistance(position, substations, internal_resistance,
                                       resistance_per_metre) * current
