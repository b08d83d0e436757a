"""Figures of simulation results, each a function taking a Dataset and returning a Figure.

The set follows the reference paper's Figs 7-10, 12 and 14 (travel program, speed, motor currents,
electromagnetic torque, longitudinal contact force, traction torque), plus adhesion, a zoom on the
run's largest event and, for flexible drive trains, the gear-mesh torque spectrum with the drive's
natural frequencies. Every figure names its run (scenario description and file) in its title, keeps
its legend outside the curves, and says so in red when the run is incomplete.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from .selection import run_label, scenario_title  # noqa: E402

KMH = 3.6
# Curves closer than this share of their peak magnitude are drawn once, labelled as coinciding:
# 0.1 % of the peak is less than one pixel on these figures' axes.
COINCIDENCE = 1e-3
INCOMPLETE_COLOUR = "#c00000"
WIDTH = 10.5  # [in] the axes and a legend column beside them


# --- what every figure shares ------------------------------------------------------------------


def figure_title(ds: xr.Dataset, what: str) -> str:
    """'<what>' and, on a second line, the scenario's description and the file name."""
    parts = [p for p in (scenario_title(ds), _file_name(ds)) if p]
    if len(parts) == 2 and parts[0] != parts[1]:
        run = f"{parts[0]} ({parts[1]})"
    else:
        run = parts[0] if parts else ""
    return f"{what}\n{textwrap.shorten(run, 130, placeholder=' …')}" if run else what


def _file_name(ds: xr.Dataset) -> str:
    source = ds.encoding.get("source")
    return Path(source).name if source else ""


def incomplete_note(ds: xr.Dataset) -> str:
    """'' for a complete run; else 'INCOMPLETE RUN (ends at t = … s): <message>'."""
    if int(ds.attrs.get("complete", 1)) != 0:
        return ""
    end = float(ds["time"].values[-1]) if ds.sizes.get("time") else 0.0
    message = " ".join(str(ds.attrs.get("message", "no message")).split())
    return f"INCOMPLETE RUN (ends at t = {end:.3f} s): {textwrap.shorten(message, 240, placeholder=' …')}"


def figure_rows(ds, rows, what, height=3.0, ratios=None):
    """A figure of rows axes [one column, shared time axis], height [in] per row, titled with
    :func:`title_figure`; returns (figure, axes)."""
    fig, axes = plt.subplots(rows, 1, figsize=(WIDTH, height * rows + 0.9), sharex=True,
                             squeeze=False, layout="constrained",
                             gridspec_kw={"height_ratios": ratios} if ratios else None)
    title_figure(fig, ds, what)
    return fig, axes[:, 0]


def title_figure(fig, ds, what):
    """The figure's title: what and the run (:func:`figure_title`), after the incomplete-run
    note in red when the run is incomplete."""
    note = incomplete_note(ds)
    title = figure_title(ds, what)
    if note:
        fig.suptitle("\n".join(textwrap.wrap(note, 110)) + "\n" + title, color=INCOMPLETE_COLOUR,
                     fontweight="bold", fontsize="medium")
    else:
        fig.suptitle(title, fontsize="medium")


def finish_figure(fig, axes, ds=None):
    """Time label on the last axes; grid and outside legend on every axes; for an incomplete run
    a red dashed line where it stopped."""
    axes[-1].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        outside_legend(ax)
        if ds is not None and incomplete_note(ds):
            ax.axvline(float(ds["time"].values[-1]), color=INCOMPLETE_COLOUR, linestyle="--",
                       linewidth=1.2, label="_run stopped")
    return fig


