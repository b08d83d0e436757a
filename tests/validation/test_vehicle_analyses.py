"""Vehicle analyses of the multibody model against independent references.

- Klingel's kinematic oscillation of a free wheelset (reference vehicle.md §4): λ = 2π √(r0 e/γ);
- Manchester benchmark vehicle 1 (Iwnicki 1998, reference vehicle.md §1): carbody bounce and
  pitch against a hand calculation from its masses and springs; static wheel loads;
- the force balance of quasi-static curving in the track plane (Newton's second law for the
  whole vehicle: ΣΣY = M a_q, a_q = V²/R cos φ − g sin φ, reference vehicle.md §4);
- the analyses' commands and a multibody run's safety summary end to end (in this file, so the
  two vehicles' systems are compiled once for all of them).
"""

from pathlib import Path

import numpy as np
import pytest

from locodyn.analysis.curving import curving, format_curving, steady_outputs
from locodyn.analysis.linear import jacobian_step_study, prepare
from locodyn.analysis.modes import eigen_sweep
from locodyn.constants import STANDARD_GRAVITY

DATA = Path(__file__).parents[1] / "data"

# Manchester benchmark vehicle 1 (reference vehicle.md §1)
CARBODY_MASS, CARBODY_PITCH_INERTIA = 32000.0, 1.97e6
BOGIE_MASS, BOGIE_PITCH_INERTIA, WHEELSET_MASS = 2615.0, 1476.0, 1813.0
SECONDARY_VERTICAL, PRIMARY_VERTICAL = 430e3, 1220e3  # [N/m] per bogie side, per axle box
BOGIE_SEMI_SPACING = 9.5  # [m]


@pytest.fixture(scope="module")
def free_wheelset():
    return prepare(DATA / "free-wheelset-straight.toml")


@pytest.fixture(scope="module")
def manchester():
    return prepare(DATA / "manchester-straight.toml")


def klingel_wavelength(linearisation):
    """λ [m] from the wheelset's contact table at the centred position: γ the slope of
    Δr/2 (central difference over ±0.1 mm, where Δr is smooth: the slope changes by < 0.2 %
    between ±1 µm and ±0.5 mm), e half the lateral distance of the contact points, r0 their mean
    rolling radius."""
    table = next(i for i in linearisation.system.instances if i.kind.name == "wheelset_contact").extra
    h = 1e-4
    conicity = float(np.diff(table.rolling_radius_difference(np.array([-h, h])))[0] / (4 * h))
    lateral = table.primary("lateral_position", np.array([0.0]))[0]
    radius = float(table.primary("rolling_radius", np.array([0.0]))[0].mean())
    semi_spacing = float(lateral[0] - lateral[1]) / 2
    return 2 * np.pi * np.sqrt(radius * semi_spacing / conicity)


def test_free_wheelset_kinematic_mode_tends_to_klingel_and_is_unstable(free_wheelset):
    """Klingel's relation is the pure-rolling limit (creep forces infinitely stiff against the
    inertia). The model's departure from it: the inertia against the creep damping, of order
    m ω V/(2 f22) ≈ 1813 · 0.8 · 5 / (2 · 7e6) ≈ 5e-4 at 5 m/s, the finite-difference conicity
    (< 0.2 %), and what Klingel's formula leaves out of the geometry (the wheelset's roll and
    the contact angle, tan δ ≈ 0.05 at 1:20, on the rolling radii and the contact positions),
    below 1 %; 2 % bounds the sum. The free wheelset has no yaw restraint: the kinematic mode
    is unstable at every speed (Wickens; reference vehicle.md §4), so its damping ratio must be
    negative."""
    wavelength = klingel_wavelength(free_wheelset)
    ds = eigen_sweep(free_wheelset, [2.0, 5.0, 20.0])
    kinematic = ds.mode_name_at_speed == "wheelset_1 kinematic (hunting)"
    for s, speed in enumerate(ds.speed.values):
        modes = np.flatnonzero(kinematic.values[s])
        assert modes.size >= 1
        m = modes[np.argmin(ds.frequency.values[s, modes])]
        if speed <= 5.0:
            assert ds.frequency.values[s, m] == pytest.approx(speed / wavelength, rel=0.02)
        assert ds.damping_ratio.values[s, m] < 0.0


def _two_mass_frequencies(mass_matrix, stiffness_matrix):
    values = np.linalg.eigvals(np.linalg.solve(mass_matrix, stiffness_matrix))
    return np.sort(np.sqrt(values.real)) / (2 * np.pi)


