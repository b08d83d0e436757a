"""Contact tables: the wheelset contact geometry tabulated over lateral displacement (and yaw),
with a compiled interpolation kernel for the simulation's right-hand side.

Table layout.  Each wheel has ``slots`` contact slots.  A slot follows one contact point (one
local minimum of the wheel–rail gap, e.g. the tread contact or the flange contact) from grid
point to grid point, so every slot's quantities are smooth functions of the lateral
displacement y wherever the slot is occupied.  A contact jump — the flange contact taking over
from the tread contact — is therefore *not* a discontinuity in any slot: the two slots'
separations cross (the contact proper is the slot with the smallest separation, 0 at the grid
points).  Where a slot's contact appears or vanishes between two grid points (its separation
passes ``max_separation``, or the gap minimum merges away), the table stores the y of that
transition, found by bisection at build time; on either side of it the kernel extrapolates
linearly from its own end of the interval and never blends across.  Where the contact proper
jumps (a kink: every slot's quantities and the wheelset's roll change slope there), the two
end lines of the interval are blended close around the kink, so the slots that go on through
it stay continuous.  Absent slots are NaN.

Interpolation.  Inside an occupied interval each quantity is a cubic Hermite polynomial whose
node slopes are those of scipy's monotone ``PchipInterpolator`` fitted to that slot's run of
nodes: C¹, no overshoot at kinks (e.g. the separation's kink at a contact jump) — the grid
must be uniform.  Between yaw layers the kernel interpolates linearly.

Passing the table to numba code: ``arrays = table.arrays()`` is a ``ContactTableArrays``
namedtuple of float64 arrays; pass it as one argument into your ``@njit`` function and call
``interpolate_contacts(arrays, y, yaw, contacts, wheelset)`` there (``contacts`` a preallocated
``(2, slots, N_QUANTITIES)`` array, ``wheelset`` a ``(2,)`` array: roll angle [rad], vertical
displacement [m]).  Quantity indices: :data:`locodyn.contact.geometry.QUANTITY_INDEX`; side 0
is the left wheel (y > 0 looking forward).
"""

from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.interpolate import PchipInterpolator

from .checks import ContactInputError, ContactTypeError, array, choice, integer, number, work_limit
from .geometry import (
    CONTACT_QUANTITIES,
    DEFAULT_MAX_SEPARATION,
    DEFAULT_MERGE_HEIGHT,
    MAX_DISPLACEMENT,
    MAX_POSITIONS,
    MAX_YAW,
    POSITIONS_REASON,
    N_QUANTITIES,
    QUANTITY_INDEX,
    ContactGeometry,
    solve_wheelset,
)
from .mounting import SIDES, MountedWheelset, Mounting, mount
from .spline import DEFAULT_SPACING

ContactTableArrays = namedtuple(
    "ContactTableArrays",
    ["grid", "values", "slopes", "transitions", "kinks", "wheelset_values", "wheelset_slopes"],
)
ContactTableArrays.__doc__ = """Table arrays for :func:`interpolate_contacts` (all float64).

``grid`` = (first y [m], y step [m], number of y, first yaw [rad], yaw step [rad], number of
yaw); ``values``/``slopes`` (yaw, y, side, slot, quantity) with d/dy slopes; ``transitions``
(yaw, y interval, side, slot): y [m] where the slot's contact appears, vanishes or jumps inside
the interval, NaN if it does not; ``kinks`` (yaw, y interval): y [m] of a contact jump of the
contact proper (everything, roll included, changes slope there), NaN if none;
``wheelset_values``/``wheelset_slopes`` (yaw, y, 2): roll angle [rad] and vertical
displacement [m]."""

_SEP = QUANTITY_INDEX["separation"]
_UW = QUANTITY_INDEX["wheel_lateral_position"]
_BISECTIONS = 30
DEFAULT_JUMP = 1.0e-3
"""A contact point moving more than this [m] along the wheel between two grid points is
treated as a jump (located by bisection, never interpolated across)."""


# ---------------------------------------------------------------------------------------------
# compiled interpolation


