"""Jacobian evaluations of the built-in systems: the structured one against a dense one.

For each system: the state count, the right-hand-side evaluations per Jacobian (dense: one per
state plus one; structured: one per colour of the column colouring plus one, quadrature states
such as the energy accumulators having no columns, hub signals having columns of their own) and
µs per Jacobian of both, compiled, after a warm-up, best of the repeats; the largest difference
of each to central differences (step 1e-6 of each state's scale), relative to each row's
largest entry. Also µs per right-hand side.

Usage: python benchmarks/bench_jacobian.py [--repeat N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def best_time(function, repeat, loops):
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        for _ in range(loops):
            function()
        times.append((time.perf_counter() - started) / loops)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    import locodyn

    for name in ("eu07-startup", "eu07-flexible-slip"):
        started = time.perf_counter()
        simulation = locodyn.build(name)
        compile_time = time.perf_counter() - started
        system, compiled, data = simulation.system, simulation.compiled, simulation.userdata
        n = system.state_count
        y = np.zeros(n)
        for hybrid in system.hybrids:
            hybrid.start(y)
        y = system.scales() * np.random.default_rng(1).uniform(0.5, 1.5, n)
        structured, dense, rates = np.zeros((n, n)), np.zeros((n, n)), np.zeros(n)
        module = compiled.module
        compiled.jacobian(0.0, y, rates, structured, data)
        module.dense_jacobian(0.0, y, rates, dense, data)
        rows = ~system.quadrature
        central = np.zeros((n, n))
        up, down = np.zeros(n), np.zeros(n)
        for j, scale in enumerate(system.scales()):
            h = 1e-6 * max(abs(y[j]), scale)
            shifted = y.copy()
            shifted[j] += h
            compiled.rhs(0.0, shifted, up, data)
            shifted[j] -= 2 * h
            compiled.rhs(0.0, shifted, down, data)
            central[:, j] = (up - down) / (2 * h)
        scale = np.abs(central[rows]).max(axis=1, keepdims=True)
        scale[scale == 0.0] = 1.0

        def error(jacobian):
            return (np.abs(jacobian[rows] - central[rows]) / scale).max()

        colours = int(system.colours.max()) + 1
        t_structured = best_time(lambda: compiled.jacobian(0.0, y, rates, structured, data), args.repeat, 200)
        t_dense = best_time(lambda: module.dense_jacobian(0.0, y, rates, dense, data), args.repeat, 200)
        t_rhs = best_time(lambda: compiled.rhs(0.0, y, rates, data), args.repeat, 2000)
        print(f"{name}: {n} states ({int(system.quadrature.sum())} quadratures), build and compile "
              f"or cache load {compile_time:.1f} s")
        print(f"  right-hand side: {t_rhs * 1e6:.2f} µs per call (from Python, binding included)")
        print(f"  dense Jacobian:      {n + 1} evaluations, {t_dense * 1e6:.1f} µs; largest "
              f"difference to central differences {error(dense):.1e} of a row's largest entry")
        print(f"  structured Jacobian: {colours + 1} evaluations ({len(system.hub_slots)} hub "
              f"signals), {t_structured * 1e6:.1f} µs ({t_dense / t_structured:.2f}× faster); "
              f"largest difference {error(structured):.1e}")


if __name__ == "__main__":
    main()
