r"""Eigenvalues and modes of the linear vehicle model over speed, named and tracked.

For each eigenvalue λ = σ + iω of A (:mod:`.linear`): frequency f = |ω|/2π [Hz] (the damped
frequency), damping ratio ζ = −σ/|λ| [1] (a real eigenvalue: ζ = ±1; ζ < 0 is unstable).

**Naming rule.** The modal kinetic energy of each body coordinate, T_bc = ½ m_bc |λ|² |v_bc|²
(m the body's mass for x, y, z and its principal inertia for roll, pitch, yaw; v the eigenvector's
displacement entry of that coordinate), decides: the *dominant body* is the body with the largest
sum of T_bc, its *motion* the coordinate with the largest T_bc in it. Then

- carbody: x longitudinal, z bounce, pitch, yaw; y or roll: lateral and roll together are a sway
  mode, *lower sway* if the roll centre (the height where the lateral displacement vanishes,
  y − φ h = 0, h = y/φ above the centre of gravity) lies below the centre of gravity, *upper sway*
  if above; pure roll (|y| < 0.1 |φ| · 1 m) is "roll", pure lateral (|φ| · 1 m < 0.1 |y|) "lateral";
- bogie frame: longitudinal, lateral, bounce, roll, pitch, yaw;
- wheelset: y or yaw is the *kinematic (hunting)* mode, z bounce, roll, x longitudinal;
- a mode with less than 1 % of its scaled eigenvector in body coordinates is named after the
  instance holding most of it (e.g. "contact 2 creep", "wheelset 1 rotation spin").

**Tracking.** Modes at consecutive speeds are paired by the linear assignment (Hungarian method)
that minimises 1 − MAC + |Δλ|/max|λ| between their body-coordinate shapes (MAC, the modal
assurance criterion, on the displacement entries divided by their typical scales); a mode left
unpaired starts a new track.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from scipy.optimize import linear_sum_assignment

from ._checks import checked
from ._dataset import variable
from .errors import EvaluationError

__all__ = ["MAX_SPEEDS", "check_speeds", "eigen_sweep", "modes_at", "parse_speeds", "name_mode"]

COORDINATES = ("x", "y", "z", "roll", "pitch", "yaw")
BODY_SHARE = 0.01  # below this share of the scaled eigenvector in body coordinates: not a body mode
MAX_SPEEDS = 1000
_MOTIONS = {
    "carbody": {"x": "longitudinal", "z": "bounce", "pitch": "pitch", "yaw": "yaw"},
    "bogie": {"x": "longitudinal", "y": "lateral", "z": "bounce", "roll": "roll", "pitch": "pitch",
              "yaw": "yaw"},
    "wheelset": {"x": "longitudinal", "y": "kinematic (hunting)", "yaw": "kinematic (hunting)",
                 "z": "bounce", "roll": "roll", "pitch": "pitch"},
}


def parse_speeds(text: str, key: str = "--speeds") -> np.ndarray:
    """Speeds [m/s] from ``start:stop:step`` (stop included) or a comma list ``10,20,35``."""
    text = str(text).strip()
    usage = (f"{key} = {text!r}: give start:stop:step or a comma list of speeds in m/s, "
             f"e.g. 10:80:2 or 30,55")
    try:
        parts = [float(p) for p in (text.split(":") if ":" in text else text.split(",")) if p.strip()]
    except ValueError:
        raise EvaluationError(usage) from None
    if ":" in text:
        if len(parts) != 3:
            raise EvaluationError(usage)
        start, stop, step = parts
        if not step > 0:
            raise EvaluationError(f"{key} = {text!r}: the step must be > 0 (start:stop:step)")
        count = int(np.floor((stop - start) / step + 1e-9)) + 1
        if count > MAX_SPEEDS:
            raise EvaluationError(f"{key} = {text!r}: {count} speeds; at most {MAX_SPEEDS}")
        speeds = start + step * np.arange(max(count, 0))
    else:
        speeds = np.array(parts)
    return check_speeds(speeds, key)


def check_speeds(speeds, key: str = "speeds") -> np.ndarray:
    """``speeds`` [m/s] as an array: not empty, each > 0, strictly increasing."""
    array = np.atleast_1d(np.asarray(speeds, dtype=float))
    if array.size == 0:
        raise EvaluationError(f"{key}: empty; give at least one speed > 0 m/s")
    if array.size > MAX_SPEEDS:
        raise EvaluationError(f"{key}: {array.size} speeds; at most {MAX_SPEEDS}")
    checked(key, array, low=0.0, low_open=True)
    if np.any(np.diff(array) <= 0):
        k = int(np.argmax(np.diff(array) <= 0))
        raise EvaluationError(f"{key}: {array[k + 1]:g} follows {array[k]:g}; speeds must increase")
    return array


def _body_table(system, states):
    """(body name, body type, coordinate, mass [kg or kg m²], column in ``states``, scale) of
    every body coordinate among the dynamic states."""
    where = {int(s): k for k, s in enumerate(states)}
    scales = system.scales()
    rows = []
    for instance in system.instances:
        if instance.kind.name != "rigid_body":
            continue
        p, o = instance.parameters, instance.state_offset
        kind = "carbody" if p["reference"] > 0.5 else ("wheelset" if p["pitch_free"] < 0.5 else "bogie")
        inertia = (p["mass"], p["mass"], p["mass"], p["inertia_roll"], p["inertia_pitch"], p["inertia_yaw"])
        for c, name in enumerate(COORDINATES):
            if o + c in where:
                rows.append((instance.label, kind, name, inertia[c], where[o + c], scales[o + c],
                             p["height"]))
    return rows


def _instance_of(system, index):
    for instance in system.instances:
        if index in system.instance_states(instance):
            return instance
    return None


def name_mode(system, states, eigenvalue, vector, table=None):
    """(name, dominant body, motion) of one mode by the module's rule."""
    table = table if table is not None else _body_table(system, states)
    scaled = np.abs(vector) / system.scales()[states]
    body_columns = [r[4] for r in table]
    body_part = np.linalg.norm(scaled[body_columns]) if body_columns else 0.0
    if body_part < BODY_SHARE * np.linalg.norm(scaled):
        instance = _instance_of(system, int(states[int(np.argmax(scaled))]))
        label = instance.label if instance is not None else "state"
        what = {"wheelset_contact": "creep", "wheelset_rotation": "spin",
                "suspension_element": "damper"}.get(instance.kind.name if instance else "", "")
        return (f"{label} {what}".strip(), label, what or "state")
    energy = {}
    for label, kind, coordinate, mass, column, _, _ in table:
        energy[(label, kind, coordinate)] = 0.5 * mass * abs(eigenvalue) ** 2 * abs(vector[column]) ** 2
    bodies = {}
    for (label, kind, coordinate), e in energy.items():
        bodies.setdefault((label, kind), 0.0)
        bodies[(label, kind)] += e
    label, kind = max(bodies, key=bodies.get)
    coordinate = max((c for c in COORDINATES if (label, kind, c) in energy),
                     key=lambda c: energy[(label, kind, c)])
    if kind == "carbody" and coordinate in ("y", "roll"):
        column = {r[2]: r[4] for r in table if r[0] == label}
        y, roll = vector[column["y"]], vector[column["roll"]]
        if abs(y) < 0.1 * abs(roll):
            motion = "roll"
        elif abs(roll) < 0.1 * abs(y):
            motion = "lateral"
        else:
            centre = np.real(y / roll)  # height of the roll centre above the centre of gravity [m]
            motion = "lower sway" if centre < 0.0 else "upper sway"
    else:
        motion = _MOTIONS[kind].get(coordinate, coordinate)
    return f"{label} {motion}", label, motion