@njit(cache=True)
def _hermite(p0, m0, p1, m1, h, t):
    t2 = t * t
    t3 = t2 * t
    return ((2.0 * t3 - 3.0 * t2 + 1.0) * p0 + (t3 - 2.0 * t2 + t) * h * m0
            + (-2.0 * t3 + 3.0 * t2) * p1 + (t3 - t2) * h * m1)


KINK_BLEND = 0.1
"""Half-width of the blend between the two end lines at a kink, as a fraction of the kink's
distance to the nearer end of its interval."""


@njit(cache=True)
def _joined(p0, m0, p1, m1, y0, h, kink, y):
    """Value at y of the lines from the ends of an interval [y0, y0 + h], each exact on its side
    of ``kink``, blended linearly close around it so the value stays continuous."""
    left = p0 + m0 * (y - y0)
    right = p1 + m1 * (y - y0 - h)
    half = KINK_BLEND * min(kink - y0, y0 + h - kink)
    if not half > 0.0:
        return left if y < kink else right
    u = min(max((y - kink + half) / (2.0 * half), 0.0), 1.0)
    return left + u * (right - left)


@njit(cache=True)
def _layer(arrays, j, y, i, t, out, first, last):
    """Interpolate yaw layer j at y (interval i, fraction t) into out[side, slot, quantity] for
    the sides first … last − 1."""
    grid = arrays.grid
    values = arrays.values
    slopes = arrays.slopes
    h = grid[1]
    y_i = grid[0] + i * h
    n_slots = values.shape[3]
    n_q = values.shape[4]
    kink = arrays.kinks[j, i]
    for s in range(first, last):
        for k in range(n_slots):
            left = not np.isnan(values[j, i, s, k, 0])
            right = not np.isnan(values[j, i + 1, s, k, 0])
            own = arrays.transitions[j, i, s, k]
            switch = own if np.isnan(kink) else kink
            if np.isnan(own) and not np.isnan(kink) and left and right:
                # the contact proper jumps to another slot here: this slot's point only changes
                # slope, so the two end lines are blended at the kink (C⁰)
                for q in range(n_q):
                    out[s, k, q] = _joined(values[j, i, s, k, q], slopes[j, i, s, k, q],
                                           values[j, i + 1, s, k, q], slopes[j, i + 1, s, k, q],
                                           y_i, h, kink, y)
            elif np.isnan(switch):
                if left and right:
                    for q in range(n_q):
                        out[s, k, q] = _hermite(values[j, i, s, k, q], slopes[j, i, s, k, q],
                                                values[j, i + 1, s, k, q],
                                                slopes[j, i + 1, s, k, q], h, t)
                else:
                    for q in range(n_q):
                        out[s, k, q] = np.nan
            elif y < switch and left:
                for q in range(n_q):
                    out[s, k, q] = values[j, i, s, k, q] + slopes[j, i, s, k, q] * (y - y_i)
            elif y >= switch and right:
                for q in range(n_q):
                    out[s, k, q] = (values[j, i + 1, s, k, q]
                                    + slopes[j, i + 1, s, k, q] * (y - y_i - h))
            else:
                for q in range(n_q):
                    out[s, k, q] = np.nan
            out[s, k, 0] = max(out[s, k, 0], 0.0)


@njit(cache=True)
def _wheelset_layer(arrays, j, y, i, t, out):
    """Roll angle and vertical displacement of yaw layer j (end lines blended at a kink)."""
    wv = arrays.wheelset_values
    ws = arrays.wheelset_slopes
    h = arrays.grid[1]
    y_i = arrays.grid[0] + i * h
    kink = arrays.kinks[j, i]
    for m in range(2):
        if np.isnan(kink):
            out[m] = _hermite(wv[j, i, m], ws[j, i, m], wv[j, i + 1, m], ws[j, i + 1, m], h, t)
        else:
            out[m] = _joined(wv[j, i, m], ws[j, i, m], wv[j, i + 1, m], ws[j, i + 1, m], y_i, h, kink, y)


@njit(cache=True)
def _locate(first, step, count, x):
    """Interval index, fraction and an out-of-range flag on a uniform grid."""
    if count < 2:
        return 0, 0.0, False
    s = (x - first) / step
    outside = False
    if not s >= 0.0:  # also NaN: clamped to the first node, never an out-of-range index
        s = 0.0
        outside = True
    elif s > count - 1:
        s = count - 1.0
        outside = True
    i = int(s)
    i = min(i, count - 2)
    return i, s - i, outside