def outside_legend(ax, **kwargs):
    """The legend to the right of the axes, where it covers no curve."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                  fontsize="small", **kwargs)


def _integer_ticks(ax, values):
    """Whole-number ticks for a count or a position, even when it stays at one value."""
    lo, hi = float(np.nanmin(values)), float(np.nanmax(values))
    pad = max(0.5, 0.05 * (hi - lo))
    ax.set_ylim(lo - pad, hi + pad)
    ax.yaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))


def wheel_radius(ds: xr.Dataset) -> xr.DataArray:
    """Each wheelset's wheel radius [m]: the data variable ``wheel_radius`` (dims wheelset) when
    the results have it, else the scalar attribute of older results."""
    if "wheel_radius" in ds.data_vars:
        return ds["wheel_radius"]
    return xr.DataArray(np.full(ds.sizes["wheelset"], float(ds.attrs["wheel_radius"])),
                        dims="wheelset", coords={"wheelset": ds["wheelset"]},
                        attrs={"units": "m", "long_name": "wheel radius"})


def coinciding_groups(da: xr.DataArray, dim: str, tolerance: float = COINCIDENCE):
    """Members of dim grouped where their curves coincide: [(labels, curve, largest difference)].

    Two members coincide when they differ nowhere by more than tolerance × the peak |value|; a
    group is drawn once. The difference is the group's largest [units of da].
    """
    peak = float(np.nanmax(np.abs(da.values))) if da.size else 0.0
    limit = tolerance * peak
    groups = []
    for label in da[dim].values:
        curve = da.sel({dim: label})
        for group in groups:
            difference = float(np.nanmax(np.abs(curve.values - group[1].values)))
            if difference <= limit:
                group[0].append(label)
                group[2] = max(group[2], difference)
                break
        else:
            groups.append([[label], curve, 0.0])
    return [(labels, curve, difference) for labels, curve, difference in groups]


def _group_label(labels, units, difference) -> str:
    names = ", ".join(str(x) for x in labels)
    if len(labels) > 2 and [int(x) for x in labels if str(x).isdigit()] == list(range(1, len(labels) + 1)):
        names = f"1–{len(labels)}"
    if len(labels) == 1:
        return names
    if len(labels) > 2 and [str(x) for x in labels] == [f"S{k}" for k in range(1, len(labels) + 1)]:
        names = f"S1–S{len(labels)}"
    if difference == 0.0:
        return f"{names} (identical)"
    return f"{names} (coincide within {difference:.2g} {units})"


def _plot_groups(ax, da, dim, units="", prefix="", linewidth=1.6):
    """One line per group of coinciding members, in the colour of its first member; distinct
    groups get distinct dashes too, so near-identical ones stay visible on top of each other."""
    groups = coinciding_groups(da, dim)
    members = [str(x) for x in da[dim].values]
    styles = ["-", "--", "-.", ":"]
    for k, (labels, curve, difference) in enumerate(groups):
        ax.plot(da["time"], curve, linestyle=styles[k % len(styles)], color=f"C{members.index(str(labels[0]))}",
                linewidth=linewidth if k == 0 else 0.8 * linewidth,
                label=prefix + _group_label(labels, units, difference))
    return groups


def hidden_differences(groups, da: xr.DataArray, visible: float = 0.02) -> bool:
    """True when distinct groups differ by less than visible × the peak: drawn on one axis
    they would look like one curve, so their difference needs its own axis."""
    if len(groups) < 2:
        return False
    peak = float(np.nanmax(np.abs(da.values)))
    first = groups[0][1].values
    return max(float(np.nanmax(np.abs(curve.values - first))) for _, curve, _ in groups[1:]) < visible * peak


def _plot_group_differences(ax, groups, units):
    """Each further group less the first [units]: what differs between near-identical curves."""
    styles = ["--", "-.", ":"]
    reference = ", ".join(str(x) for x in groups[0][0])
    for k, (labels, curve, _) in enumerate(groups[1:]):
        ax.plot(curve["time"], curve - groups[0][1], color=f"C{k + 1}", linestyle=styles[k % 3],
                label=f"{', '.join(str(x) for x in labels)} − {reference}")
    ax.axhline(0.0, color="0.6", linewidth=0.6)


def _sides(ds, name):
    """('left',) when left and right wheels coincide, else both sides."""
    da = ds[name]
    if "side" not in da.dims:
        return ("left",)
    left, right = da.sel(side="left").values, da.sel(side="right").values
    peak = float(np.nanmax(np.abs(da.values))) if da.size else 0.0
    same = float(np.nanmax(np.abs(left - right))) <= COINCIDENCE * peak
    return ("left",) if same else ("left", "right")


def _side_text(sides):
    return "left wheels (right wheels coincide)" if sides == ("left",) else "left (solid) and right (dashed) wheels"


def _per_wheel(ax, ds, values, sides, scale=1.0, label="wheelset {ws}"):
    """values(wheelset, side) → curve; one colour per wheelset, solid left, dashed right."""
    for i, ws in enumerate(ds.wheelset.values):
        for side in sides:
            ax.plot(ds.time, values(ws, side) / scale, color=f"C{i}",
                    linestyle="-" if side == "left" else "--",
                    label=label.format(ws=ws) + ("" if len(sides) == 1 else f", {side}"))


# --- the standard figures ----------------------------------------------------------------------


def plot_program(ds: xr.Dataset):
    """Controller position, field-weakening step and line breaker (paper Fig. 7)."""
    rows = 3 if "line_breaker_closed" in ds else 2
    fig, axes = figure_rows(ds, rows, "Travel program", height=2.2, ratios=[3, 2, 1][:rows])
    axes[0].step(ds.time, ds.controller_position, where="post")
    axes[0].set_ylabel("controller position")
    axes[1].step(ds.time, ds.field_weakening_step, where="post", color="C1")
    axes[1].set_ylabel("field-weakening step")
    if rows == 3:
        axes[2].step(ds.time, ds.line_breaker_closed, where="post", color="C3")
        axes[2].set_ylabel("line breaker closed")
        axes[2].set_ylim(-0.15, 1.15)
        axes[2].set_yticks([0, 1], ["open", "closed"])
    _integer_ticks(axes[0], ds.controller_position.values)
    _integer_ticks(axes[1], ds.field_weakening_step.values)
    return finish_figure(fig, axes, ds)


def plot_speed(ds: xr.Dataset):
    """Locomotive speed and wheel circumferential speed less the locomotive's (paper Fig. 8)."""
    fig, axes = figure_rows(ds, 2, "Speed")
    axes[0].plot(ds.time, ds.speed * KMH, label="locomotive")
    if "train_speed" in ds:
        axes[0].plot(ds.time, ds.train_speed * KMH, "--", label="train")
    axes[0].set_ylabel("speed [km/h]")
    radius = wheel_radius(ds)
    for ws in ds.wheelset.values:
        axes[1].plot(ds.time, ds.wheelset_angular_speed.sel(wheelset=ws) * radius.sel(wheelset=ws) - ds.speed,
                     label=f"wheelset {ws}")
    axes[1].set_ylabel("wheel slip speed ωr − v [m/s]")
    return finish_figure(fig, axes, ds)


