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
    ("initial_speed", 10.0),
    ("route", {"name": "hilly-line"}),
    ("line", {"supply": {"substations": [0.0]}}),
])
def test_a_multibody_scenario_refuses_the_longitudinal_operating_keys(key, value):
    data = builtin("manchester-1-straight") | {key: value}
    name = {"line": "line.supply"}.get(key, key)
    with pytest.raises(ScenarioError, match=f"'{name}': only for model = \"longitudinal\""):
        parse_scenario(data)