@njit(cache=True)
def interpolate_contacts(arrays, lateral_displacement, yaw_angle, contacts, wheelset, side=-1):
    """Contact quantities of both wheels at lateral displacement [m] and yaw [rad].

    ``contacts[side, slot, quantity]`` receives the per-contact quantities (NaN for an empty
    slot), ``wheelset`` = (roll angle [rad], vertical displacement [m]).  Returns 0, or 1 when
    the point lies outside the table (values then clamped to its edge). ``side`` 0 or 1: that
    wheel's rows only (the other's are left as they were)."""
    grid = arrays.grid
    n_y = int(grid[2])
    n_psi = int(grid[5])
    i, t, out_y = _locate(grid[0], grid[1], n_y, lateral_displacement)
    y = lateral_displacement
    if not y >= grid[0]:  # NaN included
        y = grid[0]
    y = min(y, grid[0] + (n_y - 1) * grid[1])
    j, w, out_psi = _locate(grid[3], grid[4], n_psi, yaw_angle)
    first, last = (0, 2) if side < 0 else (side, side + 1)
    _layer(arrays, j, y, i, t, contacts, first, last)
    _wheelset_layer(arrays, j, y, i, t, wheelset)
    if n_psi > 1 and w > 0.0:
        other = np.empty_like(contacts)
        _layer(arrays, j + 1, y, i, t, other, first, last)
        for s in range(first, last):
            for k in range(contacts.shape[1]):
                a_ok = not np.isnan(contacts[s, k, 0])
                b_ok = not np.isnan(other[s, k, 0])
                for q in range(contacts.shape[2]):
                    if a_ok and b_ok:
                        contacts[s, k, q] += w * (other[s, k, q] - contacts[s, k, q])
                    elif b_ok and w >= 0.5:
                        contacts[s, k, q] = other[s, k, q]
                    elif not (a_ok and w < 0.5):
                        contacts[s, k, q] = np.nan
        other_ws = np.empty(2)
        _wheelset_layer(arrays, j + 1, y, i, t, other_ws)
        for m in range(2):
            wheelset[m] += w * (other_ws[m] - wheelset[m])
    return 1 if (out_y or out_psi) else 0


@njit(cache=True)
def slot_weight(arrays, lateral_displacement, side, slot, width):
    """(w [1], dw/dy [1/m]): how much of a slot's contact counts at lateral displacement y.

    A slot whose contact point appears or vanishes at some y (its gap minimum merging into a
    neighbour's, or passing the largest separation) would switch its force on or off there;
    w rises from 0 at that y to 1 at ``width`` [m] from it (smoothstep 3u² − 2u³, C¹), so
    the contact's force fades in and out instead (at a merge the neighbour, at the same place
    and gap, carries on). 1 away from any such y; yaw layer 0 (the tables are built at zero
    yaw)."""
    grid = arrays.grid
    n_y = int(grid[2])
    h = grid[1]
    values = arrays.values
    y = lateral_displacement
    i, _, _ = _locate(grid[0], h, n_y, y)
    reach = int(width / h) + 1
    nearest = np.inf
    direction = 0.0
    for ii in range(max(i - reach, 0), min(i + reach, n_y - 2) + 1):
        left = not np.isnan(values[0, ii, side, slot, 0])
        right = not np.isnan(values[0, ii + 1, side, slot, 0])
        if left == right:
            continue
        at = arrays.transitions[0, ii, side, slot]
        if np.isnan(at):
            at = arrays.kinks[0, ii]
        if np.isnan(at):
            at = grid[0] + (ii + 0.5) * h
        distance = abs(y - at)
        if distance < nearest:
            nearest = distance
            direction = 1.0 if y >= at else -1.0
    if not nearest < width:
        return 1.0, 0.0
    u = nearest / width
    return u * u * (3.0 - 2.0 * u), direction * 6.0 * u * (1.0 - u) / width