def plot_currents(ds: xr.Dataset):
    """Armature and field currents of every motor, and the line current (paper Fig. 9).

    Motors whose currents coincide (one series circuit) are drawn once and labelled so; branches
    that differ too little to see get a row of their difference.
    """
    armature = coinciding_groups(ds.armature_current, "motor")
    extra = hidden_differences(armature, ds.armature_current)
    fig, axes = figure_rows(ds, 4 if extra else 3, "Currents", height=2.4)
    _plot_groups(axes[0], ds.armature_current, "motor", units="A")
    axes[0].set_ylabel("armature current [A]")
    if extra:
        _plot_group_differences(axes[1], armature, "A")
        axes[1].set_ylabel("armature current\ndifference [A]")
    _plot_groups(axes[-2], ds.field_current, "motor", units="A")
    axes[-2].set_ylabel("field current [A]")
    axes[-1].plot(ds.time, ds.line_current, color="k", label="line")
    axes[-1].set_ylabel("line current [A]")
    return finish_figure(fig, axes, ds)


def plot_motor_torque(ds: xr.Dataset):
    """Electromagnetic torque of every motor (paper Fig. 10); coinciding motors drawn once,
    differences too small to see on a row of their own."""
    torque = ds.motor_torque / 1e3
    groups = coinciding_groups(torque, "motor")
    extra = hidden_differences(groups, torque)
    fig, axes = figure_rows(ds, 2 if extra else 1, "Electromagnetic torque", height=3.0)
    _plot_groups(axes[0], torque, "motor", units="kN m")
    axes[0].set_ylabel("motor torque [kN m]")
    if extra:
        _plot_group_differences(axes[1], groups, "kN m")
        axes[1].set_ylabel("motor torque\ndifference [kN m]")
    return finish_figure(fig, axes, ds)


def plot_contact_forces(ds: xr.Dataset):
    """Longitudinal and normal contact forces per wheelset (paper Fig. 12)."""
    sides = tuple(dict.fromkeys(_sides(ds, "contact_force_longitudinal") + _sides(ds, "contact_force_normal")))
    fig, axes = figure_rows(ds, 2, f"Contact forces, {_side_text(sides)}")
    _per_wheel(axes[0], ds, lambda ws, s: ds.contact_force_longitudinal.sel(wheelset=ws, side=s), sides, 1e3)
    _per_wheel(axes[1], ds, lambda ws, s: ds.contact_force_normal.sel(wheelset=ws, side=s), sides, 1e3)
    axes[0].set_ylabel("longitudinal force [kN]")
    axes[1].set_ylabel("normal force [kN]")
    return finish_figure(fig, axes, ds)


def plot_traction_torque(ds: xr.Dataset):
    """Traction torque at the contact of each wheel (paper Fig. 14)."""
    sides = _sides(ds, "traction_torque")
    fig, axes = figure_rows(ds, 1, f"Traction torque, {_side_text(sides)}", height=3.4)
    _per_wheel(axes[0], ds, lambda ws, s: ds.traction_torque.sel(wheelset=ws, side=s), sides, 1e3)
    axes[0].set_ylabel("traction torque [kN m]")
    return finish_figure(fig, axes, ds)


