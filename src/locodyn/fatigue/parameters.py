"""Durability data of a vehicle: its gear pair (ISO 6336 inputs) and its components' S–N curves.

These are tables of a vehicle description (:mod:`locodyn.vehicle.description`); every number is
``{ value, units, source }``::

    [gear_pair]                       # ISO 6336 inputs, see GearPair
    pinion_teeth = { value = 18, units = "1", source = "..." }
    ...
    [durability.gear_tooth_root]      # one table per component
    load = "gear_mesh_torque"         # result variable (time, wheelset) or (time, motor)
    stress = "tooth_root"             # "load" (as is), "tooth_root" or "flank" (ISO 6336 via gear_pair)
    member = "gear"                   # "pinion" or "gear": whose teeth (stress and engagements)
    cycles = "engagements"            # "rainflow" of the history, or one pulse per tooth engagement
    [durability.gear_tooth_root.curve]
    measure = "range"                 # S–N level is the cycle "range" or "amplitude" (= range / 2)
    units = "Pa"
    slope = { value = 6.2, units = "1", source = "..." }
    ...
"""

from __future__ import annotations

import math
from functools import cached_property
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from . import iso6336
from .schema import Strict, Value, measured
from .sn import SNCurve

Factor = measured("1")
Signed = measured("1", positive=False)
Angle = measured("rad", positive=False)