def pack_table(arrays: ContactTableArrays) -> np.ndarray:
    """The table's arrays as one float64 vector, for a component's data blob.

    Layout: n_yaw, n_y, slots, n_quantities, then grid, values, slopes, transitions, kinks,
    wheelset_values, wheelset_slopes, each flattened (C order); :func:`unpack_table` reads it back.
    """
    n_yaw, n_y, _, slots, quantities = arrays.values.shape
    head = np.array([n_yaw, n_y, slots, quantities], dtype=float)
    return np.concatenate([head] + [np.ascontiguousarray(a, dtype=float).ravel() for a in arrays])


@njit(cache=True)
def unpack_table(flat):
    """The :class:`ContactTableArrays` views of a vector from :func:`pack_table` (no copies)."""
    n_yaw, n_y, slots, q = int(flat[0]), int(flat[1]), int(flat[2]), int(flat[3])
    o = 4
    grid = flat[o:o + 6]
    o += 6
    size = n_yaw * n_y * 2 * slots * q
    values = flat[o:o + size].reshape((n_yaw, n_y, 2, slots, q))
    o += size
    slopes = flat[o:o + size].reshape((n_yaw, n_y, 2, slots, q))
    o += size
    size = n_yaw * (n_y - 1) * 2 * slots
    transitions = flat[o:o + size].reshape((n_yaw, n_y - 1, 2, slots))
    o += size
    kinks = flat[o:o + n_yaw * (n_y - 1)].reshape((n_yaw, n_y - 1))
    o += n_yaw * (n_y - 1)
    wheelset_values = flat[o:o + n_yaw * n_y * 2].reshape((n_yaw, n_y, 2))
    o += n_yaw * n_y * 2
    wheelset_slopes = flat[o:o + n_yaw * n_y * 2].reshape((n_yaw, n_y, 2))
    return ContactTableArrays(grid, values, slopes, transitions, kinks, wheelset_values,
                              wheelset_slopes)


def packed_table_size(flat) -> int:
    """Length of a packed table (to find what follows it in a blob)."""
    n_yaw, n_y, slots, q = (int(v) for v in flat[:4])
    return (4 + 6 + 2 * n_yaw * n_y * 2 * slots * q + n_yaw * (n_y - 1) * 2 * slots
            + n_yaw * (n_y - 1) + 2 * n_yaw * n_y * 2)


@njit(cache=True)
def primary_slot(contacts, side):
    """Slot index of the contact proper (smallest separation) of one side; −1 if none."""
    best = -1
    best_sep = np.inf
    for k in range(contacts.shape[1]):
        sep = contacts[side, k, 0]
        if not np.isnan(sep) and sep < best_sep:
            best_sep = sep
            best = k
    return best


@njit(cache=True)
def _interpolate_many(arrays, lateral, yaw, contacts, wheelset, status):
    for n in range(lateral.size):
        status[n] = interpolate_contacts(arrays, lateral[n], yaw[n], contacts[n], wheelset[n])


# ---------------------------------------------------------------------------------------------
# table building


def _uniform(name, values, allow_single, limit):
    v = array(name, values, minimum=-limit, maximum=limit).ravel()
    if v.size == 1:
        if allow_single:
            return v, 0.0
        raise ContactInputError(f"{name} needs at least 2 values, got {v.size}")
    step = np.diff(v)
    if not np.all(step > 0.0) or np.max(np.abs(step - step[0])) > 1e-9 * max(abs(step[0]), 1e-12) + 1e-15:
        raise ContactInputError(f"{name} must be increasing and uniformly spaced (the compiled "
                                f"kernel indexes it directly), got steps from {step.min():g} to "
                                f"{step.max():g}")
    return v, float(step[0])


def _match(prev_u, prev_du, cur_u):
    """Greedy pairing of previous slot positions (predicted) with current contact positions."""
    pairs = []
    if len(prev_u) == 0 or len(cur_u) == 0:
        return pairs
    cost = []
    for a, (u0, du) in enumerate(zip(prev_u, prev_du)):
        predicted = u0 + du
        tolerance = 2e-3 + 2.0 * abs(du)
        for b, u1 in enumerate(cur_u):
            d = abs(u1 - predicted)
            if d <= tolerance:
                cost.append((d, a, b))
    used_a, used_b = set(), set()
    for d, a, b in sorted(cost):
        if a not in used_a and b not in used_b:
            pairs.append((a, b))
            used_a.add(a)
            used_b.add(b)
    return pairs


