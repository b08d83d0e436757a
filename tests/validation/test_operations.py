"""Operating cases of the longitudinal model against hand calculations and published figures.

- Service duty of the EU07 (reference/eu07.md, [ENW]): a 2000 t freight train at 70 km/h and a
  650 t passenger train at 125 km/h on level track, against the balancing speeds the model gives
  with Davis's (1926) resistance of loaded freight cars and of passenger cars.
- Braking distance of a constant retardation (disc pads, no running resistance) against the hand
  calculation of a first-order brake-cylinder rise after the brake pipe's delay.
- The energy balance on every path: braking (friction brake loss), coasting (running resistance),
  and the line supply (substation energy = line energy + ohmic supply loss).
"""

import math

import numpy as np
import pytest

import locodyn
from locodyn.mechanics.braking import application_time_constant
from locodyn.vehicle.trains import train_data

from energy_balance import BALANCE_TOLERANCE, balance_residual

G = 9.80665
KMH = 1 / 3.6
LBF_PER_SHORT_TON = 4.4482216152605 / 907.18474 * 1.0  # [N/kg] 1 lbf per short ton of mass
MPH = 0.44704  # [m/s]


def davis_1926(speed, vehicle_mass, axles, linear, air, area_m2):
    """Davis (1926) as printed in Hay, Railroad Engineering (1982), in its own US units:
    R/W = 1.3 + 29/w + b V + C A V²/(w n) [lbf/short ton], w [short ton per axle], V [mph], A [ft²].
    Returns the resistance per unit mass [N/kg]."""
    w = vehicle_mass / 907.18474 / axles
    v = speed / MPH
    area = area_m2 / 0.09290304
    return LBF_PER_SHORT_TON * (1.3 + 29.0 / w + linear * v + air * area * v * v / (w * axles))


# --- service duty -------------------------------------------------------------------------------

def duty_run(mass, kind, start_kmh):
    return locodyn.run({
        "duration": 600.0, "output_interval": 1.0, "start": {"speed": start_kmh * KMH},
        "train": {"mass": mass, "type": kind},
        "program": {"mode": "automatic", "current_limit": 480.0, "final_position": 43,
                    "field_weakening": 6},
    })


def asymptote(v):
    """Aitken's Δ² extrapolation of three equally spaced values of an exponential approach."""
    d1, d2 = v[1] - v[0], v[2] - v[1]
    return v[2] - d2 * d2 / (d2 - d1)


@pytest.fixture(scope="module")
def duty():
    return {"freight": duty_run(2.0e6, "freight-loaded", 70.0),
            "passenger": duty_run(6.5e5, "passenger", 120.0)}


@pytest.mark.parametrize("case, kind", [("freight", "freight-loaded"), ("passenger", "passenger")])
def test_the_rail_force_balances_inertia_and_davis_resistance(duty, eu07, case, kind):
    """Newton on the whole train at the end of the run: the wheels' rail forces = (locomotive +
    train) mass × acceleration + the locomotive's resistance (its Davis a, b, c) + the train's,
    Davis (1926) per vehicle recomputed here in his own units from the constants in
    data/trains.toml. Tolerance 1 %: the coupler's slow oscillation about its mean and the
    sampled acceleration (the resistance itself is exact to rounding)."""
    ds = duty[case]
    t = train_data(f"types.{kind}")
    v = float(ds.speed[-1])
    mass = 2.0e6 if case == "freight" else 6.5e5
    train = mass * davis_1926(v, t["vehicle_mass"], t["axles"], t["davis_linear"], t["davis_air"],
                              t["frontal_area"])
    loco_mass = eu07["body.mass"]
    loco = loco_mass * G * (eu07["running_resistance.a"] + eu07["running_resistance.b"] * v
                            + eu07["running_resistance.c"] * v * v)
    rail = float(ds.contact_force_longitudinal.isel(time=-1).sum())
    inertia = (loco_mass + mass) * float(ds.acceleration[-1])
    assert rail == pytest.approx(inertia + loco + train, rel=0.01)


