"""Cost of the vehicle analyses on a multibody vehicle (straight track, speed held): Manchester
benchmark vehicle 1 by default, the 3-D EU07 with ``--eu07``.

Run:  python benchmarks/bench_analysis.py [--eu07] [--fresh-cache]

Prints the time to prepare the linearisation (assembly, compiled code from the cache or compiled,
the steady state at rest) separately, then after a warm-up: one linearisation + eigenvalues at
30 m/s (target ≤ 1 s for the 3-D EU07), an eigenvalue sweep over 40 speeds 5…83 m/s (≤ 30 s), and
one quasi-static curving point, R = 1200 m, 150 mm cant, 55 m/s (the EU07: 33 m/s) (≤ 2 s), the
assembly of its system included, and a grid of 8 points with the time per point. ``--fresh-cache``
compiles into a new temporary numba cache, so the preparation time is a real compilation.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

if "--fresh-cache" in sys.argv:
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="locodyn-bench-")

import numpy as np  # noqa: E402

from locodyn.analysis.curving import curving  # noqa: E402
from locodyn.analysis.linear import prepare  # noqa: E402
from locodyn.analysis.modes import eigen_sweep, modes_at  # noqa: E402

EU07 = "--eu07" in sys.argv
SCENARIO = (Path(__file__).parent / "eu07-3d-straight.toml" if EU07
            else Path(__file__).parents[1] / "tests" / "data" / "manchester-straight.toml")
CURVING_SPEED = 33.0 if EU07 else 55.0  # [m/s] the EU07's 120 km/h; it is built for 125 km/h
GRID_RADII = [600.0, 1200.0]  # [m]
GRID_SPEEDS = [20.0, 25.0, 28.0, 33.0] if EU07 else [30.0, 40.0, 50.0, 55.0]  # [m/s]


def main():
    print(f"scenario: {SCENARIO.name}")
    started = time.perf_counter()
    linearisation = prepare(SCENARIO)
    print(f"prepare (assembly, compiled code, rest state): {time.perf_counter() - started:.2f} s")
    modes_at(linearisation.at(30.0), linearisation.system)  # warm-up
    started = time.perf_counter()
    model = linearisation.at(30.0)
    values = modes_at(model, linearisation.system)[0]
    print(f"linearisation + eigenvalues at 30 m/s ({model.matrix.shape[0]} states, {values.size} modes "
          f"kept): {time.perf_counter() - started:.3f} s")
    speeds = np.linspace(5.0, 83.0, 40)
    started = time.perf_counter()
    eigen_sweep(linearisation, speeds)
    print(f"eigenvalue sweep over {speeds.size} speeds: {time.perf_counter() - started:.2f} s")
    curving(SCENARIO, [1200.0], [CURVING_SPEED], [0.15])  # warm-up
    started = time.perf_counter()
    curving(SCENARIO, [1200.0], [CURVING_SPEED], [0.15])
    print(f"one curving point (R 1200 m, 150 mm, {CURVING_SPEED:g} m/s), the curving system's "
          f"assembly included: {time.perf_counter() - started:.2f} s")
    started = time.perf_counter()
    grid = curving(SCENARIO, GRID_RADII, GRID_SPEEDS, [0.1])
    elapsed = time.perf_counter() - started
    points = grid.steady_state_found.size
    print(f"curving grid R {GRID_RADII} m × V {GRID_SPEEDS} m/s × 100 mm: {elapsed:.2f} s, "
          f"{elapsed / points:.2f} s per point, {int(grid.steady_state_found.sum())} of {points} "
          f"points with a steady state")


if __name__ == "__main__":
    main()
