r"""Quasi-static curving: the steady state of a multibody vehicle in a constant curve.

For each radius R [m] and cant h [m] the vehicle is built on a track that is one circular arc
(curving to the left, long enough to hold it), and for each speed V [m/s] (held) its steady
state is found (:func:`locodyn.solver.equilibrium.steady_state`: bodies settled, creepages
steady). The results' own outputs at that state give per wheel Y and Q (track frame) and Y/Q, per
wheelset ΣY and the angle of attack (the wheelset's yaw relative to the track [rad]); a wheel is
in flange contact when one of its contact points carrying a normal force has a contact angle
above the threshold (45°, ``evaluation.toml``); in two-point contact when a second contact point
carries load (reported apart: on S1002/UIC60 at 1:40 a second tread point takes load a fraction
of a millimetre off centre, which is no flange contact).
Cant deficiency and uncompensated lateral acceleration a_q = V²/R cos φ − g sin φ
(:mod:`.limits`) come with each point.

Check (the force balance in the track plane): in a steady curve the sum of the lateral wheel
forces of all wheelsets equals the total mass times a_q, within the lateral components of the
creep forces' small angles and of the held-speed force.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import xarray as xr

from ..results import build_dataset
from ..simulation import resolve_scenario
from ..solver.equilibrium import EquilibriumError
from ._data import settings
from ._dataset import variable
from .errors import EvaluationError
from .limits import cant_deficiency, uncompensated_lateral_acceleration
from .linear import Linearisation
from .modes import check_speeds

__all__ = ["MAX_POINTS", "curving", "format_curving", "on_curve", "steady_outputs"]

MAX_POINTS = 10_000
FLANGE_THRESHOLD = settings("evaluation")["safety"]["flange_contact_threshold"]
_WANTED = ("wheel_lateral_force", "wheel_vertical_force", "track_shift_force", "wheelset_yaw",
           "contact_angle", "contact_force_normal", "wheelset_lateral_displacement")


def _grid(radii, speeds, cants):
    radii = np.atleast_1d(np.asarray(radii, dtype=float))
    if radii.size == 0:
        raise EvaluationError("radius: empty; give at least one curve radius > 0 m")
    bad = radii[~(radii > 0.0) | ~np.isfinite(radii)]
    if bad.size:
        raise EvaluationError(f"radius = {bad[0]:g} m: a curve radius must be > 0 and finite")
    speeds = check_speeds(speeds, "speed")
    cants = np.atleast_1d(np.asarray(cants, dtype=float))
    if cants.size == 0:
        raise EvaluationError("cant: empty; give at least one cant ≥ 0 m")
    bad = cants[~((cants >= 0.0) & (cants <= 0.2))]
    if bad.size:
        raise EvaluationError(f"cant = {bad[0]:g} m: must be in [0, 0.2] m")
    points = radii.size * speeds.size * cants.size
    if points > MAX_POINTS:
        raise EvaluationError(f"the curving grid has {radii.size} radii × {speeds.size} speeds × "
                              f"{cants.size} cants = {points} points; at most {MAX_POINTS}")
    return radii, speeds, cants


def _curve_track(parsed, radius, cant) -> dict:
    track = parsed.track.model_dump(mode="python", exclude_none=True)
    track.pop("irregularities", None)
    track["elements"] = [{"type": "arc", "length": 200.0, "radius": float(radius), "direction": "left",
                          "cant": float(cant)} if np.isfinite(radius) else {"type": "straight", "length": 200.0}]
    return track


def _curve_scenario(parsed, radius, cant):
    start = {"speed": 0.0, "hold_speed": True, "position": 100.0}
    return parsed.model_copy(update={"track": _curve_track(parsed, radius, cant), "start": start})


def _packed_track(parsed, radius, cant) -> np.ndarray:
    """The packed ideal track of a left curve (``radius`` [m], inf: straight; ``cant`` [m])."""
    track = type(parsed.track).model_validate(_curve_track(parsed, radius, cant))
    return track.build(parsed.folder()).pack()


def _lay_track(linearisation, packed):
    """Lay a packed track (:func:`_packed_track`) into the system in place of the one there
    (same layout: one element, same length)."""
    blob = linearisation.system.table("rigid_body").d
    if packed.size != blob.size:
        raise RuntimeError("the curve's packed track does not fit the straight one's layout")
    blob[:] = packed
    linearisation.system.keep_initial()
    linearisation.run = replace(linearisation.run, track=packed)


def on_curve(scenario, radius, cant):
    """A :class:`Linearisation` of ``scenario`` (name, path, dict or Scenario) in a left curve of
    ``radius`` [m] and ``cant`` [m], for its steady states and eigenvalues there: built on a
    straight track of the same length (at rest its steady state is the easy one), then the
    curve's packed track laid into the system in place of the straight one (same layout: one
    element, same length, no irregularities)."""
    parsed, _ = resolve_scenario(scenario)
    linearisation = Linearisation(_curve_scenario(parsed, np.inf, 0.0))
    _lay_track(linearisation, _packed_track(parsed, radius, cant))
    linearisation.scenario = _curve_scenario(parsed, radius, cant)
    return linearisation


class CurveStates:
    """Steady states of one vehicle in constant curves: one build on straight track, each
    curve's track laid into it in turn.

    :meth:`steady` finds the state in a curve by Newton's method
    (:meth:`Linearisation.newton`, creep states eliminated) from, in turn: the state already
    found in the same curve at the nearest speed; the one found at the same speed in the curve
    solved last; and a continuation from the straight track at that speed, the curvature and
    the cant raised together in steps (halved where a step does not converge: flange contact
    sets in within one). When all of these fail, the motion from the first of these states (the
    straight track's if there is none) is let settle in the curve before Newton's method
    (:meth:`Linearisation.settled`).
    """

    MIN_STEP = 1.0 / 64  # of the curvature and cant, in the continuation

    def __init__(self, parsed):
        self.parsed = parsed
        self.linearisation = Linearisation(_curve_scenario(parsed, np.inf, 0.0))
        self._tracks = {}
        self._found = {}  # (radius, cant) → {speed: state}
        self._last = None  # (radius, cant, speed, state) of the last state found
        self._straight_states = {}  # speed → the straight track's steady state
        self._laid = (np.inf, 0.0)

    def lay(self, radius, cant):
        """The linearisation with the curve (``radius`` [m], inf: straight; ``cant`` [m]) laid in."""
        key = (float(radius), float(cant))
        if key != self._laid:
            if key not in self._tracks:
                self._tracks[key] = _packed_track(self.parsed, *key)
            _lay_track(self.linearisation, self._tracks[key])
            self._laid = key
        return self.linearisation

    def steady(self, radius, cant, speed):
        """The steady state [SI per state] in the curve at ``speed`` [m/s]; EquilibriumError
        (its message the reason) when there is none."""
        radius, cant, speed = float(radius), float(cant), float(speed)
        lin = self.lay(radius, cant)
        found = self._found.setdefault((radius, cant), {})
        guesses = []
        if found:
            guesses.append(found[min(found, key=lambda v: abs(v - speed))])
        if self._last is not None and self._last[:2] != (radius, cant) and self._last[2] == speed:
            guesses.append(self._last[3])
        y = None
        for guess in guesses:
            try:
                y = lin.newton(speed, guess)
                break
            except EquilibriumError:
                pass
        if y is None:
            try:
                y = self._continuation(radius, cant, speed)
            except EquilibriumError:
                try:
                    first = guesses[0] if guesses else self._straight(speed)
                    y = self.lay(radius, cant).settled(speed, first)
                except EquilibriumError as exc:
                    raise EquilibriumError(f"no steady state at R = {radius:g} m, h = {cant * 1e3:g} mm, "
                                           f"V = {speed:g} m/s: {exc}") from None
        found[speed] = y
        self._last = (radius, cant, speed, y)
        return y

    def _straight(self, speed):
        """The straight track's steady state at ``speed``, solved once."""
        if speed not in self._straight_states:
            self._straight_states[speed] = self.lay(np.inf, 0.0).steady(speed)
        return self._straight_states[speed]

    def _continuation(self, radius, cant, speed):
        y = self._straight(speed)
        done, step = 0.0, 1.0
        while done < 1.0:
            share = min(1.0, done + step)
            lin = self.lay(radius / share, cant * share) if share < 1.0 else self.lay(radius, cant)
            try:
                y = lin.newton(speed, y)
                done, step = share, 2.0 * step
            except EquilibriumError:
                step *= 0.5
                if step < self.MIN_STEP:
                    raise
        return y


def _outputs(linearisation, y):
    """The outputs at state ``y`` as a one-sample results Dataset."""
    sim = linearisation.simulation
    system = sim.system
    samples = np.zeros((1, system.output_indices.size))
    sim.compiled.sample(np.zeros(1), y[None, :].copy(), sim.userdata, samples, 0)
    return build_dataset(system.outputs, np.zeros(1), samples, {}).isel(time=0)


def steady_outputs(linearisation, speed):
    """The steady state's outputs at ``speed`` [m/s] as a one-sample results Dataset."""
    return _outputs(linearisation, linearisation.steady(speed))


def curving(scenario, radii, speeds, cants=(0.0,), flange_threshold: float = FLANGE_THRESHOLD) -> xr.Dataset:
    """Quasi-static curving of the scenario's vehicle over radius [m] × speed [m/s] × cant [m].

    Returns a Dataset over (radius, speed, cant[, wheelset, side]) with Y, Q, Y/Q, ΣY, angle of
    attack, flange contact, cant deficiency, uncompensated acceleration, and the force balance
    (ΣΣY against total mass × a_q). The steady states come from :class:`CurveStates`; a point
    where none is found has ``steady_state_found`` 0 and NaN values, its reason is a line of
    ``attrs['no_steady_state']`` and ``attrs['safe_envelope']`` is ``"left"``; the other points
    are solved all the same. EquilibriumError only when no point has a steady state.
    """
    radii, speeds, cants = _grid(radii, speeds, cants)
    parsed, _ = resolve_scenario(scenario)
    if parsed.model != "multibody":
        raise EvaluationError(f"model = {parsed.model!r}: curving needs a multibody scenario")
    rail_distance = float(parsed.track.rail_centre_distance)
    states = CurveStates(parsed)
    linearisation = states.linearisation
    mass = sum(i.parameters["mass"] for i in linearisation.system.instances if i.kind.name == "rigid_body")
    results, reasons = {}, {}
    for r in radii:
        for h in cants:
            for v in speeds:
                try:
                    y = states.steady(r, h, v)
                except EquilibriumError as exc:
                    reasons[(r, v, h)] = str(exc)
                    continue
                results[(r, v, h)] = _outputs(states.lay(r, h), y)
    if not results:
        raise EquilibriumError("no steady state at any point of the curving grid: "
                               + "; ".join(reasons.values()))
    first = next(iter(results.values()))
    shape = (radii.size, speeds.size, cants.size)
    wheels = first["wheel_lateral_force"].shape
    Y = np.full(shape + wheels, np.nan)
    Q = np.full(shape + wheels, np.nan)
    flange = np.zeros(shape + wheels, dtype=bool)
    two_point = np.zeros(shape + wheels, dtype=bool)
    shift = np.full(shape + wheels[:1], np.nan)
    attack = np.full(shape + wheels[:1], np.nan)
    found = np.zeros(shape, dtype=bool)
    for (i, r), (j, v), (k, h) in ((a, b, c) for a in enumerate(radii) for b in enumerate(speeds)
                                   for c in enumerate(cants)):
        ds = results.get((r, v, h))
        if ds is None:
            continue
        found[i, j, k] = True
        Y[i, j, k] = ds["wheel_lateral_force"].transpose("wheelset", "side").values
        Q[i, j, k] = ds["wheel_vertical_force"].transpose("wheelset", "side").values
        shift[i, j, k] = ds["track_shift_force"].values
        attack[i, j, k] = ds["wheelset_yaw"].values
        angle = np.abs(ds["contact_angle"].transpose("wheelset", "side", "contact_point").values)
        normal = ds["contact_force_normal"].transpose("wheelset", "side", "contact_point").values
        loaded = normal > 0.0
        flange[i, j, k] = np.any(loaded & (np.nan_to_num(angle) > flange_threshold), axis=-1)
        two_point[i, j, k] = loaded.sum(axis=-1) > 1
    R, V, H = np.meshgrid(radii, speeds, cants, indexing="ij")
    deficiency = cant_deficiency(V, R, H, rail_distance)
    acceleration = uncompensated_lateral_acceleration(V, R, H, rail_distance)
    dims = ("radius", "speed", "cant")
    wheel_dims = dims + ("wheelset", "side")
    with np.errstate(divide="ignore", invalid="ignore"):
        quotient = np.where(Q > 0, Y / Q, np.where(np.isnan(Q), np.nan, np.inf))
    return xr.Dataset(
        {
            "wheel_lateral_force": variable(wheel_dims, Y, "N", "lateral wheel force Y (track frame)"),
            "wheel_vertical_force": variable(wheel_dims, Q, "N", "vertical wheel force Q (track frame)"),
            "derailment_quotient": variable(wheel_dims, quotient, "1", "Y/Q"),
            "flange_contact": variable(wheel_dims, flange.astype(np.int8), "1",
                                       "1: the wheel runs on its flange (a loaded contact point "
                                       "with its contact angle above the threshold)",
                                       threshold=float(flange_threshold)),
            "two_point_contact": variable(wheel_dims, two_point.astype(np.int8), "1",
                                          "1: a second contact point of the wheel carries load"),
            "track_shift_force": variable(dims + ("wheelset",), shift, "N", "track shift force ΣY"),
            "angle_of_attack": variable(dims + ("wheelset",), attack, "rad",
                                        "angle of attack (wheelset yaw relative to the track)"),
            "steady_state_found": variable(dims, found.astype(np.int8), "1",
                                           "1: a steady state was found at the point; 0: none "
                                           "(its values NaN, the reason in attrs['no_steady_state'])"),
            "cant_deficiency": variable(dims, deficiency, "m", "cant deficiency h_eq − h"),
            "uncompensated_acceleration": variable(dims, acceleration, "m/s2",
                                                   "uncompensated lateral acceleration in the track plane"),
            "lateral_force_sum": variable(dims, shift.sum(axis=-1), "N",
                                          "sum of ΣY over all wheelsets"),
            "lateral_force_balance": variable(dims, mass * acceleration, "N",
                                              "total mass × uncompensated lateral acceleration"),
        },
        coords={
            "radius": xr.Variable("radius", radii, {"units": "m", "long_name": "curve radius (left curve)"}),
            "speed": xr.Variable("speed", speeds, {"units": "m/s", "long_name": "running speed"}),
            "cant": xr.Variable("cant", cants, {"units": "m", "long_name": "cant (superelevation)"}),
            "wheelset": first["wheelset"].values,
            "side": first["side"].values,
        },
        attrs={"analysis": "quasi-static curving (steady state in a constant curve, speed held)",
               "vehicle": parsed.vehicle, "total_mass": float(mass),
               "rail_centre_distance": rail_distance,
               "no_steady_state": "\n".join(reasons.values()),
               "safe_envelope": "left" if reasons else "kept"},
    )


def format_curving(ds: xr.Dataset) -> str:
    """A text table: one line per wheel and grid point."""
    lines = [f"Quasi-static curving of {ds.attrs['vehicle']} (left curves; total mass "
             f"{ds.attrs['total_mass']:.0f} kg)",
             f"{'R [m]':>8}{'V [m/s]':>8}{'h [mm]':>7}{'def [mm]':>9}{'a_q':>6}{'ws':>4}{'side':>6}"
             f"{'Y [kN]':>8}{'Q [kN]':>8}{'Y/Q':>7}{'flange':>7}{'SumY[kN]':>9}{'AoA[mrad]':>10}"]
    for r in ds.radius.values:
        for v in ds.speed.values:
            for h in ds.cant.values:
                p = ds.sel(radius=r, speed=v, cant=h)
                if "steady_state_found" in p and not int(p.steady_state_found):
                    reason = next((line for line in ds.attrs.get("no_steady_state", "").split("\n")
                                   if f"R = {r:g} m, h = {h * 1e3:g} mm, V = {v:g} m/s" in line), "")
                    lines.append(f"{r:8.0f}{v:8.1f}{h * 1e3:7.0f}{float(p.cant_deficiency) * 1e3:9.0f}"
                                 f"{float(p.uncompensated_acceleration):6.2f}  no steady state"
                                 + (f" ({reason.split(': ', 1)[-1]})" if reason else ""))
                    continue
                for w in ds.wheelset.values:
                    for s in ds.side.values:
                        q = p.sel(wheelset=w, side=s)
                        lines.append(
                            f"{r:8.0f}{v:8.1f}{h * 1e3:7.0f}{float(p.cant_deficiency) * 1e3:9.0f}"
                            f"{float(p.uncompensated_acceleration):6.2f}{int(w):4d}{str(s):>6}"
                            f"{float(q.wheel_lateral_force) / 1e3:8.2f}{float(q.wheel_vertical_force) / 1e3:8.2f}"
                            f"{float(q.derailment_quotient):7.3f}{'yes' if int(q.flange_contact) else 'no':>7}"
                            f"{'yes' if int(q.two_point_contact) else 'no':>5}"
                            f"{float(p.track_shift_force.sel(wheelset=w)) / 1e3:9.2f}"
                            f"{float(p.angle_of_attack.sel(wheelset=w)) * 1e3:10.2f}")
                lines.append(f"{'':>8}sum of SumY {float(p.lateral_force_sum) / 1e3:.2f} kN; total mass × "
                             f"a_q {float(p.lateral_force_balance) / 1e3:.2f} kN")
    return "\n".join(lines)
