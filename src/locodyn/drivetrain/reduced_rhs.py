"""Compiled right-hand side of the reduced (modal) drive train, for the coupled simulation.

Equations, with modal coordinates η (m of them), modal masses μ, inputs u (n_in), outputs y:

    η̈ = G u − D η̇ − Λ η
        + g_m (F_lin − F)                       (backlash or mesh-stiffness variation on)
        − ½ ∂k/∂θ d² w_g / μ                    (mesh-stiffness variation: the potential's θ term)
        + (w_p T_f,p + w_g T_f,g) / μ           (tooth friction, gear efficiency η < 1)
    y  = C_q η + C_v η̇ + D_u u + D_f (T_f,p, T_f,g)   (mesh outputs replaced, see below)

Λ = diag(ω²) (0 for the rigid rotation), D the modal damping per unit modal mass, G the modal
input matrix, D_u the static correction of the truncated modes for the inputs, D_f the same for
the friction torques. The mesh: δ = s_q·η + s_u·u and δ̇ = s_q·η̇ its deformation and rate
[m], θ = w_g·η the gear angle [rad] (η₀ is the reference wheel's angle), ω_p = w_p·η̇ and
ω_g = w_g·η̇ the pinion and gear speeds [rad/s]. The mesh stiffness is k(θ) with variation on
(:mod:`.mesh_stiffness`), else the mean k̄; the mesh force F is k δ + c δ̇, or the dead-zone
force with backlash on (d = |δ| − b/2 in contact); F_lin = k̄ δ + c δ̇ is what Λ and D hold.
The friction torques (:mod:`.mesh_friction`) oppose each wheel's rotation; with static
correction their own effect on δ through the truncated modes is included:
F = F₀ / (1 + a σ(F₀)), a = k c (s_f,p r_bp σ_p + s_f,g r_bg σ_g).
Mesh outputs: force F, gear side r_bg F + T_f,g (what the gear receives), pinion side
r_bp F − T_f,p (what the pinion delivers).

All arrays live in one flat float64 parameter vector (``ReducedDrivetrain.pack()``), layout
version 2:

    [0] layout version (2)   [1] m   [2] n_in   [3] n_out   [4] backlash on (0/1)
    [5] backlash b [m]   [6] mean mesh stiffness k̄ [N/m]   [7] mesh damping c [N·s/m]
    [8] gear base radius r_bg [m] (gear-side torque arm)   [9] index of the gear-side mesh-torque
    output (−1: none)   [10] index of the mesh-force output (−1: none)   [11] D is diagonal (1/0)
    [12] a gear mesh is present (1/0)   [13] friction share c = (1 − η)/(1 + η) (0: lossless)
    [14] pinion base radius r_bp [m]   [15] index of the pinion-side mesh-torque output (−1)
    [16] mesh-stiffness variation on (0/1)   [17] gear teeth z   [18] contact ratio ε_α
    [19] single-tooth stiffness k_s [N/m]   [20] double-tooth stiffness k_d [N/m]
    [21] transition (fraction of a tooth period)   [22] friction speed scale v_s [m/s]
    [23] friction force scale F_s [N]   [24] s_f,p, [25] s_f,g: mesh deformation per unit
    friction torque on pinion, gear through the truncated modes [m/(N·m)]
    then, row-major: Λ (m), D (m·m), G (m·n_in), C_q (n_out·m), C_v (n_out·m), D_u (n_out·n_in),
    s_q (m), s_u (n_in), g_m (m), w_p (m), w_g (m), 1/μ (m), D_f (n_out·2)

Entries [0]-[11] and the order of the first nine arrays are those of layout version 1. Copy
the vector anywhere into a larger parameter array and pass the slice.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .mesh_force import gear_mesh_force
from .mesh_friction import mesh_friction_torques, smooth_sign
from .mesh_stiffness import mesh_stiffness_at

HEADER_SIZE = 26
LAYOUT_VERSION = 2.0


@njit(cache=True)
def _offsets(m, n_in, n_out):
    o_lambda = HEADER_SIZE
    o_damping = o_lambda + m
    o_input = o_damping + m * m
    o_cq = o_input + m * n_in
    o_cv = o_cq + n_out * m
    o_du = o_cv + n_out * m
    o_sq = o_du + n_out * n_in
    o_su = o_sq + m
    o_gm = o_su + n_in
    o_wp = o_gm + m
    o_wg = o_wp + m
    o_inverse_mass = o_wg + m
    o_df = o_inverse_mass + m
    end = o_df + 2 * n_out
    return o_lambda, o_damping, o_input, o_cq, o_cv, o_du, o_sq, o_su, o_gm, o_wp, o_wg, o_inverse_mass, o_df, end


packed_offsets = _offsets
"""Start of each array in the packed vector:
(Λ, D, G, C_q, C_v, D_u, s_q, s_u, g_m, w_p, w_g, 1/μ, D_f, end)."""


@njit(cache=True)
def packed_size(m, n_in, n_out):
    """Length of the flat parameter vector for m modes, n_in inputs, n_out outputs."""
    return _offsets(m, n_in, n_out)[-1]


@njit(cache=True)
def _dot(params, start, values):
    total = 0.0
    for i in range(values.shape[0]):
        total += params[start + i] * values[i]
    return total


@njit(cache=True)
def mesh_projections(q, qd, params, out):
    """The modal sums the mesh state needs, into ``out`` (5): s_q·η [m], s_q·η̇ [m/s], w_g·η
    [rad], w_p·η̇, w_g·η̇ [rad/s] (linear in the modal states)."""
    m = int(params[1])
    o = _offsets(m, int(params[2]), int(params[3]))
    for k in range(5):
        out[k] = 0.0
    if not (_rates_need_mesh(params) or _loss_needs_mesh(params)):
        return  # only the mesh state reads them
    out[0] = _dot(params, o[6], q)
    out[1] = _dot(params, o[6], qd)
    if params[16] != 0.0:  # the gear angle sets the mesh stiffness
        out[2] = _dot(params, o[10], q)
    if params[13] != 0.0:  # the wheels' speeds set the tooth friction
        out[3] = _dot(params, o[9], qd)
        out[4] = _dot(params, o[10], qd)


@njit(cache=True)
def _mesh_state(q, qd, inputs, params):
    """The mesh: force F [N], friction torques T_f,p, T_f,g [N·m], deformation δ [m] and rate
    [m/s], elastic deflection d [m], k and ∂k/∂θ [N/m, N/m/rad], pinion and gear speeds [rad/s]."""
    m = int(params[1])
    o = _offsets(m, int(params[2]), int(params[3]))
    return _mesh_state_at(_dot(params, o[6], q), _dot(params, o[6], qd), _dot(params, o[10], q),
                          _dot(params, o[9], qd), _dot(params, o[10], qd), inputs, params)


@njit(cache=True)
def _mesh_state_at(sq_q, sq_qd, wg_q, wp_qd, wg_qd, inputs, params):
    """:func:`_mesh_state` from the modal sums of :func:`mesh_projections`."""
    m = int(params[1])
    n_in = int(params[2])
    n_out = int(params[3])
    o = _offsets(m, n_in, n_out)
    delta = sq_q + _dot(params, o[7], inputs)
    rate = sq_qd
    stiffness = params[6]
    stiffness_slope = 0.0
    if params[16] != 0.0:
        stiffness, stiffness_slope = mesh_stiffness_at(
            wg_q, params[17], params[18], params[19], params[20], params[21])
    damping = params[7]
    if params[4] != 0.0:
        half = 0.5 * params[5]
        force = gear_mesh_force(delta, rate, stiffness, damping, params[5])
        deflection = delta - half if delta > half else (delta + half if delta < -half else 0.0)
    else:
        force = stiffness * delta + damping * rate
        deflection = delta
    pinion_speed = 0.0
    gear_speed = 0.0
    friction_pinion = 0.0
    friction_gear = 0.0
    share = params[13]
    if share != 0.0:
        pinion_speed = wp_qd
        gear_speed = wg_qd
        r_p = params[14]
        r_g = params[8]
        v_s = params[22]
        coupling = stiffness * share * (params[24] * r_p * smooth_sign(r_p * pinion_speed, v_s)
                                        + params[25] * r_g * smooth_sign(r_g * gear_speed, v_s))
        force = force / (1.0 + coupling * smooth_sign(force, params[23]))
        friction_pinion, friction_gear = mesh_friction_torques(
            force, pinion_speed, gear_speed, r_p, r_g, share, v_s, params[23])
    return (force, friction_pinion, friction_gear, delta, rate, deflection, stiffness, stiffness_slope,
            pinion_speed, gear_speed)


@njit(cache=True)
def reduced_drivetrain_rhs(q, qd, inputs, params, qdd):
    """Modal accelerations η̈ into ``qdd`` (length m).

    q, qd: modal displacements η and velocities η̇ (length m; η₀ of the rigid mode is the
    reference wheel's rotation angle [rad], elastic η in √kg·m); inputs: u (length n_in, in the
    order of ``ReducedDrivetrain.input_names``, e.g. motor torque [N·m], left and right contact
    force [N]); params: the packed vector. No allocation; callable from other numba functions.
    """
    _linear_rates(q, qd, inputs, params, qdd)
    if _rates_need_mesh(params):
        _add_mesh_rates(params, qdd, _mesh_state(q, qd, inputs, params))


@njit(cache=True)
def modal_rates(q, qd, params, qdd):
    """−Λ η − D η̇ into ``qdd``: the part of η̈ linear in the modal states."""
    m = int(params[1])
    o = _offsets(m, int(params[2]), int(params[3]))
    o_lambda, o_damping = o[0], o[1]
    diagonal = params[11] != 0.0
    for i in range(m):
        acc = -params[o_lambda + i] * q[i]
        row = o_damping + i * m
        if diagonal:
            acc -= params[row + i] * qd[i]
        else:
            for j in range(m):
                acc -= params[row + j] * qd[j]
        qdd[i] = acc


@njit(cache=True)
def input_rates(projections, qd, inputs, params, qdd):
    """η̈ − (−Λ η − D η̇) into ``qdd``: the input and mesh terms, from the modal sums of
    :func:`mesh_projections`; and the loss power [W] as :func:`reduced_drivetrain_loss_power`
    gives it, the mesh state evaluated once for both (``qd`` for the modal damping's share)."""
    m = int(params[1])
    n_in = int(params[2])
    o = _offsets(m, n_in, int(params[3]))
    o_input = o[2]
    for i in range(m):
        acc = 0.0
        row = o_input + i * n_in
        for j in range(n_in):
            acc += params[row + j] * inputs[j]
        qdd[i] = acc
    loss = _modal_loss(qd, params)
    mesh_rates = _rates_need_mesh(params)
    mesh_loss = _loss_needs_mesh(params)
    if mesh_rates or mesh_loss:
        state = _mesh_state_at(projections[0], projections[1], projections[2], projections[3],
                               projections[4], inputs, params)
        if mesh_rates:
            _add_mesh_rates(params, qdd, state)
        if mesh_loss:
            loss = _add_mesh_loss(params, loss, state)
    return loss


@njit(cache=True)
def _linear_rates(q, qd, inputs, params, qdd):
    """−Λ η − D η̇ + G u into ``qdd`` (the input terms added in the same order as ever)."""
    modal_rates(q, qd, params, qdd)
    m = int(params[1])
    n_in = int(params[2])
    o_input = _offsets(m, n_in, int(params[3]))[2]
    for i in range(m):
        row = o_input + i * n_in
        for j in range(n_in):
            qdd[i] += params[row + j] * inputs[j]


@njit(cache=True)
def _rates_need_mesh(params):
    """Whether the accelerations have mesh terms beyond Λ, D and G (backlash, stiffness
    variation or tooth friction)."""
    return params[12] != 0.0 and (params[4] != 0.0 or params[16] != 0.0 or params[13] != 0.0)


@njit(cache=True)
def _loss_needs_mesh(params):
    """Whether the loss power has mesh terms beyond D (backlash or tooth friction)."""
    return params[12] != 0.0 and (params[4] != 0.0 or params[13] != 0.0)


@njit(cache=True)
def _add_mesh_rates(params, qdd, state):
    """The mesh terms of η̈ added into ``qdd``, given the mesh state of :func:`_mesh_state`."""
    m = int(params[1])
    o = _offsets(m, int(params[2]), int(params[3]))
    o_gm, o_wp, o_wg, o_inverse_mass = o[8], o[9], o[10], o[11]
    nonlinear = params[4] != 0.0 or params[16] != 0.0
    force, friction_pinion, friction_gear, delta, rate, deflection, _, slope, _, _ = state
    correction = 0.0
    potential = 0.0
    if nonlinear:  # (the reduction sets s_f = 0 here: ψ carries the mesh's compliance)
        correction = params[6] * delta + params[7] * rate - force
        potential = -0.5 * slope * deflection * deflection
    for i in range(m):
        qdd[i] += (params[o_gm + i] * correction
                   + params[o_inverse_mass + i] * (params[o_wp + i] * friction_pinion
                                                   + params[o_wg + i] * (friction_gear + potential)))


@njit(cache=True)
def _output(q, qd, inputs, params, index, force, friction_pinion, friction_gear):
    """Output y[index] given the mesh force and friction torques."""
    m = int(params[1])
    n_in = int(params[2])
    n_out = int(params[3])
    o = _offsets(m, n_in, n_out)
    if params[12] != 0.0:
        if index == int(params[10]):
            return force
        if index == int(params[9]):
            return params[8] * force + friction_gear
        if index == int(params[15]):
            return params[14] * force - friction_pinion
    value = 0.0
    row_q = o[3] + index * m
    row_v = o[4] + index * m
    for j in range(m):
        value += params[row_q + j] * q[j] + params[row_v + j] * qd[j]
    row = o[5] + index * n_in
    for j in range(n_in):
        value += params[row + j] * inputs[j]
    row = o[12] + 2 * index
    return value + params[row] * friction_pinion + params[row + 1] * friction_gear


@njit(cache=True)
def _needs_mesh(params, index):
    """Whether output ``index`` depends on the mesh state beyond the linear rows."""
    if params[12] == 0.0:
        return False
    if index == int(params[9]) or index == int(params[10]) or index == int(params[15]):
        return params[4] != 0.0 or params[16] != 0.0 or params[13] != 0.0
    if params[13] == 0.0:
        return False
    n_out = int(params[3])
    row = _offsets(int(params[1]), int(params[2]), n_out)[12] + 2 * index
    return params[row] != 0.0 or params[row + 1] != 0.0


@njit(cache=True)
def reduced_drivetrain_outputs(q, qd, inputs, params, y):
    """Outputs y (length n_out, order of ``ReducedDrivetrain.output_names``) into ``y``.

    Speeds [rad/s], torques [N·m], forces [N], with the mesh as it acts (backlash, stiffness
    variation, friction): the mesh force, the torque the gear receives and the torque the pinion
    delivers replace the linear rows.
    """
    n_out = int(params[3])
    force, friction_pinion, friction_gear = 0.0, 0.0, 0.0
    if params[12] != 0.0:
        state = _mesh_state(q, qd, inputs, params)
        force, friction_pinion, friction_gear = state[0], state[1], state[2]
    for k in range(n_out):
        y[k] = _output(q, qd, inputs, params, k, force, friction_pinion, friction_gear)


@njit(cache=True)
def reduced_drivetrain_output(q, qd, inputs, params, index):
    """One output y[index] (e.g. a wheel speed for the creepage inside the rhs).

    O(m) for outputs that do not depend on the mesh (speeds, and every output of a lossless
    linear mesh); the same value as :func:`reduced_drivetrain_outputs` otherwise.
    """
    force, friction_pinion, friction_gear = 0.0, 0.0, 0.0
    if _needs_mesh(params, index):
        state = _mesh_state(q, qd, inputs, params)
        force, friction_pinion, friction_gear = state[0], state[1], state[2]
    return _output(q, qd, inputs, params, index, force, friction_pinion, friction_gear)


@njit(cache=True)
def reduced_drivetrain_loss_power(q, qd, inputs, params):
    """Power dissipated in the drive train [W]: modal damping, mesh damping and tooth friction.

    η̇ᵀ diag(μ) D η̇ (includes a Rayleigh mesh damper), the dissipation of the dead-zone mesh
    beyond its linear damper, and −(T_f,p ω_p + T_f,g ω_g) of the friction. Never negative.
    With :func:`reduced_drivetrain_energy`, d/dt(kinetic + elastic) = input power − loss power
    (exact without static correction).
    """
    loss = _modal_loss(qd, params)
    if not _loss_needs_mesh(params):
        return loss
    return _add_mesh_loss(params, loss, _mesh_state(q, qd, inputs, params))


@njit(cache=True)
def _modal_loss(qd, params):
    """η̇ᵀ diag(μ) D η̇ [W], the modal damping's dissipation."""
    m = int(params[1])
    o = _offsets(m, int(params[2]), int(params[3]))
    o_damping, o_inverse_mass = o[1], o[11]
    diagonal = params[11] != 0.0
    loss = 0.0
    for i in range(m):
        row = o_damping + i * m
        force = 0.0
        if diagonal:
            force = params[row + i] * qd[i]
        else:
            for j in range(m):
                force += params[row + j] * qd[j]
        loss += qd[i] * force / params[o_inverse_mass + i]
    return loss


@njit(cache=True)
def _add_mesh_loss(params, loss, state):
    """``loss`` [W] with the mesh's part added, given the mesh state of :func:`_mesh_state`."""
    force, friction_pinion, friction_gear, delta, rate, deflection, stiffness, _, pinion_speed, gear_speed = state
    if params[4] != 0.0:  # the dead zone's damping, beyond the linear damper already in D
        loss += rate * (force - stiffness * deflection) - params[7] * rate * rate
    return loss - friction_pinion * pinion_speed - friction_gear * gear_speed


@njit(cache=True)
def reduced_drivetrain_energy(q, qd, inputs, params):
    """Kinetic and elastic energy [J] of the drive train: ½ Σ μ η̇², ½ Σ μ ω² η² and, with
    backlash or stiffness variation, the mesh's own potential ½ k(θ) d² in place of ½ k̄ δ²."""
    m = int(params[1])
    o = _offsets(m, int(params[2]), int(params[3]))
    kinetic = 0.0
    elastic = 0.0
    for i in range(m):
        mass = 1.0 / params[o[11] + i]
        kinetic += 0.5 * mass * qd[i] * qd[i]
        elastic += 0.5 * mass * params[o[0] + i] * q[i] * q[i]
    if params[12] != 0.0 and (params[4] != 0.0 or params[16] != 0.0):
        _, _, _, delta, _, deflection, stiffness, _, _, _ = _mesh_state(q, qd, inputs, params)
        elastic += 0.5 * stiffness * deflection * deflection - 0.5 * params[6] * delta * delta
    return kinetic, elastic


@njit(cache=True)
def reduced_drivetrain_derivative(x, inputs, params, xdot):
    """First-order form for an ODE solver: x = (η, η̇), ẋ = (η̇, η̈); length 2m each."""
    m = int(params[1])
    for i in range(m):
        xdot[i] = x[m + i]
    reduced_drivetrain_rhs(x[:m], x[m:], inputs, params, xdot[m:])


def unpack(params: np.ndarray) -> dict:
    """The arrays of a packed vector by name (for inspection and tests)."""
    m, n_in, n_out = int(params[1]), int(params[2]), int(params[3])
    o = _offsets(m, n_in, n_out)
    return {
        "omega_squared": params[o[0]:o[1]],
        "damping_matrix": params[o[1]:o[2]].reshape(m, m),
        "input_matrix": params[o[2]:o[3]].reshape(m, n_in),
        "output_displacement": params[o[3]:o[4]].reshape(n_out, m),
        "output_velocity": params[o[4]:o[5]].reshape(n_out, m),
        "output_feedthrough": params[o[5]:o[6]].reshape(n_out, n_in),
        "mesh_deformation_modal": params[o[6]:o[7]],
        "mesh_deformation_input": params[o[7]:o[8]],
        "mesh_force_modal": params[o[8]:o[9]],
        "pinion_rotation_modal": params[o[9]:o[10]],
        "gear_rotation_modal": params[o[10]:o[11]],
        "inverse_modal_mass": params[o[11]:o[12]],
        "friction_feedthrough": params[o[12]:o[13]].reshape(n_out, 2),
    }
