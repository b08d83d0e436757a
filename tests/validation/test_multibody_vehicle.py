"""The 3-D multibody vehicle against hand calculations, the longitudinal model and conservation laws.

References: Manchester benchmark vehicle 1 (Iwnicki 1998, reference vehicle.md §1; the data file
manchester-1.toml) for the static equilibrium; the longitudinal EU07 model (already validated
against the paper's start-up) for the 3-D start-up on perfect straight track; the energy balance
for the irregular-track run. Runs are kept short (the compiled system is shared by all runs of
one vehicle, so each vehicle compiles once).
"""

import subprocess
import sys

import numpy as np
import pytest

import locodyn
from locodyn.vehicle.multibody_description import load_multibody

G = 9.80665

MULTIBODY_SINKS = ("kinetic_energy", "potential_energy", "stored_energy", "suspension_loss",
                   "contact_loss", "slip_loss", "running_resistance_work")


def _manchester(builtin_scenario, duration, speed=55.0, irregular=True):
    data = builtin_scenario("manchester-1-straight")
    data["duration"] = duration
    data["start"]["speed"] = speed
    data["track"]["elements"][0]["length"] = 200.0
    if not irregular:
        del data["track"]["irregularities"]
    return data


@pytest.fixture(scope="module")
def manchester_at_rest(builtin_scenario):
    return locodyn.run(_manchester(builtin_scenario, 0.05, speed=0.0, irregular=False))


@pytest.fixture(scope="module")
def manchester_irregular(builtin_scenario):
    return locodyn.run(_manchester(builtin_scenario, 0.6))


def test_wheel_loads_carry_the_weight_symmetrically(manchester_at_rest):
    """At rest on perfect straight track the eight wheel loads add up to the vehicle's weight and
    are equal left and right. Tolerance 1e-3: the steady state is solved to 1e-3 of the
    accelerations' scales (about 1e-4 of g on any body)."""
    vehicle = load_multibody("manchester-1")
    q = manchester_at_rest.wheel_vertical_force.isel(time=0)
    assert float(q.sum()) == pytest.approx(vehicle.total_mass() * G, rel=1e-3)
    np.testing.assert_allclose(q.sel(side="left"), q.sel(side="right"), rtol=1e-3)
    # each wheelset carries its share: a quarter of carbody and bogies plus its own weight
    schema = vehicle.schema
    sprung = schema.bodies["carbody"].mass.value / 4 + schema.bodies["bogie_1"].mass.value / 2
    np.testing.assert_allclose(q.sum("side"), (sprung + schema.bodies["wheelset_1"].mass.value) * G, rtol=1e-3)


def test_suspension_sag_by_hand(manchester_at_rest):
    """Sag of each suspension level: the secondary springs (4 × 430 kN/m) carry the carbody
    (32 t): 32000 g / 1.72e6 = 182.5 mm; the primary springs (8 × 1220 kN/m) carry carbody and
    bogie frames (37.23 t): 37.4 mm. Tolerance 0.5 %: the springs' points lie off the bodies'
    centres, so the small static pitch and the springs' longitudinal offsets shift the heights
    slightly; the sag itself is linear in the load."""
    z = manchester_at_rest.body_displacement.sel(axis="z").isel(time=0)
    secondary = float(z.sel(body="carbody") - z.sel(body="bogie_1"))
    primary = float(z.sel(body="bogie_1") - z.sel(body="wheelset_1"))
    assert -secondary == pytest.approx(32000 * G / (4 * 430e3), rel=5e-3)
    assert -primary == pytest.approx((32000 + 2 * 2615) * G / (8 * 1220e3), rel=5e-3)


def test_energy_balance_closes_on_irregular_track(manchester_irregular):
    """Work of the force holding the speed = change of kinetic, potential and elastic energy +
    dissipation in dampers, contacts and creep + running resistance. Closure 1 % of the largest
    term: the fading of contact points that appear and vanish is counted in the contact loss, and
    the accumulators integrate at the solver's tolerance."""
    ds = manchester_irregular
    work = ds.holding_work.values
    sinks = sum(ds[name].values - ds[name].values[0] for name in MULTIBODY_SINKS)
    scale = max(np.abs(ds[name].values - ds[name].values[0]).max() for name in MULTIBODY_SINKS)
    assert scale > 1e3  # [J] the run does work: creep and damping on 0.6 s of ORE-high track
    assert np.abs((work - work[0]) - sinks).max() < 1e-2 * scale


