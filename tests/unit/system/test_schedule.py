"""Evaluation order from the stages' signals (system/schedule.py): a stage runs after the stages
whose signals it reads; an algebraic loop needs a closing stage and a seed; signals with two
writers and sums split across a loop are refused with a message naming them."""

import pytest
from numba import njit

from locodyn.components.base import Event, Kind, Output, Parameter, Port, Stage, kind_columns
from locodyn.system.assembler import SystemBuilder
from locodyn.system.schedule import Loop, ScheduleError

from .toy_kinds import LINEAR_SPRING, POINT_MASS, connect_pair


@njit(cache=True)
def nothing(t, y, dydt, s, p, l, x, d):
    pass


def relay(name, reads=("a",), writes=("b",), iterations=0, seed=False):
    """A kind with an in port a and an out port b (and a sum port total)."""
    ports = (Port("a", "1", "in", "input"), Port("b", "1", "out", "output"),
             Port("total", "1", "add", "into a sum", optional=True))
    stages = [Stage("work", nothing, reads=reads, writes=writes, iterations=iterations)]
    if seed:
        stages.insert(0, Stage("guess", nothing, writes=writes, role="seed"))
    return Kind(name=name, description="test kind", parameters=(Parameter("k", "1", "k", default=0.0),),
                ports=ports, stages=tuple(stages))


def names(system):
    out = []
    for entry in system.schedule:
        if isinstance(entry, Loop):
            out.append(("loop", [system.kinds[s.kind].name for s in entry.body],
                        system.kinds[entry.closing.kind].name, entry.iterations))
        else:
            out.append((system.kinds[entry.kind].name, entry.stage.name))
    return out


def test_stages_follow_their_signals_not_the_declaration_order():
    """c reads b's output, b reads a's: whatever order they were added in, a → b → c."""
    builder = SystemBuilder()
    c = builder.add(relay("c"), "c")
    b = builder.add(relay("b"), "b")
    a = builder.add(relay("a", reads=()), "a")
    builder.connect(c, "a", (b, "b"))
    builder.connect(b, "a", (a, "b"))
    builder.connect(a, "a", (a, "b"))  # a's own input: not a dependency of another stage
    assert names(builder.build()) == [("a", "work"), ("b", "work"), ("c", "work")]


def test_a_loop_is_iterated_from_its_seed():
    """x reads y and y reads x: x closes the loop (2 iterations), its seed runs first; the
    schedule is seed; y; (x; y) × 2."""
    builder = SystemBuilder()
    x = builder.add(relay("x", iterations=2, seed=True), "x")
    y = builder.add(relay("y"), "y")
    builder.connect(x, "a", (y, "b"))
    builder.connect(y, "a", (x, "b"))
    assert names(builder.build()) == [("x", "guess"), ("loop", ["y"], "x", 2)]


def test_a_loop_without_a_closing_stage_is_refused():
    builder = SystemBuilder()
    x = builder.add(relay("x"), "x")
    y = builder.add(relay("y"), "y")
    builder.connect(x, "a", (y, "b"))
    builder.connect(y, "a", (x, "b"))
    with pytest.raises(ScheduleError, match=r"form an algebraic loop; exactly one of them must declare iterations"):
        builder.build()


def test_a_loop_without_a_seed_is_refused():
    builder = SystemBuilder()
    x = builder.add(relay("x", iterations=2), "x")
    y = builder.add(relay("y"), "y")
    builder.connect(x, "a", (y, "b"))
    builder.connect(y, "a", (x, "b"))
    with pytest.raises(ScheduleError, match="needs one seed"):
        builder.build()


def test_a_signal_with_two_writers_is_refused():
    double = Kind(name="double", description="writes b twice", ports=(Port("b", "1", "out", "b"),),
                  stages=(Stage("one", nothing, writes=("b",)), Stage("two", nothing, writes=("b",))))
    builder = SystemBuilder()
    builder.add(double, "d")
    with pytest.raises(ScheduleError, match="'d.b' is written by several stages"):
        builder.build()


def test_a_sum_added_to_inside_and_outside_a_loop_is_refused():
    builder = SystemBuilder()
    x = builder.add(relay("x", iterations=1, seed=True), "x")
    y = builder.add(relay("y", writes=("b", "total")), "y")
    z = builder.add(relay("z", reads=(), writes=("total",)), "z")
    mass = builder.add(POINT_MASS, "m", {"mass": 1.0})
    builder.connect(x, "a", (y, "b"))
    builder.connect(y, "a", (x, "b"))
    builder.connect(z, "a", (x, "b"))
    builder.connect(y, "total", (mass, "force"))
    builder.connect(z, "total", (mass, "force"))
    with pytest.raises(ScheduleError, match="added to inside the loop .* and outside it"):
        builder.build()


