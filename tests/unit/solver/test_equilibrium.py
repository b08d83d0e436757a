"""Newton's method for steady states with eliminated affine states
(:func:`locodyn.solver.equilibrium.newton_steady_state`), on a problem solved by hand.

A mass on a hardening spring, pushed by a constant force and held back by a creep-like force
C ξ whose state relaxes as L dξ/dt = (a + b x) − V ξ (the shape of a contact's transient
creepage): in the steady state ξ = (a + b x)/V, and x solves the cubic
k x + k3 x³ + C (a + b x)/V = F, which numpy's polynomial roots give independently.
"""

import numpy as np
import pytest

from locodyn.solver.equilibrium import EquilibriumError, newton_steady_state

M, K, K3, F, C, A, B, V, L = 2.0, 50.0, 4e4, 30.0, 8.0, 0.3, 5.0, 20.0, 0.01


def rhs(t, y, dydt, data):
    x, v, xi = y
    dydt[0] = v
    dydt[1] = (F - K * x - K3 * x**3 - C * xi) / M
    dydt[2] = (A + B * x - V * xi) / L


def jacobian(t, y, yp, J, data):
    x = y[0]
    J[:] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = (-K - 3 * K3 * x**2) / M
    J[1, 2] = -C / M
    J[2, 0] = B / L
    J[2, 2] = -V / L


def solve(guess, eliminated=(2,), **kwargs):
    return newton_steady_state(rhs, jacobian, None, np.array(guess, dtype=float), [0, 2], [1, 2],
                               [0.01, 0.01], [1.0, 1.0], eliminated=eliminated,
                               describe=lambda i: ["x", "v", "xi"][i], **kwargs)


def test_the_steady_state_is_the_cubics_root():
    roots = np.roots([K3, 0.0, K + C * B / V, C * A / V - F])
    x = float(roots[np.abs(roots.imag) < 1e-12].real[0])  # the hardening spring: one real root
    for eliminated in ((2,), ()):
        y = solve([0.0, 0.0, 0.0], eliminated=eliminated)
        assert y[0] == pytest.approx(x, rel=1e-9)
        assert y[2] == pytest.approx((A + B * x) / V, rel=1e-9)
        assert y[1] == 0.0  # not an unknown: left as given


def test_far_guess_converges_by_damped_steps():
    """From 1 m away (the cubic term 10⁴ times the linear one there) the damped steps get in."""
    roots = np.roots([K3, 0.0, K + C * B / V, C * A / V - F])
    x = float(roots[np.abs(roots.imag) < 1e-12].real[0])
    assert solve([1.0, 0.0, 0.0])[0] == pytest.approx(x, rel=1e-9)


def test_no_steady_state_names_the_rate_that_stays():
    """A force that nothing balances: dv/dt = 1 + x² > 0 for every x."""

    def pushing(t, y, dydt, data):
        dydt[:] = 0.0
        dydt[1] = 1.0 + y[0] ** 2
        dydt[2] = -y[2]

    def pushing_jacobian(t, y, yp, J, data):
        J[:] = 0.0
        J[1, 0] = 2 * y[0]
        J[2, 2] = -1.0

    with pytest.raises(EquilibriumError, match="rate of v"):
        newton_steady_state(pushing, pushing_jacobian, None, np.zeros(3), [0, 2], [1, 2], [1.0, 1.0],
                            [1.0, 1.0], eliminated=[2], describe=lambda i: ["x", "v", "xi"][i])


def test_an_eliminated_state_must_be_its_own_equation():
    with pytest.raises(ValueError, match="own rate"):
        newton_steady_state(rhs, jacobian, None, np.zeros(3), [0, 2], [2, 1], [0.01, 0.01], [1.0, 1.0],
                            eliminated=[2])
