"""Integration in segments (solver/segments.py) on a problem solved by hand:
dy/dt = −y, y(0) = 1, so y = e^{−t}.

- a root event at y = 1/2 ends a segment at t = ln 2 (CVODE's root finding, to its tolerance);
- a scheduled action at t = 1 s resets y to 1 (the hybrid's at_time), after which y = e^{−(t−1)};
- results are sampled on the output grid only, whatever the segments;
- a right-hand side that turns non-finite stops the run with a diagnosis naming the state, keeps
  the samples up to the failure and marks the run incomplete.
Tolerances: rtol 1e-10 with atol 1e-12, so values agree to 1e-8 and the event time to 1e-8 s.
"""

import math
import os
import subprocess
import sys

import numpy as np
import pytest
from numba import njit

from locodyn.solver.segments import integrate


@njit(cache=True)
def decay(t, y, dydt, u):
    dydt[0] = -u[0][0] * y[0]


@njit(cache=True)
def half(t, y, g, u):
    g[0] = y[0] - 0.5 if u[0][1] > 0.0 else 1.0


@njit(cache=True)
def sample(times, states, u, out, first):
    for i in range(times.shape[0]):
        out[first + i, 0] = states[i, 0]


@njit(cache=True)
def blow_up(t, y, dydt, u):
    dydt[0] = 1.0 if t < 0.5 else math.nan


class Hybrid:
    def __init__(self, u):
        self.u = u
        self.events, self.actions = [], []

    def next_time(self, t):
        return 1.0 if t < 1.0 else math.inf

    def at_time(self, t, y):
        if t > 0.0:
            y[0] = 1.0
            self.actions.append(t)

    def at_event(self, index, t, y):
        self.events.append((index, t))
        self.u[0][1] = 0.0  # disarm: one event only


def run(rhs=decay):
    u = (np.array([1.0, 1.0]),)
    hybrid = Hybrid(u)
    result = integrate(rhs, half, (-1,), sample, u, np.array([1.0]), hybrid, 2.0, 0.1, 1,
                       1e-10, np.array([1e-12]), describe_state=lambda i: f"state {i} [1]")
    return result, hybrid


def test_root_event_scheduled_action_and_samples():
    result, hybrid = run()
    assert result.complete
    assert hybrid.events[0][0] == 0 and hybrid.events[0][1] == pytest.approx(math.log(2.0), abs=1e-8)
    assert hybrid.actions == [1.0]
    times = result.times
    np.testing.assert_allclose(times, np.arange(21) * 0.1, atol=1e-12)
    expected = np.where(times < 1.0 - 1e-12, np.exp(-times), np.exp(-(times - 1.0)))
    expected[10] = math.exp(-1.0)  # a sample at the time of an action shows the state before it
    np.testing.assert_allclose(result.samples[:, 0], expected, rtol=1e-8)
    assert result.statistics["segments"] >= 3  # to the root, to t = 1 s, to the end


def test_failure_keeps_the_samples_and_names_the_state():
    result, _ = run(blow_up)
    assert not result.complete
    assert "state 0 [1]" in result.message and "t = 0.5" in result.message
    assert result.times[-1] <= 0.5 + 1e-12
    np.testing.assert_allclose(result.samples[:, 0], 1.0 + result.times, rtol=1e-8)


# --- a sink: the samples in chunks as the run goes; bounded segments; an early end ---------------

from locodyn.solver import segments  # noqa: E402


class Collect:
    """A sink keeping every chunk it gets."""

    def __init__(self):
        self.chunks = []

    def write(self, times, samples):
        self.chunks.append((times.copy(), samples.copy()))


def run_with(sink=None, chunk_rows=None, duration=2.0, hybrid=None):
    u = (np.array([1.0, 1.0]),)
    hybrid = hybrid or Hybrid(u)
    return integrate(decay, half, (-1,), sample, u, np.array([1.0]), hybrid, duration, 0.1, 1, 1e-10,
                     np.array([1e-12]), sink=sink, chunk_rows=chunk_rows)


