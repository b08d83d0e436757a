"""Component kind ``floor_point``: an accelerometer fixed to a body at a point off its centre of gravity.

Each instance is one point P of a body (a carbody's floor point, where EN 12299 and EN 14363
measure the ride) at r from the body's centre of gravity, in body axes. It reads what the body
publishes (:mod:`.rigid_body`): the specific force at the centre of gravity in body axes, less
1 g vertically (port ``acceleration``), its absolute angular velocity Ω and angular acceleration
α in frame coordinates (``motion``, ``angular_acceleration``) and its orientation relative to the
frame, and reports what an accelerometer at P reads, in the same convention:

    f_P = f_G + α_b × r + Ω_b × (Ω_b × r),   Ω_b = Rᵀ Ω,  α_b = Rᵀ α

(:func:`locodyn.mechanics.rigid_body.point_specific_force`; R the body's axes in its frame,
:func:`locodyn.mechanics.track_frame.rotation`). At r = 0 it is the body's own reading. It runs
only when results are sampled: nothing of it is on the integrator's path.
"""

from numba import njit

from ..mechanics.rigid_body import point_specific_force
from ..mechanics.track_frame import rotation
from .base import Kind, Output, Parameter, Port, Stage, kind_columns
from .rigid_body import AXES, M, N_MOTION

PARAMETERS = (
    Parameter("point_x", "m", "position of the point relative to the body's centre of gravity, "
              "body x (forward)"),
    Parameter("point_y", "m", "the same, body y (to the left)"),
    Parameter("point_z", "m", "the same, body z (upwards)"),
)
PORTS = (
    Port("body_acceleration", "m/s2", "in", "the body's accelerometer reading at its centre of "
         "gravity, body axes, less 1 g vertically", count=3),
    Port("body_motion", "1", "in", "the body's motion port (orientation and absolute angular "
         "velocity [rad/s])", count=N_MOTION),
    Port("body_angular_acceleration", "rad/s2", "in", "the body's absolute angular acceleration, "
         "frame coordinates", count=3),
    Port("acceleration", "m/s2", "out", "what an accelerometer at the point reads, body axes, less "
         "1 g vertically", count=3),
)
P, L, _ = kind_columns(PARAMETERS, PORTS)


@njit(cache=True)
def accelerometer(t, y, dydt, s, p, l, x, d):
    """The specific force at each point, body axes, less 1 g vertically [m/s²]."""
    for i in range(p.shape[0]):
        m = l[i, L.body_motion]
        r = rotation(s[m + M.roll], s[m + M.pitch], s[m + M.yaw])
        w = m + M.angular_velocity_x
        a = l[i, L.body_angular_acceleration]
        # Rᵀ v: the body-axis components of a frame vector v
        ox = r[0] * s[w] + r[3] * s[w + 1] + r[6] * s[w + 2]
        oy = r[1] * s[w] + r[4] * s[w + 1] + r[7] * s[w + 2]
        oz = r[2] * s[w] + r[5] * s[w + 1] + r[8] * s[w + 2]
        ax = r[0] * s[a] + r[3] * s[a + 1] + r[6] * s[a + 2]
        ay = r[1] * s[a] + r[4] * s[a + 1] + r[7] * s[a + 2]
        az = r[2] * s[a] + r[5] * s[a + 1] + r[8] * s[a + 2]
        g = l[i, L.body_acceleration]
        fx, fy, fz = point_specific_force(s[g], s[g + 1], s[g + 2], ox, oy, oz, ax, ay, az,
                                          p[i, P.point_x], p[i, P.point_y], p[i, P.point_z])
        out = l[i, L.acceleration]
        s[out] = fx
        s[out + 1] = fy
        s[out + 2] = fz


KIND = Kind(
    name="floor_point",
    description=__doc__,
    parameters=PARAMETERS,
    ports=PORTS,
    stages=(
        Stage("accelerometer", accelerometer,
              reads=("body_acceleration", "body_motion", "body_angular_acceleration"),
              writes=("acceleration",), role="output"),
    ),
    outputs=(
        Output("floor_acceleration", "acceleration", "m/s2",
               "acceleration at the floor point as an accelerometer fixed to the carbody there "
               "measures it (specific force in carbody axes, less 1 g vertically): the centre of "
               "gravity's plus angular acceleration x r plus angular velocity x (angular velocity "
               "x r)", (("axis", AXES),)),
    ),
)
