"""The structured Jacobian (column colouring of the declared sparsity, constant blocks of linear
stages, hub signals joined by the chain rule) against finite-difference references.

References: forward differences, one column at a time, with the same increments
h_j = √ε max(|y_j|, scale_j) the compiled Jacobian uses; where a row depends on one column of a
colour group only (what the colouring guarantees), the grouped difference is the same arithmetic,
so without hubs the two agree to rounding (1e-9 of the largest entry). With hubs the structured
Jacobian takes each factor of the chain rule at its own scale, which is not the same arithmetic:
it is checked against central differences at h = 1e-6 max(|y_j|, scale_j), whose truncation
(h² f‴, ~1e-12 relative) and rounding (ε/h, ~1e-10) errors are far below the forward
differences' own (√ε ≈ 1.5e-8 relative to each function's scale, more where a row mixes terms
of very different sizes). On the toy system that is 1e-6 of each row's largest entry. On the
flexible start-up the structured Jacobian must stay within 1e-4 of each row's largest entry
(measured 2e-5, in the creep rows' dependence on the coupler through the load transfer) and be
no worse than the one-column-at-a-time difference it replaces (4.5e-4 there: a modal velocity's
share of a motor speed is below that speed's rounding at the column's step).
"""

import numpy as np
import pytest

from locodyn.simulation import build
from locodyn.system.assembler import SystemBuilder
from locodyn.system.codegen import compile_system, fill_linear_block, userdata

from locodyn.system.assembler import AssemblyError

from .toy_kinds import (CUBIC_DAMPER, LINEAR_SPRING, POINT_MASS, connect_pair, line_kind,
                        rotor_kind)

FD_STEP = 1.49e-8


def dense_jacobian(rhs, y, data, scales):
    n = y.size
    base = np.zeros(n)
    rhs(0.0, y, base, data)
    jacobian = np.zeros((n, n))
    for j in range(n):
        shifted = y.copy()
        h = FD_STEP * max(abs(y[j]), scales[j])
        shifted[j] += h
        perturbed = np.zeros(n)
        rhs(0.0, shifted, perturbed, data)
        jacobian[:, j] = (perturbed - base) / h
    return jacobian


def central_jacobian(rhs, y, data, scales, t=0.0):
    n = y.size
    jacobian = np.zeros((n, n))
    up, down = np.zeros(n), np.zeros(n)
    for j in range(n):
        h = 1e-6 * max(abs(y[j]), scales[j])
        shifted = y.copy()
        shifted[j] += h
        rhs(t, shifted, up, data)
        shifted[j] -= 2 * h
        rhs(t, shifted, down, data)
        jacobian[:, j] = (up - down) / (2 * h)
    return jacobian


def row_error(jacobian, reference, rows):
    """Largest difference relative to each row's largest reference entry."""
    scale = np.abs(reference[rows]).max(axis=1, keepdims=True)
    scale[scale == 0.0] = 1.0
    return (np.abs(jacobian[rows] - reference[rows]) / scale).max()


def chain(masses=5):
    """Masses in a chain of linear springs, the first and last also joined by a cubic damper."""
    builder = SystemBuilder()
    bodies = [builder.add(POINT_MASS, f"m{k}", {"mass": 10.0 + k}) for k in range(masses)]
    for k in range(masses - 1):
        spring = builder.add(LINEAR_SPRING, f"k{k}", {"stiffness": 1e4 * (k + 1), "damping": 50.0})
        connect_pair(builder, spring, bodies[k], bodies[k + 1])
    damper = builder.add(CUBIC_DAMPER, "c", {"coefficient": 300.0})
    connect_pair(builder, damper, bodies[0], bodies[-1])
    return builder.build()


def test_toy_chain_jacobian_with_linear_blocks():
    system = chain()
    compiled = compile_system(system)
    data = userdata(system)
    fill_linear_block(compiled, system, data)
    y = np.random.default_rng(1).normal(size=system.state_count)
    n = y.size
    structured = np.zeros((n, n))
    compiled.jacobian(0.0, y, np.zeros(n), structured, data)
    reference = dense_jacobian(compiled.rhs, y, data, system.scales())
    assert np.abs(structured - reference).max() <= 1e-6 * np.abs(reference).max()
    # the springs are linear: the finite differences cover only the damper's columns
    assert system.has_linear
    colours = int(system.colours.max()) + 1
    assert colours < n


def test_declared_pattern_holds_every_nonzero_of_the_chain():
    system = chain()
    compiled = compile_system(system)
    data = userdata(system)
    y = np.random.default_rng(2).normal(size=system.state_count)
    reference = dense_jacobian(compiled.rhs, y, data, system.scales())
    assert not (np.abs(reference) > 0)[~system.pattern].any()


