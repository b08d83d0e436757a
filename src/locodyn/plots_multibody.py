"""Figures of multibody (3-D) results, each a function taking a Dataset and returning a Figure.

The reference paper's Fig. 11 (lateral displacement of the first wheelset) and Fig. 13 (lateral
force at the first wheelset's wheels), and the usual running-gear figures: derailment quotient
with its limits, where on the wheel profile the contact points run (tread or flange), the contact
ellipses, the motion of carbody and bogies, and the forces of a group of suspension elements.

The results are those of DESIGN §6 for the multibody model: ``body``, ``element``, ``axis`` and
``contact_point`` coordinates (0 = tread, 1 = a second point, usually the flange); a contact
variable is NaN where its point is not in contact, and the figures leave a gap there rather than
joining the points either side. Axis labels take the variable's ``long_name``, so the sign
convention it states (Y positive to the left, …) is the one on the figure. Titles name the run,
legends sit beside the axes, and an incomplete run says so in red, as in :mod:`locodyn.plots`.

Optional global attributes the figures use when the results have them: ``flange_clearance`` [m]
(lateral play of a centred wheelset before flange contact), ``flange_root_position`` [m] (where
the flange begins on the wheel profile's lateral coordinate), ``flange_angle`` [rad] and
``friction_coefficient`` [1] (the Nadal limit).
"""

from __future__ import annotations

import math
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.patches import Ellipse  # noqa: E402

from .analysis.limits import nadal_limit  # noqa: E402
from .results import is_multibody  # noqa: E402
from .analysis.safety import SETTINGS as SAFETY_SETTINGS  # noqa: E402
from .analysis.safety import flange_contact_angle  # noqa: E402
from .plots import (  # noqa: E402
    COINCIDENCE, INCOMPLETE_COLOUR, WIDTH, coinciding_groups, incomplete_note, outside_legend, title_figure,
)

__all__ = [
    "DERAILMENT_QUOTIENT_LIMIT", "FAR_DISTANCE", "FigureError", "is_multibody", "multibody_figures",
    "nadal_limit_of_run", "plot_body_motion", "plot_contact_ellipses", "plot_contact_position",
    "plot_derailment_quotient", "plot_lateral_forces", "plot_suspension",
    "plot_wheelset_lateral_displacement", "suspension_groups",
]

DERAILMENT_QUOTIENT_LIMIT = float(SAFETY_SETTINGS["derailment_quotient_limit"])
"""EN 14363 / UIC 518 limit on the derailment quotient (Y/Q)_2m [1] (0.8, reference/vehicle.md §4)."""

FAR_DISTANCE = 20.0
"""[m] A run that covers more than this (the EU07 is 15.9 m over buffers, reference/eu07.md) is
also drawn against distance: where a track feature acts then depends on the chainage."""

# display unit of each SI unit the figures show: (factor, unit)
DISPLAY = {"m": (1e3, "mm"), "rad": (1e3, "mrad"), "N": (1e-3, "kN"), "1": (1.0, "1")}
SIDE_STYLE = {"left": "-", "right": "--"}
SIDE_COLOUR = {"left": "C0", "right": "C1"}
POINT_COLOUR = {0: "tab:blue", 1: "tab:red"}
POINT_NAME = {0: "point 0 (tread)", 1: "point 1 (second point, usually the flange)"}
SUSPENSION_GROUPS = ("primary", "secondary")
LABEL_WIDTH = 34  # characters of a y-axis label per line
MARKERS = 120  # at most this many markers per contact point and wheel: the lines carry every sample


class FigureError(ValueError):
    """Results a figure cannot draw: the message names the variable, attribute or argument, its
    value and what is allowed."""


# --- what every figure here shares -------------------------------------------------------------


def _require(ds, figure, names):
    missing = [name for name in names if name not in ds.variables]
    if missing:
        raise FigureError(f"{figure} needs the result variable(s) {', '.join(missing)}, which the "
                          "results do not have")


def _shown(ds, name, units):
    """The variable in its display unit (DISPLAY), after checking its units attribute is units."""
    da = ds[name]
    found = da.attrs.get("units")
    if found != units:
        raise FigureError(f"{name}: units = {found!r}; the figures expect {units!r}")
    factor, _ = DISPLAY[units]
    return da * factor


def _label(ds, name, unit, prefix=""):
    """The variable's long_name (its sign convention with it), wrapped, and [unit]."""
    text = prefix + str(ds[name].attrs.get("long_name", name))
    return "\n".join(textwrap.wrap(f"{text} [{unit}]", LABEL_WIDTH))


