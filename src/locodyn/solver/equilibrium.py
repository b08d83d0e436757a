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
    dydt = np.zeros_like(y)
    scale = np.asarray(scales, dtype=float)
    rate_scale = np.asarray(rate_scales, dtype=float)

    def residual(x):
        y[unknowns] = x * scale
        rhs(t, y, dydt, userdata)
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