class GearPair(Strict):
    """An external spur or helical gear pair as ISO 6336 method B needs it (SI units)."""

    pinion_teeth: Factor
    gear_teeth: Factor
    normal_module: measured("m")
    face_width: measured("m")
    helix_angle: Angle
    normal_pressure_angle: measured("rad")
    pinion_profile_shift: Signed
    gear_profile_shift: Signed
    addendum_coefficient: Factor
    youngs_modulus: measured("Pa")
    poisson_ratio: Factor
    pinion_form_factor: Factor
    pinion_stress_correction_factor: Factor
    gear_form_factor: Factor
    gear_stress_correction_factor: Factor
    rim_thickness_factor: Factor
    deep_tooth_factor: Factor
    application_factor: Factor
    mesh_load_factor: Factor
    dynamic_factor: Factor
    face_load_factor_root: Factor
    transverse_load_factor_root: Factor
    face_load_factor_contact: Factor
    transverse_load_factor_contact: Factor
    single_pair_factor_pinion: Factor
    single_pair_factor_gear: Factor
    root_stress_limit: measured("Pa")
    contact_stress_limit: measured("Pa")
    minimum_safety_root: Factor
    minimum_safety_contact: Factor
    notch_sensitivity_factor: Factor
    root_surface_factor: Factor
    root_size_factor: Factor
    lubricant_factor: Factor
    velocity_factor: Factor
    roughness_factor: Factor
    work_hardening_factor: Factor
    contact_size_factor: Factor

    @model_validator(mode="after")
    def _whole_teeth(self):
        for key in ("pinion_teeth", "gear_teeth"):
            teeth = getattr(self, key).value
            if teeth != int(teeth) or teeth < 5:
                raise ValueError(f"{key}.value = {teeth!r}: a whole number of teeth ≥ 5 is allowed")
        if abs(self.helix_angle.value) >= math.radians(45):
            raise ValueError(f"helix_angle.value = {self.helix_angle.value!r} rad: |β| < 45° is allowed")
        if self.poisson_ratio.value >= 0.5:
            raise ValueError(f"poisson_ratio.value = {self.poisson_ratio.value!r}: < 0.5 is allowed")
        g = self.geometry
        if not g["transverse_contact_ratio"] > 1.0:
            raise ValueError(f"the transverse contact ratio is {g['transverse_contact_ratio']:.3f}: "
                             "teeth, shifts and addendum must give ε_α > 1")
        return self

    def v(self, key: str) -> float:
        return getattr(self, key).value

    def with_dynamic_factor(self, value: float, source: str) -> "GearPair":
        """A copy with K_v = value [1]: 1 when the simulated loads carry the mesh dynamics already
        (ISO 6336-1: K_v covers the internal dynamic load of the mesh, which a simulation with a
        time-varying mesh stiffness computes)."""
        factor = Value(value=float(value), units="1", source=source)
        return self.model_copy(update={"dynamic_factor": factor})

    @cached_property
    def geometry(self) -> dict[str, float]:
        """Derived geometry and the geometry factors of ISO 6336 (SI)."""
        z1, z2, mn = self.v("pinion_teeth"), self.v("gear_teeth"), self.v("normal_module")
        beta, alpha_n, b = self.v("helix_angle"), self.v("normal_pressure_angle"), self.v("face_width")
        x1, x2, ha = self.v("pinion_profile_shift"), self.v("gear_profile_shift"), self.v("addendum_coefficient")
        alpha_t = iso6336.transverse_pressure_angle(alpha_n, beta)
        alpha_wt = iso6336.working_pressure_angle_from_shifts(z1, z2, x1, x2, alpha_n, beta)
        d1 = iso6336.reference_diameter(z1, mn, beta)
        d2 = iso6336.reference_diameter(z2, mn, beta)
        a = iso6336.reference_centre_distance(z1, z2, mn, beta)
        aw = a * math.cos(alpha_t) / math.cos(alpha_wt)
        # tip circles without tip shortening: d_a = d + 2 m_n (h_a* + x)
        tips = (d1 + 2 * mn * (ha + x1), d2 + 2 * mn * (ha + x2))
        bases = (d1 * math.cos(alpha_t), d2 * math.cos(alpha_t))
        eps_a = iso6336.transverse_contact_ratio(tips, bases, aw, alpha_wt, mn, beta, alpha_t)
        eps_b = iso6336.overlap_ratio(b, beta, mn)
        return {
            "ratio": z2 / z1, "pinion_diameter": d1, "gear_diameter": d2, "centre_distance": aw,
            "transverse_pressure_angle": alpha_t, "working_pressure_angle": alpha_wt,
            "transverse_contact_ratio": eps_a, "overlap_ratio": eps_b,
            "zone_factor": iso6336.zone_factor(alpha_n, beta, alpha_wt),
            "elasticity_factor": iso6336.elasticity_factor(self.v("youngs_modulus"), self.v("poisson_ratio"),
                                                           self.v("youngs_modulus"), self.v("poisson_ratio")),
            "contact_ratio_factor": iso6336.contact_ratio_factor(eps_a, eps_b),
            "helix_angle_factor_contact": iso6336.helix_angle_factor_contact(beta),
            "helix_angle_factor_root": iso6336.helix_angle_factor_root(eps_b, beta),
        }

    def tangential_force(self, gear_torque):
        """F_t [N] from the torque on the gear [N·m] (the pinion's torque times the ratio)."""
        return iso6336.tangential_force(gear_torque, self.geometry["gear_diameter"])

    def root_stress(self, gear_torque, member: str):
        """σ_F [Pa] of the pinion's or the gear's teeth; the sign follows the torque (flank loaded)."""
        g = self.geometry
        basic = iso6336.tooth_root_stress_basic(
            self.tangential_force(gear_torque), self.v("face_width"), self.v("normal_module"),
            self.v(f"{member}_form_factor"), self.v(f"{member}_stress_correction_factor"),
            g["helix_angle_factor_root"], self.v("rim_thickness_factor"), self.v("deep_tooth_factor"))
        return iso6336.tooth_root_stress(basic, self.v("application_factor"), self.v("mesh_load_factor"),
                                         self.v("dynamic_factor"), self.v("face_load_factor_root"),
                                         self.v("transverse_load_factor_root"))

    def contact_stress(self, gear_torque, member: str):
        """σ_H [Pa] at the pinion's (Z_B) or the gear's (Z_D) single-pair contact point."""
        g = self.geometry
        basic = iso6336.contact_stress_basic(
            self.tangential_force(gear_torque), self.v("face_width"), g["pinion_diameter"], g["ratio"],
            g["zone_factor"], g["elasticity_factor"], g["contact_ratio_factor"], g["helix_angle_factor_contact"])
        return iso6336.contact_stress(basic, self.v(f"single_pair_factor_{member}"),
                                      self.v("application_factor"), self.v("mesh_load_factor"),
                                      self.v("dynamic_factor"), self.v("face_load_factor_contact"),
                                      self.v("transverse_load_factor_contact"))

    def stress(self, gear_torque, kind: str, member: str):
        """Tooth-root ("tooth_root") or contact ("flank") stress [Pa] of a member."""
        if kind == "tooth_root":
            return self.root_stress(gear_torque, member)
        return self.contact_stress(gear_torque, member)

    def rating(self, gear_torque: float, pinion_cycles: float, gear_cycles: float) -> dict[str, dict]:
        """ISO 6336 rating at one gear torque [N·m]: σ_F, σ_FP, S_F, σ_H, σ_HP, S_H per member [Pa, 1]."""
        out = {}
        for member, cycles in (("pinion", pinion_cycles), ("gear", gear_cycles)):
            root = float(np.abs(self.root_stress(gear_torque, member)))
            root_allowed = iso6336.permissible_root_stress(
                self.v("root_stress_limit"), float(iso6336.bending_life_factor(cycles)),
                self.v("minimum_safety_root"), self.v("notch_sensitivity_factor"),
                self.v("root_surface_factor"), self.v("root_size_factor"))
            flank = float(np.abs(self.contact_stress(gear_torque, member)))
            flank_allowed = iso6336.permissible_contact_stress(
                self.v("contact_stress_limit"), float(iso6336.contact_life_factor(cycles)),
                self.v("minimum_safety_contact"), self.v("lubricant_factor"), self.v("velocity_factor"),
                self.v("roughness_factor"), self.v("work_hardening_factor"), self.v("contact_size_factor"))
            out[member] = {
                "root_stress": root, "permissible_root_stress": root_allowed,
                "root_safety": float(iso6336.safety_factor(root_allowed, root, self.v("minimum_safety_root"))),
                "contact_stress": flank, "permissible_contact_stress": flank_allowed,
                "contact_safety": float(iso6336.safety_factor(flank_allowed, flank,
                                                              self.v("minimum_safety_contact"))),
            }
        return out


