"""Carbody floor accelerations of a real multibody run against rigid-body kinematics, and the ride
comfort locodyn evaluate draws from them.

References: the kinematics of a rigid body (Shabana, Dynamics of Multibody Systems, 4th ed.,
§2.7): a point at r from the centre of gravity moves with r_P = r_G + R(θ) r, and an accelerometer
fixed there reads the specific force Rᵀ(r̈_P − g); EN 12299 mean comfort and Sperling's index as
implemented in locodyn.analysis.ride (reference ride.md §2).

One run of the built-in manchester-1-straight (Manchester vehicle 1 at 55 m/s on ORE B176 high
track, its output every 2.5 ms), shortened to 5 s, the shortest record the EN 12299 standard
method evaluates (one 5 s block), written by ``locodyn run`` as a user would; a 0.1 s run with a
point at the centre of gravity for the limit.
"""

import tomllib

import numpy as np
import pytest
import tomli_w
import xarray as xr
from typer.testing import CliRunner

import locodyn
from locodyn.cli import app
from locodyn.vehicle.description import builtin_vehicles

G = 9.80665
DURATION = 5.0


def _cli(*args):
    """The command line in process (the compiled system is then shared by every run here)."""
    return CliRunner().invoke(app, [str(a) for a in args])


def _short(builtin_scenario, duration, length):
    data = builtin_scenario("manchester-1-straight")
    data["duration"] = duration
    data["track"]["elements"][0]["length"] = length
    return data


@pytest.fixture(scope="module")
def run_file(tmp_path_factory, builtin_scenario):
    folder = tmp_path_factory.mktemp("floor")
    scenario = folder / "straight.toml"
    scenario.write_text(tomli_w.dumps(_short(builtin_scenario, DURATION, 400.0)))
    out = folder / "straight.nc"
    result = _cli("run", str(scenario), "--out", str(out), "--quiet")
    assert result.exit_code in (0, 3), result.output[-2000:]  # 3: an envelope note, still a run
    return out, result.output


@pytest.fixture(scope="module")
def run(run_file):
    with xr.open_dataset(run_file[0]) as ds:
        return ds.load()


def _rotation(theta):
    """R = R_z(yaw) R_y(pitch) R_x(roll) per sample (time, 3, 3): the body's axes in the frame."""
    roll, pitch, yaw = theta[:, 0], theta[:, 1], theta[:, 2]
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.stack([
        np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], -1),
        np.stack([sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], -1),
        np.stack([-sp, cp * sr, cp * cr], -1)], -2)


def test_floor_acceleration_is_the_floor_points_second_derivative(run):
    """On straight, level track at a held speed the track frame is inertial, so each floor point's
    acceleration is the second time derivative of its position r_P = r_G + θ × r (small
    rotations, r from floor_point_position), taken here by central differences of
    body_displacement and body_rotation at the output step h; the accelerometer then reads
    Rᵀ(r̈_P + g e_z) − g e_z in carbody axes (the "less 1 g vertically" of body_acceleration).

    What may separate the two, per sample and axis, each bounded from the run itself:
    - the difference quotient's truncation, h²/12 times the acceleration's second derivative,
      estimated as |Δ²f|/12 from the sampled floor_acceleration f;
    - second-order rotation terms: Ω × (Ω × r), which f has and θ × r leaves out (Ω ≈ θ̇), and
      the second-order part of R(θ) r − r − θ × r, about |θ| |θ̈| |r|;
    - the integrator's error in the sampled states, smooth between samples: 5e-4 m/s² (about
      0.1 % of the run's vertical and lateral floor accelerations; the states' absolute
      tolerance, 1e-7 m and 1e-7 rad at rtol 1e-6, allows local errors whose second difference
      could be larger, but its error is carried by the integrator's smooth interpolant, not by
      sample-to-sample noise).
    The test asks for twice the sum: a floor point without its lever arm (body_acceleration in
    its place) misses by the α × r of a 9.5 m arm, about half a m/s², and fails."""
    h = float(run.time[1] - run.time[0])
    points = list(run.floor_point.values)
    r = run.floor_point_position.sel(floor_point=points).values  # (point, 3) [m]
    displacement = run.body_displacement.sel(body="carbody").values  # (time, 3), x = 0 (the frame's)
    theta = run.body_rotation.sel(body="carbody").values
    f = run.floor_acceleration.sel(floor_point=points).values  # (time, point, 3)
    position = displacement[:, None, :] + np.cross(theta[:, None, :], r[None, :, :])
    second = (position[2:] - 2.0 * position[1:-1] + position[:-2]) / h**2
    rotation = _rotation(theta[1:-1])
    expected = np.einsum("tji,tpj->tpi", rotation, second + [0.0, 0.0, G]) - [0.0, 0.0, G]
    measured = f[1:-1]
    # the bounds
    truncation = np.abs(f[2:] - 2.0 * f[1:-1] + f[:-2]) / 12.0
    rate = (theta[2:] - theta[:-2]) / (2.0 * h)
    angular = (theta[2:] - 2.0 * theta[1:-1] + theta[:-2]) / h**2
    centripetal = np.abs(np.cross(rate[:, None, :], np.cross(rate[:, None, :], r[None, :, :])))
    arm = np.linalg.norm(r, axis=1)[None, :, None]
    second_order = (np.linalg.norm(theta[1:-1], axis=1) * np.linalg.norm(angular, axis=1))[:, None, None] * arm
    bound = 2.0 * (truncation + centripetal + second_order + 5e-4)
    error = np.abs(expected - measured)
    worst = np.unravel_index(np.argmax(error / bound), error.shape)
    assert np.all(error <= bound), (f"at t = {float(run.time[worst[0] + 1]):.4f} s, {points[worst[1]]}, "
                                    f"axis {'xyz'[worst[2]]}: {error[worst]:.3g} > {bound[worst]:.3g} m/s2")
    # the test discriminates: the lever arm's terms are far larger than the bound
    lever = np.abs(run.body_acceleration.sel(body="carbody").values[1:-1, None, :] - measured)
    assert lever[:, :, 1:].max() > 20 * bound[:, :, 1:].mean()
    assert 0.1 < np.abs(measured[:, :, 1:]).max() < 10.0  # [m/s2] the floor moves, the run is sane