def _track(contacts, slots, start):
    """Assign the contacts of one side and yaw layer to slots; returns (values, branch ids).

    ``contacts[i, m, q]`` sorted by separation per grid point i (NaN padded); tracking starts
    at grid point ``start`` and runs outwards both ways."""
    n_y = contacts.shape[0]
    out = np.full((n_y, slots, contacts.shape[2]), np.nan)
    branch = np.full((n_y, slots), -1, dtype=np.int64)
    present = [np.nonzero(~np.isnan(contacts[i, :, _SEP]))[0] for i in range(n_y)]
    next_id = [0]

    def place(i, assignment):
        for k, m in assignment.items():
            out[i, k] = contacts[i, m]

    # start: contacts ordered from the field side (tread first), as many as there are slots
    order = sorted(present[start], key=lambda m: -contacts[start, m, _UW])[:slots]
    first = {}
    for k, m in enumerate(order):
        first[k] = m
        branch[start, k] = next_id[0]
        next_id[0] += 1
    place(start, first)

    for direction in (+1, -1):
        i_prev, i_prev2 = start, None
        i = start + direction
        while 0 <= i < n_y:
            prev_slots = [k for k in range(slots) if branch[i_prev, k] >= 0]
            prev_u = [out[i_prev, k, _UW] for k in prev_slots]
            prev_du = []
            for k in prev_slots:
                if i_prev2 is not None and branch[i_prev2, k] == branch[i_prev, k]:
                    prev_du.append(out[i_prev, k, _UW] - out[i_prev2, k, _UW])
                else:
                    prev_du.append(0.0)
            cur = sorted(present[i], key=lambda m: contacts[i, m, _SEP])
            cur_u = [contacts[i, m, _UW] for m in cur]
            pairs = _match(prev_u, prev_du, cur_u)
            assignment = {}
            for a, b in pairs:
                k = prev_slots[a]
                assignment[k] = cur[b]
                branch[i, k] = branch[i_prev, k]
            matched = {b for _, b in pairs}
            for b, m in enumerate(cur):  # new contacts, lowest separation first
                if b in matched:
                    continue
                free = [k for k in range(slots) if k not in assignment and branch[i_prev, k] < 0]
                free = free or [k for k in range(slots) if k not in assignment]
                if not free:
                    break
                k = free[0]
                assignment[k] = m
                branch[i, k] = next_id[0]
                next_id[0] += 1
            place(i, assignment)
            i_prev2, i_prev = i_prev, i
            i += direction
    return out, branch


def _runs(count, breaks):
    """Maximal index ranges [i, j] whose inner intervals are not in ``breaks``."""
    runs, i = [], 0
    for m in range(count - 1):
        if m in breaks:
            runs.append((i, m))
            i = m + 1
    runs.append((i, count - 1))
    return runs


def _pchip_slopes(x, y):
    """Node slopes of scipy's PCHIP (zero for a single node)."""
    if x.size < 2:
        return np.zeros_like(y)
    return PchipInterpolator(x, y, axis=0)(x, 1)


def _slot_slopes(lateral, values, branch, breaks):
    """PCHIP slopes d/dy per slot, over runs of one branch not crossing a break interval."""
    slopes = np.zeros_like(values)
    n_y, slots = branch.shape
    for k in range(slots):
        cut = set(breaks[k])
        cut.update(i for i in range(n_y - 1) if branch[i, k] != branch[i + 1, k])
        for i, j in _runs(n_y, cut):
            if branch[i, k] >= 0:
                slopes[i:j + 1, k] = _pchip_slopes(lateral[i:j + 1], values[i:j + 1, k])
    return slopes


