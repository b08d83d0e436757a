"""03 — The flexible drive train: torsional vibration excited by slip (the paper's Figs 15–16) and
the drive's natural modes.

    python examples/03_flexible_drive.py [OUT] [--duration S]

Runs the built-in scenario ``eu07-flexible-slip``: the wet-rail freight start of example 02, with
each wheelset's drive from rotor to wheels as the reduced hybrid finite-element model (Timoshenko
shafts, gear mesh along its line of action, coupling, bearings; modes up to 200 Hz with a static
correction), sampled every 2 ms. Each re-adhesion after a slip makes gear mesh and coupling ring.
Writes into OUT (default: a new temporary folder):

    pair_torques.png        gear-mesh and coupling torque per wheelset            (Figs 15, 16)
    zoom.png                the largest torque transient, all quantities that matter for it
    gear_mesh_spectrum.png  amplitude spectrum of the gear-mesh torque with the drive's torsional
                            natural frequencies, wheels free (solid) and held (dashed)
    modes_free.png          mode shapes of the drive turning freely (rigid rotation at 0 Hz)
    modes_fixed.png         mode shapes with the wheels held

and prints the natural frequencies, the largest mesh-torque swing and where the spectrum peaks.
``--duration`` shortens the run (the scenario's own is 30 s; the first slip comes within 5 s).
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
from locodyn import plots  # noqa: E402
from locodyn.drivetrain import format_modes_table, modal_analysis  # noqa: E402
from locodyn.drivetrain.plots import plot_mode_shapes  # noqa: E402
from locodyn.events import amplitude_spectrum, largest_event, torsional_frequencies  # noqa: E402
from locodyn.scenario import load_scenario  # noqa: E402

MODES_SHOWN = 6


def arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", nargs="?", type=Path, help="folder for the figures (default: a new temporary one)")
    parser.add_argument("--duration", type=float, help="simulated time [s] (default: the scenario's, 30 s)")
    return parser.parse_args()


def save(figure, path: Path) -> None:
    figure.savefig(path, dpi=110)
    plt.close(figure)
    print(path)


def main():
    args = arguments()
    out = args.out or Path(tempfile.mkdtemp(prefix="locodyn-03-"))
    out.mkdir(parents=True, exist_ok=True)

    # the drive's modes: a property of its description, no simulation needed
    description = locodyn.load_vehicle("eu07").per_instance("drive.flexible_model")[0]
    modes = {supports: modal_analysis(description, supports=supports) for supports in ("free", "fixed")}
    for supports, result in modes.items():
        print(format_modes_table(result, MODES_SHOWN))
        print()

    scenario, _ = load_scenario("eu07-flexible-slip")
    data = scenario.model_dump()
    if args.duration is not None:
        data["duration"] = args.duration
    ds = locodyn.run(data)

    print(f"simulated {float(ds.time[-1]):.1f} s with flexible drive trains, "
          f"{ds.attrs['state_count']} states, wall time {ds.attrs['wall_time']:.1f} s")
    mesh = ds.gear_mesh_torque
    for wheelset in ds.wheelset.values:
        torque = mesh.sel(wheelset=wheelset)
        print(f"wheelset {wheelset}: gear-mesh torque from {float(torque.max()) / 1e3:6.1f} to "
              f"{float(torque.min()) / 1e3:6.1f} kN m; coupling torque from "
              f"{float(ds.coupling_torque.sel(wheelset=wheelset).max()) / 1e3:6.1f} to "
              f"{float(ds.coupling_torque.sel(wheelset=wheelset).min()) / 1e3:6.1f} kN m")
    event = largest_event(ds)
    print(f"zoom: {event.describe()}")
    if float(ds.time[-1]) >= 4.0:  # Welch's 2 s segments need a few of them
        spectrum = amplitude_spectrum(mesh.sel(wheelset=[event.wheelset]))
        frequency = spectrum.frequency.values
        band = frequency >= 5.0  # above the slip cycles and the notching steps
        amplitude = spectrum.isel(wheelset=0).values
        peak = frequency[band][np.argmax(amplitude[band])]
        torsional = torsional_frequencies(ds)
        print(f"largest spectral peak of wheelset {event.wheelset}'s gear-mesh torque above 5 Hz: "
              f"{peak:.1f} Hz; lowest torsional modes {torsional['free'][0]:.1f} Hz (free), "
              f"{torsional['fixed'][0]:.1f} Hz (wheels held): on the rail the wheels are neither")
        save(plots.plot_torque_spectrum(ds), out / "gear_mesh_spectrum.png")

    save(plots.plot_pair_torques(ds), out / "pair_torques.png")
    save(plots.plot_event_zoom(ds), out / "zoom.png")
    for supports, result in modes.items():
        save(plot_mode_shapes(result, n_modes=MODES_SHOWN), out / f"modes_{supports}.png")


if __name__ == "__main__":
    try:
        main()
    except ValueError as exc:  # bad input (a scenario or vehicle value): the message, no traceback
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