def modes_at(model, system, max_frequency: float = 30.0, table=None):
    """The modes of one :class:`~locodyn.analysis.linear.LinearModel`: oscillatory eigenvalues
    (Im λ > 0) up to ``max_frequency`` [Hz] and every eigenvalue with Re λ > 0, sorted by
    frequency. Returns (eigenvalues [1/s], shapes over the body coordinates, names, bodies,
    motions)."""
    values, vectors = np.linalg.eig(model.matrix)
    frequency = np.abs(values.imag) / (2 * np.pi)
    chosen = ((values.imag > 1e-9) & (frequency <= max_frequency)) | (
        (values.real > 1e-9) & (values.imag >= -1e-9))
    order = np.flatnonzero(chosen)[np.argsort(frequency[chosen], kind="stable")]
    table = table if table is not None else _body_table(system, model.states)
    columns = [r[4] for r in table]
    scale = np.array([r[5] for r in table])
    shapes, names, bodies, motions = [], [], [], []
    for k in order:
        vector = vectors[:, k]
        shape = vector[columns] / scale
        big = shape[np.argmax(np.abs(shape))] if shape.size else 1.0
        shapes.append(shape / big if big != 0 else shape)
        name, body, motion = name_mode(system, model.states, values[k], vector, table)
        names.append(name)
        bodies.append(body)
        motions.append(motion)
    return values[order], np.array(shapes).reshape(len(order), len(columns)), names, bodies, motions


def _mac(a, b):
    """Modal assurance criterion between the rows of a and of b [1]."""
    numerator = np.abs(a.conj() @ b.T) ** 2
    denominator = np.outer(np.sum(np.abs(a) ** 2, axis=1), np.sum(np.abs(b) ** 2, axis=1))
    return np.divide(numerator, denominator, out=np.zeros_like(numerator), where=denominator > 0)


