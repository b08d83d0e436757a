"""`locodyn plot` on a multibody results file: the multibody figures, written as PNG; a file
lacking what they need is refused with one message (DESIGN §3 'Errors are for people')."""

from __future__ import annotations

from typer.testing import CliRunner

from locodyn.cli import app
from locodyn.results import write_netcdf

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
FIGURES = {"program", "speed", "currents", "motor_torque", "wheelset_lateral_displacement", "lateral_forces",
           "derailment_quotient", "contact_position", "contact_ellipses", "body_motion", "suspension_primary",
           "suspension_secondary", "suspension_other"}


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def test_plot_draws_the_multibody_figures(synthetic_multibody, tmp_path):
    path = write_netcdf(synthetic_multibody(), tmp_path / "hunting.nc")
    folder = tmp_path / "figures"
    result = invoke("plot", path, "--out", folder)
    assert result.exit_code == 0, result.output
    assert {p.stem for p in folder.glob("*.png")} == FIGURES
    for png in folder.glob("*.png"):
        assert png.read_bytes()[:8] == PNG_MAGIC and png.stat().st_size > 10_000
        assert str(png) in result.stdout


def test_plot_refuses_multibody_results_without_the_wheel_forces(synthetic_multibody, tmp_path):
    path = write_netcdf(synthetic_multibody().drop_vars(["wheel_lateral_force", "track_shift_force"]),
                        tmp_path / "short.nc")
    result = invoke("plot", path, "--out", tmp_path / "figures")
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert result.stderr == (f"error: '{path}': multibody results without wheel_lateral_force, "
                             "track_shift_force, which their figures need\n")
    assert not (tmp_path / "figures").exists()
