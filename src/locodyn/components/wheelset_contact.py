"""Component kind ``wheelset_contact``: both wheels of a 3-D wheelset on their rails.

Per wheel, the contact table of its profiles (:mod:`locodyn.contact.tables`) is read at the
wheelset's lateral displacement relative to that wheel's rail (the rail's lateral irregularity
taken off, so gauge and alignment errors act on each wheel) and its yaw relative to the rail.
Every contact point of the table (tread, flange) is an elastic Hertz contact whose penetration
comes from the wheelset's height and roll against the table's rest position and the rail's
vertical irregularity; its ellipse from the curvatures there; its creep forces from transient
creep with spin (:mod:`locodyn.contact.wheel_rail`), or, while the wheelset runs faster than
its steady-creep speed (``steady_creep_speed``, inf: never), from the steady creep law at the
kinematic creepages (the transient's limit; the creep states then hold still). The switch is an
event each way, back up 2 % above the steady-creep speed (a wheelset's speed oscillating about
it does not switch at every swing); on the way down the creep states start from the steady
creepages, so the forces go on without a jump. The forces and moments act on the wheelset
body; the torque about the axle goes to the drive as an equivalent longitudinal force at the
nominal radius.

The rail's longitudinal slope under the wheel tilts the normal and moves the contact point
ahead by r dz/ds, so a wheel rolling over a dip exchanges energy with the vehicle's motion as it
does on real rails (and the energy balance closes).

Derailment: a wheel whose lateral displacement leaves the table (the flange climbed beyond the
profile) or that lifts more than the limit off its rail ends the run, naming the wheel and the
time; the results up to then are kept.
"""

import math

import numpy as np
from numba import njit

from ..constants import SIDES
from ..contact.geometry import CONTACT_QUANTITIES, N_QUANTITIES
from ..contact.hertz import HertzTable, hertz_from_approach_kernel
from ..contact.tables import interpolate_contacts, slot_weight, unpack_table
from ..contact.creep import SETTINGS_SIZE
from ..contact.wheel_rail import MINIMUM_SIZE, contact_frame, steady_tangential_contact, tangential_contact
from ..mechanics.track_frame import cross, rotation
from ..track.lookup import RAIL_OFFSET
from .base import Event, Hybrid, Kind, Output, Parameter, Port, State, Stage, StopRun, columns, kind_columns
from .rigid_body import M, N_MOTION

SLOTS = 2
STEADY_CREEP_HYSTERESIS = 0.02  # back to steady creep only 2 % above the speed it left it at
CONFORMAL_FLOOR = 0.1  # smallest lateral curvature sum over the rolling one (see _wheel)
SLOT_FADE_WIDTH = 0.05e-3  # [m] lateral range over which a contact point fades in or out (half a grid step)
POINTS = 2 * SLOTS
Q = columns(name for name, _, _ in CONTACT_QUANTITIES)
PARAMETERS = (
    Parameter("wheel_radius", "m", "nominal rolling radius (for the drive's equivalent force)"),
    Parameter("contact_modulus", "Pa", "E* = G/(1 − ν) of wheel and rail steel"),
    Parameter("shear_modulus", "Pa", "combined shear modulus"),
    Parameter("poisson_ratio", "1", "Poisson's ratio"),
    Parameter("relaxation_factor", "1", "relaxation length over √(ab)"),
    Parameter("damping_time", "s", "Kelvin-Voigt time of the tangential deformation"),
    Parameter("normal_damping", "s/m", "Hunt-Crossley damping χ of the normal contact"),
    Parameter("static_friction", "1", "friction coefficient μ0"),
    Parameter("creep_law", "1", "id of the creep law (locodyn.contact.CREEP_LAWS)"),
    Parameter("lift_limit", "m", "wheel lift off the rail taken as a derailment"),
    Parameter("max_separation", "m", "largest separation at which the table reports a contact point"),
    Parameter("table_start", "m", "first lateral displacement of the contact table"),
    Parameter("table_end", "m", "last lateral displacement of the contact table"),
    Parameter("hertz_size", "1", "length of the Hertz table at the start of the data"),
    Parameter("table_size", "1", "length of the packed contact table after it"),
    Parameter("steady_creep_speed", "m/s", "speed above which the creep forces are the steady law's "
              "at the kinematic creepages (inf: transient creep at every speed)"),
    Parameter("steady_creep", "1", "1 while the steady creep law acts (set at the events)",
              discrete=True),
) + tuple(Parameter(f"creep_setting_{k}", "1", "creep law settings (contact.creep.creep_settings)")
          for k in range(SETTINGS_SIZE))
