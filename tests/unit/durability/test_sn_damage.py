"""S–N curves, Palmgren–Miner damage, damage-equivalent loads and tooth engagements.

References: Miner's rule D = Σ n/N (reference durability.md §2) evaluated by hand for constant
amplitude and in closed form for a two-level block; the damage-equivalent load of durability.md §2
(pyFAST / MHKiT form); the Eurocode 3-1-9 two-slope shape of durability.md §2 (N_D = 5e6, m1 = 3,
m2 = 5, N_L = 1e8) for the knee and cut-off. Tolerances are floating-point round-off unless said.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from locodyn.durability import DurabilityError, SNCurve
from locodyn.durability.damage import (
    component_damage,
    cycles_damage,
    damage_equivalent_load,
    engagement_loads,
    miner_damage,
    pulse_history,
    rainflow_damage,
)
from locodyn.fatigue.parameters import Component
from locodyn.fatigue.schema import validate
from locodyn.durability.spectra import rainflow_cycles


def value(v, units="1"):
    return {"value": v, "units": units, "source": "test"}


def curve(measure="amplitude", m1=3.0, knee_cycles=5e6, knee=100e6, m2=None, cutoff=None, units="Pa"):
    data = {"measure": measure, "units": units, "slope": value(m1), "knee_cycles": value(knee_cycles),
            "knee_level": value(knee, units)}
    if m2 is not None:
        data["slope_after_knee"] = value(m2)
    if cutoff is not None:
        data["cutoff_cycles"] = value(cutoff)
    return validate(SNCurve, data, "curve")


def test_constant_amplitude_history_against_the_hand_calculation():
    # 1000 full cycles between -150 and +150 MPa: amplitude 150 MPa = range / 2.
    # Hand: N = 5e6 (100/150)^3 = 1.48148e6 cycles, D = 1000 / 1.48148e6 = 6.75e-4.
    history = np.tile([-150e6, 150e6], 1000)
    hand = 1000 / (5e6 * (100.0 / 150.0) ** 3)
    assert rainflow_damage(history, curve("amplitude")) == pytest.approx(hand, rel=1e-3)
    # rainflow sees 999 full cycles and two half cycles of 300 MPa range: 1000 cycles less one half
    assert rainflow_damage(history, curve("amplitude")) == pytest.approx(hand * 999.5 / 1000, rel=1e-12)
    # the same curve stated on the range: S_D = 200 MPa range
    assert rainflow_damage(history, curve("range", knee=200e6)) == pytest.approx(hand * 999.5 / 1000, rel=1e-12)


def test_two_level_block_against_the_closed_form():
    # n1 cycles at S1 above the knee, n2 at S2 below it on the m2 branch:
    # D = n1 / (N_D (S_D/S1)^m1) + n2 / (N_D (S_D/S2)^m2)
    c = curve("amplitude", m1=3.0, knee_cycles=5e6, knee=52.6e6, m2=5.0, cutoff=1e8)
    n1, s1, n2, s2 = 2000, 120e6, 50000, 40e6
    closed = n1 / (5e6 * (52.6 / 120.0) ** 3) + n2 / (5e6 * (52.6 / 40.0) ** 5)
    levels = np.r_[np.full(n1, s1), np.full(n2, s2)]
    assert miner_damage(levels, np.ones(len(levels)), c) == pytest.approx(closed, rel=1e-12)


def test_endurance_limit_curve_gives_zero_damage_below_the_limit():
    c = curve("amplitude", knee=100e6)
    history = np.tile([-99e6, 99e6], 10000)
    assert rainflow_damage(history, c) == 0.0
    assert rainflow_damage(np.tile([-101e6, 101e6], 10), c) > 0.0


def test_cut_off_ends_the_second_slope():
    # Eurocode 3-1-9 shape: below S_L = S_D (N_D/N_L)^(1/m2) no damage
    c = curve("amplitude", m1=3.0, knee_cycles=5e6, knee=100e6, m2=5.0, cutoff=1e8)
    s_l = 100e6 * (5e6 / 1e8) ** (1 / 5)
    assert c.cycles_to_failure([s_l * 1.0001])[0] == pytest.approx(1e8, rel=1e-3)
    assert math.isinf(c.cycles_to_failure([s_l * 0.9999])[0])
    assert c.level_at([1e9])[0] == pytest.approx(s_l, rel=1e-12)


def test_total_damage_equals_the_sum_over_cycles():
    rng = np.random.default_rng(7)
    history = 80e6 * rng.normal(size=5000)
    c = curve("amplitude", knee=60e6, m2=5.0)
    cycles = rainflow_cycles(history)
    by_hand = sum(n / (5e6 * (60e6 / (r / 2)) ** (3 if r / 2 >= 60e6 else 5))
                  for r, n in zip(cycles.range, cycles.count) if r > 0)
    assert rainflow_damage(history, c) == pytest.approx(by_hand, rel=1e-12)
    assert cycles_damage(cycles, c) == pytest.approx(by_hand, rel=1e-12)


def test_damage_equivalent_load_closed_form():
    # one level: DEL at N_eq = n gives the level itself; at N_eq = n/2, S · 2^(1/m)
    assert damage_equivalent_load([7.0], [100.0], 4.0, 100.0) == pytest.approx(7.0)
    assert damage_equivalent_load([7.0], [100.0], 4.0, 50.0) == pytest.approx(7.0 * 2 ** 0.25)
    # two levels: (Σ n S^m / N_eq)^(1/m)
    assert damage_equivalent_load([1.0, 2.0], [10, 5], 3.0, 15.0) == pytest.approx(((10 + 40) / 15) ** (1 / 3))
    with pytest.raises(DurabilityError, match="slope = 0"):
        damage_equivalent_load([1.0], [1.0], 0, 1.0)


@pytest.mark.parametrize("key,bad,message", [
    ("slope", value(-3.0), "must be > 0"),
    ("slope", value(0.0), "must be > 0"),
    ("knee_level", value(1e8, "MPa"), "allowed 'Pa' or 'N m'"),
    ("knee_cycles", value(5e6, "cycles"), "allowed '1'"),
])
def test_curve_refuses_bad_values_naming_the_key(key, bad, message):
    data = {"measure": "amplitude", "units": "Pa", "slope": value(3.0), "knee_cycles": value(5e6),
            "knee_level": value(1e8, "Pa")}
    data[key] = bad
    with pytest.raises(DurabilityError) as error:
        validate(SNCurve, data, "curve")
    assert f"'{key}" in str(error.value) and message in str(error.value)


def test_curve_refuses_cutoff_without_second_slope_and_unknown_keys():
    data = {"measure": "amplitude", "units": "Pa", "slope": value(3.0), "knee_cycles": value(5e6),
            "knee_level": value(1e8, "Pa"), "cutoff_cycles": value(1e8)}
    with pytest.raises(DurabilityError, match="cutoff_cycles needs slope_after_knee"):
        validate(SNCurve, data, "curve")
    data.pop("cutoff_cycles")
    data["slop"] = value(3.0)
    with pytest.raises(DurabilityError, match="unknown key 'slop'; did you mean 'slope'"):
        validate(SNCurve, data, "curve")


def test_engagements_one_per_tooth_pass_and_a_pulse_cycle_each():
    # 3 revolutions at constant speed: a 20-tooth wheel has 60 engagements at (k + 1/2)/20 rev
    time = np.linspace(0.0, 3.0, 301)
    speed = np.full_like(time, 2 * math.pi)
    load = 1000.0 * time                     # the load when each engagement happens: 1000 t
    at = engagement_loads(load, time, speed, 20)
    np.testing.assert_allclose(at, 1000.0 * (np.arange(60) + 0.5) / 20, rtol=1e-12)
    cycles = rainflow_cycles(pulse_history(at))
    assert cycles.total == pytest.approx(60.0)   # each 0 → p → 0 pulse is one cycle of range p
    np.testing.assert_allclose(np.sort(np.repeat(at, 1)), np.sort(np.unique(cycles.range)), rtol=1e-12)


def test_tooth_damage_of_constant_torque_is_revolutions_over_cycles_to_failure():
    # constant gear torque and wheelset speed: each gear tooth meets R = ω T / 2π pulses of σ;
    # damage per tooth = R / N(σ)
    time = np.linspace(0.0, 50.0, 5001)
    omega = 20.0
    torque = 30e3
    ds = xr.Dataset(
        {"gear_mesh_torque": (("time", "wheelset"), np.full((len(time), 1), torque), {"units": "N m"}),
         "wheelset_angular_speed": (("time", "wheelset"), np.full((len(time), 1), omega), {"units": "rad/s"})},
        coords={"time": time, "wheelset": [1]})
    from locodyn.durability import load_durability_parameters

    gear_pair = load_durability_parameters("eu07").gear_pair
    sigma = float(gear_pair.root_stress(torque, "gear"))
    component = validate(Component, {
        "load": "gear_mesh_torque", "stress": "tooth_root", "member": "gear", "cycles": "engagements",
        "curve": {"measure": "range", "units": "Pa", "slope": value(6.0), "knee_cycles": value(3e6),
                  "knee_level": value(0.5 * sigma, "Pa")}}, "component")
    result = component_damage(ds, component, gear_pair)
    revolutions = omega * 50.0 / (2 * math.pi)
    n = 3e6 * 0.5 ** 6
    # engagements are whole: the count per tooth is within 1/z of the revolutions
    assert result["cycles"][0] == pytest.approx(revolutions, abs=1 / 79)
    assert result["damage"][0] == pytest.approx(result["cycles"][0] / n, rel=1e-12)
    assert result["peak_level"][0] == pytest.approx(sigma, rel=1e-12)


def test_run_damage_covers_every_component_and_names_the_missing_loads(startup_results):
    from locodyn.durability import load_durability_parameters, run_damage

    parameters = load_durability_parameters("eu07")
    result = run_damage(startup_results, parameters)
    assert list(result.component.values) == list(parameters.durability)
    assert result.damage.dims == ("component", "wheelset")
    # rigid gears: teeth counted, coupling and axle torques absent
    assert (result.cycles.sel(component="gear_tooth_root") > 300).all()
    assert np.isnan(result.damage.sel(component="hollow_shaft")).all()
    assert "hollow_shaft (coupling_torque)" in result.attrs["missing"]
    for variable in result.data_vars.values():
        assert variable.attrs["units"] and variable.attrs["long_name"]
