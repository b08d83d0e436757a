"""Figures of the vehicle analyses: root locus of an eigen sweep, quasi-static curving."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["curving_figure", "root_locus"]


def root_locus(ds):
    """Damping ratio against frequency of every tracked mode over speed (colour: speed), and
    the smallest damping ratio against speed; ds from :func:`~locodyn.analysis.modes.eigen_sweep`."""
    figure, (left, right) = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    speeds = ds.speed.values
    for m in ds.mode.values:
        f, z = ds.frequency.values[:, m], ds.damping_ratio.values[:, m]
        left.plot(f, z, "-", color="0.8", lw=0.8, zorder=1)
        points = left.scatter(f, z, c=speeds, cmap="viridis", s=12, zorder=2,
                              vmin=speeds.min(), vmax=speeds.max())
    figure.colorbar(points, ax=left, label="speed [m/s]")
    left.axhline(0.0, color="r", lw=0.8)
    left.set_xlabel("frequency [Hz]")
    left.set_ylabel("damping ratio [1]")
    left.set_title(f"Root locus, {ds.attrs.get('vehicle', '')}")
    right.plot(speeds, np.nanmin(ds.damping_ratio.values, axis=1), "k.-")
    right.axhline(0.0, color="r", lw=0.8)
    right.set_xlabel("speed [m/s]")
    right.set_ylabel("smallest damping ratio [1]")
    right.set_title("Smallest damping ratio")
    for ax in (left, right):
        ax.grid(True, alpha=0.3)
    return figure


def curving_figure(ds):
    """ΣY per wheelset and the largest Y/Q against speed, one line per radius and cant; ds from
    :func:`~locodyn.analysis.curving.curving`."""
    figure, (left, right) = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    for r in ds.radius.values:
        for h in ds.cant.values:
            p = ds.sel(radius=r, cant=h)
            label = f"R {r:.0f} m, h {h * 1e3:.0f} mm"
            for w in ds.wheelset.values:
                left.plot(ds.speed.values, p.track_shift_force.sel(wheelset=w).values / 1e3, ".-",
                          label=f"{label}, ws {w}")
            right.plot(ds.speed.values, p.derailment_quotient.max(("wheelset", "side")).values, ".-",
                       label=label)
    left.set_xlabel("speed [m/s]")
    left.set_ylabel("track shift force SumY [kN]")
    right.set_xlabel("speed [m/s]")
    right.set_ylabel("largest Y/Q [1]")
    left.set_title("Quasi-static track shift force")
    right.set_title("Quasi-static derailment quotient")
    for ax in (left, right):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    return figure