def test_service_duty_balancing_speeds(duty):
    """What the model gives for the EU07's published service duty ([ENW]: 2000 t at 70 km/h and
    650 t at 125 km/h on level track), at the last controller position with the last field-
    weakening step, with Davis's (1926) resistance:

    - 2000 t of loaded freight cars (80 t, four axles): the balancing speed is about 81 km/h, above
      the published 70 km/h: the duty is met with a margin, as a service rating should be (it
      leaves acceleration on the level and holds speed on moderate grades).
    - 650 t of passenger cars (48 t coaches): about 108 km/h, short of 125 km/h. Davis's passenger
      constants are for heavy-weight US cars of the 1920s, whose air term (C = 0.00034 per ft² of a
      car in the train) is large for modern coaches; and the tractive effort at the top of the
      speed range depends on the field-weakening shunt resistances, which are not published and
      are assumed in data/vehicles/eu07.toml. The shortfall is that of those two assumptions.

    The balancing speed is extrapolated from the speed at 200, 400 and 600 s (Aitken's Δ² on the
    exponential approach); the bands say which side of the published figure the model lies and
    by how much, as documented in the README.
    """
    freight = asymptote(duty["freight"].speed.values[[200, 400, 600]]) / KMH
    passenger = asymptote(duty["passenger"].speed.values[[200, 400, 600]]) / KMH
    assert 70.0 < freight < 90.0
    assert 100.0 < passenger < 125.0


# --- braking distance of a constant retardation ----------------------------------------------

FAST = {"output_interval": 0.05}


@pytest.fixture(scope="module")
def disc_stop():
    """A 400 t train with disc pads (constant friction) and no running resistance anywhere,
    braked from 100 km/h by a full service application at 1 s; the locomotive's own brake off."""
    return locodyn.run({
        **FAST, "duration": 60.0, "start": {"speed": 100.0 * KMH},
        "overrides": {"running_resistance.a": 0.0, "running_resistance.b": 0.0,
                      "running_resistance.c": 0.0},
        "train": {"mass": 4.0e5, "type": "mixed", "running_resistance": {"a": 0.0, "b": 0.0, "c": 0.0},
                  "brake": {"material": "disc", "position": "P"}},
        "brake": {"locomotive": False},
        "program": {"mode": "table", "positions": [[0.0, 0]], "brake": [[1.0, 1.0]]},
    })


def test_braking_distance_against_the_hand_calculation(disc_stop, eu07):
    """Hand calculation: the pipe's drop reaches the train's brake (one group, at its middle) after
    t_d = x / c_service; the cylinder then rises as 1 − exp(−t/τ), τ = t_a / ln 20 (95 % in the
    application time t_a of the P position, UIC 540), so the retardation a(t) = a (1 − e^{−t/τ})
    with a = F / M, F = (force ratio) m g μ_pad r_f/r (pads' friction radius ratio), M the
    translating mass plus the locomotive's wheelsets and rotors (J_w + i² J_r) / r². Integrating
    twice, the train stops after

        s = v0 (t_0 + t_d + τ) + v0² / (2 a) − a τ² / 2

    (the e^{−t_s/τ} terms, ~1e-10 here, neglected). Tolerance 1 %: what the hand calculation
    leaves out — the couplers' oscillation while the brake builds, the gears' efficiency on the
    rotors' share (≈ 2 % of M, efficiency 0.98: 0.04 %), the static-friction fade below 0.02 m/s.
    """
    ds = disc_stop
    t = train_data("types.mixed")
    pipe = train_data("brake_pipe")
    position = train_data("brake_positions.P")
    mass = 4.0e5
    length = mass / t["vehicle_mass"] * t["vehicle_length"]
    loco_length = eu07["body.length"]
    delay = (loco_length + 0.5 * length) / pipe["service_speed"]
    tau = position["application_time"] / math.log(20.0)
    assert tau == pytest.approx(application_time_constant(position["application_time"]))
    force = t["brake_force_ratio"] * mass * G * 0.35 * 0.6  # scenario defaults: μ_pad, r_f/r
    radii = eu07.per_instance("wheelset.radius")
    ratio = [w / p for w, p in zip(eu07.per_instance("drive.gear_teeth_wheel"),
                                   eu07.per_instance("drive.gear_teeth_pinion"))]
    rotating = sum((jw + i * i * jr) / r ** 2 for jw, i, jr, r in zip(
        eu07.per_instance("wheelset.inertia"), ratio, eu07.per_instance("drive.rotor_inertia"), radii))
    a = force / (eu07["body.mass"] + mass + rotating)
    v0 = 100.0 * KMH
    expected = v0 * (1.0 + delay + tau) + v0 * v0 / (2 * a) - a * tau * tau / 2
    stop = int(np.argmax(ds.speed.values < 1e-3))
    assert stop > 0
    assert float(ds.distance[stop]) == pytest.approx(expected, rel=0.01)