def _check_wheelset(ds, wheelset):
    allowed = [int(w) for w in ds["wheelset"].values]
    if wheelset not in allowed:
        raise FigureError(f"wheelset = {wheelset!r}: not in the results; allowed: "
                          f"{', '.join(map(str, allowed))}")


def _contact_points(ds):
    return [int(p) for p in ds["contact_point"].values] if "contact_point" in ds.coords else [0]


def _point(da, cp):
    return da.sel(contact_point=cp) if "contact_point" in da.dims else da


def _moves_far(ds):
    if "distance" not in ds.variables or not ds.sizes.get("time"):
        return False
    distance = ds["distance"].values
    return bool(np.nanmax(distance) - np.nanmin(distance) > FAR_DISTANCE)


def _finish(fig, axes, ds, against=None):
    """Grid and outside legend on each axes; x label per axes ("time" or "distance", default
    time); where an incomplete run stopped, a red dashed line on each axes."""
    against = against or ["time"] * len(axes)
    stopped = bool(incomplete_note(ds))
    labels = {"time": "time [s]", "distance": "distance travelled [m]"}
    for k, (ax, x) in enumerate(zip(axes, against)):
        ax.grid(True, alpha=0.3)
        outside_legend(ax)
        # rows on one x axis share it: its label goes under the last of them only
        if x in labels and (k == len(axes) - 1 or against[k + 1] != x):
            ax.set_xlabel(labels[x])
        if stopped and x in ("time", "distance") and ds.sizes.get("time"):
            ax.axvline(float(ds[x].values[-1]), color=INCOMPLETE_COLOUR, linestyle="--", linewidth=1.2,
                       label="_run stopped")
    return fig


def _figure(ds, rows, what, height=2.6, sharex=True, ratios=None):
    fig, axes = plt.subplots(rows, 1, figsize=(WIDTH, height * rows + 1.0), sharex=sharex, squeeze=False,
                             layout="constrained", gridspec_kw={"height_ratios": ratios} if ratios else None)
    title_figure(fig, ds, what)
    return fig, list(axes[:, 0])


def _symmetric_lines(ax, value, label, **style):
    """Horizontal lines at +value and −value, one legend entry."""
    ax.axhline(value, label=label, **style)
    ax.axhline(-value, label="_" + label, **style)


# --- 1. lateral displacement of the wheelsets (paper Fig. 11) -------------------------------------


def plot_wheelset_lateral_displacement(ds: xr.Dataset, wheelset: int = 1, all_wheelsets: bool = True,
                                       against_distance: bool | None = None):
    """Lateral displacement of a wheelset relative to the track [mm] (paper Fig. 11: the first
    wheelset's centre of mass against time).

    wheelset: the one drawn thick (default 1, the leading one); all_wheelsets: the others thin
    beside it. against_distance: a second panel against the distance travelled [m]; default when
    the run covers more than :data:`FAR_DISTANCE`. With ``attrs["flange_clearance"]`` [m], the
    clearance ± as dashed lines: beyond it the flange is in contact.
    """
    _require(ds, "plot_wheelset_lateral_displacement", ["wheelset_lateral_displacement"])
    _check_wheelset(ds, wheelset)
    shown = _shown(ds, "wheelset_lateral_displacement", "m")
    far = _moves_far(ds) if against_distance is None else bool(against_distance)
    if far:
        _require(ds, "plot_wheelset_lateral_displacement against distance", ["distance"])
    wheelsets = [int(w) for w in ds["wheelset"].values] if all_wheelsets else [wheelset]
    what = (f"Lateral displacement of wheelset {wheelset}" + (" (thick) and the others" if len(wheelsets) > 1 else "")
            + ", relative to the track")
    against = ["time", "distance"] if far else ["time"]
    fig, axes = _figure(ds, len(against), what, height=3.2, sharex=False)
    clearance = ds.attrs.get("flange_clearance")
    for ax, x in zip(axes, against):
        for i, ws in enumerate(wheelsets):
            first = ws == wheelset
            ax.plot(ds[x].values, shown.sel(wheelset=ws).values, color=f"C{i}",
                    linewidth=1.8 if first else 0.8, zorder=3 if first else 2, label=f"wheelset {ws}")
        if clearance is not None:
            _symmetric_lines(ax, float(clearance) * 1e3, f"flange clearance ±{float(clearance) * 1e3:.1f} mm",
                             color="k", linestyle="--", linewidth=1.0)
        ax.set_ylabel(_label(ds, "wheelset_lateral_displacement", "mm"))
    return _finish(fig, axes, ds, against)


