"""`locodyn sweep` and `locodyn sweep-plot` on bad input: one message, exit status 2, nothing
written or overwritten (DESIGN §3 'Errors are for people', §8 validate before running).
"""

from __future__ import annotations

import socket
from pathlib import Path

import tomli_w
from typer.testing import CliRunner

from locodyn.batch import load_study
from locodyn.batch.folder import OutputFolder
from locodyn.cli import app

BASE = {"base": "eu07-startup", "overrides": {"duration": 3.0}}


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def refused(result, *fragments):
    """A clean refusal: exit 2, 'error: …' on stderr naming every fragment, no traceback."""
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert "Traceback" not in result.output
    assert result.stderr.startswith("error: ")
    for fragment in fragments:
        assert fragment in result.stderr, result.stderr
    return result.stderr


def study_file(tmp_path, name="s.toml", **parts):
    path = tmp_path / name
    path.write_text(tomli_w.dumps({**BASE, **parts}), encoding="utf-8")
    return path


def contents(folder):
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_unknown_parameter_empty_axis_and_unequal_zip(tmp_path):
    out = tmp_path / "out"
    refused(invoke("sweep", study_file(tmp_path, grid={"trian.mass": [1.0e5]}), "--out", out),
            "axis 'trian.mass'", "did you mean 'train'?")
    refused(invoke("sweep", study_file(tmp_path, grid={"motor.emf_constnt": [22.0]}), "--out", out),
            "did you mean 'emf_constant'?")
    refused(invoke("sweep", study_file(tmp_path, grid={"train.mass": []}), "--out", out),
            "axis 'train.mass' is empty")
    refused(invoke("sweep", study_file(tmp_path, zip=[{"train.mass": [1.0, 2.0], "line.voltage": [3000.0]}]),
                   "--out", out), "zipped lists must have equal lengths")
    refused(invoke("sweep", study_file(tmp_path, grid={"train.mass": [1.0e5, -2.0]}), "--out", out),
            "axis 'train.mass', case 2, value -2.0")
    refused(invoke("sweep", tmp_path / "missing.toml", "--out", out), "no such file")
    assert not out.exists()


def test_a_million_cases_need_yes(tmp_path):
    """1001 × 1000 cases; with --yes the count is accepted (and --check runs nothing)."""
    path = study_file(tmp_path, grid={"train.mass": [1.0e5] * 1001, "line.voltage": [3000.0] * 1000})
    refused(invoke("sweep", path, "--out", tmp_path / "out"), "1,001,000 cases", "--yes")
    checked = invoke("sweep", path, "--yes", "--check")
    assert checked.exit_code == 0, checked.output
    assert "valid, 1001000 cases" in checked.stdout
    assert not (tmp_path / "out").exists()


def test_unreachable_scheduler(tmp_path):
    """Nothing listens on a port just freed: refused after the connect timeout, not a hang."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    result = invoke("sweep", study_file(tmp_path), "--scheduler", f"tcp://127.0.0.1:{port}",
                    "--out", tmp_path / "out")
    refused(result, f"--scheduler 'tcp://127.0.0.1:{port}'", "no dask scheduler answered within 5 s")
    assert not (tmp_path / "out").exists()


def test_workers_must_be_a_positive_count_and_not_with_a_scheduler(tmp_path):
    refused(invoke("sweep", study_file(tmp_path), "--workers", 0, "--out", tmp_path / "out"), "--workers 0")
    refused(invoke("sweep", study_file(tmp_path), "--workers", 2, "--scheduler", "tcp://127.0.0.1:1",
                   "--out", tmp_path / "out"), "not both")
    assert not (tmp_path / "out").exists()


def test_folder_of_another_study_or_with_other_files(tmp_path):
    first = study_file(tmp_path, "a.toml", grid={"train.mass": [1.0e5]})
    folder = OutputFolder(tmp_path / "out", load_study(first))
    folder.prepare()
    folder.release()
    before = contents(tmp_path / "out")
    second = study_file(tmp_path, "b.toml", grid={"train.mass": [2.0e5]})
    refused(invoke("sweep", second, "--out", tmp_path / "out"), "holds another study ('", "a.toml")
    assert contents(tmp_path / "out") == before
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "thesis.pdf").write_bytes(b"%PDF")
    refused(invoke("sweep", second, "--out", tmp_path / "other"), "not this study's (thesis.pdf)")
    assert contents(tmp_path / "other") == {Path("thesis.pdf"): b"%PDF"}


def test_unknown_series_variable_before_any_process_starts(tmp_path):
    path = study_file(tmp_path, series={"variables": ["sped"]})
    refused(invoke("sweep", path, "--out", tmp_path / "out"), "'series.variables': 'sped'",
            "did you mean 'speed'?")
    assert not (tmp_path / "out").exists()


def test_check_counts_without_running(tmp_path):
    result = invoke("sweep", study_file(tmp_path, grid={"train.mass": [1.0e5, 2.0e5]},
                                        zip=[{"line.voltage": [2900.0, 3000.0, 3100.0]}]), "--check")
    assert result.exit_code == 0, result.output
    assert "valid, 6 cases; axes: train.mass (grid), line.voltage (zip group 1)" in result.stdout


def test_sweep_plot_without_a_summary(tmp_path):
    refused(invoke("sweep-plot", tmp_path, "--x", "train.mass"), "no study summary there")


def test_sweep_plot_of_a_summary(tmp_path):
    """A summary built from made-up rows (the figures' own tests check their content)."""
    from locodyn.batch.runner import metric_calls
    from locodyn.batch.summary import summary_dataset
    from locodyn.batch.worker import CaseRow
    from locodyn.results import write_netcdf

    study = load_study({**BASE, "grid": {"train.mass": [1.0e5, 2.0e5, 3.0e5]}, "metrics": ["final_speed"]})
    rows = [CaseRow(n, "complete", "", True, 0.1, {"final_speed": 10.0 - n}) for n in (1, 2, 3)]
    write_netcdf(summary_dataset(study, rows, metric_calls(study)), tmp_path / "summary.nc")
    figure = tmp_path / "f.png"
    result = invoke("sweep-plot", tmp_path, "--x", "train.mass", "--out", figure)
    assert result.exit_code == 0, result.output
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    refused(invoke("sweep-plot", tmp_path, "--x", "train.mas"), "did you mean 'train.mass'?")
    refused(invoke("sweep-plot", tmp_path, "--x", "train.mass", "--metric", "final_sped"),
            "did you mean 'final_speed'?")
    refused(invoke("sweep-plot", tmp_path), "give --x AXIS")


def test_worker_timeout_must_be_positive(tmp_path):
    refused(invoke("sweep", study_file(tmp_path), "--worker-timeout", 0, "--out", tmp_path / "out"),
            "worker timeout 0.0: give a time in seconds > 0")
    assert not (tmp_path / "out").exists()
