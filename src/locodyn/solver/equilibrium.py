"""A steady state of the compiled system: the states that make chosen rates vanish.

For a vehicle at rest or rolling steadily, the positions of its bodies, their creepages and
their wheelsets' spin settle where the accelerations, the creep rates and the spin's rate are
zero. Given which states are unknown and which rates must vanish (as many), Powell's hybrid
method (MINPACK through scipy) finds them from a first guess, on the states divided by their
typical scales so that every unknown weighs the same.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import root

from .segments import readonly


class EquilibriumError(ValueError):
    """No steady state found; the message says how far the rates stayed from zero (a
    ValueError: the scenario asks for a start the model cannot settle into)."""


def steady_state(rhs, userdata, y0, unknowns, equations, scales, rate_scales, t=0.0,
                 tolerance=1e-3, describe=None) -> np.ndarray:
    """y with ``y[unknowns]`` such that the rates ``f(y)[equations]`` vanish.

    rhs(t, y, dydt, userdata) the compiled right-hand side; y0 the state holding every other
    state's value and the first guess; scales the unknowns' typical scales, rate_scales the
    equations' (the residual is divided by them); tolerance on that scaled residual.
    """
    unknowns = np.asarray(unknowns, dtype=np.int64)
    equations = np.asarray(equations, dtype=np.int64)
    if unknowns.size != equations.size:
        raise ValueError(f"{unknowns.size} unknowns for {equations.size} equations")
    y = np.array(y0, dtype=float)
    state = readonly(y)
    dydt = np.zeros_like(y)
    scale = np.asarray(scales, dtype=float)
    rate_scale = np.asarray(rate_scales, dtype=float)

    def residual(x):
        y[unknowns] = x * scale
        rhs(t, state, dydt, userdata)
        return dydt[equations] / rate_scale

    solution = root(residual, y[unknowns] / scale, method="hybr", options={"xtol": 1e-12, "maxfev": 20000})
    worst = float(np.max(np.abs(residual(solution.x)))) if equations.size else 0.0
    if not worst <= tolerance:
        index = int(equations[np.argmax(np.abs(residual(solution.x)))])
        where = describe(index) if describe is not None else f"state {index}"
        raise EquilibriumError(f"no steady state found ({' '.join(solution.message.split())}): the rate of "
                               f"{where} stays at {worst:.3g} of its scale")
    y[unknowns] = solution.x * scale
    return y


def newton_steady_state(rhs, jacobian, userdata, y0, unknowns, equations, scales, rate_scales,
                        eliminated=(), t=0.0, tolerance=1e-3, max_iterations=30,
                        max_step=5.0, describe=None) -> np.ndarray:
    """The same steady state as :func:`steady_state`, by Newton's method on a reduced problem.

    ``eliminated``: unknowns whose own rate is their equation and is affine in that state alone,
    ``f_k(y) = a_k(rest) − b_k(rest)·y_k`` with the rest of y fixed (a contact's transient
    creepages: dξ/dt = (slip − V ξ)/L, whose kinematic slip, rolling speed V and relaxation
    length L do not depend on ξ). Each evaluation sets them exactly (two calls of ``rhs`` give
    a_k and b_k), so the iteration runs on the others only. This takes out of the Jacobian the
    fastest relaxations (V/L up to 10⁵ 1/s against body accelerations of order 10), which left
    the full problem too ill-conditioned for a first guess far from the solution.

    ``jacobian(t, y, yp, J, userdata)`` the compiled Jacobian of ``rhs``; the reduced Jacobian is
    its Schur complement over the eliminated states. Each step is damped (halved until the sum
    of squares of the scaled residual falls, Armijo) and at most ``max_step`` in every scaled
    unknown. Raises :class:`EquilibriumError` when the scaled residual stays above ``tolerance``.
    """
    unknowns = np.asarray(unknowns, dtype=np.int64)
    equations = np.asarray(equations, dtype=np.int64)
    if unknowns.size != equations.size:
        raise ValueError(f"{unknowns.size} unknowns for {equations.size} equations")
    scale = np.asarray(scales, dtype=float)
    rate_scale = np.asarray(rate_scales, dtype=float)
    eliminated = np.asarray(eliminated, dtype=np.int64)
    inner = np.isin(unknowns, eliminated)
    if not np.array_equal(unknowns[inner], equations[inner]):
        raise ValueError("an eliminated unknown must have its own rate as its equation")
    outer_u, outer_e = unknowns[~inner], equations[~inner]
    outer_scale, outer_rate = scale[~inner], rate_scale[~inner]
    el = unknowns[inner]
    el_scale = scale[inner]
    y = np.array(y0, dtype=float)
    dydt = np.zeros_like(y)
    state, rates = readonly(y), readonly(dydt)
    shifted = np.zeros_like(y)
    J = np.zeros((y.size, y.size))

    def evaluate(x):
        y[outer_u] = x * outer_scale
        if el.size:
            rhs(t, state, dydt, userdata)
            base, rate = y[el].copy(), dydt[el].copy()
            y[el] = base + el_scale
            rhs(t, state, shifted, userdata)
            slope = (shifted[el] - rate) / el_scale  # −b_k
            with np.errstate(divide="ignore", invalid="ignore"):
                y[el] = np.where(slope != 0.0, base - rate / slope, base)
        rhs(t, state, dydt, userdata)
        return dydt[outer_e] / outer_rate

    def reduced_jacobian():
        jacobian(t, state, rates, J, userdata)
        A = J[np.ix_(outer_e, outer_u)]
        if el.size:
            D = J[np.ix_(el, el)]
            A = A - J[np.ix_(outer_e, el)] @ np.linalg.solve(D, J[np.ix_(el, outer_u)])
        return A * outer_scale[None, :] / outer_rate[:, None]

    x = y[outer_u] / outer_scale
    r = evaluate(x)
    f = 0.5 * float(r @ r)
    message = "the iteration limit was reached"
    for _ in range(max_iterations):
        if not np.isfinite(f):
            message = "the residual is not finite at the first guess"
            break
        if np.max(np.abs(r), initial=0.0) <= 1e-9:
            break
        # y holds the state at x (evaluate leaves it there): its Jacobian
        try:
            step = np.linalg.solve(reduced_jacobian(), -r)
        except np.linalg.LinAlgError:
            message = "the Jacobian is singular"
            break
        largest = np.max(np.abs(step), initial=0.0)
        if largest > max_step:
            step *= max_step / largest
        lam = 1.0
        while lam >= 1e-3:
            trial = evaluate(x + lam * step)
            g = 0.5 * float(trial @ trial)
            if np.isfinite(g) and g <= (1.0 - 1e-4 * lam) * f:
                break
            lam *= 0.5
        else:
            evaluate(x)  # back to the last iterate
            message = "no step reduces the residual"
            break
        x, r, f = x + lam * step, trial, g
    evaluate(x)  # y and its rates dydt at the last iterate
    full = dydt[equations] / rate_scale
    worst = float(np.max(np.abs(full))) if equations.size else 0.0
    if not worst <= tolerance:
        index = int(equations[np.argmax(np.abs(full))]) if np.all(np.isfinite(full)) else int(equations[0])
        where = describe(index) if describe is not None else f"state {index}"
        raise EquilibriumError(f"no steady state found ({message}): the rate of {where} stays at "
                               f"{worst:.3g} of its scale")
    return y
