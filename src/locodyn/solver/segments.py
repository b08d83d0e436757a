"""Integration in smooth segments with CVODE, ending each segment at a discrete event.

The discrete part of a model (controller, relays) is a *hybrid* object with

- ``next_time(t)``: the next scheduled action after t [s] (inf if none),
- ``at_time(t, y)``: act at a scheduled time (may change parameters and reset states in ``y``),
- ``at_event(index, t, y)``: act on a root of the compiled event function;
- ``finish(t, y)`` (optional): the run ended at t.

The compiled root functions read from the parameters which events are armed. Each segment is one
CVODE solve over the output times inside it; the results are sampled by the model's compiled
``sample(times, states, userdata, samples, first_index)`` into a preallocated (time, column) array.
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, field

import numpy as np
from sksundae.cvode import CVODE

from ..components.base import StopRun

ROOT_RETURN = 2  # CVODE status: stopped at a root of the event functions


@dataclass
class IntegrationResult:
    times: np.ndarray
    samples: np.ndarray  # (output time, result column)
    final_state: np.ndarray
    complete: bool
    message: str
    wall_time: float
    statistics: dict = field(default_factory=dict)


def output_count(duration: float, output_interval: float) -> int:
    """Number of output times 0, Δ, 2Δ, ... up to duration [s]."""
    return int(math.floor(duration / output_interval + 1e-9)) + 1


def integrate(
    rhs,
    events,
    event_directions,
    sample,
    userdata,
    y0,
    hybrid,
    duration,
    output_interval,
    output_columns,
    rtol,
    atol,
    max_step=0.0,
    max_order=5,
    jacobian=None,
    progress=None,
    describe_state=None,
):
    """Integrate from t = 0 to duration [s]; a solver failure ends the run early (``complete``)."""
    started = _time.perf_counter()
    count = output_count(duration, output_interval)
    times = np.arange(count) * output_interval
    samples = np.zeros((count, output_columns))
    if event_directions:
        events.terminal = [True] * len(event_directions)
        events.direction = list(event_directions)
    solver = CVODE(
        rhs, userdata=userdata, rtol=rtol, atol=atol, max_step=max_step, max_order=max_order,
        jacfn=jacobian, max_num_steps=500000,
        eventsfn=events if event_directions else None, num_events=len(event_directions),
    )
    y = np.array(y0, dtype=float)
    t = 0.0
    hybrid.at_time(0.0, y)
    sample(times[:1], y[None, :], userdata, samples, 0)
    next_index = 1
    segments = 0
    evaluations = 0
    complete, message = True, "completed"
    try:
        while next_index < count:
            segment_end = min(duration, hybrid.next_time(t))
            inside = times[next_index:][times[next_index:] < segment_end - 1e-12]
            tspan = np.concatenate(([t], inside[inside > t + 1e-12], [segment_end]))
            result = solver.solve(tspan, y)
            segments += 1
            evaluations += int(result.nfev)
            reached = np.asarray(result.t)
            states = np.asarray(result.y)
            # rows that are output times (the segment end is one only if it is on the output grid)
            rows = np.flatnonzero(np.abs((reached / output_interval) - np.round(reached / output_interval)) < 1e-9)
            rows = rows[(rows > 0) | (reached[rows] > t + 1e-12)]
            rows = rows[np.round(reached[rows] / output_interval).astype(int) >= next_index]
            if rows.size:
                indices = np.round(reached[rows] / output_interval).astype(int)
                indices = indices[indices < count]
                sample(times[indices], states[rows[: indices.size]], userdata, samples, int(indices[0]))
                next_index = int(indices[-1]) + 1
            t = float(reached[-1])
            y = np.array(states[-1], dtype=float)
            if not result.success:
                complete = False
                message = _diagnose(result, t, y, rhs, userdata, describe_state, atol)
                break
            if result.status == ROOT_RETURN:
                for index in np.flatnonzero(np.asarray(result.i_events)[-1]):
                    hybrid.at_event(int(index), t, y)
            elif t >= segment_end - 1e-12 and segment_end < duration:
                hybrid.at_time(segment_end, y)
            if progress is not None:
                progress(t)
            if t >= duration - 1e-12:
                break
    except KeyboardInterrupt:  # keep what was computed, marked incomplete
        complete, message = False, f"interrupted by the user at t = {t:.6g} s"
    except StopRun as stop:  # a kind ended the run (a derailment): keep what was computed
        complete, message = False, str(stop)
    if hasattr(hybrid, "finish"):
        hybrid.finish(t, y)
    return IntegrationResult(
        times=times[:next_index],
        samples=samples[:next_index],
        final_state=y,
        complete=complete,
        message=message,
        wall_time=_time.perf_counter() - started,
        statistics={"segments": segments, "rhs_evaluations": evaluations},
    )


def warm_up(rhs, events, event_directions, jacobian, sample, userdata, size, output_columns):
    """Call every compiled function once the way the integrator will (its own array types), on
    copies of the userdata, so compiling (or loading from the cache) is done before a run is timed.
    """
    copies = tuple(np.array(a, copy=True) for a in userdata)
    if event_directions:
        events.terminal = [True] * len(event_directions)
        events.direction = list(event_directions)
    solver = CVODE(rhs, userdata=copies, jacfn=jacobian, max_num_steps=20,
                   eventsfn=events if event_directions else None, num_events=len(event_directions))
    y0 = np.zeros(size)
    result = solver.solve(np.array([0.0, 1e-9, 2e-9]), y0)
    states = np.asarray(result.y) if np.size(result.y) else y0[None, :]
    sample(np.zeros(states.shape[0]), states, copies, np.zeros((states.shape[0], output_columns)), 0)


def _diagnose(result, t, y, rhs, userdata, describe_state, atol):
    """Say when the solver stopped and which state looks responsible.

    Without a non-finite value, the state whose rate is largest against its own tolerance scale.
    """
    rates = np.zeros_like(y)
    rhs(t, y, rates, userdata)
    bad = np.flatnonzero(~np.isfinite(y) | ~np.isfinite(rates))
    describe = describe_state or str
    if bad.size:
        culprit = f"non-finite value in {describe(int(bad[0]))}"
    else:
        scale = np.broadcast_to(np.asarray(atol, float), y.shape)
        index = int(np.argmax(np.abs(rates) / np.maximum(np.abs(y), scale)))
        culprit = f"fastest-changing state {describe(index)}"
    return f"solver stopped at t = {t:.6g} s: {str(result.message).strip()}; {culprit}"
