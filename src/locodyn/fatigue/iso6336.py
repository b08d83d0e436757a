"""Gear load capacity by ISO 6336 method B, simplified formulas (SI: m, N, N·m, Pa, rad).

Tooth-root stress (ISO 6336-3):

.. math::

    σ_{F0} = \\frac{F_t}{b m_n} Y_F Y_S Y_β Y_B Y_{DT}, \\qquad
    σ_F = σ_{F0} K_A K_γ K_v K_{Fβ} K_{Fα}, \\qquad
    σ_{FP} = \\frac{σ_{Flim} Y_{ST} Y_{NT}}{S_{Fmin}} Y_{δrelT} Y_{RrelT} Y_X

Contact stress (ISO 6336-2):

.. math::

    σ_{H0} = Z_H Z_E Z_ε Z_β \\sqrt{\\frac{F_t}{b d_1} \\frac{u + 1}{u}}, \\qquad
    σ_H = Z_B σ_{H0} \\sqrt{K_A K_γ K_v K_{Hβ} K_{Hα}}, \\qquad
    σ_{HP} = \\frac{σ_{Hlim} Z_{NT} Z_L Z_v Z_R Z_W Z_X}{S_{Hmin}}

with the factors as documented by python-gearbox (docs/theory/iso6336-*.md) and checked against
ISO/TR 6336-30 example 1 (reference durability.md §3). The form factor Y_F and stress-correction
factor Y_S, and the load factors K, are inputs here, not computed from the tooth geometry.
"""

from __future__ import annotations

import math

import numpy as np

BENDING_STRESS_CORRECTION = 2.0  # Y_ST of the reference test gears (ISO 6336-3)
BENDING_KNEE_CYCLES = 3.0e6      # Y_NT = 1 from here on (durability.md §3)
BENDING_STATIC_FACTOR = 2.5      # static Y_NT of through- and case-hardened steels
# σ_FP ∝ (3e6/N)^e with e = 0.4037 log10(σ_FPstat/σ_FPref) (durability.md §3); 0.4037 = 1/log10(300),
# so the static value is reached at 3e6/300 = 1e4 cycles (derived)
BENDING_EXPONENT = 0.4037 * math.log10(BENDING_STATIC_FACTOR)
# Z_NT of case-hardened steel, no pitting allowed: (N, Z_NT), log-linear between (durability.md §3)
CONTACT_LIFE_POINTS = ((1.0e5, 1.6), (5.0e7, 1.0), (1.0e9, 1.0), (1.0e10, 0.85))


def transverse_pressure_angle(normal_pressure_angle, helix_angle):
    """α_t = atan(tan α_n / cos β) [rad]."""
    return math.atan(math.tan(normal_pressure_angle) / math.cos(helix_angle))


def base_helix_angle(normal_pressure_angle, helix_angle):
    """β_b = atan(tan β cos α_t) [rad]."""
    return math.atan(math.tan(helix_angle) * math.cos(transverse_pressure_angle(normal_pressure_angle, helix_angle)))


def reference_diameter(teeth, normal_module, helix_angle):
    """d = z m_n / cos β [m]."""
    return teeth * normal_module / math.cos(helix_angle)


def reference_centre_distance(pinion_teeth, gear_teeth, normal_module, helix_angle):
    """a = m_n (z₁ + z₂) / (2 cos β) [m], the centre distance without profile shift."""
    return normal_module * (pinion_teeth + gear_teeth) / (2.0 * math.cos(helix_angle))


def involute(angle):
    """inv α = tan α − α."""
    return math.tan(angle) - angle


def working_pressure_angle_from_shifts(pinion_teeth, gear_teeth, pinion_shift, gear_shift,
                                       normal_pressure_angle, helix_angle):
    """α_wt from inv α_wt = inv α_t + 2 tan α_n (x₁ + x₂)/(z₁ + z₂), solved by bisection [rad]."""
    alpha_t = transverse_pressure_angle(normal_pressure_angle, helix_angle)
    target = involute(alpha_t) + 2.0 * math.tan(normal_pressure_angle) * (pinion_shift + gear_shift) / (
        pinion_teeth + gear_teeth)
    low, high = 1e-6, math.radians(60.0)
    for _ in range(200):  # inv is monotone: bisection to machine precision
        middle = 0.5 * (low + high)
        if involute(middle) < target:
            low = middle
        else:
            high = middle
    return 0.5 * (low + high)


def working_pressure_angle(reference_distance, centre_distance, transverse_angle):
    """α_wt from cos α_wt = a cos α_t / a_w [rad]."""
    return math.acos(reference_distance * math.cos(transverse_angle) / centre_distance)


def transverse_contact_ratio(tip_diameters, base_diameters, centre_distance, working_angle,
                             normal_module, helix_angle, transverse_angle):
    """ε_α = (√(r_a1² − r_b1²) + √(r_a2² − r_b2²) − a_w sin α_wt) / (π m_t cos α_t) [1]."""
    approach = sum(math.sqrt((da / 2) ** 2 - (db / 2) ** 2) for da, db in zip(tip_diameters, base_diameters))
    transverse_module = normal_module / math.cos(helix_angle)
    return (approach - centre_distance * math.sin(working_angle)) / (
        math.pi * transverse_module * math.cos(transverse_angle))


def overlap_ratio(face_width, helix_angle, normal_module):
    """ε_β = b sin β / (π m_n) [1]."""
    return face_width * math.sin(abs(helix_angle)) / (math.pi * normal_module)


