"""One wheel–rail contact point of a 3-D wheelset: frame, normal force, creep with spin.

Contact frame (track-frame coordinates) of a point with contact angle γ on side σ (+1 left,
−1 right) of a wheelset yawed by ψ: δ = σ γ, and

    e_x = (cos ψ, sin ψ, 0),  t = (−sin ψ cos δ, cos ψ cos δ, sin δ),  n = (sin ψ sin δ, −cos ψ sin δ, cos δ)

(n the normal on the wheel, pointing out of the rail; e_x × t = n). The contact angle is positive
when the normal force on the wheel points towards the track centre (:mod:`.geometry`).

Normal contact: elastic, Hertz, N = C_h δ^1.5 (1 + χ δ̇) for a penetration δ > 0 (Hunt–Crossley
damping χ [s/m]: it vanishes with the penetration, so the force never pulls), the ellipse from
the curvatures at the point (:func:`.hertz.hertz_from_approach_kernel`). Why elastic rather than
constrained: a wheel that lifts, a second contact point on the flange and the jump between tread
and flange need no special case, and the stiffness costs nothing to an implicit integrator.

Tangential contact: transient creep in three directions (DESIGN §4.4). The contact's tangential
deformation is a state per direction, expressed as creepages ξ_x, ξ_y [1] and spin φ [1/m]:

    L dξ/dt = w − V ξ        (w: the wheel material's slip velocity along e_x, t; V rolling speed)
    L dφ/dt = Ω·n − V φ

so that in steady rolling ξ = w/V and φ = Ω·n/V, the steady creepages with spin (L is formed
from √(ab), at least :data:`MINIMUM_SIZE`, and the states follow the point's kinematics out of
contact too, so touch-down and lift-off are smooth), and at
standstill the contact sticks with the force of its deformation (:mod:`.transient_creep`); V is
the mean of the circumferential and the forward speed; L the relaxation length of
:func:`.transient_creep.relaxation_length_factor`. Forces from the creep law (by id, any of the
library's), damped like :func:`.transient_creep.longitudinal_contact` and bounded by μN.

Rolling fast, the states follow the kinematics within the relaxation time L/V (about 0.2 ms at
55 m/s) and add to the model only stiff, fast modes: :func:`steady_tangential_contact` is their
limit, the steady creep law at the kinematic creepages, for use above a chosen speed.
"""

import math

from numba import njit

from .creep import creep_forces_with_coefficients
from .kalker import kalker_coefficients_kernel
from .transient_creep import contact_friction

MINIMUM_SIZE = 2.0e-3
"""Smallest √(ab) [m] the relaxation length is formed from (see :func:`tangential_contact`)."""


@njit(cache=True)
def contact_frame(contact_angle, side_sign, yaw):
    """(e_x, t, n) as 9 numbers of the contact point's frame in track-frame coordinates."""
    delta = side_sign * contact_angle
    cd, sd = math.cos(delta), math.sin(delta)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (cy, sy, 0.0, -sy * cd, cy * cd, sd, sy * sd, -cy * sd, cd)