STATES = (State("creep", "1", 1e-3, "transient creepages ξ_x, ξ_y [1] and spin φ [1/m] per "
                "wheel and contact point", count=3 * POINTS),)
PORTS = (
    Port("motion", "1", "in", "the wheelset body's motion (rigid_body motion port)", count=N_MOTION),
    Port("track", "1", "in", "the track at the wheelset (rigid_body track port)", count=15),
    Port("wheel_angular_speed", "rad/s", "in", "angular speed of each wheel about the axle", count=2),
    Port("force", "N", "add", "into the wheelset body's force", count=3),
    Port("moment", "N m", "add", "into the wheelset body's moment", count=3),
    Port("axle_force", "N", "out", "torque of each wheel's contact forces about the axle over the "
         "nominal radius (forward positive), for the drive", count=2),
    Port("normal_force", "N", "out", "normal force per wheel and contact point", count=POINTS),
    Port("longitudinal_force", "N", "out", "creep force along e_x per contact point", count=POINTS),
    Port("lateral_force", "N", "out", "creep force along the contact plane's lateral axis",
         count=POINTS),
    Port("spin_moment", "N m", "out", "spin creep moment about the normal", count=POINTS),
    Port("creepage_x", "1", "out", "longitudinal creepage", count=POINTS),
    Port("creepage_y", "1", "out", "lateral creepage", count=POINTS),
    Port("spin", "1/m", "out", "spin creepage", count=POINTS),
    Port("semi_axis_a", "m", "out", "semi-axis along the rolling direction", count=POINTS),
    Port("semi_axis_b", "m", "out", "lateral semi-axis", count=POINTS),
    Port("position_wheel", "m", "out", "lateral position on the wheel profile", count=POINTS),
    Port("position_rail", "m", "out", "lateral position on the rail profile", count=POINTS),
    Port("contact_angle", "rad", "out", "contact angle", count=POINTS),
    Port("wheel_lateral_force", "N", "out", "Y: lateral force of the rail on each wheel", count=2),
    Port("wheel_vertical_force", "N", "out", "Q: vertical force of the rail on each wheel", count=2),
    Port("derailment_quotient", "1", "out", "Y/Q, Y towards the track centre", count=2),
    Port("track_shift_force", "N", "out", "ΣY of the wheelset"),
    Port("lateral_displacement", "m", "out", "wheelset lateral displacement relative to the track"),
    Port("yaw", "rad", "out", "wheelset yaw relative to the track"),
    Port("curvature", "1/m", "out", "track curvature at the wheelset"),
    Port("cant", "rad", "out", "track cant angle at the wheelset"),
    Port("margins", "m", "out", "distance of each wheel from the table's edge and from the lift "
         "limit (derailment when one reaches 0)", count=4),
    Port("slip_loss", "W", "add", "power dissipated in creep", optional=True),
    Port("contact_loss", "W", "add", "power dissipated in the normal contacts' damping", optional=True),
    Port("elastic_energy", "J", "add", "strain energy of the normal contacts", optional=True),
)
P, L, _ = kind_columns(PARAMETERS, PORTS, uses_data=True)
EVENTS = tuple(Event(f"{what}_{side}", -1, f"{text} ({side} wheel)")
               for what, text in (("flange_climb", "lateral displacement past the contact table's edge"),
                                  ("wheel_lift", "wheel lifted off its rail beyond the limit"))
               for side in SIDES) + (
    Event("steady_creep", 0, "the wheelset's speed crosses its steady-creep speed"),)
