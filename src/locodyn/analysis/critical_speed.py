r"""Critical speed of a multibody vehicle on straight track: linear and nonlinear.

**Linear**: the lowest speed at which the smallest damping ratio of the modes (oscillatory ones
up to ``max_frequency`` and every unstable real one, :func:`~locodyn.analysis.modes.modes_at`)
crosses zero; bracketed on the given speeds, refined by bisection to ``tolerance`` [m/s].

**Nonlinear**: time-domain runs on the ideal straight track, speed held, starting from the steady
state with every wheelset displaced laterally by ``disturbance`` [m]. A run *hunts* when the
largest wheelset lateral amplitude in its last second is above ``hunting_amplitude`` [m] (a limit
cycle, not a decaying transient). From the highest speed down, the speed falls by ``step`` until
a run no longer hunts; the speed at which the limit cycle dies is then bisected between the last
hunting and the first quiet speed. With subcritical (hysteretic) hunting this speed lies below
the linear critical speed: the flange contact's nonlinear restoring force keeps a large-amplitude
cycle alive where the small perturbations the linear model describes are damped.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..simulation import integrate_simulation, resolve_scenario
from ._checks import checked
from ._dataset import variable
from .errors import EvaluationError
from .linear import Linearisation
from .modes import check_speeds, modes_at

__all__ = ["linear_critical_speed", "nonlinear_critical_speed", "smallest_damping"]


def smallest_damping(linearisation, speed: float, max_frequency: float = 30.0) -> tuple[float, str]:
    """The smallest damping ratio [1] at ``speed`` [m/s] and the name of its mode."""
    model = linearisation.at(float(speed))
    values, _, names, _, _ = modes_at(model, linearisation.system, max_frequency)
    if values.size == 0:
        return np.inf, ""
    damping = -values.real / np.abs(values)
    k = int(np.argmin(damping))
    return float(damping[k]), names[k]


def linear_critical_speed(linearisation, speeds, tolerance: float = 0.1,
                          max_frequency: float = 30.0) -> xr.Dataset:
    """Linear critical speed [m/s] by the module's rule; the smallest damping ratio over ``speeds``
    comes with it. ``critical_speed`` is NaN when every speed is stable; when the first speed
    is already unstable it is that speed's bound, and ``attrs['note']`` says so."""
    speeds = check_speeds(speeds)
    checked("tolerance", tolerance, low=0.0, low_open=True)
    damping, names = zip(*(smallest_damping(linearisation, v, max_frequency) for v in speeds))
    damping = np.asarray(damping)
    unstable = np.flatnonzero(damping < 0.0)
    critical, mode, note = np.nan, "", "stable at every speed given"
    if unstable.size:
        k = int(unstable[0])
        mode = names[k]
        if k == 0:
            critical, note = float(speeds[0]), "unstable already at the lowest speed given"
        else:
            low, high = float(speeds[k - 1]), float(speeds[k])
            while high - low > tolerance:
                middle = 0.5 * (low + high)
                zeta, name = smallest_damping(linearisation, middle, max_frequency)
                if zeta < 0.0:
                    high, mode = middle, name
                else:
                    low = middle
            critical = 0.5 * (low + high)
            note = f"damping ratio crosses zero between {low:.3f} and {high:.3f} m/s"
    return xr.Dataset(
        {"smallest_damping_ratio": variable(("speed",), damping, "1",
                                            "smallest damping ratio of the modes at each speed"),
         "critical_speed": variable((), critical, "m/s", "linear critical speed",
                                    mode=mode, note=note)},
        coords={"speed": xr.Variable("speed", speeds, {"units": "m/s", "long_name": "running speed"})},
        attrs={"analysis": "linear critical speed (eigenvalues, speed held, ideal straight track)",
               "tolerance": float(tolerance), "max_frequency": float(max_frequency)},
    )


