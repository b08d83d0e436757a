"""Command line end to end (typer's CliRunner, in process).

References: DESIGN §6 (result variables, units, global attributes, netCDF-4 via h5netcdf),
§3 'Errors are for people' and §8 (validate every input before running, nothing written on bad
input, a failed run keeps its results marked incomplete), eu07.md for one printed number.
"""

from __future__ import annotations

import os
import re
import stat
import tomllib

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

import locodyn
from locodyn.cli import app
from locodyn.solver import segments

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
FIGURES = {"program", "speed", "currents", "motor_torque", "contact_forces", "traction_torque", "adhesion",
           "zoom", "pair_torques"}


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def clean_failure(result):
    """A refused input: non-zero exit through the CLI's own error path, not a traceback."""
    assert result.exit_code != 0, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert "Traceback" not in result.output
    assert result.stderr.startswith("error: ")
    return result.stderr


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """`locodyn run --out f.nc` of the default scenario: (result, path)."""
    folder = tmp_path_factory.mktemp("run")
    path = folder / "f.nc"
    result = invoke("run", "--out", path, "--quiet")
    return result, path


# --- run, plot, characteristic, scenarios -----------------------------------------------------


def test_run_writes_netcdf_with_every_design_variable(written, design_variables):
    result, path = written
    assert result.exit_code == 0, result.output
    assert f"results: {path}" in result.stdout
    assert "final speed" in result.stdout
    assert path.read_bytes()[:8] == b"\x89HDF\r\n\x1a\n"  # netCDF-4 is HDF5
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        for name, (dims, units) in design_variables.items():
            assert name in ds, name
            assert ds[name].dims == dims, name
            assert ds[name].attrs["units"].replace("²", "2") == units.replace("²", "2"), name
        assert list(ds.motor.values) == ["S1", "S2", "S3", "S4"]
        assert list(ds.wheelset.values) == [1, 2, 3, 4]
        assert list(ds.side.values) == ["left", "right"]
        assert ds.time.attrs["units"] == "s"
        assert float(ds.time[-1]) == pytest.approx(100.0)


def test_every_variable_has_units_and_long_name(written):
    _, path = written
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        for name, variable in {**ds.data_vars, **ds.coords}.items():
            assert variable.attrs.get("long_name"), name
            if name not in ("motor", "wheelset", "side"):  # labels, no units
                assert "units" in variable.attrs, name


def test_global_attributes(written):
    """Version, scenario (as its TOML text) and parameter-set name (DESIGN §6)."""
    _, path = written
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.attrs["locodyn_version"] == locodyn.__version__
        assert ds.attrs["vehicle"] == "eu07"
        scenario = tomllib.loads(ds.attrs["scenario"])
        assert scenario["program"]["current_limit"] == 480.0
        assert ds.attrs["complete"] == 1


def test_results_equal_the_library_run(written, startup_results):
    """The file holds what locodyn.run returns (same scenario, deterministic: DESIGN §8)."""
    _, path = written
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        for name in ("speed", "armature_current", "contact_force_longitudinal", "line_energy"):
            np.testing.assert_array_equal(ds[name].values, startup_results[name].values)


def test_no_temporary_file_is_left(written):
    _, path = written
    assert sorted(p.name for p in path.parent.iterdir()) == ["f.nc"]


def test_results_file_follows_the_umask(tmp_path):
    """Written through a temporary file and renamed (DESIGN §8), yet with an ordinary new file's
    permissions (0666 less the umask), not mkstemp's private 0600."""
    previous = os.umask(0o022)
    try:
        path = tmp_path / "perm.nc"
        from locodyn.results import write_netcdf

        write_netcdf(xr.Dataset({"x": ("t", [1.0])}), path)
        assert stat.S_IMODE(path.stat().st_mode) == 0o644
    finally:
        os.umask(previous)


def test_plot_writes_the_figures(written, tmp_path):
    _, path = written
    folder = tmp_path / "figures"
    result = invoke("plot", path, "--out", folder)
    assert result.exit_code == 0, result.output
    names = {p.stem for p in folder.glob("*.png")}
    assert FIGURES <= names
    for png in folder.glob("*.png"):
        assert png.read_bytes()[:8] == PNG_MAGIC and png.stat().st_size > 10_000
        assert str(png) in result.stdout