def zone_factor(normal_pressure_angle, helix_angle, working_angle):
    """Z_H = √(2 cos β_b cos α_wt / (cos² α_t sin α_wt)) [1]."""
    alpha_t = transverse_pressure_angle(normal_pressure_angle, helix_angle)
    beta_b = base_helix_angle(normal_pressure_angle, helix_angle)
    return math.sqrt(2.0 * math.cos(beta_b) * math.cos(working_angle)
                     / (math.cos(alpha_t) ** 2 * math.sin(working_angle)))


def elasticity_factor(youngs_modulus_1, poisson_1, youngs_modulus_2, poisson_2):
    """Z_E = √(1 / (π [(1 − ν₁²)/E₁ + (1 − ν₂²)/E₂])) [√Pa]."""
    return math.sqrt(1.0 / (math.pi * ((1 - poisson_1 ** 2) / youngs_modulus_1
                                       + (1 - poisson_2 ** 2) / youngs_modulus_2)))


def contact_ratio_factor(transverse_ratio, overlap):
    """Z_ε = √((4 − ε_α)/3 (1 − ε_β) + ε_β/ε_α) for ε_β < 1, else √(1/ε_α) [1]."""
    if overlap >= 1.0:
        return math.sqrt(1.0 / transverse_ratio)
    return math.sqrt((4.0 - transverse_ratio) / 3.0 * (1.0 - overlap) + overlap / transverse_ratio)


def helix_angle_factor_contact(helix_angle):
    """Z_β = 1 / √(cos β) [1]."""
    return 1.0 / math.sqrt(math.cos(helix_angle))


def helix_angle_factor_root(overlap, helix_angle):
    """Y_β = (1 − ε_β β/120°) / cos³β with ε_β ≤ 1 and β ≤ 30° [1]."""
    eps = min(overlap, 1.0)
    beta = min(abs(helix_angle), math.radians(30.0))
    return (1.0 - eps * math.degrees(beta) / 120.0) / math.cos(beta) ** 3


def tangential_force(torque, diameter):
    """F_t = 2 T / d [N] at the reference circle of the wheel carrying the torque T [N·m]."""
    return 2.0 * np.asarray(torque, dtype=float) / diameter


def tooth_root_stress_basic(force, face_width, normal_module, form_factor, stress_correction_factor,
                            helix_factor, rim_factor=1.0, deep_tooth_factor=1.0):
    """σ_F0 = F_t/(b m_n) Y_F Y_S Y_β Y_B Y_DT [Pa]."""
    return (np.asarray(force, dtype=float) / (face_width * normal_module) * form_factor
            * stress_correction_factor * helix_factor * rim_factor * deep_tooth_factor)


def tooth_root_stress(basic, application=1.0, mesh_load=1.0, dynamic=1.0, face_load=1.0, transverse_load=1.0):
    """σ_F = σ_F0 K_A K_γ K_v K_Fβ K_Fα [Pa]."""
    return np.asarray(basic, dtype=float) * application * mesh_load * dynamic * face_load * transverse_load


def contact_stress_basic(force, face_width, pinion_diameter, ratio, zone, elasticity, contact_ratio, helix):
    """σ_H0 = Z_H Z_E Z_ε Z_β √(F_t/(b d₁) (u+1)/u) [Pa]; F_t < 0 (the other flank) gives −σ_H0(|F_t|)."""
    force = np.asarray(force, dtype=float)
    return (np.sign(force) * zone * elasticity * contact_ratio * helix
            * np.sqrt(np.abs(force) / (face_width * pinion_diameter) * (ratio + 1.0) / ratio))


def contact_stress(basic, single_pair=1.0, application=1.0, mesh_load=1.0, dynamic=1.0, face_load=1.0,
                   transverse_load=1.0):
    """σ_H = Z_B σ_H0 √(K_A K_γ K_v K_Hβ K_Hα) [Pa]."""
    return (np.asarray(basic, dtype=float) * single_pair
            * math.sqrt(application * mesh_load * dynamic * face_load * transverse_load))


def bending_life_factor(cycles):
    """Y_NT [1]: 1 from 3·10⁶ load cycles on, (3·10⁶/N)^e below, at most the static 2.5."""
    n = np.asarray(cycles, dtype=float)
    factor = (BENDING_KNEE_CYCLES / n) ** BENDING_EXPONENT
    return np.clip(np.where(n >= BENDING_KNEE_CYCLES, 1.0, factor), 1.0, BENDING_STATIC_FACTOR)


def contact_life_factor(cycles):
    """Z_NT [1] of case-hardened steel (no pitting allowed), log-linear between the points."""
    n = np.asarray(cycles, dtype=float)
    points = np.array(CONTACT_LIFE_POINTS)
    return np.interp(np.log10(n), np.log10(points[:, 0]), points[:, 1])


def permissible_root_stress(root_limit, life_factor=1.0, minimum_safety=1.0, notch_sensitivity=1.0,
                            surface=1.0, size=1.0, stress_correction=BENDING_STRESS_CORRECTION):
    """σ_FP = σ_Flim Y_ST Y_NT / S_Fmin · Y_δrelT Y_RrelT Y_X [Pa]."""
    return root_limit * stress_correction * life_factor / minimum_safety * notch_sensitivity * surface * size


def permissible_contact_stress(contact_limit, life_factor=1.0, minimum_safety=1.0, lubricant=1.0,
                               velocity=1.0, roughness=1.0, work_hardening=1.0, size=1.0):
    """σ_HP = σ_Hlim Z_NT Z_L Z_v Z_R Z_W Z_X / S_Hmin [Pa]."""
    return (contact_limit * life_factor * lubricant * velocity * roughness * work_hardening * size
            / minimum_safety)


def safety_factor(permissible, stress, minimum_safety=1.0):
    """S = σ_P S_min / σ: the limit stress σ_G = σ_P S_min over the acting stress [1]."""
    return permissible * minimum_safety / np.asarray(stress, dtype=float)
