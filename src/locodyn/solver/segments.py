"""Integration in smooth segments with CVODE, ending each segment at a discrete event.

The discrete part of a model (controller, relays) is a *hybrid* object with

- ``next_time(t)``: the next scheduled action after t [s] (inf if none),
- ``at_time(t, y)``: act at a scheduled time (may change parameters and reset states in ``y``),
- ``at_event(index, t, y)``: act on a root of the compiled event function;
- ``finish(t, y)`` (optional): the run ended at t.

- ``done(t, y)`` (optional): True when the run has reached its end before the duration (a
  route driven to its end).

The compiled root functions read from the parameters which events are armed. Each segment is one
CVODE solve over the output times inside it (at most ``MAX_SEGMENT_ROWS`` of them: a longer
stretch is solved in parts, so memory stays bounded); the results are sampled by the model's
compiled ``sample(times, states, userdata, samples, first_index)`` into a preallocated
(time, column) array — the whole run's, or, given a ``sink``, a chunk of ``chunk_rows`` rows
handed to ``sink.write(times, samples)`` whenever it is full and at the end.
"""

from __future__ import annotations

import math
import time as _time
import warnings
from contextlib import nullcontext
from dataclasses import dataclass, field

import numpy as np
from numba import njit
from scipy import sparse
from sksundae.cvode import CVODE
from threadpoolctl import threadpool_limits

from ..components.base import StopRun

ROOT_RETURN = 2  # CVODE status: stopped at a root of the event functions
MAX_SEGMENT_ROWS = 20000  # output times per CVODE solve; beyond, the stretch is solved in parts
CHUNK_ROWS = 20000  # rows of the sample buffer handed to a sink at a time


@dataclass
class IntegrationResult:
    times: np.ndarray  # with a sink: empty (the sink has them)
    samples: np.ndarray  # (output time, result column); with a sink: empty
    final_state: np.ndarray
    complete: bool
    message: str
    wall_time: float
    statistics: dict = field(default_factory=dict)
    rows: int = 0  # output times sampled
    end_time: float = 0.0  # [s] time of the last sample


class _Samples:
    """The sample rows: all of them (no sink), or a chunk passed to the sink when full."""

    def __init__(self, times, columns, sink, chunk_rows):
        self.times = times
        self.sink = sink
        rows = times.size if sink is None else max(1, min(chunk_rows, times.size))
        self.buffer = np.zeros((rows, columns))
        self.start = 0  # output index of the buffer's first row
        self.filled = 0  # rows of the buffer written

    def add(self, sample, indices, states, userdata) -> None:
        """Sample consecutive output indices at the given states (one row each)."""
        k, n = 0, indices.size
        while k < n:
            offset = int(indices[k]) - self.start
            room = self.buffer.shape[0] - offset
            if room <= 0:
                self.flush()
                continue
            m = min(room, n - k)
            sample(self.times[indices[k:k + m]], states[k:k + m], userdata, self.buffer, offset)
            self.filled = offset + m
            k += m

    def flush(self) -> None:
        if self.sink is None or self.filled == 0:
            return
        self.sink.write(self.times[self.start:self.start + self.filled], self.buffer[:self.filled])
        self.start += self.filled
        self.filled = 0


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
    sink=None,
    chunk_rows=None,
    sparsity=None,
):
    """Integrate from t = 0 to duration [s]; a solver failure ends the run early (``complete``).

    sparsity: the Jacobian's boolean pattern, to solve the Newton iterations with the sparse
    direct solver (``jacobian`` still fills a dense matrix); None: dense LU.

    sink: an object with ``write(times, samples)`` receiving the samples in chunks of
    ``chunk_rows`` rows (default ``CHUNK_ROWS``, read at the call) as the run goes; without one,
    the result holds them all.
    """
    chunk_rows = CHUNK_ROWS if chunk_rows is None else chunk_rows
    started = _time.perf_counter()
    count = output_count(duration, output_interval)
    times = np.arange(count) * output_interval
    samples = _Samples(times, output_columns, sink, chunk_rows)
    if event_directions:
        events.terminal = [True] * len(event_directions)
        events.direction = list(event_directions)
    with one_openmp_thread(sparsity):
        solver = _solver(
            rhs, userdata, jacobian, sparsity, rtol=rtol, atol=atol, max_step=max_step,
            max_order=max_order, max_num_steps=500000,
            eventsfn=events if event_directions else None, num_events=len(event_directions),
        )
        y = np.array(y0, dtype=float)
        t = 0.0
        hybrid.at_time(0.0, y)
        samples.add(sample, np.zeros(1, dtype=np.int64), y[None, :], userdata)
        samples.flush()  # a sink has a readable file from the start
        next_index = 1
        segments = 0
        evaluations = 0
        complete, message = True, "completed"
        try:
            while next_index < count:
                segment_end = min(duration, hybrid.next_time(t))
                stop = int(np.searchsorted(times, segment_end - 1e-12, side="left"))
                inside = times[next_index:stop]
                inside = inside[inside > t + 1e-12]
                part_end = segment_end
                if inside.size > MAX_SEGMENT_ROWS:  # solve the stretch in parts of bounded memory
                    part_end = float(inside[MAX_SEGMENT_ROWS])
                    inside = inside[:MAX_SEGMENT_ROWS]
                tspan = np.concatenate(([t], inside, [part_end]))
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
                    indices = np.round(reached[rows] / output_interval).astype(np.int64)
                    indices = indices[indices < count]
                    samples.add(sample, indices, states[rows[: indices.size]], userdata)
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
                if hasattr(hybrid, "done") and hybrid.done(t, y):
                    break
        except KeyboardInterrupt:  # keep what was computed, marked incomplete
            complete, message = False, f"interrupted by the user at t = {t:.6g} s"
        except StopRun as stop:  # a kind ended the run (a derailment): keep what was computed
            complete, message = False, str(stop)
    if hasattr(hybrid, "finish"):
        hybrid.finish(t, y)
    samples.flush()
    kept = slice(0, next_index) if sink is None else slice(0, 0)
    return IntegrationResult(
        times=times[kept],
        samples=samples.buffer[kept],
        final_state=y,
        complete=complete,
        message=message,
        wall_time=_time.perf_counter() - started,
        statistics={"segments": segments, "rhs_evaluations": evaluations},
        rows=next_index,
        end_time=float(times[next_index - 1]),
    )


