"""Results streamed to netCDF as a run goes (simulation.run_to_netcdf, results.StreamingWriter).

DESIGN §8: a failed or interrupted run never leaves a half-written file under the requested name;
§3: a solver failure keeps the results up to that time, marked incomplete. The streamed file must
hold what :func:`locodyn.run` returns (the same samples, bit for bit: the same integration), be
marked incomplete while it is written, and keep everything up to a failure.
"""

import numpy as np
import pytest
import xarray as xr

import locodyn
from locodyn.solver import segments

SHORT = {"duration": 3.0, "output_interval": 0.01, "train": {"mass": 400000.0},
         "program": {"mode": "automatic", "current_limit": 480.0, "final_position": 5,
                     "start_time": 0.2}}


@pytest.fixture(scope="module")
def in_memory():
    return locodyn.run(SHORT)


def test_the_streamed_file_holds_what_run_returns(tmp_path, in_memory, monkeypatch):
    """Chunks of 64 rows (after the first sample, written at once): 301 samples in six chunks,
    every variable identical."""
    monkeypatch.setattr(segments, "CHUNK_ROWS", 64)
    path = locodyn.run_to_netcdf(SHORT, tmp_path / "run.nc")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.sizes["time"] == in_memory.sizes["time"] == 301
        assert set(ds.data_vars) == set(in_memory.data_vars)
        for name in in_memory.data_vars:
            np.testing.assert_array_equal(ds[name].values, in_memory[name].values, err_msg=name)
            assert ds[name].attrs == in_memory[name].attrs, name
        for key in ("complete", "message", "events", "safe_envelope", "scenario", "simulated_time"):
            assert ds.attrs[key] == in_memory.attrs[key], key
        assert ds.attrs["complete"] == 1
    assert not list(tmp_path.glob("*.part"))


def test_the_file_says_incomplete_while_it_is_written(tmp_path, monkeypatch):
    """The progress callback looks at the temporary file between segments: once a chunk is on
    disk it is a readable file with complete = 0, and nothing is under the requested name yet."""
    monkeypatch.setattr(segments, "CHUNK_ROWS", 50)
    target = tmp_path / "run.nc"
    seen = []

    def look(t):
        parts = list(tmp_path.glob(".run.nc.*.part"))
        if parts and t > 1.0 and not seen:
            with xr.open_dataset(parts[0], engine="h5netcdf") as partial:
                seen.append((int(partial.attrs["complete"]), partial.sizes["time"], target.exists()))

    locodyn.run_to_netcdf(SHORT, target, progress=look)
    assert seen and seen[0][0] == 0 and seen[0][1] >= 50 and seen[0][2] is False
    with xr.open_dataset(target, engine="h5netcdf") as ds:
        assert ds.attrs["complete"] == 1


def test_a_run_stopped_part_way_leaves_everything_up_to_then(tmp_path, monkeypatch):
    """An interrupt after 1.5 s (the integrator's early end, as a solver failure takes it: the loop
    ends, the last chunk is flushed, the run is marked incomplete): the file holds every sample up
    to then, complete = 0, under the requested name. (A solver failure's own message is tested in
    tests/unit/solver/test_segments.py; a new kind here would cost a compilation of its own.)"""
    monkeypatch.setattr(segments, "CHUNK_ROWS", 40)

    def interrupt(t):
        if t > 1.5:
            raise KeyboardInterrupt

    path = locodyn.run_to_netcdf(SHORT, tmp_path / "run.nc", progress=interrupt)
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.attrs["complete"] == 0
        assert ds.attrs["message"].startswith("interrupted by the user at t = ")
        stopped = float(ds.attrs["message"].split("t = ")[1].split(" s")[0])
        assert 1.5 < stopped and abs(float(ds.time[-1]) - stopped) <= 0.01 + 1e-9
        assert np.all(np.diff(ds.time.values) > 0)
        assert ds.sizes["time"] == int(round(float(ds.time[-1]) / 0.01)) + 1
    assert not list(tmp_path.glob("*.part"))


def test_an_error_during_the_run_keeps_the_file_marked_incomplete(tmp_path, monkeypatch):
    monkeypatch.setattr(segments, "CHUNK_ROWS", 40)

    def crash(t):
        if t > 1.0:
            raise RuntimeError("disk gone")

    with pytest.raises(RuntimeError, match="disk gone"):
        locodyn.run_to_netcdf(SHORT, tmp_path / "run.nc", progress=crash)
    with xr.open_dataset(tmp_path / "run.nc", engine="h5netcdf") as ds:
        assert ds.attrs["complete"] == 0 and "disk gone" in ds.attrs["message"]
        assert ds.sizes["time"] >= 40


def test_an_interrupt_while_a_chunk_is_appended_keeps_every_row(tmp_path, in_memory, monkeypatch):
    """Ctrl-C or SIGTERM arriving while a chunk is appended (here between two variables' writes of
    the third chunk): the rows written before stay in the closed file, the run ends marked
    interrupted and its last flush writes that chunk again; the file holds every sample up to the
    interrupt, equal to the uninterrupted run's."""
    from locodyn import results

    monkeypatch.setattr(segments, "CHUNK_ROWS", 40)
    original = results._variable_values
    calls = {"appends": 0, "interrupted": False}

    def interrupted_once(output, coords, samples):
        if samples.shape[0] == 40:  # an appended chunk (the first write holds one row)
            calls["appends"] += 1
            if calls["appends"] == 2 * len(in_memory.data_vars) // 3 and not calls["interrupted"]:
                calls["interrupted"] = True
                raise KeyboardInterrupt
        return original(output, coords, samples)

    monkeypatch.setattr(results, "_variable_values", interrupted_once)
    path = locodyn.run_to_netcdf(SHORT, tmp_path / "run.nc")
    assert calls["interrupted"]
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.attrs["complete"] == 0
        assert ds.attrs["message"].startswith("interrupted by the user at t = ")
        rows = ds.sizes["time"]
        assert rows >= 41
        for name in ("speed", "armature_current", "line_current"):
            np.testing.assert_array_equal(ds[name].values, in_memory[name].values[:rows], err_msg=name)
    assert not list(tmp_path.glob("*.part"))
