"""Component kind ``rigid_body``: a body of the 3-D vehicle in its own track-following frame.

Each body moves along the track with its frame at arc length σ_b and has small displacements
and rotations relative to it (:mod:`locodyn.mechanics.track_frame`, DESIGN §4.3). One body, the
reference (the carbody), carries the vehicle's large motion: its states are σ and V themselves.
Every other body's longitudinal state is its displacement x from its nominal place, so its
frame is at σ_b = σ_ref + offset + x and moves at V_ref + ẋ; its small states keep their
precision however far the vehicle runs.

States per body: x (σ for the reference), y, z, roll, pitch, yaw and their rates; z is measured
from the nominal height of the centre of gravity above the track plane. A wheelset's pitch is not
a state of its own: its rotation about the axle belongs to its drive (or ``wheelset_rotation``),
which reports the spin; the body uses it for the gyroscopic moments. A reference body may hold
its speed (a constant-speed run): the force that takes is reported, and its work is an energy
flow.

Every body reads its track (``locodyn.track.lookup.track_at``) at σ_b and publishes it with its
motion; the packed track is the data blob, shared by all bodies.
"""

from numba import njit

from ..mechanics.rigid_body import absolute_velocity, rotational_accelerations, translational_accelerations
from ..mechanics.track_frame import frame_rates, gravity, rotation, transport_acceleration, upward
from ..track.lookup import CANT_ANGLE, CANT_ANGLE_DERIVATIVE, CURVATURE, CURVATURE_DERIVATIVE, ELEVATION, GRADE, N_TRACK_OUTPUTS, track_at
from ..constants import STANDARD_GRAVITY
from .base import Kind, Output, Parameter, Port, State, Stage, columns, kind_columns

AXES = ("x", "y", "z")
COORDINATES = ("x", "y", "z", "roll", "pitch", "yaw")
PARAMETERS = (
    Parameter("mass", "kg", "mass"),
    Parameter("inertia_roll", "kg m^2", "principal inertia about x"),
    Parameter("inertia_pitch", "kg m^2", "principal inertia about y (a wheelset's polar inertia)"),
    Parameter("inertia_yaw", "kg m^2", "principal inertia about z"),
    Parameter("offset", "m", "nominal arc-length position ahead of the reference body's"),
    Parameter("height", "m", "nominal height of the centre of gravity above the track plane"),
    Parameter("lateral", "m", "nominal lateral position of the centre of gravity (left positive)"),
    Parameter("reference", "1", "1 for the reference body (states σ and V), 0 for the others"),
    Parameter("pitch_free", "1", "1 if pitch is a state, 0 for a wheelset (its spin is its drive's)"),
    Parameter("hold_speed", "1", "1: the reference body keeps its speed (a constant-speed run)",
              default=0.0),
)
STATES = tuple(State(name, units, scale, description) for name, units, scale, description in (
    ("x", "m", 1e-3, "longitudinal displacement (reference body: arc length σ)"),
    ("y", "m", 1e-3, "lateral displacement relative to the track frame"),
    ("z", "m", 1e-3, "vertical displacement from the nominal height"),
    ("roll", "rad", 1e-3, "roll angle relative to the track frame"),
    ("pitch", "rad", 1e-3, "pitch angle relative to the track frame"),
    ("yaw", "rad", 1e-3, "yaw angle relative to the track frame"),
    ("vx", "m/s", 1e-2, "longitudinal speed relative to the reference (reference body: V)"),
    ("vy", "m/s", 1e-2, "lateral velocity"),
    ("vz", "m/s", 1e-2, "vertical velocity"),
    ("roll_rate", "rad/s", 1e-2, "roll rate"),
    ("pitch_rate", "rad/s", 1e-2, "pitch rate"),
    ("yaw_rate", "rad/s", 1e-2, "yaw rate"),
))
# the motion port: what elements and contacts need of a body, in its frame's coordinates
MOTION = ("arc_length", "y", "z", "roll", "pitch", "yaw", "frame_speed", "vy", "vz", "roll_rate",
          "pitch_rate", "yaw_rate", "velocity_x", "velocity_y", "velocity_z", "angular_velocity_x",
          "angular_velocity_y", "angular_velocity_z", "curvature", "curvature_derivative", "bank",
          "bank_derivative", "grade", "elevation")
