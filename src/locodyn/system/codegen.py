"""Compiled code of an assembled system, generated from its schedule.

The right-hand side the integrator calls must be one compiled function with no Python in it, yet
the set of kinds and their order are data. So the assembler's schedule is written out as the
source of a small module — calls of the kinds' stage kernels in schedule order, algebraic loops as
``for`` loops — which numba compiles and caches like any other module. The source depends only on
the kinds present, their stages and the loop structure, not on instance counts or parameter
values: a system with six wheelsets instead of four reuses the compiled code. The file name is
the hash of the source, and the source records a hash of every kernel it calls, so an edited
kernel never runs from a stale cache.

The functions (all taking ``u``, the userdata tuple of :func:`userdata`):

- ``rhs(t, y, dydt, u)``, ``events(t, y, g, u)``, ``jacobian(t, y, yp, J, u)`` for CVODE;
- ``evaluate(t, y, dydt, u, full)``: rates and every signal (``full``: output stages too);
- ``sample(times, states, u, out, first)``: result columns at the given times and states;
- ``dense_jacobian(t, y, yp, J, u)``: the plain one-column-at-a-time finite difference the
  structured Jacobian replaces (for checks and benchmarks; the integrator does not use it).
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import inspect
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .assembler import WORKSPACE_VECTORS
from .chain_rule import hold, hub_blocks, join_hubs
from .views import flat
from .views import tables as kind_tables
from .schedule import Loop, flatten

FD_STEP = 1.49e-8  # √(machine ε): relative increment of the finite-difference Jacobian


@dataclass
class Compiled:
    rhs: object
    events: object
    jacobian: object
    evaluate: object
    sample: object
    module: object


def _kernel_name(kind_index: int, stage) -> str:
    return f"_k{kind_index}_{stage.name}"


def _calls(steps, indent, linear_guard=True, sites=None):
    lines = []
    for step in steps:
        name = _kernel_name(step.kind, step.stage)
        k = step.kind
        call = f"{name}(t, y, dydt, S, p{k}, l{k}, x{k}, d{k})"
        if step.stage.role in ("output", "event"):
            lines.append(f"{indent}if full:")
            lines.append(f"{indent}    {call}")
        elif step.stage.linear and linear_guard:
            lines.append(f"{indent}if not skip_linear:")
            lines.append(f"{indent}    {call}")
        else:
            lines.append(f"{indent}{call}")
        if sites is not None and id(step) in sites:
            lines.append(f"{indent}if pin:")
            lines.append(f"{indent}    _hold(S, HI, HV, {sites[id(step)]}, pin)")
    return lines


def _ancestors(system, wanted_reads_by_kind):
    """Steps of the schedule needed to compute the signals the event kernels read."""
    needed_slots = set()
    for k, ports in wanted_reads_by_kind.items():
        for instance in system.tables[k].instances:
            for port in ports:
                first, count = system.port_slots[(id(instance), port)]
                needed_slots.update(range(first, first + count))
    steps = [s for s in flatten(system.schedule) if s.stage.role != "output"]
    writes = {}
    reads = {}
    for step in steps:
        w, r = set(), set()
        for instance in system.tables[step.kind].instances:
            for port in step.stage.writes:
                first, count = system.port_slots[(id(instance), port)]
                w.update(range(first, first + count))
            for port in step.stage.reads:
                first, count = system.port_slots[(id(instance), port)]
                r.update(range(first, first + count))
        writes[id(step)] = w
        reads[id(step)] = r
    chosen = set()
    changed = True
    while changed:
        changed = False
        for step in steps:
            if id(step) not in chosen and writes[id(step)] & needed_slots:
                chosen.add(id(step))
                needed_slots |= reads[id(step)]
                changed = True
    return chosen


def _kinds_of(steps) -> list[int]:
    return sorted({step.kind for step in steps})


def _unpack(kinds, indent="    ") -> list[str]:
    return [f"{indent}p{k}, l{k}, x{k}, d{k} = _tables(F, I, {k})" for k in kinds]


def _schedule_lines(schedule, chosen=None, sites=None) -> list[str]:
    """The calls of the schedule (only the ``chosen`` steps, if given), loops as for loops; with
    ``sites``, the hubs held after the steps that write them."""
    lines = []
    q = 0
    for entry in schedule:
        if isinstance(entry, Loop):
            if chosen is None or any(id(s) in chosen for s in entry.body + [entry.closing]):
                lines.append(f"    _zero(S, I, {q})")
                lines += _calls(entry.body, "    ")
                lines.append(f"    for _ in range({entry.iterations}):")
                lines += _calls([entry.closing], "        ")
                lines.append(f"        _zero(S, I, {q})")
                lines += _calls(entry.body, "        ")
            q += 1
        elif chosen is None or id(entry) in chosen:
            lines += _calls([entry], "    ", sites=sites)
    return lines


@functools.lru_cache(maxsize=None)
def _fingerprint(kernel) -> str:
    """A kernel's qualified name and a hash of its source, so that an edited kernel gives a new
    module; kept per process, as reading the source costs more than a short run's set-up."""
    py = getattr(kernel, "py_func", kernel)
    try:
        text = inspect.getsource(py)
    except (OSError, TypeError):
        text = repr(py)
    return f"{py.__module__}.{py.__qualname__} {hashlib.sha256(text.encode()).hexdigest()[:12]}"


