"""Studies on real dask clusters: a scheduler and workers started with dask's own command-line
tools, a local cluster losing a worker mid-study, a study killed and resumed, a failing case.

DESIGN §8: batch studies survive the loss of a worker — every case's result is written once,
completely, and a study resumed after a crash reruns only the missing cases; the same scenario
gives the same results, run after run. So every case file is compared to the bit with the same
case run here, serially, in this process.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import tomli_w
from typer.testing import CliRunner

import locodyn
from locodyn.batch import SweepAborted, load_study, sweep
from locodyn.batch import study as study_module
from locodyn.cli import app
from locodyn.results import open_results

STUDY = {"description": "start-up against train mass and rail condition", "base": "eu07-startup",
         "overrides": {"duration": 3.0},
         "grid": {"train.mass": [2.0e5, 5.0e5, 8.0e5, 1.1e6], "rail.condition": ["dry", "wet"]},
         "metrics": ["final_speed", "peak_motor_current", "peak_coupler_force", "line_energy"]}
CASES = 8
# attributes that record how long a run took, not what it computed
TIMINGS = {"wall_time", "real_time_factor", "compile_time"}
BIN = Path(sys.executable).parent


@pytest.fixture(scope="module")
def study_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("study") / "mass.toml"
    path.write_text(tomli_w.dumps(STUDY), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def serial(study_file):
    """Every case run here, one after the other: the reference for every cluster's files."""
    study = load_study(study_file)
    return {n: locodyn.run(study.scenario(n)) for n in range(1, CASES + 1)}


def assert_same_results(folder: Path, serial: dict) -> None:
    """Every case file holds exactly the serial run's values and attributes (timings aside)."""
    files = sorted((folder / "cases").iterdir())
    assert [f.name for f in files] == [f"case-{n:04d}.nc" for n in range(1, CASES + 1)]
    for n, reference in serial.items():
        ds = open_results(folder / "cases" / f"case-{n:04d}.nc")
        assert ds.attrs["complete"] == 1 and ds.attrs["case"] == n
        assert set(ds.variables) == set(reference.variables)
        for name, variable in reference.variables.items():
            np.testing.assert_array_equal(ds[name].values, variable.values, err_msg=f"case {n}: {name}")
        for key, value in reference.attrs.items():
            if key not in TIMINGS:
                assert ds.attrs[key] == value, f"case {n}: attribute {key}"


def stop(processes) -> None:
    for process in reversed(processes):
        process.terminate()
    for process in reversed(processes):
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


@pytest.fixture()
def scheduler(tmp_path):
    """A dask scheduler and two single-threaded workers on 127.0.0.1, as separate processes."""
    file = tmp_path / "scheduler.json"
    log = open(tmp_path / "dask.log", "w")
    processes = [subprocess.Popen([BIN / "dask", "scheduler", "--host", "127.0.0.1", "--port", "0",
                                   "--scheduler-file", file, "--no-dashboard"], stdout=log, stderr=log)]
    try:
        deadline = time.monotonic() + 120
        while not file.is_file() and time.monotonic() < deadline and processes[0].poll() is None:
            time.sleep(0.1)
        assert file.is_file(), (tmp_path / "dask.log").read_text()
        for _ in range(2):
            processes.append(subprocess.Popen(  # own session: a test may kill a worker with its nanny
                [BIN / "dask", "worker", "--scheduler-file", file, "--nthreads", "1", "--host", "127.0.0.1",
                 "--no-dashboard"], stdout=log, stderr=log, start_new_session=True))
        yield json.loads(file.read_text())["address"], processes
    finally:
        stop(processes)
        log.close()


def test_study_on_a_scheduler_started_with_the_dask_tools(tmp_path, study_file, serial, scheduler):
    out = tmp_path / "out"
    address, _ = scheduler
    result = CliRunner().invoke(app, ["sweep", str(study_file), "--scheduler", address, "--out", str(out),
                                      "--quiet"])
    assert result.exit_code == 0, result.output
    assert f"{CASES} cases: {CASES} complete, 0 not; {CASES} run now" in result.stdout
    assert_same_results(out, serial)
    summary = open_results(out / "summary.nc")
    assert list(summary.complete.values) == [1] * CASES
    np.testing.assert_array_equal(summary.final_speed.values, [float(serial[n].speed[-1]) for n in serial])
    assert len((out / "metrics.csv").read_text().splitlines()) == CASES + 1


def test_losing_the_scheduler_stops_the_study_and_keeps_the_finished_cases(tmp_path, study_file, scheduler):
    """The scheduler killed after two cases: no case can finish, so the study stops with a message
    (not a table of 'failed' cases that never ran), exit status 1, the finished files kept."""
    address, processes = scheduler
    seen = {}

    def progress(state):
        if state.done == 2 and "killed" not in seen:
            processes[0].kill()
            seen["killed"] = state.done

    # a case already finished on its worker when the scheduler died may still be counted
    with pytest.raises(SweepAborted, match=r"stopped after [2-7] of 8 cases") as caught:
        sweep(study_file, tmp_path / "out", scheduler=address, progress=progress)
    assert "run the same study again" in str(caught.value)
    counted = int(re.search(r"stopped after (\d) of 8", str(caught.value)).group(1))
    done = sorted(p.name for p in (tmp_path / "out" / "cases").glob("case-*.nc"))
    assert len(done) >= counted and not (tmp_path / "out" / "summary.nc").exists()


