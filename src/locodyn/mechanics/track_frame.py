"""Kinematics of bodies in frames that follow the track centre line (trajectory coordinates).

Track frame at arc length σ: x along the centre line (forward), y in the track plane to the left,
z normal to the track plane, upwards. Its orientation follows the heading ψ_t (dψ_t/dσ = κ, the
horizontal curvature, positive to the left), the grade and the bank β of the track plane about x
(positive: left side up). The track library's cant angle φ raises the right rail for φ > 0, so
β = −φ (a left curve has φ > 0 and banks to the left).

A body moves with its own frame at σ_b (σ̇_b = V_b); its centre of gravity is at r = (0, y, z) in
that frame (z its height above the track plane) and its orientation differs from the frame's by
small angles (roll, pitch, yaw). With w1 = (β', κ sin β, κ cos β) and the frame's rates

    ω  = V w1                                                         frame angular velocity
    ω̇  = V̇ w1 + V² w2,   w2 = (0, κ' sin β + κ β' cos β, κ' cos β − κ β' sin β)
    a  = V̇ (e_x + w1 × r) + V² κ n_h + r̈ + 2 ω × ṙ + V² w2 × r + ω × (ω × r)

(n_h = (0, cos β, −sin β) the horizontal normal to the left: the centre line's curvature vector
is κ n_h; β'' = 0 because cant is linear in σ within a segment). Gravity in frame coordinates:
g (−sin θ, −sin β cos θ, −cos β cos θ), tan θ = the grade.

Functions here are compiled and return tuples (no allocation on the hot path).
"""

import math

from numba import njit

from ..constants import STANDARD_GRAVITY


@njit(cache=True)
def frame_rates(speed, curvature, curvature_derivative, bank, bank_derivative):
    """(ω_x, ω_y, ω_z, w1_x, w1_y, w1_z, a2_x, a2_y, a2_z): the frame's angular velocity [rad/s]
    at speed [m/s], w1 [1/m] (ω̇ = V̇ w1 + a2) and a2 = V² w2 [rad/s²]; curvature κ [1/m],
    dκ/dσ [1/m²], bank β [rad], dβ/dσ [rad/m]."""
    sb, cb = math.sin(bank), math.cos(bank)
    w1x, w1y, w1z = bank_derivative, curvature * sb, curvature * cb
    v2 = speed * speed
    a2y = v2 * (curvature_derivative * sb + curvature * bank_derivative * cb)
    a2z = v2 * (curvature_derivative * cb - curvature * bank_derivative * sb)
    return speed * w1x, speed * w1y, speed * w1z, w1x, w1y, w1z, 0.0, a2y, a2z


@njit(cache=True)
def cross(ax, ay, az, bx, by, bz):
    """a × b."""
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@njit(cache=True)
def transport_acceleration(speed, curvature, bank, wx, wy, wz, a2x, a2y, a2z, y, z, ydot, zdot):
    """V² κ n_h + 2 ω × ṙ + a2 × r + ω × (ω × r) [m/s²] for r = (0, y, z), ṙ = (0, ẏ, ż): the
    body's absolute acceleration less r̈ and the V̇ terms (frame rates from :func:`frame_rates`)."""
    v2k = speed * speed * curvature
    cx, cy, cz = cross(wx, wy, wz, 0.0, ydot, zdot)
    dx, dy, dz = cross(a2x, a2y, a2z, 0.0, y, z)
    ux, uy, uz = cross(wx, wy, wz, 0.0, y, z)
    ex, ey, ez = cross(wx, wy, wz, ux, uy, uz)
    return (2.0 * cx + dx + ex, v2k * math.cos(bank) + 2.0 * cy + dy + ey,
            -v2k * math.sin(bank) + 2.0 * cz + dz + ez)


@njit(cache=True)
def gravity(grade, bank):
    """Gravity per unit mass in frame coordinates [m/s²] for a grade [1] and a bank β [rad]."""
    cos_t = 1.0 / math.sqrt(1.0 + grade * grade)
    g = STANDARD_GRAVITY * cos_t
    return -STANDARD_GRAVITY * grade * cos_t, -g * math.sin(bank), -g * math.cos(bank)


@njit(cache=True)
def upward(grade, bank):
    """The global upward unit vector in frame coordinates (for potential energies)."""
    cos_t = 1.0 / math.sqrt(1.0 + grade * grade)
    return grade * cos_t, math.sin(bank) * cos_t, math.cos(bank) * cos_t


@njit(cache=True)
def rotation(roll, pitch, yaw):
    """R = R_z(yaw) R_y(pitch) R_x(roll) as 9 numbers, row-major: a body's axes in its frame."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
            sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
            -sp, cp * sr, cp * cr)


@njit(cache=True)
def relative_frame(delta, curvature, curvature_derivative, bank_a, bank_b, rise):
    """Frame B (at σ_A + delta [m]) seen from frame A: (R_AB row-major 9, offset 3).

    R_AB = R_x(β_A)ᵀ R_z(Δψ) R_x(β_B), B's axes in A's coordinates, with the heading change
    Δψ = κ Δ + κ' Δ²/2 of A's curvature; the offset of B's origin from the centre line's
    expansion x = Δ − κ²Δ³/6, y = κ Δ²/2 + κ' Δ³/6 in A's horizontal plane and rise [m]
    vertically — accurate to O(κ³ Δ⁴), micrometres over a vehicle's length.
    """
    psi = curvature * delta + 0.5 * curvature_derivative * delta * delta
    cp, sp = math.cos(psi), math.sin(psi)
    ca, sa = math.cos(bank_a), math.sin(bank_a)
    cb, sb = math.cos(bank_b), math.sin(bank_b)
    m00, m01, m02 = cp, -sp * cb, sp * sb
    m10, m11, m12 = sp, cp * cb, -cp * sb
    m20, m21, m22 = 0.0, sb, cb
    d2 = delta * delta
    hx = delta - curvature * curvature * d2 * delta / 6.0
    hy = 0.5 * curvature * d2 + curvature_derivative * d2 * delta / 6.0
    return ((m00, m01, m02,
             ca * m10 + sa * m20, ca * m11 + sa * m21, ca * m12 + sa * m22,
             -sa * m10 + ca * m20, -sa * m11 + ca * m21, -sa * m12 + ca * m22),
            (hx, ca * hy + sa * rise, -sa * hy + ca * rise))