def plot_adhesion(ds: xr.Dataset):
    """Creepage, used adhesion F/N and friction coefficient per wheelset."""
    sides = _sides(ds, "creepage_longitudinal")
    fig, axes = figure_rows(ds, 2, f"Adhesion, {_side_text(sides)}")
    _per_wheel(axes[0], ds, lambda ws, s: -ds.creepage_longitudinal.sel(wheelset=ws, side=s) * 100, sides)
    _per_wheel(axes[1], ds, lambda ws, s: _used_adhesion(ds, ws, s), sides, label="wheelset {ws} F/N")
    axes[1].plot(ds.time, ds.friction_coefficient.sel(wheelset=1, side="left"), "k:",
                 label="friction coefficient,\nwheelset 1 left")
    axes[0].set_ylabel("creepage (traction positive) [%]")
    axes[1].set_ylabel("adhesion [1]")
    return finish_figure(fig, axes, ds)


def _used_adhesion(ds, ws, side):
    contact = dict(wheelset=ws, side=side)
    return ds.contact_force_longitudinal.sel(**contact) / ds.contact_force_normal.sel(**contact)


def plot_pair_torques(ds: xr.Dataset):
    """Gear-mesh and coupling torque (paper Figs 15, 16), titled with the run."""
    from .drivetrain.plots import plot_pair_torques as pair_torques

    fig = pair_torques(ds)
    title_figure(fig, ds, "Torque in the drive's kinematic pairs")
    for ax in fig.axes:
        if ax.get_legend() is not None:
            ax.get_legend().remove()
            outside_legend(ax)
    fig.set_size_inches(WIDTH, fig.get_size_inches()[1] + 0.6)
    return fig


# --- the largest event, and the spectrum of the gear-mesh torque -------------------------------


def plot_event_zoom(ds: xr.Dataset, kind: str | None = None):
    """The run around its largest event (:func:`locodyn.events.largest_event`): slip velocity,
    used adhesion with the friction coefficient, motor current and, where the results have it,
    gear-mesh and coupling torque, all wheelsets, on the event's side."""
    from .events import largest_event

    event = largest_event(ds, kind)
    window = ds.sel(time=slice(event.start, event.end))
    side = event.side or "left"
    torques = [n for n in ("gear_mesh_torque", "coupling_torque") if n in ds]
    rows = 3 + len(torques)
    fig, axes = figure_rows(ds, rows, f"Zoom on the {event.describe()}", height=2.0)
    for i, ws in enumerate(window.wheelset.values):
        contact = dict(wheelset=ws, side=side)
        axes[0].plot(window.time, window.slip_velocity.sel(**contact), color=f"C{i}", label=f"wheelset {ws}")
        axes[1].plot(window.time, _used_adhesion(window, ws, side), color=f"C{i}", label=f"wheelset {ws}")
    for i, ws in enumerate(window.wheelset.values):
        axes[1].plot(window.time, window.friction_coefficient.sel(wheelset=ws, side=side), color=f"C{i}",
                     linestyle=":", linewidth=1.0,
                     label="friction coefficient μ\n(dotted, per wheelset)" if i == 0 else None)
    for row, name in enumerate(torques, start=3):
        _plot_groups(axes[row], window[name] / 1e3, "wheelset", units="kN m", prefix="wheelset ",
                     linewidth=1.0)
    _plot_groups(axes[2], window.armature_current, "motor", units="A")
    axes[0].set_ylabel(f"slip velocity,\n{side} [m/s]")
    axes[1].set_ylabel(f"adhesion F/N, μ,\n{side} [1]")
    axes[2].set_ylabel("armature\ncurrent [A]")
    for row, name in enumerate(torques, start=3):
        axes[row].set_ylabel(("gear-mesh" if name == "gear_mesh_torque" else "coupling") + "\ntorque [kN m]")
    for ax in axes:
        ax.axvline(event.time, color="0.4", linewidth=0.8, linestyle="--")
    axes[0].set_xlim(event.start, event.end)
    return finish_figure(fig, axes, ds)


