"""The naming rule of the modes (locodyn.analysis.modes): dominant body and coordinate by modal
kinetic energy, sway by the roll centre's height. Synthetic eigenvectors on the assembled
Manchester vehicle (no compilation needed): the expected names follow from the rule by hand."""

from pathlib import Path

import numpy as np
import pytest

from locodyn.analysis.linear import dynamic_states
from locodyn.analysis.modes import name_mode
from locodyn.scenario import load_scenario
from locodyn.simulation import assemble

SCENARIO = Path(__file__).parents[2] / "data" / "manchester-straight.toml"


@pytest.fixture(scope="module")
def system():
    return assemble(load_scenario(SCENARIO)[0])


def vector(system, states, entries):
    v = np.zeros(states.size, complex)
    where = {int(s): k for k, s in enumerate(states)}
    for label, coordinate, value in entries:
        body = system.find(label)
        v[where[body.state_offset + ("x", "y", "z", "roll", "pitch", "yaw").index(coordinate)]] = value
    return v


@pytest.mark.parametrize("entries, expected", [
    # roll centre y/φ = −1 m: below the centre of gravity
    ([("carbody", "y", 1e-3), ("carbody", "roll", -1e-3)], "carbody lower sway"),
    # y/φ = +1 m: above it
    ([("carbody", "y", 1e-3), ("carbody", "roll", 1e-3)], "carbody upper sway"),
    ([("carbody", "z", 1e-3)], "carbody bounce"),
    ([("carbody", "pitch", 1e-4)], "carbody pitch"),
    ([("bogie_2", "yaw", 1e-3), ("carbody", "yaw", 1e-6)], "bogie_2 yaw"),
    ([("wheelset_3", "y", 1e-3), ("wheelset_3", "yaw", 1e-3)], "wheelset_3 kinematic (hunting)"),
    # kinetic energy ∝ m |v|²: 32000 · (3e-4)² = 2.9e-3 against 1813 · (1e-3)² = 1.8e-3
    ([("wheelset_1", "y", 1e-3), ("carbody", "y", 3e-4)], "carbody lateral"),
])
def test_modes_are_named_by_their_kinetic_energy(system, entries, expected):
    states = dynamic_states(system)
    name, _, _ = name_mode(system, states, 2j * np.pi, vector(system, states, entries))
    assert name == expected


def test_dynamic_states_leave_out_the_neutral_and_held_states(system):
    states = set(dynamic_states(system).tolist())
    carbody = system.find("carbody").state_offset
    wheelset = system.find("wheelset_1").state_offset
    assert carbody not in states and carbody + 6 not in states  # σ and the held V
    assert wheelset + 4 not in states and wheelset + 10 not in states  # pitch: its drive's spin
    assert not any(system.quadrature[list(states)])
    assert carbody + 1 in states and wheelset + 1 in states
