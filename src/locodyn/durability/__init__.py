"""Drive-train durability: load spectra, Miner damage, duty → life, on the S–N curves and gear
stresses of :mod:`locodyn.fatigue`.

``spectra`` and ``damage`` work on arrays and results; ``data`` takes the gear pair and the S–N
curves from a run's vehicle description (K_v = 1 for runs with mesh excitation); ``duty`` runs or
reads the runs of a duty cycle and returns a Dataset; ``tables`` and ``plots`` present it.
"""

from .damage import (
    component_damage,
    cycles_damage,
    damage_equivalent_load,
    engagement_loads,
    miner_damage,
    rainflow_damage,
    run_damage,
)
from ..fatigue import iso6336
from ..fatigue.errors import DurabilityError
from ..fatigue.parameters import Component, DurabilityParameters, GearPair
from ..fatigue.sn import SNCurve, cycles_to_failure
from .data import load_durability_parameters, mesh_dynamics_simulated, rated_parameters, run_durability_parameters
from .duty import Duty, Entry, durability_analysis, load_duty
from .spectra import Cycles, load_duration, load_spectra, rainflow_cycles, range_mean_matrix, reversals
from .tables import format_durability

__all__ = [
    "Component", "Cycles", "DurabilityError", "DurabilityParameters", "Duty", "Entry", "GearPair",
    "SNCurve", "component_damage", "cycles_damage", "cycles_to_failure", "damage_equivalent_load",
    "durability_analysis", "engagement_loads", "format_durability", "iso6336", "load_duration",
    "load_durability_parameters", "load_duty", "load_spectra", "mesh_dynamics_simulated", "miner_damage",
    "rainflow_cycles", "rainflow_damage", "range_mean_matrix", "rated_parameters", "reversals",
    "run_damage", "run_durability_parameters",
]