def test_losing_every_worker_stops_the_study(tmp_path, study_file, scheduler):
    """Both workers (with their nannies) killed after two cases: the tasks would wait for a worker
    for ever; after worker_timeout (here 3 s) without one the study stops with a message."""
    address, processes = scheduler
    seen = {}

    def progress(state):
        if state.done == 2 and "killed" not in seen:
            for worker in processes[1:]:
                os.killpg(worker.pid, signal.SIGKILL)
            seen["killed"] = state.done

    with pytest.raises(SweepAborted, match="has had no worker for 3 s"):
        sweep(study_file, tmp_path / "out", scheduler=address, progress=progress, worker_timeout=3.0)
    assert len(list((tmp_path / "out" / "cases").glob("case-*.nc"))) >= 2


def test_a_killed_worker_loses_nothing(tmp_path, study_file, serial):
    """SIGKILL on one worker process of the local cluster after two cases: the scheduler gives
    its cases to the other worker (or the one its nanny restarts), and all results are there."""
    from distributed import Client

    seen = {}

    def progress(state):
        if "killed" not in seen and state.done == 2:
            with Client(state.scheduler, set_as_default=False, timeout=10) as client:
                pids = client.run(os.getpid)
            seen["killed"] = sorted(pids.values())[0]
            os.kill(seen["killed"], signal.SIGKILL)
        elif "killed" in seen and "after" not in seen and state.done > 2:
            with Client(state.scheduler, set_as_default=False, timeout=10) as client:
                # the scheduler may still list the killed worker: its closed connection is skipped
                seen["after"] = set(client.run(os.getpid, on_error="ignore").values())
            seen["done_then"] = state.done

    result = sweep(study_file, tmp_path / "out", workers=2, progress=progress)
    assert seen["killed"] not in seen["after"] and seen["done_then"] < CASES  # it died mid-study
    assert result.failed == []
    assert_same_results(tmp_path / "out", serial)
    assert not [p for p in (tmp_path / "out").rglob(".*.part")]


def test_a_crashed_study_resumes_with_only_the_missing_cases(tmp_path, study_file, serial):
    """`locodyn sweep` killed with SIGKILL (client and workers) after two cases; the same study
    run again runs exactly the cases that have no file and leaves the others untouched."""
    out = tmp_path / "out"
    log = open(tmp_path / "sweep.log", "w")
    process = subprocess.Popen([BIN / "locodyn", "sweep", study_file, "--out", out, "--workers", "1", "--quiet"],
                               stdout=log, stderr=log, start_new_session=True)
    try:
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and process.poll() is None:
            if out.joinpath("cases").is_dir() and len(list(out.joinpath("cases").glob("case-*.nc"))) >= 2:
                break
            time.sleep(0.02)
    finally:
        os.killpg(process.pid, signal.SIGKILL)  # the sweep's whole process group: client and workers
        process.wait()
        log.close()
    before = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in out.joinpath("cases").glob("case-*.nc")}
    assert 2 <= len(before) < CASES, (tmp_path / "sweep.log").read_text()
    missing = [n for n in range(1, CASES + 1) if f"case-{n:04d}.nc" not in before]

    result = locodyn.sweep(study_file, out, workers=1)  # the package's own export
    assert result.ran == missing
    assert result.failed == []
    for name, stamp in before.items():
        path = out / "cases" / name
        assert (path.stat().st_ino, path.stat().st_mtime_ns) == stamp, name
    assert_same_results(out, serial)


def test_a_failing_case_is_recorded_and_run_again(tmp_path, monkeypatch):
    """A combination that only fails when its case runs (the whole-case check is switched off,
    as for studies beyond FULL_CHECK_LIMIT cases): the study goes on, the case is reported with its
    message and exit status 1, and running the study again runs that case only."""
    monkeypatch.setattr(study_module, "FULL_CHECK_LIMIT", 0)
    study = {"base": "eu07-startup", "grid": {"duration": [3.0, 0.5], "output_interval": [0.01, 1.0]},
             "metrics": ["final_speed"]}
    path = tmp_path / "failing.toml"
    path.write_text(tomli_w.dumps(study), encoding="utf-8")
    out = tmp_path / "out"
    first = CliRunner().invoke(app, ["sweep", str(path), "--out", str(out), "--workers", "1", "--quiet"])
    assert first.exit_code == 1, first.output
    assert "4 cases: 3 complete, 1 not; 4 run now" in first.stdout
    assert "case 4: failed: ScenarioError" in first.stdout
    summary = open_results(out / "summary.nc")
    assert list(summary.status.values) == ["complete", "complete", "complete", "failed"]
    assert "must not exceed duration" in str(summary.message.sel(case=4).values)
    assert np.isnan(summary.final_speed.sel(case=4))
    again = sweep(path, out, workers=1)
    assert again.ran == [4] and again.failed == [4]