def test_braking_energy_is_the_kinetic_energy_lost(disc_stop, energy_sinks):
    """Without resistance and on the level, the brakes take what the train's motion had:
    brake loss = initial kinetic energy − final, less the small contact, gear and coupler losses
    (which the balance carries separately), to the accumulators' tolerance."""
    ds = disc_stop
    lost = float(ds.kinetic_energy[0] - ds.kinetic_energy[-1])
    others = sum(float(ds[n][-1]) for n in ("slip_loss", "gear_loss", "coupler_damping_loss"))
    assert float(ds.brake_loss[-1]) == pytest.approx(lost - others, rel=BALANCE_TOLERANCE)
    assert float(ds.brake_loss[-1]) > 0.99 * lost
    assert balance_residual(ds, energy_sinks) < BALANCE_TOLERANCE


# --- energy balance on every path -------------------------------------------------------------

@pytest.fixture(scope="module")
def emergency():
    return locodyn.run({**_builtin("eu07-emergency-wet"), **FAST, "duration": 45.0})


def _builtin(name):
    import tomllib
    from importlib import resources

    return tomllib.loads((resources.files("locodyn") / "data" / "scenarios" / f"{name}.toml").read_text())


def test_emergency_brake_on_wet_rail_stops_and_closes_the_balance(emergency, energy_sinks):
    """The built-in emergency brake: the train stops, and the brake loss plus running-resistance
    work and the contacts' slip loss (the sliding wheels) account for the kinetic energy lost."""
    ds = emergency
    assert float(ds.speed[-1]) < 0.05
    lost = float(ds.kinetic_energy[0] - ds.kinetic_energy[-1])
    assert float(ds.brake_loss[-1] + ds.running_resistance_work[-1] + ds.slip_loss[-1]) == pytest.approx(
        lost, rel=1e-3)
    assert balance_residual(ds, energy_sinks) < BALANCE_TOLERANCE


def test_the_locomotive_wheels_slide_on_the_wet_rail(emergency):
    """Under the emergency application the locomotive's blocks, whose friction rises as the speed
    falls (Karwatzki), ask for more than the wet rail's adhesion: its wheelsets slide (macro-slip
    of the transient creep contacts) before the train stops."""
    assert bool(emergency.macro_slip.any())


def test_wheel_slide_protection_shortens_the_slide(emergency, energy_sinks):
    """With the optional wheel-slide protection the cylinder of a sliding wheelset is vented above
    15 % slip and refilled below 5 %: the contacts spend less time in macro-slip, the balance
    still closes."""
    protected = locodyn.run({**_builtin("eu07-emergency-wet"), **FAST, "duration": 45.0,
                             "brake": {"slide_protection": True}})
    sliding = float(emergency.macro_slip.mean())
    assert float(protected.macro_slip.mean()) < 0.5 * sliding
    assert balance_residual(protected, energy_sinks) < BALANCE_TOLERANCE


def test_coasting_decelerates_by_the_resistance_and_closes(energy_sinks):
    """Coasting from 80 km/h with the controller at 0: the train slows, and the running-resistance
    work with the contacts', gears' and couplers' small losses accounts for the kinetic energy
    lost, to the accumulators' tolerance."""
    v0 = 80.0 * KMH
    ds = locodyn.run({**FAST, "duration": 30.0, "start": {"speed": v0}, "train": {"mass": 4.0e5},
                      "program": {"mode": "table", "positions": [[0.0, 0]]}})
    assert balance_residual(ds, energy_sinks) < BALANCE_TOLERANCE
    drop = float(ds.speed[0] - ds.speed[-1])
    assert drop > 0
    lost = float(ds.kinetic_energy[0] - ds.kinetic_energy[-1])
    taken = sum(float(ds[n][-1]) for n in ("running_resistance_work", "slip_loss", "gear_loss",
                                           "coupler_damping_loss", "stored_energy"))
    assert taken == pytest.approx(lost, rel=BALANCE_TOLERANCE)


# --- the line supply ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def supplied():
    """A short automatic start with two substations 10 km apart, the train 3 km past the first."""
    return locodyn.run({
        **FAST, "duration": 40.0, "train": {"mass": 4.0e5},
        "line": {"supply": {"substations": [-3000.0, 7000.0]}},
        "program": {"mode": "automatic", "current_limit": 480.0, "final_position": 30},
    })