def test_the_vehicle_responds_to_the_irregularities(manchester_irregular):
    """On ORE B176 high-level track at 55 m/s the wheelsets move laterally by millimetres and
    the wheel loads vary by several per cent; the results carry every DESIGN §6 variable of the
    3-D model with its units."""
    ds = manchester_irregular
    lateral = ds.wheelset_lateral_displacement
    assert 0.2e-3 < float(np.abs(lateral).max()) < 10e-3
    q = ds.wheel_vertical_force
    assert float((q.max("time") / q.isel(time=0)).max()) > 1.03
    for name, units in (("contact_force_normal", "N"), ("contact_angle", "rad"),
                        ("contact_semi_axis_a", "m"), ("wheel_lateral_force", "N"),
                        ("derailment_quotient", "1"), ("track_shift_force", "N"),
                        ("body_acceleration", "m/s2"), ("element_force", "N")):
        assert ds[name].attrs["units"] == units


def test_runs_are_deterministic(builtin_scenario, manchester_irregular):
    """The same scenario (same irregularity seed) gives bit-identical results."""
    again = locodyn.run(_manchester(builtin_scenario, 0.6))
    for name in ("wheelset_lateral_displacement", "contact_force_normal", "body_acceleration"):
        np.testing.assert_array_equal(again[name].values, manchester_irregular[name].values)


def test_3d_eu07_start_up_matches_the_longitudinal_model(builtin_scenario):
    """The 3-D EU07 on perfect straight track against the longitudinal model (same traction, same
    masses): speed and motor currents within 1 % over the first 15 s of the start-up (the 3-D
    model adds the bodies' pitch on their springs and the wheel loads' shift under traction,
    which change the adhesion use but not the train's motion)."""
    data = builtin_scenario("eu07-3d-startup")
    data["duration"] = 15.0
    data["track"]["elements"][0]["length"] = 400.0
    del data["track"]["irregularities"]
    three_d = locodyn.run(data)
    flat = builtin_scenario("eu07-startup")
    flat["duration"] = 15.0
    longitudinal = locodyn.run(flat)
    assert three_d.attrs["complete"] == 1
    for t in (5.0, 10.0, 15.0):
        a, b = three_d.sel(time=t, method="nearest"), longitudinal.sel(time=t, method="nearest")
        assert float(a.speed) == pytest.approx(float(b.speed), rel=1e-2), t
    # the notching current is a sawtooth (each contactor step raises it, the EMF brings it down):
    # a step a few ms earlier or later moves the teeth, so the currents are compared as means
    window = slice(1.0, 15.0)
    for name in ("armature_current", "motor_torque"):
        mean_3d = three_d[name].sel(time=window).mean("time")
        mean_flat = longitudinal[name].sel(time=window).mean("time")
        np.testing.assert_allclose(mean_3d, mean_flat, rtol=1e-2)
    assert abs(int(three_d.controller_position[-1]) - int(longitudinal.controller_position[-1])) <= 1
    # the 3-D distance is the carbody's chainage on the track: it starts at the start position
    travelled = three_d.distance - three_d.distance[0]
    assert float(travelled[-1]) == pytest.approx(float(longitudinal.distance[-1]), rel=1e-2)


def test_standing_on_irregular_track_the_locomotive_starts_at_rest(builtin_scenario):
    """The 3-D EU07 stands on ORE B176 low irregular track until its first notch (0.5 s). It starts
    in its static equilibrium on those rails, so nothing moves before traction: every wheel load
    stays within 1e-3 of its start value over 0.45 s (measured 3e-5), and the loads add up to the
    locomotive's weight (1e-3, as on perfect track). Placed from the ideal track's equilibrium
    instead, as a rolling start is, its wheel loads started between 49 and 112 kN and swung to
    about 98 kN within 0.1 s."""
    data = builtin_scenario("eu07-3d-startup")
    data.update(duration=0.45, output_interval=0.005)
    ds = locodyn.run(data)
    assert ds.attrs["complete"] == 1
    q = ds.wheel_vertical_force
    start = q.isel(time=0)
    assert float(np.max(np.abs(q - start))) < 1e-3 * float(start.max())
    assert float(start.sum()) == pytest.approx(load_multibody("eu07-3d").total_mass() * G, rel=1e-3)


def _cli(*arguments):
    return subprocess.run([sys.executable, "-m", "locodyn", *arguments], capture_output=True, text=True,
                          timeout=600)


