"""Cost of the durability analysis: rainflow + Miner damage of 10⁶ samples, and a run report.

Run:  python benchmarks/bench_durability.py [--repeat N]

Prints, after a warm-up:
- rainflow cycles + Miner damage of 10⁶ samples (target ≤ 1 s) for two histories: a drive-train
  torque like a simulated one (a notching program with a 20 Hz torsional oscillation and a little
  noise, 2 ms sampling, about 2000 s) and white noise (the worst case: two thirds of the samples are
  reversals); beside each, ``rainflow.extract_cycles`` called directly on the raw samples;
- ``locodyn.report.write_report`` of the 100 s default start-up (eu07-startup; target ≤ 10 s),
  with the figures, and the same with a durability table of a one-entry duty.
Nothing here is compiled by numba, so there is no compile time to report.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import rainflow

from locodyn.durability.damage import cycles_damage
from locodyn.fatigue.schema import validate
from locodyn.fatigue.sn import SNCurve
from locodyn.durability.spectra import rainflow_cycles

SAMPLES = 1_000_000


def best_of(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times), float(np.median(times))


def histories():
    rng = np.random.default_rng(1)
    t = np.arange(SAMPLES) * 2e-3
    program = 20e3 + 15e3 * np.sign(np.sin(2 * np.pi * t / 60.0))
    torque = program + 3e3 * np.sin(2 * np.pi * 20.0 * t) * np.exp(-((t % 30.0) / 3.0)) + 50.0 * rng.normal(size=SAMPLES)
    return {"drive-train torque": torque, "white noise": 1e4 * rng.normal(size=SAMPLES)}


def curve():
    v = lambda x, u="1": {"value": x, "units": u, "source": "benchmark"}  # noqa: E731
    return validate(SNCurve, {"measure": "amplitude", "units": "N m", "slope": v(5.0), "knee_cycles": v(2e6),
                              "knee_level": v(1e4, "N m"), "slope_after_knee": v(9.0)}, "curve")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    sn = curve()
    print(f"rainflow + Miner damage of {SAMPLES:,} samples (best / median of {args.repeat}):")
    for name, history in histories().items():
        def ours():
            return cycles_damage(rainflow_cycles(history), sn)

        ours()  # warm-up
        best, median = best_of(ours, args.repeat)
        direct, _ = best_of(lambda: list(rainflow.extract_cycles(history)), args.repeat)
        cycles = len(rainflow_cycles(history).range)
        print(f"  {name:20s} {best:6.3f} s / {median:6.3f} s   ({cycles:,} cycles; "
              f"rainflow.extract_cycles alone on the raw samples {direct:.3f} s)")

    import locodyn
    from locodyn.report import write_report
    from locodyn.results import write_netcdf

    folder = Path(tempfile.mkdtemp(prefix="locodyn-bench-"))
    results = write_netcdf(locodyn.run("eu07-startup"), folder / "startup.nc")
    (folder / "duty.toml").write_text('km_per_year = 150000.0\ndamage_fraction = 0.5\nreference_interval = 720000.0\n'
                                      '[[entries]]\nresults = "startup.nc"\nper_1000_km = 40.0\n', encoding="utf-8")
    write_report(results, folder / "warm.html")  # warm-up: imports, fonts, caches
    best, median = best_of(lambda: write_report(results, folder / "report.html"), args.repeat)
    size = (folder / "report.html").stat().st_size / 1e6
    print(f"report of the 100 s start-up (10 001 samples): {best:.2f} s best, {median:.2f} s median, {size:.2f} MB")
    best, median = best_of(lambda: write_report(results, folder / "with.html", duty=folder / "duty.toml"), args.repeat)
    print(f"  with --durability (one-entry duty):           {best:.2f} s best, {median:.2f} s median")


if __name__ == "__main__":
    main()