def plot_torque_spectrum(ds: xr.Dataset, frequencies: dict | None = None):
    """Amplitude spectrum of the gear-mesh torque per wheelset, with the drive train's torsional
    natural frequencies marked: wheels free (solid) and held (dashed); on the rail they lie
    between. frequencies: supports → [Hz], default :func:`locodyn.events.torsional_frequencies`.
    """
    from .events import amplitude_spectrum, torsional_frequencies

    spectrum = amplitude_spectrum(ds["gear_mesh_torque"])
    problem = ""
    if frequencies is None:
        try:
            frequencies = torsional_frequencies(ds)
        except (OSError, ValueError, KeyError) as exc:
            frequencies, problem = {}, f"natural frequencies not available: {exc}"
    what = (f"Amplitude spectrum of the gear-mesh torque (Welch, {spectrum.attrs['segment']:g} s "
            "Hann segments) and the drive's torsional natural frequencies")
    fig, axes = figure_rows(ds, 1, what, height=4.2)
    ax = axes[0]
    top = float(spectrum.frequency[-1])
    for i, ws in enumerate(spectrum.wheelset.values):
        ax.semilogy(spectrum.frequency[1:], spectrum.sel(wheelset=ws)[1:], color=f"C{i}",
                    linewidth=1.0, label=f"wheelset {ws}")
    peak = float(spectrum[1:].max())
    ax.set_ylim(peak * 1e-5, peak * 3.0)
    _mark_frequencies(ax, frequencies, top)
    if problem:
        ax.text(0.01, 0.02, problem, transform=ax.transAxes, fontsize=8, color=INCOMPLETE_COLOUR)
    ax.set_xlim(0.0, top)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("amplitude [N m]")
    ax.grid(True, alpha=0.3, which="major")
    outside_legend(ax)
    return fig


def _mark_frequencies(ax, frequencies: dict, top: float):
    """Vertical lines at the natural frequencies; one line where both support cases agree."""
    styles = {"free": ("-", "wheels free", 0.98), "fixed": ("--", "wheels held", 0.80)}
    free = np.asarray(frequencies.get("free", []))
    for supports, values in frequencies.items():
        style, text, height = styles.get(supports, (":", supports, 0.6))
        shown = [f for f in values if f <= top]
        if supports != "free" and free.size:
            shown = [f for f in shown if not np.any(np.abs(free - f) <= 0.01 * f)]
            text += ",\n  where not as free"
        for k, f in enumerate(shown):
            ax.axvline(f, color="k", linestyle=style, linewidth=0.9, alpha=0.7,
                       label=f"torsional mode, {text}" if k == 0 else None)
            ax.text(f, height, f" {f:.1f} Hz", rotation=90, va="top", ha="left", fontsize=7,
                    transform=ax.get_xaxis_transform())


# --- all of them ---------------------------------------------------------------------------------

def plot_route(ds: xr.Dataset):
    """A run over a route against the locomotive's chainage [km]: speed with the speed limit at
    the front, grade, line current and pantograph voltage, coupler forces (locomotive–train and
    in-train), and each wheelset's gear-mesh torque — how the drive is loaded on the gradients."""
    fig, axes = figure_rows(ds, 5, "Route", height=2.2)
    km = ds.route_position / 1e3
    axes[0].plot(km, ds.speed * KMH, label="locomotive")
    axes[0].plot(km, ds.speed_limit * KMH, color="k", linewidth=1.0, drawstyle="steps-post",
                 label="speed limit")
    axes[0].set_ylabel("speed [km/h]")
    axes[1].plot(km, ds.route_grade * 1e3, color="tab:brown")
    axes[1].set_ylabel("grade [‰]")
    axes[2].plot(km, ds.line_current)
    axes[2].set_ylabel("line current [A]")
    if "substation_energy" in ds:
        twin = axes[2].twinx()
        drawing = np.abs(ds.line_current) > 1.0  # with the circuit disconnected it shows 0 V
        twin.plot(km, ds.line_voltage.where(drawing), color="tab:red", linewidth=0.8)
        twin.set_ylabel("pantograph voltage [V]", color="tab:red")
    axes[3].plot(km, ds.coupler_force / 1e3, label="locomotive–train")
    if "group_coupler_force" in ds:
        for k, group in enumerate(ds.group_coupler_force.coords[ds.group_coupler_force.dims[1]].values):
            if k == 0:
                continue  # the first is the locomotive's coupler, drawn above
            axes[3].plot(km, ds.group_coupler_force.isel({ds.group_coupler_force.dims[1]: k}) / 1e3,
                         linewidth=0.8, label=f"ahead of group {group}")
    axes[3].set_ylabel("coupler force [kN]")
    for ws in ds.wheelset.values:
        axes[4].plot(km, ds.gear_mesh_torque.sel(wheelset=ws) / 1e3, linewidth=0.8,
                     label=f"wheelset {ws}")
    axes[4].set_ylabel("gear-mesh torque [kN m]")
    finish_figure(fig, axes)
    axes[-1].set_xlabel("chainage of the locomotive's front [km]")
    return fig


