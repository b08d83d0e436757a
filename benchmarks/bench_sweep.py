"""Parameter-study throughput: cases per minute with 1 and 2 local workers, and the overhead per
case of a sweep over running the same cases directly with locodyn.run.

The study is the built-in start-up (eu07-startup, 100 s simulated) with N different train masses.
Compile time is reported separately (the first build in this process); then every case is run
directly, in this process, after the warm-up; then the study is swept with each worker count into
a fresh folder. A sweep's time is split into start-up (cluster, workers loading the compiled code)
and the cases (from the first case handed out to the last one finished).

    python benchmarks/bench_sweep.py [--cases 32] [--duration 100] [--repeat 1]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path


def study(cases: int, duration: float | None) -> dict:
    masses = [2.0e5 + k * (1.8e6 - 2.0e5) / max(cases - 1, 1) for k in range(cases)]
    data = {"base": "eu07-startup", "grid": {"train.mass": masses}}
    if duration is not None:
        data["overrides"] = {"duration": duration}
    return data


SPIN = ("import time\nt = time.perf_counter()\ns = 0\nfor i in range(15_000_000):\n    s += i\n"
        "print(time.perf_counter() - t)")


def parallel_capacity() -> float:
    """Throughput of two CPU-bound processes side by side over that of one: 2.0 on two idle
    cores, 1.0 when another job holds one of them. The ceiling of the 2/1-worker ratio now."""
    import subprocess
    import sys

    def spin(count):
        processes = [subprocess.Popen([sys.executable, "-c", SPIN], stdout=subprocess.PIPE, text=True)
                     for _ in range(count)]
        return max(float(p.communicate()[0]) for p in processes)

    one = spin(1)
    return 2.0 * one / spin(2)


def sweep_once(data: dict, workers: int, folder: Path) -> dict:
    from locodyn.batch import sweep

    marks = {}

    def progress(state):
        now = time.perf_counter()
        if state.done == 0:
            marks["first_handed_out"] = now
        if state.done == state.total:
            marks["last_finished"] = now

    started = time.perf_counter()
    result = sweep(data, folder, workers=workers, progress=progress, figures=False)
    finished = time.perf_counter()
    cases = result.summary.sizes["case"]
    assert not result.failed, result.failed
    span = marks["last_finished"] - marks["first_handed_out"]
    return {"workers": workers, "total": finished - started, "start": marks["first_handed_out"] - started,
            "cases": span, "per_case": span / cases, "per_minute": 60.0 * cases / span,
            "simulation": float(result.summary.wall_time.mean()),
            "task": float(result.summary.task_time.mean())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=32)
    parser.add_argument("--duration", type=float, default=None, help="[s] simulated (default: the scenario's)")
    parser.add_argument("--repeat", type=int, default=1, help="sweeps per worker count, alternating")
    args = parser.parse_args()

    import locodyn
    from locodyn.batch import load_study
    from locodyn.results import write_netcdf
    from locodyn.simulation import build, integrate_simulation

    data = study(args.cases, args.duration)
    cases = load_study(data)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}; load average before {os.getloadavg()[0]:.2f}")
    started = time.perf_counter()
    first = build(cases.scenario(1))
    print(f"compile or load from cache (first build in this process): {time.perf_counter() - started:.2f} s "
          f"(compile step {first.compile_time:.2f} s)")
    integrate_simulation(first)  # warm-up

    direct, writing = [], []
    with tempfile.TemporaryDirectory() as scratch:
        for n in range(1, cases.case_count + 1):
            t0 = time.perf_counter()
            ds = locodyn.run(cases.scenario(n))
            t1 = time.perf_counter()
            write_netcdf(ds, Path(scratch) / f"{n}.nc")
            direct.append(t1 - t0)
            writing.append(time.perf_counter() - t1)
    mean_direct = statistics.mean(direct)
    print(f"direct locodyn.run, {cases.case_count} cases in this process: {mean_direct:.3f} s per case "
          f"(median {statistics.median(direct):.3f} s); writing its netCDF file {statistics.mean(writing):.3f} s")

    runs, capacities = [], []
    with tempfile.TemporaryDirectory() as scratch:
        for repeat in range(args.repeat):
            capacities.append(parallel_capacity())
            print(f"two CPU-bound processes side by side: {capacities[-1]:.2f} × the throughput of one")
            for workers in (1, 2):
                runs.append(sweep_once(data, workers, Path(scratch) / f"{workers}-{repeat}"))
                r = runs[-1]
                print(f"sweep, {workers} worker(s): {r['per_minute']:.1f} cases/min "
                      f"({r['per_case']:.3f} s per case; start-up {r['start']:.1f} s, total {r['total']:.1f} s); "
                      f"on the worker per case: task {r['task']:.3f} s, of it integration {r['simulation']:.3f} s")
    capacities.append(parallel_capacity())
    pairs = [runs[k + 1]["per_minute"] / runs[k]["per_minute"] for k in range(0, len(runs), 2)]
    best = {w: max(r["per_minute"] for r in runs if r["workers"] == w) for w in (1, 2)}
    print(f"ratio 2 workers / 1 worker: {', '.join(f'{p:.2f}' for p in pairs)} per pair, best "
          f"{best[2]:.1f} / best {best[1]:.1f} cases/min = {best[2] / best[1]:.2f} (target ≥ 1.7)")
    print(f"meanwhile two CPU-bound processes side by side got {min(capacities):.2f}…{max(capacities):.2f} × "
          f"the throughput of one (2.0 on two idle cores)")
    one = min((r for r in runs if r["workers"] == 1), key=lambda r: r["per_case"])
    print(f"overhead per case over a direct locodyn.run (1 worker, best sweep): "
          f"{one['per_case'] - mean_direct:.3f} s (target ≤ 0.3 s) = handing out and collecting "
          f"{one['per_case'] - one['task']:.3f} s + on the worker {one['task'] - mean_direct:.3f} s "
          f"(writing the case's file, measured directly: {statistics.mean(writing):.3f} s)")
    print(f"load average after {os.getloadavg()[0]:.2f} (1 min), {os.getloadavg()[1]:.2f} (5 min)")


if __name__ == "__main__":
    main()
