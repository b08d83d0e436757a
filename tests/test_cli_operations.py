"""`locodyn run` on bad operating input: one message naming the key, exit status 2, nothing
written (DESIGN §8); a brake that cannot stop the train before the route's end: a run that says
what happened."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from locodyn.cli import app

ROUTE = """
[route]
speed_units = "km/h"
[[route.elements]]
type = "straight"
length = 3000.0
[[route.elements]]
type = "straight"
length = 2000.0
{second}
[[route.speed_limits]]
start = 0.0
limit = 80.0
{limits}
"""

BASE = """duration = 600.0
output_interval = 0.5
[train]
mass = 400000.0
type = "passenger"
[program]
mode = "driver"
current_limit = 480.0
final_position = 30
{supply}
"""


def scenario_text(second="", limits="", supply=""):
    return BASE.format(supply=supply) + ROUTE.format(second=second, limits=limits)


CASES = {
    "overlapping segments": (scenario_text(second="start = 2500.0"), "elements[1]"),
    "unordered limits": (scenario_text(limits="[[route.speed_limits]]\nstart = 4000.0\nlimit = 60.0\n"
                                              "[[route.speed_limits]]\nstart = 3500.0\nlimit = 70.0"),
                         "speed_limits[2].start = 3500 m"),
    "a zero limit where the train must pass": (
        scenario_text(limits="[[route.speed_limits]]\nstart = 1000.0\nlimit = 0.0"), "must be > 0"),
    "a substation beyond the route": (
        scenario_text(supply="[line.supply]\nsubstations = [0.0, 9000.0]"),
        "'line.supply.substations[1]' = 9000 m: beyond the route"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_operating_input_is_refused_with_exit_2_and_nothing_written(tmp_path, case):
    text, expected = CASES[case]
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out.nc"
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(out), "-q"])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert expected in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml"]


def test_the_good_route_of_these_cases_is_accepted():
    """The same scenario without the defect validates: each case above fails for its defect."""
    from locodyn.scenario import parse_scenario
    import tomllib

    parse_scenario(tomllib.loads(scenario_text(supply="[line.supply]\nsubstations = [0.0, 5000.0]")))


def test_a_brake_that_cannot_stop_before_the_end_gives_a_run_that_says_so(tmp_path):
    """At 119 km/h on a 5 km route with a weak train brake (block force 5 % of its weight) the
    train cannot stop before the end however early the driver brakes: the run completes, its
    results are written and the summary and `operation_notes` say it overran the end."""
    text = scenario_text(supply="[line.supply]\nsubstations = [0.0, 2500.0, 5000.0]").replace(
        'type = "passenger"', 'type = "passenger"\ngroups = 4\nbrake = { force_ratio = 0.05 }')
    text = text.replace("output_interval = 0.5", "output_interval = 0.5\nstart = { speed = 33.0 }")
    text = text.replace("limit = 80.0", "limit = 125.0")
    path = tmp_path / "weak.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "weak.nc"
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    assert "overran the end" in result.output
    from locodyn.results import open_results

    ds = open_results(out)
    assert "overran the end" in ds.attrs["operation_notes"]
    assert float(ds.route_position.max()) > 5000.0