def test_a_floor_point_at_the_centre_of_gravity_reads_body_acceleration(tmp_path, builtin_scenario):
    """At r = 0 the lever-arm terms α × r and Ω × (Ω × r) vanish: the reading equals the
    carbody's body_acceleration bit for bit, in every axis, while the carbody rolls, pitches and
    yaws on the irregular track."""
    vehicle = tomllib.loads(builtin_vehicles()["manchester-1"].read_text(encoding="utf-8"))
    centre = vehicle["bodies"]["carbody"]["position"]["value"]
    vehicle["bodies"]["carbody"]["floor_points"]["cg"] = {"value": centre, "units": "m",
                                                          "source": "the centre of gravity"}
    (tmp_path / "vehicle.toml").write_text(tomli_w.dumps(vehicle))
    data = _short(builtin_scenario, 0.1, 200.0)
    data["vehicle"] = str(tmp_path / "vehicle.toml")
    ds = locodyn.run(data)
    assert ds.floor_point_position.sel(floor_point="cg").values.tolist() == [0.0, 0.0, 0.0]
    np.testing.assert_array_equal(ds.floor_acceleration.sel(floor_point="cg").values,
                                  ds.body_acceleration.sel(body="carbody").values)
    assert float(np.abs(ds.body_rotation.sel(body="carbody").diff("time")).max()) > 0.0


def test_locodyn_evaluate_gives_the_ride_of_every_floor_point(run_file, run):
    """``locodyn evaluate`` of the run prints the EN 12299 mean comfort N_MV and Sperling's W_z
    (lateral, vertical) for each floor point, and ``locodyn run`` printed the same table.
    (Five seconds give one 5 s block instead of the standard's 60; the text says so.)

    Plausibility: reference ride.md holds neither the EN 12299 comfort scale nor Sperling's
    scale. The scales quoted in the literature (EN 12299: N_MV < 1 very comfortable, 1–2
    comfortable, 2–4 medium, 4–5 uncomfortable, > 5 very uncomfortable; Sperling: 1 very good to
    4.5 not acceptable, 5 dangerous) put a coach at 55 m/s on track of the ORE B176 high level
    (the poor end of the ORE spectra) at a few units on either; the check is only that the
    values are finite and lie within the scales, 0.2 ≤ N_MV ≤ 6 and 1 ≤ W_z ≤ 5, not a
    comparison with a published result (there is none for this vehicle)."""
    path, run_output = run_file
    result = _cli("evaluate", str(path))
    assert result.exit_code == 0, result.output[-2000:]
    text = result.output
    assert "Ride comfort, floor_acceleration (5" in text and "s at 400 Hz)" in text
    # the weightings' warnings at 400 Hz (within ISO 8041-1, a few per cent off near 63 Hz) are
    # lines of the text, not Python warnings
    assert "note: sampling rate 400 Hz: the digital Wd filter deviates by" in text
    assert "N_MV" in text and "Wz y" in text and "Wz z" in text
    rows = {}
    for line in text.splitlines():
        words = line.split()
        if words and words[0] in run.floor_point.values.tolist() and len(words) == 10:
            rows[words[0]] = [float(v) for v in words[1:]]
    assert sorted(rows) == sorted(run.floor_point.values.tolist())
    for name, values in rows.items():
        comfort, lateral, vertical = values[6:]
        assert all(np.isfinite(values)), name
        assert 0.2 <= comfort <= 6.0, (name, comfort)
        assert 1.0 <= lateral <= 5.0 and 1.0 <= vertical <= 5.0, (name, lateral, vertical)
    assert "Ride comfort, floor_acceleration" in run_output
