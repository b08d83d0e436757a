"""Shared fixtures: the EU07 parameter set and one run of each built-in start-up scenario.

A full run of the default scenario takes about a second once numba's cache is warm, so the runs
are session-scoped and shared by the validation, scenario and command-line tests.
"""

from __future__ import annotations

import tomllib

import pytest

import locodyn
from locodyn.vehicle.description import load_vehicle
from locodyn.scenario import builtin_scenarios

# DESIGN §6 result variables the longitudinal model with rigid gears has: name -> (dims, units).
# Units as in DESIGN §6, where "m/s²" may be written in its ASCII form "m/s2".
DESIGN_VARIABLES = {
    "controller_position": (("time",), "1"),
    "field_weakening_step": (("time",), "1"),
    "line_voltage": (("time",), "V"),
    "line_current": (("time",), "A"),
    "armature_current": (("time", "motor"), "A"),
    "field_current": (("time", "motor"), "A"),
    "motor_emf": (("time", "motor"), "V"),
    "motor_torque": (("time", "motor"), "N m"),
    "motor_speed": (("time", "motor"), "rad/s"),
    "speed": (("time",), "m/s"),
    "distance": (("time",), "m"),
    "acceleration": (("time",), "m/s²"),
    "wheelset_angular_speed": (("time", "wheelset"), "rad/s"),
    "creepage_longitudinal": (("time", "wheelset", "side"), "1"),
    "contact_force_normal": (("time", "wheelset", "side"), "N"),
    "contact_force_longitudinal": (("time", "wheelset", "side"), "N"),
    "contact_semi_axis_a": (("time", "wheelset", "side"), "m"),
    "contact_semi_axis_b": (("time", "wheelset", "side"), "m"),
    "traction_torque": (("time", "wheelset", "side"), "N m"),
    "coupler_force": (("time",), "N"),
}

# Accumulated energies and stored energies the results carry [J] (besides line_energy).
ENERGY_SINKS = (
    "rheostat_loss", "winding_loss", "shunt_loss", "conversion_loss", "gear_loss", "slip_loss",
    "running_resistance_work", "coupler_damping_loss", "switching_loss", "brake_loss",
    "curve_resistance_work", "kinetic_energy", "potential_energy", "stored_energy",
)


def scenario_data(name: str) -> dict:
    """A built-in scenario as a plain dictionary, to be modified by a test."""
    return tomllib.loads(builtin_scenarios()[name].read_text(encoding="utf-8"))


@pytest.fixture(scope="session")
def design_variables():
    """DESIGN §6 variables of the model: name -> (dims, units)."""
    return DESIGN_VARIABLES


@pytest.fixture(scope="session")
def energy_sinks():
    """Names of the accumulated losses and stored energies [J] besides line_energy."""
    return ENERGY_SINKS


@pytest.fixture(scope="session")
def builtin_scenario():
    """A function: built-in scenario name -> its data as a fresh dictionary."""
    return scenario_data


@pytest.fixture(scope="session")
def eu07():
    """The built-in EU07 parameter set."""
    return load_vehicle("eu07")


@pytest.fixture(scope="session")
def startup_results():
    """The default built-in scenario (eu07-startup), run once for the whole session."""
    return locodyn.run("eu07-startup")


@pytest.fixture(scope="session")
def heavy_wet_results():
    """The built-in 2000 t wet-rail start (eu07-heavy-wet), run once for the whole session."""
    return locodyn.run("eu07-heavy-wet")