def source(system) -> tuple[str, dict]:
    """The module's source and the kernels it needs injected, by global name."""
    from .assembler import HEADER, LOOP_HEADER

    h = {name: index for index, name in enumerate(HEADER)}
    kernels = {}
    for step in flatten(system.schedule):
        kernels[_kernel_name(step.kind, step.stage)] = step.stage.kernel
    for k in system.event_kinds:
        kernels[f"_k{k}_events"] = system.kinds[k].event_kernel
    kernels.update(_hold=hold, _hub_blocks=hub_blocks, _join_hubs=join_hubs,
                   _tables=kind_tables, _flat=flat)
    stamp = [f"# {name} = {_fingerprint(kernel)}" for name, kernel in sorted(kernels.items())]
    steps = flatten(system.schedule)
    evaluated = _kinds_of(steps)
    tables = ", ".join(f"p{k}, l{k}, x{k}, d{k}" for k in evaluated)
    reads = {k: system.kinds[k].event_reads for k in system.event_kinds}
    chosen = _ancestors(system, reads)
    event_steps = [s for s in steps if id(s) in chosen]
    event_kinds = sorted(set(_kinds_of(event_steps)) | set(system.event_kinds))
    event_sums = any(system.kinds[s.kind].port(p).direction == "sum"
                     for s in event_steps for p in s.stage.reads)
    lines = [
        '"""Compiled evaluation of an assembled locodyn system (generated; do not edit)."""',
        *stamp,
        "import numpy as np",
        "from numba import njit",
        "",
        "",
        "@njit(cache=True)",
        "def _zero(S, I, q):",
        f"    o = I[{LOOP_HEADER} + 2 * q]",
        f"    for r in range(I[{LOOP_HEADER + 1} + 2 * q]):",
        "        for s in range(I[o + 2 * r], I[o + 2 * r] + I[o + 2 * r + 1]):",
        "            S[s] = 0.0",
        "",
        "",
        "@njit(cache=True)",
        "def _hubs(F, I):",
        f"    HV = _flat(F, I[{h['hub_floats']}], I[{h['hub_floats_size']}])",
        f"    HI = _flat(I, I[{h['hub_ints']}], I[{h['hub_ints_size']}])",
        "    return HI, HV",
        "",
        "",
        "@njit(cache=True)",
        f"def _evaluate_in(t, y, dydt, I, full, skip_linear, pin, HI, HV, S, {tables}):",
        "    # the tables come in as views (made once by the callers that evaluate many times)",
        "    # pin: 0 plain, 1 note the hubs' computed values, 2 also hold them (the Jacobian)",
        "    for s in range(I[0]):",
        "        S[s] = 0.0",
        *_schedule_lines(system.schedule, sites=system.hub_sites),
        "",
        "",
        "@njit(cache=True)",
        "def _state_copy(F, I, state):",
        "    # the state in the workspace's last vector: CVODE passes read-only arrays, the Jacobian's",
        "    # shifted state is writable, and every kernel would be compiled for both",
        "    n = state.shape[0]",
        f"    y = _flat(F, I[{h['workspace']}] + {WORKSPACE_VECTORS - 1} * n, n)",
        "    for j in range(n):",
        "        y[j] = state[j]",
        "    return y",
        "",
        "",
        "@njit(cache=True)",
        "def _evaluate(t, state, dydt, F, I, full, skip_linear, pin):",
        "    y = _state_copy(F, I, state)",
        f"    S = _flat(F, 0, I[{h['signals']}])",
        "    HI, HV = _hubs(F, I)",
        *_unpack(evaluated),
        f"    _evaluate_in(t, y, dydt, I, full, skip_linear, pin, HI, HV, S, {tables})",
        "",
        "",
        "# the flags go in as np.bool_ / np.int64 values, never as literals: numba would compile",
        "# the whole evaluation once per combination of literal flags its callers pass",
        "@njit(cache=True)",
        "def evaluate(t, y, dydt, u, full):",
        "    _evaluate(t, y, dydt, u[0], u[1], np.bool_(full), np.bool_(False), np.int64(0))",
        "",
        "",
        "@njit(cache=True)",
        "def rhs(t, y, dydt, u):",
        "    _evaluate(t, y, dydt, u[0], u[1], np.bool_(False), np.bool_(False), np.int64(0))",
        "",
        "",
        "@njit(cache=True)",
        "def events(t, state, g, u):",
        "    F, I = u[0], u[1]",
        "    y = _state_copy(F, I, state)",
        f"    S = _flat(F, 0, I[{h['signals']}])",
        f"    dydt = _flat(F, I[{h['workspace']}], y.shape[0])",
        "    full = True  # runs the event stages; the output stages are not among the chosen",
        "    skip_linear = False",
        *_unpack(event_kinds),
    ]
    if event_sums:
        lines += ["    for s in range(I[0]):", "        S[s] = 0.0"]
    lines += _schedule_lines(system.schedule, chosen)
    for k in system.event_kinds:
        lines.append(f"    g{k} = I[I[1] + 9 * {k} + 8]")
        lines.append(f"    _k{k}_events(t, y, g[g{k}:g{k} + x{k}.shape[0] * "
                     f"{len(system.kinds[k].events)}], S, p{k}, l{k}, x{k}, d{k})")
    if not system.event_kinds:
        lines.append("    pass")
    lines += [
        "",
        "",
        "@njit(cache=True)",
        "def sample(times, states, u, out, first):",
        "    F, I = u[0], u[1]",
        "    n = states.shape[1]",
        f"    rates = F[I[{h['workspace']}]:I[{h['workspace']}] + n]",
        f"    o = I[{h['outputs']}]",
        f"    columns = I[{h['output_columns']}]",
        f"    S = _flat(F, 0, I[{h['signals']}])",
        "    HI, HV = _hubs(F, I)",
        *_unpack(evaluated),
        "    for i in range(times.shape[0]):",
        f"        _evaluate_in(times[i], states[i], rates, I, np.bool_(True), np.bool_(False), "
        f"np.int64(0), HI, HV, S, {tables})",
        "        for c in range(columns):",
        "            if I[o + c] == 0:",
        "                out[first + i, c] = F[I[o + columns + c]]",
        "            else:",
        "                out[first + i, c] = states[i, I[o + columns + c]]",
        "",
        "",
        "@njit(cache=True)",
        "def jacobian(t, y, yp, J, u):",
        "    # columns are the states, then the hubs (held at σ₀ + step); rows the rates, then the",
        "    # hubs' computed values: D, G_y, E, G_σ by one coloured difference, joined by the chain rule",
        "    F, I = u[0], u[1]",
        "    n = y.shape[0]",
        f"    W = F[I[{h['workspace']}]:I[{h['workspace']}] + 5 * n]",
        f"    JF = F[I[{h['jacobian_floats']}]:I[{h['jacobian_floats']}] + I[{h['jacobian_floats_size']}]]",
        f"    JI = I[I[{h['jacobian_ints']}]:I[{h['jacobian_ints']}] + I[{h['jacobian_ints_size']}]]",
        "    HI, HV = _hubs(F, I)",
        "    hubs = HI[0]",
        "    scales, sigma, held, computed, hub_steps, E, G_y, G_s, _ = _hub_blocks(HI, HV, n)",
        "    base = W[n:2 * n]",
        "    perturbed = W[2 * n:3 * n]",
        "    shifted = W[3 * n:4 * n]",
        "    steps = W[4 * n:5 * n]",
        "    skip = JI[0] != 0",
        "    for j in range(n):",
        "        shifted[j] = y[j]",
        "        for i in range(n):",
        "            J[i, j] = 0.0",
        f"    S = _flat(F, 0, I[{h['signals']}])",
        *_unpack(evaluated),
        "    noting = 1 if hubs else 0",
        "    holding = 2 if hubs else 0",
        f"    _evaluate_in(t, shifted, base, I, np.bool_(False), skip, noting, HI, HV, S, {tables})",
        "    for k in range(hubs):",
        "        sigma[k] = computed[k]",
        "        held[k] = computed[k]",
        "    colours = JI[1]",
        "    width = JI[2]",
        "    cptr = JI[3:4 + colours]",
        "    ncols = JI[4 + colours]",
        "    cols = JI[5 + colours:5 + colours + ncols]",
        "    rptr = JI[5 + colours + ncols:6 + colours + ncols + width]",
        "    rows = JI[6 + colours + ncols + width:]",
        "    for c in range(colours):",
        "        for q in range(cptr[c], cptr[c + 1]):",
        "            j = cols[q]",
        "            if j < n:",
        f"                steps[j] = {FD_STEP!r} * max(abs(y[j]), JF[j])",
        "                shifted[j] = y[j] + steps[j]",
        "            else:",
        f"                hub_steps[j - n] = {FD_STEP!r} * max(abs(sigma[j - n]), scales[j - n])",
        "                held[j - n] = sigma[j - n] + hub_steps[j - n]",
        f"        _evaluate_in(t, shifted, perturbed, I, np.bool_(False), skip, holding, HI, HV, S, {tables})",
        "        for q in range(cptr[c], cptr[c + 1]):",
        "            j = cols[q]",
        "            step = steps[j] if j < n else hub_steps[j - n]",
        "            for r in range(rptr[j], rptr[j + 1]):",
        "                i = rows[r]",
        "                if i < n:",
        "                    value = (perturbed[i] - base[i]) / step",
        "                    if j < n:",
        "                        J[i, j] = value",
        "                    else:",
        "                        E[i, j - n] = value",
        "                else:",
        "                    value = (computed[i - n] - sigma[i - n]) / step",
        "                    if j < n:",
        "                        G_y[i - n, j] = value",
        "                    else:",
        "                        G_s[i - n, j - n] = value",
        "            if j < n:",
        "                shifted[j] = y[j]",
        "            else:",
        "                held[j - n] = sigma[j - n]",
        "    if hubs:",
        "        _join_hubs(J, HI, HV, n)",
        "    if skip:",
        "        for i in range(n):",
        "            for j in range(n):",
        "                J[i, j] += JF[n + i * n + j]",
        "    JF[JF.shape[0] - 1] += 1.0",
        "",
        "",
        "@njit(cache=True)",
        "def dense_jacobian(t, y, yp, J, u):",
        "    # the plain finite difference, one evaluation per column (for checks and benchmarks)",
        "    F, I = u[0], u[1]",
        "    n = y.shape[0]",
        f"    W = F[I[{h['workspace']}]:I[{h['workspace']}] + 5 * n]",
        f"    JF = F[I[{h['jacobian_floats']}]:I[{h['jacobian_floats']}] + n]",
        "    base = W[n:2 * n]",
        "    perturbed = W[2 * n:3 * n]",
        "    shifted = W[3 * n:4 * n]",
        "    for j in range(n):",
        "        shifted[j] = y[j]",
        "    _evaluate(t, y, base, F, I, np.bool_(False), np.bool_(False), np.int64(0))",
        "    for j in range(n):",
        f"        h = {FD_STEP!r} * max(abs(y[j]), JF[j])",
        "        shifted[j] = y[j] + h",
        "        _evaluate(t, shifted, perturbed, F, I, np.bool_(False), np.bool_(False), np.int64(0))",
        "        for i in range(n):",
        "            J[i, j] = (perturbed[i] - base[i]) / h",
        "        shifted[j] = y[j]",
    ]
    return "\n".join(lines) + "\n", kernels