N_MOTION = len(MOTION)
M = columns(MOTION)
PORTS = (
    Port("motion", "1", "out", "σ [m], y, z (height above the track plane) [m], roll, pitch, yaw "
         "[rad], V_b, ẏ, ż [m/s], their rates [rad/s], absolute velocity [m/s] and angular velocity "
         "[rad/s], κ [1/m], κ' [1/m²], bank [rad], bank' [rad/m], grade [1], elevation [m]",
         count=N_MOTION),
    Port("track", "1", "out", "the track at the body (locodyn.track.lookup outputs)", count=N_TRACK_OUTPUTS),
    Port("position", "m", "out", "x, y, z relative to the track frame (x from the nominal place)",
         count=3),
    Port("orientation", "rad", "out", "roll, pitch, yaw relative to the track frame", count=3),
    Port("frame", "1", "out", "the reference body's σ [m] and V [m/s]", count=2),
    Port("frame_acceleration", "m/s2", "out", "the reference body's dV/dt"),
    Port("reference_frame", "1", "in", "σ [m] and V [m/s] of the reference body", count=2, optional=True),
    Port("reference_acceleration", "m/s2", "in", "dV/dt of the reference body", optional=True),
    Port("spin", "rad/s", "in", "a wheelset's angular speed about its axle", optional=True),
    Port("force", "N", "sum", "every force on the body but gravity, frame coordinates", count=3),
    Port("moment", "N m", "sum", "moments about the centre of gravity, frame coordinates", count=3),
    Port("acceleration", "m/s2", "out", "acceleration an accelerometer at the centre of gravity "
         "measures in body axes, less 1 g vertically", count=3),
    Port("angular_acceleration", "rad/s2", "out", "absolute angular acceleration ω̇ + q̈ in frame "
         "coordinates, as the Euler equations take it (a wheelset's spin acceleration excluded)",
         count=3),
    Port("holding_force", "N", "out", "force holding the reference body's speed (hold_speed)"),
    Port("holding_work", "W", "add", "power of the holding force", optional=True),
    Port("kinetic_energy", "J", "add", "kinetic energy (a wheelset's spin excluded)", optional=True),
    Port("potential_energy", "J", "add", "potential energy in gravity", optional=True),
)
P, L, X = kind_columns(PARAMETERS, PORTS, uses_data=True, states=STATES)


@njit(cache=True)
def _kinematics(i, y, s, p, l, x, d, sigma_ref, speed_ref):
    o = x[i]
    ref = p[i, P.reference] > 0.5
    sigma = y[o] if ref else sigma_ref + p[i, P.offset] + y[o]
    speed = y[o + 6] if ref else speed_ref + y[o + 6]
    t = l[i, L.track]
    track_at(d[l[i, L.data]:], sigma, s[t:t + N_TRACK_OUTPUTS])
    curvature = s[t + CURVATURE]
    bank = -s[t + CANT_ANGLE]
    bank_derivative = -s[t + CANT_ANGLE_DERIVATIVE]
    wx, wy, wz, _, _, _, _, _, _ = frame_rates(speed, curvature, s[t + CURVATURE_DERIVATIVE], bank,
                                               bank_derivative)
    lateral = p[i, P.lateral] + y[o + 1]
    height = p[i, P.height] + y[o + 2]
    vx, vy, vz = absolute_velocity(speed, wx, wy, wz, lateral, height, y[o + 7], y[o + 8])
    m = l[i, L.motion]
    s[m + M.arc_length] = sigma
    s[m + M.y] = lateral
    s[m + M.z] = height
    for k in range(3):
        s[m + 3 + k] = y[o + 3 + k]
        s[m + 9 + k] = y[o + 9 + k]
    s[m + M.frame_speed] = speed
    s[m + M.vy] = y[o + 7]
    s[m + M.vz] = y[o + 8]
    s[m + M.velocity_x] = vx
    s[m + M.velocity_y] = vy
    s[m + M.velocity_z] = vz
    s[m + M.angular_velocity_x] = wx + y[o + 9]
    s[m + M.angular_velocity_y] = wy + y[o + 10]
    s[m + M.angular_velocity_z] = wz + y[o + 11]
    s[m + M.curvature] = curvature
    s[m + M.curvature_derivative] = s[t + CURVATURE_DERIVATIVE]
    s[m + M.bank] = bank
    s[m + M.bank_derivative] = bank_derivative
    s[m + M.grade] = s[t + GRADE]
    s[m + M.elevation] = s[t + ELEVATION]
    q = l[i, L.position]
    s[q] = 0.0 if ref else y[o]
    s[q + 1] = y[o + 1]
    s[q + 2] = y[o + 2]
    for k in range(3):
        s[l[i, L.orientation] + k] = y[o + 3 + k]
    mass = p[i, P.mass]
    spin_free = p[i, P.pitch_free] > 0.5
    ox, oy, oz = wx + y[o + 9], wy + y[o + 10], wz + y[o + 11]
    rotational = p[i, P.inertia_roll] * ox * ox + p[i, P.inertia_yaw] * oz * oz
    if spin_free:
        rotational += p[i, P.inertia_pitch] * oy * oy
    s[l[i, L.kinetic_energy]] += 0.5 * (mass * (vx * vx + vy * vy + vz * vz) + rotational)
    ux, uy, uz = upward(s[t + GRADE], bank)
    s[l[i, L.potential_energy]] += mass * STANDARD_GRAVITY * (s[t + ELEVATION] + uy * lateral + uz * height)


