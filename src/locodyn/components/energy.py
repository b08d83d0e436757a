"""Component kinds of the energy balance: accumulated energy flows and stored energies.

``energy_flow``: one instance per term (line energy, each loss): its power, summed from every
component that contributes to it, is integrated into a state — a quadrature, which nothing reads
back. ``energy_store``: one instance per stored energy (kinetic, potential, strain and magnetic),
the sum of the components' contributions at each instant. Each instance's result variable is
its entry: name, units and long name (the builder gives the term's own).
"""

from numba import njit

from .base import Kind, Output, Port, State, Stage, kind_columns

FLOW_PORTS = (Port("power", "W", "sum", "the term's power, summed over the components"),)
FLOW_STATES = (State("energy", "J", 1e4, "accumulated energy", quadrature=True),)
_, FLOW, _ = kind_columns((), FLOW_PORTS)


@njit(cache=True)
def integrate(t, y, dydt, s, p, l, x, d):
    for i in range(x.shape[0]):
        dydt[x[i]] = s[l[i, FLOW.power]]


FLOW_KIND = Kind(
    name="energy_flow",
    description=__doc__,
    states=FLOW_STATES,
    ports=FLOW_PORTS,
    stages=(Stage("integrate", integrate, reads=("power",), linear=False),),
    outputs=(Output("{entry}", "energy", "J", "accumulated energy"),),
)

STORE_KIND = Kind(
    name="energy_store",
    description=__doc__,
    ports=(Port("energy", "J", "sum", "the stored energy, summed over the components"),),
    outputs=(Output("{entry}", "energy", "J", "stored energy"),),
)