class HuntingRuns:
    """A multibody scenario prepared for hunting runs on ideal straight track at held speeds."""

    def __init__(self, scenario, duration: float, highest_speed: float, output_interval: float = 0.005):
        parsed, _ = resolve_scenario(scenario)
        if parsed.model != "multibody":
            raise EvaluationError(f"model = {parsed.model!r}: a critical-speed search needs a multibody "
                                  f"scenario (model = \"multibody\")")
        track = parsed.track.model_dump(mode="python", exclude_none=True)
        track.pop("irregularities", None)
        track["elements"] = [{"type": "straight", "length": highest_speed * duration + 200.0}]
        start = {"speed": 0.0, "hold_speed": True}
        self.scenario = parsed.model_copy(update={"track": track, "start": start, "duration": duration,
                                                  "output_interval": output_interval})
        self.linearisation = Linearisation(self.scenario)  # builds it; the steady state per speed
        self.simulation = self.linearisation.simulation
        self.duration = duration
        self.wheelset_lateral = [i.state_offset + 1 for i in self.simulation.system.instances
                                 if i.kind.name == "rigid_body" and i.parameters["pitch_free"] < 0.5]

    def amplitude(self, speed: float, disturbance: float) -> tuple[float, bool]:
        """Largest |wheelset lateral displacement| [m] in the last second of a run at ``speed``
        [m/s] from the steady state with every wheelset moved by ``disturbance`` [m]; and whether
        the run completed (a derailment ends it early: counted as hunting)."""
        y = self.linearisation.steady(speed)
        y[self.wheelset_lateral] += disturbance
        self.simulation.initial = y
        ds = integrate_simulation(self.simulation)
        lateral = ds["wheelset_lateral_displacement"]
        end = float(ds["time"][-1])
        last = lateral.where(ds["time"] >= end - 1.0, drop=True)
        return float(np.abs(last).max()), bool(ds.attrs["complete"])


def nonlinear_critical_speed(scenario, highest_speed: float, lowest_speed: float, step: float = 5.0,
                             disturbance: float = 0.006, duration: float = 6.0,
                             hunting_amplitude: float = 0.001, tolerance: float = 1.0) -> xr.Dataset:
    """Nonlinear critical speed [m/s] by the module's rule, with every run's speed and amplitude.

    ``critical_speed`` is NaN when no run hunts (even at ``highest_speed``), and
    ``lowest_speed`` when every run down to it hunts (``attrs['note']`` says which).
    """
    checked("highest_speed", highest_speed, low=0.0, low_open=True, high=150.0)
    checked("lowest_speed", lowest_speed, low=0.0, low_open=True, high=highest_speed)
    checked("step", step, low=0.0, low_open=True)
    checked("disturbance", disturbance, low=0.0, low_open=True, high=0.02)
    checked("duration", duration, low=1.0, low_open=True)
    checked("hunting_amplitude", hunting_amplitude, low=0.0, low_open=True)
    checked("tolerance", tolerance, low=0.0, low_open=True)
    runs = HuntingRuns(scenario, duration, highest_speed)
    tried, amplitudes, completed = [], [], []

    def hunts(v):
        amplitude, complete = runs.amplitude(v, disturbance)
        tried.append(v)
        amplitudes.append(amplitude)
        completed.append(complete)
        return amplitude > hunting_amplitude or not complete

    critical, note = np.nan, ""
    speed = float(highest_speed)
    if not hunts(speed):
        note = f"no hunting at the highest speed {highest_speed:g} m/s"
    else:
        last_hunting = speed
        while True:
            speed = max(speed - step, lowest_speed)
            if not hunts(speed):
                low, high = speed, last_hunting
                while high - low > tolerance:
                    middle = 0.5 * (low + high)
                    if hunts(middle):
                        high = middle
                    else:
                        low = middle
                critical = 0.5 * (low + high)
                note = f"the limit cycle dies between {low:.2f} and {high:.2f} m/s"
                break
            last_hunting = speed
            if speed <= lowest_speed:
                critical, note = float(lowest_speed), f"hunting at every speed down to {lowest_speed:g} m/s"
                break
    order = np.argsort(tried)
    return xr.Dataset(
        {"lateral_amplitude": variable(("run",), np.asarray(amplitudes)[order], "m",
                                       "largest wheelset lateral displacement in the last second"),
         "run_complete": variable(("run",), np.asarray(completed, dtype=np.int8)[order], "1",
                                  "1: the run reached its end; 0: it ended early (a derailment), "
                                  "counted as hunting"),
         "critical_speed": variable((), critical, "m/s", "nonlinear critical speed", note=note)},
        coords={"run_speed": xr.Variable("run", np.asarray(tried)[order],
                                         {"units": "m/s", "long_name": "speed of the run"})},
        attrs={"analysis": "nonlinear critical speed (time-domain runs from a lateral disturbance, "
                           "speed held, ideal straight track)",
               "disturbance": float(disturbance), "duration": float(duration),
               "hunting_amplitude": float(hunting_amplitude), "tolerance": float(tolerance)},
    )
