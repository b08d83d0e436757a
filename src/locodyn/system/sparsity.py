"""The Jacobian's structure, from what the assembler knows of the stages' signals.

Every stage instance's written signals (and, for rate stages, its own states' rates) are taken to
depend on all the signals it reads and all its own states; following the schedule (loops until
nothing changes) gives, for every rate, the states it can depend on. Columns that share no row can
be perturbed together in one evaluation of a finite-difference Jacobian: a greedy colouring of the
column intersection graph (networkx) groups them.

Hub signals (``Stage.hubs``) split that structure. A drive's speed is a sum over all its modal
states and is read by the traction circuit, the contacts and, through the load transfer, by every
wheelset: every row that reads it depends on all of those states, so they all share rows and each
needs a colour of its own. Held at a given value σ instead, a hub cuts those paths: the rates
depend on the states directly (D = ∂f/∂y at fixed σ) and on σ (E = ∂f/∂σ), and each hub on the
states (G_y) and on the hubs written before it (G_σ). With σ(y) the values the evaluation computes,

    J = D + E T,  T = dσ/dy = G_y + G_σ T  (forward substitution, G_σ strictly lower triangular),

and every block is a sparse finite difference of its own: hubs are columns (perturbed while held)
and rows (their computed values) beside the states.
"""

from __future__ import annotations

import networkx as nx
import numpy as np

from .schedule import Loop


def propagate_pattern(system):
    """(full, nonlinear) boolean patterns, rows = rates, columns = states.

    ``nonlinear`` leaves out the contributions of linear stages (their block is constant).
    """
    return _pattern(system, skip_linear=False)[0], _pattern(system, skip_linear=True)[0]


def hub_pattern(system):
    """(rates, hubs): the nonlinear patterns with the hubs held, rows = rates and hubs' computed
    values, columns = states then hubs (n + H)."""
    return _pattern(system, skip_linear=True, hubs=True)


def _pattern(system, skip_linear, hubs=False):
    n = system.state_count
    hub_index = {slot: h for h, slot in enumerate(system.hub_slots)} if hubs else {}
    width = n + len(hub_index)
    slots = np.zeros((len(system.signal_names), width), dtype=bool)
    rows = np.zeros((n, width), dtype=bool)
    hub_rows = np.zeros((len(hub_index), width), dtype=bool)
    for slot, h in hub_index.items():
        slots[slot, n + h] = True
    by_kind = [system.instances_of(kind) for kind in system.kinds]

    def own_blocks(instance):
        """name → range of an instance's states."""
        blocks, start = {}, instance.state_offset
        for state in instance.kind.states:
            n = instance.count(state.count)
            blocks[state.name] = range(start, start + n)
            start += n
        return blocks

    def dependencies(instance, stage, names, blocks):
        depends = np.zeros(width, dtype=bool)
        for name in names:
            if name in blocks:
                depends[blocks[name].start:blocks[name].stop] = True
            else:
                first, count = system.port_slots[(id(instance), name)]
                if count:
                    depends |= slots[first:first + count].any(axis=0)
        return depends

    def run(step):
        stage = step.stage
        if skip_linear and stage.linear:
            return False
        changed = False
        for instance in by_kind[step.kind]:
            if not stage.serves(instance):
                continue
            blocks = own_blocks(instance)
            everything = dependencies(instance, stage, tuple(stage.reads) + tuple(blocks), blocks)
            for port in stage.writes:
                depends = (dependencies(instance, stage, stage.depends[port], blocks)
                           if port in stage.depends else everything)
                first, count = system.port_slots[(id(instance), port)]
                for slot in range(first, first + count):
                    # a hub keeps its own column; what it is computed from is its row
                    target = hub_rows[hub_index[slot]] if slot in hub_index else slots[slot]
                    if (depends & ~target).any():
                        target |= depends
                        changed = True
            if stage.role != "rate":
                continue
            for name, block in blocks.items():
                key = f"rate:{name}"
                if key in stage.depends:
                    depends = dependencies(instance, stage, stage.depends[key], blocks)
                elif stage.rates is None or name in stage.rates:
                    depends = everything
                else:
                    continue
                rows_of = rows[block.start:block.stop]
                if (depends & ~rows_of).any():
                    rows_of |= depends
                    changed = True
        return changed

    for _ in range(100):
        changed = False
        for entry in system.schedule:
            if isinstance(entry, Loop):
                for step in entry.body + [entry.closing]:
                    changed |= run(step)
            elif entry.stage.role not in ("output", "event"):
                changed |= run(entry)
        if not changed:
            break
    return rows, hub_rows


def colour_columns(pattern: np.ndarray) -> np.ndarray:
    """Colour of each column (−1 for an empty one): columns of one colour share no row."""
    used = pattern.any(axis=0)
    colours = np.full(pattern.shape[1], -1, dtype=np.int64)
    columns = np.flatnonzero(used)
    if not columns.size:
        return colours
    shared = (pattern[:, columns].T.astype(np.int64) @ pattern[:, columns].astype(np.int64)) > 0
    graph = nx.Graph()
    graph.add_nodes_from(range(columns.size))
    a, b = np.nonzero(np.triu(shared, 1))
    graph.add_edges_from(zip(a.tolist(), b.tolist()))
    for node, colour in nx.greedy_color(graph, strategy="largest_first").items():
        colours[columns[node]] = colour
    return colours


def colour_groups(colours: np.ndarray) -> list[np.ndarray]:
    """Columns of each colour, colour by colour."""
    count = int(colours.max()) + 1 if colours.size and colours.max() >= 0 else 0
    return [np.flatnonzero(colours == c) for c in range(count)]