def test_plot_of_a_missing_file(tmp_path):
    message = clean_failure(invoke("plot", tmp_path / "absent.nc", "--out", tmp_path / "figs"))
    assert "does not exist" in message
    assert not (tmp_path / "figs").exists()


def test_plot_of_a_netcdf_that_is_not_a_results_file(tmp_path):
    other = tmp_path / "other.nc"
    xr.Dataset({"x": ("t", [1.0, 2.0])}).to_netcdf(other, engine="h5netcdf")
    message = clean_failure(invoke("plot", other, "--out", tmp_path / "figs"))
    assert "other.nc" in message


def test_characteristic_prints_the_table_and_writes_the_figure(tmp_path):
    """Standstill at position 28, full field: I = 3000 V/(0.5 + 4 × 0.14) Ω = 2830 A and
    F = 4 × 0.975 × 79/18 × 21.8 Φ I / 0.625 m with Φ = I/(I + 105) − 0.11 → 1443 kN (eu07.md;
    the table prints whole kN and A, hence ±1)."""
    out = tmp_path / "c.png"
    result = invoke("characteristic", "--out", out)
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == PNG_MAGIC
    lines = result.stdout.splitlines()
    assert "tractive effort [kN] / motor current [A]" in lines[0]
    rows = [line for line in lines if re.match(r"^(28|43) series", line)]
    assert len(rows) == 14  # 2 running positions × (full field + 6 steps)
    first = next(line for line in rows if line.startswith("28 series, full field"))
    effort, current = (int(x) for x in re.search(r"(\d+)/\s*(\d+)", first[34:]).groups())
    current_expected = 3000.0 / 1.06
    phi = current_expected / (current_expected + 105.0) - 0.11
    effort_expected = 4 * 0.975 * 79 / 18 * 21.8 * phi * current_expected / 0.625 / 1e3
    assert abs(current - current_expected) <= 1.0
    assert abs(effort - effort_expected) <= 1.0


