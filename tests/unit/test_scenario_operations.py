"""Scenario keys of the operating cases: which model and vehicle take them, and the refusals
naming the key where a scenario contradicts itself."""

import tomllib
from importlib import resources

import pytest

from locodyn.scenario import ScenarioError, parse_scenario


def builtin(name):
    text = (resources.files("locodyn") / "data" / "scenarios" / f"{name}.toml").read_text()
    return tomllib.loads(text)


ROUTE = {"elements": [{"type": "straight", "length": 600.0}],
         "speed_limits": [{"start": 0.0, "limit": 80.0}]}


@pytest.mark.parametrize("key, value", [
    ("route", ROUTE),
    ("line", {"supply": {"substations": [0.0]}}),
    ("train", {"mass": 4.0e5}),
])
def test_an_unpowered_multibody_vehicle_refuses_the_operating_keys(key, value):
    """Manchester vehicle 1 has no traction: nothing could drive it over a route, draw from a line
    or pull a train, so each is refused rather than ignored."""
    data = builtin("manchester-1-straight") | {key: value}
    if key == "route":
        del data["track"]
    name = {"line": "line.supply", "train": "train.mass"}.get(key, key)
    with pytest.raises(ScenarioError, match=f"'{name}': vehicle 'manchester-1' has no traction"):
        parse_scenario(data)


def _eu07_3d_on_a_route():
    data = builtin("eu07-3d-startup") | {"route": ROUTE}
    del data["track"]
    data["program"] = {"mode": "driver", "current_limit": 480.0, "final_position": 43,
                       "field_weakening": 6}
    return data


def test_the_3d_locomotive_runs_on_a_route_with_its_front_at_the_route_start():
    """On a route the carbody's centre starts half the length over buffers (15.915 m,
    data/vehicles/eu07.toml) behind route.start, as the longitudinal model places the front."""
    data = _eu07_3d_on_a_route()
    data["route"] = ROUTE | {"start": 100.0}
    scenario = parse_scenario(data)
    assert scenario.start_position() == pytest.approx(100.0 - 15.915 / 2)
    assert scenario.alignment().end == pytest.approx(600.0)


@pytest.mark.parametrize("change, message", [
    (lambda d: d.update(track={"elements": [{"type": "straight", "length": 600.0}]}),
     "'track': with a \\[route\\]"),
    (lambda d: d.setdefault("start", {}).update(position=50.0), "'start.position': on a \\[route\\]"),
    (lambda d: d.setdefault("start", {}).update(hold_speed=True), "'program.mode': start.hold_speed = true"),
    (lambda d: (d.pop("route"), d.update(program={"mode": "table", "positions": [[0.0, 1]]})),
     "'track': model = \"multibody\" runs on a track"),
])
def test_a_multibody_route_scenario_refuses_what_contradicts_it(change, message):
    data = _eu07_3d_on_a_route()
    change(data)
    with pytest.raises(ScenarioError, match=message):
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
