"""05 — Wheel–rail contact geometry: S1002 wheels on UIC60 rails, equivalent conicity by EN 15302.

    python examples/05_contact_geometry.py [OUT] [--step MM]

The contact library on its own (no simulation): an EU07 wheelset (wheel radius 0.625 m) with
S1002 profiles on UIC60 rails inclined 1:40, gauge 1435 mm, back-to-back distance 1360 mm.
Writes into OUT (default: a new temporary folder):

    geometry.png    rolling radius difference Δr, contact angles, contact positions on the wheel
                    and roll angle over the lateral displacement (contact jumps, flange contact)
    conicity.png    equivalent conicity tan γe over the amplitude ŷ = 1 … 6 mm (EN 15302)
    en15302_e1.png  the standard's reference case E1 (R-UIC519-A wheels on S-UIC519-A rails,
                    r0 = 0.46 m, gauge 1435.16 mm) against its published conicities with the
                    Annex F tolerance ± min(0.05, 0.5 tan γe)

and prints the tables. ``--step`` sets the contact table's lateral step (default 0.1 mm).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no window

import numpy as np  # noqa: E402

import locodyn  # noqa: E402
from locodyn import contact  # noqa: E402
from locodyn.contact.plots import plot_conicity, plot_contact_geometry  # noqa: E402

AMPLITUDES = np.arange(1, 7) * 1e-3  # [m] ŷ = 1 … 6 mm, as EN 15302 tabulates
MOUNTING = dict(gauge=1.435, flange_back=1.360, rail_inclination=1 / 40)  # [m], [m], [1]
# EN 15302 Annex E, case E1: tan γe at ŷ = 1 … 6 mm (as reproduced by the public B_ECC project,
# the values tests/validation/test_en15302_conicity.py checks against)
E1_REFERENCE = np.array([0.125, 0.155, 0.188, 0.216, 0.254, 0.303])


def arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", nargs="?", type=Path, help="folder for the figures (default: a new temporary one)")
    parser.add_argument("--step", type=float, default=0.1, help="lateral step of the contact table [mm]")
    args = parser.parse_args()
    if not 0.01 <= args.step <= 1.0:
        parser.error(f"--step {args.step}: a step of 0.01 … 1 mm is allowed")
    return args


def main():
    args = arguments()
    out = args.out or Path(tempfile.mkdtemp(prefix="locodyn-05-"))
    out.mkdir(parents=True, exist_ok=True)
    radius = locodyn.load_vehicle("eu07")["wheelset.radius"]  # [m] new EU07 wheels

    count = int(round(10.0 / args.step))
    y = np.linspace(-10e-3, 10e-3, 2 * count + 1)  # [m] lateral displacement, positive left
    table = contact.contact_table("s1002", "uic60", y, wheel_radius=radius, **MOUNTING)
    delta_r = table.rolling_radius_difference()
    angle = table.primary("contact_angle")  # [rad] (left, right) per position
    print(f"S1002 on UIC60 1:40, r0 = {radius} m: rolling radius difference Δr")
    for shown in (1, 2, 4, 6, 8, 10):
        k = int(np.argmin(np.abs(y - shown * 1e-3)))
        print(f"  y = {y[k] * 1e3:5.1f} mm   Δr = {delta_r[k] * 1e3:7.3f} mm   "
              f"contact angle left {np.degrees(angle[k, 0]):5.1f}°")
    flange = y[(y > 0) & (np.degrees(angle[:, 0]) > 45.0)]
    if flange.size:
        print(f"  the left wheel's contact reaches the flange (angle > 45°) at y = {flange[0] * 1e3:.1f} mm")
    figure = plot_contact_geometry(table)
    figure.savefig(out / "geometry.png", dpi=110)
    print(out / "geometry.png")

    tan = contact.equivalent_conicity("s1002", "uic60", AMPLITUDES, wheel_radius=radius, **MOUNTING)
    print("equivalent conicity (EN 15302): " + ", ".join(
        f"{a * 1e3:.0f} mm: {t:.3f}" for a, t in zip(AMPLITUDES, tan)))
    plot_conicity(AMPLITUDES, tan, title="S1002 on UIC60 1:40: gauge 1435 mm, back-to-back 1360 mm, "
                  f"r0 {radius * 1e3:.0f} mm").savefig(out / "conicity.png", dpi=110)
    print(out / "conicity.png")

    e1 = contact.equivalent_conicity("RUIC519A", "SUIC519A", AMPLITUDES, gauge=1.43516, wheel_radius=0.46)
    tolerance = np.minimum(0.05, 0.5 * E1_REFERENCE)
    print("EN 15302 case E1:  ŷ [mm]  computed  standard  |difference| ≤ tolerance")
    for a, t, r, tol in zip(AMPLITUDES, e1, E1_REFERENCE, tolerance):
        print(f"                   {a * 1e3:6.0f}  {t:8.3f}  {r:8.3f}  {abs(t - r):.3f} ≤ {tol:.3f}"
              f"  {'yes' if abs(t - r) <= tol else 'NO'}")
    plot_conicity(AMPLITUDES, e1, reference=E1_REFERENCE, tolerance=tolerance,
                  title="EN 15302 case E1: R-UIC519-A on S-UIC519-A, computed and the standard's "
                        "values with the Annex F tolerance").savefig(out / "en15302_e1.png", dpi=110)
    print(out / "en15302_e1.png")


if __name__ == "__main__":
    try:
        main()
    except ValueError as exc:  # bad input (a scenario or vehicle value): the message, no traceback
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