def _folder() -> Path:
    base = os.environ.get("NUMBA_CACHE_DIR") or tempfile.gettempdir()
    folder = Path(base) / "generated"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def compile_system(system) -> Compiled:
    """Generate, write (once per distinct source) and import the system's compiled functions."""
    text, kernels = source(system)
    digest = hashlib.sha256(text.encode()).hexdigest()[:20]
    name = f"locodyn_system_{digest}"
    if name in sys.modules:
        module = sys.modules[name]
    else:
        path = _folder() / f"{name}.py"
        if not path.is_file() or path.read_text(encoding="utf-8") != text:
            handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".part")
            with os.fdopen(handle, "w", encoding="utf-8") as stream:
                stream.write(text)
            os.replace(temporary, path)
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        module.__dict__.update(kernels)
        spec.loader.exec_module(module)
        sys.modules[name] = module
    return Compiled(module.rhs, module.events, module.jacobian, module.evaluate, module.sample, module)


def userdata(system) -> tuple:
    """The tuple every compiled function takes: the system's two flat arrays (few arguments to
    type per call, and the Python side's table views write straight into them)."""
    return (system.F, system.I)


def fill_linear_block(compiled: Compiled, system, data) -> None:
    """Compute once the constant Jacobian blocks into the system's arrays: the linear stages'
    block and the rows of the linear hubs (G_y).

    The linear stages' contribution to the rates, f_all(y) − f_without(y), and a linear hub's
    value are linear in y, so their derivatives are exact from one difference per column at any
    state and step (y = 0, step = each state's typical scale).
    """
    linear_hubs = np.flatnonzero(system.hub_linear)
    if not system.has_linear and not linear_hubs.size:
        return
    n = system.state_count
    evaluate = compiled.module._evaluate
    floats, ints = (np.array(a, copy=True) for a in data)
    with_all, without = np.zeros(n), np.zeros(n)
    computed = _hub_views(system, floats, ints)[3]

    def part(y):
        evaluate(0.0, y, with_all, floats, ints, False, False, 1)
        noted = computed[linear_hubs].copy()
        evaluate(0.0, y, without, floats, ints, False, True, 0)
        return with_all - without, noted

    y = np.zeros(n)
    base, base_hubs = part(y)
    block = np.zeros((n, n))
    hub_block = np.zeros((linear_hubs.size, n))
    scales = system.scales()
    for j in range(n):
        y[j] = scales[j]
        rates, noted = part(y)
        block[:, j] = (rates - base) / scales[j]
        hub_block[:, j] = (noted - base_hubs) / scales[j]
        y[j] = 0.0
    if system.has_linear:
        block[system.quadrature] = 0.0
        system.jacobian_floats()[n:n + n * n] = block.ravel()
    if linear_hubs.size:
        # G_y's rows of the linear hubs, within their pattern (elsewhere exact zeros anyway)
        g_y = _hub_views(system, system.F, system.I)[6]
        g_y[linear_hubs] = np.where(system.hub_rows[linear_hubs, :n], hub_block, 0.0)


def _hub_views(system, floats, ints):
    """:func:`.chain_rule.hub_blocks` of the given flat arrays (views into them)."""
    header = system.header
    hub_ints = ints[header["hub_ints"]:header["hub_ints"] + header["hub_ints_size"]]
    hub_floats = floats[header["hub_floats"]:header["hub_floats"] + header["hub_floats_size"]]
    return hub_blocks(hub_ints, hub_floats, system.state_count)
