"""Commands 'durability' and 'report' end to end (typer's CliRunner, in process).

References: DESIGN §3 'Errors are for people' and §8 (bad input: exit 2, one message, nothing
written); the report's requirements (one self-contained HTML page: every figure a data: URI, every
section present, nothing fetched from a network), checked with Python's HTML parser, for a
longitudinal run and for a real multibody run (the 3-D EU07 starting to notch at 36 km/h, 1.5 s).
"""

from __future__ import annotations

import base64
from html.parser import HTMLParser
from pathlib import Path

import pytest
import xarray as xr
from typer.testing import CliRunner

import locodyn
from locodyn.analysis.running import running_evaluation
from locodyn.cli import app
from locodyn.plots import figures_for
from locodyn.report import SECTIONS
from locodyn.results import write_netcdf

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def refused(result):
    """Exit 2 through the CLI's own error path, one 'error:' message, no traceback."""
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert "Traceback" not in result.output
    assert result.stderr.startswith("error: ")
    return result.stderr


@pytest.fixture(scope="module")
def results_file(tmp_path_factory, startup_results):
    path = tmp_path_factory.mktemp("results") / "startup.nc"
    write_netcdf(startup_results, path)
    return path


@pytest.fixture(scope="module")
def duty_file(results_file):
    path = results_file.parent / "duty.toml"
    path.write_text("""
km_per_year = 150000.0
damage_fraction = 0.5
reference_interval = 720000.0
[[entries]]
results = "startup.nc"
per_1000_km = 40.0
""", encoding="utf-8")
    return path


class Page(HTMLParser):
    """Collects what a self-contained page must not have: outside references, and its images."""

    def __init__(self):
        super().__init__()
        self.images, self.sections, self.outside, self.tags = [], [], [], set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.tags.add(tag)
        if tag == "img":
            self.images.append(attrs.get("src", ""))
        if tag == "section":
            self.sections.append(attrs.get("id"))
        for key in ("src", "href"):
            value = attrs.get(key) or ""
            if value and not value.startswith(("data:", "#")):
                self.outside.append((tag, key, value))


def parse(path: Path) -> tuple[Page, str]:
    text = path.read_text(encoding="utf-8")
    page = Page()
    page.feed(text)
    return page, text


def test_durability_command_prints_the_table_and_writes_figures_and_netcdf(duty_file, tmp_path):
    out = tmp_path / "dur"
    result = invoke("durability", duty_file, "--out", out)
    assert result.exit_code == 0, result.output
    assert "pinion_flank" in result.stdout and "reserve factor" in result.stdout
    for name in ("load_spectra", "range_mean", "damage"):
        assert (out / f"{name}.png").read_bytes()[:8] == PNG_MAGIC
    with xr.open_dataset(out / "durability.nc", engine="h5netcdf") as ds:
        assert ds.damage_per_year.attrs["units"] == "1/year"
        for name, variable in ds.data_vars.items():
            assert "units" in variable.attrs and "long_name" in variable.attrs, name


def test_example_duty_runs_its_scenarios(tmp_path):
    result = invoke("durability", EXAMPLES / "eu07_duty.toml", "--out", tmp_path)
    assert result.exit_code == 0, result.output
    assert "passenger start, 400 t, dry 6000/year" in result.stdout
    assert "freight start, 2000 t, wet, 2 per mille 300/year" in result.stdout
    assert "reference interval 720000 km" in result.stdout


def test_report_is_one_self_contained_page(results_file, tmp_path):
    target = tmp_path / "report.html"
    result = invoke("report", results_file, "--out", target)
    assert result.exit_code == 0, result.output
    page, text = parse(target)
    assert page.sections == [s for s in SECTIONS if s not in ("durability", "safety")]
    assert page.outside == []
    assert "script" not in page.tags and "link" not in page.tags and "url(" not in text
    assert "http://" not in text.split("<section id=\"references\">")[0]
    assert len(page.images) >= 8  # the standard figures, pair torques included
    for uri in page.images:
        assert uri.startswith("data:image/png;base64,")
        assert base64.b64decode(uri.split(",", 1)[1])[:8] == PNG_MAGIC
    assert "automatic" in text and "current_limit = 480.0" in text    # the scenario's TOML text
    assert "PLW, MSZ: service mass 80 t" in text                       # a parameter's source
    assert "position 43" in text                                       # the event log
    assert "@media print" in text


