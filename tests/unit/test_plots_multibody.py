"""Figures of multibody results, on synthetic results whose curves are known in closed form
(conftest.synthetic_multibody_results: four wheelsets hunting with A = 8 mm at 2 Hz, the flange
touching beyond the 6 mm clearance, contact point 1 present only there).

What is checked is the content: each curve equals its variable in the figure's unit, the limit
lines lie at the published values, absent contact points leave gaps, tread and flange points are
told apart, the instants and ellipses are the ones the data imply.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import pytest
from conftest import (
    FLANGE_ANGLE,
    FLANGE_CLEARANCE,
    FLANGE_POSITION,
    FLANGE_STIFFNESS,
    HUNTING_AMPLITUDE,
    STATIC_WHEEL_LOAD,
    hunting_displacement,
)
from matplotlib.collections import PathCollection, PolyCollection
from matplotlib.colors import to_rgba
from matplotlib.patches import Ellipse

from locodyn.plots import FIGURES, INCOMPLETE_COLOUR, figures_for, missing_for_plots
from locodyn.plots_multibody import (
    POINT_COLOUR,
    FigureError,
    is_multibody,
    nadal_limit_of_run,
    plot_body_motion,
    plot_contact_ellipses,
    plot_contact_position,
    plot_derailment_quotient,
    plot_lateral_forces,
    plot_suspension,
    plot_wheelset_lateral_displacement,
)

MULTIBODY_FIGURES = ["program", "speed", "currents", "motor_torque", "wheelset_lateral_displacement",
                     "lateral_forces", "derailment_quotient", "contact_position", "contact_ellipses",
                     "body_motion", "suspension_primary", "suspension_secondary", "suspension_other"]


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def line(ax, label):
    found = [line for line in ax.get_lines() if line.get_label() == label]
    assert len(found) == 1, (label, [line.get_label() for line in ax.get_lines()])
    return found[0]


def level_lines(ax):
    """The y values of the horizontal lines (axhline: two points at one y) on ax."""
    return sorted(float(line.get_ydata()[0]) for line in ax.get_lines()
                  if len(line.get_ydata()) == 2 and line.get_ydata()[0] == line.get_ydata()[1]
                  and list(line.get_xdata()) == [0, 1])


# --- 1. lateral displacement (paper Fig. 11) ---------------------------------------------------


def test_lateral_displacement_is_the_hunting_curve_in_mm_against_time_and_distance(synthetic_multibody):
    """y1 = 8 mm sin(4π t); the run covers 30 m/s × 4 s = 120 m > 20 m, so a distance panel with
    x = 30 t; the 6 mm flange clearance ± dashed on both."""
    ds = synthetic_multibody()
    fig = plot_wheelset_lateral_displacement(ds)
    by_time, by_distance = fig.axes
    time = ds.time.values
    expected = hunting_displacement(time) * 1e3
    for ax, x in ((by_time, time), (by_distance, 30.0 * time)):
        first = line(ax, "wheelset 1")
        np.testing.assert_allclose(first.get_xdata(), x, rtol=1e-12)
        np.testing.assert_allclose(first.get_ydata(), expected[:, 0], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(line(ax, "wheelset 4").get_ydata(), expected[:, 3], atol=1e-12)
        assert first.get_linewidth() > line(ax, "wheelset 2").get_linewidth()
        assert level_lines(ax) == [-6.0, 6.0]
        assert [line.get_linestyle() for line in ax.get_lines() if line.get_xdata()[0] == 0 and
                len(line.get_xdata()) == 2] == ["--", "--"]
    assert "positive to the left" in by_time.get_ylabel()
    assert by_distance.get_xlabel() == "distance travelled [m]"


def test_lateral_displacement_of_one_wheelset_on_a_short_run(synthetic_multibody):
    """1 m/s for 4 s covers 4 m: no distance panel; without flange_clearance no dashed lines."""
    ds = synthetic_multibody(speed=1.0, flange_clearance=None)
    fig = plot_wheelset_lateral_displacement(ds, all_wheelsets=False)
    assert len(fig.axes) == 1
    assert [line.get_label() for line in fig.axes[0].get_lines()] == ["wheelset 1"]
    assert level_lines(fig.axes[0]) == []
    assert len(plot_wheelset_lateral_displacement(ds, against_distance=True).axes) == 2
    with pytest.raises(FigureError, match=r"wheelset = 7: not in the results; allowed: 1, 2, 3, 4"):
        plot_wheelset_lateral_displacement(ds, wheelset=7)


# --- 2. lateral forces (paper Fig. 13) ---------------------------------------------------------


def test_lateral_forces_are_y_left_right_and_their_sum_in_kn(synthetic_multibody):
    """Y = −15 kN y/A ∓ N1 sin β; at t = 0.125 s (y1 = A) the left flange carries
    N1 = 30 MN/m × 2 mm = 60 kN: Y_left = −15 − 60 sin 70° = −71.38 kN, Y_right = −15 kN."""
    ds = synthetic_multibody()
    fig = plot_lateral_forces(ds)
    wheels, shift = fig.axes
    left, right = line(wheels, "left wheel"), line(wheels, "right wheel")
    np.testing.assert_allclose(left.get_ydata(), ds.wheel_lateral_force.sel(wheelset=1, side="left") / 1e3)
    np.testing.assert_allclose(right.get_ydata(), ds.wheel_lateral_force.sel(wheelset=1, side="right") / 1e3)
    total = line(shift, "ΣY, wheelset 1").get_ydata()
    np.testing.assert_allclose(total, left.get_ydata() + right.get_ydata(), atol=1e-9)
    peak = int(np.argmin(np.abs(ds.time.values - 0.125)))
    assert left.get_ydata()[peak] == pytest.approx(-15.0 - 60.0 * math.sin(math.radians(70.0)), rel=1e-9)
    assert right.get_ydata()[peak] == pytest.approx(-15.0, rel=1e-9)
    assert "positive to the left" in wheels.get_ylabel() and "[kN]" in wheels.get_ylabel()


# --- 3. derailment quotient --------------------------------------------------------------------

# Nadal by hand: β = 70°, μ = 0.3: (2.74748 − 0.3)/(1 + 0.3 × 2.74748) = 2.44748/1.82424 = 1.34164;
# β = 60°: (1.73205 − 0.3)/(1 + 0.3 × 1.73205) = 1.43205/1.51962 = 0.94238 (5 digits by hand).
NADAL_70 = 1.34164
NADAL_60 = 0.94238


def test_derailment_quotient_per_wheel_with_the_08_and_nadal_limits(synthetic_multibody):
    """β from the contact angles (70° at the flange point), μ = 0.3 from the attributes."""
    ds = synthetic_multibody()
    fig = plot_derailment_quotient(ds)
    assert len(fig.axes) == 4
    for ax, ws in zip(fig.axes, range(1, 5)):
        for side in ("left", "right"):
            np.testing.assert_allclose(line(ax, f"{side} wheel").get_ydata(),
                                       ds.derailment_quotient.sel(wheelset=ws, side=side).values)
        levels = level_lines(ax)
        assert [-0.8, 0.8] == [v for v in levels if abs(abs(v) - 0.8) < 1e-12]
        nadal = [line for line in ax.get_lines() if line.get_label().lstrip("_").startswith("Nadal")]
        assert len(nadal) == 2  # both wheels' limits coincide: one ± pair, in black
        np.testing.assert_allclose(nadal[0].get_ydata(), NADAL_70, atol=1e-5)
        np.testing.assert_allclose(nadal[1].get_ydata(), -NADAL_70, atol=1e-5)
        assert "β = 70°" in nadal[0].get_label() and "μ = 0.3" in nadal[0].get_label()
    assert "not drawn" not in fig._suptitle.get_text()


def test_nadal_limit_from_the_attributes_and_the_arguments(synthetic_multibody):
    ds = synthetic_multibody(flange_angle=math.radians(60.0))
    limit, beta, mu, note = nadal_limit_of_run(ds)
    np.testing.assert_allclose(limit.values, NADAL_60, atol=1e-5)
    assert note == ""
    limit, *_ = nadal_limit_of_run(ds, flange_angle=math.radians(70.0), friction=0.3)
    np.testing.assert_allclose(limit.values, NADAL_70, atol=1e-5)
    with pytest.raises(FigureError, match=r"flange_angle = 2\.0 rad: must lie in \(0, π/2\)"):
        nadal_limit_of_run(ds, flange_angle=2.0)


def test_nadal_limit_follows_a_friction_variable(synthetic_multibody):
    """μ(t) from a friction_coefficient variable: the limit changes with it (μ = 0 gives tan β)."""
    ds = synthetic_multibody(friction_coefficient=None)
    mu = np.where(ds.time.values < 2.0, 0.0, 0.3)[:, None, None] * np.ones((1, 4, 2))
    ds["friction_coefficient"] = (("time", "wheelset", "side"), mu, {"units": "1", "long_name": "friction"})
    limit, *_ = nadal_limit_of_run(ds)
    early = ds.time.values < 2.0
    np.testing.assert_allclose(limit.values[early], math.tan(FLANGE_ANGLE), rtol=1e-12)
    np.testing.assert_allclose(limit.values[~early], NADAL_70, atol=1e-5)


def test_nadal_limit_not_drawn_without_friction_or_flange_contact(synthetic_multibody):
    ds = synthetic_multibody(friction_coefficient=None)
    fig = plot_derailment_quotient(ds)
    assert not any("Nadal" in line.get_label() for line in fig.axes[0].get_lines())
    assert "Nadal limit not drawn where: no friction coefficient" in fig._suptitle.get_text()
    assert level_lines(fig.axes[0]) == [-0.8, 0.0, 0.8]  # the limit and the zero line remain
    tread_only = synthetic_multibody()
    tread_only["contact_angle"].loc[{"contact_point": 1}] = np.nan
    tread_only["contact_force_normal"].loc[{"contact_point": 1}] = np.nan
    title = plot_derailment_quotient(tread_only)._suptitle.get_text()
    assert "no wheel ran on its flange" in title


def test_a_lifted_wheel_leaves_a_gap_and_a_red_band(synthetic_multibody):
    """Q ≤ 0 makes Y/Q infinite: no point drawn there, the panel shaded."""
    ds = synthetic_multibody()
    lifted = (ds.time.values > 1.0) & (ds.time.values < 1.1)
    ds["derailment_quotient"].loc[{"wheelset": 2, "side": "left"}] = np.where(
        lifted, np.inf, ds.derailment_quotient.sel(wheelset=2, side="left").values)
    fig = plot_derailment_quotient(ds)
    drawn = line(fig.axes[1], "left wheel").get_ydata()
    assert np.isnan(drawn[lifted]).all() and np.isfinite(drawn[~lifted]).all()
    bands = [c for c in fig.axes[1].collections if isinstance(c, PolyCollection)]
    assert [b.get_label() for b in bands] == ["Y/Q not finite (Q ≤ 0)"]
    assert not [c for c in fig.axes[0].collections if isinstance(c, PolyCollection)]


# --- 4. contact positions ----------------------------------------------------------------------


def test_contact_position_splits_tread_and_flange_and_leaves_gaps(synthetic_multibody):
    """Left wheel of wheelset 1: the tread point at −0.8 y always, the flange point at −32 mm
    only while y1 > 6 mm, a gap (NaN, not a joining segment) elsewhere."""
    ds = synthetic_multibody()
    fig = plot_contact_position(ds)
    left, right = fig.axes
    time = ds.time.values
    y = hunting_displacement(time)[:, 0]
    tread = line(left, "point 0 (tread)")
    np.testing.assert_allclose(tread.get_ydata(), -0.8 * y * 1e3, atol=1e-12)
    flange = line(left, "point 1 (second point, usually the flange)")
    drawn = np.asarray(flange.get_ydata(), dtype=float)
    np.testing.assert_array_equal(flange.get_xdata(), time)  # every sample kept: NaN breaks the line
    in_flange = y > FLANGE_CLEARANCE
    assert np.isnan(drawn[~in_flange]).all()
    np.testing.assert_allclose(drawn[in_flange], FLANGE_POSITION * 1e3)
    assert 0 < in_flange.sum() < 0.3 * time.size  # on the peaks only
    # the right wheel's flange point is there while y1 < −6 mm
    right_flange = np.asarray(line(right, "point 1 (second point, usually the flange)").get_ydata(), dtype=float)
    np.testing.assert_array_equal(np.isfinite(right_flange), y < -FLANGE_CLEARANCE)
    assert tread.get_color() != flange.get_color()
    assert level_lines(left) == [-25.0]  # the flange root
    every = plot_contact_position(synthetic_multibody(flange_root_position=None), all_wheelsets=True)
    assert [ax.get_ylabel().split(":")[0] for ax in every.axes] == [
        f"wheelset {w} {s}" for w in range(1, 5) for s in ("left", "right")]
    assert level_lines(every.axes[0]) == []  # no flange root given, none drawn


def test_contact_markers_are_coloured_by_point_and_sized_by_normal_force(synthetic_multibody):
    ds = synthetic_multibody()
    left = plot_contact_position(ds).axes[0]
    markers = [c for c in left.collections if isinstance(c, PathCollection) and len(c.get_offsets())]
    tread, flange = markers
    np.testing.assert_allclose(flange.get_facecolor()[0][:3], to_rgba(POINT_COLOUR[1])[:3])
    np.testing.assert_allclose(tread.get_facecolor()[0][:3], to_rgba(POINT_COLOUR[0])[:3])
    times = flange.get_offsets()[:, 0]
    y = hunting_displacement(times)[:, 0]
    assert (y > FLANGE_CLEARANCE).all()  # flange markers only where the flange touches
    force = FLANGE_STIFFNESS * (y - FLANGE_CLEARANCE)
    sizes = flange.get_sizes()
    assert np.all(np.diff(sizes[np.argsort(force)]) >= -1e-9)  # larger force, larger marker
    assert sizes[np.argmax(force)] > 2 * sizes[np.argmin(force)]


# --- 5. contact ellipses -----------------------------------------------------------------------


def test_contact_ellipses_semi_axes_and_the_ellipses_at_the_largest_wheel_load(synthetic_multibody):
    """The largest wheel load of wheelset 1 is at the flange peak, t = 0.125 s (y1 = A): left wheel
    N0 = 98.1 − 0.3 × 60 = 80.1 kN at −6.4 mm and N1 = 60 kN at −32 mm with a = 9 mm, b = 1.5 mm
    (the synthetic a, b of the flange point at 60 kN); the right wheel's tread only."""
    ds = synthetic_multibody()
    fig = plot_contact_ellipses(ds)
    a_axes, b_axes, left, right = fig.axes
    assert "t = 0.125 s (largest wheel load)" in fig._suptitle.get_text()
    label = "left, point 1 (second point, usually the flange)"
    drawn = np.asarray(line(a_axes, label).get_ydata(), dtype=float)
    expected = ds.contact_semi_axis_a.sel(wheelset=1, side="left", contact_point=1).values * 1e3
    np.testing.assert_array_equal(np.isnan(drawn), np.isnan(expected))
    np.testing.assert_allclose(drawn[np.isfinite(drawn)], expected[np.isfinite(expected)])
    np.testing.assert_allclose(line(b_axes, "right, point 0 (tread)").get_ydata(),
                               ds.contact_semi_axis_b.sel(wheelset=1, side="right", contact_point=0) * 1e3)
    ellipses = sorted((p for p in left.patches if isinstance(p, Ellipse)), key=lambda p: p.center[0])
    assert len(ellipses) == 2
    flange, tread = ellipses
    assert flange.center == pytest.approx((FLANGE_POSITION * 1e3, 0.0))
    assert (flange.width, flange.height) == pytest.approx((2 * 1.5, 2 * 9.0))
    tread_scale = np.cbrt((STATIC_WHEEL_LOAD - 0.3 * 60e3) / STATIC_WHEEL_LOAD)
    assert tread.center == pytest.approx((-0.8 * HUNTING_AMPLITUDE * 1e3, 0.0))
    assert (tread.width, tread.height) == pytest.approx((8.0 * tread_scale, 12.0 * tread_scale))
    assert len([p for p in right.patches if isinstance(p, Ellipse)]) == 1
    # one scale on both wheels' panels
    assert np.diff(left.get_xlim()) == pytest.approx(np.diff(right.get_xlim()))


