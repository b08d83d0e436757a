"""Duty cycle → damage per year, life, interval and reserve factor, on synthetic runs.

The runs hold a constant gear torque at a constant speed, so every number of the chain has a
closed form: a tooth meets R = ω T / 2π pulses per run (within 1/z), damage per run R/N(σ),
per year Σ nₑ Dₑ, life 1/D_y, interval f/D_y, and the reserve factor k with
years Σ nₑ Rₑ (kσ/S_D)^m / N_D = f. Tolerances: 1/z of a revolution in the engagement count,
bisection to 1e-9 for the reserve factor; else round-off.
"""

from __future__ import annotations

import math
import re
from importlib import resources

import numpy as np
import pytest
import xarray as xr

from locodyn.durability import DurabilityError, durability_analysis, format_durability, load_duty
from locodyn.durability.duty import KILOMETRE, YEAR
from locodyn.results import write_netcdf

GEAR_TEETH = 79
KNEE_LEVEL = 150e6   # [Pa] low enough that the constant torques below damage the gear teeth
SLOPE = 6.0


def eu07_gear_pair_text() -> str:
    """The built-in EU07 description up to its components: every section and the [gear_pair]."""
    text = (resources.files("locodyn") / "data" / "vehicles" / "eu07.toml").read_text(encoding="utf-8")
    return text[: text.index("[durability.")]


def durability_text(knee_level=KNEE_LEVEL) -> str:
    return eu07_gear_pair_text() + f"""
[durability.gear_tooth_root]
load = "gear_mesh_torque"
stress = "tooth_root"
member = "gear"
cycles = "engagements"
[durability.gear_tooth_root.curve]
measure = "range"
units = "Pa"
slope = {{ value = {SLOPE}, units = "1", source = "test" }}
knee_cycles = {{ value = 3.0e6, units = "1", source = "test" }}
knee_level = {{ value = {knee_level}, units = "Pa", source = "test" }}

[durability.hollow_shaft]
load = "coupling_torque"
[durability.hollow_shaft.curve]
measure = "amplitude"
units = "N m"
slope = {{ value = 5.0, units = "1", source = "test" }}
knee_cycles = {{ value = 2.0e6, units = "1", source = "test" }}
knee_level = {{ value = 1.0e4, units = "N m", source = "test" }}
"""


def synthetic_run(path, torque, omega, duration=40.0, coupling=False, complete=1):
    time = np.linspace(0.0, duration, 2001)
    ones = np.ones((len(time), 4))
    data = {
        "gear_mesh_torque": (("time", "wheelset"), torque * ones * [1.0, 1.1, 1.0, 0.9], {"units": "N m", "long_name": "gear mesh"}),
        "wheelset_angular_speed": (("time", "wheelset"), omega * ones, {"units": "rad/s"}),
        "motor_speed": (("time", "motor"), 79 / 18 * omega * ones, {"units": "rad/s"}),
        "distance": (("time",), 0.625 * omega * time, {"units": "m"}),
    }
    if coupling:
        data["coupling_torque"] = (("time", "wheelset"), torque * ones + 2e4 * np.sin(time)[:, None], {"units": "N m"})
    ds = xr.Dataset(data, coords={"time": time, "wheelset": [1, 2, 3, 4], "motor": ["S1", "S2", "S3", "S4"]},
                    attrs={"vehicle": "eu07", "complete": complete, "message": ""})
    write_netcdf(ds, path)
    return ds


@pytest.fixture()
def duty_folder(tmp_path):
    synthetic_run(tmp_path / "a.nc", 30e3, 20.0)
    synthetic_run(tmp_path / "b.nc", 40e3, 10.0, coupling=True)
    (tmp_path / "set.toml").write_text(durability_text(), encoding="utf-8")
    (tmp_path / "duty.toml").write_text("""
km_per_year = 100000.0
days_per_year = 250.0
damage_fraction = 0.5
reference_interval = 720000.0
vehicle = "set.toml"
[[entries]]
name = "a"
results = "a.nc"
per_1000_km = 0.2
[[entries]]
name = "b"
results = "b.nc"
per_day = 0.02
""", encoding="utf-8")
    return tmp_path