def test_scenarios_lists_the_builtins_with_their_whole_description():
    """Every built-in scenario, its description complete (not cut after its first line) and
    wrapped to the terminal, with duration, model and drive train (or unpowered)."""
    from locodyn.cli.simulation import run_facts
    from locodyn.scenario import builtin_scenarios, load_scenario

    result = CliRunner().invoke(app, ["scenarios"], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    assert max(len(line) for line in result.stdout.splitlines()) <= 80
    entries = result.stdout.strip().split("\n\n")
    assert [entry.split()[0] for entry in entries] == sorted(builtin_scenarios())
    for entry in entries:
        parsed, _ = load_scenario(entry.split()[0])
        assert len(parsed.description.strip().splitlines()) > 1  # else this proves nothing
        assert " ".join(parsed.description.split()) in " ".join(entry.split())
        assert f"({parsed.duration:g} s, {run_facts(parsed)})" in " ".join(entry.split())
        facts = "drive train" if parsed.program is not None else "unpowered"
        assert facts in run_facts(parsed)


# --- bad input: a clear message, non-zero exit, nothing written --------------------------------

GOOD = 'duration = 5.0\n[program]\nmode = "table"\npositions = [[0.0, 1], [2.0, 5]]\n'
BAD_SCENARIOS = {
    "unknown_key": (
        'durration = 5.0\n[program]\nmode = "table"\npositions = [[0.0, 1]]\n',
        ["unknown key 'durration'", "did you mean 'duration'?", "allowed here:"],
    ),
    "wrong_type": (
        'duration = "long"\n[program]\nmode = "table"\npositions = [[0.0, 1]]\n',
        ["'duration' = 'long'", "valid number"],
    ),
    "negative_mass": (
        GOOD + "[train]\nmass = -5.0\n",
        ["'train.mass' = -5.0", "greater than or equal to 0"],
    ),
    "position_44": (
        'duration = 5.0\n[program]\nmode = "table"\npositions = [[0.0, 1], [1.0, 44]]\n',
        ["'program.positions[1][1]' = 44", "less than or equal to 43"],
    ),
    "times_not_increasing": (
        'duration = 5.0\n[program]\nmode = "table"\npositions = [[0.0, 1], [2.0, 3], [1.5, 4]]\n',
        ["'program.positions'", "times must increase strictly, but t = 1.5 follows t = 2.0"],
    ),
    "not_toml": ('duration = 5.0\n[program\nmode = "table"\n', ["not valid TOML", "line 2"]),
    "binary": (b"\x89PNG\r\n\x1a\n\x00\xff\xfe\xfd" * 16, ["cannot read the file", "utf-8"]),
    "weakening_at_rheostat_position": (
        ('duration = 5.0\n[program]\nmode = "table"\npositions = [[0.0, 1], [1.0, 20]]\n'
        "field_weakening = [[2.0, 1]]\n"),
        ["step 1 at t = 2.0 s", "(28, 43)", "controller is at 20"],
    ),
    "unknown_vehicle": (
        'duration = 5.0\nvehicle = "eu09"\n[program]\nmode = "table"\npositions = [[0.0, 1]]\n',
        ["'vehicle' = 'eu09'", "built-in: eu07"],
    ),
}


def write_scenario(folder, content, name="BAD.toml"):
    path = folder / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


@pytest.mark.parametrize("case", sorted(BAD_SCENARIOS))
def test_run_refuses_bad_input_and_writes_nothing(tmp_path, case):
    content, fragments = BAD_SCENARIOS[case]
    bad = write_scenario(tmp_path, content)
    message = clean_failure(invoke("run", bad, "--out", tmp_path / "X.nc", "--quiet"))
    for fragment in fragments:
        assert fragment in message, message
    assert sorted(p.name for p in tmp_path.iterdir()) == ["BAD.toml"]


def test_run_refuses_an_out_path_under_a_file(tmp_path):
    good = write_scenario(tmp_path, GOOD, "good.toml")
    (tmp_path / "afile").write_text("", encoding="utf-8")
    message = clean_failure(invoke("run", good, "--out", tmp_path / "afile" / "x.nc", "--quiet"))
    assert "--out" in message


def test_run_of_a_missing_file_writes_nothing(tmp_path):
    message = clean_failure(invoke("run", tmp_path / "missing.toml", "--out", tmp_path / "X.nc", "--quiet"))
    assert "no such file and no built-in scenario" in message and "eu07-startup" in message
    assert list(tmp_path.iterdir()) == []


def test_validate_good_file(tmp_path):
    good = write_scenario(tmp_path, GOOD, "good.toml")
    result = invoke("validate", good)
    assert result.exit_code == 0
    assert "valid (5 s, longitudinal, rigid drive train, dry rail, program table)" in result.stdout


def test_validate_bad_file(tmp_path):
    bad = write_scenario(tmp_path, BAD_SCENARIOS["unknown_key"][0])
    message = clean_failure(invoke("validate", bad))
    assert "did you mean 'duration'?" in message


def vehicle_copy(folder, replace=None, text=None):
    """A copy of the EU07 parameter set with one line replaced, and a scenario using it."""
    from locodyn.vehicle.description import builtin_vehicles

    if text is None:
        text = builtin_vehicles()["eu07"].read_text(encoding="utf-8")
        old, new = replace
        assert old in text
        text = text.replace(old, new)
    (folder / "vehicle.toml").write_text(text, encoding="utf-8")
    scenario = ('duration = 5.0\nvehicle = "vehicle.toml"\n[program]\nmode = "table"\n'
                "positions = [[0.0, 1], [2.0, 5]]\n")
    return write_scenario(folder, scenario, "scenario.toml")


def test_run_refuses_a_malformed_vehicle_file(tmp_path):
    """The vehicle file is input too: checked before running, a message, nothing written."""
    scenario = vehicle_copy(tmp_path, text='name = "broken"\n[body]\nmass = 5\n')
    message = clean_failure(invoke("run", scenario, "--out", tmp_path / "X.nc", "--quiet"))
    assert "body.mass" in message
    assert not (tmp_path / "X.nc").exists()


def test_validate_refuses_a_malformed_vehicle_file(tmp_path):
    scenario = vehicle_copy(tmp_path, text='name = "broken"\n[body]\nmass = 5\n')
    message = clean_failure(invoke("validate", scenario))
    assert "'body.mass' = 5: 5: must be a table { value = …" in message
    assert "missing key 'wheelset'" in message


def test_validate_refuses_a_negative_vehicle_mass(tmp_path):
    """A parameter set's values are checked, not only its structure (DESIGN §8)."""
    scenario = vehicle_copy(tmp_path, ("\nmass = { value = 80000.0", "\nmass = { value = -80000.0"))
    message = clean_failure(invoke("validate", scenario))
    assert "'body.mass': value -80000.0 must be > 0" in message and "[kg]" in message
    message = clean_failure(invoke("run", scenario, "--out", tmp_path / "X.nc", "--quiet"))
    assert "'body.mass': value -80000.0 must be > 0" in message
    assert not (tmp_path / "X.nc").exists()


# --- a failing run keeps what it computed ------------------------------------------------------

FAILING = {"duration": 4.0, "output_interval": 0.01,
           "program": {"mode": "table", "positions": [[0.0, 0], [1.0, 1], [2.0, 3]]}}
STEP_BUDGET = 20  # CVODE steps per output interval: enough at rest, too few after the first notch


@pytest.fixture()
def small_step_budget(monkeypatch):
    """CVODE with a step budget of 20 per output interval instead of 500000: the solver's real
    'max_num_steps' failure, reached in milliseconds instead of minutes (a tiny solver.max_step
    gives the same failure after 500000 steps, ~20 s)."""
    original = segments.CVODE

    def limited(*args, **kwargs):
        kwargs["max_num_steps"] = STEP_BUDGET
        return original(*args, **kwargs)

    monkeypatch.setattr(segments, "CVODE", limited)


@pytest.fixture(scope="module")
def failing_reference():
    """The same scenario with the normal budget: it completes."""
    return locodyn.run(FAILING)


def failure_time(message):
    found = re.search(r"solver stopped at t = ([0-9.eE+-]+) s", message)
    assert found, message
    return float(found.group(1))


def test_failed_run_is_marked_incomplete_and_keeps_its_results(small_step_budget, failing_reference):
    """complete = 0, the message names the time, the samples up to that time are there and are
    those of the complete run (CVODE takes the same steps until the budget runs out)."""
    assert failing_reference.attrs["complete"] == 1
    ds = locodyn.run(FAILING)
    assert ds.attrs["complete"] == 0
    stopped = failure_time(ds.attrs["message"])
    last = float(ds.time[-1])
    assert 0.0 < stopped < FAILING["duration"]
    assert last <= stopped < last + FAILING["output_interval"] + 1e-9
    assert ds.sizes["time"] >= 2
    prefix = failing_reference.isel(time=slice(0, ds.sizes["time"]))
    for name in ("armature_current", "speed", "controller_position", "contact_force_longitudinal"):
        np.testing.assert_allclose(ds[name].values, prefix[name].values, rtol=1e-12, atol=1e-12)


def test_failed_run_from_the_command_line(small_step_budget, tmp_path):
    """The CLI writes the partial results, says INCOMPLETE and exits with 1."""
    scenario = tmp_path / "failing.toml"
    scenario.write_text(
        'duration = 4.0\noutput_interval = 0.01\n[program]\nmode = "table"\n'
        "positions = [[0.0, 0], [1.0, 1], [2.0, 3]]\n", encoding="utf-8")
    out = tmp_path / "partial.nc"
    result = invoke("run", scenario, "--out", out, "--quiet")
    assert result.exit_code == 1
    assert "INCOMPLETE" in result.stdout and "solver stopped at t =" in result.stdout
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["complete"] == 0
        assert float(ds.time[-1]) < 4.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["failing.toml", "partial.nc"]


def test_failure_message_names_a_dynamic_state(small_step_budget):
    """The diagnosis names a state that can make the solver work hard — not an energy
    accumulator, which feeds back into nothing (DESIGN §5: 'which state diverged')."""
    ds = locodyn.run(FAILING)
    assert ds.attrs["complete"] == 0
    assert "energy" not in ds.attrs["message"].split(";")[-1]


def test_run_keeping_only_some_variables_writes_them_and_says_why_there_is_no_summary(tmp_path):
    """A scenario's output_variables may leave out what the summary reads: the run still writes
    the file (exit 0) and says so, instead of a traceback."""
    scenario = tmp_path / "kept.toml"
    scenario.write_text('duration = 1.0\noutput_variables = ["speed"]\n'
                        '[program]\nmode = "table"\npositions = [[0.0, 5]]\n', encoding="utf-8")
    result = invoke("run", scenario, "--out", tmp_path / "kept.nc", "--quiet")
    assert result.exit_code == 0, result.output
    assert "summary not printed: the results keep only output_variables = ['speed']" in result.output
    with xr.open_dataset(tmp_path / "kept.nc") as ds:
        assert "speed" in ds and "armature_current" not in ds