REQUIRED_FOR_PLOTS = (
    "controller_position", "field_weakening_step", "speed", "train_speed",
    "wheelset_angular_speed", "armature_current", "field_current", "line_current", "motor_torque",
    "contact_force_longitudinal", "contact_force_normal", "traction_torque",
    "creepage_longitudinal", "friction_coefficient", "slip_velocity",
)

REQUIRED_FOR_CHARACTERISTIC = ("speed", "contact_force_longitudinal", "armature_current")

FIGURES = {
    "program": plot_program,
    "speed": plot_speed,
    "currents": plot_currents,
    "motor_torque": plot_motor_torque,
    "contact_forces": plot_contact_forces,
    "traction_torque": plot_traction_torque,
    "adhesion": plot_adhesion,
    "zoom": plot_event_zoom,
}


REQUIRED_FOR_MULTIBODY_PLOTS = ("wheelset_lateral_displacement", "wheel_lateral_force", "track_shift_force")
"""What multibody results need for ``locodyn plot``: the paper's Figs 11 and 13. Their other
figures are drawn when the results have their variables (:func:`figures_for`)."""

_WHEEL = ("time", "wheelset", "side")

FIGURE_VARIABLES = {
    "program": {"controller_position": ("time",), "field_weakening_step": ("time",)},
    "speed": {"speed": ("time",), "wheelset_angular_speed": ("time", "wheelset")},
    "currents": {"armature_current": ("time", "motor"), "field_current": ("time", "motor"),
                 "line_current": ("time",)},
    "motor_torque": {"motor_torque": ("time", "motor")},
    "contact_forces": {"contact_force_longitudinal": _WHEEL, "contact_force_normal": _WHEEL},
    "traction_torque": {"traction_torque": _WHEEL},
    "adhesion": {"creepage_longitudinal": _WHEEL, "contact_force_longitudinal": _WHEEL,
                 "contact_force_normal": _WHEEL, "friction_coefficient": _WHEEL},
    "zoom": {"slip_velocity": _WHEEL, "contact_force_longitudinal": _WHEEL, "contact_force_normal": _WHEEL,
             "friction_coefficient": _WHEEL, "armature_current": ("time", "motor")},
}
"""Name → dims of each variable a figure of :data:`FIGURES` reads. Multibody results keep the
figures whose variables they have with these dims: their contact variables have a
``contact_point`` too, so the per-wheel contact figures are those of :mod:`locodyn.plots_multibody`."""


def _has_variables(ds: xr.Dataset, figure: str) -> bool:
    needs = FIGURE_VARIABLES[figure]
    present = all(name in ds.variables and set(ds[name].dims) == set(dims) for name, dims in needs.items())
    if figure == "speed":
        present = present and ("wheel_radius" in ds.data_vars or "wheel_radius" in ds.attrs)
    return present


def missing_for_plots(ds: xr.Dataset) -> list[str]:
    """The variables the results lack for their figures: :data:`REQUIRED_FOR_MULTIBODY_PLOTS`
    for multibody results, else :data:`REQUIRED_FOR_PLOTS`."""
    from .plots_multibody import is_multibody

    required = REQUIRED_FOR_MULTIBODY_PLOTS if is_multibody(ds) else REQUIRED_FOR_PLOTS
    return [name for name in required if name not in ds.variables]


def figures_for(ds: xr.Dataset) -> dict:
    """Name → figure function for the results: :data:`FIGURES`, the pair torques where the
    results have a gear-mesh torque (paper Figs 15, 16) and its spectrum for flexible drives.

    Multibody results (:func:`locodyn.plots_multibody.is_multibody`): the figures of
    :data:`FIGURES` whose variables they have (:data:`FIGURE_VARIABLES`), then those of
    :func:`locodyn.plots_multibody.multibody_figures`, then the pair torques and spectrum."""
    from .plots_multibody import is_multibody, multibody_figures

    if is_multibody(ds):
        figures = {name: function for name, function in FIGURES.items() if _has_variables(ds, name)}
        figures.update(multibody_figures(ds))
    else:
        figures = dict(FIGURES)
    if "route_position" in ds and "gear_mesh_torque" in ds:
        figures["route"] = plot_route
    if "gear_mesh_torque" in ds:
        figures["pair_torques"] = plot_pair_torques
        if ds.attrs.get("drivetrain") == "flexible":
            figures["gear_mesh_spectrum"] = plot_torque_spectrum
    return figures


