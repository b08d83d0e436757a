"""Running safety and ride comfort of any multibody result, as one Dataset and one summary.

Safety: :func:`~locodyn.analysis.safety.safety_evaluation` (EN 14363: 20 Hz filter, 2 m sliding
means, percentiles; Nadal's limit from each wheel's actual flange contact angle and the run's
friction; Prud'homme's limit from the static axle load; wheel unloading ΔQ/Q0). The static wheel
load Q0 is the vehicle's weight share, total mass × g / number of wheels (the mass from the
results' ``total_mass`` attribute, else from the run's vehicle description); the friction is the
run's static friction (its scenario's ``[rail]``) unless given.

Ride: :func:`~locodyn.analysis.ride.ride_evaluation` of ``floor_acceleration`` (time, floor_point,
axis) when the results have it; otherwise the summary says that floor accelerations are missing
(nothing is computed from a stand-in such as the carbody's centre of gravity).
"""

from __future__ import annotations

import warnings

import xarray as xr

from ..constants import STANDARD_GRAVITY
from ._dataset import require
from .errors import EvaluationError
from .ride import format_ride, ride_evaluation
from .safety import format_safety, safety_evaluation

__all__ = ["format_running", "running_evaluation", "run_friction", "static_wheel_load"]

_NEEDED = ("wheel_lateral_force", "wheel_vertical_force", "distance", "time", "contact_angle")


def run_friction(dataset: xr.Dataset) -> float:
    """The static friction coefficient [1] of the run, read from its scenario attribute."""
    from ..scenario import parse_scenario
    import tomllib

    text = dataset.attrs.get("scenario")
    if not text:
        raise EvaluationError("the results have no 'scenario' attribute to read the friction from; "
                              "give the friction")
    data = tomllib.loads(text)
    try:
        scenario = parse_scenario(data)
    except ValueError as exc:
        raise EvaluationError(f"the results' scenario cannot be read ({exc}); give the friction") from None
    return float(scenario.rail.polach_parameters()["static_friction"])


def static_wheel_load(dataset: xr.Dataset) -> float:
    """Q0 [N]: the weight share of one wheel."""
    wheels = dataset.sizes["wheelset"] * dataset.sizes["side"]
    mass = dataset.attrs.get("total_mass")
    if mass is None:
        from ..vehicle.multibody_description import load_multibody

        path = dataset.attrs.get("vehicle_file")
        if not path:
            raise EvaluationError("the results name no vehicle ('vehicle_file') to take the mass from")
        mass = load_multibody(path).total_mass()
    return float(mass) * STANDARD_GRAVITY / wheels


def running_evaluation(dataset: xr.Dataset, friction: float | None = None) -> dict:
    """``{"safety": Dataset, "ride": Dataset or None, "ride_note": str}`` of a multibody result."""
    require(dataset, "the running-safety evaluation", _NEEDED)
    mu = run_friction(dataset) if friction is None else friction
    safety = safety_evaluation(dataset, friction=mu, static_wheel_load=static_wheel_load(dataset))
    safety.attrs["friction"] = float(mu)
    ride, note = None, ""
    if "floor_acceleration" in dataset.variables:
        try:
            # the weightings' warnings (a digital filter a few per cent off near 63 Hz) become a
            # line of the summary, not a Python warning on the terminal
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                ride = ride_evaluation(dataset)
            ride.attrs["notes"] = "\n".join(dict.fromkeys(str(w.message) for w in caught))
        except EvaluationError as exc:
            note = f"ride comfort not evaluated: {exc}"
    else:
        note = ("ride comfort not evaluated: the results have no floor_acceleration (carbody floor "
                "points, 'floor_points' of the carbody in the vehicle description), which EN 12299 "
                "and Sperling need")
    return {"safety": safety, "ride": ride, "ride_note": note}


def format_running(evaluation: dict) -> str:
    """The summary text of :func:`running_evaluation`."""
    text = format_safety(evaluation["safety"]) + f"\nfriction at the flange: {evaluation['safety'].attrs['friction']:g}"
    if evaluation["ride"] is not None:
        text += "\n\n" + format_ride(evaluation["ride"])
        text += "".join(f"\nnote: {line}" for line in evaluation["ride"].attrs.get("notes", "").splitlines())
    else:
        text += "\n\n" + evaluation["ride_note"]
    return text