# --- 2. lateral forces of a wheelset (paper Fig. 13) -----------------------------------------------


def plot_lateral_forces(ds: xr.Dataset, wheelset: int = 1):
    """Lateral wheel forces Y of a wheelset's left and right wheels and its track-shift force ΣY
    [kN] against time (paper Fig. 13: the lateral force at the first wheelset's left wheel), in
    the track frame with the sign convention of the variables' long names."""
    _require(ds, "plot_lateral_forces", ["wheel_lateral_force", "track_shift_force"])
    _check_wheelset(ds, wheelset)
    lateral = _shown(ds, "wheel_lateral_force", "N").sel(wheelset=wheelset)
    shift = _shown(ds, "track_shift_force", "N").sel(wheelset=wheelset)
    fig, axes = _figure(ds, 2, f"Lateral forces of wheelset {wheelset}: wheel forces Y and the track-shift "
                        "force ΣY", height=3.0)
    for side in ds["side"].values:
        axes[0].plot(ds.time, lateral.sel(side=side), color=SIDE_COLOUR[str(side)],
                     linestyle=SIDE_STYLE[str(side)], label=f"{side} wheel")
    axes[0].set_ylabel(_label(ds, "wheel_lateral_force", "kN"))
    axes[1].plot(ds.time, shift, color="k", label=f"ΣY, wheelset {wheelset}")
    axes[1].set_ylabel(_label(ds, "track_shift_force", "kN"))
    for ax in axes:
        ax.axhline(0.0, color="0.6", linewidth=0.6)
    return _finish(fig, axes, ds)


# --- 3. derailment quotient with the 0.8 and Nadal limits ------------------------------------------


def nadal_limit_of_run(ds: xr.Dataset, flange_angle: float | None = None, friction: float | None = None):
    """Nadal's limit (tan β − μ)/(1 + μ tan β) for each wheel of a run [1] and where β and μ came
    from (reference/vehicle.md §4; :func:`locodyn.analysis.limits.nadal_limit`).

    β [rad]: the argument, else ``attrs["flange_angle"]``, else per wheel from the results'
    ``contact_angle`` by the rule of :mod:`locodyn.analysis.safety` (the steepest loaded contact
    angle above 45° over the run; a wheel that never touched its flange has none). μ [1]: the
    argument, else ``attrs["friction_coefficient"]``, else the variable ``friction_coefficient``
    (the larger of a wheel's contact points where it has them, the lower, safer limit).

    Returns (limit, beta, mu, note): limit (time, wheelset, side) NaN where β or μ is unknown; β
    (wheelset, side) [rad]; μ (time, wheelset, side) [1]; note says what is missing ('' if none).
    """
    wheels = ds["wheel_lateral_force"] if "wheel_lateral_force" in ds else ds["derailment_quotient"]
    template = xr.zeros_like(wheels.transpose("time", "wheelset", "side"), dtype=float)
    beta, beta_note = _flange_angle(ds, flange_angle, template.isel(time=0, drop=True))
    mu, mu_note = _friction(ds, friction, template)
    angles = np.broadcast_to(beta.transpose("wheelset", "side").values[None], template.shape)
    friction_values = mu.transpose(*template.dims).values
    known = np.isfinite(angles) & np.isfinite(friction_values)
    values = np.full(template.shape, np.nan)
    if known.any():
        values[known] = nadal_limit(angles[known], friction_values[known])
    limit = template.copy(data=values)
    limit.attrs = {"units": "1", "long_name": "Nadal flange-climb limit (tan b - mu)/(1 + mu tan b)"}
    notes = [n for n in (beta_note, mu_note) if n]
    if not notes and not known.any():
        notes.append("no wheel has both a flange angle and a friction coefficient")
    return limit, beta, mu, "; ".join(notes)


