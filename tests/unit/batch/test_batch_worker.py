"""One case's task, run in this process: results file, idempotence, failures recorded; the
summary Dataset and CSV built from the rows.
"""

from __future__ import annotations

import csv
import io
import math

import numpy as np
import pytest

import locodyn
from locodyn.batch import load_study
from locodyn.batch.runner import metric_calls
from locodyn.batch.summary import metrics_csv, summary_dataset
from locodyn.batch.worker import CaseTask, run_case
from locodyn.results import open_results, write_netcdf
from locodyn.solver import segments

STUDY = {"base": "eu07-startup", "overrides": {"duration": 3.0},
         "grid": {"train.mass": [2.0e5, 8.0e5], "rail.condition": ["dry", "wet"]},
         "metrics": ["final_speed", "peak_motor_current", {"metric": "time_to_speed", "speed": 0.3,
                                                           "name": "time_to_0_3"}],
         "series": {"variables": ["speed", "armature_current"], "interval": 0.5}}
TIMES = 0.5 * np.arange(7)  # [s] the series grid over 3 s


@pytest.fixture(scope="module")
def study():
    return load_study(STUDY)


def task(study, number, folder):
    return CaseTask(number, study.scenario(number), str(folder / f"case-{number}.nc"), study.hash,
                    metric_calls(study), tuple(STUDY["series"]["variables"]), TIMES)


def test_a_case_writes_its_file_and_its_row(tmp_path, study):
    row = run_case(task(study, 3, tmp_path))
    assert row.status == "complete" and row.ran
    ds = open_results(tmp_path / "case-3.nc")
    assert ds.attrs["study_hash"] == study.hash and ds.attrs["case"] == 3
    direct = locodyn.run(study.scenario(3))
    np.testing.assert_array_equal(ds.speed.values, direct.speed.values)
    assert row.metrics["final_speed"] == float(direct.speed[-1])
    assert row.metrics["peak_motor_current"] == float(np.abs(direct.armature_current).max())
    # the series are the samples at 0, 0.5, … 3 s
    np.testing.assert_array_equal(row.series.speed.values, direct.speed.sel(time=TIMES, method="nearest").values)
    assert row.series.armature_current.dims == ("time", "motor")


def test_a_finished_case_is_read_not_run_again(tmp_path, study):
    first = run_case(task(study, 1, tmp_path))
    stamp = (tmp_path / "case-1.nc").stat().st_mtime_ns
    again = run_case(task(study, 1, tmp_path))
    assert not again.ran and again.metrics == first.metrics
    assert (tmp_path / "case-1.nc").stat().st_mtime_ns == stamp


def test_a_file_of_another_study_is_replaced(tmp_path, study):
    ds = locodyn.run(study.scenario(2))
    ds.attrs["study_hash"] = "another"
    write_netcdf(ds, tmp_path / "case-2.nc")
    assert run_case(task(study, 2, tmp_path)).ran
    assert open_results(tmp_path / "case-2.nc").attrs["study_hash"] == study.hash


def test_an_exception_is_the_case_s_result(tmp_path, study):
    broken = CaseTask(1, {**study.scenario(1), "duration": -1.0}, str(tmp_path / "c.nc"), study.hash,
                      metric_calls(study))
    row = run_case(broken)
    assert row.status == "failed" and row.ran
    assert row.message.startswith("ScenarioError") and "'duration' = -1.0" in row.message
    assert all(math.isnan(v) for v in row.metrics.values())
    assert not (tmp_path / "c.nc").exists()


@pytest.fixture()
def small_step_budget(monkeypatch):
    """CVODE with a budget of 20 steps per output interval: the solver's real 'max_num_steps'
    failure within milliseconds (as in tests/test_cli.py)."""
    original = segments.CVODE

    def limited(*args, **kwargs):
        kwargs["max_num_steps"] = 20
        return original(*args, **kwargs)

    monkeypatch.setattr(segments, "CVODE", limited)


def test_an_incomplete_run_is_kept_marked_and_run_again(tmp_path, study, small_step_budget):
    """The partial results are written (complete = 0), the metrics are NaN rather than figures of a
    run cut short, and the next attempt runs the case again instead of reading it."""
    scenario = {**study.scenario(1), "program": {"mode": "table", "positions": [[0.0, 0], [1.0, 1], [2.0, 3]]}}
    failing = CaseTask(1, scenario, str(tmp_path / "c.nc"), study.hash, metric_calls(study))
    row = run_case(failing)
    assert row.status == "incomplete" and "solver stopped at t =" in row.message
    assert all(math.isnan(v) for v in row.metrics.values())
    assert open_results(tmp_path / "c.nc").attrs["complete"] == 0
    assert run_case(failing).ran


def test_summary_dataset_and_csv(tmp_path, study):
    rows = [run_case(task(study, n, tmp_path)) for n in (4, 2, 1, 3)]  # any order of completion
    rows[0].status, rows[0].message = "failed", "RuntimeError: made up, line 1\nline 2"
    rows[0].metrics = {k: math.nan for k in rows[0].metrics}
    rows[0].series = None
    summary = summary_dataset(study, rows, metric_calls(study))
    assert list(summary.case.values) == [1, 2, 3, 4]
    assert list(summary["train.mass"].values) == [2.0e5, 2.0e5, 8.0e5, 8.0e5]
    assert summary["train.mass"].attrs["units"] == "kg"
    assert list(summary["rail.condition"].values) == ["dry", "wet", "dry", "wet"]
    assert summary.time_to_0_3.attrs["units"] == "s"
    assert "speed = 0.3 m/s" in summary.time_to_0_3.attrs["long_name"]
    assert list(summary.complete.values) == [1, 1, 1, 0]
    assert math.isnan(float(summary.final_speed.sel(case=4)))
    assert summary.armature_current.dims == ("case", "time", "motor")
    assert np.isnan(summary.speed.sel(case=4)).all() and not np.isnan(summary.speed.sel(case=1)).any()
    for name, variable in summary.variables.items():
        assert "long_name" in variable.attrs, name
        if variable.dtype.kind == "f":
            assert "units" in variable.attrs, name
    write_netcdf(summary, tmp_path / "summary.nc")
    back = open_results(tmp_path / "summary.nc")
    np.testing.assert_array_equal(back.final_speed.values, summary.final_speed.values)
    table = list(csv.reader(io.StringIO(metrics_csv(summary))))
    assert table[0] == ["case", "train.mass [kg]", "rail.condition", "status", "final_speed [m/s]",
                        "peak_motor_current [A]", "time_to_0_3 [s]", "wall_time [s]", "task_time [s]", "message"]
    assert table[4][3] == "failed" and table[4][4] == "" and table[4][-1].endswith("line 2")
    assert float(table[1][4]) == float(summary.final_speed.sel(case=1))
