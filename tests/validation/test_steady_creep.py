"""Steady creep above the steady-creep speed, transient creep below it, on a running vehicle.

Manchester vehicle 1 with steady creep above 10 m/s (its description keeps transient creep at
every speed; the override turns the option on) on ORE B176 high track near that speed, speed
free, and entering its benchmark curve at 55 m/s. References: the transient creep's own fixed point (its states equal the
kinematic creepages in steady rolling, locodyn.contact.wheel_rail), so at the switch the states
must start from the steady creepages and the creep forces go on without a jump; the mode's rule
(down at the steady-creep speed, up 2 % above it); and the transient run itself, which the
steady one must follow where the creep's lag is negligible.
"""

import numpy as np
import pytest

import locodyn
from locodyn.analysis.signals import lowpass, sampling_rate
from locodyn.components.wheelset_contact import STEADY_CREEP_HYSTERESIS

STEADY_CREEP_SPEED = 10.0  # [m/s]
STEADY = {"wheel_rail.steady_creep_speed": STEADY_CREEP_SPEED}


def _run(builtin_scenario, speed, grade, duration):
    data = builtin_scenario("manchester-1-straight")
    data.update(duration=duration, output_interval=1e-3)
    data["start"] = {"speed": speed, "hold_speed": False}
    data["track"]["elements"][0]["grade"] = grade
    data["overrides"] = STEADY
    return locodyn.run(data)


def _switches(ds, text):
    """{wheelset: time [s]} of the log's entries with text."""
    found = {}
    for line in ds.attrs["events"].splitlines():
        if text in line:
            time, what = line.split(" s: ", 1)
            found[int(what.split(":")[0].split()[1])] = float(time)
    return found


def _wheelset_speed(ds, wheelset):
    """The wheelset's own speed along the track [m/s]: the carbody's plus the rate of its
    longitudinal displacement relative to its nominal place (sampled every 1 ms)."""
    x = ds.body_displacement.sel(body=f"wheelset_{wheelset}", axis="x").values
    return ds.speed.values + np.gradient(x, ds.time.values)


def _creep_force(ds, wheelset):
    """Longitudinal and lateral creep forces summed over each wheel's points, (time, 4) [N]."""
    points = ds.sel(wheelset=wheelset)
    return np.concatenate([points[v].sum("contact_point").transpose("time", "side").values
                           for v in ("contact_force_longitudinal", "contact_force_lateral")], axis=1)


def test_the_contact_leaves_steady_creep_at_its_speed_without_a_jump(builtin_scenario):
    """From 10.005 m/s on a 20 ‰ rise (−0.2 m/s², 0.45 s): steady from the start, each wheelset
    transient where its own speed falls through 10 m/s. Across the switch a wheel's creep forces
    change by no more than twice their largest change per 1 ms sample over the 20 ms before
    (transient states started anywhere but at the steady creepages, e.g. where steady creep
    froze them at t = 0, would jump by the forces' change since then, kN against tens of N)."""
    ds = _run(builtin_scenario, STEADY_CREEP_SPEED + 0.005, 20.0, 0.45)
    assert ds.attrs["complete"]
    assert "below 10 m/s, steady above" in ds.attrs["model"]
    assert _switches(ds, "steady creep above") == {w: 0.0 for w in (1, 2, 3, 4)}
    down = _switches(ds, "transient creep below")
    assert sorted(down) == [1, 2, 3, 4]
    times = ds.time.values
    for wheelset, at in down.items():
        k = int(np.searchsorted(times, at))  # the first sample after the switch
        # each wheelset's own speed (it oscillates against the carbody's by cm/s); 2 mm/s: the
        # sampled rate's error at 1 ms samples
        assert np.interp(at, times, _wheelset_speed(ds, wheelset)) == pytest.approx(
            STEADY_CREEP_SPEED, abs=2e-3)
        force = _creep_force(ds, wheelset)
        assert np.abs(force[k - 22:k - 1]).max() > 1e3  # the wheels do carry creep forces here
        steps = np.abs(np.diff(force[k - 22:k - 1], axis=0)).max(axis=0)
        jump = np.abs(force[k] - force[k - 1])
        assert np.all(jump <= 2.0 * steps + 1.0), (wheelset, jump, steps)
    # after the switch the outputs are the states, and they keep following the kinematics
    assert np.all(np.isfinite(ds.creepage_longitudinal.values))


def test_the_contact_takes_up_steady_creep_only_above_the_hysteresis(builtin_scenario):
    """From 9.95 m/s down a 40 ‰ slope (+0.39 m/s², 0.75 s): transient from the start, steady
    only once each wheelset passes 10.2 m/s, 2 % above the steady-creep speed, not at 10 m/s."""
    ds = _run(builtin_scenario, STEADY_CREEP_SPEED - 0.05, -40.0, 0.75)
    assert ds.attrs["complete"]
    assert _switches(ds, "transient creep below") == {}
    up = _switches(ds, "steady creep above")
    assert sorted(up) == [1, 2, 3, 4]
    for wheelset, at in up.items():
        assert np.interp(at, ds.time.values, _wheelset_speed(ds, wheelset)) == pytest.approx(
            STEADY_CREEP_SPEED * (1.0 + STEADY_CREEP_HYSTERESIS), abs=2e-3)


def test_steady_creep_is_the_transient_creeps_limit_through_a_curve_entry(builtin_scenario):
    """manchester-1-curve's first 2.5 s on ideal track (straight, then the 100 m transition into
    R = 1200 m at 235 mm cant deficiency, the leading wheelset on its flange), once with steady
    creep above 10 m/s and once with the description's transient creep throughout. The
    transient states lag the kinematics by L/V ≈ 0.2 ms at 55 m/s, a phase of ωL/V < 0.03 up to
    20 Hz, the band of EN 14363's evaluation: wheelset displacements and yaw, and the wheel
    forces filtered at 20 Hz, agree within 2 % of their largest values (measured 0.8–1.3 %;
    the transient run itself moves by 0.4 % with rtol tightened tenfold). Unfiltered, the
    forces' flange impacts differ by 5–19 %: the transient contact's own fast modes (a wheelset
    on its contacts' tangential stiffness at 250 Hz) are what steady creep leaves out."""
    data = builtin_scenario("manchester-1-curve")
    data["duration"] = 2.5
    transient = locodyn.run(data)
    data["overrides"] = STEADY
    steady = locodyn.run(data)
    assert steady.attrs["complete"] and transient.attrs["complete"]
    assert "steady creep above" in steady.attrs["events"] and "steady" not in transient.attrs["events"]
    rate = sampling_rate(steady.time.values)
    for name in ("wheelset_lateral_displacement", "wheelset_yaw"):
        ours, theirs = steady[name].values, transient[name].values
        assert np.abs(ours - theirs).max() <= 0.02 * np.abs(theirs).max(), name
    for name in ("wheel_lateral_force", "wheel_vertical_force", "track_shift_force"):
        ours, theirs = (lowpass(ds[name].values, rate, 20.0, axis=0) for ds in (steady, transient))
        assert np.abs(ours - theirs).max() <= 0.02 * np.abs(theirs).max(), name
