"""01 — The EU07 start-up from standstill with a 400 t train: the paper's Figs 7–10, 12 and 14.

    python examples/01_startup.py [OUT] [--duration S]

Runs the built-in scenario ``eu07-startup`` (automatic notching at 480 A through the series
positions 1–28, series-parallel 29–43 and six field-weakening steps, dry rail) and writes into
the folder OUT (default: a new temporary folder):

    program.png          controller position, field-weakening step, line breaker   (Fig. 7)
    speed.png            locomotive and train speed, each wheelset's slip speed     (Fig. 8)
    currents.png         armature and field currents, line current                  (Fig. 9)
    motor_torque.png     electromagnetic torque of each motor                       (Fig. 10)
    contact_forces.png   longitudinal and normal contact force per wheelset         (Fig. 12)
    traction_torque.png  contact force times rolling radius per wheel               (Fig. 14)

and prints the run's summary and what the figures show. ``--duration`` shortens the run (the
scenario's own is 100 s): at 20 s the series-parallel transition (about 15.7 s) is included.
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
from locodyn.scenario import load_scenario  # noqa: E402
from locodyn.summary import format_summary  # noqa: E402

FIGURES = {
    "program": (plots.plot_program, "Fig. 7"),
    "speed": (plots.plot_speed, "Fig. 8"),
    "currents": (plots.plot_currents, "Fig. 9"),
    "motor_torque": (plots.plot_motor_torque, "Fig. 10"),
    "contact_forces": (plots.plot_contact_forces, "Fig. 12"),
    "traction_torque": (plots.plot_traction_torque, "Fig. 14"),
}


def arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", nargs="?", type=Path, help="folder for the figures (default: a new temporary one)")
    parser.add_argument("--duration", type=float, help="simulated time [s] (default: the scenario's, 100 s)")
    return parser.parse_args()


def main():
    args = arguments()
    out = args.out or Path(tempfile.mkdtemp(prefix="locodyn-01-"))
    out.mkdir(parents=True, exist_ok=True)

    scenario, _ = load_scenario("eu07-startup")
    data = scenario.model_dump()            # the scenario as a dict: change any key, then run it
    if args.duration is not None:
        data["duration"] = args.duration
    ds = locodyn.run(data)                  # checked like a scenario file before it runs

    print(format_summary(ds))
    limit = scenario.program.current_limit
    time = ds.time.values
    parallel = time[ds.controller_position.values >= 29]
    current = ds.armature_current.sel(motor="S1").values
    reached = time[current >= limit]
    if reached.size:
        end = parallel[0] if parallel.size else time[-1]
        notching = current[(time >= reached[0]) & (time < end)]
        print(f"\nseries positions 1-28: from t = {reached[0]:.1f} s the motor current saw-tooths between "
              f"{notching.min():.0f} and {notching.max():.0f} A (a step whenever it falls below {limit:.0f} A)")
    if parallel.size:
        line = ds.line_current.sel(time=slice(parallel[0], parallel[0] + 2.0))
        print(f"series-parallel from t = {parallel[0]:.1f} s: line current up to {float(line.max()):.0f} A "
              f"(two branches)")
    effort = ds.contact_force_longitudinal.sum(["wheelset", "side"])
    print(f"tractive effort peak {float(effort.max()) / 1e3:.0f} kN; speed {float(ds.speed[-1]) * 3.6:.1f} km/h "
          f"at t = {float(ds.time[-1]):.0f} s")

    for name, (function, figure) in FIGURES.items():
        path = out / f"{name}.png"
        figure_ = function(ds)
        figure_.savefig(path, dpi=110)
        plt.close(figure_)
        print(f"{path}  (paper {figure})")


if __name__ == "__main__":
    try:
        main()
    except ValueError as exc:  # bad input (a scenario or vehicle value): the message, no traceback
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
