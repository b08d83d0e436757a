"""Longitudinal rolling contact with transient creep, well posed at zero speed.

The contact's tangential deformation is a state, expressed as the transient creepage ξ [1] (the
deformation divided by the relaxation length L). It obeys

    L dξ/dt = (v − ω r) − V ξ,    V = (|ω r| + |v|) / 2  (mean rolling speed, Kalker's reference),

so that in steady rolling ξ = (v − ω r)/V, the steady creepage, and at standstill (V = 0, no slip)
ξ is held: the contact sticks with the force of its deformation. A sliding wheel at rest has
V = |ω r|/2 and ξ → ±2, where every saturating creep law gives μQ: the force stays bounded.
The force is the creep law's (by id, :mod:`.creep`) at ξ; Polach 2005's friction falls with the
slip velocity |ω r − v|.

L is Kalker's linear creep stiffness over Mindlin's tangential contact stiffness of the same
ellipse, L = G a b C11 / (4 G c/(2 − ν)) = c C11 (2 − ν)/4 with c = √(ab) (equal materials).

The deformation is damped like a Kelvin–Voigt element, F = F_law(ξ) (1 + τ ξ̇/ξ): the damping
force is the law's secant stiffness F/ξ times τ ξ̇, so it fades where the law saturates (the
force stays bounded by μQ in sliding, where ξ̇ → 0) and vanishes in steady rolling. Without it the
wheelset spinning against its contact springs at standstill would be undamped.
"""

import math

import numpy as np
from numba import njit
from scipy.optimize import minimize_scalar

from .creep import (
    POLACH_2005,
    SETTING_COEFFICIENT_B,
    SETTING_RATIO_A,
    creep_forces_kernel,
    creep_forces_with_coefficients,
)
from .polach import falling_friction


def relaxation_length_factor(c11, poisson_ratio):
    """L / c [1] for the relaxation length of a contact with Kalker coefficient C11."""
    return c11 * (2.0 - poisson_ratio) / 4.0


@njit(cache=True)
def contact_friction(law_id, static_friction, slip_velocity, settings):
    """Friction coefficient [1] the law uses: falling with slip velocity [m/s] for Polach 2005."""
    if law_id == POLACH_2005:
        return falling_friction(static_friction, slip_velocity, settings[SETTING_RATIO_A],
                                settings[SETTING_COEFFICIENT_B])
    return static_friction


@njit(cache=True)
def longitudinal_contact(
    wheel_speed, vehicle_speed, creepage, normal_force, a, b, shear_modulus, c11, c22, c23,
    relaxation_factor, damping_time, static_friction, law_id, settings,
):
    """Force on the wheel [N] (forward positive), dξ/dt [1/s], slip velocity [m/s] and μ [1].

    wheel_speed ω r [m/s] (circumferential speed of the wheel at the contact); vehicle_speed [m/s];
    creepage ξ [1] (state, CONTACT sign: positive when the wheel lags, force then negative);
    normal_force [N]; a, b [m] semi-axes; shear_modulus [Pa]; c11, c22, c23 Kalker's
    coefficients at a/b [1]; relaxation_factor L/c [1]; damping_time τ [s] of the contact
    deformation's damping; static_friction μ0 [1]; the creep law's id and settings
    (:func:`.creep.creep_settings`).
    """
    slip_velocity = wheel_speed - vehicle_speed
    rolling_speed = 0.5 * (abs(wheel_speed) + abs(vehicle_speed))
    friction = contact_friction(law_id, static_friction, slip_velocity, settings)
    if a <= 0.0:
        # wheel lifted: no force, the deformation relaxes over one nominal length
        return 0.0, -rolling_speed * creepage / 0.01, slip_velocity, friction
    relaxation_length = relaxation_factor * math.sqrt(a * b)
    creepage_rate = (-slip_velocity - rolling_speed * creepage) / relaxation_length
    fx, _, _ = creep_forces_with_coefficients(
        law_id, a, b, normal_force, creepage, 0.0, 0.0, static_friction, shear_modulus,
        c11, c22, c23, slip_velocity, settings,
    )
    if creepage != 0.0:
        secant = fx / creepage
    else:  # the linear limit of every law: −G a b C11 (Polach 2005: times (k_A + k_S)/2)
        secant = creep_forces_with_coefficients(
            law_id, a, b, normal_force, 1e-9, 0.0, 0.0, static_friction, shear_modulus,
            c11, c22, c23, slip_velocity, settings,
        )[0] / 1e-9
    fx += secant * damping_time * creepage_rate
    bound = friction * normal_force  # the damping must not lift the force above friction
    fx = min(max(fx, -bound), bound)
    return fx, creepage_rate, slip_velocity, friction