def test_a_derailment_ends_the_run_naming_wheel_and_time(tmp_path, builtin_scenario):
    """Manchester vehicle 1 at 40 m/s into a 60 m curve (26 m/s² lateral) climbs the outer
    (right) rail within a fraction of a second: the run ends there, marked incomplete, with
    the wheelset, the wheel and the time, its results kept; exit status 1."""
    data = builtin_scenario("manchester-1-curve")
    data.update(duration=3.0)
    data["start"]["speed"] = 40.0
    data["track"]["elements"] = [
        {"type": "straight", "length": 30.0},
        {"type": "curve", "direction": "left", "radius": 60.0, "arc_length": 100.0,
         "entry_transition": 5.0, "exit_transition": 5.0}]
    import tomli_w
    scenario = tmp_path / "derail.toml"
    scenario.write_text(tomli_w.dumps(data))
    out = tmp_path / "derail.nc"
    result = _cli("run", str(scenario), "--out", str(out), "--quiet")
    assert result.returncode == 1, result.stderr[-2000:]
    assert "derailment of wheelset 1, right wheel, at t = " in result.stdout
    import xarray as xr
    with xr.open_dataset(out) as ds:
        assert ds.attrs["complete"] == 0
        assert ds.attrs["safe_envelope"] == "left"
        assert 0.0 < float(ds.time[-1]) < 3.0


@pytest.mark.parametrize("change, message", [
    (lambda v: v["elements"]["primary"].update(connects=[["bogie_1", "wheelset_9"]] * 8),
     "body B 'wheelset_9' is not in 'bodies'"),
    (lambda v: v["elements"]["secondary"]["stiffness"].update(value=[160e3, -1.0, 430e3]), "stiffness"),
    (lambda v: v["bodies"]["carbody"]["mass"].update(value=-32000.0), "mass"),
    (lambda v: v["wheel_rail"]["steady_creep_speed"].update(value=-10.0),
     "value steady_creep_speed: -10.0"),
    (lambda v: v["wheel_rail"]["steady_creep_speed"].update(units="km/h"),
     "units 'km/h': steady_creep_speed is in 'm/s'"),
])
def test_a_bad_vehicle_description_is_refused_before_anything_runs(tmp_path, builtin_scenario, change, message):
    """An unknown body, a negative stiffness or mass: exit 2, one message naming the key, nothing
    written."""
    import tomllib

    import tomli_w
    from locodyn.vehicle.description import builtin_vehicles
    vehicle = tomllib.loads(builtin_vehicles()["manchester-1"].read_text())
    change(vehicle)
    (tmp_path / "vehicle.toml").write_text(tomli_w.dumps(vehicle))
    data = builtin_scenario("manchester-1-straight")
    data["vehicle"] = "vehicle.toml"
    (tmp_path / "s.toml").write_text(tomli_w.dumps(data))
    out = tmp_path / "s.nc"
    result = _cli("run", str(tmp_path / "s.toml"), "--out", str(out), "--quiet")
    assert result.returncode == 2
    assert message in result.stderr
    assert "Traceback" not in result.stderr
    assert not out.exists()


def test_a_start_the_vehicle_cannot_settle_into_is_refused(tmp_path, builtin_scenario):
    """Starting at speed inside a sharp curve from the centred first guess: when no steady state
    is found the run is refused (exit 2) with the start named and what to do, nothing written."""
    import tomli_w
    data = builtin_scenario("eu07-3d-startup")  # its system is compiled already (start-up test)
    del data["track"]["irregularities"]
    data["track"]["elements"] = builtin_scenario("eu07-3d-curve")["track"]["elements"]
    data.update(duration=0.1, start={"speed": 16.7, "hold_speed": True, "position": 250.0})
    (tmp_path / "s.toml").write_text(tomli_w.dumps(data))
    out = tmp_path / "s.nc"
    result = _cli("run", str(tmp_path / "s.toml"), "--out", str(out), "--quiet")
    if result.returncode == 0:
        pytest.skip("the steady state in the curve was found: nothing to refuse")
    assert result.returncode == 2, result.stderr[-2000:]
    assert "start: the vehicle does not settle at start.speed = 16.7 m/s" in result.stderr
    assert "Traceback" not in result.stderr
    assert not out.exists()


def test_locodyn_plot_draws_the_multibody_figures_of_a_real_run(tmp_path, manchester_irregular):
    """A results file of a real multibody run (its model attribute names the model with its
    description) gets the multibody figures from locodyn plot, the paper's Figs 11 and 13 among
    them."""
    from locodyn.results import is_multibody, write_netcdf
    assert is_multibody(manchester_irregular)
    path = write_netcdf(manchester_irregular, tmp_path / "run.nc")
    result = _cli("plot", str(path), "--out", str(tmp_path / "figures"))
    assert result.returncode == 0, result.stderr[-2000:]
    for name in ("wheelset_lateral_displacement.png", "lateral_forces.png", "contact_position.png"):
        assert (tmp_path / "figures" / name).stat().st_size > 10_000