def _flange_angle(ds, given, template):
    source = given if given is not None else ds.attrs.get("flange_angle")
    if source is not None:
        value = float(source)
        if not 0.0 < value < math.pi / 2:
            key = "flange_angle" if given is not None else "attrs['flange_angle']"
            raise FigureError(f"{key} = {value!r} rad: must lie in (0, π/2)")
        return xr.full_like(template, value), ""
    if "contact_angle" not in ds.variables:
        return xr.full_like(template, np.nan), "no flange angle (no flange_angle attribute, no contact_angle variable)"
    dims = ("wheelset", "side", "time", "contact_point")
    angle = ds["contact_angle"]
    if "contact_point" not in angle.dims:
        angle = angle.expand_dims("contact_point", axis=-1)
    normal = None
    if "contact_force_normal" in ds.variables and "contact_point" in ds["contact_force_normal"].dims:
        normal = np.nan_to_num(ds["contact_force_normal"].transpose(*dims).values, nan=0.0)
    beta, touched = flange_contact_angle(angle.transpose(*dims).values, normal,
                                         SAFETY_SETTINGS["flange_contact_threshold"])
    result = template.copy(data=beta)
    return result, "" if touched.any() else "no wheel ran on its flange (contact angle never above 45°)"


def _friction(ds, given, template):
    source = given if given is not None else ds.attrs.get("friction_coefficient")
    if source is not None:
        value = float(source)
        if not value >= 0.0:
            key = "friction" if given is not None else "attrs['friction_coefficient']"
            raise FigureError(f"{key} = {value!r}: must be ≥ 0")
        return xr.full_like(template, value), ""
    if "friction_coefficient" not in ds.variables:
        return xr.full_like(template, np.nan), "no friction coefficient (no friction_coefficient attribute or variable)"
    mu = ds["friction_coefficient"]
    if "contact_point" in mu.dims:
        mu = mu.max("contact_point", skipna=True)
    return mu.broadcast_like(template).transpose(*template.dims).where(lambda m: m >= 0.0), ""


def _value_text(values, unit="", scale=1.0, digits=3):
    finite = np.asarray(values, dtype=float)
    finite = finite[np.isfinite(finite)]
    if not finite.size:
        return "unknown"
    low, high = finite.min() * scale, finite.max() * scale
    if math.isclose(low, high, rel_tol=1e-9, abs_tol=1e-12):
        return f"{low:.{digits}g}{unit}"
    return f"{low:.{digits}g}–{high:.{digits}g}{unit}"


def plot_derailment_quotient(ds: xr.Dataset, flange_angle: float | None = None, friction: float | None = None):
    """Derailment quotient Y/Q of every wheel [1] against time, one panel per wheelset, with the
    EN 14363 / UIC 518 limit 0.8 and Nadal's limit (:func:`nadal_limit_of_run`) as ± lines (the
    sign of Y/Q follows the convention of Y; flange climbing is judged on its magnitude).

    The limits apply to (Y/Q)_2m, the 2 m sliding mean of the 20 Hz low-passed quotient
    (reference/ride.md §3); the curves are the unfiltered quotient, so a short peak above a limit
    is a reason to evaluate (:func:`locodyn.analysis.safety_evaluation`), not yet an exceedance.
    Where Y/Q is not finite (the wheel off the rail, Q ≤ 0) the panel is shaded red.
    """
    _require(ds, "plot_derailment_quotient", ["derailment_quotient"])
    quotient = _shown(ds, "derailment_quotient", "1")
    limit, beta, mu, note = nadal_limit_of_run(ds, flange_angle, friction)
    what = "Derailment quotient Y/Q per wheel, with the limits on (Y/Q)_2m"
    if note:
        what += "\n" + "\n".join(textwrap.wrap(f"Nadal limit not drawn where: {note}", 110))
    wheelsets = [int(w) for w in ds["wheelset"].values]
    fig, axes = _figure(ds, len(wheelsets), what, height=2.0)
    time = ds["time"].values
    for ax, ws in zip(axes, wheelsets):
        lifted = np.zeros(time.size, dtype=bool)
        for side in ds["side"].values:
            values = quotient.sel(wheelset=ws, side=side).values.astype(float)
            lifted |= np.isinf(values)
            ax.plot(time, np.where(np.isfinite(values), values, np.nan), color=SIDE_COLOUR[str(side)],
                    linestyle=SIDE_STYLE[str(side)], label=f"{side} wheel")
        _symmetric_lines(ax, DERAILMENT_QUOTIENT_LIMIT, f"EN 14363 / UIC 518 limit ±{DERAILMENT_QUOTIENT_LIMIT:g}",
                         color="k", linestyle="--", linewidth=1.1)
        _nadal_lines(ax, time, limit.sel(wheelset=ws), beta.sel(wheelset=ws), mu.sel(wheelset=ws))
        if lifted.any():
            ax.fill_between(time, 0.0, 1.0, where=lifted, transform=ax.get_xaxis_transform(),
                            color=INCOMPLETE_COLOUR, alpha=0.15, linewidth=0, label="Y/Q not finite (Q ≤ 0)")
        ax.axhline(0.0, color="0.6", linewidth=0.6)
        # room beyond the limit lines, which would otherwise sit on the axes' edges
        bound = max([1.12 * DERAILMENT_QUOTIENT_LIMIT] + [abs(float(v)) for v in ax.get_ylim()])
        ax.set_ylim(-bound, bound)
        ax.set_ylabel(f"wheelset {ws}\nY/Q [1]")
    return _finish(fig, axes, ds)


