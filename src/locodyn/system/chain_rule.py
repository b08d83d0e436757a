"""The Jacobian's hub blocks joined by the chain rule (compiled; see :mod:`.sparsity`).

The finite differences leave, in the hub floats, E = ∂f/∂σ (n × H), G_y = ∂σ/∂y (H × n) and
G_σ = ∂σ/∂σ (H × H, strictly lower triangular: a hub is computed from hubs written before it);
the direct block D is already in J. This adds E T with T = dσ/dy = G_y + G_σ T, every product
over the blocks' patterns only (the hub ints list them).
"""

from numba import njit


@njit(cache=True)
def hub_blocks(HI, HV, n):
    """Views of the hub floats: (scales, σ₀, held, computed, steps, E, G_y, G_σ, T)."""
    h = HI[0]
    scales = HV[0:h]
    base = HV[h:2 * h]
    held = HV[2 * h:3 * h]
    computed = HV[3 * h:4 * h]
    steps = HV[4 * h:5 * h]
    o = 5 * h
    e = HV[o:o + n * h].reshape((n, h))
    o += n * h
    g_y = HV[o:o + h * n].reshape((h, n))
    o += h * n
    g_s = HV[o:o + h * h].reshape((h, h))
    o += h * h
    t = HV[o:o + h * n].reshape((h, n))
    return scales, base, held, computed, steps, e, g_y, g_s, t


@njit(cache=True)
def hold(S, HI, HV, site, mode):
    """After a hub-writing stage: note the values it computed; with mode 2, hold the hubs at
    the given values instead."""
    h = HI[0]
    sites = HI[1]
    pointers = HI[2:3 + sites]
    slots = HI[3 + sites:3 + sites + h]
    held = HV[2 * h:3 * h]
    computed = HV[3 * h:4 * h]
    for k in range(pointers[site], pointers[site + 1]):
        computed[k] = S[slots[k]]
        if mode == 2:
            S[slots[k]] = held[k]


@njit(cache=True)
def join_hubs(J, HI, HV, n):
    """J += E T, T = G_y + G_σ T by forward substitution."""
    h = HI[0]
    sites = HI[1]
    o = 3 + sites + h
    t_pointers = HI[o:o + h + 1]
    o += h + 1
    t_states = HI[o:o + t_pointers[h]]
    o += t_pointers[h]
    g_pointers = HI[o:o + h + 1]
    o += h + 1
    g_hubs = HI[o:o + g_pointers[h]]
    o += g_pointers[h]
    e_pointers = HI[o:o + h + 1]
    o += h + 1
    e_rates = HI[o:o + e_pointers[h]]
    _, _, _, _, _, e, g_y, g_s, t = hub_blocks(HI, HV, n)
    for k in range(h):
        for q in range(t_pointers[k], t_pointers[k + 1]):
            j = t_states[q]
            t[k, j] = g_y[k, j]
        for g in range(g_pointers[k], g_pointers[k + 1]):
            m = g_hubs[g]
            a = g_s[k, m]
            # m's states are among k's (T's pattern is closed that way)
            for q in range(t_pointers[m], t_pointers[m + 1]):
                j = t_states[q]
                t[k, j] += a * t[m, j]
    for k in range(h):
        for r in range(e_pointers[k], e_pointers[k + 1]):
            i = e_rates[r]
            a = e[i, k]
            for q in range(t_pointers[k], t_pointers[k + 1]):
                j = t_states[q]
                J[i, j] += a * t[k, j]