def test_unconnected_and_misconnected_ports_are_named():
    from locodyn.system.assembler import AssemblyError

    builder = SystemBuilder()
    a = builder.add(POINT_MASS, "a", {"mass": 1.0})
    spring = builder.add(LINEAR_SPRING, "k", {"stiffness": 1.0, "damping": 0.0})
    builder.connect(spring, "position_a", (a, "position"))
    with pytest.raises(AssemblyError, match="'k': port 'velocity_a' is not connected"):
        builder.build()
    with pytest.raises(AssemblyError, match="connect in and add ports"):
        builder.connect(a, "position", (spring, "force_a"))
    with pytest.raises(AssemblyError, match=r"parameter 'mass' \[kg\] not given"):
        b = SystemBuilder()
        b.add(POINT_MASS, "m", {})
        b.build()


def test_sums_are_zeroed_and_accumulate_every_writer():
    """Two springs on one mass: its force is the sum of both, every evaluation afresh."""
    import numpy as np

    from locodyn.system.codegen import compile_system, userdata

    builder = SystemBuilder()
    m = builder.add(POINT_MASS, "m", {"mass": 2.0})
    ground = builder.add(POINT_MASS, "ground", {"mass": 1e30})
    for k, stiffness in enumerate((100.0, 300.0)):
        connect_pair(builder, builder.add(LINEAR_SPRING, f"k{k}", {"stiffness": stiffness, "damping": 0.0}),
                     m, ground)
    system = builder.build()
    compiled = compile_system(system)
    data = userdata(system)
    y = np.array([0.01, 0.0, 0.0, 0.0])
    rates = np.zeros(4)
    for _ in range(3):
        compiled.rhs(0.0, y, rates, data)
        assert rates[1] == pytest.approx(-(100.0 + 300.0) * 0.01 / 2.0, rel=1e-15)



GAUGE_PARAMETERS = (Parameter("limit", "m", "limit"),)
GAUGE_PORTS = (Port("position", "m", "in", "position watched"),
               Port("margin", "m", "out", "distance of the position from the limit"))
GP, GL, _ = kind_columns(GAUGE_PARAMETERS, GAUGE_PORTS)


@njit(cache=True)
def gauge_margin(t, y, dydt, s, p, l, x, d):
    for i in range(p.shape[0]):
        s[l[i, GL.margin]] = p[i, GP.limit] - s[l[i, GL.position]]


@njit(cache=True)
def gauge_event(t, y, g, s, p, l, x, d):
    for i in range(p.shape[0]):
        g[i] = s[l[i, GL.margin]]


def test_an_event_stage_runs_for_the_events_and_the_samples_not_for_the_rates():
    """A signal only the events read (a derailment margin) is computed where the events are
    evaluated and when results are sampled; the right-hand side and the Jacobian skip it."""
    import numpy as np

    from locodyn.system.codegen import compile_system, userdata

    gauge = Kind(name="toy_gauge", description="a limit on a position", parameters=GAUGE_PARAMETERS,
                 ports=GAUGE_PORTS,
                 stages=(Stage("margin", gauge_margin, reads=("position",), writes=("margin",),
                               role="event"),),
                 events=(Event("limit_reached", -1, "position reaches the limit"),),
                 event_kernel=gauge_event, event_reads=("margin",),
                 outputs=(Output("margin", "margin", "m", "distance from the limit"),))
    builder = SystemBuilder()
    m = builder.add(POINT_MASS, "m", {"mass": 2.0})
    ground = builder.add(POINT_MASS, "ground", {"mass": 1e30})
    connect_pair(builder, builder.add(LINEAR_SPRING, "k", {"stiffness": 100.0, "damping": 0.0}), m, ground)
    watch = builder.add(gauge, "watch", {"limit": 0.25})
    builder.connect(watch, "position", (m, "position"))
    system = builder.build()
    compiled = compile_system(system)
    data = userdata(system)
    slot, _ = system.port_slots[(id(watch), "margin")]
    y = np.array([0.1, 0.0, 0.0, 0.0])
    data[0][slot] = -7.0  # a value no stage writes
    compiled.rhs(0.0, y, np.zeros(4), data)
    compiled.jacobian(0.0, y, np.zeros(4), np.zeros((4, 4)), data)
    assert data[0][slot] == -7.0
    g = np.zeros(1)
    compiled.events(0.0, y, g, data)
    assert g[0] == pytest.approx(0.25 - 0.1, rel=1e-15)
    data[0][slot] = -7.0
    compiled.sample(np.zeros(1), y[None, :], data, np.zeros((1, system.output_indices.size)), 0)
    assert data[0][slot] == pytest.approx(0.25 - 0.1, rel=1e-15)
