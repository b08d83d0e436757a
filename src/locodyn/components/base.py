"""The component protocol: what a component kind declares and how its compiled stages look.

A *kind* (a traction circuit, a drive, a wheel–rail contact, …) declares by name and with units

- **parameters**: one row per instance in a float64 table ``p`` (instances × parameters); the
  kind's column constants ``P`` let compiled code write ``p[i, P.mass]``;
- **states**: per instance a block of the flat state vector; instance ``i``'s block starts at
  ``y[x[i]]``, in the order of the declarations (``S.name`` is each state's offset in the block
  when every state before it has count 1);
- **ports**: signals it reads (``in``), writes (``out``), owns as a sum that others add into
  (``sum``, zeroed before each evaluation) or adds into (``add``); each port is ``count``
  consecutive slots of the signal vector ``s``, and instance ``i``'s first slot of port
  ``name`` is ``l[i, L.name]``;
- **stages**: compiled kernels ``stage(t, y, dydt, s, p, l, x, d)`` that read and write the ports
  they declare (``d`` is the kind's float64 data blob, instance ``i``'s part starting at
  ``int(l[i, L.data])``); the assembler orders the stages of all kinds by their signals;
- **events**: root functions, written by the kind's event kernel
  ``events(t, y, g, s, p, l, x, d)`` into ``g[i * len(events) + e]``, and a Python part that acts on
  them between integration segments (:class:`Hybrid`);
- **outputs**: the result variables it fills, taken from ports or states, with dims, units and
  long name.

Components take plain data: numbers, arrays and small dataclasses, never the scenario schema.
"""

from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass, field
from typing import Callable

DIRECTIONS = ("in", "out", "sum", "add")
ROLES = ("rate", "output", "seed", "event")


def columns(names) -> tuple:
    """A named tuple of the column indices 0, 1, … for the names (a constant for numba)."""
    names = tuple(names)
    return namedtuple("Columns", names)(*range(len(names))) if names else ()


@dataclass(frozen=True)
class Parameter:
    """A per-instance parameter [units]; ``discrete`` ones are set between segments."""

    name: str
    units: str
    description: str
    discrete: bool = False
    default: float | None = None


@dataclass(frozen=True)
class State:
    """States of one instance: ``count`` entries (a number or the name of an instance size).

    scale: typical magnitude [units]; each state's absolute tolerance is proportional to it.
    quadrature: an integral nothing reads back (an energy); it gets no Jacobian row.
    """

    name: str
    units: str
    scale: float
    description: str
    count: int | str = 1
    quadrature: bool = False


@dataclass(frozen=True)
class Port:
    """A signal of one instance: ``count`` consecutive slots (a number or an instance size)."""

    name: str
    units: str
    direction: str
    description: str
    count: int | str = 1
    optional: bool = False  # an unconnected in-port reads 0, an unconnected add-port goes nowhere

    def __post_init__(self):
        if self.direction not in DIRECTIONS:
            raise ValueError(f"port {self.name!r}: direction must be one of {DIRECTIONS}")


@dataclass(frozen=True, eq=False)
class Stage:
    """A compiled kernel and the ports it reads and writes.

    role: "rate" runs in every evaluation, "output" only when results are sampled, "seed" gives
    the first guess of an algebraic loop's ports (it runs once, before the loop), "event" where
    the event functions are evaluated (and when results are sampled), not for the rates: a
    signal only events read costs no right-hand side.
    iterations: > 0 marks the stage that closes an algebraic loop (e.g. normal loads that depend on
    the creep forces they cause): the loop's other stages run once after the seed, then this
    stage and the others run ``iterations`` more times, as a fixed-point iteration.
    linear: the stage's contributions (to its own rates and the sums it adds into) are linear in
    the states and signals it reads, with constant coefficients, and every reader of those sums
    is linear in them: its Jacobian block is computed once instead of at every Jacobian.
    rates: the own states whose rates the stage writes (None: all of them).
    rows: which instances the stage serves, a predicate on an instance's parameters (None: all);
    the kernel skips the others itself. Two stages may write the same port for different rows.
    depends: for the Jacobian's sparsity, what a written port (by name) or a state's rate
    (``"rate:<state>"``) depends on: read ports and own states by name. Without an entry, on every
    read port and every own state.
    hubs: written ports (name → typical magnitude [the port's units]) through which many rows
    depend on many states, a few values wide (a drive's speeds, each a sum over all its modes):
    the Jacobian takes them as intermediate variables with columns and rows of their own and
    joins the blocks by the chain rule, so the rows that read them do not make every pair of the
    states behind them share a row (see :mod:`locodyn.system.sparsity`). Not inside algebraic loops.
    hubs_linear: the hubs are linear in the own states with constant coefficients and read
    nothing: their derivative is computed once (as a linear stage's block), not at every Jacobian.
    """

    name: str
    kernel: Callable
    reads: tuple[str, ...] = ()
    writes: tuple[str, ...] = ()
    role: str = "rate"
    iterations: int = 0
    linear: bool = False
    rates: tuple[str, ...] | None = None
    depends: dict = field(default_factory=dict)
    rows: Callable[[dict], bool] | None = None
    hubs: dict = field(default_factory=dict)
    hubs_linear: bool = False

    def serves(self, instance) -> bool:
        return self.rows is None or bool(self.rows(instance.parameters))

    def __post_init__(self):
        if self.role not in ROLES:
            raise ValueError(f"stage {self.name!r}: role must be one of {ROLES}")