def test_contact_ellipses_at_a_chosen_instant(synthetic_multibody):
    ds = synthetic_multibody()
    fig = plot_contact_ellipses(ds, time=1.0)
    assert "t = 1.000 s (chosen)" in fig._suptitle.get_text()
    with pytest.raises(FigureError, match=r"time = 9\.0 s: must lie within the run, 0 to 4 s"):
        plot_contact_ellipses(ds, time=9.0)


# --- 6. body motion, 7. suspension ----------------------------------------------------------------


def test_body_motion_in_mm_and_mrad(synthetic_multibody):
    """Carbody lateral 2 mm sin(1.6π t); bogie 1 yaw (y1 − y2)/3.2 m."""
    ds = synthetic_multibody()
    lateral, roll, yaw = plot_body_motion(ds).axes
    time = ds.time.values
    np.testing.assert_allclose(line(lateral, "carbody").get_ydata(), 2.0 * np.sin(2 * np.pi * 0.8 * time), atol=1e-12)
    y = hunting_displacement(time)
    np.testing.assert_allclose(line(yaw, "bogie_1").get_ydata(), (y[:, 0] - y[:, 1]) / 3.2 * 1e3, atol=1e-12)
    np.testing.assert_allclose(line(roll, "carbody").get_ydata(),
                               ds.body_rotation.sel(body="carbody", axis="x") * 1e3)
    assert [line.get_label() for line in lateral.get_lines()] == ["carbody", "bogie_1", "bogie_2"]
    with pytest.raises(FigureError, match=r"bodies = \['bogie_3'\]: not in the results; allowed: carbody"):
        plot_body_motion(ds, bodies=["bogie_3"])


