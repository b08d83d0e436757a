"""Component kind ``suspension_element``: a force element between two bodies at given points.

One kind for every force law of :mod:`locodyn.mechanics.suspension` (spring–damper, damper with
series stiffness, bump stop, friction damper, traction rod), chosen per instance by ``law``; the
law's parameters are columns, unused ones zero. Both attachment points are expressed in body A's
track frame (B's through the relative pose of the two frames), so the element works the same on
straight track, through transitions and in curves. The element's force (on B, A's frame axes) and
deflection are outputs; its strain energy and its dissipated power enter the energy balance.
"""

from numba import njit

from ..mechanics.suspension import (
    BUMP_STOP,
    FRICTION_DAMPER,
    SERIES_DAMPER,
    SPRING_DAMPER,
    TRACTION_ROD,
    bump_stop,
    bump_stop_energy,
    friction_damper,
    point_motion,
    rotate,
    rotate_back,
    series_damper,
    spring_damper,
    traction_rod,
)
from ..mechanics.track_frame import cross, relative_frame, rotation
from .base import Kind, Output, Parameter, Port, State, Stage, kind_columns
from .rigid_body import AXES, M, N_MOTION

PARAMETERS = (
    Parameter("law", "1", "force law id (locodyn.mechanics.suspension.FORCE_LAWS)"),
    *(Parameter(f"point_a_{a}", "m", f"attachment on body A, {a} in its body axes from its centre of gravity")
      for a in AXES),
    *(Parameter(f"point_b_{a}", "m", f"attachment on body B, {a} in its body axes from its centre of gravity")
      for a in AXES),
    *(Parameter(f"separation_{a}", "m", f"{a} of P_B − P_A at the nominal position (0 for a bushing)")
      for a in AXES),
    *(Parameter(f"stiffness_{a}", "N/m", f"stiffness along {a} (spring-damper)", default=0.0) for a in AXES),
    *(Parameter(f"damping_{a}", "N s/m", f"damping along {a} (spring-damper)", default=0.0) for a in AXES),
    Parameter("axis", "1", "axis of a one-axis law: 0 x, 1 y, 2 z", default=0.0),
    Parameter("series_stiffness", "N/m", "stiffness in series with the damper", default=0.0),
    Parameter("series_damping", "N s/m", "damping of the series damper", default=0.0),
    Parameter("friction_force", "N", "friction force of a friction damper", default=0.0),
    Parameter("friction_speed", "m/s", "speed over which the friction force builds up", default=1.0),
    Parameter("rod_stiffness", "N/m", "axial stiffness of a traction rod", default=0.0),
    Parameter("rod_damping", "N s/m", "axial damping of a traction rod", default=0.0),
)
STATES = (State("damper_elongation", "m", 1e-3, "elongation of a series damper's damper", count="internal"),)
PORTS = (
    Port("motion_a", "1", "in", "motion of body A (rigid_body motion port)", count=N_MOTION),
    Port("motion_b", "1", "in", "motion of body B (rigid_body motion port)", count=N_MOTION),
    Port("force_a", "N", "add", "into body A's force", count=3),
    Port("moment_a", "N m", "add", "into body A's moment", count=3),
    Port("force_b", "N", "add", "into body B's force", count=3),
    Port("moment_b", "N m", "add", "into body B's moment", count=3),
    Port("force", "N", "out", "force on body B, in A's frame axes", count=3),
    Port("deflection", "m", "out", "deflection (P_B − P_A − separation) in A's frame axes", count=3),
    Port("elastic_energy", "J", "add", "strain energy", optional=True),
    Port("loss", "W", "add", "power dissipated", optional=True),
)
P, L, X = kind_columns(PARAMETERS, PORTS, uses_data=True, states=STATES)


@njit(cache=True)
def _point(s, m, px, py, pz):
    r = rotation(s[m + M.roll], s[m + M.pitch], s[m + M.yaw])
    qx, qy, qz, vx, vy, vz = point_motion(
        s[m + M.y], s[m + M.z], r, s[m + M.velocity_x], s[m + M.velocity_y],
        s[m + M.velocity_z], s[m + M.angular_velocity_x], s[m + M.angular_velocity_y],
        s[m + M.angular_velocity_z], px, py, pz)
    return r, qx, qy, qz, vx, vy, vz


@njit(cache=True)
def relative_points(s, ma, mb, pa, pb):
    """Both attachment points in A's frame: (R_AB, lever on A (3), lever on B in B's axes (3),
    P_B − P_A (3), v_B − v_A (3))."""
    ra, ax, ay, az, avx, avy, avz = _point(s, ma, pa[0], pa[1], pa[2])
    rb, bx, by, bz, bvx, bvy, bvz = _point(s, mb, pb[0], pb[1], pb[2])
    rab, off = relative_frame(
        s[mb + M.arc_length] - s[ma + M.arc_length], s[ma + M.curvature],
        s[ma + M.curvature_derivative], s[ma + M.bank], s[mb + M.bank],
        s[mb + M.elevation] - s[ma + M.elevation])
    px, py, pz = rotate(rab, bx, by, bz)
    vx, vy, vz = rotate(rab, bvx, bvy, bvz)
    lever_a = rotate(ra, pa[0], pa[1], pa[2])
    lever_b = rotate(rb, pb[0], pb[1], pb[2])
    return (rab, lever_a, lever_b,
            (off[0] + px - ax, off[1] + py - ay, off[2] + pz - az), (vx - avx, vy - avy, vz - avz))


