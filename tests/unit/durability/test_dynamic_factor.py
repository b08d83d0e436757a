"""The ISO 6336 dynamic factor K_v and the simulated mesh excitation are not counted twice.

Reference: ISO 6336 method B (reference durability.md §3): σ_F = σ_F0 K_A K_γ K_v K_Fβ K_Fα and
σ_H = Z_B σ_H0 √(K_A K_γ K_v K_Hβ K_Hα). The same mesh torque rated with K_v = 1 (a run that
simulated the mesh-stiffness variation) instead of the data's K_v therefore gives a root stress
smaller by the factor K_v and a contact stress smaller by √K_v; nothing else changes. The hand
calculation below uses only these two formulas; the tolerance is round-off.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from locodyn.durability import (
    durability_analysis,
    format_durability,
    load_durability_parameters,
    mesh_dynamics_simulated,
    run_damage,
)
from locodyn.results import write_netcdf

TORQUE = 60e3  # [N·m] on the gear, a start-up level of the EU07
OMEGA = 8.0    # [rad/s] wheelset


def constant_run(attrs: dict) -> xr.Dataset:
    """A run at a constant gear torque and speed (every engagement pulse has the same level)."""
    time = np.linspace(0.0, 20.0, 1001)
    ones = np.ones((len(time), 4))
    return xr.Dataset({
        "gear_mesh_torque": (("time", "wheelset"), TORQUE * ones, {"units": "N m", "long_name": "gear mesh"}),
        "wheelset_angular_speed": (("time", "wheelset"), OMEGA * ones, {"units": "rad/s"}),
        "motor_speed": (("time", "motor"), 79 / 18 * OMEGA * ones, {"units": "rad/s"}),
        "distance": (("time",), 0.625 * OMEGA * time, {"units": "m"}),
    }, coords={"time": time, "wheelset": [1, 2, 3, 4], "motor": ["S1", "S2", "S3", "S4"]},
        attrs={"vehicle": "eu07", "complete": 1, "message": ""} | attrs)


@pytest.fixture(scope="module")
def eu07():
    return load_durability_parameters("eu07")


def test_root_stress_falls_by_kv_and_contact_stress_by_its_root(eu07):
    k_v = eu07.gear_pair.v("dynamic_factor")
    assert k_v == pytest.approx(1.2)  # the data's assumed value, so the ratios below are not 1
    without = run_damage(constant_run({"mesh_stiffness_variation": 0}), eu07)
    simulated = run_damage(constant_run({"mesh_stiffness_variation": 1}), eu07)
    assert without.attrs["dynamic_factor"] == pytest.approx(k_v)
    assert simulated.attrs["dynamic_factor"] == 1.0
    assert "mesh excitation simulated" in simulated.attrs["dynamic_factor_source"]
    ratio = without.peak_level_ratio / simulated.peak_level_ratio
    for member in ("pinion", "gear"):
        np.testing.assert_allclose(ratio.sel(component=f"{member}_tooth_root"), k_v, rtol=1e-12)
        np.testing.assert_allclose(ratio.sel(component=f"{member}_flank"), math.sqrt(k_v), rtol=1e-12)
    # the hand calculation of the pinion root stress: σ_F0 K_A K_γ K_v K_Fβ K_Fα from the data
    pair = eu07.gear_pair
    g = pair.geometry
    sigma_f0 = (TORQUE / (g["gear_diameter"] / 2) / (pair.v("face_width") * pair.v("normal_module"))
                * pair.v("pinion_form_factor") * pair.v("pinion_stress_correction_factor")
                * g["helix_angle_factor_root"] * pair.v("rim_thickness_factor") * pair.v("deep_tooth_factor"))
    loads = (pair.v("application_factor") * pair.v("mesh_load_factor") * pair.v("face_load_factor_root")
             * pair.v("transverse_load_factor_root"))
    knee = eu07.durability["pinion_tooth_root"].curve.knee_level.value
    np.testing.assert_allclose(simulated.peak_level_ratio.sel(component="pinion_tooth_root"),
                               sigma_f0 * loads / knee, rtol=1e-9)
    np.testing.assert_allclose(without.peak_level_ratio.sel(component="pinion_tooth_root"),
                               sigma_f0 * loads * k_v / knee, rtol=1e-9)


def test_a_run_without_the_attribute_is_told_by_its_scenario():
    assert mesh_dynamics_simulated(constant_run({
        "scenario": 'drivetrain = "flexible"\n[drivetrain_options]\nmesh_stiffness_variation = true\n'}))
    assert not mesh_dynamics_simulated(constant_run({"scenario": 'drivetrain = "flexible"\n'}))
    assert not mesh_dynamics_simulated(constant_run({}))


def test_the_duty_table_says_which_kv_rated_each_run(tmp_path, eu07):
    write_netcdf(constant_run({"mesh_stiffness_variation": 0}), tmp_path / "off.nc")
    write_netcdf(constant_run({"mesh_stiffness_variation": 1}), tmp_path / "on.nc")
    (tmp_path / "duty.toml").write_text("""
km_per_year = 100000.0
damage_fraction = 0.5
[[entries]]
name = "constant stiffness"
results = "off.nc"
per_1000_km = 1.0
[[entries]]
name = "mesh excitation"
results = "on.nc"
per_1000_km = 1.0
""", encoding="utf-8")
    ds = durability_analysis(tmp_path / "duty.toml")
    np.testing.assert_array_equal(ds.mesh_excitation.values, [0, 1])
    np.testing.assert_allclose(ds.dynamic_factor.values, [eu07.gear_pair.v("dynamic_factor"), 1.0])
    peak = ds.peak_level_ratio.sel(component="pinion_tooth_root", wheelset=1).values
    assert peak[0] / peak[1] == pytest.approx(1.2, rel=1e-12)
    table = format_durability(ds)
    assert ("K_v = 1.2 for constant stiffness (the vehicle's data); 1 for mesh excitation "
            "(mesh excitation simulated, so not counted again)") in table