def test_manchester_carbody_bounce_and_pitch_against_hand_calculation(manchester):
    """Hand calculation: the carbody on the secondary springs over the bogie frames (with their
    wheelsets' share taken as rigid on the rails, their Hertz contacts being ~1000× stiffer),
    the frames on the primary springs: a two-mass system per motion, undamped.

    - bounce: carbody M on 4 k_s over both frames 2 m_b on 8 k_p;
    - pitch: carbody I_θ with 4 k_s at ±9.5 m over the frames bouncing in antiphase.

    The model's mode is damped: its undamped natural frequency is |λ|/2π. What the hand
    calculation leaves out — the dampers' non-proportional coupling with the frames, the bogie
    frames' pitch, the contact stiffness in series — shifts it by ~1 %: 2 % tolerance."""
    ks, kp = SECONDARY_VERTICAL, PRIMARY_VERTICAL
    mass = np.diag([CARBODY_MASS, 2 * BOGIE_MASS])
    stiffness = np.array([[4 * ks, -4 * ks], [-4 * ks, 4 * ks + 8 * kp]])
    bounce = _two_mass_frequencies(mass, stiffness)[0]
    # pitch θ and antiphase frame bounce z (frames at ±a move by ±z)
    a = BOGIE_SEMI_SPACING
    mass = np.diag([CARBODY_PITCH_INERTIA, 2 * BOGIE_MASS])
    stiffness = np.array([[4 * ks * a * a, -4 * ks * a], [-4 * ks * a, 4 * ks + 8 * kp]])
    pitch = _two_mass_frequencies(mass, stiffness)[0]
    ds = eigen_sweep(manchester, [30.0])
    undamped = np.hypot(ds.eigenvalue_real, ds.eigenvalue_imag).isel(speed=0) / (2 * np.pi)
    names = ds.mode_name_at_speed.isel(speed=0).values
    assert float(undamped[names == "carbody bounce"].min()) == pytest.approx(bounce, rel=0.02)
    assert float(undamped[names == "carbody pitch"].min()) == pytest.approx(pitch, rel=0.02)


def test_manchester_static_wheel_loads_are_the_weight_share(manchester):
    """Rolling steadily (5 m/s) on straight track each of the 8 wheels carries an eighth of the weight (the
    vehicle is symmetric): Q = M g / 8, to the solver's residual (tolerance 1e-3 of the scaled
    rates) and the contact's vertical force definition: 0.1 %."""
    point = steady_outputs(manchester, 5.0)
    total = sum(i.parameters["mass"] for i in manchester.system.instances if i.kind.name == "rigid_body")
    loads = point["wheel_vertical_force"].values
    assert loads == pytest.approx(np.full(loads.shape, total * STANDARD_GRAVITY / 8), rel=1e-3)


def test_manchester_eigenvalues_converge_with_the_difference_step(manchester):
    """Step-size study of the Jacobian: central differences at relative steps 1e-3 … 1e-7 of
    each state's typical scale against the compiled Jacobian. Every oscillatory eigenvalue
    up to 30 Hz agrees within 1 % at every step: the truncation error (∝ h²) and the rounding
    error (∝ ε/h) stay small over four decades, so the eigenvalues do not hang on the step.
    (The largest deviation, ~0.3–0.6 %, is of the nearly coincident carbody yaw / upper sway
    pair near 2 Hz, whose eigenvalues are the most sensitive to any perturbation of A.)"""
    steps, deviation = jacobian_step_study(manchester, 30.0, steps=(1e-3, 1e-5, 1e-7))
    assert np.all(deviation < 0.01)


def test_manchester_curving_force_balance():
    """55 m/s, R = 1200 m, 150 mm cant (the issue's case): ΣΣY against M a_q. In the steady
    curve the track-plane lateral forces on the vehicle are the wheels' Y and the inertia;
    what is left out is the lateral component of the held-speed force along the curved path
    (the frame's yaw, < 1e-3 rad) and the creep forces' tilt with the contact angles: 1 %."""
    ds = curving(DATA / "manchester-straight.toml", [1200.0], [55.0], [0.15])
    point = ds.isel(radius=0, speed=0, cant=0)
    assert float(point.lateral_force_sum) == pytest.approx(float(point.lateral_force_balance), rel=0.01)
    assert float(point.cant_deficiency) == pytest.approx(1.5 * 55.0**2 / (9.80665 * 1200.0) - 0.15, rel=1e-6)


