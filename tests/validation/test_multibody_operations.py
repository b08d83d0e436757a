"""Operating cases of the 3-D multibody locomotive: a driver over a route, the brakes, a train in
groups and the line supply, against the longitudinal model and the laws it was validated by.

The scenario (tests/data/eu07-3d-route.toml): the 3-D EU07 with a 400 t passenger train in four
groups over 450 m of straight line 5 ‰ uphill, 50 km/h then 30 km/h from 250 m, fed by one
substation at chainage 0. References: the longitudinal model on the same route (validated in
test_operations.py against hand calculations and published figures), Ohm's law for the line, the
energy balance. Both runs are shared by the tests of this module (one 3-D system compiles once).
"""

from pathlib import Path

import numpy as np
import pytest

import locodyn
from locodyn.tomlfile import read_toml
from locodyn.vehicle.trains import train_data

from energy_balance import BALANCE_TOLERANCE, balance_residual

SCENARIO = Path(__file__).parents[1] / "data" / "eu07-3d-route.toml"
KMH = 1 / 3.6


@pytest.fixture(scope="module")
def runs():
    data = read_toml(SCENARIO, "scenario", ValueError)
    three_d = locodyn.run(data)
    flat = locodyn.run(data | {"model": "longitudinal", "vehicle": "eu07"})
    return three_d, flat


def test_the_driver_keeps_the_limits_and_stops_at_the_route_end(runs):
    """The driver brakes for the 30 km/h restriction (the whole train under it at 250 m), powers
    and coasts under it, and stops at the end: never above a limit at the front by more than the
    brake band (3 km/h) plus the braking reaction, and the front within 50 m before the end (the
    driver's final braking is by its braking curve)."""
    ds, _ = runs
    assert ds.attrs["complete"] == 1
    assert float((ds.speed - ds.speed_limit).max()) < 5.0 * KMH
    actions = set(np.unique(ds.driver_action.values).astype(int))
    assert {0, 1, 2} <= actions  # coast, power, brake
    assert float(ds.brake_loss[-1]) > 0.0
    end = float(ds.route_position[-1])
    # the run ends between samples once the speed is below 0.05 m/s; the last sample is at most one
    # output interval of the final braking before it
    interval = float(ds.time[1] - ds.time[0])
    deceleration = float(-np.diff(ds.speed.values[-20:]).min()) / interval
    assert 400.0 < end <= 450.0 and float(ds.speed[-1]) < 0.05 + deceleration * interval


def test_the_3d_route_run_matches_the_longitudinal_model(runs):
    """Same traction, masses, train and driver: the 3-D run ends at the same time (within one
    output interval), the front at the same place (within 0.5 m), with line, brake and potential
    energy within 1 % of the longitudinal run's (the 3-D model adds the bodies' pitch on their
    springs and the wheel loads' shift under traction and braking, which change the adhesion
    use, not the train's motion: the tolerance of the 3-D start-up comparison)."""
    three_d, flat = runs
    assert float(three_d.time[-1]) == pytest.approx(float(flat.time[-1]), abs=0.05 + 1e-9)
    assert float(three_d.route_position[-1]) == pytest.approx(float(flat.route_position[-1]), abs=0.5)
    for name in ("line_energy", "brake_loss", "substation_energy"):
        assert float(three_d[name][-1]) == pytest.approx(float(flat[name][-1]), rel=1e-2), name
    rise = [float(ds.potential_energy[-1] - ds.potential_energy[0]) for ds in runs]
    assert rise[0] > 1e6 and rise[0] == pytest.approx(rise[1], rel=1e-2)


def test_the_3d_energy_balance_closes_over_the_route(runs, energy_sinks):
    """Line energy = every loss and store of the traction, the brakes, the train, the suspension
    and the contacts, to the accumulators' tolerance (as the longitudinal model's balance)."""
    ds, _ = runs
    assert float(np.abs(ds.holding_work).max()) == 0.0  # the speed is free: the driver drives
    assert balance_residual(ds, energy_sinks + ("suspension_loss", "contact_loss")) < BALANCE_TOLERANCE


def test_the_3d_pantograph_voltage_by_ohms_law(runs):
    """One substation at chainage 0: U = U0 − I (R_i + r' x), x the pantograph's chainage (its
    offset behind the front; data/trains.toml [supply]), whenever the circuit is closed; and
    substation energy = line energy + supply loss. Tolerances: 1e-9 for the algebraic relation,
    the accumulators' for the energies."""
    ds, _ = runs
    s = train_data("supply")
    x = ds.route_position.values - s["pantograph_offset"]
    expected = s["voltage"] - ds.line_current.values * (s["internal_resistance"] + s["resistance_per_metre"] * np.abs(x))
    closed = ds.controller_position.values > 0
    assert closed.sum() > 0.2 * closed.size and float(ds.line_current.max()) > 500.0
    np.testing.assert_allclose(ds.line_voltage.values[closed], expected[closed], rtol=1e-9)
    assert float(ds.substation_energy[-1]) == pytest.approx(
        float(ds.line_energy[-1] + ds.supply_loss[-1]), rel=BALANCE_TOLERANCE)


def test_the_3d_summary_gives_the_operating_figures(runs):
    """The summary of the 3-D run has the operating figures of the longitudinal one (energy per km
    travelled, from the substations, into the brakes, in-train forces, the lowest pantograph
    voltage, the operation notes) and they agree with the longitudinal run's within 1 %, as the
    energies above; the front's final chainage on the route is given beside the carbody's."""
    from locodyn.summary import format_summary, summarize

    three_d, flat = (summarize(ds) for ds in runs)
    for name in ("line_energy_per_km", "substation_energy", "brake_energy", "peak_in_train_tension",
                 "minimum_pantograph_voltage"):
        assert three_d[name] == pytest.approx(flat[name], rel=1e-2), name
    assert three_d["final_route_position"] == pytest.approx(float(runs[0].route_position[-1]))
    text = format_summary(runs[0])
    assert "from the substations" in text and "the front at" in text and "stopped" in text