def test_report_with_durability_has_its_section_and_figures(results_file, duty_file, tmp_path):
    target = tmp_path / "with.html"
    result = invoke("report", results_file, "--out", target, "--durability", duty_file)
    assert result.exit_code == 0, result.output
    page, text = parse(target)
    assert page.sections == [s for s in SECTIONS if s != "safety"]
    assert page.outside == []
    assert "pinion_tooth_root" in text and "ASTM E1049" in text
    assert "K_v = 1.2 for startup (the vehicle&#x27;s data)" in text
    assert len(page.images) >= 11


def test_results_without_the_needed_variables_are_refused_and_nothing_written(results_file, tmp_path):
    with xr.open_dataset(results_file, engine="h5netcdf") as ds:
        thin = ds.drop_vars(["gear_mesh_torque", "motor_torque"]).load()
    write_netcdf(thin, tmp_path / "thin.nc")
    message = refused(invoke("report", tmp_path / "thin.nc", "--out", tmp_path / "r.html"))
    assert "lacks motor_torque" in message
    (tmp_path / "duty.toml").write_text('km_per_year = 1e5\ndamage_fraction = 0.5\n[[entries]]\n'
                                        'results = "thin.nc"\nper_1000_km = 1.0\n', encoding="utf-8")
    message = refused(invoke("durability", tmp_path / "duty.toml", "--out", tmp_path / "out"))
    assert "results lack gear_mesh_torque" in message
    assert not (tmp_path / "r.html").exists() and not (tmp_path / "out").exists()


def test_non_positive_slope_is_refused(results_file, tmp_path):
    from importlib import resources

    text = (resources.files("locodyn") / "data" / "vehicles" / "eu07.toml").read_text(encoding="utf-8")
    bad = text.replace('slope = { value = 5.0, units = "1", source = "assumed: the shear slope',
                       'slope = { value = -5.0, units = "1", source = "assumed: the shear slope')
    assert bad != text
    (tmp_path / "bad_set.toml").write_text(bad, encoding="utf-8")
    (tmp_path / "duty.toml").write_text(f'km_per_year = 1e5\ndamage_fraction = 0.5\nvehicle = "bad_set.toml"\n'
                                        f'[[entries]]\nresults = "{results_file}"\nper_1000_km = 1.0\n', encoding="utf-8")
    message = refused(invoke("durability", tmp_path / "duty.toml", "--out", tmp_path / "out"))
    assert "'durability.hollow_shaft.curve.slope': value = -5.0: must be > 0" in message
    assert not (tmp_path / "out").exists()


def test_a_bad_curve_in_a_scenarios_vehicle_stops_validate_and_run(tmp_path):
    """The durability tables are part of the vehicle: checked before anything runs."""
    from importlib import resources

    text = (resources.files("locodyn") / "data" / "vehicles" / "eu07.toml").read_text(encoding="utf-8")
    (tmp_path / "mine.toml").write_text(text.replace("slope = { value = 13.22,", "slope = { value = 0.0,", 1),
                                        encoding="utf-8")
    scenario = (resources.files("locodyn") / "data" / "scenarios" / "eu07-startup.toml").read_text(encoding="utf-8")
    (tmp_path / "run.toml").write_text(scenario.replace('vehicle = "eu07"', 'vehicle = "mine.toml"'), encoding="utf-8")
    for command in (("validate", tmp_path / "run.toml"), ("run", tmp_path / "run.toml", "--out", tmp_path / "r.nc")):
        assert "'durability.pinion_flank.curve.slope': value = 0.0: must be > 0" in refused(invoke(*command))
    assert not (tmp_path / "r.nc").exists()


def test_a_vehicle_without_durability_data_is_named(results_file, tmp_path):
    (tmp_path / "duty.toml").write_text(f'km_per_year = 1e5\ndamage_fraction = 0.5\nvehicle = "manchester-1"\n'
                                        f'[[entries]]\nresults = "{results_file}"\nper_1000_km = 1.0\n', encoding="utf-8")
    message = refused(invoke("durability", tmp_path / "duty.toml", "--out", tmp_path / "out"))
    assert "'vehicle' = 'manchester-1': vehicle 'manchester-1'" in message and "no traction description" in message
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("entry,message", [
    ('results = "nowhere.nc"\nper_1000_km = 1.0', "'entries[0].results' = 'nowhere.nc': no such file"),
    ('scenario = "nowhere.toml"\nper_1000_km = 1.0', "'entries[0].scenario' = 'nowhere.toml'"),
    ('scenario = "eu07-startup"\nper_day = -2.0', "'entries[0].per_day' = -2.0"),
])
def test_bad_duty_entries_are_refused_and_nothing_written(tmp_path, entry, message):
    (tmp_path / "duty.toml").write_text(f"km_per_year = 1e5\ndays_per_year = 300.0\ndamage_fraction = 0.5\n"
                                        f"[[entries]]\n{entry}\n", encoding="utf-8")
    assert message in refused(invoke("durability", tmp_path / "duty.toml", "--out", tmp_path / "out"))
    assert not (tmp_path / "out").exists()