@njit(cache=True)
def reference_kinematics(t, y, dydt, s, p, l, x, d):
    """The reference body's frame (σ, V), motion and track."""
    for i in range(p.shape[0]):
        if p[i, P.reference] > 0.5:
            s[l[i, L.frame]] = y[x[i]]
            s[l[i, L.frame] + 1] = y[x[i] + 6]
            _kinematics(i, y, s, p, l, x, d, 0.0, 0.0)


@njit(cache=True)
def kinematics(t, y, dydt, s, p, l, x, d):
    """Every other body's motion and track, in its frame following the reference's."""
    for i in range(p.shape[0]):
        if p[i, P.reference] < 0.5:
            r = l[i, L.reference_frame]
            _kinematics(i, y, s, p, l, x, d, s[r], s[r + 1])


@njit(cache=True)
def _dynamics(i, y, dydt, s, p, l, x, speed_rate_ref):
    """Rates of body i; returns its dV_b/dt [m/s²] (the reference's: with hold_speed, 0)."""
    o = x[i]
    m = l[i, L.motion]
    speed = s[m + M.frame_speed]
    bank = s[m + M.bank]
    curvature = s[m + M.curvature]
    wx, wy, wz, w1x, w1y, w1z, a2x, a2y, a2z = frame_rates(
        speed, curvature, s[m + M.curvature_derivative], bank, s[m + M.bank_derivative])
    lateral, height = s[m + M.y], s[m + M.z]
    tx, ty, tz = transport_acceleration(speed, curvature, bank, wx, wy, wz, a2x, a2y, a2z, lateral,
                                        height, y[o + 7], y[o + 8])
    gx, gy, gz = gravity(s[m + M.grade], bank)
    f = l[i, L.force]
    mass = p[i, P.mass]
    speed_rate, ay, az = translational_accelerations(mass, s[f], s[f + 1], s[f + 2], gx, gy, gz,
                                                     tx, ty, tz, w1x, w1y, w1z, lateral, height)
    ref = p[i, P.reference] > 0.5
    if ref and p[i, P.hold_speed] > 0.5:
        holding = -mass * speed_rate * (1.0 + (w1y * height - w1z * lateral))
        s[l[i, L.holding_force]] = holding
        s[l[i, L.holding_work]] += holding * speed
        ay += speed_rate * (-w1x * height)  # the V̇ terms of the lateral rows vanish with V̇
        az += speed_rate * (w1x * lateral)
        speed_rate = 0.0
    dydt[o] = y[o + 6]
    dydt[o + 6] = speed_rate if ref else speed_rate - speed_rate_ref
    dydt[o + 1] = y[o + 7]
    dydt[o + 2] = y[o + 8]
    dydt[o + 7] = ay
    dydt[o + 8] = az
    spin = s[l[i, L.spin]]
    pitch_free = p[i, P.pitch_free] > 0.5
    ox = wx + y[o + 9]
    oy = wy + (y[o + 10] if pitch_free else spin)
    oz = wz + y[o + 11]
    q = l[i, L.moment]
    rx, ry, rz = rotational_accelerations(
        p[i, P.inertia_roll], p[i, P.inertia_pitch], p[i, P.inertia_yaw], s[q], s[q + 1], s[q + 2],
        ox, oy, oz, speed_rate * w1x, speed_rate * w1y + a2y, speed_rate * w1z + a2z)
    dydt[o + 3] = y[o + 9]
    dydt[o + 5] = y[o + 11]
    dydt[o + 9] = rx
    dydt[o + 11] = rz
    if pitch_free:
        dydt[o + 4] = y[o + 10]
        dydt[o + 10] = ry
    else:
        dydt[o + 4] = 0.0
        dydt[o + 10] = 0.0
        ry = 0.0
    a = l[i, L.angular_acceleration]
    s[a] = rx + speed_rate * w1x
    s[a + 1] = ry + speed_rate * w1y + a2y
    s[a + 2] = rz + speed_rate * w1z + a2z
    return speed_rate