def test_pantograph_voltage_by_ohms_law(supplied):
    """U = U0 − I R(x), R(x) = (R_i + r'(x − a)) ‖ (R_i + r'(b − x)): two feeds in parallel
    (Ohm's and Kirchhoff's laws) with the defaults of data/trains.toml, at every sample, the
    pantograph 8 m behind the front, once the controller has left position 0 (before, the
    circuit is not connected and shows no voltage). Tolerance 1e-9 relative: the relation is algebraic."""
    ds = supplied
    s = train_data("supply")
    x = ds.distance.values - s["pantograph_offset"]
    r1 = s["internal_resistance"] + s["resistance_per_metre"] * (x + 3000.0)
    r2 = s["internal_resistance"] + s["resistance_per_metre"] * (7000.0 - x)
    expected = s["voltage"] - ds.line_current.values * r1 * r2 / (r1 + r2)
    assert float(ds.line_current.max()) > 500.0
    closed = ds.controller_position.values > 0
    assert closed.sum() > 0.9 * closed.size
    np.testing.assert_allclose(ds.line_voltage.values[closed], expected[closed], rtol=1e-9)


def test_supply_balance(supplied, energy_sinks):
    """Substation energy = line energy at the pantograph + the supply's ohmic loss, and the line
    energy closes against every sink, to the accumulators' tolerance."""
    ds = supplied
    assert float(ds.substation_energy[-1]) == pytest.approx(
        float(ds.line_energy[-1] + ds.supply_loss[-1]), rel=BALANCE_TOLERANCE)
    assert float(ds.supply_loss[-1]) > 0
    assert balance_residual(ds, energy_sinks) < BALANCE_TOLERANCE


# --- a route with a driver ---------------------------------------------------------------------

@pytest.fixture(scope="module")
def passenger_route():
    return locodyn.run({**_builtin("eu07-passenger-125"), "output_interval": 0.5})


def test_the_driver_keeps_the_limits_stops_and_ends_at_the_route_end(passenger_route):
    """The built-in passenger run: never more than the driver's brake band (3 km/h) plus the
    braking reaction above the limit at the front; a standstill of the dwell (60 s) at the
    timetable stop at 31 km (within 50 m: the driver's final braking is by its braking curve, not
    a stopping marker); the run ends stopping within 50 m before the route's end."""
    ds = passenger_route
    assert ds.attrs["complete"] == 1
    over = (ds.speed - ds.speed_limit).values.max()
    assert over < 5.0 * KMH
    standing = (np.abs(ds.speed.values) < 0.05) & (np.abs(ds.route_position.values - 31000.0) < 50.0)
    assert standing.sum() * 0.5 >= 59.0
    end = float(ds.route_position[-1])
    # the run ends between samples once the speed is below 0.05 m/s; the last sample is at most one
    # output interval (0.5 s) of the final braking (< 0.5 m/s²) before it
    assert 59950.0 < end and float(ds.speed[-1]) < 0.05 + 0.5 * 0.5


def test_route_run_energy_balance_and_figures(passenger_route, energy_sinks):
    """Over the whole route with substations: substation energy = line energy + supply loss; the
    line energy closes against every sink (the brake loss, the curve resistance's work); the
    summary gives run time, energy per km and in-train forces."""
    from locodyn.summary import summarize

    ds = passenger_route
    assert float(ds.substation_energy[-1]) == pytest.approx(
        float(ds.line_energy[-1] + ds.supply_loss[-1]), rel=BALANCE_TOLERANCE)
    assert balance_residual(ds, energy_sinks) < BALANCE_TOLERANCE
    assert float(ds.brake_loss[-1]) > 0 and float(ds.curve_resistance_work[-1]) > 0
    s = summarize(ds)
    assert s["line_energy_per_km"] == pytest.approx(s["line_energy"] / (s["final_distance"] / 1e3))
    assert s["peak_in_train_tension"] > 0 > s["peak_in_train_compression"]
    assert 1500.0 < s["minimum_pantograph_voltage"] < 3300.0


def test_the_route_figure_draws_the_run_against_the_chainage(passenger_route):
    """`locodyn plot` of a route run adds the route figure: its curves are the variables in the
    figure's units against the chainage in km (speed and limit in km/h, grade in ‰)."""
    import matplotlib.pyplot as plt

    from locodyn.plots import figures_for

    ds = passenger_route
    figure = figures_for(ds)["route"](ds)
    speed, limit = figure.axes[0].lines[:2]
    np.testing.assert_allclose(speed.get_xdata(), ds.route_position.values / 1e3)
    np.testing.assert_allclose(speed.get_ydata(), ds.speed.values * 3.6)
    np.testing.assert_allclose(limit.get_ydata(), ds.speed_limit.values * 3.6)
    np.testing.assert_allclose(figure.axes[1].lines[0].get_ydata(), ds.route_grade.values * 1e3)
    plt.close(figure)