@dataclass(frozen=True)
class ContactTable:
    """Contact geometry tabulated over lateral displacement (and yaw); see module docstring.

    ``values[yaw, y, side, slot, quantity]`` (quantities as
    :data:`~locodyn.contact.geometry.CONTACT_QUANTITIES`), ``roll_angle`` and
    ``vertical_displacement`` ``[yaw, y]``.
    """

    lateral_displacement: np.ndarray
    yaw_angle: np.ndarray
    values: np.ndarray
    slopes: np.ndarray
    transitions: np.ndarray
    kinks: np.ndarray
    roll_angle: np.ndarray
    vertical_displacement: np.ndarray
    wheelset_slopes: np.ndarray
    wheelset: MountedWheelset
    max_separation: float

    @property
    def slots(self) -> int:
        return int(self.values.shape[3])

    def arrays(self) -> ContactTableArrays:
        """The arrays for :func:`interpolate_contacts` (see module docstring)."""
        y, psi = self.lateral_displacement, self.yaw_angle
        grid = np.array([y[0], y[1] - y[0], y.size, psi[0],
                         psi[1] - psi[0] if psi.size > 1 else 1.0, psi.size])
        ws = np.ascontiguousarray(np.stack([self.roll_angle, self.vertical_displacement], -1))
        return ContactTableArrays(grid, np.ascontiguousarray(self.values),
                                  np.ascontiguousarray(self.slopes),
                                  np.ascontiguousarray(self.transitions),
                                  np.ascontiguousarray(self.kinks), ws,
                                  np.ascontiguousarray(self.wheelset_slopes))

    def evaluate(self, lateral_displacement, yaw_angle=0.0):
        """Interpolated contacts at arbitrary points: (contacts[..., side, slot, quantity],
        wheelset[..., 2] (roll [rad], vertical displacement [m]), status[...])."""
        lat = array("lateral_displacement", lateral_displacement, unit="m")
        yaw_values = array("yaw_angle", yaw_angle, unit="rad")
        try:
            yaw = np.broadcast_to(yaw_values, lat.shape)
        except ValueError:
            raise ContactInputError(f"yaw_angle of shape {yaw_values.shape} does not broadcast "
                                    f"to lateral_displacement's shape {lat.shape}") from None
        flat_lat = np.ascontiguousarray(lat.ravel())
        flat_yaw = np.ascontiguousarray(yaw.ravel())
        n = flat_lat.size
        contacts = np.empty((n, 2, self.slots, N_QUANTITIES))
        wheelset = np.empty((n, 2))
        status = np.empty(n, dtype=np.int64)
        _interpolate_many(self.arrays(), flat_lat, flat_yaw, contacts, wheelset, status)
        shape = lat.shape
        return (contacts.reshape(shape + contacts.shape[1:]), wheelset.reshape(shape + (2,)),
                status.reshape(shape))

    def primary(self, name: str, lateral_displacement=None, yaw_angle=0.0) -> np.ndarray:
        """A quantity at the contact proper of each side, shape (..., side): at the grid
        (first yaw layer) or, interpolated, at ``lateral_displacement``."""
        choice("name", name, QUANTITY_INDEX)
        if lateral_displacement is None:
            contacts = self.values[0]
        else:
            contacts = self.evaluate(lateral_displacement, yaw_angle)[0]
        sep = np.where(np.isnan(contacts[..., _SEP]), np.inf, contacts[..., _SEP])
        k = np.argmin(sep, axis=-1)
        q = contacts[..., QUANTITY_INDEX[name]]
        return np.take_along_axis(q, k[..., None], axis=-1)[..., 0]

    def rolling_radius_difference(self, lateral_displacement=None, yaw_angle=0.0) -> np.ndarray:
        """Δr = r_left − r_right at the contacts proper [m] (at the grid, or interpolated)."""
        r = self.primary("rolling_radius", lateral_displacement, yaw_angle)
        return r[..., 0] - r[..., 1]

    def to_dataset(self):
        """The table as an ``xarray.Dataset`` with dims (yaw_angle, lateral_displacement, side,
        slot); every variable carries ``units``."""
        import xarray as xr

        dims = ("yaw_angle", "lateral_displacement", "side", "slot")
        data = {name: (dims, self.values[..., k], {"units": units, "long_name": text})
                for k, (name, units, text) in enumerate(CONTACT_QUANTITIES)}
        data["roll_angle"] = (dims[:2], self.roll_angle,
                              {"units": "rad", "long_name": "wheelset roll angle"})
        data["vertical_displacement"] = (dims[:2], self.vertical_displacement,
                                         {"units": "m", "long_name": "wheelset vertical "
                                                                     "displacement"})
        r = self.values[..., QUANTITY_INDEX["rolling_radius"]]
        sep = np.where(np.isnan(self.values[..., _SEP]), np.inf, self.values[..., _SEP])
        k = np.argmin(sep, axis=-1)
        rp = np.take_along_axis(r, k[..., None], axis=-1)[..., 0]
        data["rolling_radius_difference"] = (dims[:2], rp[..., 0] - rp[..., 1],
                                             {"units": "m", "long_name": "rolling radius "
                                                                         "difference left minus "
                                                                         "right"})
        return xr.Dataset(data, coords={
            "yaw_angle": ("yaw_angle", self.yaw_angle, {"units": "rad"}),
            "lateral_displacement": ("lateral_displacement", self.lateral_displacement,
                                     {"units": "m"}),
            "side": list(SIDES), "slot": np.arange(self.slots)})


