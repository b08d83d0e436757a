"""Where a 3-D run's integration steps come from: their sizes and the states that limit them.

For a built-in scenario shortened to --seconds, after a warm-up run: the number of steps, the
step sizes (percentiles), the share of steps within 0.3 ms of a contact point touching down or
lifting off, and which states limit the steps. The steps are read from the right-hand side's
calls (each step's last evaluation; CVODE does not report its steps one by one); the limiting
state of a step is the one with the largest local-error measure h^(q+1) |y^(q+1)| over its
tolerance scale (rtol |y| + atol), with the derivative of order q + 1 = 4 taken as the divided
difference over the last steps: the order-3 estimate of BDF's own error test, an indicator of
which states the step control answers to, not CVODE's exact figure.

Then the wall time of an untraced run after a warm-up, split: its right-hand sides, Jacobians
and event functions, each timed per call at the run's first state, and the rest, the
integrator's own work (LU factorisation of the iteration matrix, triangular solves, step
control).

Usage: python benchmarks/bench_steps.py [--scenario NAME] [--seconds S] [--drivetrain rigid|flexible]
"""

from __future__ import annotations

import argparse
import collections
import re

import numpy as np

from bench_multibody import per_call, scenario

ORDER = 3  # the error measure's order q: h^(q+1) times the divided difference of order q + 1
NEAR = 3e-4  # [s] a step this close to a contact point's touch-down or lift-off is "near" one


def traced_run(simulation):
    """Integrate once recording every right-hand-side call; returns (result, times, states)."""
    from locodyn.simulation import integrate_simulation

    compiled = simulation.compiled
    rhs = compiled.rhs
    times, states = [], []

    def recording(t, y, dydt, userdata):
        times.append(t)
        states.append(np.array(y))
        return rhs(t, y, dydt, userdata)

    class Recording:  # the compiled functions, with the right-hand side recorded
        def __getattr__(self, name):
            return recording if name == "rhs" else getattr(compiled, name)

    simulation.compiled = Recording()
    try:
        result = integrate_simulation(simulation)
    finally:
        simulation.compiled = compiled
    # a step's last evaluation: drop calls that a later call at an earlier or equal time superseded
    kept: list[int] = []
    for k, t in enumerate(times):
        while kept and times[kept[-1]] >= t:
            kept.pop()
        kept.append(k)
    return result, np.array(times)[kept], np.array(states)[kept]


def limiting_states(simulation, times, states):
    """Index of the state with the largest error measure at each step (from step ORDER + 1 on)."""
    weights = 1.0 / (simulation.scenario.solver.rtol * np.abs(states) + simulation.atol())
    difference = states
    for k in range(1, ORDER + 2):
        difference = (difference[1:] - difference[:-1]) / (times[k:] - times[:-k])[:, None]
    steps = np.diff(times)[ORDER:]
    measure = np.abs(difference) * steps[:, None] ** (ORDER + 1) * weights[ORDER + 1:]
    return np.argmax(measure, axis=1)


def contact_changes(simulation, times, states):
    """[s] times at which a contact point's normal force becomes or stops being positive."""
    system = simulation.system
    samples = np.zeros((times.size, system.output_indices.size))
    simulation.compiled.sample(times, states, simulation.userdata, samples, 0)
    normal = next(o for o in system.outputs if o.variable == "contact_force_normal")
    columns = [column for _, column in normal.entries]
    touching = samples[:, columns] > 0.0
    changed = np.any(touching[1:] != touching[:-1], axis=1)
    return times[1:][changed]


def group(name: str) -> str:
    """A state's name without its instance number: 'wheelset_2.vz [m/s]' -> 'wheelset.vz'."""
    kind, _, state = name.split(" [")[0].partition(".")
    kind = re.sub(r"[_ ]?\d+", "", kind)
    if state.startswith("creep["):  # the contact's states: ξx, ξy, φ per wheel and point
        state = ("creep ξx", "creep ξy", "spin φ")[int(state[6:-1]) % 3]
    return f"{kind}.{state}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="manchester-1-straight")
    parser.add_argument("--seconds", type=float, default=0.5, help="simulated time [s]")
    parser.add_argument("--drivetrain", choices=("rigid", "flexible"), default=None)
    args = parser.parse_args()
    import locodyn
    from locodyn.simulation import integrate_simulation

    changes = {"drivetrain": args.drivetrain} if args.drivetrain else {}
    simulation = locodyn.build(scenario(args.scenario, args.seconds, changes))
    integrate_simulation(simulation)  # warm-up
    wall = integrate_simulation(simulation).attrs["wall_time"]
    result, times, states = traced_run(simulation)
    a = result.attrs
    steps = np.diff(np.concatenate(([0.0], times)))
    print(f"{args.scenario}, {args.seconds:g} s, {a['state_count']} states: {times.size} steps, "
          f"{a['rhs_evaluations']} RHS, {a['jacobian_evaluations']} Jacobians "
          f"({times.size / max(int(a['jacobian_evaluations']), 1):.0f} steps per Jacobian)")
    percentiles = np.percentile(steps * 1e6, [5, 25, 50, 75, 95])
    print("  step size [µs], percentiles 5/25/50/75/95: " + " / ".join(f"{p:.1f}" for p in percentiles))
    print(f"  steps under 10 µs: {np.mean(steps < 1e-5):.0%}")
    changes = contact_changes(simulation, times, states)
    if changes.size:
        distance = np.abs(times[:, None] - changes[None, :]).min(axis=1)
        print(f"  contact points touching down or lifting off: {changes.size}; steps within "
              f"{NEAR * 1e3:.1f} ms of one: {np.mean(distance < NEAR):.0%}")
    names = [simulation.system.describe_state(i) for i in range(a["state_count"])]
    limits = collections.Counter(group(names[i]) for i in limiting_states(simulation, times, states))
    total = sum(limits.values())
    print("  states limiting the steps: " + ", ".join(f"{name} {count / total:.0%}"
                                                      for name, count in limits.most_common(6)))
    rhs, jacobian, event = per_call(simulation)
    rhs_time = int(a["rhs_evaluations"]) * rhs * 1e-6
    jacobian_time = int(a["jacobian_evaluations"]) * jacobian * 1e-6
    event_time = times.size * event * 1e-6
    rest = wall - rhs_time - jacobian_time - event_time
    print(f"  wall time {wall:.2f} s (the untraced run; real-time factor {args.seconds / wall:.2f}): "
          f"RHS {rhs_time:.2f} s ({rhs:.0f} µs each), Jacobians {jacobian_time:.2f} s "
          f"({jacobian / 1e3:.1f} ms each), events about {event_time:.2f} s (one per step, "
          f"{event:.0f} µs each), the integrator's own work {rest:.2f} s "
          f"({rest / times.size * 1e6:.0f} µs per step)")


if __name__ == "__main__":
    main()