@njit(cache=True)
def reference_dynamics(t, y, dydt, s, p, l, x, d):
    """The reference body's equations; its dV/dt for the others."""
    for i in range(p.shape[0]):
        if p[i, P.reference] > 0.5:
            s[l[i, L.frame_acceleration]] = _dynamics(i, y, dydt, s, p, l, x, 0.0)


@njit(cache=True)
def dynamics(t, y, dydt, s, p, l, x, d):
    """Every other body's equations, relative to the reference's acceleration."""
    for i in range(p.shape[0]):
        if p[i, P.reference] < 0.5:
            _dynamics(i, y, dydt, s, p, l, x, s[l[i, L.reference_acceleration]])


@njit(cache=True)
def accelerometer(t, y, dydt, s, p, l, x, d):
    """What an accelerometer on the body reads (F/m in body axes) less 1 g vertically; F every
    force but gravity, the force holding a reference body's speed included (it acts along the
    frame's x: :func:`_dynamics`)."""
    for i in range(p.shape[0]):
        o = x[i]
        f = l[i, L.force]
        mass = p[i, P.mass]
        r = rotation(y[o + 3], y[o + 4], y[o + 5])
        fx, fy, fz = s[f] / mass, s[f + 1] / mass, s[f + 2] / mass
        if p[i, P.reference] > 0.5 and p[i, P.hold_speed] > 0.5:
            fx += s[l[i, L.holding_force]] / mass
        a = l[i, L.acceleration]
        s[a] = r[0] * fx + r[3] * fy + r[6] * fz
        s[a + 1] = r[1] * fx + r[4] * fy + r[7] * fz
        s[a + 2] = r[2] * fx + r[5] * fy + r[8] * fz - STANDARD_GRAVITY


_DIMS_AXIS = (("axis", AXES),)


def _reference(parameters) -> bool:
    return parameters["reference"] > 0.5


def _follower(parameters) -> bool:
    return parameters["reference"] < 0.5

KIND = Kind(
    name="rigid_body",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    uses_data=True,
    stages=(
        Stage("reference_kinematics", reference_kinematics, rates=(), rows=_reference,
              writes=("frame", "motion", "track", "position", "orientation", "kinetic_energy", "potential_energy")),
        Stage("kinematics", kinematics, reads=("reference_frame",), rates=(), rows=_follower,
              writes=("motion", "track", "position", "orientation", "kinetic_energy", "potential_energy")),
        Stage("reference_dynamics", reference_dynamics, reads=("force", "moment", "spin", "motion"),
              rows=_reference,
              writes=("frame_acceleration", "holding_force", "holding_work", "angular_acceleration")),
        Stage("dynamics", dynamics, reads=("force", "moment", "spin", "motion", "reference_acceleration"),
              rows=_follower,
              writes=("holding_force", "holding_work", "angular_acceleration")),
        Stage("accelerometer", accelerometer, reads=("force", "holding_force"), writes=("acceleration",),
              role="output"),
    ),
    outputs=(
        Output("body_displacement", "position", "m", "displacement of the centre of gravity "
               "relative to the track frame at the body (x: from its nominal place)",
               (("axis", AXES),)),
        Output("body_rotation", "orientation", "rad", "roll, pitch and yaw (about x, y, z) "
               "relative to the track frame at the body", (("axis", AXES),)),
        Output("body_acceleration", "acceleration", "m/s2", "acceleration at the centre of gravity "
               "as an accelerometer on the body measures it (body axes), less 1 g vertically",
               _DIMS_AXIS),
        Output("{entry}", "frame", "", "", instance_dims=False),
        Output("{entry}", "frame_acceleration", "", "", instance_dims=False),
        Output("{entry}", "holding_force", "", "", instance_dims=False),
    ),
)
