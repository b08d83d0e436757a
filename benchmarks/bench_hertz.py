"""Hertz normal contact: µs per call of the compiled kernels against the exact hertz().

Run: python benchmarks/bench_hertz.py [--repeat N] [--cold]

``--cold`` points numba's cache at an empty folder first, so the first calls compile.

Inputs: 1024 contacts cycled through, curvature sums of wheel–rail contacts (rolling 2.0–2.4 1/m,
lateral 0.5–80 1/m, either one the larger), forces 1–200 kN, approaches 10–150 µm; 10⁶ calls per
timed loop inside an ``@njit`` function (what the right-hand side does), best of ``--repeat``.
The same loop without the kernel call is timed too and subtracted (``net``).
"""

from __future__ import annotations

import argparse
import atexit
import os
import shutil
import sys
import tempfile
import time

if "--cold" in sys.argv:  # before numba is imported, which reads the variable once
    _CACHE = tempfile.mkdtemp(prefix="locodyn-bench-hertz-")
    atexit.register(shutil.rmtree, _CACHE, ignore_errors=True)
    os.environ["NUMBA_CACHE_DIR"] = _CACHE

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from locodyn.contact import hertz as hertz_function  # noqa: E402
from locodyn.contact.hertz import (  # noqa: E402
    e_star_of,
    hertz_from_approach_kernel,
    hertz_kernel,
    hertz_stiffness_kernel,
    hertz_table,
)

G, NU = 82e9, 0.28
CALLS = 1_000_000


@njit(cache=True)
def _loop_force(force, kx, ky, e_star, table, calls):
    total = 0.0
    n = force.size
    for i in range(calls):
        j = i % n
        a, b, delta = hertz_kernel(force[j], kx[j], ky[j], e_star, table)
        total += a + b + delta
    return total


@njit(cache=True)
def _loop_approach(approach, kx, ky, e_star, table, calls):
    total = 0.0
    n = approach.size
    for i in range(calls):
        j = i % n
        force, a, b = hertz_from_approach_kernel(approach[j], kx[j], ky[j], e_star, table)
        total += force + a + b
    return total


@njit(cache=True)
def _loop_stiffness(approach, kx, ky, e_star, table, calls):
    total = 0.0
    n = approach.size
    for i in range(calls):
        j = i % n
        total += hertz_stiffness_kernel(kx[j], ky[j], e_star, table)
    return total


@njit(cache=True)
def _loop_empty(values, kx, ky, e_star, table, calls):
    """The loop's own cost: the same reads, no kernel."""
    total = 0.0
    n = values.size
    for i in range(calls):
        j = i % n
        total += values[j] + kx[j] + ky[j]
    return total


def best_of(function, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        function()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--cold", action="store_true", help="compile into an empty numba cache")
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    count = 1024
    rolling = rng.uniform(2.0, 2.4, count)
    lateral = np.exp(rng.uniform(np.log(0.5), np.log(80.0), count))
    force = np.exp(rng.uniform(np.log(1e3), np.log(200e3), count))
    approach = rng.uniform(10e-6, 150e-6, count)
    e_star = e_star_of(G, NU)

    t0 = time.perf_counter()
    table = hertz_table()
    t_table = time.perf_counter() - t0
    loops = {"hertz_kernel (force in)": (_loop_force, force),
             "hertz_from_approach_kernel": (_loop_approach, approach),
             "hertz_stiffness_kernel": (_loop_stiffness, approach),
             "loop alone": (_loop_empty, approach)}
    t0 = time.perf_counter()
    for loop, values in loops.values():
        loop(values, rolling, lateral, e_star, table, 10)
    t_first = time.perf_counter() - t0
    state = "compiled into an empty cache" if args.cold else "compiled or loaded from the cache"
    print(f"table build (first hertz_table()):        {t_table * 1e3:.1f} ms, "
          f"{table.coefficients.nbytes / 1024:.0f} kB")
    print(f"first calls of the four loops ({state}): {t_first:.2f} s")

    results = {}
    for name, (loop, values) in loops.items():
        results[name] = best_of(
            lambda loop=loop, values=values: loop(values, rolling, lateral, e_star, table, CALLS),
            args.repeat)
    empty = results["loop alone"][0] / CALLS * 1e6
    print(f"compiled loop of {CALLS:,} calls, best / median of {args.repeat}:")
    for name, (best, median) in results.items():
        per, per_median = best / CALLS * 1e6, median / CALLS * 1e6
        net = "" if name == "loop alone" else f"  (net {per - empty:.4f} µs)"
        print(f"  {name:28s} {per:.4f} / {per_median:.4f} µs per call{net}")
    per_evaluation = 16 * (results["hertz_from_approach_kernel"][0] / CALLS * 1e6 - empty)
    print(f"16 contacts (4 wheelsets x 2 wheels x 2 points) per evaluation: "
          f"{per_evaluation:.2f} µs net")

    n_py = count
    hertz_function(force[0], rolling[0], lateral[0], G, NU)
    best, median = best_of(lambda: [hertz_function(force[j], rolling[j], lateral[j], G, NU)
                                    for j in range(n_py)], args.repeat)
    print(f"hertz() from Python, one contact:          {best / n_py * 1e6:.1f} / "
          f"{median / n_py * 1e6:.1f} µs per call")
    best, median = best_of(lambda: [hertz_kernel(force[j], rolling[j], lateral[j], e_star, table)
                                    for j in range(n_py)], args.repeat)
    print(f"hertz_kernel from Python (dispatch):       {best / n_py * 1e6:.2f} / "
          f"{median / n_py * 1e6:.2f} µs per call")


if __name__ == "__main__":
    main()
