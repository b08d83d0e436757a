"""Real-time factor of the default EU07 start-up with the flexible drive train on all wheelsets.

The built-in default scenario with ``drivetrain = "flexible"`` (reduced hybrid FE model per
wheelset, default cut-off frequency). Prints the state count, the warm-up (compile) time and the
best and median real-time factor of the integration over warm runs.

With ``--calls``: instead, µs per call of the compiled functions the integrator calls — right-hand
side, Jacobian, event function — and of the sampling of one output row, for the flexible
start-up on the wet rail (``eu07-flexible-slip``) at the state its run ends in (every mode
excited, the controller in its last position). Each figure is the best of the repeats of a loop
of calls from Python, and the same loop over a compiled function that does nothing with the same
arguments is printed too: the difference is the compiled work, the rest the call itself.
``--save FILE`` keeps that state and the functions' values (``.npz``), ``--compare FILE`` prints
the largest differences to such a file (written by another revision of the code).

Usage: python benchmarks/bench_flexible.py [--repeat N] [--max-frequency HZ]
       python benchmarks/bench_flexible.py --calls [--repeat N] [--save FILE | --compare FILE]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


def realtime(args) -> None:
    import locodyn
    from locodyn.scenario import load_scenario

    scenario, _ = load_scenario("eu07-startup")
    options = {} if args.max_frequency is None else {"max_frequency": args.max_frequency}
    scenario = scenario.model_copy(update={
        "drivetrain": "flexible",
        "drivetrain_options": scenario.drivetrain_options.model_copy(update=options),
    })
    started = time.perf_counter()
    ds = locodyn.run(scenario)
    first = time.perf_counter() - started
    walls = []
    for _ in range(args.repeat):
        ds = locodyn.run(scenario)
        walls.append(ds.attrs["wall_time"])
    simulated = float(ds.time[-1])
    walls.sort()
    modes = sum(1 for v in ds.data_vars if v.startswith("drivetrain_"))
    print(f"flexible drive train, cut-off {scenario.drivetrain_options.max_frequency:g} Hz; "
          f"{simulated:.0f} s simulated; {modes} pair outputs per wheelset")
    print(f"first run (compile or cache load + run): {first:.1f} s")
    print(f"integration wall time: best {walls[0]:.2f} s, median {walls[len(walls) // 2]:.2f} s")
    print(f"real-time factor: {simulated / walls[0]:.1f} (best), "
          f"{simulated / walls[len(walls) // 2]:.1f} (median)")


def best_time(function, repeat, loops):
    """[s] per call, best of ``repeat`` loops of ``loops`` calls."""
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        for _ in range(loops):
            function()
        times.append((time.perf_counter() - started) / loops)
    return min(times)


def calls(args) -> None:
    from numba import njit

    import locodyn
    from locodyn.simulation import _integrate

    started = time.perf_counter()
    simulation = locodyn.build("eu07-flexible-slip")
    print(f"build (compile or cache load): {time.perf_counter() - started:.1f} s")
    result = _integrate(simulation)  # the tables stay as the run leaves them
    system, compiled, data = simulation.system, simulation.compiled, simulation.userdata
    y = np.array(result.final_state)
    t = float(result.end_time)
    n = system.state_count
    rates, jac = np.zeros(n), np.zeros((n, n))
    g = np.zeros(len(system.event_directions))
    columns = system.output_indices.size
    out = np.zeros((1, columns))
    states = y[None, :].copy()
    times = np.array([t])

    @njit
    def nothing3(t, y, dydt, u):
        pass

    @njit
    def nothing4(t, y, yp, J, u):
        pass

    @njit
    def nothing5(times, states, u, out, first):
        pass

    compiled.rhs(t, y, rates, data)
    compiled.jacobian(t, y, rates, jac, data)
    compiled.events(t, y, g, data)
    compiled.sample(times, states, data, out, 0)
    nothing3(t, y, rates, data)
    nothing4(t, y, rates, jac, data)
    nothing5(times, states, data, out, 0)
    if args.save:
        np.savez(args.save, y=y, t=t, rates=rates, jacobian=jac, events=g, sample=out[0])
    if args.compare:
        old = np.load(args.compare)
        if not np.array_equal(old["y"], y):
            print(f"note: the run ends in another state (largest difference "
                  f"{np.abs(old['y'] - y).max():.3g}); the values below are at this run's state")
        rows = ~system.quadrature
        scale = np.abs(old["jacobian"][rows]).max(axis=1, keepdims=True)
        scale[scale == 0.0] = 1.0
        print(f"largest difference to {args.compare}: rates "
              f"{np.abs(old['rates'] - rates).max() / np.abs(old['rates']).max():.2e} "
              f"(of the largest rate), Jacobian "
              f"{(np.abs(old['jacobian'][rows] - jac[rows]) / scale).max():.2e} (of each row's "
              f"largest entry), events {np.abs(old['events'] - g).max():.2e}, sample "
              f"{(np.abs(old['sample'] - out[0]) / np.maximum(np.abs(old['sample']), 1e-30)).max():.2e}"
              " (relative)")
    figures = {
        "right-hand side": (lambda: compiled.rhs(t, y, rates, data),
                            lambda: nothing3(t, y, rates, data), 5000),
        "Jacobian": (lambda: compiled.jacobian(t, y, rates, jac, data),
                     lambda: nothing4(t, y, rates, jac, data), 200),
        "event function": (lambda: compiled.events(t, y, g, data),
                           lambda: nothing3(t, y, g, data), 5000),
        "sample (one row)": (lambda: compiled.sample(times, states, data, out, 0),
                             lambda: nothing5(times, states, data, out, 0), 2000),
    }
    print(f"eu07-flexible-slip at t = {t:.3f} s: {n} states, {int(system.colours.max()) + 1} "
          f"colours of the finite-difference Jacobian; load average "
          f"{', '.join(f'{v:.2f}' for v in os.getloadavg())}")
    for name, (function, empty, loops) in figures.items():
        used = best_time(function, args.repeat, loops)
        call = best_time(empty, args.repeat, loops)
        print(f"  {name:17s} {used * 1e6:8.2f} µs per call from Python, {call * 1e6:5.2f} µs of it "
              f"the call itself: {(used - call) * 1e6:8.2f} µs compiled")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--max-frequency", type=float, default=None)
    parser.add_argument("--calls", action="store_true",
                        help="µs per call of the compiled functions instead of the real-time factor")
    parser.add_argument("--save", help="with --calls: keep the state and the values here (.npz)")
    parser.add_argument("--compare", help="with --calls: differences to a file of --save")
    args = parser.parse_args()
    if args.calls:
        calls(args)
    else:
        realtime(args)


if __name__ == "__main__":
    main()