def test_chain_from_runs_to_interval_in_closed_form(duty_folder):
    ds = durability_analysis(duty_folder / "duty.toml")
    from locodyn.durability import load_durability_parameters

    pair = load_durability_parameters(duty_folder / "set.toml").gear_pair
    runs = {"a": (30e3, 20.0, 0.2 * 100.0), "b": (40e3, 10.0, 0.02 * 250.0)}  # torque, ω, runs per year
    np.testing.assert_allclose(ds.runs_per_year.values, [20.0, 5.0])
    expected_year = np.zeros(4)
    weight_revs = np.zeros(4)
    for name, (torque, omega, per_year) in runs.items():
        revolutions = omega * 40.0 / (2 * math.pi)
        sigma = np.abs(pair.root_stress(torque * np.array([1.0, 1.1, 1.0, 0.9]), "gear"))
        per_run = ds.damage_per_run.sel(entry=name, component="gear_tooth_root").values
        cycles = ds.cycles_per_run.sel(entry=name, component="gear_tooth_root").values
        np.testing.assert_allclose(cycles, revolutions, atol=1 / GEAR_TEETH)
        np.testing.assert_allclose(per_run, cycles / (3e6 * (KNEE_LEVEL / sigma) ** SLOPE), rtol=1e-12)
        expected_year += per_year * per_run
        weight_revs += per_year * cycles * (sigma / KNEE_LEVEL) ** SLOPE / 3e6
    at = ds.sel(component="gear_tooth_root")
    np.testing.assert_allclose(at.damage_per_year.values, expected_year, rtol=1e-12)
    np.testing.assert_allclose(at.life_time.values / YEAR, 1 / expected_year, rtol=1e-12)
    np.testing.assert_allclose(at.life_distance.values / KILOMETRE, 100000.0 / expected_year, rtol=1e-12)
    np.testing.assert_allclose(at.interval_distance.values / KILOMETRE, 0.5 * 100000.0 / expected_year, rtol=1e-12)
    years = 720000.0 / 100000.0
    np.testing.assert_allclose(at.damage_at_reference_interval.values, expected_year * years, rtol=1e-12)
    # every level above the knee: D(k) = years Σ w R (kσ/S_D)^m / N_D = f → k = (f / (years Σ…))^(1/m)
    k = (0.5 / (years * weight_revs)) ** (1 / SLOPE)
    assert (k * np.abs(pair.root_stress(30e3 * 0.9, "gear")) > KNEE_LEVEL).all()  # the closed form holds
    assert (k > 1).all()
    np.testing.assert_allclose(at.reserve_factor.values, k, rtol=1e-8)
    # the most loaded wheelset is the table's
    table = format_durability(ds)
    assert re.search(r"^gear_tooth_root\s+2\s", table, re.MULTILINE)
    assert f"{0.5 * 100000.0 / expected_year[1]:.3g}" in table


def test_a_component_a_run_lacks_is_not_computed_and_said_so(duty_folder):
    ds = durability_analysis(duty_folder / "duty.toml")
    assert np.isnan(ds.damage_per_year.sel(component="hollow_shaft").values).all()
    assert "hollow_shaft (coupling_torque)" in ds.attrs["missing"]
    assert not np.isnan(ds.damage_per_run.sel(entry="b", component="hollow_shaft").values).any()
    assert "n/a" in format_durability(ds) and "not computed" in format_durability(ds)


def test_no_damage_gives_an_infinite_life_and_a_reserve_factor(duty_folder):
    (duty_folder / "set.toml").write_text(durability_text(knee_level=2e9), encoding="utf-8")
    ds = durability_analysis(duty_folder / "duty.toml")
    at = ds.sel(component="gear_tooth_root")
    assert (at.damage_per_year.values == 0).all()
    assert np.isinf(at.life_time.values).all() and np.isinf(at.interval_distance.values).all()
    assert (at.reserve_factor.values > 1).all()
    assert "no fatigue-limited interval" in format_durability(ds)


def write_duty(folder, text):
    path = folder / "bad.toml"
    path.write_text(text, encoding="utf-8")
    return path


BASE = 'km_per_year = 1.0e5\ndamage_fraction = 0.5\nvehicle = "set.toml"\n'


@pytest.mark.parametrize("entries,message", [
    ('[[entries]]\nresults = "a.nc"\nper_1000_km = -1.0\n', "'entries[0].per_1000_km' = -1.0: Input should be greater than or equal to 0"),
    ('[[entries]]\nresults = "missing.nc"\nper_1000_km = 1.0\n', "'entries[0].results' = 'missing.nc': no such file"),
    ('[[entries]]\nscenario = "no-such-scenario"\nper_1000_km = 1.0\n', "'entries[0].scenario' = 'no-such-scenario'"),
    ('[[entries]]\nresults = "a.nc"\nscenario = "eu07-startup"\nper_1000_km = 1.0\n', "exactly one of 'scenario' and 'results'"),
    ('[[entries]]\nresults = "a.nc"\nper_day = 1.0\n', "count per_day: give days_per_year"),
    ('[[entries]]\nresults = "a.nc"\nper_1000km = 1.0\n', "unknown key 'entries[0].per_1000km'; did you mean 'per_1000_km'?"),
    ('[[entries]]\nresults = "a.nc"\nper_1000_km = "many"\n', "'entries[0].per_1000_km' = 'many'"),
])
def test_bad_duty_input_is_refused_naming_the_key(duty_folder, entries, message):
    with pytest.raises(DurabilityError) as error:
        load_duty(write_duty(duty_folder, BASE + entries))
    assert message in str(error.value)


def test_results_without_the_needed_variables_are_refused(duty_folder):
    ds = xr.open_dataset(duty_folder / "a.nc", engine="h5netcdf").load()
    write_netcdf(ds.drop_vars("wheelset_angular_speed"), duty_folder / "thin.nc")
    path = write_duty(duty_folder, BASE + '[[entries]]\nresults = "thin.nc"\nper_1000_km = 1.0\n')
    with pytest.raises(DurabilityError, match="results lack wheelset_angular_speed, needed for the durability analysis"):
        durability_analysis(path)


def test_an_incomplete_run_is_refused(duty_folder):
    synthetic_run(duty_folder / "broken.nc", 30e3, 20.0, complete=0)
    path = write_duty(duty_folder, BASE + '[[entries]]\nresults = "broken.nc"\nper_1000_km = 1.0\n')
    with pytest.raises(DurabilityError, match="did not complete"):
        durability_analysis(path)
