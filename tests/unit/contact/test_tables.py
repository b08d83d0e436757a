"""Contact tables: interpolation against the direct solution, jumps, the compiled kernel."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from locodyn.contact.geometry import N_QUANTITIES, solve_wheelset
from locodyn.contact.plots import plot_contact_geometry
from locodyn.contact.tables import contact_table, interpolate_contacts, primary_slot

S1002_UIC60 = {"rail_inclination": 1 / 40, "gauge": 1.435, "flange_back": 1.360,
               "wheel_radius": 0.46}
GRID = np.linspace(-10e-3, 10e-3, 401)  # 0.05 mm steps
H = GRID[1] - GRID[0]


@pytest.fixture(scope="module")
def table():
    return contact_table("s1002", "uic60", GRID, **S1002_UIC60)


def _events(table):
    k = table.kinks[0]
    t = table.transitions[0]
    return np.r_[k[~np.isnan(k)], t[~np.isnan(t)]]


def _differences(q, order):
    """|Δ^order q| at the nodes (padded at the ends), per side."""
    d = np.abs(np.diff(q, n=order, axis=0))
    pad = order // 2
    return np.concatenate([np.repeat(d[:1], pad, 0), d, np.repeat(d[-1:], order - pad, 0)])


def test_interpolation_reproduces_direct_geometry_on_the_tread(table):
    """On the tread (0.5 … 3.5 mm: contact inside S1002 section B and the UIC60 crown arc, so
    every quantity is smooth) the cubic Hermite interpolation with PCHIP slopes errs by
    O(h³ q'''): at most the local third difference |Δ³q| ≈ h³|q'''| of the tabulated values."""
    rng = np.random.default_rng(3)
    y = rng.uniform(0.5e-3, 3.5e-3, 200)
    direct = solve_wheelset(table.wheelset, y)
    i = ((y - GRID[0]) / H).astype(int)
    for name in ("rolling_radius", "contact_angle", "wheel_lateral_position",
                 "rail_lateral_position", "vertical_position", "rail_curvature"):
        bound = _differences(table.primary(name), 3)
        local = np.maximum.reduce([bound[np.clip(i + k, 0, GRID.size - 1)] for k in (-1, 0, 1, 2)])
        err = np.abs(table.primary(name, y) - direct.quantity(name)[:, :, 0])
        assert np.all(err <= local + 1e-13), name
    _, ws, _ = table.evaluate(y)
    np.testing.assert_allclose(ws[:, 0], direct.roll_angle, atol=1e-10)


def test_interpolation_error_away_from_jumps_is_bounded_by_the_local_variation(table):
    """Over ±10 mm, more than one grid step from any recorded jump: where a contact crosses a
    profile section join (S1002 D/E/F in flange contact) the quantities have kinks, and a
    cubic through a slope jump Δs errs by ~hΔs/8 ≈ |Δ²q|/8 — required: within half the local
    second difference.  Curvatures themselves jump at the joins: within the local first
    difference (plus 5e-5 relative + 1e-5 /m: the ripple of d²z/du² between the 0.1 mm
    profile-grid nodes, which the direct solution follows and a 0.05 mm table does not; on a
    70° flank d²z/du² = κ(1 + z'²)^1.5 is 25 κ, so the ripple is largest there)."""
    rng = np.random.default_rng(4)
    y = np.sort(rng.uniform(-9.9e-3, 9.9e-3, 1500))
    y = y[np.min(np.abs(y[:, None] - _events(table)[None, :]), axis=1) > H]
    direct = solve_wheelset(table.wheelset, y)
    i = ((y - GRID[0]) / H).astype(int)
    for name, order, factor, floor in (
            ("rolling_radius", 2, 0.5, 1e-12), ("contact_angle", 2, 0.5, 1e-12),
            ("wheel_lateral_position", 2, 0.5, 1e-12), ("lateral_position", 2, 0.5, 1e-12),
            ("vertical_position", 2, 0.5, 1e-12), ("wheel_curvature", 1, 1.0, 1e-5),
            ("rail_curvature", 1, 1.0, 1e-5)):
        d = _differences(table.primary(name), order)
        local = np.maximum.reduce([d[np.clip(i + k, 0, GRID.size - 1)] for k in (-1, 0, 1, 2)])
        exact = direct.quantity(name)[:, :, 0]
        err = np.abs(table.primary(name, y) - exact)
        if order == 1:
            floor = floor + 5e-5 * np.abs(exact)
        assert np.all(err <= factor * local + floor), name


def test_no_interpolation_across_contact_jumps(table):
    """Where the contact proper jumps from one of two coexisting contacts to the other
    (two-point contact; S1002/UIC60 1:40 jumps ~10 mm along the wheel near ±0.21 and
    ±4.85 mm) the kernel uses each side's own branch: half-way between the recorded jump and
    either neighbouring node the contact position agrees with the direct solution to 1e-4 of
    the jump (interpolating across it would miss by up to half the jump), and so does the
    roll angle, which has a kink there, to 1e-8 rad."""
    kinks = table.kinks[0]
    up = table.primary("wheel_lateral_position")
    count = 0
    for i in np.nonzero(~np.isnan(kinks))[0]:
        yk = kinks[i]
        side = 0 if yk > 0 else 1
        jump = abs(up[i + 1, side] - up[i, side])
        if jump < 5e-3:
            continue  # the fast sweep onto the flange flank near 6.24 mm (see report)
        y = np.array([0.5 * (GRID[i] + yk), 0.5 * (yk + GRID[i + 1])])
        direct = solve_wheelset(table.wheelset, y)
        err = np.abs(table.primary("wheel_lateral_position", y)[:, side]
                     - direct.quantity("wheel_lateral_position")[:, side, 0])
        assert np.all(err <= 1e-4 * jump)
        _, ws, _ = table.evaluate(y)
        np.testing.assert_allclose(ws[:, 0], direct.roll_angle, atol=1e-8)
        count += 1
    assert count == 4


def test_interpolation_is_continuous_at_the_nodes(table):
    """At every node the interpolant from the left and from the right both equal the stored
    node value (no indexing slip between intervals)."""
    eps = 1e-12
    left, _, _ = table.evaluate(GRID[1:-1] - eps)
    right, _, _ = table.evaluate(GRID[1:-1] + eps)
    node = table.values[0, 1:-1]
    for interp in (left, right):
        both = ~np.isnan(node[..., 0]) & ~np.isnan(interp[..., 0])
        scale = np.nanmax(np.abs(node), axis=(0, 1, 2)) + 1e-30
        dev = np.abs(interp - node)[both] / scale
        assert np.max(dev) < 1e-6


def _delta_r_from_kernel(arrays, y):
    contacts = np.empty((2, arrays.values.shape[3], N_QUANTITIES))
    wheelset = np.empty(2)
    out = np.empty(y.size)
    for n in range(y.size):
        interpolate_contacts(arrays, y[n], 0.0, contacts, wheelset)
        left = primary_slot(contacts, 0)
        right = primary_slot(contacts, 1)
        out[n] = contacts[0, left, 1] - contacts[1, right, 1]
    return out


_delta_r_compiled = njit(_delta_r_from_kernel)


def test_kernel_is_callable_from_compiled_code(table):
    """The kernel and the arrays namedtuple work inside a user's @njit function and give the
    same Δr as the Python-level evaluation."""
    y = np.linspace(-9e-3, 9e-3, 77)
    np.testing.assert_allclose(_delta_r_compiled(table.arrays(), y),
                               table.rolling_radius_difference(y), rtol=0, atol=1e-15)


@njit
def _one_side_then_both(arrays, y, side):
    one = np.full((2, arrays.values.shape[3], N_QUANTITIES), -1.0)
    both = np.empty_like(one)
    wheelset_one, wheelset_both = np.empty(2), np.empty(2)
    interpolate_contacts(arrays, y, 0.0, one, wheelset_one, side)
    interpolate_contacts(arrays, y, 0.0, both, wheelset_both)
    return one, both, wheelset_one, wheelset_both


def test_one_side_is_the_same_as_that_side_of_both(table):
    """Asked for one wheel, the kernel fills that wheel's rows exactly as it does for both (the
    same arithmetic), leaves the other's untouched, and gives the same wheelset roll and height;
    across the tread, the flange and a contact jump."""
    for y in (-8.7e-3, -1e-3, 0.0, 2.3e-3, 6.1e-3, 8.9e-3):
        for side in (0, 1):
            one, both, ws_one, ws_both = _one_side_then_both(table.arrays(), y, side)
            np.testing.assert_array_equal(one[side], both[side])
            assert np.all(one[1 - side] == -1.0)
            np.testing.assert_array_equal(ws_one, ws_both)


def test_out_of_range_is_flagged_and_clamped(table):
    """Outside the tabulated range the kernel reports status 1 and returns the edge values."""
    c, _, status = table.evaluate(np.array([0.0, 0.0105]))
    assert list(status) == [0, 1]
    np.testing.assert_allclose(c[1], table.values[0, -1], equal_nan=True)


def test_yaw_layers_are_interpolated_linearly():
    """A table over yaw 0 and 5 mrad, evaluated at 2.5 mrad on the tread: yaw acts on the
    contact geometry to second order (ψ²), so linear interpolation in ψ errs by at most
    ~ψ²/4 · ∂²q/∂ψ²; measured against the direct solution at 2.5 mrad, required within
    1e-6 m (rolling radius, contact x-position) and 1e-4 rad (contact angle)."""
    tab = contact_table("s1002", "uic60", np.linspace(-4e-3, 4e-3, 161), [0.0, 5e-3],
                        **S1002_UIC60)
    y = np.linspace(-3.3e-3, 3.1e-3, 9)
    direct = solve_wheelset(tab.wheelset, y, 2.5e-3)
    for name, tol in (("rolling_radius", 1e-6), ("longitudinal_position", 1e-6),
                      ("contact_angle", 1e-4)):
        err = np.abs(tab.primary(name, y, 2.5e-3) - direct.quantity(name)[:, :, 0])
        assert np.all(err < tol), name


def test_table_dataset_and_bad_grids(table):
    """The Dataset carries units and side names; non-uniform grids are refused."""
    ds = table.to_dataset()
    assert ds["contact_angle"].attrs["units"] == "rad"
    assert list(ds["side"].values) == ["left", "right"]
    assert float(ds["rolling_radius_difference"].isel(yaw_angle=0).sel(
        lateral_displacement=0.0, method="nearest")) == pytest.approx(0.0, abs=1e-15)
    with pytest.raises(ValueError, match="uniformly spaced"):
        contact_table("s1002", "uic60", [0.0, 1e-3, 3e-3], **S1002_UIC60)
    with pytest.raises(ValueError, match="slots"):
        contact_table("s1002", "uic60", GRID, slots=0, **S1002_UIC60)


def test_geometry_plot_shows_the_table(table):
    """The plot helper returns a Figure whose first panel is the table's Δr in mm."""
    fig = plot_contact_geometry(table)
    assert len(fig.axes) == 4
    x, dr = fig.axes[0].lines[0].get_data()
    np.testing.assert_allclose(x, GRID * 1e3)
    np.testing.assert_allclose(dr, table.rolling_radius_difference() * 1e3)