def _track(per_speed):
    """Track ids per speed: a list (one array per speed) of each mode's track number."""
    ids = [np.arange(len(per_speed[0][0]))]
    next_id = len(ids[0])
    for (prev_values, prev_shapes), (values, shapes) in zip(
            [(p[0], p[1]) for p in per_speed[:-1]], [(p[0], p[1]) for p in per_speed[1:]]):
        current = np.full(len(values), -1)
        if len(values) and len(prev_values):
            distance = np.abs(prev_values[:, None] - values[None, :]) / np.maximum(
                np.abs(prev_values[:, None]), np.abs(values[None, :]))
            cost = 1.0 - _mac(prev_shapes, shapes) + distance
            rows, cols = linear_sum_assignment(cost)
            for r, c in zip(rows, cols):
                if cost[r, c] < 1.0:  # a genuine continuation: similar shape, near eigenvalue
                    current[c] = ids[-1][r]
        for c in np.flatnonzero(current < 0):
            current[c] = next_id
            next_id += 1
        ids.append(current)
    return ids


def eigen_sweep(linearisation, speeds, max_frequency: float = 30.0, method: str = "compiled") -> xr.Dataset:
    """Eigenvalues and modes of a :class:`~locodyn.analysis.linear.Linearisation` at ``speeds``
    [m/s] (increasing), tracked across speeds; a Dataset over (speed, mode) with frequency,
    damping ratio, eigenvalue parts, mode names, and shapes over (speed, mode, coordinate)."""
    speeds = check_speeds(speeds)
    checked("max_frequency", max_frequency, low=0.0, low_open=True)
    system = linearisation.system
    table = None
    per_speed = []
    for v in speeds:
        model = linearisation.at(float(v), method)
        table = table if table is not None else _body_table(system, model.states)
        per_speed.append(modes_at(model, system, max_frequency, table))
    ids = _track(per_speed)
    tracks = int(max((i.max() for i in ids if i.size), default=-1)) + 1
    n_coordinates = len(table)
    shape = (speeds.size, tracks)
    real, imag = np.full(shape, np.nan), np.full(shape, np.nan)
    shapes = np.full(shape + (n_coordinates,), np.nan + 0j)
    names = np.full(shape, "", dtype=object)
    for s, ((values, modal, mode_names, _, _), track) in enumerate(zip(per_speed, ids)):
        real[s, track] = values.real
        imag[s, track] = values.imag
        shapes[s, track] = modal
        names[s, track] = mode_names
    modulus = np.hypot(real, imag)
    damping = np.where(modulus > 0, -real / np.where(modulus > 0, modulus, 1.0), np.nan)
    track_names = []
    for t in range(tracks):
        present = [n for n in names[:, t] if n]
        track_names.append(max(set(present), key=present.count) if present else "")
    coordinate = [f"{r[0]}.{r[2]}" for r in table]
    names_out = np.where(names == "", None, names)
    return xr.Dataset(
        {
            "frequency": variable(("speed", "mode"), imag / (2 * np.pi), "Hz",
                                  "damped natural frequency |Im λ|/2π"),
            "damping_ratio": variable(("speed", "mode"), damping, "1", "damping ratio −Re λ/|λ|"),
            "eigenvalue_real": variable(("speed", "mode"), real, "1/s", "real part of the eigenvalue"),
            "eigenvalue_imag": variable(("speed", "mode"), imag, "rad/s", "imaginary part of the eigenvalue"),
            "mode_name_at_speed": variable(("speed", "mode"), names_out.astype(str), "1",
                                           "name of the mode at each speed (dominant body and motion)"),
            "mode_shape_real": variable(("speed", "mode", "coordinate"), shapes.real, "1",
                                        "mode shape, real part (body coordinates over their typical "
                                        "scales, largest entry 1)"),
            "mode_shape_imag": variable(("speed", "mode", "coordinate"), shapes.imag, "1",
                                        "mode shape, imaginary part"),
        },
        coords={
            "speed": xr.Variable("speed", speeds, {"units": "m/s", "long_name": "running speed"}),
            "mode": xr.Variable("mode", np.arange(tracks), {"units": "1", "long_name": "mode track"}),
            "mode_name": xr.Variable("mode", np.array(track_names, dtype=str),
                                     {"units": "1", "long_name": "most frequent name of the tracked mode"}),
            "coordinate": xr.Variable("coordinate", np.array(coordinate, dtype=str),
                                      {"units": "1", "long_name": "body coordinate"}),
        },
        attrs={
            "analysis": "eigenvalues of the model linearised about its steady state at each speed "
                        "(speed held, ideal track)",
            "max_frequency": float(max_frequency),
            "jacobian": method,
            "naming_rule": "dominant body and coordinate by modal kinetic energy (locodyn.analysis.modes)",
            "vehicle": linearisation.scenario.vehicle,
        },
    )
