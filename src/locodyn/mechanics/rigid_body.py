"""Newton–Euler equations of a rigid body in trajectory coordinates (its own track frame).

The body's frame runs along the centre line at its arc length σ_b with speed V_b
(:mod:`.track_frame`); the body's centre of gravity sits at r = (0, y, z) in it. Newton, with
the frame acceleration of :mod:`.track_frame` and F every force but gravity:

    m [V̇_b (e_x + w1 × r) + r̈ + a_t] = F + m g        (a_t: transport_acceleration)

The x row gives V̇_b (r̈_x = 0: the frame follows the body), the y and z rows ÿ and z̈.
Euler, with small rotations q = (roll, pitch, yaw) relative to the frame, principal inertias I
along the frame's axes, absolute angular velocity Ω = ω + q̇ (+ a wheelset's spin about y):

    I (ω̇ + q̈) + Ω × (I Ω) = M

so q̈ = I⁻¹ (M − Ω × I Ω) − ω̇. A spinning wheelset's I_y Ω_y gives the gyroscopic moments
(yaw rate → roll moment and back). Kinetic energy ½ m |v|² + ½ Ωᵀ I Ω, v = V_b e_x + ω × r + ṙ.

A point P fixed to the body at r from the centre of gravity has the acceleration
a_P = a_G + α × r + Ω × (Ω × r) (α = Ω̇, the body's angular acceleration), so an accelerometer
there reads the specific force f_P = f_G + α × r + Ω × (Ω × r), f = a − g (rigid-body kinematics,
e.g. Shabana, Dynamics of Multibody Systems, 4th ed., §2.7).
"""

from numba import njit

from .track_frame import cross


@njit(cache=True)
def translational_accelerations(mass, fx, fy, fz, gx, gy, gz, tx, ty, tz, w1x, w1y, w1z, y, z):
    """(V̇_b [m/s²], ÿ, z̈ [m/s²]) from the forces F [N] (frame coordinates, gravity excluded),
    gravity per unit mass g [m/s²], the transport acceleration a_t [m/s²], w1 [1/m] and the
    centre of gravity's (y, z) [m] in the frame."""
    # w1 × r, r = (0, y, z): its x part multiplies V̇ in the tangential row
    kx, ky, kz = cross(w1x, w1y, w1z, 0.0, y, z)
    speed_rate = (fx / mass + gx - tx) / (1.0 + kx)
    return speed_rate, fy / mass + gy - ty - speed_rate * ky, fz / mass + gz - tz - speed_rate * kz


@njit(cache=True)
def rotational_accelerations(ixx, iyy, izz, mx, my, mz, ox, oy, oz, dwx, dwy, dwz):
    """q̈ [rad/s²] from the moments M [N·m] about the centre of gravity (frame coordinates), the
    absolute angular velocity Ω [rad/s] and the frame's angular acceleration ω̇ [rad/s²]."""
    gx, gy, gz = cross(ox, oy, oz, ixx * ox, iyy * oy, izz * oz)
    return (mx - gx) / ixx - dwx, (my - gy) / iyy - dwy, (mz - gz) / izz - dwz


@njit(cache=True)
def absolute_velocity(speed, wx, wy, wz, y, z, ydot, zdot):
    """v = V e_x + ω × r + ṙ [m/s] of the centre of gravity, frame coordinates."""
    ux, uy, uz = cross(wx, wy, wz, 0.0, y, z)
    return speed + ux, ydot + uy, zdot + uz


@njit(cache=True)
def point_specific_force(fx, fy, fz, ox, oy, oz, ax, ay, az, rx, ry, rz):
    """f_P = f_G + α × r + Ω × (Ω × r) [m/s²]: the specific force at a point r [m] from the
    centre of gravity of a rigid body whose centre of gravity has the specific force f_G [m/s²],
    angular velocity Ω [rad/s] and angular acceleration α [rad/s²], all in one set of axes."""
    tx, ty, tz = cross(ax, ay, az, rx, ry, rz)
    ux, uy, uz = cross(ox, oy, oz, rx, ry, rz)
    cx, cy, cz = cross(ox, oy, oz, ux, uy, uz)
    return fx + tx + cx, fy + ty + cy, fz + tz + cz