def _nadal_lines(ax, time, limit, beta, mu):
    """± Nadal limit of one wheelset: once in black where both wheels' limits coincide, else one
    line pair per wheel in its side's colour."""
    sides = [str(s) for s in limit["side"].values]
    curves = {s: limit.sel(side=s).values for s in sides}
    if not any(np.isfinite(c).any() for c in curves.values()):
        return
    left, right = curves[sides[0]], curves[sides[-1]]
    peak = float(np.nanmax(np.abs(limit.values)))
    same = np.array_equal(np.isnan(left), np.isnan(right)) and (
        not np.isfinite(left).any() or float(np.nanmax(np.abs(left - right))) <= COINCIDENCE * peak)
    groups = [(sides, "k")] if same else [([s], SIDE_COLOUR[s]) for s in sides]
    for members, colour in groups:
        curve = curves[members[0]]
        if not np.isfinite(curve).any():
            continue
        angle = _value_text(beta.sel(side=members).values, "°", 180.0 / math.pi)
        friction = _value_text(mu.sel(side=members).values, digits=2)
        whose = "" if same else f", {members[0]} wheel"
        label = f"Nadal limit ±{_value_text(curve)}{whose}\n(β = {angle}, μ = {friction})"
        ax.plot(time, curve, color=colour, linestyle="-.", linewidth=1.1, label=label)
        ax.plot(time, -curve, color=colour, linestyle="-.", linewidth=1.1, label="_" + label)


# --- 4. where the contact points run on the wheel profile --------------------------------------------


def _marker_size(force, largest):
    """Marker area [pt²] ∝ the normal force: 4 pt² at zero, 60 pt² at the largest."""
    return 4.0 + 56.0 * np.clip(np.nan_to_num(force, nan=0.0) / largest, 0.0, 1.0)


def _thinned(present):
    """Indices of at most MARKERS of the present samples, evenly among them, so that every
    contact episode longer than 1/MARKERS of the contact time keeps a marker."""
    index = np.flatnonzero(present)
    return index[::max(1, int(math.ceil(index.size / MARKERS)))]


def plot_contact_position(ds: xr.Dataset, wheelset: int = 1, all_wheelsets: bool = False):
    """Lateral position of the contact points on the wheel profile [mm] over time, one panel per
    wheel (wheelset 1 by default, every wheelset with all_wheelsets): colour by contact point
    (0 tread, 1 the second point, usually the flange), marker size by its normal force. A point
    out of contact leaves a gap. With ``attrs["flange_root_position"]`` [m] a line where the flange
    begins and the flange side shaded (the profile coordinate's datum is the nominal running
    circle, flange negative).
    """
    _require(ds, "plot_contact_position", ["contact_position_wheel", "contact_force_normal"])
    _check_wheelset(ds, wheelset)
    position = _shown(ds, "contact_position_wheel", "m")
    normal = ds["contact_force_normal"]
    wheelsets = [int(w) for w in ds["wheelset"].values] if all_wheelsets else [wheelset]
    sides = [str(s) for s in ds["side"].values]
    wheels = [(ws, side) for ws in wheelsets for side in sides]
    largest = float(np.nanmax(normal.sel(wheelset=wheelsets).values)) if normal.size else 0.0
    largest = largest if np.isfinite(largest) and largest > 0 else 1.0
    fig, axes = _figure(ds, len(wheels), "Contact points on the wheel profile: position by contact point, "
                        "marker area ∝ normal force", height=2.3)
    root = ds.attrs.get("flange_root_position")
    time = ds["time"].values
    for ax, (ws, side) in zip(axes, wheels):
        for cp in _contact_points(ds):
            y = _point(position.sel(wheelset=ws, side=side), cp).values
            force = _point(normal.sel(wheelset=ws, side=side), cp).values
            present = np.isfinite(y) & (np.nan_to_num(force, nan=0.0) > 0.0)
            shown = np.where(present, y, np.nan)
            colour = POINT_COLOUR.get(cp, f"C{cp + 2}")
            ax.plot(time, shown, color=colour, linewidth=0.8, label=POINT_NAME.get(cp, f"point {cp}"))
            keep = _thinned(present)
            ax.scatter(time[keep], y[keep], s=_marker_size(force[keep], largest), color=colour, alpha=0.55,
                       linewidths=0, label="_markers", zorder=3)
        if root is not None:
            _flange_band(ax, float(root) * 1e3)
        for kn in (0.5, 1.0):
            ax.scatter([], [], s=_marker_size(kn * largest, largest), color="0.5",
                       label=f"normal force {kn * largest / 1e3:.0f} kN")
        ax.set_ylabel(_label(ds, "contact_position_wheel", "mm", prefix=f"wheelset {ws} {side}: "))
    return _finish(fig, axes, ds)