def test_suspension_forces_of_a_group_in_kn(synthetic_multibody):
    """Left and right primary elements carry identical forces in the synthetic run: one line per
    pair, labelled with both names."""
    ds = synthetic_multibody()
    x, y, z = plot_suspension(ds, "primary").axes
    labels = [line.get_label() for line in y.get_lines()]
    assert labels == [f"primary_{k}_left, primary_{k}_right (identical)" for k in range(1, 5)]
    np.testing.assert_allclose(y.get_lines()[0].get_ydata(),
                               ds.element_force.sel(element="primary_1_left", axis="y") / 1e3)
    z_curves = z.get_lines()
    assert len(z_curves) == 1 and "primary_4_right (identical)" in z_curves[0].get_label().replace("\n", " ")
    other = plot_suspension(ds, "other").axes[0]
    assert [line.get_label() for line in other.get_lines()] == ["traction_rod_1, traction_rod_2 (identical)"]
    deflection = plot_suspension(ds, "secondary", deflection=True).axes[2]
    np.testing.assert_allclose(deflection.get_lines()[0].get_ydata(), -120.0)
    with pytest.raises(FigureError, match=r"group = 'tertiary': no element name contains it; elements: primary_1_left"):
        plot_suspension(ds, "tertiary")


# --- 8. registration -----------------------------------------------------------------------------


