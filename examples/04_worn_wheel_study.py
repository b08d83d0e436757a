"""04 — A small study: one worn wheelset and how the series motors share the load.

    python examples/04_worn_wheel_study.py [OUT] [--differences 0,5,10,15,20,25] [--duration S]
                                           [--series-time S]

Runs the default start-up (``eu07-startup``) once per wheel-diameter difference, with wheelset 3
turned smaller by that difference (``overrides={"wheelset[3].radius": r}`` on the vehicle, every
other value as in the built-in EU07 description). What it shows:

- in series (positions 1–28) one current flows through all four motors, so they give one torque;
  the worn wheelset turns faster and, with the same torque on a smaller wheel, pushes harder;
- in series-parallel each branch (S1–S2, S3–S4) has its own loop; the worn wheelset's motor turns
  faster, its EMF is higher and its branch's current falls below the other one's.

Writes ``load_sharing.png`` into OUT (default: a new temporary folder): the branch currents at the
end of the run and their difference against the diameter difference, and each wheelset's
tractive effort in series at ``--series-time`` (default 10 s). Prints the table behind it.
``--duration`` shortens each run (the scenario's own is 100 s, full field weakening from 39 s).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no window

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import locodyn  # noqa: E402
from locodyn.scenario import load_scenario  # noqa: E402

WORN = 3  # the wheelset that is turned smaller


def differences(text: str) -> list[float]:
    values = [float(v) for v in text.split(",") if v.strip()]
    if not values or any(not 0.0 <= v < 100.0 for v in values):
        raise argparse.ArgumentTypeError(f"{text!r}: diameter differences in mm, 0 ≤ d < 100, comma-separated")
    return sorted(set(values))


def arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", nargs="?", type=Path, help="folder for the figure (default: a new temporary one)")
    parser.add_argument("--differences", type=differences, default=differences("0,5,10,15,20,25"),
                        help="wheel-diameter differences of wheelset 3 [mm], comma-separated")
    parser.add_argument("--duration", type=float, help="simulated time of each run [s] (default: 100 s)")
    parser.add_argument("--series-time", type=float, default=10.0,
                        help="time in the series connection at which the efforts are compared [s]")
    return parser.parse_args()


def main():
    args = arguments()
    out = args.out or Path(tempfile.mkdtemp(prefix="locodyn-04-"))
    out.mkdir(parents=True, exist_ok=True)

    scenario, _ = load_scenario("eu07-startup")
    data = scenario.model_dump()
    if args.duration is not None:
        data["duration"] = args.duration
    nominal = locodyn.load_vehicle("eu07").per_instance("wheelset.radius")[WORN - 1]

    rows = []
    for difference in args.differences:
        radius = nominal - difference / 2e3  # [m]: the diameter is smaller by the difference
        ds = locodyn.run(data, overrides={f"wheelset[{WORN}].radius": radius})
        series = ds.sel(time=args.series_time, method="nearest")
        if not 1 <= int(series.controller_position) <= 28:
            raise ValueError(f"--series-time {args.series_time}: the controller is at position "
                             f"{int(series.controller_position)} then, not in series (1-28)")
        end = ds.isel(time=-1)
        rows.append({
            "difference": difference,
            "end_time": float(end.time),
            "end_position": int(end.controller_position),
            "branch_12": float(end.armature_current.sel(motor="S1")),
            "branch_34": float(end.armature_current.sel(motor="S3")),
            "series_current": float(series.armature_current.sel(motor="S1")),
            "series_effort": series.contact_force_longitudinal.sum("side").values,  # [N] per wheelset
        })

    end_time = rows[0]["end_time"]
    print(f"branch currents at t = {end_time:.1f} s (position {rows[0]['end_position']}) and tractive effort "
          f"per wheelset at t = {args.series_time:g} s (series)")
    print("  Δd [mm]   S1-S2 [A]   S3-S4 [A]   S3-S4 − S1-S2 [A]   series: current [A], effort per wheelset [kN]")
    for row in rows:
        efforts = "  ".join(f"{f / 1e3:5.2f}" for f in row["series_effort"])
        print(f"  {row['difference']:7.1f}   {row['branch_12']:9.2f}   {row['branch_34']:9.2f}   "
              f"{row['branch_34'] - row['branch_12']:17.2f}   {row['series_current']:8.1f}   {efforts}")

    d = np.array([row["difference"] for row in rows])
    fig, axes = plt.subplots(3, 1, figsize=(8.0, 9.0), sharex=True, layout="constrained")
    axes[0].plot(d, [row["branch_12"] for row in rows], "o-", label="branch S1–S2")
    axes[0].plot(d, [row["branch_34"] for row in rows], "s--", label=f"branch S3–S4 (worn wheelset {WORN})")
    axes[0].set_ylabel(f"armature current\nat t = {end_time:.0f} s [A]")
    axes[1].plot(d, [row["branch_34"] - row["branch_12"] for row in rows], "o-", color="k")
    axes[1].axhline(0.0, color="0.6", linewidth=0.8)
    axes[1].set_ylabel("current difference\nS3–S4 − S1–S2 [A]")
    efforts = np.array([row["series_effort"] for row in rows]) / 1e3  # [kN]
    others = [k for k in range(efforts.shape[1]) if k + 1 != WORN]
    spread = float(np.max(np.ptp(efforts[:, others], axis=1)))  # the others coincide: drawn as one
    axes[2].plot(d, efforts[:, others].mean(axis=1), "o-",
                 label=f"wheelsets {', '.join(str(k + 1) for k in others)}\n(mean; within {spread * 1e3:.0f} N)")
    axes[2].plot(d, efforts[:, WORN - 1], "s--", label=f"wheelset {WORN} (worn)")
    axes[2].set_ylabel(f"tractive effort in series\nat t = {args.series_time:g} s [kN]")
    axes[2].set_xlabel(f"wheel diameter of wheelset {WORN} smaller by Δd [mm]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8, frameon=False)
    fig.suptitle("EU07 start-up with one worn wheelset: load sharing of the series motors\n"
                 f"series-parallel at t = {end_time:.0f} s (top), series at t = {args.series_time:g} s (bottom)",
                 fontsize=10)
    path = out / "load_sharing.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


if __name__ == "__main__":
    try:
        main()
    except ValueError as exc:  # bad input (a scenario or vehicle value): the message, no traceback
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