@njit(cache=True)
def apply_pair(s, l_fa, l_ma, l_fb, l_mb, rab, lever_a, lever_b, fx, fy, fz):
    """Force (fx, fy, fz) on B at its lever, its opposite on A at A's lever (A's frame axes)."""
    s[l_fa] -= fx
    s[l_fa + 1] -= fy
    s[l_fa + 2] -= fz
    mx, my, mz = cross(lever_a[0], lever_a[1], lever_a[2], -fx, -fy, -fz)
    s[l_ma] += mx
    s[l_ma + 1] += my
    s[l_ma + 2] += mz
    bx, by, bz = rotate_back(rab, fx, fy, fz)
    s[l_fb] += bx
    s[l_fb + 1] += by
    s[l_fb + 2] += bz
    nx, ny, nz = cross(lever_b[0], lever_b[1], lever_b[2], bx, by, bz)
    s[l_mb] += nx
    s[l_mb + 1] += ny
    s[l_mb + 2] += nz


@njit(cache=True)
def forces(t, y, dydt, s, p, l, x, d):
    """Deflections, forces on both bodies, the series dampers' rates, energies."""
    for i in range(p.shape[0]):
        pa = (p[i, P.point_a_x], p[i, P.point_a_y], p[i, P.point_a_z])
        pb = (p[i, P.point_b_x], p[i, P.point_b_y], p[i, P.point_b_z])
        rab, lever_a, lever_b, gap, rate = relative_points(s, l[i, L.motion_a], l[i, L.motion_b], pa, pb)
        dx = gap[0] - p[i, P.separation_x]
        dy = gap[1] - p[i, P.separation_y]
        dz = gap[2] - p[i, P.separation_z]
        law = int(p[i, P.law])
        fx, fy, fz = 0.0, 0.0, 0.0
        energy, loss = 0.0, 0.0
        axis = int(p[i, P.axis])
        deflection = dx if axis == 0 else (dy if axis == 1 else dz)
        speed = rate[axis]
        along = 0.0
        if law == SPRING_DAMPER:
            kx, ky, kz = p[i, P.stiffness_x], p[i, P.stiffness_y], p[i, P.stiffness_z]
            cx, cy, cz = p[i, P.damping_x], p[i, P.damping_y], p[i, P.damping_z]
            fx = spring_damper(dx, rate[0], kx, cx)
            fy = spring_damper(dy, rate[1], ky, cy)
            fz = spring_damper(dz, rate[2], kz, cz)
            energy = 0.5 * (kx * dx * dx + ky * dy * dy + kz * dz * dz)
            loss = cx * rate[0] ** 2 + cy * rate[1] ** 2 + cz * rate[2] ** 2
        elif law == SERIES_DAMPER:
            u = y[x[i]]
            along, du = series_damper(deflection, u, p[i, P.series_stiffness], p[i, P.series_damping])
            dydt[x[i]] = du
            energy = 0.5 * p[i, P.series_stiffness] * (deflection - u) ** 2
            loss = -along * du
        elif law == BUMP_STOP:
            n = int(d[l[i, L.data]])
            table = d[l[i, L.data] + 1:l[i, L.data] + 1 + 2 * n]
            along = bump_stop(deflection, table[:n], table[n:])
            energy = bump_stop_energy(deflection, table[:n], table[n:])
        elif law == FRICTION_DAMPER:
            along = friction_damper(speed, p[i, P.friction_force], p[i, P.friction_speed])
            loss = -along * speed
        elif law == TRACTION_ROD:
            length = (p[i, P.separation_x] ** 2 + p[i, P.separation_y] ** 2
                      + p[i, P.separation_z] ** 2) ** 0.5
            fx, fy, fz, stretch, stretch_rate = traction_rod(
                gap[0], gap[1], gap[2], rate[0], rate[1], rate[2], length, p[i, P.rod_stiffness],
                p[i, P.rod_damping])
            energy = 0.5 * p[i, P.rod_stiffness] * stretch * stretch
            loss = p[i, P.rod_damping] * stretch_rate * stretch_rate
        if law == SERIES_DAMPER or law == BUMP_STOP or law == FRICTION_DAMPER:
            if axis == 0:
                fx = along
            elif axis == 1:
                fy = along
            else:
                fz = along
        apply_pair(s, l[i, L.force_a], l[i, L.moment_a], l[i, L.force_b], l[i, L.moment_b],
                   rab, lever_a, lever_b, fx, fy, fz)
        o = l[i, L.force]
        s[o], s[o + 1], s[o + 2] = fx, fy, fz
        q = l[i, L.deflection]
        s[q], s[q + 1], s[q + 2] = dx, dy, dz
        s[l[i, L.elastic_energy]] += energy
        s[l[i, L.loss]] += loss


KIND = Kind(
    name="suspension_element",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    uses_data=True,
    stages=(Stage("forces", forces, reads=("motion_a", "motion_b"),
                  writes=("force_a", "moment_a", "force_b", "moment_b", "force", "deflection",
                          "elastic_energy", "loss")),),
    outputs=(
        Output("element_force", "force", "N", "force of the suspension element on its body B "
               "(A's frame axes)", (("axis", AXES),)),
        Output("element_deflection", "deflection", "m", "deflection of the suspension element "
               "(A's frame axes)", (("axis", AXES),)),
    ),
)