class Component(Strict):
    """A drive-train component whose fatigue damage is computed from one result variable."""

    description: str = ""
    load: Annotated[str, Field(min_length=1)]
    """Result variable carrying the load, (time, wheelset) or (time, motor)."""
    stress: Literal["load", "tooth_root", "flank"] = "load"
    """How the load becomes the S–N level: as it is, or ISO 6336 tooth-root / contact stress."""
    member: Literal["pinion", "gear"] | None = None
    """Whose teeth: stress factors, and the revolutions that count engagements."""
    cycles: Literal["rainflow", "engagements"] = "rainflow"
    """Rainflow cycles of the history, or one 0 → S pulse per engagement of each tooth."""
    curve: SNCurve

    @model_validator(mode="after")
    def _consistent(self):
        tooth = self.stress != "load" or self.cycles == "engagements"
        if tooth and self.member is None:
            raise ValueError(f"stress = {self.stress!r}, cycles = {self.cycles!r}: needs member = "
                             "\"pinion\" or \"gear\"")
        if self.stress != "load" and self.curve.units != "Pa":
            raise ValueError(f"stress = {self.stress!r} gives Pa, but curve.units = {self.curve.units!r}")
        return self


class DurabilityParameters(Strict):
    """A vehicle's durability data: the gear pair and the components with their S–N curves."""

    name: str
    description: str = ""
    gear_pair: GearPair | None = None
    durability: Annotated[dict[str, Component], Field(min_length=1)]

    @model_validator(mode="after")
    def _gear_pair_present(self):
        needs = [name for name, c in self.durability.items()
                 if c.stress != "load" or c.cycles == "engagements"]
        if needs and self.gear_pair is None:
            raise ValueError(f"components {', '.join(needs)} need a [gear_pair] table")
        return self

    def with_dynamic_factor(self, value: float, source: str) -> "DurabilityParameters":
        """The same data with the gear pair's K_v replaced (see :meth:`GearPair.with_dynamic_factor`)."""
        if self.gear_pair is None:
            return self
        return self.model_copy(update={"gear_pair": self.gear_pair.with_dynamic_factor(value, source)})