N_EVENTS = len(EVENTS)


def pack_hertz(table: HertzTable) -> np.ndarray:
    """The Hertz table as floats: step, largest ratio, intervals, coefficients."""
    return np.concatenate([[table.log_ratio_step, table.max_curvature_ratio, table.coefficients.shape[0]],
                           table.coefficients.ravel()])


@njit(cache=True)
def _hertz(flat):
    n = int(flat[2])
    return HertzTable(flat[0], flat[1], flat[3:3 + 12 * n].reshape((n, 3, 4)))


@njit(cache=True)
def _tables(i, p, l, d):
    """The instance's contact table and scratch arrays (views of its data blob; the Hertz table
    before them is read by :func:`_hertz_of`)."""
    blob = d[l[i, L.data]:]
    nh, nt = int(p[i, P.hertz_size]), int(p[i, P.table_size])
    scratch = blob[nh + nt:nh + nt + 2 * SLOTS * N_QUANTITIES + 2]
    contacts = scratch[:2 * SLOTS * N_QUANTITIES].reshape((2, SLOTS, N_QUANTITIES))
    return unpack_table(blob[nh:nh + nt]), contacts, scratch[2 * SLOTS * N_QUANTITIES:]


@njit(cache=True)
def _hertz_of(i, p, l, d):
    start = l[i, L.data]
    return _hertz(d[start:start + int(p[i, P.hertz_size])])


@njit(cache=True)
def _pose(i, side, s, p, l, table, contacts, rest):
    """A wheel against its rail: (the rail's first signal, the lateral displacement over the
    rail [m], the height over the table's rest position [m], the roll over it [rad]); the
    table's points at it into contacts."""
    m = l[i, L.motion]
    rail = l[i, L.track] + RAIL_OFFSET + 4 * side
    lateral = s[m + M.y] - s[rail]
    interpolate_contacts(table, lateral, 0.0, contacts, rest, side)
    return rail, lateral, s[m + M.z] - p[i, P.wheel_radius] - rest[1], s[m + M.roll] - rest[0]


@njit(cache=True)
def _gap(c, lateral, rail_height, dz, droll):
    """Vertical gap [m] of a contact point (> 0 lifted)."""
    return c[Q.separation] - rail_height + dz + droll * (c[Q.lateral_position] - lateral)


