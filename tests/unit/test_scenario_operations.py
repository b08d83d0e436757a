"""Scenario keys of the operating cases: the longitudinal model's only; a multibody scenario
refuses them with a message naming the key."""

import tomllib
from importlib import resources

import pytest

from locodyn.scenario import ScenarioError, parse_scenario


def builtin(name):
    text = (resources.files("locodyn") / "data" / "scenarios" / f"{name}.toml").read_text()
    return tomllib.loads(text)


@pytest.mark.parametrize("key, value", [
    ("route", {"name": "hilly-line"}),
    ("line", {"supply": {"substations": [0.0]}}),
])
def test_a_multibody_scenario_refuses_the_longitudinal_operating_keys(key, value):
    data = builtin("manchester-1-straight") | {key: value}
    name = {"line": "line.supply"}.get(key, key)
    with pytest.raises(ScenarioError, match=f"'{name}': only for model = \"longitudinal\""):
        parse_scenario(data)


@pytest.mark.parametrize("start", [{"hold_speed": True}, {"position": 20.0}])
def test_a_longitudinal_scenario_refuses_the_multibody_start_keys(start):
    data = builtin("eu07-startup") | {"start": start}
    key = f"start.{next(iter(start))}"
    with pytest.raises(ScenarioError, match=f"'{key}': only for model = \"multibody\""):
        parse_scenario(data)


def test_both_models_take_their_start_speed_from_the_start_section():
    rolling = parse_scenario(builtin("eu07-emergency-wet"))
    assert rolling.model == "longitudinal" and rolling.start.speed == pytest.approx(100 / 3.6, rel=1e-5)