def _flange_band(ax, root):
    """The flange side of the profile coordinate (below root [mm]) shaded, root dashed."""
    ax.autoscale_view()
    low, high = ax.get_ylim()
    low = min(low, root - 0.1 * max(high - low, 1.0))
    ax.axhspan(low, root, color="0.85", alpha=0.6, linewidth=0, label="flange (beyond its root)")
    ax.axhline(root, color="k", linestyle="--", linewidth=1.0, label=f"flange root {root:.1f} mm".replace("-", "−"))
    ax.set_ylim(low, max(high, root + 1.0))


# --- 5. contact ellipses -----------------------------------------------------------------------------


def plot_contact_ellipses(ds: xr.Dataset, wheelset: int = 1, time: float | None = None):
    """Semi-axes a (rolling direction) and b (lateral) of the contact ellipses [mm] of a
    wheelset's contact points over time, and the ellipses themselves at one instant, each
    centred at its point's lateral position on the wheel profile (one panel per wheel).

    time [s]: the instant (the nearest sample); default the largest normal load of one of the
    wheelset's wheels, the sum over its contact points (with two-point contact, an instant when
    the flange carries load)."""
    names = ["contact_semi_axis_a", "contact_semi_axis_b", "contact_force_normal", "contact_position_wheel"]
    _require(ds, "plot_contact_ellipses", names)
    _check_wheelset(ds, wheelset)
    a = _shown(ds, "contact_semi_axis_a", "m").sel(wheelset=wheelset)
    b = _shown(ds, "contact_semi_axis_b", "m").sel(wheelset=wheelset)
    position = _shown(ds, "contact_position_wheel", "m").sel(wheelset=wheelset)
    normal = ds["contact_force_normal"].sel(wheelset=wheelset)
    sides = [str(s) for s in ds["side"].values]
    points = _contact_points(ds)
    times = ds["time"].values
    if time is None:
        load = normal.sum("contact_point", skipna=True) if "contact_point" in normal.dims else normal
        at = int(np.argmax(load.transpose("time", "side").values.max(axis=1)))
        why = "largest wheel load"
    else:
        if not (np.isfinite(time) and times[0] <= time <= times[-1]):
            raise FigureError(f"time = {time!r} s: must lie within the run, {times[0]:g} to {times[-1]:g} s")
        at = int(np.argmin(np.abs(times - time)))
        why = "chosen"
    instant = float(times[at])

    fig = plt.figure(figsize=(WIDTH, 9.2), layout="constrained")
    grid = fig.add_gridspec(3, len(sides), height_ratios=[1.0, 1.0, 1.5])
    series = [fig.add_subplot(grid[0, :])]
    series.append(fig.add_subplot(grid[1, :], sharex=series[0]))
    title_figure(fig, ds, f"Contact ellipses of wheelset {wheelset}: semi-axes over time, and the ellipses at "
                 f"t = {instant:.3f} s ({why})")
    for ax, semi, name in ((series[0], a, "contact_semi_axis_a"), (series[1], b, "contact_semi_axis_b")):
        for side in sides:
            for cp in points:
                ax.plot(times, _point(semi.sel(side=side), cp).values, color=POINT_COLOUR.get(cp, f"C{cp + 2}"),
                        linestyle=SIDE_STYLE[side], label=f"{side}, {POINT_NAME.get(cp, f'point {cp}')}")
        ax.axvline(instant, color="0.3", linewidth=0.8, linestyle=":", label="_instant")
        ax.set_ylabel(_label(ds, name, "mm"))
    _finish(fig, series, ds)
    series[0].tick_params(labelbottom=False)
    panels, extents = [], []
    for k, side in enumerate(sides):
        ax = fig.add_subplot(grid[2, k])
        panels.append(ax)
        extent = []
        for cp in points:
            semi_a = float(_point(a.sel(side=side), cp).values[at])
            semi_b = float(_point(b.sel(side=side), cp).values[at])
            centre = float(_point(position.sel(side=side), cp).values[at])
            force = float(_point(normal.sel(side=side), cp).values[at])
            if not (np.isfinite([semi_a, semi_b, centre, force]).all() and force > 0.0):
                continue
            colour = POINT_COLOUR.get(cp, f"C{cp + 2}")
            ax.add_patch(Ellipse((centre, 0.0), 2.0 * semi_b, 2.0 * semi_a, facecolor=colour, alpha=0.35,
                                 edgecolor=colour, linewidth=1.4,
                                 label=f"point {cp}: a = {semi_a:.2f} mm, b = {semi_b:.2f} mm,\n"
                                       f"N = {force / 1e3:.1f} kN at {round(centre, 1) + 0.0:.1f} mm"))
            ax.plot([centre], [0.0], "+", color=colour, label="_centre")
            extent.append((centre - semi_b, centre + semi_b, semi_a))
        extents.append(extent)
        ax.set_title(f"{side} wheel at t = {instant:.3f} s", fontsize="medium")
        ax.set_xlabel("lateral position on the wheel profile [mm]\n(datum: nominal running circle, flange negative)")
        ax.set_ylabel("rolling direction [mm]")
        ax.grid(True, alpha=0.3)
        if ax.patches:
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.32), fontsize="x-small")
        else:
            ax.text(0.5, 0.5, "no point in contact", transform=ax.transAxes, ha="center")
    _same_scale(panels, extents)
    return fig