def test_a_sink_gets_the_same_samples_in_chunks():
    """Chunks of 7 rows after the first sample (flushed at once, so a file exists from the start):
    21 samples come as 1 + 7 + 7 + 6, identical to the samples held in memory."""
    whole = run_with()
    sink = Collect()
    streamed = run_with(sink, chunk_rows=7)
    assert [len(t) for t, _ in sink.chunks] == [1, 7, 7, 6]
    np.testing.assert_array_equal(np.concatenate([t for t, _ in sink.chunks]), whole.times)
    np.testing.assert_array_equal(np.concatenate([s for _, s in sink.chunks]), whole.samples)
    assert streamed.rows == 21 and streamed.times.size == 0 and streamed.end_time == pytest.approx(2.0)


def test_a_long_stretch_is_solved_in_parts(monkeypatch):
    """At most 3 output times per solve: more segments, the same solution to the tolerance."""
    whole = run_with()
    monkeypatch.setattr(segments, "MAX_SEGMENT_ROWS", 3)
    parts = run_with()
    assert parts.statistics["segments"] > whole.statistics["segments"]
    np.testing.assert_allclose(parts.samples, whole.samples, rtol=1e-8)


def test_a_hybrid_that_is_done_ends_the_run_early():
    class Done(Hybrid):
        def done(self, t, y):
            return t >= 1.0

    u = (np.array([1.0, 1.0]),)
    result = run_with(hybrid=Done(u), duration=5.0)
    assert result.complete and result.end_time == pytest.approx(1.0)


THREADS_SCRIPT = '''
import os, sys
import numpy as np
from locodyn.solver import segments

def threads():
    return len(os.listdir("/proc/self/task"))

def rhs(t, y, dydt, u):  # y0' = -y0, y1' = y0 - y1: y1 = t e^-t from (1, 0)
    dydt[0] = -y[0]
    dydt[1] = y[0] - y[1]

def jacobian(t, y, yp, J, u):
    J[:] = 0.0
    J[0, 0], J[1, 0], J[1, 1] = -1.0, 1.0, -1.0

def sample(times, states, u, out, first):
    out[first:first + len(times)] = states

class Hybrid:
    def next_time(self, t):
        return np.inf
    def at_time(self, t, y):
        pass

pattern = np.array([[True, False], [True, True]])
u, y0 = (np.zeros(1),), np.array([1.0, 0.0])
before = threads()
if sys.argv[1] == "integrate":
    result = segments.integrate(rhs, None, (), sample, u, y0, Hybrid(), 1.0, 0.1, 2, 1e-8,
                                np.full(2, 1e-10), jacobian=jacobian, sparsity=pattern)
    print(result.samples[-1][1])
else:  # the same solver used without the limit
    segments._solver(rhs, u, jacobian, pattern, rtol=1e-8, atol=1e-10).solve(np.array([0.0, 1.0]), y0)
    print(0.0)
print(threads() - before)
'''


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="counts threads in /proc")
def test_the_sparse_solver_leaves_no_spinning_openmp_thread(tmp_path):
    """SuperLU_MT's OpenMP team has a thread per core; with one factorising (nthreads = 1) the
    others only spin at its barriers, a core kept busy. In a fresh process, integrate() with the
    sparse solver starts no thread, and y1(1 s) = 1/e (rtol 1e-8); the same solver used outside
    integrate() starts one on a machine with more than one core (the check can fail)."""
    script = tmp_path / "threads.py"
    script.write_text(THREADS_SCRIPT)

    def run(mode):
        out = subprocess.run([sys.executable, str(script), mode], capture_output=True, text=True,
                             check=True).stdout.split()
        return float(out[0]), int(out[1])

    value, added = run("integrate")
    assert value == pytest.approx(math.exp(-1.0), rel=1e-6)
    assert added == 0
    if (os.cpu_count() or 1) > 1:
        assert run("without the limit")[1] >= 1
