"""Metrics of one run, against hand calculations on constructed results and against the
independent figures of locodyn.summary on a real run.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from locodyn.batch import METRICS, load_study, register_metric
from locodyn.batch.metrics import get_metric
from locodyn.summary import summarize

DT = 0.5  # [s] output interval of the constructed results


def constructed(coupler=True) -> xr.Dataset:
    """Results of a made-up run, 0…10 s: speed v = 2 t [m/s]; line energy 1e6 + 3e5 t [J]; wheelset
    2 left in macro-slip for 2 ≤ t ≤ 4 s; currents and torques with a negative extreme."""
    t = np.arange(0.0, 10.0 + DT / 2, DT)
    n = t.size
    slip = np.zeros((n, 4, 2))
    slip[(t >= 2.0) & (t <= 4.0), 1, 0] = 1.0
    current = np.tile(100.0 * np.sin(t)[:, None], (1, 4))
    current[5, 2] = -650.0
    torque = np.full((n, 4), 1000.0)
    torque[7, 0] = -25000.0
    data = {
        "speed": ("time", 2.0 * t),
        "distance": ("time", t ** 2),
        "line_energy": ("time", 1.0e6 + 3.0e5 * t),
        "macro_slip": (("time", "wheelset", "side"), slip),
        "armature_current": (("time", "motor"), current),
        "gear_mesh_torque": (("time", "wheelset"), torque),
        "contact_force_longitudinal": (("time", "wheelset", "side"), np.full((n, 4, 2), 1.0e4)),
    }
    if coupler:
        data["coupler_force"] = ("time", 1.0e5 * np.sin(t))
    return xr.Dataset(data, coords={"time": t, "wheelset": [1, 2, 3, 4], "side": ["left", "right"],
                                    "motor": ["S1", "S2", "S3", "S4"]})


def test_time_to_speed_on_a_uniform_acceleration():
    """v = 2 t reaches 5 m/s at t = 2.5 s exactly, between the samples at 2.0 and 3.0 s: linear
    interpolation is exact on a linear ramp."""
    ds = constructed()
    assert get_metric("time_to_speed")(ds, speed=5.0) == pytest.approx(2.5, abs=1e-12)
    assert get_metric("time_to_speed")(ds, speed=0.0) == 0.0
    assert math.isnan(get_metric("time_to_speed")(ds, speed=21.0))  # 20 m/s at the end
    # the default is 60 km/h = 16.67 m/s, reached at 8.33 s
    assert get_metric("time_to_speed")(ds) == pytest.approx(60 / 3.6 / 2.0, abs=1e-12)


def test_slip_duration_by_the_trapezoid_rule():
    """The indicator is 1 at the 5 samples 2.0…4.0 s: 4 full intervals (2 s) plus half of each
    neighbouring interval (2 × 0.25 s) = 2.5 s."""
    assert get_metric("slip_duration")(constructed()) == pytest.approx(2.5, abs=1e-12)


def test_peaks_energy_and_final_values():
    ds = constructed()
    assert get_metric("peak_motor_current")(ds) == 650.0  # the magnitude of the negative extreme
    assert get_metric("peak_gear_mesh_torque")(ds) == 25000.0
    assert get_metric("line_energy")(ds) == pytest.approx(3.0e6, rel=1e-15)
    assert get_metric("final_speed")(ds) == 20.0
    assert get_metric("final_distance")(ds) == 100.0
    assert get_metric("peak_tractive_effort")(ds) == 8.0e4
    assert get_metric("peak_coupler_force")(ds) == pytest.approx(1.0e5 * np.sin(np.arange(0, 10.25, 0.5)).max())


def test_quantities_the_results_lack():
    ds = constructed(coupler=False)
    assert get_metric("peak_coupler_force")(ds) == 0.0  # a light engine: nothing on the coupler
    assert math.isnan(get_metric("peak_coupling_torque")(ds))  # rigid gears have no coupling torque


def test_metrics_agree_with_the_run_summary(startup_results):
    """locodyn.summary computes the same figures by its own code."""
    figures = summarize(startup_results)
    assert get_metric("final_speed")(startup_results) == figures["final_speed"]
    assert get_metric("peak_motor_current")(startup_results) == figures["peak_armature_current"]
    assert get_metric("peak_line_current")(startup_results) == figures["peak_line_current"]
    assert get_metric("peak_coupler_force")(startup_results) == figures["peak_coupler_force"]
    assert get_metric("peak_tractive_effort")(startup_results) == figures["peak_tractive_effort"]
    assert get_metric("peak_slip_velocity")(startup_results) == figures["peak_slip_velocity"]


def test_every_metric_has_units_and_a_meaning():
    for metric in METRICS.values():
        assert metric.units and metric.long_name, metric.name


@pytest.fixture()
def custom_metric():
    @register_metric("mean_speed_test", "m/s", "mean speed", {"start": "s"})
    def mean_speed(ds, start=0.0):
        return float(ds.speed.sel(time=slice(start, None)).mean())

    yield METRICS["mean_speed_test"]
    del METRICS["mean_speed_test"]


def test_registered_metric_is_usable_in_a_study(custom_metric):
    """v = 2 t from 5 s to 10 s has the mean 15 m/s (the samples are symmetric about 7.5 s)."""
    assert custom_metric(constructed(), start=5.0) == pytest.approx(15.0)
    study = load_study({"base": "eu07-startup", "metrics": [{"metric": "mean_speed_test", "start": 2.0}]})
    assert study.schema.metrics[0].parameters == {"start": 2.0}