def _same_scale(panels, extents):
    """Equal aspect and one scale on every wheel's panel, so the ellipses compare by size: each
    panel spans the widest panel's lateral extent about its own ellipses, and the longest a."""
    found = [e for extent in extents for e in extent]
    if not found:
        return
    span = max(max(e[1] for e in extent) - min(e[0] for e in extent) for extent in extents if extent)
    height = max(e[2] for e in found)
    half = 0.5 * max(span, 2.0 * height) * 1.15
    for ax, extent in zip(panels, extents):
        middle = 0.5 * (min(e[0] for e in extent) + max(e[1] for e in extent)) if extent else 0.0
        ax.set_xlim(middle - half, middle + half)
        ax.set_ylim(-1.15 * height, 1.15 * height)
        ax.set_aspect("equal", adjustable="box")


# --- 6. carbody and bogies ----------------------------------------------------------------------------


def plot_body_motion(ds: xr.Dataset, bodies=None):
    """Lateral displacement [mm], roll and yaw [mrad] of the carbody and the bogie frames
    relative to the track frame over time. bodies: the body names (default the carbody and every
    body whose name starts with 'bogie')."""
    _require(ds, "plot_body_motion", ["body_displacement", "body_rotation"])
    names = [str(b) for b in ds["body"].values]
    if bodies is None:
        bodies = [b for b in names if b == "carbody" or b.startswith("bogie")]
    unknown = [b for b in bodies if b not in names]
    if unknown or not bodies:
        raise FigureError(f"bodies = {list(bodies)!r}: {'not in the results' if unknown else 'none given'}; "
                          f"allowed: {', '.join(names)}")
    displacement = _shown(ds, "body_displacement", "m")
    rotation = _shown(ds, "body_rotation", "rad")
    rows = [(displacement, "y", "lateral displacement", "mm"), (rotation, "x", "roll", "mrad"),
            (rotation, "z", "yaw", "mrad")]
    fig, axes = _figure(ds, 3, "Motion of the " + ", ".join(bodies) + " relative to the track frame", height=2.4)
    for ax, (da, axis, what, unit) in zip(axes, rows):
        for i, body in enumerate(bodies):
            ax.plot(ds.time, da.sel(body=body, axis=axis), color="k" if body == "carbody" else f"C{i}",
                    linewidth=1.6 if body == "carbody" else 1.1, label=body)
        ax.set_ylabel(f"{what} ({axis})\n[{unit}]")
    return _finish(fig, axes, ds)


# --- 7. suspension elements -----------------------------------------------------------------------------