def save_figures(ds: xr.Dataset, folder: str | Path) -> list[Path]:
    """Write every figure of :func:`figures_for` as PNG into folder; return the paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, function in figures_for(ds).items():
        fig = function(ds)
        path = folder / f"{name}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


# --- the traction characteristic -----------------------------------------------------------------


def plot_characteristic(characteristic: xr.Dataset, adhesion_limits: dict | None = None,
                        results: xr.Dataset | None = None, settings: dict | None = None):
    """Traction diagram: tractive effort and motor current versus speed per running position.

    adhesion_limits: name → tractive effort [N] at each speed of the characteristic. results: a
    run whose tractive effort (sum of the longitudinal contact forces) and motor current are drawn
    over the diagram against its speed. settings: from :func:`run_settings`; its current limit
    and relay settings are drawn on the current diagram.
    """
    fig, axes = plt.subplots(1, 2, figsize=(14, 6.2), layout="constrained")
    speed = characteristic.speed * KMH
    for label in characteristic.running_position.values:
        row = characteristic.sel(running_position=label)
        style = "-" if int(row.controller_position) > 28 else "--"
        axes[0].plot(speed, row.tractive_effort / 1e3, style, linewidth=1.0, label=str(label))
        axes[1].plot(speed, row.armature_current, style, linewidth=1.0, label=str(label))
    for (name, force), style in zip((adhesion_limits or {}).items(), (":", "-.")):
        axes[0].plot(speed, force / 1e3, color="k", linestyle=style, linewidth=1.4,
                     label=f"adhesion limit, {name} rail")
    if results is not None:
        run = run_label(results)
        effort = results.contact_force_longitudinal.sum(dim=("wheelset", "side"))
        axes[0].plot(results.speed * KMH, effort / 1e3, color="k", linewidth=1.6, alpha=0.85,
                     label=f"simulated: {run}")
        groups = coinciding_groups(results.armature_current, "motor")
        for k, (labels, curve, difference) in enumerate(groups):
            axes[1].plot(results.speed * KMH, curve, color="k" if k == 0 else "0.45",
                         linestyle="-" if k == 0 else "--", linewidth=1.6 if k == 0 else 1.1, alpha=0.85,
                         label=f"simulated {_group_label(labels, 'A', difference)}")
    for name, (value, style) in _setting_lines(settings or {}).items():
        axes[1].axhline(value, color="darkred", linestyle=style, linewidth=1.8, label=f"{name}: {value:.0f} A")
    if settings and settings.get("slip_relay"):
        axes[1].text(0.98, 0.02, settings["slip_relay"], transform=axes[1].transAxes, ha="right",
                     va="bottom", fontsize=8, bbox=dict(facecolor="white", alpha=0.8, edgecolor="0.8"))
    axes[0].set_ylim(0, min(float(characteristic.tractive_effort.max()) / 1e3, 450))
    axes[0].set_ylabel("tractive effort [kN]")
    axes[1].set_ylim(0, 1000)
    axes[1].set_ylabel("motor current [A]")
    for ax in axes:
        ax.set_xlabel("speed [km/h]")
        ax.grid(True, alpha=0.3)
        # below the axes: the running positions' curves fill the whole plot
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="x-small", ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.12))
    title = (f"Traction characteristic, {characteristic.attrs.get('vehicle', '')}, "
             f"{characteristic.attrs.get('line_voltage', 0):.0f} V (dashed: series, solid: series-parallel)")
    if results is not None:
        title_figure(fig, results, title)
    else:
        fig.suptitle(title, fontsize="medium")
    return fig


def _setting_lines(settings: dict) -> dict:
    lines = {}
    if settings.get("current_limit"):
        lines["notching current limit"] = (settings["current_limit"], "--")
    if settings.get("overcurrent_trip"):
        lines["overcurrent relay"] = (settings["overcurrent_trip"], "-")
    return lines


def run_settings(ds: xr.Dataset) -> dict:
    """What a run's traction diagram depends on, from its scenario text and vehicle file:
    ``vehicle`` (the parameter-set file, or its built-in name when the file is not on this
    machine), ``line_voltage`` [V] (None: the vehicle's nominal), the ``current_limit`` of
    automatic notching [A] (None for a table program), the ``overcurrent_trip`` setting [A] and
    the wheel-slip relay's settings as text (``slip_relay``)."""
    from .results import run_scenario, run_vehicle

    scenario = run_scenario(ds)
    vehicle = run_vehicle(ds)
    vehicle_file = str(vehicle.path)
    program = scenario.get("program", {})
    voltage = scenario.get("line", {}).get("voltage")
    trip = scenario.get("protection", {}).get("overcurrent_trip", vehicle["circuit.overcurrent_trip"])
    return {
        "vehicle": vehicle_file,
        "line_voltage": float(voltage) if voltage is not None else None,
        "current_limit": float(program["current_limit"]) if program.get("mode") == "automatic" else None,
        "overcurrent_trip": float(trip),
        "slip_relay": (f"wheel-slip relay: picks up at a motor speed spread of "
                       f"{vehicle['circuit.slip_relay_pickup']:g} rad/s, drops out at "
                       f"{vehicle['circuit.slip_relay_dropout']:g} rad/s"),
    }


def traction_diagram(vehicle: str | None = None, voltage: float | None = None,
                     results: xr.Dataset | None = None):
    """(characteristic Dataset, Figure): the traction characteristic with the adhesion limits
    of dry and wet rail and, given results, the run drawn over it with its current limit and
    relay settings. vehicle and voltage default to the run's, else to the EU07 at its nominal
    voltage."""
    from .scenario import RAIL_CONDITIONS, Rail
    from .analysis.characteristic import adhesion_limits, traction_characteristic

    settings = run_settings(results) if results is not None else None
    if settings is not None:
        vehicle = vehicle or settings["vehicle"]
        voltage = voltage if voltage is not None else settings["line_voltage"]
    vehicle = vehicle or "eu07"
    diagram = traction_characteristic(vehicle, voltage)
    rails = {name: Rail(condition=name) for name in RAIL_CONDITIONS}
    limits = adhesion_limits(vehicle, rails, diagram.speed.values)
    return diagram, plot_characteristic(diagram, limits, results, settings)


# --- two runs overlaid -------------------------------------------------------------------------


def plot_comparison(a: xr.Dataset, b: xr.Dataset, name: str, labels=("a", "b"), note: str = ""):
    """One variable of two runs (on one time grid) overlaid: a solid, b dashed, one panel per
    component (at most 4 × 2; left and right drawn once where they coincide in both runs)."""
    da, db = a[name], b[name]
    others = [d for d in da.dims if d != "time"]
    if "side" in others and _sides(a, name) == ("left",) and _sides(b, name) == ("left",):
        da, db = da.sel(side="left"), db.sel(side="left")
        others.remove("side")
        side_note = " (left; right coincides)"
    else:
        side_note = ""
    rows_dim = others[0] if others else None
    cols_dim = others[1] if len(others) > 1 else None
    rows = da.sizes[rows_dim] if rows_dim else 1
    cols = da.sizes[cols_dim] if cols_dim else 1
    fig, axes = plt.subplots(rows, cols, figsize=(WIDTH, 1.9 * rows + 1.4), sharex=True, squeeze=False,
                             layout="constrained")
    units = da.attrs.get("units", "")
    for r in range(rows):
        for c in range(cols):
            where = {}
            if rows_dim:
                where[rows_dim] = da[rows_dim].values[r]
            if cols_dim:
                where[cols_dim] = da[cols_dim].values[c]
            ax = axes[r, c]
            ya, yb = da.sel(where), db.sel(where)
            ax.plot(a.time, ya, linewidth=1.2, label=labels[0])
            ax.plot(b.time, yb, linestyle="--", linewidth=1.2, label=labels[1])
            largest = float(np.nanmax(np.abs(yb.values - ya.values))) if ya.size else float("nan")
            heading = ", ".join(f"{d} {v}" for d, v in where.items())
            ax.set_title(f"{heading}{': ' if heading else ''}max |b − a| = {largest:.3g} {units}",
                         fontsize=8, loc="left")
            ax.grid(True, alpha=0.3)
            if c == 0:
                ax.set_ylabel(f"[{units}]")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    outside_legend(axes[0, -1])
    title = f"{da.attrs.get('long_name', name)} ({name}){side_note}\na: {labels[0]}   b: {labels[1]}"
    if note:
        title += f"\n{note}"
    fig.suptitle(title, fontsize="medium")
    return fig


def save_comparison_figures(a: xr.Dataset, b: xr.Dataset, table: xr.Dataset, folder: str | Path) -> list[Path]:
    """One PNG per variable of the differences table (:func:`locodyn.compare.compare_results`),
    the two runs (on one time grid, :func:`locodyn.compare.align_runs`) overlaid."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    labels = (table.attrs["a"], table.attrs["b"])
    note = "" if table.attrs["time_grid"] == "identical time grids" else table.attrs["time_grid"]
    written = []
    for name in table["variable"].values:
        fig = plot_comparison(a, b, str(name), labels, note)
        path = folder / f"{name}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)
    return written