def test_is_multibody_reads_the_model_attribute(synthetic_multibody, synthetic):
    assert is_multibody(synthetic_multibody())
    assert is_multibody(synthetic_multibody(model="multibody, rigid drive train, Polach creep law"))
    assert not is_multibody(synthetic_multibody(model="longitudinal"))
    assert not is_multibody(synthetic())


def test_figures_for_multibody_results(synthetic_multibody, tmp_path):
    """The longitudinal figures whose variables the results have (program, speed, currents, motor
    torque; the contact ones need (wheelset, side) variables without contact points), then the
    multibody ones; each names the run and keeps its legends beside the axes."""
    ds = synthetic_multibody()
    ds.encoding["source"] = str(tmp_path / "hunting.nc")
    figures = figures_for(ds)
    assert list(figures) == MULTIBODY_FIGURES
    for name, function in figures.items():
        fig = function(ds)
        assert "Synthetic hunting run (hunting.nc)" in fig._suptitle.get_text(), name
        fig.canvas.draw()
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is not None and name != "contact_ellipses":  # the ellipses' legends sit below
                assert legend.get_window_extent().x0 >= ax.get_window_extent().x1, name
    fewer = ds.drop_vars(["armature_current", "element_force", "body_rotation"])
    assert list(figures_for(fewer)) == [n for n in MULTIBODY_FIGURES if n not in
                                        ("currents", "body_motion") and not n.startswith("suspension")]
    assert missing_for_plots(ds) == []
    assert missing_for_plots(ds.drop_vars("track_shift_force")) == ["track_shift_force"]


def test_figures_of_longitudinal_results_do_not_change(synthetic):
    ds = synthetic()
    assert list(figures_for(ds)) == [*FIGURES, "pair_torques"]
    assert missing_for_plots(ds) == []


def test_incomplete_multibody_run_says_so_on_every_figure(synthetic_multibody):
    """The red note in the title and a red dashed line where the run stopped, at its last time
    (and its last distance on the distance panel)."""
    ds = synthetic_multibody(complete=False)
    for name, function in figures_for(ds).items():
        fig = function(ds)
        title = fig._suptitle
        assert title.get_text().startswith("INCOMPLETE RUN (ends at t = 4.000 s)"), name
        assert title.get_color() == INCOMPLETE_COLOUR
        timed = [ax for ax in fig.axes if ax.get_xlabel() == "time [s]"]
        for ax in fig.axes:
            if ax.get_xlabel() == "distance travelled [m]":
                end = 120.0
            elif any(ax.get_shared_x_axes().joined(ax, other) for other in timed):
                end = 4.0
            else:
                continue  # the ellipses at one instant
            stops = [line for line in ax.get_lines() if line.get_label() == "_run stopped"]
            assert stops and stops[0].get_xdata()[0] == pytest.approx(end), (name, ax.get_ylabel())
