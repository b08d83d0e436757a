"""Component kind ``torsion_element``: a rotational spring–damper between two bodies about one axis.

An anti-roll bar (about x, between carbody and bogie frame) or a bogie's yaw stiffness and yaw
damping (about z). The relative rotation θ of B against A is the skew part of R_Aᵀ R_AB R_B
(small angles, the frames' own relative rotation in curves and transitions included); its rate
is the difference of the bodies' absolute angular velocities. M = −(k θ + c θ̇) on B, −M on A.
"""

from numba import njit

from ..mechanics.suspension import rotate, rotate_back, small_angles
from ..mechanics.track_frame import relative_frame, rotation
from .base import Kind, Output, Parameter, Port, Stage, kind_columns
from .rigid_body import M, N_MOTION

PARAMETERS = (
    Parameter("axis", "1", "axis of the rotation: 0 x (roll), 1 y (pitch), 2 z (yaw)"),
    Parameter("stiffness", "N m/rad", "torsional stiffness"),
    Parameter("damping", "N m s/rad", "torsional damping", default=0.0),
)
PORTS = (
    Port("motion_a", "1", "in", "motion of body A (rigid_body motion port)", count=N_MOTION),
    Port("motion_b", "1", "in", "motion of body B (rigid_body motion port)", count=N_MOTION),
    Port("moment_a", "N m", "add", "into body A's moment", count=3),
    Port("moment_b", "N m", "add", "into body B's moment", count=3),
    Port("moment", "N m", "out", "moment on body B about the axis"),
    Port("rotation", "rad", "out", "rotation of B relative to A about the axis"),
    Port("elastic_energy", "J", "add", "strain energy", optional=True),
    Port("loss", "W", "add", "power dissipated", optional=True),
)
P, L, _ = kind_columns(PARAMETERS, PORTS)


@njit(cache=True)
def _product(a, b):
    """a b for 3×3 matrices as row-major 9-tuples."""
    return (a[0] * b[0] + a[1] * b[3] + a[2] * b[6], a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
            a[0] * b[2] + a[1] * b[5] + a[2] * b[8],
            a[3] * b[0] + a[4] * b[3] + a[5] * b[6], a[3] * b[1] + a[4] * b[4] + a[5] * b[7],
            a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
            a[6] * b[0] + a[7] * b[3] + a[8] * b[6], a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
            a[6] * b[2] + a[7] * b[5] + a[8] * b[8])


@njit(cache=True)
def moments(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        ma, mb = l[i, L.motion_a], l[i, L.motion_b]
        ra = rotation(s[ma + M.roll], s[ma + M.pitch], s[ma + M.yaw])
        rb = rotation(s[mb + M.roll], s[mb + M.pitch], s[mb + M.yaw])
        rab, _ = relative_frame(
            s[mb + M.arc_length] - s[ma + M.arc_length], s[ma + M.curvature],
            s[ma + M.curvature_derivative], s[ma + M.bank], s[mb + M.bank], 0.0)
        rat = (ra[0], ra[3], ra[6], ra[1], ra[4], ra[7], ra[2], ra[5], ra[8])
        angles = small_angles(_product(rat, _product(rab, rb)))
        wx, wy, wz = rotate(rab, s[mb + M.angular_velocity_x], s[mb + M.angular_velocity_y],
                            s[mb + M.angular_velocity_z])
        relative = (wx - s[ma + M.angular_velocity_x], wy - s[ma + M.angular_velocity_y],
                    wz - s[ma + M.angular_velocity_z])
        axis = int(p[i, P.axis])
        angle, rate = angles[axis], relative[axis]
        moment = -(p[i, P.stiffness] * angle + p[i, P.damping] * rate)
        mx, my, mz = 0.0, 0.0, 0.0
        if axis == 0:
            mx = moment
        elif axis == 1:
            my = moment
        else:
            mz = moment
        s[l[i, L.moment_a]] -= mx
        s[l[i, L.moment_a] + 1] -= my
        s[l[i, L.moment_a] + 2] -= mz
        bx, by, bz = rotate_back(rab, mx, my, mz)
        s[l[i, L.moment_b]] += bx
        s[l[i, L.moment_b] + 1] += by
        s[l[i, L.moment_b] + 2] += bz
        s[l[i, L.moment]] = moment
        s[l[i, L.rotation]] = angle
        s[l[i, L.elastic_energy]] += 0.5 * p[i, P.stiffness] * angle * angle
        s[l[i, L.loss]] += p[i, P.damping] * rate * rate


KIND = Kind(
    name="torsion_element",
    description=__doc__,
    parameters=PARAMETERS,
    ports=PORTS,
    stages=(Stage("moments", moments, reads=("motion_a", "motion_b"),
                  writes=("moment_a", "moment_b", "moment", "rotation", "elastic_energy", "loss")),),
    outputs=(
        Output("element_moment", "moment", "N m", "moment of the torsion element on its body B"),
        Output("element_rotation", "rotation", "rad", "rotation of the torsion element's body B "
               "relative to its body A"),
    ),
)