def _bisect(wheelset, solve_kw, yaw, y_a, y_b, is_left):
    """y in (y_a, y_b) where ``is_left(geometry)`` turns from True to False."""
    lo, hi = y_a, y_b
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        g = solve_wheelset(wheelset, np.array([mid]), np.array([yaw]), **solve_kw)
        if is_left(g.contacts[0]):
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-10:
            break
    return 0.5 * (lo + hi)


def _nearest_is(side, u_a, u_b, primary_only):
    """Classifier: is the (primary / any) contact of ``side`` nearer to u_a than to u_b?"""
    def is_left(contacts):
        c = contacts[side]
        u = c[:, _UW]
        ok = ~np.isnan(u)
        if primary_only:
            sep = np.where(ok, c[:, _SEP], np.inf)
            u = u[[int(np.argmin(sep))]]
        else:
            u = u[ok]
        return np.min(np.abs(u - u_a)) <= np.min(np.abs(u - u_b))
    return is_left


def _present_is(side, u_ref):
    """Classifier: is a contact of ``side`` within 2 mm of u_ref?"""
    def is_there(contacts):
        u = contacts[side][:, _UW]
        u = u[~np.isnan(u)]
        return u.size > 0 and np.min(np.abs(u - u_ref)) <= 2e-3
    return is_there