def test_the_curving_steady_state_is_stationary():
    """A steady state stays where it is: from the curving grid's state (R = 1200 m, 150 mm
    cant, 55 m/s) a time-domain run of 1 s in the same curve, speed held, starts with the
    grid's wheel forces and keeps them: Y within 1 % of the largest |Y|, Q within 0.1 %.
    The solve leaves accelerations of 1e-3 of their scales (1e-3 m/s² laterally), which move
    a 40 t vehicle by far less than the 1 % in a second; a state with its bodies still
    swaying at a few cm/s (what a settling run leaves) moves Y by kN in that time."""
    from locodyn.analysis.curving import CurveStates
    from locodyn.scenario import load_scenario
    from locodyn.simulation import integrate_simulation

    grid = curving(DATA / "manchester-straight.toml", [1200.0], [55.0], [0.15]).isel(radius=0, speed=0, cant=0)
    parsed, _ = load_scenario(DATA / "manchester-straight.toml")
    states = CurveStates(parsed)
    y = states.steady(1200.0, 0.15, 55.0)
    simulation = states.lay(1200.0, 0.15).simulation
    simulation.initial = y
    run = integrate_simulation(simulation)
    assert run.attrs["complete"] and float(run.time[-1]) == pytest.approx(1.0)
    Y = run.wheel_lateral_force.transpose("time", "wheelset", "side").values
    Q = run.wheel_vertical_force.transpose("time", "wheelset", "side").values
    largest = np.abs(grid.wheel_lateral_force.values).max()
    assert largest > 5e3  # [N] the case loads the wheels laterally
    np.testing.assert_allclose(Y[0], grid.wheel_lateral_force.values, atol=1e-6 * largest)
    np.testing.assert_allclose(Y, np.broadcast_to(Y[0], Y.shape), atol=1e-2 * largest)
    np.testing.assert_allclose(Q, np.broadcast_to(Q[0], Q.shape), rtol=1e-3)


def test_a_curving_point_without_a_steady_state_is_reported_and_the_grid_goes_on(tmp_path):
    """R = 150 m with 150 mm cant at 55 m/s asks for 19 m/s² of lateral acceleration from the
    wheels: no vehicle stays on the rails there (the flange climbs), so no steady state exists.
    `locodyn curving` solves the other radius, writes both (the point NaN, the reason in the
    attributes), says so and exits with status 3 (the safe envelope left, as `locodyn run`)."""
    import xarray as xr
    from typer.testing import CliRunner

    from locodyn.cli import app

    out, figure = tmp_path / "curving.nc", tmp_path / "curving.png"
    result = CliRunner().invoke(app, ["curving", str(DATA / "manchester-straight.toml"), "--radius", "150,1200",
                                      "--speed", "55", "--cant", "0.15", "--out", str(out),
                                      "--figure", str(figure)])
    assert result.exit_code == 3, result.output
    assert "no steady state at 1 of 2 points" in result.output
    assert figure.stat().st_size > 0
    with xr.open_dataset(out) as ds:
        assert ds.steady_state_found.values[:, 0, 0].tolist() == [0, 1]
        assert np.isnan(ds.wheel_lateral_force.values[0]).all()
        assert np.isfinite(ds.wheel_lateral_force.values[1]).all()
        assert "R = 150 m, h = 150 mm, V = 55 m/s" in ds.attrs["no_steady_state"]
        assert ds.attrs["safe_envelope"] == "left"
        assert "no steady state" in format_curving(ds)


def test_manchester_hunts_subcritically_below_its_linear_critical_speed(manchester):
    """Linear against nonlinear critical speed (subcritical hunting). Linearised, the vehicle is
    stable at 70 m/s (every damping ratio > 0; its linear critical speed, the bogie kinematic
    mode's zero crossing, is near 90 m/s). From every wheelset displaced 6 mm, the time-domain
    model at 70 m/s keeps a limit cycle: the flange contact's steep restoring force sustains a
    large cycle that small perturbations do not start. At 55 m/s the same disturbance dies out.
    So the nonlinear critical speed lies between 55 and 70 m/s, below the linear one; the
    search (70 m/s, then down by 15 m/s, then bisection to 4 m/s) must find it there, every
    run above it hunting and every run below it quiet.

    Thresholds: the bogie kinematic mode at 70 m/s has ζ ≈ 0.06 at ≈ 5 Hz, so a linear
    response decays by e^(−2π·5·0.06·2 s) ≈ 0.02 between the disturbance and the last second
    of a 3 s run: an amplitude still above 4 mm there (2/3 of the disturbance) is no decaying
    transient. At 55 m/s the decay is faster still: below 1 mm."""
    from locodyn.analysis.critical_speed import nonlinear_critical_speed, smallest_damping

    zeta, _ = smallest_damping(manchester, 70.0)
    assert zeta > 0.0
    ds = nonlinear_critical_speed(DATA / "manchester-straight.toml", 70.0, 55.0, step=15.0,
                                  duration=3.0, tolerance=4.0)
    amplitude = dict(zip(ds.run_speed.values.tolist(), ds.lateral_amplitude.values))
    assert ds.run_complete.values.all()
    assert amplitude[70.0] > 0.004 and amplitude[55.0] < 0.001
    critical = float(ds.critical_speed)
    assert 55.0 < critical < 70.0
    hunting = ds.lateral_amplitude.values > ds.attrs["hunting_amplitude"]
    speeds = ds.run_speed.values
    assert (hunting == (speeds > critical)).all()
    low, high = speeds[~hunting].max(), speeds[hunting].min()
    assert high - low <= 4.0 and critical == pytest.approx(0.5 * (low + high))


