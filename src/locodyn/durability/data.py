"""Where the durability data of a run come from: the vehicle description it was computed with.

The gear pair and the S–N curves are tables of the vehicle description (``[gear_pair]``,
``[durability.<component>]``; :mod:`locodyn.fatigue.parameters`). A multibody description takes
them from its ``traction`` description, which owns the drive. The scenario's ``[overrides]``
reach them by path (``durability.pinion_tooth_root.curve.slope``).

The ISO 6336 dynamic factor K_v stands for the mesh-frequency dynamics a simulation with a constant
mesh stiffness does not have. A run with ``mesh_stiffness_variation`` computes them: its mesh
torque already carries the internal dynamic load, so its teeth are rated with K_v = 1
(:func:`rated_parameters`), never with both.
"""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from ..fatigue.errors import DurabilityError
from ..fatigue.parameters import DurabilityParameters
from ..vehicle.description import VehicleError
from ..vehicle.multibody_description import load_any_vehicle

MESH_DYNAMICS_SOURCE = ("mesh excitation simulated: the run's gear-mesh stiffness varied at the tooth-pass "
                        "frequency, so its mesh torque carries the mesh dynamics K_v stands for")


def load_durability_parameters(source, overrides: dict | None = None,
                               relative_to: Path | None = None) -> DurabilityParameters:
    """The durability data of a vehicle description: a built-in name ("eu07", "eu07-3d"), a TOML
    path (longitudinal or multibody) or a loaded vehicle, with optional dotted-name overrides."""
    try:
        vehicle = load_any_vehicle(source, overrides, relative_to)
    except VehicleError as exc:
        raise DurabilityError(str(exc)) from None
    return vehicle.durability_parameters()


def mesh_dynamics_simulated(ds: xr.Dataset) -> bool:
    """Whether a run had the time-varying mesh stiffness (its ``mesh_stiffness_variation``
    attribute, else its scenario's ``drivetrain_options``)."""
    if "mesh_stiffness_variation" in ds.attrs:
        return bool(int(ds.attrs["mesh_stiffness_variation"]))
    from ..results import run_scenario

    scenario = run_scenario(ds)
    options = scenario.get("drivetrain_options") or {}
    return scenario.get("drivetrain") == "flexible" and bool(options.get("mesh_stiffness_variation", False))


def rated_parameters(parameters: DurabilityParameters, ds: xr.Dataset) -> DurabilityParameters:
    """The data a run's teeth are rated with: K_v = 1 if the run simulated the mesh dynamics."""
    if mesh_dynamics_simulated(ds):
        return parameters.with_dynamic_factor(1.0, MESH_DYNAMICS_SOURCE)
    return parameters


def run_durability_parameters(ds: xr.Dataset, origin: str = "results") -> DurabilityParameters:
    """The durability data of the vehicle a results file was computed with (its scenario's
    overrides applied; the recorded file if it exists here, else the built-in of that name)."""
    from ..results import run_scenario

    name = ds.attrs.get("vehicle", "")
    source = ds.attrs.get("vehicle_file") or name
    if not source or not Path(source).is_file():
        source = name
    if not source:
        raise DurabilityError(f"{origin}: the results name no vehicle to take the durability data from")
    overrides = run_scenario(ds).get("overrides") or None
    try:
        return load_durability_parameters(source, overrides)
    except DurabilityError as exc:
        raise DurabilityError(f"{origin}: {exc}") from None
