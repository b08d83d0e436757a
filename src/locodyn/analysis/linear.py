r"""Linearisation of an assembled multibody system about its steady state at a held speed.

The vehicle runs at speed V on the ideal track (no irregularities) at the scenario's start
position: straight track, or a constant curve (the steady state then includes the curving
equilibrium). With the speed held, V is a parameter, and the perturbation equations are

.. math:: \dot{\delta y} = A\,\delta y, \qquad A = \partial f/\partial y\,|_{y_s(V)}

over the dynamic states: every state but the energy quadratures (outputs, nothing reads them),
the carbody's arc length σ (the track is uniform along it, so σ is a neutral coordinate) and its
speed V (held), and a body coordinate that is not a state of its own (a wheelset's pitch, whose
rotation is its drive's spin, and that pitch's rate). The creep states are linearised where the
wheels roll, at the steady creepages of speed V (transient creep, so the creep forces' lag at
the relaxation length is part of A).

A is the system's compiled Jacobian (column-coloured forward differences with the relative step
√ε of :mod:`locodyn.system.codegen`), or central differences with a chosen relative step; the
step-size study :func:`jacobian_step_study` shows the eigenvalues converging.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..simulation import HybridDispatch, Simulation, build, resolve_scenario, track_run
from ..solver.segments import integrate, readonly
from ..solver.equilibrium import EquilibriumError, newton_steady_state, steady_state
from ..components import wheelset_contact
from ..vehicle.multibody import rail_irregularities, steady_state_problem
from ._checks import checked
from .errors import EvaluationError

__all__ = ["LinearModel", "Linearisation", "dynamic_states", "jacobian_step_study", "prepare"]

RAMP_START, RAMP_STEPS = 5.0, 6  # [m/s], speeds of a continuation ramp
SETTLE_TIMES = (0.25, 0.25, 0.5, 1.0, 2.0)  # [s] of motion in turn, from a poor first guess
SETTLE_RTOL = 1e-4  # the settling's path needs no accuracy: Newton's method gives the state
CENTRAL_STEP = 1e-6  # relative to each state's typical scale (study: jacobian_step_study)


def dynamic_states(system) -> np.ndarray:
    """Indices of the states that take part in the linear dynamics (see the module's rule)."""
    drop = set(np.flatnonzero(system.quadrature).tolist())
    for instance in system.instances:
        if instance.kind.name != "rigid_body":
            continue
        o, p = instance.state_offset, instance.parameters
        if p["reference"] > 0.5:
            drop.add(o)  # σ
            if p["hold_speed"] > 0.5:
                drop.add(o + 6)  # V, a parameter
        if p["pitch_free"] < 0.5:
            drop.update((o + 4, o + 10))
    return np.array([i for i in range(system.state_count) if i not in drop], dtype=np.int64)


@dataclass
class LinearModel:
    """The linear model at one speed: ``matrix`` A [1/s, in SI per state] over ``states``
    (indices into the system's state vector, named by ``names``), about ``steady`` (the whole
    state vector) at ``speed`` [m/s]."""

    speed: float
    matrix: np.ndarray
    states: np.ndarray
    names: list
    steady: np.ndarray


class Linearisation:
    """A multibody scenario prepared for linearisation: built once with the speed held and the
    rails ideal; :meth:`at` gives the steady state and the linear model at any speed.

    ``scenario``: a built-in name, a TOML path, a dict or a Scenario with ``model = "multibody"``.
    """

    def __init__(self, scenario, overrides: dict | None = None):
        parsed, _ = resolve_scenario(scenario, overrides)
        if parsed.model != "multibody":
            raise EvaluationError(f"model = {parsed.model!r}: a linearisation needs a multibody scenario "
                                  f"(model = \"multibody\")")
        start = parsed.start.model_dump()
        start["hold_speed"] = True
        start["speed"] = 0.0  # built at rest (its steady state is the easy one); speeds come later
        self.scenario = parsed.model_copy(update={"start": start})
        self.simulation: Simulation = build(self.scenario)
        self.system = self.simulation.system
        rail_irregularities(self.system)[:] = 0.0  # the ideal track
        self.system.keep_initial()  # ... also after a reset
        self.run = track_run(self.scenario)
        self.states = dynamic_states(self.system)
        self.names = [self.system.describe_state(i) for i in self.states]
        self._guess: np.ndarray | None = None
        self._reference_speed = next(i.state_offset + 6 for i in self.system.instances
                                     if i.kind.name == "rigid_body" and i.parameters["reference"] > 0.5)
        self._spin = np.array([i.state_offset for i in self.system.instances
                               if i.kind.name in ("rigid_drive", "wheelset_rotation")], dtype=np.int64)
        self._creep = np.array([j for i in self.system.instances if i.kind.name == "wheelset_contact"
                                for j in range(i.state_offset, i.state_offset + 3 * wheelset_contact.POINTS)],
                               dtype=np.int64)
        # a trailing train's or consist's speeds: equal to the vehicle's in a steady state
        self._train_speeds = np.array([j for i in self.system.instances for j in (
            [i.state_offset + 1] if i.kind.name == "trailing_train" else
            range(i.state_offset + i.count("groups"), i.state_offset + 2 * i.count("groups"))
            if i.kind.name == "train_consist" else [])], dtype=np.int64)
        # the bodies' rates relative to their track frames: zero in a steady state
        self._relative_rates = np.array([i.state_offset + 6 + c for i in self.system.instances
                                         if i.kind.name == "rigid_body" for c in range(6)
                                         if not (c == 0 and i.parameters["reference"] > 0.5)],
                                        dtype=np.int64)

    def newton(self, speed: float, first: np.ndarray) -> np.ndarray:
        """The steady state at ``speed`` [m/s] by Newton's method from ``first`` (the whole state
        vector; its speed and spins are set to ``speed``, its bodies' relative rates to zero),
        with the contacts' creep states eliminated
        (:func:`~locodyn.solver.equilibrium.newton_steady_state`). Raises EquilibriumError."""
        speed = float(speed)
        system, compiled = self.system, self.simulation.compiled
        y0, unknowns, equations, scales, rate_scales = steady_state_problem(
            system, replace(self.run, initial_speed=speed))
        guess = self._at_speed(first, speed, y0)
        guess[self._relative_rates] = 0.0
        return newton_steady_state(compiled.rhs, compiled.jacobian, self.simulation.userdata, guess,
                                   unknowns, equations, scales, rate_scales, eliminated=self._creep,
                                   describe=system.describe_state)

    def _at_speed(self, state: np.ndarray, speed: float, y0: np.ndarray) -> np.ndarray:
        """A copy of ``state`` running at ``speed`` [m/s]: the reference frame's and any train's
        speed set, the spins scaled to it (taken from ``y0`` when ``state`` is at rest)."""
        y = np.array(state, dtype=float)
        if y[self._reference_speed] > 0.0:
            y[self._spin] *= speed / y[self._reference_speed]
        else:
            y[self._spin] = y0[self._spin]
        y[self._reference_speed] = speed
        y[self._train_speeds] = speed
        return y

    def steady(self, speed: float, ramp: bool = True) -> np.ndarray:
        """The steady state [SI per state] at ``speed`` [m/s] (> 0) on the ideal track."""
        speed = float(checked("speed", speed, low=0.0, low_open=True))
        system, compiled = self.system, self.simulation.compiled
        y0, unknowns, equations, scales, rate_scales = steady_state_problem(
            system, replace(self.run, initial_speed=speed))
        solve = lambda first: steady_state(compiled.rhs, self.simulation.userdata, first, unknowns,
                                           equations, scales, rate_scales, describe=system.describe_state)
        guess = self._guess
        self._guess = None
        try:
            y = solve(y0)
        except EquilibriumError:
            y = None
            if guess is not None:  # continuation from the last speed, the spin scaled to V/r
                try:
                    y = solve(self._at_speed(guess, speed, y0))
                except EquilibriumError:
                    y = None
            if y is None and ramp and speed > RAMP_START:  # a ramp in speed from a slow steady state
                try:
                    for v in np.linspace(RAMP_START, speed, RAMP_STEPS)[:-1]:
                        self.steady(float(v), ramp=False)
                    return self.steady(speed, ramp=False)
                except EquilibriumError:
                    y = None
            if y is None and not ramp:
                raise EquilibriumError(f"no steady state found at {speed:g} m/s")
            if y is None:  # let the motion settle from the rest state, rolling
                y = self.settled(speed, self.simulation.initial)
        self._guess = y
        return y

    def settled(self, speed: float, first: np.ndarray) -> np.ndarray:
        """The steady state at ``speed`` [m/s] by Newton's method (:meth:`newton`) from where
        the motion goes from ``first`` (the whole state vector, moved to ``speed``), tried
        after each of the SETTLE_TIMES [s] of simulated time in turn until it converges.

        The settling brings the wheelsets past the contact geometry's jumps that stop Newton's
        method from far away; it need not settle the slow modes (the carbody's sway keeps rates
        of some cm/s for seconds), which Newton's method, the rates set to zero, then does.
        EquilibriumError names the largest rate left when the motion never settles (a wheelset
        chattering on its flange)."""
        y0 = steady_state_problem(self.system, replace(self.run, initial_speed=speed))[0]
        failure, y = "", self._at_speed(first, speed, y0)
        for duration in SETTLE_TIMES:
            y = self._settle(y, duration)
            try:
                return self.newton(speed, y)
            except EquilibriumError as exc:
                failure = str(exc)
        rates = np.abs(y[self._relative_rates])
        k = int(np.argmax(rates))
        raise EquilibriumError(f"at {speed:g} m/s, after letting the motion settle for "
                               f"{sum(SETTLE_TIMES):g} s (its largest rate relative to the track "
                               f"then: {self.system.describe_state(int(self._relative_rates[k]))} = "
                               f"{y[self._relative_rates[k]]:.3g}): {failure}")

    def _settle(self, y0: np.ndarray, duration: float) -> np.ndarray:
        sim, system = self.simulation, self.system
        system.reset()
        y = y0.copy()
        for hybrid in system.hybrids:
            hybrid.start(y)
        result = integrate(sim.compiled.rhs, sim.compiled.events, system.event_directions,
                           sim.compiled.sample, sim.userdata, y, HybridDispatch(system), duration,
                           duration, system.output_indices.size, SETTLE_RTOL,
                           sim.atol() * (SETTLE_RTOL / sim.scenario.solver.rtol),
                           jacobian=sim.compiled.jacobian, sparsity=sim.sparsity())
        system.reset()
        if not result.complete:
            raise EquilibriumError(f"no steady state found: the motion did not settle ({result.message})")
        return result.final_state

    def jacobian(self, y: np.ndarray, method: str = "compiled", step: float = CENTRAL_STEP) -> np.ndarray:
        """∂f/∂y [SI] of the whole system at ``y``: ``"compiled"`` (the system's own) or
        ``"central"`` differences with relative ``step`` of each state's typical scale."""
        n = self.system.state_count
        compiled, data = self.simulation.compiled, self.simulation.userdata
        if method == "compiled":
            J = np.zeros((n, n))
            compiled.jacobian(0.0, readonly(y), readonly(np.zeros(n)), J, data)
            return J
        if method != "central":
            raise EvaluationError(f"method = {method!r}: allowed: 'compiled', 'central'")
        scales = self.system.scales()
        J = np.zeros((n, n))
        plus, minus = np.zeros(n), np.zeros(n)
        shifted = y.copy()
        state = readonly(shifted)
        for j in self.states:
            h = step * scales[j]
            shifted[j] = y[j] + h
            compiled.rhs(0.0, state, plus, data)
            shifted[j] = y[j] - h
            compiled.rhs(0.0, state, minus, data)
            shifted[j] = y[j]
            J[:, j] = (plus - minus) / (2.0 * h)
        return J

    def at(self, speed: float, method: str = "compiled", step: float = CENTRAL_STEP) -> LinearModel:
        """The linear model at ``speed`` [m/s]."""
        y = self.steady(speed)
        J = self.jacobian(y, method, step)
        A = J[np.ix_(self.states, self.states)]
        return LinearModel(float(speed), A, self.states, self.names, y)


def jacobian_step_study(linearisation: Linearisation, speed: float,
                        steps=(1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7), max_frequency: float = 30.0):
    """Eigenvalues [1/s] of the central-difference model at each relative step against the
    compiled model's, at ``speed`` [m/s]: for each step the largest distance |Δλ| [1/s] of the
    oscillatory eigenvalues up to ``max_frequency`` [Hz] to the nearest compiled eigenvalue,
    relative to |λ|. Returns ``(steps, relative_deviation)``."""
    reference = np.linalg.eigvals(linearisation.at(speed).matrix)
    chosen = reference[(reference.imag > 1e-6) & (np.abs(reference) < 2 * np.pi * max_frequency)]
    deviations = []
    for step in steps:
        values = np.linalg.eigvals(linearisation.at(speed, "central", step).matrix)
        distance = np.min(np.abs(chosen[:, None] - values[None, :]), axis=1) / np.abs(chosen)
        deviations.append(float(distance.max()))
    return np.asarray(steps, float), np.asarray(deviations)


def prepare(scenario, overrides: dict | None = None) -> Linearisation:
    """A :class:`Linearisation` of ``scenario`` (built once; reuse it for many speeds)."""
    return Linearisation(scenario, overrides)