def test_report_refuses_a_missing_file_and_a_non_html_target(results_file, tmp_path):
    assert "does not exist" in refused(invoke("report", tmp_path / "none.nc", "--out", tmp_path / "r.html"))
    assert "give a file ending in .html" in refused(invoke("report", results_file, "--out", tmp_path / "r.txt"))
    assert "duty file" in refused(invoke("report", results_file, "--out", tmp_path / "r.html",
                                         "--durability", tmp_path / "none.toml"))
    assert not (tmp_path / "r.html").exists() and not (tmp_path / "r.txt").exists()


@pytest.fixture(scope="module")
def multibody_file(tmp_path_factory, builtin_scenario):
    """A real run of the 3-D EU07: 1.5 s from 36 km/h (15 m, enough for EN 14363's 2 m means),
    the controller's first two positions; a multibody result with traction and gear-mesh torque."""
    data = builtin_scenario("eu07-3d-startup")
    data["duration"] = 1.5
    data["start"] = {"speed": 10.0}
    folder = tmp_path_factory.mktemp("multibody")
    ds = locodyn.run(data)
    path = write_netcdf(ds, folder / "eu07-3d.nc")
    (folder / "duty.toml").write_text('km_per_year = 150000.0\ndamage_fraction = 0.5\n'
                                      'reference_interval = 720000.0\n[[entries]]\n'
                                      'results = "eu07-3d.nc"\nper_1000_km = 40.0\n', encoding="utf-8")
    return path, ds


def test_report_of_a_multibody_run_has_every_section_and_figure(multibody_file, tmp_path):
    path, ds = multibody_file
    target = tmp_path / "mb.html"
    result = invoke("report", path, "--out", target, "--durability", path.parent / "duty.toml")
    assert result.exit_code == 0, result.output
    page, text = parse(target)
    assert page.sections == list(SECTIONS)
    assert page.outside == []
    assert "script" not in page.tags and "link" not in page.tags and "url(" not in text
    # every figure of the multibody run, then the three of the durability section, all embedded PNG
    assert len(page.images) == len(figures_for(ds)) + 3
    assert {"wheelset_lateral_displacement", "lateral_forces", "derailment_quotient"} <= set(figures_for(ds))
    for uri in page.images:
        assert uri.startswith("data:image/png;base64,")
        assert base64.b64decode(uri.split(",", 1)[1])[:8] == PNG_MAGIC
    assert "model = &quot;multibody&quot;" in text                        # the scenario's TOML text
    assert "bodies.bogie_1.mass" in text and "gear_pair.dynamic_factor" in text  # 3-D and traction values
    assert "1.000 s: position 1" in text                                 # the event log
    assert "peak ΣY per wheelset" in text                                # the multibody summary
    # the running-safety section: EN 14363 means of this run, against their limits
    safety = running_evaluation(ds)["safety"]
    section = text.split('<section id="safety">')[1].split("</section>")[0]
    assert "Prud&#x27;homme limit [kN]" in section and "(Y/Q)2m" in section
    assert f"{float(safety.track_shift_force_limit.sel(wheelset=1)) / 1e3:.3g}" in section
    assert f"{float(safety.derailment_quotient_2m.sel(wheelset=1, side='left')):.3g}" in section
    assert "EN 14363" in text.split('<section id="references">')[1]
    # its durability: the traction description's data, the mesh torque of the 3-D run
    assert "durability set eu07" in text and "pinion_tooth_root" in text


def test_a_multibody_file_without_the_needed_variables_is_refused(multibody_file, tmp_path):
    path, ds = multibody_file
    write_netcdf(ds.drop_vars(["wheel_lateral_force", "contact_angle"]), tmp_path / "thin.nc")
    message = refused(invoke("report", tmp_path / "thin.nc", "--out", tmp_path / "thin.html"))
    assert "not a locodyn multibody results file: it lacks wheel_lateral_force, contact_angle" in message
    assert not (tmp_path / "thin.html").exists()
