"""Outputs of `locodyn run` that must not be written, checked before any work (DESIGN §8), what a
killed or interrupted run leaves, and the exit status of a run that leaves the safe envelope.

Real files and real processes: the interrupt test sends SIGINT to a `locodyn run` subprocess.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from locodyn.cli import app
from locodyn.results import open_results, write_netcdf

SHORT = 'duration = 1.0\n[train]\nmass = 0.0\n[program]\nmode = "table"\npositions = [[0.0, 1]]\n'


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def refused(result) -> str:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    return result.stderr


@pytest.fixture()
def scenario(tmp_path):
    path = tmp_path / "short.toml"
    path.write_text(SHORT, encoding="utf-8")
    return path


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_folder_is_refused_before_running(tmp_path, scenario):
    folder = tmp_path / "locked"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        message = refused(invoke("run", scenario, "--out", folder / "r.nc", "-q"))
        assert "cannot create a file" in message
    finally:
        folder.chmod(0o700)


def test_a_virtual_file_system_is_refused_before_running(scenario):
    message = refused(invoke("run", scenario, "--out", "/proc/locodyn-test.nc", "-q"))
    assert "--out /proc/locodyn-test.nc" in message


def test_a_device_is_refused_and_left_alone(scenario):
    message = refused(invoke("run", scenario, "--out", "/dev/null", "-q"))
    assert "not a regular file" in message
    assert Path("/dev/null").is_char_device()


def test_the_scenario_file_itself_is_refused(scenario):
    before = scenario.read_text(encoding="utf-8")
    message = refused(invoke("run", scenario, "--out", scenario, "-q"))
    assert "is the input file" in message
    assert scenario.read_text(encoding="utf-8") == before


def test_a_killed_writers_temporary_file_is_removed_by_the_next_write(tmp_path, scenario):
    target = tmp_path / "r.nc"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()
    stale = tmp_path / f".r.nc.{dead}.abcd.part"
    stale.write_bytes(b"half written")
    result = invoke("run", scenario, "--out", target, "-q")
    assert result.exit_code == 0, result.output
    assert not stale.exists()
    assert open_results(target).attrs["complete"] == 1


def test_plot_of_a_temporary_file_is_refused(tmp_path):
    part = tmp_path / ".r.nc.123.abcd.part"
    part.write_bytes(b"\x89HDF\r\n\x1a\n truncated")
    message = refused(invoke("plot", part, "--out", tmp_path / "figures"))
    assert str(part) in message or "part" in message


def test_an_interrupted_run_keeps_its_results_marked_incomplete(tmp_path, scenario, monkeypatch):
    """Ctrl-C while integrating (the KeyboardInterrupt arrives from the progress callback after
    0.5 s simulated): exit 130, the results so far written, complete = 0, the message says so."""
    from locodyn.cli import simulation

    class interrupting:
        def __init__(self, duration, quiet):
            pass

        def __enter__(self):
            def progress(t):
                if t > 0.5:
                    raise KeyboardInterrupt
            return progress

        def __exit__(self, *exc):
            return False

    monkeypatch.setattr(simulation, "progress_bar", interrupting)
    scenario.write_text(SHORT.replace("positions = [[0.0, 1]]", "positions = [[0.0, 0], [0.2, 1], [0.4, 2], "
                                      "[0.6, 3], [0.8, 4]]"), encoding="utf-8")
    target = tmp_path / "r.nc"
    result = invoke("run", scenario, "--out", target, "-q")
    assert result.exit_code == 130, result.output
    results = open_results(target)
    assert results.attrs["complete"] == 0 and "interrupted by the user" in results.attrs["message"]
    assert 0.5 <= float(results.time[-1]) < 1.0


def test_an_interrupt_while_starting_ends_without_a_traceback(tmp_path, scenario):
    """SIGINT to a `locodyn run` process a moment after it started (loading its libraries or
    preparing the run): no traceback, the status of an interrupted process (exit 130, or ended
    by the signal itself while the compiler back end holds it, which a shell reports as 130),
    nothing written."""
    target = tmp_path / "r.nc"
    # as from a terminal: a test worker may run with SIGINT ignored, which a child would inherit
    process = subprocess.Popen([sys.executable, "-m", "locodyn", "run", str(scenario), "--out", str(target), "-q"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(1.0)
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=120)
    if process.returncode == 0:
        pytest.skip("the run had finished before the interrupt arrived")
    assert process.returncode in (130, -signal.SIGINT), out + err
    assert "Traceback" not in out + err
    assert not target.exists()


def test_sigterm_during_a_run_keeps_the_results_so_far_marked_incomplete(tmp_path):
    """A batch system ending the job (SIGTERM) while the run streams its results: the file is
    finished as an interrupted run (complete = 0, exit 130), no temporary file is left behind."""
    scenario = tmp_path / "long.toml"
    scenario.write_text(SHORT.replace("duration = 1.0", "duration = 20000.0"), encoding="utf-8")
    target = tmp_path / "r.nc"
    process = subprocess.Popen([sys.executable, "-m", "locodyn", "run", str(scenario), "--out", str(target), "-q"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # the deadline only guards against a hang: on a loaded machine compiling takes minutes
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline and process.poll() is None and not list(tmp_path.glob(".r.nc.*.part")):
        time.sleep(0.05)
    part = next(iter(tmp_path.glob(".r.nc.*.part")))
    # empty, then the file with its first sample (about 1.3 MB), then growing by chunks of 20000
    # rows (about 21 MB each): past 5 MB it holds samples beyond the first
    size = 0
    while time.monotonic() < deadline and process.poll() is None and size < 5e6:
        size = part.stat().st_size
        time.sleep(0.05)
    assert size >= 5e6, f"the results file did not grow before the deadline ({size} bytes)"
    process.send_signal(signal.SIGTERM)
    out, err = process.communicate(timeout=120)
    assert process.returncode == 130, out + err
    assert "Traceback" not in out + err
    results = open_results(target)
    assert results.attrs["complete"] == 0 and "interrupted" in results.attrs["message"]
    assert 0.0 < float(results.time[-1]) < 20000.0
    assert not list(tmp_path.glob("*.part")) and not list(tmp_path.glob(".*.part"))


def test_leaving_the_safe_envelope_exits_with_3(tmp_path):
    """The overcurrent relay trips at standstill (tests/validation/test_protection.py): the run
    completes, says so, and exits 3 so a script notices."""
    scenario = tmp_path / "trip.toml"
    scenario.write_text('duration = 1.0\n[train]\nmass = 0.0\n[program]\nmode = "table"\n'
                        'positions = [[0.0, 0], [0.5, 20]]\n', encoding="utf-8")
    result = invoke("run", scenario, "--out", tmp_path / "trip.nc", "-q")
    assert result.exit_code == 3, result.output
    assert "SAFE ENVELOPE LEFT" in result.stdout
    results = open_results(tmp_path / "trip.nc")
    assert results.attrs["safe_envelope"] == "left" and "overcurrent" in results.attrs["envelope_violations"]


def test_write_netcdf_removes_only_dead_writers_files(tmp_path):
    import xarray as xr

    alive = tmp_path / f".x.nc.{os.getpid()}.live.part"
    alive.write_bytes(b"being written")
    write_netcdf(xr.Dataset({"a": ("t", [1.0])}), tmp_path / "x.nc")
    assert alive.exists()
