"""Real-time factor of the 3-D multibody runs, where their time goes, compile time, memory and file size.

Cases (each a built-in scenario, shortened to its own simulated time or to --seconds):
- the 3-D EU07 start-up on straight track with ORE B176 low irregularities, rigid drives (10 s:
  the first second is standstill before the first notch, so a shorter run flatters the figure);
- the same with the flexible drive trains (drivetrain = "flexible", 10 s);
- Manchester vehicle 1 at 55 m/s on ORE B176 high track, with its transient creep and with the
  steady creep option above 10 m/s (2 s each).

Prints for each, after a warm-up run: state count, RHS / Jacobian / event calls, the real-time
factor (simulated / integration wall time, best of --repeat), and the time per RHS, Jacobian and
event call measured on the run's first state, so that their shares of the wall time show; then
the first-run compile time with an empty cache (a fresh process), the cached start (a fresh
process up to the first integration step) and the wall time of a cached `locodyn run`
(interpreter start included), the peak memory and the size of a written result.

Usage: python benchmarks/bench_multibody.py [--seconds S] [--repeat N] [--skip-compile]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

CASES = (  # label, scenario, changes, simulated time [s]
    ("EU07 3-D start-up, ORE low, rigid drives", "eu07-3d-startup", {}, 10.0),
    ("EU07 3-D start-up, ORE low, flexible drives", "eu07-3d-startup", {"drivetrain": "flexible"},
     10.0),
    ("Manchester 1, 55 m/s, ORE high", "manchester-1-straight", {}, 2.0),
    ("Manchester 1, the same with steady creep above 10 m/s (an option)", "manchester-1-straight",
     {"overrides": {"wheel_rail.steady_creep_speed": 10.0}}, 2.0),
)


def scenario(name: str, seconds: float, changes: dict) -> dict:
    import tomllib

    from locodyn.scenario import builtin_scenarios

    data = tomllib.loads(builtin_scenarios()[name].read_text(encoding="utf-8"))
    data.update(changes, duration=seconds)
    return data


def per_call(simulation, repeat: int = 2000) -> tuple[float, float, float]:
    """[µs] per RHS, Jacobian and event-function call at the first state."""
    from locodyn.solver.segments import readonly

    compiled, data = simulation.compiled, simulation.userdata
    y = readonly(simulation.initial.copy())  # as the integrator passes it: the same compiled code
    n = y.size
    dydt = np.zeros(n)
    started = time.perf_counter()
    for _ in range(repeat):
        compiled.rhs(0.0, y, dydt, data)
    rhs = (time.perf_counter() - started) / repeat
    jacobian = np.zeros((n, n))
    rates = readonly(dydt)
    compiled.jacobian(0.0, y, rates, jacobian, data)
    started = time.perf_counter()
    for _ in range(repeat // 20):
        compiled.jacobian(0.0, y, rates, jacobian, data)
    jac = (time.perf_counter() - started) / (repeat // 20)
    events = np.zeros(max(len(simulation.system.event_directions), 1))
    compiled.events(0.0, y, events, data)
    started = time.perf_counter()
    for _ in range(repeat):
        compiled.events(0.0, y, events, data)
    event = (time.perf_counter() - started) / repeat
    return rhs * 1e6, jac * 1e6, event * 1e6


def bench_case(label: str, name: str, changes: dict, seconds: float, repeat: int) -> None:
    import locodyn
    from locodyn.simulation import integrate_simulation

    data = scenario(name, seconds, changes)
    simulation = locodyn.build(data)
    integrate_simulation(simulation)  # warm-up
    walls, result = [], None
    for _ in range(repeat):
        result = integrate_simulation(simulation)
        walls.append(result.attrs["wall_time"])
    a = result.attrs
    best = min(walls)
    rhs, jac, event = per_call(simulation)
    rhs_calls, jac_calls = int(a["rhs_evaluations"]), int(a["jacobian_evaluations"])
    print(f"{label}: {seconds:g} s simulated, {a['state_count']} states, complete {a['complete']}")
    print(f"  real-time factor {seconds / best:.2f} (best of {repeat}; integration {best:.2f} s)")
    print(f"  calls: RHS {rhs_calls}, Jacobian {jac_calls}; per call RHS {rhs:.1f} µs, Jacobian "
          f"{jac:.0f} µs, events {event:.1f} µs")
    print(f"  time: RHS {rhs_calls * rhs * 1e-6:.2f} s, Jacobian {jac_calls * jac * 1e-6:.2f} s, events "
          f"about {rhs_calls * event * 1e-6:.2f} s (one per step or so), the rest in the integrator "
          f"({'sparse' if simulation.sparsity() is not None else 'dense'} LU of the iteration matrix, "
          f"step control)")


FIRST_RUN = """
import time, sys
started = time.perf_counter()
import locodyn, tomllib
from locodyn.scenario import builtin_scenarios
data = tomllib.loads(builtin_scenarios()["eu07-3d-startup"].read_text())
data["duration"] = 0.5
locodyn.run(data)
print(time.perf_counter() - started)
"""


CACHED_START = """
import time, tomllib
import locodyn.cli.simulation, locodyn.simulation
from locodyn.scenario import builtin_scenarios
data = tomllib.loads(builtin_scenarios()[{name!r}].read_text())
data["duration"] = 0.01
locodyn.simulation.build(data)
print(time.time())
"""


def cached_start(name: str) -> float:
    """[s] from launching the interpreter to a built 3-D system ready to integrate, compile
    cache warm (what `locodyn run` does before its first step; the process's exit not counted),
    best of three fresh processes."""
    walls = []
    for _ in range(3):
        started = time.time()
        out = subprocess.run([sys.executable, "-c", CACHED_START.format(name=name)], check=True,
                             capture_output=True, text=True)
        walls.append(float(out.stdout.split()[-1]) - started)
    return min(walls)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=None,
                        help="simulated time of every case [s] (default: each case's own)")
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--skip-compile", action="store_true", help="skip the empty-cache first run")
    args = parser.parse_args()
    for label, name, changes, seconds in CASES:
        bench_case(label, name, changes, args.seconds or seconds, args.repeat)

    for name in ("eu07-3d-startup", "manchester-1-straight"):
        print(f"cached start of `locodyn run {name}` (interpreter start, imports, assembly, cached "
              f"code, start state): {cached_start(name):.2f} s")
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "run.nc")
        started = time.perf_counter()
        subprocess.run([sys.executable, "-m", "locodyn", "run", "manchester-1-straight", "--out", out,
                        "--quiet"], check=False, capture_output=True)
        print(f"cached `locodyn run manchester-1-straight` (10 s simulated), interpreter start "
              f"included: {time.perf_counter() - started:.1f} s")
        size = os.path.getsize(out) / 1e6 if os.path.exists(out) else float("nan")
        print(f"its result file: {size:.1f} MB (compressed netCDF-4)")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak memory of this process: {peak:.0f} MB")
    if not args.skip_compile:
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache)
            out = subprocess.run([sys.executable, "-c", FIRST_RUN], env=env, capture_output=True, text=True)
            lines = out.stdout.strip().splitlines()
            print(f"first run with an empty compile cache (0.5 s of the 3-D start-up): "
                  f"{lines[-1] if lines else out.stderr[-300:]} s")


if __name__ == "__main__":
    main()