def build_table(wheelset: MountedWheelset, lateral_displacements, yaw_angles=None, *,
                slots: int = 3, max_separation: float = DEFAULT_MAX_SEPARATION,
                merge_height: float = DEFAULT_MERGE_HEIGHT, constrain_roll: bool = True,
                jump: float = DEFAULT_JUMP) -> ContactTable:
    """Tabulate a mounted wheelset; see :func:`contact_table`."""
    if not isinstance(wheelset, MountedWheelset):
        raise ContactTypeError(f"wheelset must be a MountedWheelset (from mounting.mount), got "
                               f"{type(wheelset).__name__}")
    lateral, _ = _uniform("lateral_displacements", lateral_displacements, False,
                          MAX_DISPLACEMENT)
    yaw, _ = _uniform("yaw_angles", [0.0] if yaw_angles is None else yaw_angles, True,
                      MAX_YAW * (1.0 - 1e-12))
    work_limit("contact table: number of wheelset positions (lateral × yaw)",
               lateral.size * yaw.size, MAX_POSITIONS, POSITIONS_REASON)
    slots = integer("slots", slots, 1, 6)
    jump = number("jump", jump, minimum=0.0, maximum=0.05, strict_minimum=True, unit="m")
    solve_kw = {"max_contacts": slots + 1, "max_separation": max_separation,
                    "merge_height": merge_height, "constrain_roll": constrain_roll}
    n_psi, n_y = yaw.size, lateral.size
    values = np.full((n_psi, n_y, 2, slots, N_QUANTITIES), np.nan)
    slopes = np.zeros_like(values)
    transitions = np.full((n_psi, n_y - 1, 2, slots), np.nan)
    kinks = np.full((n_psi, n_y - 1), np.nan)
    roll = np.empty((n_psi, n_y))
    vertical = np.empty((n_psi, n_y))
    ws_slopes = np.empty((n_psi, n_y, 2))
    start = int(np.argmin(np.abs(lateral)))
    for j, psi in enumerate(yaw):
        geo: ContactGeometry = solve_wheelset(wheelset, lateral, np.full(n_y, psi), **solve_kw)
        roll[j] = geo.roll_angle
        vertical[j] = geo.vertical_displacement
        tracked = [_track(geo.contacts[:, s], slots, start) for s in range(2)]
        for s in range(2):
            values[j, :, s] = tracked[s][0]
        # the contact proper of each side, node by node, and where it jumps
        sep = np.where(np.isnan(values[j][..., _SEP]), np.inf, values[j][..., _SEP])
        proper = np.argmin(sep, axis=-1)  # (y, side)
        u_proper = np.take_along_axis(values[j][..., _UW], proper[..., None], -1)[..., 0]
        for i in range(n_y - 1):
            for s in range(2):
                b_a = tracked[s][1][i, proper[i, s]]
                b_b = tracked[s][1][i + 1, proper[i + 1, s]]
                du = abs(u_proper[i + 1, s] - u_proper[i, s])
                if b_a != b_b or du > jump:
                    kinks[j, i] = _bisect(wheelset, solve_kw, psi, lateral[i], lateral[i + 1],
                                          _nearest_is(s, u_proper[i, s], u_proper[i + 1, s],
                                                      True))
                    break
        kink_intervals = set(np.nonzero(~np.isnan(kinks[j]))[0].tolist())
        for s in range(2):
            v, branch = tracked[s]
            breaks = []
            for k in range(slots):
                cut = set(kink_intervals)
                for i in range(n_y - 1):
                    if i in kink_intervals:
                        continue
                    a, b = branch[i, k], branch[i + 1, k]
                    if a >= 0 and b >= 0 and a == b:
                        if abs(v[i + 1, k, _UW] - v[i, k, _UW]) > jump:
                            transitions[j, i, s, k] = _bisect(
                                wheelset, solve_kw, psi, lateral[i], lateral[i + 1],
                                _nearest_is(s, v[i, k, _UW], v[i + 1, k, _UW], False))
                            cut.add(i)
                    elif a != b:
                        ref = v[i, k, _UW] if a >= 0 else v[i + 1, k, _UW]
                        there = _present_is(s, ref)
                        transitions[j, i, s, k] = _bisect(
                            wheelset, solve_kw, psi, lateral[i], lateral[i + 1],
                            there if a >= 0 else (lambda c, f=there: not f(c)))
                        cut.add(i)
                breaks.append(cut)
            slopes[j, :, s] = _slot_slopes(lateral, v, branch, breaks)
        for i0, i1 in _runs(n_y, kink_intervals):
            for m, series in enumerate((roll[j], vertical[j])):
                ws_slopes[j, i0:i1 + 1, m] = _pchip_slopes(lateral[i0:i1 + 1],
                                                           series[i0:i1 + 1])
    return ContactTable(lateral, yaw, values, slopes, transitions, kinks, roll, vertical,
                        ws_slopes, wheelset, float(max_separation))


def contact_table(wheel, rail, lateral_displacements, yaw_angles=None, *, slots: int = 3,
                  max_separation: float = DEFAULT_MAX_SEPARATION,
                  merge_height: float = DEFAULT_MERGE_HEIGHT, spacing: float = DEFAULT_SPACING,
                  constrain_roll: bool = True, jump: float = DEFAULT_JUMP,
                  **mounting) -> ContactTable:
    """Contact table of a wheelset over ``lateral_displacements`` [m] (uniform, increasing) and
    optionally ``yaw_angles`` [rad] (uniform).

    ``wheel``, ``rail``: profiles, names or paths, or ``(left, right)`` pairs; mounting
    keywords as :class:`~locodyn.contact.mounting.Mounting` (gauge, flange_back, wheel_radius,
    rail_inclination, gauge_depth); ``slots`` contact slots per wheel; ``max_separation`` [m]
    up to which a secondary contact is kept; ``jump`` [m] the contact-point displacement
    between neighbouring grid points treated as a jump; see :mod:`locodyn.contact.geometry`
    for ``merge_height``, ``spacing`` and ``constrain_roll``.
    """
    wheelset = mount(wheel, rail, Mounting.from_kwargs(**mounting), spacing)
    return build_table(wheelset, lateral_displacements, yaw_angles, slots=slots,
                       max_separation=max_separation, merge_height=merge_height,
                       constrain_roll=constrain_roll, jump=jump)