@dataclass(frozen=True)
class Event:
    """A root function of each instance: it crosses zero when the event happens."""

    name: str
    direction: int  # −1 falling, +1 rising, 0 either
    description: str


@dataclass(frozen=True)
class Output:
    """A result variable filled from a port's or a state's values (``source``).

    dims: dimensions inside one instance, as (name, labels) pairs, for a source with several
    entries (e.g. a drive's two wheels: (("side", ("left", "right")),)); the instance's own
    coordinates come first.
    """

    variable: str
    source: str
    units: str
    long_name: str
    dims: tuple = ()
    instance_dims: bool = True  # False: a variable of one instance, without its coordinates


class StopRun(Exception):
    """Raised by a kind's Python part to end a run early (e.g. a derailment): the results up to
    then are kept and marked incomplete, with this message."""


class Hybrid:
    """The Python part of a kind: discrete behaviour between integration segments.

    The assembled system calls ``start(y)`` once, ``next_time(t)`` for the next scheduled action,
    ``at_time(t, y)`` at it and ``at_event(row, event, t, y)`` when a root of row ``row``'s event
    ``event`` (its name) was found, and ``finish(t, y)`` at the end. Each may change parameters
    (the system's tables) and reset states in ``y``.
    """

    def start(self, y) -> None:
        pass

    def next_time(self, t: float) -> float:
        return float("inf")

    def at_time(self, t: float, y) -> None:
        pass

    def at_event(self, row: int, event: str, t: float, y) -> None:
        pass

    def finish(self, t: float, y) -> None:
        """The run ended at t [s] in state y."""

    def log(self) -> list:
        """(time [s], text) entries of what happened, for the results' event log."""
        return []


@dataclass(frozen=True)
class Kind:
    """A component kind: its declarations, its compiled stages and its Python part."""

    name: str
    description: str
    parameters: tuple[Parameter, ...] = ()
    states: tuple[State, ...] = ()
    ports: tuple[Port, ...] = ()
    stages: tuple[Stage, ...] = ()
    events: tuple[Event, ...] = ()
    event_kernel: Callable | None = None
    event_reads: tuple[str, ...] = ()
    outputs: tuple[Output, ...] = ()
    uses_data: bool = False
    hybrid: Callable[..., Hybrid] | None = None  # hybrid(system, rows) → Hybrid
    module: str = field(default="", compare=False)

    def __post_init__(self):
        names = [p.name for p in self.ports]
        for stage in self.stages:
            for port in stage.reads + stage.writes:
                if port not in names:
                    raise ValueError(f"kind {self.name!r}, stage {stage.name!r}: unknown port {port!r}")
        for port in self.event_reads:
            if port not in names:
                raise ValueError(f"kind {self.name!r}, events: unknown port {port!r}")
        if self.events and self.event_kernel is None:
            raise ValueError(f"kind {self.name!r} declares events but no event kernel")
        sources = names + [s.name for s in self.states]
        for output in self.outputs:
            if output.source not in sources:
                raise ValueError(f"kind {self.name!r}, output {output.variable!r}: unknown source "
                                 f"{output.source!r}")

    def port(self, name: str) -> Port:
        for port in self.ports:
            if port.name == name:
                return port
        raise KeyError(f"kind {self.name!r} has no port {name!r} (ports: "
                       f"{', '.join(p.name for p in self.ports)})")

    def state(self, name: str) -> State:
        for state in self.states:
            if state.name == name:
                return state
        raise KeyError(f"kind {self.name!r} has no state {name!r}")

    def parameter(self, name: str) -> Parameter:
        for parameter in self.parameters:
            if parameter.name == name:
                return parameter
        raise KeyError(f"kind {self.name!r} has no parameter {name!r}")

    @property
    def link_names(self) -> tuple[str, ...]:
        """Columns of the links table: one per port, then ``data`` if the kind has a blob."""
        return tuple(p.name for p in self.ports) + (("data",) if self.uses_data else ())


def kind_columns(parameters, ports, uses_data=False, states=()):
    """Column constants (P, L, S) of a kind's parameter, link and state declarations.

    Declared in the kind's module before its kernels, so the kernels see them as constants.
    """
    links = [p.name for p in ports] + (["data"] if uses_data else [])
    return (columns(p.name for p in parameters), columns(links), columns(s.name for s in states))