@njit(cache=True)
def _wheel(i, side, y, dydt, s, p, l, x, d, hertz, table, contacts, rest, r):
    """One wheel's contact points: forces into the body's sums, the creep states' rates."""
    m = l[i, L.motion]
    sign = 1.0 if side == 0 else -1.0
    rail, lateral, dz, droll = _pose(i, side, s, p, l, table, contacts, rest)
    rail_lateral, rail_heading = s[rail], s[rail + 1]
    rail_height, rail_slope = s[rail + 2], s[rail + 3]
    yaw = s[m + M.yaw] - rail_heading
    speed = s[m + M.frame_speed]
    radius0 = p[i, P.wheel_radius]
    height = s[m + M.z]
    vx, vy, vz = s[m + M.velocity_x], s[m + M.velocity_y], s[m + M.velocity_z]
    wheel_spin = s[l[i, L.wheel_angular_speed] + side]
    ax_, ay_, az_ = r[1], r[4], r[7]  # the axle's direction
    ox = s[m + M.angular_velocity_x] + wheel_spin * ax_
    oy = s[m + M.angular_velocity_y] + wheel_spin * ay_
    oz = s[m + M.angular_velocity_z] + wheel_spin * az_
    settings = p[i, P.creep_setting_0:P.creep_setting_0 + SETTINGS_SIZE]
    steady = p[i, P.steady_creep] != 0.0
    fsum_x = fsum_y = fsum_z = 0.0
    msum_x = msum_y = msum_z = 0.0
    axle_torque = 0.0
    for k in range(SLOTS):
        point = side * SLOTS + k
        c = contacts[side, k]
        state = x[i] + 3 * point
        if c[0] != c[0]:  # no such contact point here: its deformation relaxes
            relax = 0.0 if steady else abs(speed) / (p[i, P.relaxation_factor] * MINIMUM_SIZE)
            for q in range(3):
                dydt[state + q] = -relax * y[state + q]
            for name in (L.normal_force, L.longitudinal_force, L.lateral_force, L.spin_moment,
                         L.semi_axis_a, L.semi_axis_b):
                s[l[i, name] + point] = 0.0
            for name in (L.position_wheel, L.position_rail, L.contact_angle):
                s[l[i, name] + point] = math.nan
            for q, name in enumerate((L.creepage_x, L.creepage_y, L.spin)):
                s[l[i, name] + point] = 0.0 if steady else y[state + q]
            continue
        angle = c[Q.contact_angle]
        radius = c[Q.rolling_radius]
        lever = c[Q.lateral_position] - lateral
        gap = _gap(c, lateral, rail_height, dz, droll)
        cos_angle = math.cos(angle)
        approach = -gap * cos_angle
        approach_rate = (speed * rail_slope - vz - s[m + M.roll_rate] * lever) * cos_angle
        # a conformal point (flange root) is not Hertzian: its lateral curvature sum is held at
        # a tenth of the rolling one, so the ellipse stays a contact patch (b/a ≤ about 4.5)
        curvature_x = c[Q.wheel_longitudinal_curvature]
        curvature_y = max(c[Q.wheel_curvature] + c[Q.rail_curvature], CONFORMAL_FLOOR * curvature_x)
        normal, a, b = hertz_from_approach_kernel(approach, curvature_x, curvature_y,
                                                  p[i, P.contact_modulus], hertz)
        elastic = 0.4 * normal * approach if normal > 0.0 else 0.0
        damping = normal * p[i, P.normal_damping] * approach_rate
        normal = max(normal + damping, 0.0)
        # a point that appears or vanishes in the table (a gap minimum merging) fades in or out
        weight, weight_slope = slot_weight(table, lateral, side, k, SLOT_FADE_WIDTH)
        ex, ey, ez, tx, ty, tz, nx, ny, nz = contact_frame(angle, sign, yaw)
        nx -= rail_slope * nz  # the rail's longitudinal slope tilts the normal
        # contact point from the centre of gravity; ahead by r dz/ds on a sloping rail
        rho_x = c[Q.longitudinal_position] + radius * rail_slope
        rho_y = c[Q.lateral_position] + rail_lateral - s[m + M.y]
        rho_z = c[Q.vertical_position] + rail_height - height
        wx, wy, wz = cross(ox, oy, oz, rho_x, rho_y, rho_z)
        ux, uy, uz = vx + wx, vy + wy, vz + wz  # the wheel material's velocity at the contact
        slip_x = ux * ex + uy * ey + uz * ez
        slip_y = ux * tx + uy * ty + uz * tz
        spin_slip = ox * nx + oy * ny + oz * nz
        rolling = 0.5 * (abs(wheel_spin * radius) + abs(vx * ex + vy * ey))
        # out of contact the creep states follow the point's kinematics, faded in from where
        # the table first reports the point (its largest separation), so nothing jumps
        fade = weight * min(max(1.0 - gap / p[i, P.max_separation], 0.0), 1.0) ** 2
        # the fading point's patch shrinks with it, so its relaxation length meets that of an
        # absent point (MINIMUM_SIZE) where it vanishes
        normal *= weight
        a *= weight
        b *= weight
        if steady:
            fx, fy, mz, xi_x, xi_y, phi, _ = steady_tangential_contact(
                int(p[i, P.creep_law]), settings, a, b, normal, fade * slip_x, fade * slip_y,
                fade * spin_slip, rolling, p[i, P.static_friction], p[i, P.shear_modulus],
                p[i, P.poisson_ratio])
            dydt[state], dydt[state + 1], dydt[state + 2] = 0.0, 0.0, 0.0
        else:
            xi_x, xi_y, phi = y[state], y[state + 1], y[state + 2]
            fx, fy, mz, rx, ry, rs, _ = tangential_contact(
                int(p[i, P.creep_law]), settings, a, b, normal, xi_x, xi_y, phi,
                fade * slip_x, fade * slip_y, fade * spin_slip, rolling, p[i, P.relaxation_factor],
                p[i, P.damping_time], p[i, P.static_friction], p[i, P.shear_modulus], p[i, P.poisson_ratio])
            dydt[state], dydt[state + 1], dydt[state + 2] = rx, ry, rs
        gx = fx * ex + fy * tx + normal * nx
        gy = fx * ey + fy * ty + normal * ny
        gz = fx * ez + fy * tz + normal * nz
        mx, my, mzz = cross(rho_x, rho_y, rho_z, gx, gy, gz)
        mx += mz * nx
        my += mz * ny
        mzz += mz * nz
        fsum_x += gx
        fsum_y += gy
        fsum_z += gz
        msum_x += mx
        msum_y += my
        msum_z += mzz
        axle_torque += mx * ax_ + my * ay_ + mzz * az_
        s[l[i, L.normal_force] + point] = normal
        s[l[i, L.longitudinal_force] + point] = fx
        s[l[i, L.lateral_force] + point] = fy
        s[l[i, L.spin_moment] + point] = mz
        s[l[i, L.creepage_x] + point] = xi_x
        s[l[i, L.creepage_y] + point] = xi_y
        s[l[i, L.spin] + point] = phi
        s[l[i, L.semi_axis_a] + point] = a
        s[l[i, L.semi_axis_b] + point] = b
        s[l[i, L.position_wheel] + point] = c[Q.wheel_lateral_position]
        s[l[i, L.position_rail] + point] = c[Q.rail_lateral_position]
        s[l[i, L.contact_angle] + point] = angle
        s[l[i, L.slip_loss]] -= fx * slip_x + fy * slip_y + mz * spin_slip
        # the fading weight changes the stored energy w·E without work: counted as a (signed) loss
        lateral_rate = vy - speed * rail_heading
        s[l[i, L.contact_loss]] += (weight * damping * approach_rate if normal > 0.0 else 0.0) \
            - elastic * weight_slope * lateral_rate
        s[l[i, L.elastic_energy]] += weight * elastic
    f, q = l[i, L.force], l[i, L.moment]
    s[f] += fsum_x
    s[f + 1] += fsum_y
    s[f + 2] += fsum_z
    s[q] += msum_x
    s[q + 1] += msum_y
    s[q + 2] += msum_z
    s[l[i, L.axle_force] + side] = -axle_torque / radius0
    s[l[i, L.wheel_lateral_force] + side] = fsum_y
    s[l[i, L.wheel_vertical_force] + side] = fsum_z
    s[l[i, L.derailment_quotient] + side] = (-sign * fsum_y / fsum_z if fsum_z > 0.0
                                             else -sign * fsum_y * math.inf if fsum_y != 0.0 else 0.0)


