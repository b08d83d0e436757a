"""Force laws of suspension elements and the kinematics of their attachment points.

An element joins body A at point P_A and body B at point P_B. Both points are expressed in A's
track frame (B's through the relative pose of the two frames, :func:`.track_frame.relative_frame`);
the deflection is d = (P_B − P_A) − d0, d0 the separation at the nominal position on straight
track (zero for a bushing whose two points coincide), and ḋ = v_B − v_A the points' relative
absolute velocity. Every law returns the force on B (−that on A) in A's frame coordinates:

- spring–damper (a bushing): F = −(k ∘ d + c ∘ ḋ), per axis;
- damper with series stiffness (Maxwell element along one axis): the damper's own elongation u is
  a state, F = −k_s (d − u), c u̇ = k_s (d − u);
- bump stop along one axis: F = −sign(d) f(|d|) from a table of (deflection, force) pairs starting
  at 0 (a clearance is a run of zero forces), linear between points and past the last;
- friction damper along one axis: F = −F_0 tanh(ḋ / v_0), dry friction regularised over v_0;
- traction rod: an axial spring–damper along the line between its two end points, of nominal
  length L0 = |d0|: F = −(k δ + c δ̇) e, δ = |P_B − P_A| − L0, e the unit vector from A to B;
- torsion (an anti-roll bar about x, a bogie's yaw stiffness about z): M = −(k θ + c θ̇) about one
  axis, θ the relative rotation of B against A.
"""

import math

from numba import njit

from .track_frame import cross

SPRING_DAMPER, SERIES_DAMPER, BUMP_STOP, FRICTION_DAMPER, TRACTION_ROD = 0, 1, 2, 3, 4
FORCE_LAWS = ("spring_damper", "series_damper", "bump_stop", "friction_damper", "traction_rod")
"""Force elements by name; the index is the law's id in compiled code."""
TORSION_LAWS = ("anti_roll_bar", "torsion_spring")
"""Torsion elements: an anti-roll bar (about x) and a rotational spring–damper about any axis."""


@njit(cache=True)
def point_motion(y, z, r, vx, vy, vz, ox, oy, oz, px, py, pz):
    """Position and absolute velocity (6 numbers) [m, m/s], frame coordinates, of a point of a
    body at (px, py, pz) [m] in its body axes: r + R p and v + Ω × (R p); r = (0, y, z), R the
    body's rotation (row-major 9 numbers, :func:`.track_frame.rotation`), v, Ω its absolute velocity
    [m/s] and angular velocity [rad/s]."""
    qx = r[0] * px + r[1] * py + r[2] * pz
    qy = r[3] * px + r[4] * py + r[5] * pz
    qz = r[6] * px + r[7] * py + r[8] * pz
    wx, wy, wz = cross(ox, oy, oz, qx, qy, qz)
    return qx, y + qy, z + qz, vx + wx, vy + wy, vz + wz


@njit(cache=True)
def rotate(r, x, y, z):
    """R (x, y, z) for R row-major 9 numbers."""
    return (r[0] * x + r[1] * y + r[2] * z, r[3] * x + r[4] * y + r[5] * z,
            r[6] * x + r[7] * y + r[8] * z)


@njit(cache=True)
def rotate_back(r, x, y, z):
    """Rᵀ (x, y, z) for R row-major 9 numbers."""
    return (r[0] * x + r[3] * y + r[6] * z, r[1] * x + r[4] * y + r[7] * z,
            r[2] * x + r[5] * y + r[8] * z)


@njit(cache=True)
def spring_damper(d, rate, k, c):
    """Force on B [N] along one axis: −(k d + c ḋ); d [m], ḋ [m/s], k [N/m], c [N·s/m]."""
    return -(k * d + c * rate)


@njit(cache=True)
def series_damper(d, elongation, series_stiffness, damping):
    """(force on B [N], du/dt [m/s]) of a damper c [N·s/m] in series with a stiffness k_s [N/m],
    at deflection d [m] and damper elongation u [m]."""
    force = series_stiffness * (d - elongation)
    return -force, force / damping


@njit(cache=True)
def bump_stop(d, deflections, forces):
    """Force on B [N] of an odd bump stop at deflection d [m]: −sign(d) f(|d|), f linear in the
    table (deflections [m] from 0, increasing; forces [N]) and extrapolated with its last slope."""
    x = abs(d)
    n = deflections.size
    if x >= deflections[n - 1]:
        slope = (forces[n - 1] - forces[n - 2]) / (deflections[n - 1] - deflections[n - 2])
        f = forces[n - 1] + slope * (x - deflections[n - 1])
    else:
        k = 0
        while deflections[k + 1] < x:
            k += 1
        t = (x - deflections[k]) / (deflections[k + 1] - deflections[k])
        f = forces[k] + t * (forces[k + 1] - forces[k])
    return -f if d > 0.0 else f


@njit(cache=True)
def bump_stop_energy(d, deflections, forces):
    """Strain energy [J] stored in the bump stop at deflection d [m] (the integral of f)."""
    x = abs(d)
    energy = 0.0
    n = deflections.size
    for k in range(n - 1):
        a, b = deflections[k], deflections[k + 1]
        if x <= a:
            return energy
        top = min(x, b)
        fa = forces[k]
        fb = forces[k] + (forces[k + 1] - forces[k]) * (top - a) / (b - a)
        energy += 0.5 * (fa + fb) * (top - a)
    if x > deflections[n - 1]:
        slope = (forces[n - 1] - forces[n - 2]) / (deflections[n - 1] - deflections[n - 2])
        over = x - deflections[n - 1]
        energy += forces[n - 1] * over + 0.5 * slope * over * over
    return energy


@njit(cache=True)
def friction_damper(rate, friction_force, reference_speed):
    """Force on B [N]: −F_0 tanh(ḋ / v_0); ḋ [m/s], F_0 [N], v_0 [m/s]."""
    return -friction_force * math.tanh(rate / reference_speed)


@njit(cache=True)
def traction_rod(dx, dy, dz, vx, vy, vz, length, stiffness, damping):
    """(force on B (3) [N], stretch [m], stretch rate [m/s]) of a rod between two points
    separated by (dx, dy, dz) [m] (B − A) moving apart at (vx, vy, vz) [m/s]; nominal length [m],
    axial stiffness [N/m] and damping [N·s/m]."""
    distance = math.sqrt(dx * dx + dy * dy + dz * dz)
    ex, ey, ez = dx / distance, dy / distance, dz / distance
    stretch = distance - length
    rate = ex * vx + ey * vy + ez * vz
    f = -(stiffness * stretch + damping * rate)
    return f * ex, f * ey, f * ez, stretch, rate


@njit(cache=True)
def small_angles(r):
    """(roll, pitch, yaw) [rad] of a near-identity rotation R (row-major 9 numbers): its skew part."""
    return 0.5 * (r[7] - r[5]), 0.5 * (r[2] - r[6]), 0.5 * (r[3] - r[1])