@njit(cache=True)
def _gather(dense, rows, columns, values):
    for k in range(values.shape[0]):
        values[k] = dense[rows[k], columns[k]]


class SparseJacobian:
    """The compiled dense Jacobian handed to CVODE's sparse direct solver: its entries on the
    pattern (and the diagonal) as the compressed-column values the solver takes. Called once per
    Jacobian evaluation, not per step."""

    def __init__(self, jacobian, pattern: np.ndarray):
        n = pattern.shape[0]
        self.matrix = sparse.csc_matrix((np.asarray(pattern, bool) | np.eye(n, dtype=bool)).astype(float))
        self.matrix.sort_indices()
        self.rows = self.matrix.indices.astype(np.int64)
        self.columns = np.repeat(np.arange(n, dtype=np.int64), np.diff(self.matrix.indptr))
        self.dense = np.zeros((n, n))
        self.jacobian = jacobian

    def __call__(self, t, y, yp, values, userdata):
        self.jacobian(t, y, yp, self.dense, userdata)
        _gather(self.dense, self.rows, self.columns, values)


def readonly(array: np.ndarray) -> np.ndarray:
    """A read-only view of ``array`` (its values follow the array's), as CVODE passes its states:
    a compiled function called with it runs the version compiled for the integrator instead of
    compiling a second one for writable arrays (half a minute for a 3-D vehicle's right-hand
    side)."""
    view = array.view()
    view.flags.writeable = False
    return view


def _solver(rhs, userdata, jacobian, sparsity, **options):
    """CVODE with the dense solver, or with the sparse one over ``sparsity`` (a boolean pattern)."""
    if sparsity is None:
        return CVODE(rhs, userdata=userdata, jacfn=jacobian, **options)
    wrapped = SparseJacobian(jacobian, sparsity)
    with warnings.catch_warnings():  # the solver notes that jacfn replaces its own sparse differences
        warnings.simplefilter("ignore", UserWarning)
        return CVODE(rhs, userdata=userdata, jacfn=wrapped, linsolver="sparse", sparsity=wrapped.matrix,
                     **options)


def one_openmp_thread(sparsity):
    """Where the sparse direct solver is used, OpenMP limited to one thread while it works.

    SuperLU_MT factorises on the one thread it is given, but its OpenMP team keeps a thread per
    core spinning at the barrier between factorisations: a second core busy for nothing (CPU
    time 1.8 times the wall time for the flexible 3-D start-up), taken from the other test
    processes or study workers on the machine.
    """
    return threadpool_limits(limits=1, user_api="openmp") if sparsity is not None else nullcontext()


def warm_up(rhs, events, event_directions, jacobian, sample, userdata, size, output_columns,
            sparsity=None):
    """Call every compiled function once the way the integrator will (its own array types), on
    copies of the userdata, so compiling (or loading from the cache) is done before a run is timed.
    """
    copies = tuple(np.array(a, copy=True) for a in userdata)
    if event_directions:
        events.terminal = [True] * len(event_directions)
        events.direction = list(event_directions)
    with one_openmp_thread(sparsity):
        solver = _solver(rhs, copies, jacobian, sparsity, max_num_steps=20,
                         eventsfn=events if event_directions else None,
                         num_events=len(event_directions))
        y0 = np.zeros(size)
        result = solver.solve(np.array([0.0, 1e-9, 2e-9]), y0)
    states = np.asarray(result.y) if np.size(result.y) else y0[None, :]
    sample(np.zeros(states.shape[0]), states, copies, np.zeros((states.shape[0], output_columns)), 0)


def _diagnose(result, t, y, rhs, userdata, describe_state, atol):
    """Say when the solver stopped and which state looks responsible.

    Without a non-finite value, the state whose rate is largest against its own tolerance scale.
    """
    rates = np.zeros_like(y)
    rhs(t, readonly(y), rates, userdata)
    bad = np.flatnonzero(~np.isfinite(y) | ~np.isfinite(rates))
    describe = describe_state or str
    if bad.size:
        culprit = f"non-finite value in {describe(int(bad[0]))}"
    else:
        scale = np.broadcast_to(np.asarray(atol, float), y.shape)
        index = int(np.argmax(np.abs(rates) / np.maximum(np.abs(y), scale)))
        culprit = f"fastest-changing state {describe(index)}"
    return f"solver stopped at t = {t:.6g} s: {str(result.message).strip()}; {culprit}"