def test_eigen_and_critical_speed_commands_write_what_they_say(tmp_path):
    """`locodyn eigen` with --out and --figure: the modes over (speed, mode) with units, the
    root locus as a PNG; `locodyn critical-speed` prints the linear critical speed it writes,
    Manchester vehicle 1's bogie kinematic mode crossing zero near 90 m/s (the README's
    figure, refined to 0.1 m/s; the bracket 80…100 m/s given here holds it)."""
    import xarray as xr
    from typer.testing import CliRunner

    from locodyn.cli import app

    scenario = str(DATA / "manchester-straight.toml")
    modes, locus, linear = tmp_path / "modes.nc", tmp_path / "locus.png", tmp_path / "linear.nc"
    runner = CliRunner()
    result = runner.invoke(app, ["eigen", scenario, "--speeds", "30:90:30", "--out", str(modes),
                                 "--figure", str(locus)])
    assert result.exit_code == 0, result.output
    assert locus.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with xr.open_dataset(modes) as ds:
        assert ds.frequency.dims == ("speed", "mode") and ds.frequency.attrs["units"] == "Hz"
        assert ds.speed.values.tolist() == [30.0, 60.0, 90.0]
        assert np.isfinite(ds.damping_ratio.values).any()
    result = runner.invoke(app, ["critical-speed", scenario, "--speeds", "80:100:10", "--out", str(linear)])
    assert result.exit_code == 0, result.output
    with xr.open_dataset(linear) as ds:
        critical = float(ds.critical_speed)
    assert 85.0 < critical < 95.0
    assert f"linear critical speed: {critical:.2f} m/s" in result.output


def test_eigen_command_prints_named_modes_as_json():
    """The free wheelset at 5 m/s (tests/data): its kinematic mode is in the JSON, with units."""
    import json

    from typer.testing import CliRunner

    from locodyn.cli import app

    result = CliRunner().invoke(app, ["eigen", str(DATA / "free-wheelset-straight.toml"), "--speeds", "5", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["units"] == {"speed": "m/s", "frequency": "Hz", "damping_ratio": "1"}
    assert any(row["name"] == "wheelset_1 kinematic (hunting)" for row in data["modes"])


def test_multibody_run_gets_a_safety_summary_and_says_what_ride_needs():
    """A short run of Manchester vehicle 1 at 30 m/s on ideal straight track: the evaluation
    takes the run's friction from its scenario (dry rail, μ0 of the Polach set) and Q0 as the
    weight share; its floor accelerations, sampled at 100 Hz, are too coarse for the ride
    weightings, and the ride part says so and what output interval would do; without
    floor_acceleration it says what is missing."""
    import locodyn
    from locodyn.analysis.running import running_evaluation, static_wheel_load
    from locodyn.constants import STANDARD_GRAVITY

    scenario = DATA / "manchester-straight.toml"
    ds = locodyn.run(scenario)
    evaluation = running_evaluation(ds)
    parsed, _ = locodyn.load_scenario(scenario)
    assert evaluation["safety"].attrs["friction"] == parsed.rail.polach_parameters()["static_friction"]
    total = parsed.vehicle_description().total_mass()
    assert static_wheel_load(ds) == pytest.approx(total * STANDARD_GRAVITY / 8, rel=1e-12)
    assert evaluation["ride"] is None
    assert "sampling rate 100 Hz is too low" in evaluation["ride_note"]
    assert "an output interval of at most 2.5 ms" in evaluation["ride_note"]
    without = running_evaluation(ds.drop_vars(["floor_acceleration", "floor_point_position"]))
    assert "no floor_acceleration" in without["ride_note"] and "floor_points" in without["ride_note"]
    assert set(evaluation["safety"]["track_shift_force_pass"].values) == {1}