def suspension_groups(ds: xr.Dataset) -> dict:
    """Group name → element names: 'primary' and 'secondary' for the elements whose name contains
    that word, 'other' for the rest; groups without elements left out."""
    if "element" not in ds.coords:
        return {}
    names = [str(e) for e in ds["element"].values]
    groups = {g: [n for n in names if g in n] for g in SUSPENSION_GROUPS}
    grouped = {n for members in groups.values() for n in members}
    groups["other"] = [n for n in names if n not in grouped]
    return {g: members for g, members in groups.items() if members}


def plot_suspension(ds: xr.Dataset, group: str = "primary", deflection: bool = False):
    """Forces [kN] (or with deflection, deflections [mm]) of the suspension elements whose name
    contains group ('other': those in no group of :func:`suspension_groups`), one panel per axis
    (x, y, z), one line per element; elements whose curves coincide on a panel
    (:func:`locodyn.plots.coinciding_groups`) share one line, labelled with all their names."""
    name = "element_deflection" if deflection else "element_force"
    _require(ds, "plot_suspension", [name])
    groups = suspension_groups(ds)
    members = groups.get("other", []) if group == "other" else [str(e) for e in ds["element"].values if group in str(e)]
    if not members:
        raise FigureError(f"group = {group!r}: no element name contains it; elements: "
                          f"{', '.join(str(e) for e in ds['element'].values)}")
    units = "m" if deflection else "N"
    unit = DISPLAY[units][1]
    shown = _shown(ds, name, units).sel(element=members)
    quantity = "deflection" if deflection else "force"
    what = f"Suspension, {group} elements: {ds[name].attrs.get('long_name', name)}, per axis"
    panels = []
    for axis in ds["axis"].values:
        lines = []
        for labels, curve, difference in coinciding_groups(shown.sel(axis=axis), "element"):
            text = ", ".join(str(x) for x in labels)
            if len(labels) > 1:
                text += " (identical)" if difference == 0.0 else f" (coincide within {difference:.2g} {unit})"
            lines.append((labels, curve, "\n".join(textwrap.wrap(text, 44))))
        panels.append((axis, lines))
    # each panel as tall as its legend beside it, so that the legends of many elements do not overlap
    legend_lines = max(sum(label.count("\n") + 1 for _, _, label in lines) for _, lines in panels)
    fig, axes = _figure(ds, ds.sizes["axis"], what, height=max(2.4, 0.19 * legend_lines + 0.3))
    styles = ["-", "--", "-.", ":"]
    for ax, (axis, lines) in zip(axes, panels):
        for k, (labels, curve, label) in enumerate(lines):
            colour = f"C{members.index(str(labels[0])) % 10}"
            ax.plot(ds.time, curve, color=colour, linestyle=styles[(k // 10) % len(styles)], linewidth=1.1,
                    label=label)
        ax.set_ylabel(f"{quantity}, {axis}\n[{unit}]")
    return _finish(fig, axes, ds)


# --- what figures_for adds for multibody results ----------------------------------------------------------

_NEEDS = {
    "wheelset_lateral_displacement": ("wheelset_lateral_displacement",),
    "lateral_forces": ("wheel_lateral_force", "track_shift_force"),
    "derailment_quotient": ("derailment_quotient",),
    "contact_position": ("contact_position_wheel", "contact_force_normal"),
    "contact_ellipses": ("contact_semi_axis_a", "contact_semi_axis_b", "contact_force_normal",
                         "contact_position_wheel"),
    "body_motion": ("body_displacement", "body_rotation"),
}

_FUNCTIONS = {
    "wheelset_lateral_displacement": plot_wheelset_lateral_displacement,
    "lateral_forces": plot_lateral_forces,
    "derailment_quotient": plot_derailment_quotient,
    "contact_position": plot_contact_position,
    "contact_ellipses": plot_contact_ellipses,
    "body_motion": plot_body_motion,
}


def _suspension_figure(group):
    def figure(ds):
        return plot_suspension(ds, group)

    figure.__name__ = f"plot_suspension_{group}"
    figure.__doc__ = f"Forces of the {group} suspension elements, one panel per axis (plot_suspension)."
    return figure


def multibody_figures(ds: xr.Dataset) -> dict:
    """Name → figure function of the multibody figures the results have the variables for: the
    six above, and one suspension figure per group of :func:`suspension_groups`."""
    figures = {name: _FUNCTIONS[name] for name, needs in _NEEDS.items()
               if all(n in ds.variables for n in needs)}
    if "element_force" in ds.variables:
        for group in suspension_groups(ds):
            figures[f"suspension_{group}"] = _suspension_figure(group)
    return figures
