"""02 — Slip and re-adhesion: a 2000 t freight train started on a wet rail, 2 ‰ uphill.

    python examples/02_wet_rail_slip.py [OUT] [--duration S]

Runs the built-in scenario ``eu07-heavy-wet`` (automatic notching at 560 A up to position 28,
Polach 2005 friction of a wet rail falling with the slip velocity). The tractive effort reaches
the adhesion limit within seconds; the front wheelset, unloaded by the load transfer, slips
first; the wheel-slip relay steps the controller down until the wheelset re-adheres, and
notching resumes. Writes into OUT (default: a new temporary folder):

    zoom.png      the largest slip episode: slip velocity, used adhesion F/N against the
                  friction coefficient, motor current, gear-mesh torque
    adhesion.png  creepage, used adhesion and friction coefficient over the whole run
    program.png   the controller's saw-tooth between notching and the relay's steps down
    speed.png     train speed and each wheelset's slip speed

and prints, per wheelset, the largest slip velocity and the time it spent in macro-slip, and the
relay's pick-ups. ``--duration`` shortens the run (the scenario's own is 60 s; the first slip
comes within 5 s).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no window

import matplotlib.pyplot as plt  # noqa: E402

import locodyn  # noqa: E402
from locodyn import plots  # noqa: E402
from locodyn.events import largest_event  # noqa: E402
from locodyn.scenario import load_scenario  # noqa: E402

FIGURES = {"zoom": plots.plot_event_zoom, "adhesion": plots.plot_adhesion,
           "program": plots.plot_program, "speed": plots.plot_speed}


def arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", nargs="?", type=Path, help="folder for the figures (default: a new temporary one)")
    parser.add_argument("--duration", type=float, help="simulated time [s] (default: the scenario's, 60 s)")
    return parser.parse_args()


def main():
    args = arguments()
    out = args.out or Path(tempfile.mkdtemp(prefix="locodyn-02-"))
    out.mkdir(parents=True, exist_ok=True)

    scenario, _ = load_scenario("eu07-heavy-wet")
    data = scenario.model_dump()
    if args.duration is not None:
        data["duration"] = args.duration
    ds = locodyn.run(data)

    effort = ds.contact_force_longitudinal.sum(["wheelset", "side"])
    print(f"simulated {float(ds.time[-1]):.1f} s; peak tractive effort {float(effort.max()) / 1e3:.0f} kN; "
          f"speed {float(ds.speed[-1]) * 3.6:.1f} km/h at the end")
    slipping = ds.macro_slip.max("side")
    print("wheelset  largest slip velocity [m/s]  time in macro-slip")
    for wheelset in ds.wheelset.values:
        slip = float(ds.slip_velocity.sel(wheelset=wheelset).max())
        share = float(slipping.sel(wheelset=wheelset).mean())
        print(f"{wheelset:8d}  {slip:27.2f}  {100 * share:17.0f} %")
    pickups = [line for line in ds.attrs["events"].splitlines() if "wheel-slip relay picked up" in line]
    first = f", first at {pickups[0].split(':')[0]}" if pickups else ""
    print(f"wheel-slip relay picked up {len(pickups)} times{first}")
    position = ds.controller_position.values
    after = position[ds.time.values > 10.0] if ds.time.values[-1] > 10.0 else position
    print(f"controller between positions {int(after.min())} and {int(after.max())} after t = 10 s "
          f"(notching up, relay stepping down)")
    event = largest_event(ds)
    print(f"zoom: {event.describe()}, window {event.start:.2f}-{event.end:.2f} s")
    torque = ds.gear_mesh_torque.sel(wheelset=event.wheelset, time=slice(event.start, event.end))
    print(f"gear-mesh torque of wheelset {event.wheelset} in the window: {float(torque.max()) / 1e3:.1f} to "
          f"{float(torque.min()) / 1e3:.1f} kN m")

    for name, function in FIGURES.items():
        path = out / f"{name}.png"
        figure = function(ds)
        figure.savefig(path, dpi=110)
        plt.close(figure)
        print(path)


if __name__ == "__main__":
    try:
        main()
    except ValueError as exc:  # bad input (a scenario or vehicle value): the message, no traceback
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
