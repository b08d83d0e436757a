"""A small synthetic results Dataset with known curves, for the figure, comparison, export and
event tests (a real run takes seconds and its curves are not known in closed form)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from locodyn.constants import SIDES as SIDE_NAMES
from locodyn.scenario import load_scenario
from locodyn.simulation import assemble
from locodyn.vehicle.description import builtin_vehicles

# the result variables of the longitudinal model, from its components' output declarations
VARIABLES = {o.variable: (o.dims, o.units, o.long_name)
             for o in assemble(load_scenario("eu07-startup")[0]).outputs}
MOTORS = ["S1", "S2", "S3", "S4"]
SIDES = list(SIDE_NAMES)

DESCRIPTION = "Synthetic start of a test train: known curves for the figures.\nSecond line of the text."


def synthetic_results(duration=10.0, step=0.01, complete=True, wheel_radius_variable=False,
                      drivetrain="rigid"):
    """Every result variable on a time grid; values are simple functions of time (documented
    where a test relies on them)."""
    time = np.round(np.arange(0.0, duration + step / 2, step), 10)
    n = time.size
    shapes = {(): (n,), ("motor",): (n, 4), ("wheelset",): (n, 4), ("wheelset", "side"): (n, 4, 2)}
    data = {}
    for name, (dims, units, long_name) in VARIABLES.items():
        base = np.broadcast_to(np.sin(time)[(...,) + (None,) * len(dims)], shapes[dims]).copy()
        data[name] = (("time",) + dims, base, {"units": units, "long_name": long_name})
    # controller position 0, 1, ..., 10 (one step per second); no field weakening
    data["controller_position"] = (("time",), np.floor(time).astype(np.int64), data["controller_position"][2])
    data["field_weakening_step"] = (("time",), np.zeros(n, dtype=np.int64), data["field_weakening_step"][2])
    data["line_breaker_closed"] = (("time",), np.ones(n, dtype=np.int64), data["line_breaker_closed"][2])
    # speed v = 0.5 t [m/s]; wheelset k turns at ω = (v + 0.01 k) / 0.625 [rad/s]
    speed = 0.5 * time
    data["speed"] = (("time",), speed, data["speed"][2])
    omega = (speed[:, None] + 0.01 * np.arange(1, 5)[None, :]) / 0.625
    data["wheelset_angular_speed"] = (("time", "wheelset"), omega, data["wheelset_angular_speed"][2])
    data["contact_force_normal"] = (("time", "wheelset", "side"), np.full((n, 4, 2), 1e5),
                                    data["contact_force_normal"][2])
    # a slip episode: a Gaussian bump of 1.5 m/s at t = 3 s (σ = 0.1 s) on wheelset 2, right
    slip = np.zeros((n, 4, 2))
    slip[:, 1, 1] = 1.5 * np.exp(-((time - 3.0) ** 2) / (2 * 0.1**2))
    data["slip_velocity"] = (("time", "wheelset", "side"), slip, data["slip_velocity"][2])
    macro = (slip > 0.5).astype(np.int8)
    data["macro_slip"] = (("time", "wheelset", "side"), macro, data["macro_slip"][2])
    coords = {
        "time": ("time", time, {"units": "s", "long_name": "time"}),
        "motor": ("motor", MOTORS, {"long_name": "traction motor"}),
        "wheelset": ("wheelset", np.arange(1, 5), {"long_name": "wheelset, from the front"}),
        "side": ("side", SIDES, {"long_name": "side, looking forward"}),
    }
    attrs = {
        "title": "locodyn simulation results", "locodyn_version": "test",
        "scenario": f'description = """{DESCRIPTION}"""\nduration = {duration}\n'
                    '[program]\nmode = "automatic"\ncurrent_limit = 480.0\n',
        "vehicle": "eu07", "vehicle_file": str(builtin_vehicles()["eu07"]), "drivetrain": drivetrain,
        "complete": int(complete), "message": "completed" if complete else
        "solver stopped at t = 9.5 s: too much work; state 'armature current S1' diverged",
    }
    if wheel_radius_variable:
        data["wheel_radius"] = (("wheelset",), np.array([0.600, 0.610, 0.620, 0.630]),
                                {"units": "m", "long_name": "wheel radius"})
    else:
        attrs["wheel_radius"] = 0.625
    return xr.Dataset(data, coords=coords, attrs=attrs)


@pytest.fixture()
def synthetic():
    """The function building the synthetic results (keyword arguments as above)."""
    return synthetic_results


# --- multibody results -----------------------------------------------------------------------

HUNTING_AMPLITUDE = 0.008  # [m] lateral amplitude of the wheelsets' hunting
HUNTING_FREQUENCY = 2.0  # [Hz]
FLANGE_CLEARANCE = 0.006  # [m] beyond it the flange touches: contact point 1 exists
FLANGE_POSITION = -0.032  # [m] of contact point 1 on the wheel profile (flange negative)
FLANGE_ANGLE = math.radians(70.0)  # [rad] contact angle of point 1
FLANGE_STIFFNESS = 30e6  # [N/m] normal force of point 1 per metre beyond the clearance
STATIC_WHEEL_LOAD = 98.1e3  # [N] (20 t axle load)
TREAD_ANGLE = 0.05  # [rad] contact angle of point 0
BODIES = ["carbody", "bogie_1", "bogie_2", "wheelset_1", "wheelset_2", "wheelset_3", "wheelset_4",
          "motor_1", "motor_2", "motor_3", "motor_4"]
ELEMENTS = ([f"primary_{k}_{s}" for k in range(1, 5) for s in SIDES]
            + [f"secondary_{k}_{s}" for k in range(1, 3) for s in SIDES] + ["traction_rod_1", "traction_rod_2"])

CONTACT = ("wheelset", "side", "contact_point")
WHEEL = ("wheelset", "side")
MULTIBODY_VARIABLES = {  # name: (dims after time, units, long_name)
    "wheelset_lateral_displacement": (("wheelset",), "m", "lateral displacement of the wheelset relative to the "
                                      "track centre line, positive to the left"),
    "wheelset_yaw": (("wheelset",), "rad", "yaw angle of the wheelset relative to the track"),
    "body_displacement": (("body", "axis"), "m", "displacement of the body relative to the track frame at the body"),
    "body_rotation": (("body", "axis"), "rad", "rotation of the body relative to the track frame (roll, pitch, yaw)"),
    "body_acceleration": (("body", "axis"), "m/s²", "acceleration at the body's centre of gravity"),
    "contact_force_normal": (CONTACT, "N", "normal contact force"),
    "contact_force_longitudinal": (CONTACT, "N", "longitudinal contact force in the contact frame"),
    "contact_force_lateral": (CONTACT, "N", "lateral contact force in the contact frame"),
    "spin_moment": (CONTACT, "N m", "spin moment of the contact"),
    "creepage_longitudinal": (CONTACT, "1", "longitudinal creepage"),
    "creepage_lateral": (CONTACT, "1", "lateral creepage"),
    "spin_creepage": (CONTACT, "1/m", "spin creepage"),
    "contact_semi_axis_a": (CONTACT, "m", "contact ellipse semi-axis a (rolling direction)"),
    "contact_semi_axis_b": (CONTACT, "m", "contact ellipse semi-axis b (lateral)"),
    "contact_position_wheel": (CONTACT, "m", "lateral position of the contact point on the wheel profile "
                               "(flange negative)"),
    "contact_position_rail": (CONTACT, "m", "lateral position of the contact point on the rail profile"),
    "contact_angle": (CONTACT, "rad", "contact angle"),
    "wheel_lateral_force": (WHEEL, "N", "lateral wheel force Y in the track frame, positive to the left"),
    "wheel_vertical_force": (WHEEL, "N", "vertical wheel force Q in the track frame"),
    "derailment_quotient": (WHEEL, "1", "derailment quotient Y/Q"),
    "track_shift_force": (("wheelset",), "N", "track-shift force sum Y, positive to the left"),
    "element_force": (("element", "axis"), "N", "force of the suspension element"),
    "element_deflection": (("element", "axis"), "m", "deflection of the suspension element"),
    "track_curvature": (("wheelset",), "1/m", "track curvature at the wheelset"),
    "track_cant": (("wheelset",), "rad", "track cant angle at the wheelset"),
}


def hunting_displacement(time):
    """y_k(t) = A sin(2π f t − (k − 1) π/4) [m], (time, wheelset): every wheelset hunts, each
    a quarter of a half-period behind the one before."""
    phase = 2 * np.pi * HUNTING_FREQUENCY * time[:, None] - np.arange(4)[None, :] * np.pi / 4
    return HUNTING_AMPLITUDE * np.sin(phase)


def synthetic_multibody_results(duration=4.0, step=0.005, speed=30.0, complete=True, **attrs):
    """Results of the multibody model with the names, dims and units of DESIGN §6: four hunting
    wheelsets (:func:`hunting_displacement`) at a constant speed [m/s] on straight track.

    Point 0 (tread) is always in contact, at −0.8 y on the left wheel's profile and +0.8 y on the
    right's; point 1 (flange, at FLANGE_POSITION, angle FLANGE_ANGLE) exists only on the wheel
    towards which the wheelset is beyond FLANGE_CLEARANCE (left for y > c, right for y < −c),
    with N1 = FLANGE_STIFFNESS (|y| − c); NaN elsewhere. Y = −15 kN y/A ∓ N1 sin β (the rail
    pushes the flanging wheel back), Q = N0 cos γ0 + N1 cos β with N0 = Q0 − 0.3 N1. attrs
    update the global attributes (None removes one).
    """
    time = np.round(np.arange(0.0, duration + step / 2, step), 10)
    n = time.size
    y = hunting_displacement(time)
    flange = np.zeros((n, 4, 2))
    flange[:, :, 0] = np.where(y > FLANGE_CLEARANCE, FLANGE_STIFFNESS * (y - FLANGE_CLEARANCE), 0.0)
    flange[:, :, 1] = np.where(y < -FLANGE_CLEARANCE, FLANGE_STIFFNESS * (-y - FLANGE_CLEARANCE), 0.0)
    in_flange = flange > 0.0
    tread = STATIC_WHEEL_LOAD - 0.3 * flange
    normal = np.stack([tread, np.where(in_flange, flange, np.nan)], axis=-1)
    present = np.stack([np.ones_like(in_flange), in_flange], axis=-1)
    sign = np.array([1.0, -1.0])  # left, right
    position = np.stack([-0.8 * y[:, :, None] * sign, np.full((n, 4, 2), FLANGE_POSITION)], axis=-1)
    angle = np.stack([np.full((n, 4, 2), TREAD_ANGLE), np.full((n, 4, 2), FLANGE_ANGLE)], axis=-1)
    load = np.nan_to_num(normal) / np.array([STATIC_WHEEL_LOAD, 60e3])
    semi_a = np.array([0.006, 0.009]) * np.cbrt(load)
    semi_b = np.array([0.004, 0.0015]) * np.cbrt(load)
    lateral = -15e3 * y[:, :, None] / HUNTING_AMPLITUDE - sign * flange * np.sin(FLANGE_ANGLE)
    vertical = tread * np.cos(TREAD_ANGLE) + flange * np.cos(FLANGE_ANGLE)

    def contact(values):
        return np.where(present, values, np.nan)

    bogie = np.stack([y[:, :2].mean(axis=1), y[:, 2:].mean(axis=1)], axis=1) * 0.5
    carbody = 0.002 * np.sin(2 * np.pi * 0.8 * time)
    displacement = np.zeros((n, len(BODIES), 3))
    displacement[:, 0, 1] = carbody
    displacement[:, 1:3, 1] = bogie
    displacement[:, 3:7, 1] = y
    displacement[:, 7:11, 1] = np.repeat(bogie, 2, axis=1)
    displacement[:, :, 2] = -0.001 * np.cos(2 * np.pi * 1.5 * time)[:, None]
    rotation = np.zeros((n, len(BODIES), 3))
    rotation[:, 0, 0] = 0.003 * np.sin(2 * np.pi * 0.8 * time - 0.5)  # carbody roll
    rotation[:, 1, 2] = (y[:, 0] - y[:, 1]) / 3.2  # bogie yaw from its wheelsets, 3.2 m apart
    rotation[:, 2, 2] = (y[:, 2] - y[:, 3]) / 3.2
    rotation[:, 1:3, 0] = 0.5 * rotation[:, 1:3, 2]
    yaw = 0.002 * np.cos(2 * np.pi * HUNTING_FREQUENCY * time[:, None] - np.arange(4)[None, :] * np.pi / 4)
    deflection = np.zeros((n, len(ELEMENTS), 3))
    deflection[:, :8, 1] = np.repeat(y - np.repeat(bogie, 2, axis=1), 2, axis=1)
    deflection[:, :8, 2] = -0.04 + 0.002 * np.sin(2 * np.pi * 1.5 * time)[:, None]
    deflection[:, 8:12, 1] = np.repeat(bogie - carbody[:, None], 2, axis=1)
    deflection[:, 8:12, 2] = -0.12
    deflection[:, 12:, 0] = 0.001 * np.sin(2 * np.pi * 0.3 * time)[:, None]
    stiffness = np.ones(len(ELEMENTS))[:, None] * np.array([1e6, 1e6, 2.5e6])
    stiffness[8:12] = [0.2e6, 0.2e6, 0.8e6]
    force = -deflection * stiffness

    values = {
        "wheelset_lateral_displacement": y, "wheelset_yaw": yaw,
        "body_displacement": displacement, "body_rotation": rotation,
        "body_acceleration": -(2 * np.pi * 1.5) ** 2 * displacement,
        "contact_force_normal": normal, "contact_force_longitudinal": contact(np.full((n, 4, 2, 2), 2e3)),
        "contact_force_lateral": contact(-0.1 * np.nan_to_num(normal) * np.sign(y)[:, :, None, None]),
        "spin_moment": contact(np.full((n, 4, 2, 2), 5.0)),
        "creepage_longitudinal": contact(np.full((n, 4, 2, 2), 1e-4)),
        "creepage_lateral": contact(np.full((n, 4, 2, 2), -1e-4)),
        "spin_creepage": contact(np.full((n, 4, 2, 2), 0.05)),
        "contact_semi_axis_a": contact(semi_a), "contact_semi_axis_b": contact(semi_b),
        "contact_position_wheel": contact(position), "contact_position_rail": contact(-0.5 * position),
        "contact_angle": contact(angle),
        "wheel_lateral_force": lateral, "wheel_vertical_force": vertical,
        "derailment_quotient": lateral / vertical, "track_shift_force": lateral.sum(axis=2),
        "element_force": force, "element_deflection": deflection,
        "track_curvature": np.zeros((n, 4)), "track_cant": np.zeros((n, 4)),
    }
    data = {name: (("time",) + dims, values[name], {"units": units, "long_name": long_name})
            for name, (dims, units, long_name) in MULTIBODY_VARIABLES.items()}
    # the longitudinal model's variables that the multibody model has as well
    for name, series in {
        "speed": np.full(n, speed), "distance": speed * time,
        "controller_position": np.full(n, 43, dtype=np.int64), "field_weakening_step": np.zeros(n, dtype=np.int64),
        "wheelset_angular_speed": np.full((n, 4), speed / 0.625),
        "armature_current": np.full((n, 4), 400.0), "field_current": np.full((n, 4), 400.0),
        "line_current": np.full(n, 800.0), "motor_torque": np.full((n, 4), 4.0e3),
    }.items():
        dims, units, long_name = VARIABLES[name]
        data[name] = (("time",) + dims, series, {"units": units, "long_name": long_name})
    data["wheel_radius"] = (("wheelset",), np.full(4, 0.625), {"units": "m", "long_name": "wheel radius"})
    coords = {
        "time": ("time", time, {"units": "s", "long_name": "time"}),
        "motor": ("motor", MOTORS, {"long_name": "traction motor"}),
        "wheelset": ("wheelset", np.arange(1, 5), {"long_name": "wheelset, from the front"}),
        "side": ("side", SIDES, {"long_name": "side, looking forward"}),
        "contact_point": ("contact_point", np.array([0, 1]),
                          {"long_name": "contact point: 0 tread, 1 second (flange)"}),
        "body": ("body", BODIES, {"long_name": "body"}),
        "element": ("element", ELEMENTS, {"long_name": "suspension element"}),
        "axis": ("axis", ["x", "y", "z"], {"long_name": "axis of the track frame"}),
    }
    base = {
        "title": "locodyn simulation results", "locodyn_version": "test", "model": "multibody",
        "scenario": 'description = """Synthetic hunting run: known curves for the multibody figures."""\n'
                    f"duration = {duration}\n",
        "vehicle": "eu07", "drivetrain": "rigid", "complete": int(complete),
        "message": "completed" if complete else
        "solver stopped at t = 3.9 s: too much work; state 'wheelset_1 y' diverged",
        "flange_clearance": FLANGE_CLEARANCE, "flange_root_position": -0.025, "friction_coefficient": 0.3,
    }
    base.update(attrs)
    return xr.Dataset(data, coords=coords, attrs={k: v for k, v in base.items() if v is not None})


@pytest.fixture()
def synthetic_multibody():
    """The function building the synthetic multibody results (keyword arguments as above)."""
    return synthetic_multibody_results
