"""The gear pair and the S–N curves are tables of the vehicle description.

What is checked: the built-in EU07 carries them and the 3-D EU07 takes them from its traction
description (the same objects' values, no copy in eu07-3d.toml); a user's vehicle file with its own
curves is used; overrides by path reach them, from Python and from a run's scenario; bad tables are
refused when the vehicle loads, with the key, the value and what is allowed; a vehicle without
them gets an error naming it and the missing table when durability is asked of it.
"""

from __future__ import annotations

import tomllib
from importlib import resources

import numpy as np
import pytest
import xarray as xr

from locodyn.durability import DurabilityError, load_durability_parameters, run_durability_parameters
from locodyn.vehicle.description import VehicleError, load_vehicle

EU07_TEXT = (resources.files("locodyn") / "data" / "vehicles" / "eu07.toml").read_text(encoding="utf-8")


def without_durability(text: str) -> str:
    return text[: text.index("[gear_pair]")]


def write(tmp_path, text, name="mine.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_the_eu07_description_carries_its_gear_pair_and_curves():
    parameters = load_vehicle("eu07").durability_parameters()
    assert list(parameters.durability) == ["pinion_tooth_root", "gear_tooth_root", "pinion_flank",
                                           "gear_flank", "hollow_shaft", "axle_torsion"]
    assert parameters.gear_pair.v("pinion_teeth") == 18 and parameters.gear_pair.v("gear_teeth") == 79
    slope = parameters.durability["pinion_tooth_root"].curve.slope
    assert slope.value == 6.225 and slope.source.startswith("derived: 1/e with e = 0.4037")
    # every value is listed with its source, as the vehicle's other values
    sources = load_vehicle("eu07").sources
    assert sources["gear_pair.dynamic_factor"].startswith("assumed: for runs with a constant mesh stiffness")
    assert "durability.hollow_shaft.curve.knee_level" in sources


def test_the_3d_eu07_takes_them_from_its_traction_description():
    assert "gear_pair" not in tomllib.loads(
        (resources.files("locodyn") / "data" / "vehicles" / "eu07-3d.toml").read_text(encoding="utf-8"))
    assert load_durability_parameters("eu07-3d") == load_durability_parameters("eu07")


def test_a_users_vehicle_with_its_own_curves_is_used(tmp_path):
    text = EU07_TEXT.replace('slope = { value = 5.0, units = "1", source = "assumed: the shear slope',
                             'slope = { value = 4.0, units = "1", source = "measured: own tests; the shear slope')
    assert text != EU07_TEXT
    parameters = load_durability_parameters(write(tmp_path, text))
    assert parameters.durability["hollow_shaft"].curve.slope.value == 4.0
    assert parameters.durability["axle_torsion"].curve.slope.value == 5.0


def test_overrides_reach_durability_values_by_path():
    parameters = load_durability_parameters("eu07-3d", {"durability.pinion_tooth_root.curve.slope": 7.0,
                                                        "gear_pair.dynamic_factor": {"value": 1.1, "units": "1"}})
    assert parameters.durability["pinion_tooth_root"].curve.slope.value == 7.0
    assert parameters.gear_pair.dynamic_factor.value == 1.1
    assert parameters.gear_pair.dynamic_factor.source == "override: gear_pair.dynamic_factor"


def test_a_runs_scenario_overrides_reach_its_durability_data():
    time = np.linspace(0.0, 1.0, 3)
    ds = xr.Dataset(coords={"time": time}, attrs={
        "vehicle": "eu07", "scenario": '[overrides]\n"durability.pinion_flank.curve.knee_level" = 1.2e9\n'})
    assert run_durability_parameters(ds).durability["pinion_flank"].curve.knee_level.value == 1.2e9


@pytest.mark.parametrize("change,message", [
    (('slope = { value = 6.225,', 'slope = { value = -6.225,'),
     "'durability.pinion_tooth_root.curve.slope': value = -6.225: must be > 0"),
    (('slope = { value = 6.225,', 'slop = { value = 6.225,'),
     "unknown key 'durability.pinion_tooth_root.curve.slop'; did you mean 'slope'?"),
    (('knee_level = { value = 8.17e8, units = "Pa"', 'knee_level = { value = 8.17e8, units = "MPa"'),
     "'durability.pinion_tooth_root.curve.knee_level': units = 'MPa': allowed 'Pa' or 'N m'"),
    (('gear_teeth = { value = 79,', 'gear_teeth = { value = 80,'),
     "'gear_pair.gear_teeth' = 80: the drive's gear_teeth_wheel = [79, 79, 79, 79]"),
    (('stress = "tooth_root"\nmember = "pinion"', 'stress = "root"\nmember = "pinion"'),
     "'durability.pinion_tooth_root.stress' = 'root': Input should be 'load', 'tooth_root' or 'flank'"),
])
def test_bad_durability_tables_are_refused_when_the_vehicle_loads(tmp_path, change, message):
    old, new = change
    assert old in EU07_TEXT
    with pytest.raises(VehicleError) as error:
        load_vehicle(write(tmp_path, EU07_TEXT.replace(old, new, 1)))
    assert message in str(error.value)


def test_tooth_components_need_the_gear_pair(tmp_path):
    text = without_durability(EU07_TEXT) + EU07_TEXT[EU07_TEXT.index("[durability.pinion_tooth_root]"):]
    with pytest.raises(VehicleError, match=r"'durability.pinion_tooth_root' \(stress = 'tooth_root', "
                                           r"cycles = 'engagements'\) needs a \[gear_pair\] table"):
        load_vehicle(write(tmp_path, text))


def test_bad_override_paths_are_refused_with_a_suggestion():
    with pytest.raises(VehicleError, match="durability has no 'pinion_root'; did you mean 'pinion_tooth_root'"):
        load_vehicle("eu07", {"durability.pinion_root.curve.slope": 7.0})
    with pytest.raises(VehicleError, match="no value 'gear_pair.dynamic' to override; did you mean 'dynamic_factor'"):
        load_vehicle("eu07", {"gear_pair.dynamic": 1.0})
    with pytest.raises(VehicleError, match="units 'Pa', but this value is in '1'"):
        load_vehicle("eu07", {"gear_pair.dynamic_factor": {"value": 1.0, "units": "Pa"}})


def test_a_vehicle_without_durability_tables_says_so_when_asked(tmp_path):
    path = write(tmp_path, without_durability(EU07_TEXT))
    vehicle = load_vehicle(path)  # a vehicle runs without them
    with pytest.raises(DurabilityError, match=r"vehicle 'eu07' \(.*mine.toml\) has no \[durability.<component>\] tables"):
        vehicle.durability_parameters()
    with pytest.raises(DurabilityError, match="vehicle 'manchester-1' .* has no traction description"):
        load_durability_parameters("manchester-1")