@njit(cache=True)
def forces(t, y, dydt, s, p, l, x, d):
    """Contact forces of both wheels of every wheelset on its body and drive."""
    for i in range(p.shape[0]):
        hertz = _hertz_of(i, p, l, d)
        table, contacts, rest = _tables(i, p, l, d)
        m, tr = l[i, L.motion], l[i, L.track]
        r = rotation(s[m + M.roll], 0.0, s[m + M.yaw])
        for side in range(2):
            _wheel(i, side, y, dydt, s, p, l, x, d, hertz, table, contacts, rest, r)
        s[l[i, L.track_shift_force]] = s[l[i, L.wheel_lateral_force]] + s[l[i, L.wheel_lateral_force] + 1]
        s[l[i, L.lateral_displacement]] = s[m + M.y]
        s[l[i, L.yaw]] = s[m + M.yaw]
        s[l[i, L.curvature]] = s[tr]
        s[l[i, L.cant]] = s[tr + 2]


@njit(cache=True)
def derailment_margins(t, y, dydt, s, p, l, x, d):
    """Each wheel's distance from its table's edge and from the lift limit [m] (the events'
    signals: evaluated for the event function only, from the table lookup alone)."""
    for i in range(p.shape[0]):
        table, contacts, rest = _tables(i, p, l, d)
        for side in range(2):
            rail, lateral, dz, droll = _pose(i, side, s, p, l, table, contacts, rest)
            rail_height = s[rail + 2]
            lowest = math.inf
            for k in range(SLOTS):
                if contacts[side, k, 0] == contacts[side, k, 0]:
                    lowest = min(lowest, _gap(contacts[side, k], lateral, rail_height, dz, droll))
            # the left wheel's flange climbs its rail as the wheelset moves left (y > 0), the
            # right's as it moves right
            edge = p[i, P.table_end] - lateral if side == 0 else lateral - p[i, P.table_start]
            s[l[i, L.margins] + side] = edge
            s[l[i, L.margins] + 2 + side] = p[i, P.lift_limit] - lowest


