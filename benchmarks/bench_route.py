"""A run over a route with the longitudinal model: real-time factor and peak memory.

Prints:
- the built-in 50 km freight run (eu07-freight-hilly: 2000 t, a driver, substations): simulated
  time, wall time of the integration and real-time factor (best of warm runs; compile time apart);
- peak resident memory of a process that streams a long run at 10 ms output to a netCDF file
  (`locodyn.run_to_netcdf`), for two durations: memory stays bounded whatever the duration;
  the long run is the 2000 t freight train notched up and running on level track for the whole
  duration (a route is driven to its end sooner), ~190 result columns;
- for comparison, the shorter duration held in memory (`locodyn.run`).

Usage: python benchmarks/bench_route.py [--repeat N] [--long SECONDS] [--interval SECONDS]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time

MEASURE = """
import json, resource, sys, time
import locodyn
data, stream, out = json.loads(sys.argv[1]), sys.argv[2] == "1", sys.argv[3]
simulation = locodyn.build(data)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
started = time.perf_counter()
if stream:
    locodyn.run_to_netcdf(simulation, out)
    import xarray as xr
    with xr.open_dataset(out) as ds:
        simulated, rows, complete = float(ds.time[-1]), ds.sizes["time"], int(ds.attrs["complete"])
else:
    ds = locodyn.run(simulation)
    simulated, rows, complete = float(ds.time[-1]), ds.sizes["time"], int(ds.attrs["complete"])
wall = time.perf_counter() - started
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"simulated": simulated, "rows": rows, "wall": wall, "complete": complete,
                  "peak_mb": peak / 1024, "after_build_mb": before / 1024}))
"""


LONG_RUN = {"output_interval": 0.01, "train": {"mass": 2.0e6, "type": "freight-loaded"},
            "program": {"mode": "automatic", "current_limit": 480.0, "final_position": 43,
                        "field_weakening": 6}}


def measure(duration, stream):
    with tempfile.TemporaryDirectory() as folder:
        out = subprocess.run([sys.executable, "-c", MEASURE, json.dumps({**LONG_RUN, "duration": duration}),
                              "1" if stream else "0", f"{folder}/run.nc"],
                             check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--long", type=float, default=7200.0, help="[s] the long run's duration")
    parser.add_argument("--interval", type=float, default=None,
                        help="[s] output interval of the route run (default the scenario's, 0.1 s)")
    args = parser.parse_args()

    import locodyn

    started = time.perf_counter()
    scenario = "eu07-freight-hilly"
    if args.interval is not None:
        import tomllib
        from importlib import resources

        text = (resources.files("locodyn") / "data" / "scenarios" / f"{scenario}.toml").read_text()
        scenario = tomllib.loads(text) | {"output_interval": args.interval}
    simulation = locodyn.build(scenario)  # compile or load the cache
    print(f"build (assembly, compile or cache load, warm-up): {time.perf_counter() - started:.1f} s")
    walls = []
    for _ in range(args.repeat):
        ds = locodyn.run(simulation)
        walls.append(ds.attrs["wall_time"])
    simulated = float(ds.time[-1])
    best = min(walls)
    print(f"eu07-freight-hilly: {float(ds.distance[-1]) / 1e3:.1f} km in {simulated:.0f} s simulated "
          f"(complete = {ds.attrs['complete']}), {ds.sizes['time']} samples at "
          f"{float(ds.time[1] - ds.time[0]):g} s")
    print(f"integration wall time: best {best:.2f} s, median {sorted(walls)[len(walls) // 2]:.2f} s")
    print(f"real-time factor: {simulated / best:.0f} (best), "
          f"{simulated / sorted(walls)[len(walls) // 2]:.0f} (median)")

    short = args.long / 4
    for duration, stream in ((short, False), (short, True), (args.long, True)):
        m = measure(duration, stream)
        how = "streamed to netCDF" if stream else "held in memory   "
        print(f"{duration:6.0f} s at 10 ms output, {how}: {m['rows']} rows, simulated "
              f"{m['simulated']:.0f} s (complete = {m['complete']}), wall {m['wall']:.1f} s, "
              f"peak RSS {m['peak_mb']:.0f} MB (after build {m['after_build_mb']:.0f} MB)")


if __name__ == "__main__":
    main()