@njit(cache=True)
def tangential_contact(law_id, settings, a, b, normal_force, creepage_x, creepage_y, spin,
                       slip_x, slip_y, spin_slip, rolling_speed, relaxation_factor, damping_time,
                       static_friction, shear_modulus, poisson_ratio):
    """Creep forces on the wheel and the creep states' rates of one contact point.

    creepage_x, creepage_y [1], spin [1/m]: the states; slip_x, slip_y [m/s]: the wheel
    material's velocity relative to the rail along e_x and t; spin_slip Ω·n [rad/s];
    rolling_speed V [m/s]; relaxation_factor L/√(ab) [1]; damping_time τ [s]; static friction
    μ0 [1]; shear modulus G [Pa]; Poisson's ratio [1]. Returns (F_x, F_y [N] along e_x, t,
    M_z [N·m] about n, dξ_x/dt, dξ_y/dt [1/s], dφ/dt [1/(m s)], μ [1]).
    """
    slip_velocity = math.sqrt(slip_x * slip_x + slip_y * slip_y)
    friction = contact_friction(law_id, static_friction, slip_velocity, settings)
    # the relaxation length shrinks with the patch but not below that of a patch of
    # MINIMUM_SIZE: a point touching down or lifting off keeps finite time constants, and out of
    # contact the states keep following the point's kinematic creepages, so the force at
    # touch-down starts from the right creepage instead of from a jump
    length = relaxation_factor * max(math.sqrt(max(a * b, 0.0)), MINIMUM_SIZE)
    rate_x = (slip_x - rolling_speed * creepage_x) / length
    rate_y = (slip_y - rolling_speed * creepage_y) / length
    rate_spin = (spin_slip - rolling_speed * spin) / length
    if not (a > 0.0 and b > 0.0 and normal_force > 0.0):
        return 0.0, 0.0, 0.0, rate_x, rate_y, rate_spin, friction
    fx, fy, mz, c11, c22, c23 = _law_forces(law_id, settings, a, b, normal_force, creepage_x,
                                            creepage_y, spin, slip_velocity, static_friction,
                                            shear_modulus, poisson_ratio)
    # Kelvin–Voigt damping of the deformation with the law's secant stiffness (fades in sliding)
    small = 1e-9
    if creepage_x != 0.0:
        secant_x = fx / creepage_x
    else:
        secant_x = creep_forces_with_coefficients(law_id, a, b, normal_force, small, 0.0, 0.0,
                                                  static_friction, shear_modulus, c11, c22, c23,
                                                  slip_velocity, settings)[0] / small
    if creepage_y != 0.0:
        secant_y = (fy - creep_forces_with_coefficients(
            law_id, a, b, normal_force, creepage_x, 0.0, spin, static_friction, shear_modulus,
            c11, c22, c23, slip_velocity, settings)[1]) / creepage_y
    else:
        secant_y = creep_forces_with_coefficients(law_id, a, b, normal_force, 0.0, small, 0.0,
                                                  static_friction, shear_modulus, c11, c22, c23,
                                                  slip_velocity, settings)[1] / small
    fx, fy = _bounded(fx + secant_x * damping_time * rate_x, fy + secant_y * damping_time * rate_y,
                      friction * normal_force)
    return fx, fy, mz, rate_x, rate_y, rate_spin, friction


@njit(cache=True)
def steady_tangential_contact(law_id, settings, a, b, normal_force, slip_x, slip_y, spin_slip,
                              rolling_speed, static_friction, shear_modulus, poisson_ratio):
    """Creep forces on the wheel of one rolling contact point from the steady creep law.

    The limit of :func:`tangential_contact` when the deformation follows the kinematics without
    lag (its relaxation time L/V short against the motion): the creepages are the kinematic
    ones, ξ_x = w_x/V, ξ_y = w_y/V, φ = Ω·n/V, and the deformation's damping vanishes. Arguments
    as there; rolling_speed V > 0 [m/s]. Returns (F_x, F_y [N], M_z [N·m], ξ_x, ξ_y [1],
    φ [1/m], μ [1]).
    """
    slip_velocity = math.sqrt(slip_x * slip_x + slip_y * slip_y)
    friction = contact_friction(law_id, static_friction, slip_velocity, settings)
    creepage_x, creepage_y, spin = slip_x / rolling_speed, slip_y / rolling_speed, spin_slip / rolling_speed
    if not (a > 0.0 and b > 0.0 and normal_force > 0.0):
        return 0.0, 0.0, 0.0, creepage_x, creepage_y, spin, friction
    fx, fy, mz, _, _, _ = _law_forces(law_id, settings, a, b, normal_force, creepage_x, creepage_y,
                                      spin, slip_velocity, static_friction, shear_modulus,
                                      poisson_ratio)
    fx, fy = _bounded(fx, fy, friction * normal_force)
    return fx, fy, mz, creepage_x, creepage_y, spin, friction


@njit(cache=True)
def _law_forces(law_id, settings, a, b, normal_force, creepage_x, creepage_y, spin, slip_velocity,
                static_friction, shear_modulus, poisson_ratio):
    """The creep law's (F_x, F_y [N], M_z [N·m]) at the creepages, and Kalker's C11, C22, C23 of
    the ellipse (the transient contact's secant stiffnesses need them)."""
    c11, c22, c23 = kalker_coefficients_kernel(a / b, poisson_ratio)
    fx, fy, mz = creep_forces_with_coefficients(
        law_id, a, b, normal_force, creepage_x, creepage_y, spin, static_friction, shear_modulus,
        c11, c22, c23, slip_velocity, settings)
    return fx, fy, mz, c11, c22, c23


@njit(cache=True)
def _bounded(fx, fy, bound):
    """The tangential force (fx, fy) [N], scaled down to the friction bound [N] if beyond it."""
    magnitude = math.sqrt(fx * fx + fy * fy)
    if magnitude > bound:
        scale = bound / magnitude
        return fx * scale, fy * scale
    return fx, fy