@njit(cache=True)
def margins(t, y, g, s, p, l, x, d):
    n = N_EVENTS
    for i in range(p.shape[0]):
        for e in range(4):
            g[n * i + e] = s[l[i, L.margins] + e]
        threshold = p[i, P.steady_creep_speed]
        if p[i, P.steady_creep] == 0.0:
            threshold *= 1.0 + STEADY_CREEP_HYSTERESIS
        speed = abs(s[l[i, L.motion] + M.frame_speed])
        g[n * i + n - 1] = speed - threshold if threshold < math.inf else -1.0  # the last event


class ContactModes(Hybrid):
    """Switches each wheelset between transient and steady creep at its steady-creep speed;
    ends the run when a wheel climbs past its table or lifts off: a derailment."""

    def __init__(self, system, tables):
        self.system, self.tables = system, tables
        self.instances = tables.instances
        self.entries: list = []

    def start(self, y) -> None:
        p = self.tables.p
        p[:, P.steady_creep] = 0.0
        self.entries = []
        if not np.isfinite(p[:, P.steady_creep_speed]).any():
            return
        s = self.system.evaluate_signals(0.0, y)
        for row in range(p.shape[0]):
            if abs(s[self.tables.l[row, L.motion] + M.frame_speed]) > p[row, P.steady_creep_speed]:
                self._to_steady(row, 0.0)

    def _wheelset(self, row) -> int:
        return self.instances[row].coords.get("wheelset", row + 1)

    def _to_steady(self, row, t) -> None:
        q = self.tables.p[row]
        q[P.steady_creep] = 1.0
        self.entries.append((t, f"wheelset {self._wheelset(row)}: steady creep above "
                                f"{q[P.steady_creep_speed]:g} m/s"))

    def _to_transient(self, row, t, y) -> None:
        # still steady here: the creepage ports hold the kinematic creepages the states take on
        s = self.system.evaluate_signals(t, y)
        links, first = self.tables.l[row], self.tables.x[row]
        for point in range(POINTS):
            for component, port in enumerate((L.creepage_x, L.creepage_y, L.spin)):
                y[first + 3 * point + component] = s[links[port] + point]
        q = self.tables.p[row]
        q[P.steady_creep] = 0.0
        self.entries.append((t, f"wheelset {self._wheelset(row)}: transient creep below "
                                f"{q[P.steady_creep_speed]:g} m/s"))

    def log(self) -> list:
        return list(self.entries)

    def at_event(self, row, event, t, y):
        if event == "steady_creep":
            if self.tables.p[row, P.steady_creep] == 0.0:
                self._to_steady(row, t)
            else:
                self._to_transient(row, t, y)
            return
        what, side = event.rsplit("_", 1)
        text = ("flange climb: the wheel ran past the contact table's edge (beyond the profile)"
                if what == "flange_climb" else "wheel lift beyond the limit")
        raise StopRun(f"derailment of wheelset {self._wheelset(row)}, {side} wheel, at t = {t:.4f} s: "
                      f"{text}")


