"""Study descriptions: form, axis names, values, the case table and its hash.

References: the study format in the README ("Parameter studies"); DESIGN §8 (validate every input
before running, unknown keys with a suggestion; seeded randomness only). The case order is checked
against itertools.product, the documented Cartesian product with the last factor fastest.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from locodyn.batch import StudyError, check_study, load_study
from locodyn.batch import study as study_module
from locodyn.batch.parameters import SCENARIO_PARAMETERS, split_name, units_and_meaning
from locodyn.scenario import Scenario
from locodyn.validation import _models_of

SHORT = {"duration": 3.0}


def make(**parts) -> dict:
    return {"base": "eu07-startup", "overrides": dict(SHORT), **parts}


def refused(data, *fragments, full=True):
    """The StudyError message of an invalid study; every fragment must be in it."""
    with pytest.raises(StudyError) as caught:
        study = load_study(data)
        if full:
            check_study(study)
    message = str(caught.value)
    for fragment in fragments:
        assert fragment in message, message
    return message


# --- the case table ---------------------------------------------------------------------------


def test_grid_is_the_cartesian_product_with_the_last_axis_fastest():
    masses = [0.0, 4.0e5, 8.0e5]
    rails = ["dry", "wet"]
    study = load_study(make(grid={"train.mass": masses, "rail.condition": rails}))
    assert study.case_count == 6
    expected = list(itertools.product(masses, rails))
    found = [tuple(study.case_values(n).values()) for n in range(1, 7)]
    assert found == expected
    assert study.axis_names == ["train.mass", "rail.condition"]


def test_zip_group_varies_together_and_multiplies_with_the_grid():
    radii = [0.61, 0.60, 0.59]
    study = load_study(make(grid={"rail.condition": ["dry", "wet"]},
                            zip=[{"wheelset[1].radius": radii, "wheelset[2].radius": radii[::-1]}]))
    assert study.case_count == 6
    for n in range(1, 7):
        values = study.case_values(n)
        k = radii.index(values["wheelset[1].radius"])
        assert values["wheelset[2].radius"] == radii[::-1][k]
    table = study.case_table()
    assert table["rail.condition"] == ["dry"] * 3 + ["wet"] * 3


def test_case_scenario_routes_scenario_keys_and_vehicle_values():
    study = load_study(make(overrides={"duration": 3.0, "body.mass": 82000.0},
                            grid={"train.mass": [1.0e5], "wheelset[3].radius": [0.6125],
                                  "train.running_resistance.a": [0.003]}))
    scenario = study.scenario(1)
    assert scenario["duration"] == 3.0
    assert scenario["train"]["mass"] == 1.0e5
    assert scenario["train"]["running_resistance"]["a"] == 0.003
    assert scenario["overrides"] == {"body.mass": 82000.0, "wheelset[3].radius": 0.6125}
    # the base keeps its own values where the study does not replace them
    assert scenario["program"]["current_limit"] == 480.0


def test_random_draws_are_seeded_and_follow_their_distributions():
    """PCG64 seeded with the study's seed, axes drawn in the order written (the documented
    contract); 4000 normal draws have a sample mean within 4 standard errors (σ/√n) of the mean."""
    axes = {"train.mass": {"distribution": "uniform", "low": 2.0e5, "high": 6.0e5},
            "line.voltage": {"distribution": "normal", "mean": 3000.0, "std": 100.0},
            "rail.condition": {"distribution": "choice", "values": ["dry", "wet"], "weights": [1.0, 0.0]}}
    study = load_study(make(random={"cases": 4000, "seed": 11, "axes": axes}))
    again = load_study(make(random={"cases": 4000, "seed": 11, "axes": axes}))
    other = load_study(make(random={"cases": 4000, "seed": 12, "axes": axes}))
    assert study.draws == again.draws and study.hash == again.hash
    assert study.draws["train.mass"] != other.draws["train.mass"] and study.hash != other.hash
    generator = np.random.Generator(np.random.PCG64(11))
    np.testing.assert_array_equal(study.draws["train.mass"], generator.uniform(2.0e5, 6.0e5, 4000))
    masses = np.asarray(study.draws["train.mass"])
    assert masses.min() >= 2.0e5 and masses.max() < 6.0e5
    voltages = np.asarray(study.draws["line.voltage"])
    assert abs(voltages.mean() - 3000.0) < 4 * 100.0 / math.sqrt(4000)
    assert set(study.draws["rail.condition"]) == {"dry"}  # weight 0 for "wet"
    assert study.case_values(17)["train.mass"] == study.draws["train.mass"][16]


def test_hash_covers_the_cases_but_not_the_metrics():
    base = make(grid={"train.mass": [1.0e5, 2.0e5]})
    same = load_study(base).hash
    assert load_study(make(grid={"train.mass": [1.0e5, 2.0e5]}, metrics=["final_speed"])).hash == same
    assert load_study(make(grid={"train.mass": [1.0e5, 2.1e5]})).hash != same
    assert load_study({**base, "overrides": {"duration": 4.0}}).hash != same


def test_relative_base_path_is_found_beside_the_study_file(tmp_path, monkeypatch, builtin_scenario):
    import tomli_w

    (tmp_path / "studies").mkdir()
    scenario = builtin_scenario("eu07-startup")
    scenario["duration"] = 3.0
    (tmp_path / "studies" / "start.toml").write_text(tomli_w.dumps(scenario), encoding="utf-8")
    (tmp_path / "studies" / "s.toml").write_text('base = "start.toml"\n[grid]\n"train.mass" = [1.0e5]\n',
                                                encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    study = load_study(tmp_path / "studies" / "s.toml")
    assert study.scenario(1)["duration"] == 3.0


def test_a_study_without_axes_is_one_case():
    study = check_study(make())
    assert study.case_count == 1 and study.case_values(1) == {}


# --- refused studies --------------------------------------------------------------------------


def test_unknown_parameter_gets_a_suggestion():
    refused(make(grid={"trian.mass": [1.0]}), "axis 'trian.mass'", "did you mean 'train'?")
    refused(make(grid={"train.mas": [1.0]}), "axis 'train.mas'", "unknown key 'train.mas'",
            "did you mean 'mass'?")
    refused(make(grid={"wheelset[3].radus": [0.6]}), "axis 'wheelset[3].radus'", "did you mean 'radius'?")
    refused(make(grid={"wheelset[7].radius": [0.6]}), "no wheelset [7]")
    refused(make(overrides={"solver.rtl": 1e-6}), "'solver.rtl'", "did you mean 'rtol'?")


def test_unknown_study_key_gets_a_suggestion():
    refused({"base": "eu07-startup", "metric": ["final_speed"]}, "unknown key 'metric'",
            "did you mean 'metrics'?")
    refused({"base": "eu07-startp"}, "did you mean 'eu07-startup'?")
    refused(make(metrics=["final_sped"]), "no metric 'final_sped'", "did you mean 'final_speed'?")
    refused(make(metrics=[{"metric": "time_to_speed", "sped": 10.0}]), "has no parameter 'sped'")


def test_empty_axis_and_unequal_zipped_lists_are_refused():
    refused(make(grid={"train.mass": []}), "axis 'train.mass' is empty")
    refused(make(zip=[{"wheelset[1].radius": [0.6, 0.61], "wheelset[2].radius": [0.6]}]),
            "zip group 1", "equal lengths", "'wheelset[1].radius' has 2", "'wheelset[2].radius' has 1")
    refused(make(random={"cases": 3, "seed": 1, "axes": {}}), "random.axes")
    refused(make(random={"cases": 3, "seed": 1, "axes": {"train.mass": {"distribution": "uniform",
                                                                       "low": 2.0, "high": 1.0}}}),
            "must be above low")


def test_axis_twice_or_also_overridden_is_refused():
    refused(make(grid={"train.mass": [1.0]}, zip=[{"train.mass": [2.0]}]), "appears twice")
    refused(make(overrides={"duration": 3.0, "train.mass": 1.0}, grid={"train.mass": [2.0]}),
            "both a base override and an axis")


def test_wrong_value_names_the_axis_the_case_and_the_value():
    message = refused(make(grid={"rail.condition": ["dry", "wet"], "train.mass": [1.0e5, "heavy"]}),
                      "axis 'train.mass', case 2, value 'heavy'", "(and 1 more cases)")
    assert "'train.mass' = 'heavy'" in message
    refused(make(grid={"wheelset[3].radius": [0.6, -0.6]}),
            "axis 'wheelset[3].radius', case 2, value -0.6", "must be > 0")


def test_values_invalid_only_together_name_the_case():
    """duration 0.5 s with an output interval of 1 s: each value is valid on the base alone."""
    refused(make(overrides={}, grid={"duration": [3.0, 0.5], "output_interval": [0.01, 1.0]}),
            "case 4 (duration = 0.5, output_interval = 1.0): these values are invalid together",
            "must not exceed duration")


def test_beyond_the_full_check_every_distinct_value_is_checked(monkeypatch):
    monkeypatch.setattr(study_module, "FULL_CHECK_LIMIT", 2)
    refused(make(grid={"rail.condition": ["dry", "wet"], "train.mass": [1.0e5, 2.0e5, -1.0]}),
            "axis 'train.mass', case 3, value -1.0")
    # a combination is not checked in this mode: it fails on its worker instead
    check_study(make(overrides={}, grid={"duration": [3.0, 0.5], "output_interval": [0.01, 1.0]}))


def test_more_than_a_million_cases_needs_a_confirmation():
    data = make(grid={"train.mass": [1.0e5 + k for k in range(1001)],
                      "line.voltage": [2000.0 + k for k in range(1000)]})
    study = load_study(data)
    assert study.case_count == 1_001_000
    refused(study, "1,001,000 cases is more than 1,000,000", "--yes")


# --- parameter names ------------------------------------------------------------------------


def test_parameter_names_route_by_their_first_part():
    assert split_name("wheelset[3].radius") == ("vehicle", "wheelset")
    assert split_name("running_resistance.a") == ("vehicle", "running_resistance")
    assert split_name("train.running_resistance.a") == ("scenario", "train")
    assert split_name("duration") == ("scenario", "duration")
    assert units_and_meaning("wheelset[3].radius") == ("m", "nominal rolling radius (wheelset[3])")
    assert units_and_meaning("train.mass") == ("kg", "mass of the trailing train")


def _leaves(model, prefix=""):
    for name, info in model.model_fields.items():
        key = f"{prefix}{name}"
        inner = _models_of(info.annotation)
        if inner:
            for sub in inner:
                yield from _leaves(sub, key + ".")
        else:
            yield key


def test_every_scenario_value_has_its_units_listed():
    """A scenario key added without units here would give an axis coordinate without units."""
    leaves = {key for key in _leaves(Scenario) if key != "overrides"}
    assert leaves - set(SCENARIO_PARAMETERS) == set()
    assert set(SCENARIO_PARAMETERS) - leaves == set()


def test_a_relative_vehicle_path_follows_the_base_and_its_file_is_hashed(tmp_path, monkeypatch, builtin_scenario):
    """The scenario's vehicle path is relative to the scenario file (README, scenario format);
    the study's cases keep pointing at it from anywhere, and editing the file makes another study."""
    import shutil

    import tomli_w

    from locodyn.scenario import parse_scenario
    from locodyn.vehicle.description import builtin_vehicles

    (tmp_path / "scenarios" / "vehicles").mkdir(parents=True)
    vehicle = tmp_path / "scenarios" / "vehicles" / "mine.toml"
    shutil.copy(builtin_vehicles()["eu07"], vehicle)
    scenario = {**builtin_scenario("eu07-startup"), "duration": 3.0, "vehicle": "vehicles/mine.toml"}
    (tmp_path / "scenarios" / "start.toml").write_text(tomli_w.dumps(scenario), encoding="utf-8")
    data = {"base": str(tmp_path / "scenarios" / "start.toml"), "grid": {"body.mass": [80000.0, 84000.0]}}
    monkeypatch.chdir(tmp_path)
    study = check_study(data)
    assert study.scenario(2)["vehicle"] == str(vehicle.resolve())
    assert parse_scenario(study.scenario(2)).vehicle_description()["body.mass"] == 84000.0
    before = study.hash
    vehicle.write_text(vehicle.read_text(encoding="utf-8") + "\n# edited\n", encoding="utf-8")
    assert load_study(data).hash != before