@pytest.fixture(scope="module", params=["eu07-startup", "eu07-flexible-slip"])
def built(request):
    simulation = build(request.param)
    system = simulation.system
    y = np.zeros(system.state_count)
    for hybrid in system.hybrids:
        hybrid.start(y)
    # series-parallel, field weakening on: the connection whose pattern is the widest
    control = next(h for h in system.hybrids if hasattr(h, "units"))
    _, _, _, controller = control.units[0]
    controller.position, controller.weakening = 43, 3
    control._apply(control.units[0], y)
    rng = np.random.default_rng(3)
    y = system.scales() * rng.uniform(0.5, 1.5, system.state_count)
    return simulation, y


def test_builtin_systems_pattern_and_coloured_jacobian(built):
    simulation, y = built
    system, compiled, data = simulation.system, simulation.compiled, simulation.userdata
    n = y.size
    reference = dense_jacobian(compiled.rhs, y, data, system.scales())
    rows = ~system.quadrature
    assert not (np.abs(reference[rows]) > 0)[~system.pattern[rows]].any()
    structured = np.zeros((n, n))
    compiled.jacobian(0.0, y, np.zeros(n), structured, data)
    if system.hub_slots:  # the flexible drives' speeds and mesh sums
        central = central_jacobian(compiled.rhs, y, data, system.scales())
        error = row_error(structured, central, rows)
        assert error <= 1e-4
        assert error <= row_error(reference, central, rows)
    else:
        assert np.abs(structured[rows] - reference[rows]).max() <= 1e-9 * np.abs(reference[rows]).max()
    # energy accumulators are quadratures: no Jacobian rows, no finite-difference columns
    assert not structured[system.quadrature].any()
    colours = int(system.colours.max()) + 1
    assert colours + 1 < n + 1



def rotors(hubs: bool, modes=6):
    """Two rotors of ``modes`` coordinates coupled through a line (see toy_kinds)."""
    builder = SystemBuilder()
    rotor, line = rotor_kind(hubs), line_kind(hubs)
    a = builder.add(rotor, "a", {"damping": 2.0, "modes": modes}, sizes={"modes": modes})
    b = builder.add(rotor, "b", {"damping": 3.0, "modes": modes}, sizes={"modes": modes})
    coupling = builder.add(line, "line")
    builder.connect(coupling, "speed_a", (a, "speed"))
    builder.connect(coupling, "speed_b", (b, "speed"))
    builder.connect(a, "torque", (coupling, "torque"))
    builder.connect(b, "torque", (coupling, "torque"))
    return builder.build()


def test_hubs_join_by_the_chain_rule():
    """A linear hub (each rotor's speed) feeding a nonlinear one (the line's torque, so G_σ is
    used), read by every rate: the same Jacobian as without hubs, from far fewer evaluations."""
    y = np.random.default_rng(4).normal(size=12)
    results = {}
    for hubs in (False, True):
        system = rotors(hubs)
        compiled = compile_system(system)
        data = userdata(system)
        fill_linear_block(compiled, system, data)
        structured = np.zeros((12, 12))
        compiled.jacobian(0.0, y, np.zeros(12), structured, data)
        results[hubs] = (system, structured, central_jacobian(compiled.rhs, y, data, system.scales()))
    plain, with_hubs = results[False], results[True]
    assert np.array_equal(plain[2], with_hubs[2])  # the same function
    rows = ~plain[0].quadrature
    assert row_error(with_hubs[1], with_hubs[2], rows) <= 1e-6
    assert row_error(plain[1], plain[2], rows) <= 1e-6
    # without hubs all twelve states share rows; with them a rotor's rates still depend on its
    # own block of states (six colours), but the two rotors share those colours, and the hubs
    # take one more
    assert int(plain[0].colours.max()) + 1 == 12
    assert int(with_hubs[0].colours.max()) + 1 == 7
    assert len(with_hubs[0].hub_slots) == 3 and with_hubs[0].hub_linear.tolist() == [True, True, False]


def test_hub_declarations_are_checked():
    from locodyn.components.base import Kind, Stage

    from .toy_kinds import LINE_PORTS, line_torque

    def build_with(stage):
        builder = SystemBuilder()
        kind = Kind(name=f"toy_bad_{stage.name}", description="", parameters=(), ports=LINE_PORTS,
                    stages=(stage,))
        line = builder.add(kind, "line")
        for side in ("a", "b"):
            rotor = builder.add(rotor_kind(False), side, {"damping": 1.0, "modes": 2},
                                sizes={"modes": 2})
            builder.connect(line, f"speed_{side}", (rotor, "speed"))
            builder.connect(rotor, "torque", (line, "torque"))
        return builder.build()

    with pytest.raises(AssemblyError, match="must be an out port"):
        build_with(Stage("a", line_torque, reads=("speed_a", "speed_b"), writes=("torque",),
                         hubs={"speed_a": 1.0}))
    with pytest.raises(AssemblyError, match="positive typical magnitude"):
        build_with(Stage("b", line_torque, reads=("speed_a", "speed_b"), writes=("torque",),
                         hubs={"torque": 0.0}))
    with pytest.raises(AssemblyError, match="own states only"):
        build_with(Stage("c", line_torque, reads=("speed_a", "speed_b"), writes=("torque",),
                         hubs={"torque": 1.0}, hubs_linear=True))