_PER_POINT = (("side", SIDES), ("contact_point", tuple(range(SLOTS))))
_PER_SIDE = (("side", SIDES),)
_CREEPAGE = " (transient, or kinematic above the steady-creep speed)"
KIND = Kind(
    name="wheelset_contact",
    description=__doc__,
    parameters=PARAMETERS,
    states=STATES,
    ports=PORTS,
    uses_data=True,
    stages=(Stage("forces", forces, reads=("motion", "track", "wheel_angular_speed"),
                  writes=tuple(p.name for p in PORTS if p.direction in ("out", "add")
                               and p.name != "margins")),
            Stage("derailment_margins", derailment_margins, reads=("motion", "track"),
                  writes=("margins",), role="event")),
    events=EVENTS,
    event_kernel=margins,
    event_reads=("margins", "motion"),
    hybrid=ContactModes,
    outputs=(
        Output("contact_force_normal", "normal_force", "N", "wheel-rail normal force", _PER_POINT),
        Output("contact_force_longitudinal", "longitudinal_force", "N",
               "longitudinal creep force on the wheel, contact frame", _PER_POINT),
        Output("contact_force_lateral", "lateral_force", "N",
               "lateral creep force on the wheel, contact frame", _PER_POINT),
        Output("spin_moment", "spin_moment", "N m", "spin creep moment on the wheel", _PER_POINT),
        Output("creepage_longitudinal", "creepage_x", "1", "longitudinal creepage" + _CREEPAGE, _PER_POINT),
        Output("creepage_lateral", "creepage_y", "1", "lateral creepage" + _CREEPAGE, _PER_POINT),
        Output("spin_creepage", "spin", "1/m", "spin creepage" + _CREEPAGE, _PER_POINT),
        Output("contact_semi_axis_a", "semi_axis_a", "m", "contact ellipse semi-axis along the rolling "
               "direction", _PER_POINT),
        Output("contact_semi_axis_b", "semi_axis_b", "m", "contact ellipse lateral semi-axis", _PER_POINT),
        Output("contact_position_wheel", "position_wheel", "m", "lateral position of the contact on "
               "the wheel profile (0 at the running circle, flange negative)", _PER_POINT),
        Output("contact_position_rail", "position_rail", "m", "lateral position of the contact on "
               "the rail profile", _PER_POINT),
        Output("contact_angle", "contact_angle", "rad", "contact angle (positive when the normal force "
               "on the wheel points to the track centre)", _PER_POINT),
        Output("wheel_lateral_force", "wheel_lateral_force", "N", "Y: lateral force of the rail on "
               "the wheel, track frame, positive to the left", _PER_SIDE),
        Output("wheel_vertical_force", "wheel_vertical_force", "N", "Q: vertical force of the rail "
               "on the wheel, track frame", _PER_SIDE),
        Output("derailment_quotient", "derailment_quotient", "1", "Y/Q, Y positive towards the "
               "track centre", _PER_SIDE),
        Output("track_shift_force", "track_shift_force", "N", "ΣY: sum of the wheels' lateral "
               "forces, positive to the left"),
        Output("wheelset_lateral_displacement", "lateral_displacement", "m", "wheelset lateral "
               "displacement relative to the track centre line"),
        Output("wheelset_yaw", "yaw", "rad", "wheelset yaw relative to the track"),
        Output("track_curvature", "curvature", "1/m", "track curvature at the wheelset (left positive)"),
        Output("track_cant", "cant", "rad", "design cant angle at the wheelset (positive raises the "
               "right rail)"),
    ),
)
