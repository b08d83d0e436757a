"""Results and speed against a previous revision, side by side on this machine.

Installs the given git revision of locodyn into a temporary virtual environment, then runs each
built-in scenario alternately in the previous and in the current installation (one process per
run, a warm-up run first in each, so compiling is not timed) and prints, per scenario:

- events: the same sequence, and the largest shift of an event time (exact times, taken from the
  controller's log before rounding);
- speed and distance: the largest difference at any output time, relative to the run's largest
  value;
- currents, motor torques, creep forces and gear-mesh torque: the largest difference away from
  the events (50 ms either side) and overall;
- the real-time factor of each pair of runs (with --runs K, the best of K runs in each process)
  and the ratio current/previous, pair by pair;
- speed and distance of the current code at a tenfold tighter rtol against its own run: the
  integration error, the yardstick for the differences.

Usage: python benchmarks/compare_previous.py [--revision REV] [--pairs N] [--runs K] [--scenarios A,B]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HARNESS = r"""
import json, sys
import numpy as np
import locodyn
from locodyn.traction import controller as _controller

made = []
_original = _controller.Controller.__post_init__
def _recording(self):
    _original(self)
    made.append(self)
_controller.Controller.__post_init__ = _recording

name, target, runs = sys.argv[1], sys.argv[2], int(sys.argv[3])
if len(sys.argv) > 4:                # a tighter tolerance: rtol divided by argv[4]
    import tomllib
    from locodyn.scenario import builtin_scenarios, parse_scenario
    data = tomllib.loads(builtin_scenarios()[name].read_text(encoding="utf-8"))
    data.setdefault("solver", {})["rtol"] = parse_scenario(data).solver.rtol / float(sys.argv[4])
    name = data
locodyn.run(name)                    # warm-up: compile or load the cache
walls = []
for _ in range(runs):                # the best of several runs: less of the machine's noise
    made.clear()
    ds = locodyn.run(name)
    walls.append(ds.attrs["wall_time"])
variables = ["speed", "distance", "armature_current", "motor_torque", "contact_force_longitudinal",
             "gear_mesh_torque", "line_current"]
np.savez(target, time=ds.time.values, events=np.array([t for t, _ in made[-1].log]),
         names=np.array([what for _, what in made[-1].log]),
         **{v: ds[v].values for v in variables if v in ds})
print(json.dumps({"wall_time": min(walls), "simulated": float(ds.time[-1])}))
"""

VARIABLES = ("armature_current", "motor_torque", "contact_force_longitudinal", "gear_mesh_torque",
             "line_current")


def install(revision: str, folder: Path) -> Path:
    """A virtual environment with ``revision`` of this repository installed; its python."""
    source = folder / "source"
    source.mkdir()
    root = Path(__file__).resolve().parents[1]
    archive = subprocess.run(["git", "-C", str(root), "archive", revision], check=True,
                             capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(source)], input=archive, check=True)
    venv = folder / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "-q", str(source)], check=True)
    return python


def run(python: str, scenario: str, target: Path, cache: Path, tighter: float | None = None,
        runs: int = 1) -> dict:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    extra = [] if tighter is None else [str(tighter)]
    out = subprocess.run([python, "-c", HARNESS, scenario, str(target), str(runs), *extra], check=True,
                         capture_output=True, text=True, env=env, cwd=target.parent)
    return json.loads(out.stdout.strip().splitlines()[-1])


def compare(previous: dict, current: dict) -> list[str]:
    lines = []
    same = list(previous["names"]) == list(current["names"])
    shift = np.max(np.abs(previous["events"] - current["events"])) if same else np.nan
    lines.append(f"  events: {len(current['events'])}, same sequence: {same}, largest shift "
                 f"{shift * 1e3:.3f} ms")
    for name in ("speed", "distance"):
        scale = np.abs(previous[name]).max()
        lines.append(f"  {name}: largest difference {np.abs(previous[name] - current[name]).max():.3e} "
                     f"({np.abs(previous[name] - current[name]).max() / scale:.2e} of its largest value)")
    time = current["time"]
    away = np.ones(time.size, bool)
    for t in np.concatenate([previous["events"], current["events"]]):
        away &= np.abs(time - t) > 0.05
    for name in VARIABLES:
        if name not in previous or name not in current:
            continue
        difference = np.abs(previous[name] - current[name]).reshape(time.size, -1).max(axis=1)
        scale = np.abs(previous[name]).max()
        lines.append(f"  {name}: away from events {difference[away].max():.3g}, overall "
                     f"{difference.max():.3g} (scale {scale:.4g})")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--revision", default="8f19e15", help="git revision to compare against")
    parser.add_argument("--pairs", type=int, default=5, help="pairs of timed runs per scenario")
    parser.add_argument("--runs", type=int, default=1,
                        help="timed runs in each process of a pair, the best one counted")
    parser.add_argument("--scenarios", default="eu07-startup,eu07-heavy-wet,eu07-flexible-slip")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="locodyn-previous-") as folder:
        folder = Path(folder)
        previous_python = install(args.revision, folder)
        current_python = sys.executable
        for scenario in args.scenarios.split(","):
            print(f"{scenario}:")
            factors = {"previous": [], "current": []}
            saved = {}
            for pair in range(args.pairs):
                for label, python in (("previous", previous_python), ("current", current_python)):
                    target = folder / f"{label}-{scenario}.npz"
                    timing = run(str(python), scenario, target, folder / f"cache-{label}",
                                 runs=args.runs)
                    factors[label].append(timing["simulated"] / timing["wall_time"])
                    if pair == 0:
                        with np.load(target) as data:
                            saved[label] = {k: data[k] for k in data.files}
            for line in compare(saved["previous"], saved["current"]):
                print(line)
            # the yardstick for the differences: the current code against itself at rtol / 10
            target = folder / f"tight-{scenario}.npz"
            run(str(current_python), scenario, target, folder / "cache-current", tighter=10.0)
            with np.load(target) as data:
                tight = {k: data[k] for k in data.files}
            for name in ("speed", "distance"):
                if tight[name].shape != saved["current"][name].shape:
                    continue
                error = np.abs(tight[name] - saved["current"][name]).max()
                print(f"  {name} at rtol / 10 against the current run: largest difference {error:.3e} "
                      f"({error / np.abs(saved['current'][name]).max():.2e} of its largest value), "
                      f"the integration error the differences above compare with")
            ratios = np.array(factors["current"]) / np.array(factors["previous"])
            print(f"  real-time factor previous: {', '.join(f'{f:.3g}' for f in factors['previous'])}")
            print(f"  real-time factor current:  {', '.join(f'{f:.3g}' for f in factors['current'])}")
            print(f"  ratio current/previous pair by pair: {', '.join(f'{r:.2f}' for r in ratios)}; "
                  f"median {np.median(ratios):.2f}, best-to-best "
                  f"{max(factors['current']) / max(factors['previous']):.2f}")


if __name__ == "__main__":
    main()
