"""Fatigue data and formulas: S–N (Wöhler) curves, ISO 6336 gear stresses, and the schema of a
vehicle's durability tables (gear pair and components), every number ``{ value, units, source }``.

Pure functions and data models, no I/O: the vehicle description validates its ``[gear_pair]`` and
``[durability.*]`` tables with these models, and :mod:`locodyn.durability` (cycle counting, Miner
damage, duty → life) computes with them.
"""

from .errors import DurabilityError
from .parameters import Component, DurabilityParameters, GearPair
from .sn import SNCurve, cycles_to_failure

__all__ = ["Component", "DurabilityError", "DurabilityParameters", "GearPair", "SNCurve", "cycles_to_failure"]
