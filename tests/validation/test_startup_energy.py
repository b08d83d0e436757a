"""Energy balance of the default start-up (eu07-startup): conservation of energy.

Energy taken from the line = kinetic energy of all masses and rotors + ohmic losses (rheostat,
windings, shunts) + motor conversion loss + gear loss + slip loss + running-resistance work +
coupler damping + potential and stored (magnetic, coupler) energy. Each loss is an accumulated
integral in the results; the balance closes only if every power flow of the model is consistent
with every other. Required closure 0.5 % of the line energy; the figure reached is in the
assertion message (about 3e-6 at the default tolerances).

The kinetic energy, the line energy and the running-resistance work are also recomputed here from
the sampled speeds, voltage and current and the Davis formula, so the balance does not rest on the
model's own bookkeeping alone.
"""

import numpy as np
import pytest
from scipy.integrate import trapezoid

STANDARD_GRAVITY = 9.80665
CREEP_SPEED = 0.02  # [m/s] vehicle/build.py


def test_energy_balance_closes_within_half_a_percent(startup_results, energy_sinks, record_property):
    """At every output time, |line − Σ sinks| ≤ 0.5 % of the final line energy."""
    ds = startup_results
    line = ds.line_energy.values
    sinks = sum(ds[name].values for name in energy_sinks)
    residual = np.abs(line - sinks).max() / line[-1]
    record_property("energy_balance_residual", float(residual))
    assert line[-1] > 1e8  # [J] the 100 s start-up takes ~200 MJ
    assert residual < 5e-3, f"energy balance residual {residual:.2e} of the line energy"


def test_energy_balance_of_the_wet_heavy_start(heavy_wet_results, energy_sinks, record_property):
    """The same balance through repeated macro-slip and re-adhesion on a 2 ‰ grade (eu07-heavy-wet):
    slip loss and potential energy are then large terms (about 2 % and 4 % of the line energy)."""
    ds = heavy_wet_results
    line = ds.line_energy.values
    residual = np.abs(line - sum(ds[name].values for name in energy_sinks)).max() / line[-1]
    record_property("wet_energy_balance_residual", float(residual))
    assert ds.slip_loss.values[-1] > 0.01 * line[-1]
    assert ds.potential_energy.values[-1] > 0.01 * line[-1]
    assert residual < 5e-3, f"energy balance residual {residual:.2e} of the line energy"


def test_potential_energy_by_hand(heavy_wet_results, eu07, builtin_scenario):
    """m g sin(atan(grade)) × distance for locomotive and train (2 ‰; the train's distance is
    the locomotive's less the coupler extension, < 0.1 m against ~65 m, hence rel 2e-3)."""
    ds = heavy_wet_results
    data = builtin_scenario("eu07-heavy-wet")
    grade = data["train"]["grade"] / 1000.0
    mass = eu07["body.mass"] + data["train"]["mass"]
    expected = mass * STANDARD_GRAVITY * grade / np.sqrt(1 + grade**2) * ds.distance.values[-1]
    assert ds.potential_energy.values[-1] == pytest.approx(expected, rel=2e-3)


def test_every_loss_is_non_negative_and_nondecreasing(startup_results, energy_sinks):
    """Losses are dissipation: never negative, never decreasing — to within 5 J, which is a few
    times the accumulators' absolute tolerance (100 × rtol × 1e4 J = 1 J at rtol 1e-6) plus, for
    the slip loss F·w, the contact's reversible elastic energy (≈ ½F²/k ≈ 1 J per contact)."""
    ds = startup_results
    for name in energy_sinks:
        if name in ("kinetic_energy", "potential_energy", "stored_energy"):
            continue
        values = ds[name].values
        assert values.min() >= -5.0, name
        assert np.diff(values).min() >= -5.0, name


def test_kinetic_energy_by_hand(startup_results, eu07, builtin_scenario):
    """½ (m_loco v² + m_train v_train²) + ½ Σ (J_w + i² J_m) ω² with the EU07 set and the 400 t
    train of the scenario; exact formula on the same samples, rel 1e-12."""
    ds = startup_results
    train_mass = builtin_scenario("eu07-startup")["train"]["mass"]
    inertia = eu07["wheelset.inertia"] + (79.0 / 18.0) ** 2 * eu07["drive.rotor_inertia"]
    expected = (0.5 * eu07["body.mass"] * ds.speed.values ** 2
                + 0.5 * train_mass * ds.train_speed.values ** 2
                + 0.5 * inertia * (ds.wheelset_angular_speed.values ** 2).sum(axis=1))
    assert ds.kinetic_energy.values == pytest.approx(expected, rel=1e-12, abs=1e-6)


def test_line_energy_is_the_integral_of_line_power(startup_results):
    """∫ U I_line dt by the trapezoidal rule on the 10 ms samples. Each of the ~50 notches
    steps the current by up to ~100 A within a sample, an error ≤ U ΔI Δt/2 ≈ 1.5 kJ each, so
    ~1e-4 of the 210 MJ; the rule is otherwise second order. Asserted: rel 2e-4."""
    ds = startup_results
    integral = trapezoid(ds.line_voltage.values * ds.line_current.values, ds.time.values)
    assert ds.line_energy.values[-1] == pytest.approx(integral, rel=2e-4)


def test_running_resistance_work_by_hand(startup_results, eu07, builtin_scenario):
    """∫ (R_loco(v) v + R_train(v_t) v_t) dt with the Davis coefficients of the vehicle and the
    scenario's train (default 0.002, 0, 5.2e-6): smooth integrand, trapezoid error ~1e-7."""
    ds = startup_results
    train = builtin_scenario("eu07-startup")["train"]
    resistance = train.get("running_resistance", {})
    a, b, c = (resistance.get(k, d) for k, d in (("a", 0.002), ("b", 0.0), ("c", 5.2e-6)))

    def davis(mass, speed, ca, cb, cc):
        return mass * STANDARD_GRAVITY * (ca + cb * np.abs(speed) + cc * speed ** 2) * np.tanh(speed / CREEP_SPEED)

    v, vt = ds.speed.values, ds.train_speed.values
    power = (davis(eu07["body.mass"], v, eu07["running_resistance.a"], eu07["running_resistance.b"],
                   eu07["running_resistance.c"]) * v
             + davis(train["mass"], vt, a, b, c) * vt)
    assert ds.running_resistance_work.values[-1] == pytest.approx(trapezoid(power, ds.time.values), rel=1e-5)