@njit(cache=True)
def steady_creep_force(
    slip_velocity, vehicle_speed, normal_force, a, b, shear_modulus, poisson_ratio,
    static_friction, law_id, settings,
):
    """Steady longitudinal creep force [N] at a slip velocity ω r − v [m/s] and speed v [m/s].

    The steady characteristic of :func:`longitudinal_contact`: ξ = −w/V with the mean rolling
    speed V.
    """
    rolling_speed = 0.5 * (abs(vehicle_speed + slip_velocity) + abs(vehicle_speed))
    if rolling_speed == 0.0 or a <= 0.0:
        return 0.0
    fx, _, _ = creep_forces_kernel(
        law_id, a, b, normal_force, -slip_velocity / rolling_speed, 0.0, 0.0, static_friction,
        shear_modulus, poisson_ratio, slip_velocity, settings,
    )
    return fx


@njit(cache=True)
def in_macro_slip(creepage, slip_velocity, vehicle_speed, normal_force, a, b, shear_modulus,
                  c11, c22, c23, static_friction, law_id, settings):
    """Whether a contact is in macro-slip: past its adhesion maximum, or beyond full slip.

    A law with falling friction (Polach 2005) has an adhesion maximum: macro-slip when the force
    falls if the creepage grows further, at the contact's rolling speed V with slip velocity |ξ| V.
    The others saturate without a maximum (Kalker linear, bounded by μN here, does not saturate at
    all): macro-slip beyond full slip, |ξ| k0 ≥ 3 μ N, k0 the law's own creep stiffness at zero
    creepage, i.e. the creepage at which the adhesion area vanishes in the saturation of the
    linear theory (Vermeulen & Johnson 1964). A contact sticking at standstill holds a small
    deformation and is in neither. Units and Kalker coefficients as in :func:`longitudinal_contact`
    (given, as a/b does not change with the load: the output of every sample evaluates this).
    """
    if creepage == 0.0 or a <= 0.0 or b <= 0.0 or normal_force <= 0.0:
        return False
    if law_id == POLACH_2005:
        return _past_maximum(creepage, slip_velocity, vehicle_speed, normal_force, a, b, shear_modulus,
                             c11, c22, c23, static_friction, law_id, settings)
    small = 1e-9
    stiffness = abs(creep_forces_with_coefficients(law_id, a, b, normal_force, small, 0.0, 0.0,
                                                   static_friction, shear_modulus, c11, c22, c23, 0.0,
                                                   settings)[0]) / small
    friction = contact_friction(law_id, static_friction, slip_velocity, settings)
    return abs(creepage) * stiffness >= 3.0 * friction * normal_force


@njit(cache=True)
def _past_maximum(creepage, slip_velocity, vehicle_speed, normal_force, a, b, shear_modulus,
                  c11, c22, c23, static_friction, law_id, settings):
    rolling_speed = 0.5 * (abs(vehicle_speed + slip_velocity) + abs(vehicle_speed))
    here = 0.0
    further = 0.0
    for k in range(2):
        xi = creepage * (1.0 + 1e-4 * k)
        fx, _, _ = creep_forces_with_coefficients(
            law_id, a, b, normal_force, xi, 0.0, 0.0, static_friction, shear_modulus,
            c11, c22, c23, -xi * rolling_speed, settings,
        )
        if k == 0:
            here = abs(fx)
        else:
            further = abs(fx)
    return further < here


def adhesion_limit(vehicle_speed, normal_force, a, b, shear_modulus, poisson_ratio,
                   static_friction, law_id, settings) -> float:
    """Largest steady creep force [N] of one contact at a speed [m/s] (maximum over the slip)."""
    slips = np.geomspace(1e-5, 40.0, 600)
    args = (vehicle_speed, normal_force, a, b, shear_modulus, poisson_ratio, static_friction,
            law_id, settings)
    forces = [steady_creep_force(w, *args) for w in slips]
    best = int(np.argmax(forces))
    bracket = (slips[max(best - 1, 0)], slips[min(best + 1, slips.size - 1)])
    found = minimize_scalar(lambda w: -steady_creep_force(w, *args), bounds=bracket, method="bounded")
    return max(float(forces[best]), -float(found.fun))
