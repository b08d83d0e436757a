"""Bad input of the vehicle analyses: one clear message (a ValueError subclass), exit 2 on the
command line, and nothing built or run before the message."""

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from locodyn.analysis.curving import MAX_POINTS, curving
from locodyn.analysis.errors import EvaluationError, MissingVariablesError
from locodyn.analysis.modes import check_speeds, parse_speeds
from locodyn.analysis.running import running_evaluation
from locodyn.cli import app

runner = CliRunner()


@pytest.mark.parametrize("text, expected", [
    ("10:80:10", [10, 20, 30, 40, 50, 60, 70, 80]),
    ("10:25:10", [10, 20]),
    ("30,55", [30, 55]),
])
def test_speed_lists_parse(text, expected):
    assert parse_speeds(text).tolist() == expected


@pytest.mark.parametrize("text, words", [
    ("", "empty"),
    (",", "empty"),
    ("-10,20", ">"),
    ("0:20:5", ">"),
    ("30,20", "must increase"),
    ("20,20", "must increase"),
    ("10:80:0", "step must be > 0"),
    ("ten", "start:stop:step"),
    ("1:2", "start:stop:step"),
    ("1:100000:0.01", "at most"),
])
def test_bad_speed_lists_are_refused(text, words):
    with pytest.raises(EvaluationError, match=words):
        parse_speeds(text)


def test_empty_speed_array_is_refused():
    with pytest.raises(EvaluationError, match="empty"):
        check_speeds([])


@pytest.mark.parametrize("radii, speeds, cants, words", [
    ([0.0], [30.0], [0.0], "radius = 0"),
    ([], [30.0], [0.0], "radius: empty"),
    ([600.0], [30.0], [-0.1], "cant"),
    (np.linspace(300, 3000, 101), np.arange(1.0, 101.0), [0.0, 0.1], f"at most {MAX_POINTS}"),
])
def test_bad_curving_grids_are_refused_before_building(radii, speeds, cants, words):
    # the grid is checked first: no scenario is needed to refuse it
    with pytest.raises(EvaluationError, match=words):
        curving("no-such-scenario", radii, speeds, cants)


@pytest.mark.parametrize("args, words", [
    (["eigen", "manchester.toml", "--speeds", ""], "empty"),
    (["eigen", "manchester.toml", "--speeds", "-5,10"], ">"),
    (["eigen", "manchester.toml", "--speeds", "40,30"], "must increase"),
    (["critical-speed", "manchester.toml", "--speeds", "40,30"], "must increase"),
    (["curving", "manchester.toml", "--radius", "0", "--speed", "30"], "--radius = 0"),
    (["curving", "manchester.toml", "--radius", ",".join(str(300 + 100 * k) for k in range(20)),
      "--speed", "1:600:1", "--cant", "0"], "= 12000 points; at most 10000"),
])
def test_command_line_refuses_bad_input_with_exit_2(args, words):
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    assert words in result.output
    assert "Traceback" not in result.output


def test_results_without_the_needed_variables_are_refused(tmp_path):
    ds = xr.Dataset({"speed": ("time", np.zeros(3), {"units": "m/s", "long_name": "speed"})},
                    coords={"time": np.arange(3.0)})
    with pytest.raises(MissingVariablesError, match="wheel_lateral_force"):
        running_evaluation(ds, friction=0.4)
    path = tmp_path / "longitudinal.nc"
    ds.to_netcdf(path)
    result = runner.invoke(app, ["evaluate", str(path)])
    assert result.exit_code == 2
    assert "wheel_lateral_force" in result.output
    assert "Traceback" not in result.output
