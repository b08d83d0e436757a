"""Contact tables of a vehicle's wheelsets, built once per profile pair and kept on disk.

A table takes some seconds to build (the contact geometry at every lateral displacement); it
depends only on the profiles, their mounting and the grid, so it is stored under a hash of
those (and of the profile files' contents) next to the compiled code, and read back by every
later run.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from ..contact.mounting import Mounting, mount
from ..contact.tables import ContactTable, contact_table

SLOTS = 2
GRID_HALF_WIDTH = 0.016  # [m] beyond this the flange has climbed past any standard profile's tip
GRID_STEP = 0.0001  # [m] fine enough that a contact point moving along a conformal tread is not a jump
JUMP = 0.002  # [m] a contact point moving more than this between grid points has jumped (tread → flange)
TABLE_VERSION = 2


def _folder() -> Path:
    base = os.environ.get("NUMBA_CACHE_DIR") or tempfile.gettempdir()
    folder = Path(base) / "contact_tables"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def _profile(name: str, folder: Path) -> tuple[str, str]:
    """(what to load, what identifies it): a path relative to the description, or a name."""
    path = Path(name)
    if not path.is_absolute():
        path = folder / path
    if path.is_file():
        return str(path), hashlib.sha256(path.read_bytes()).hexdigest()
    return name, name.lower()


def wheelset_table(wheel_rail, radius: float, folder: Path) -> ContactTable:
    """The contact table of one wheelset of ``radius`` [m] on the description's wheel_rail section."""
    wheel, wheel_id = _profile(wheel_rail.wheel_profile.value, folder)
    rail, rail_id = _profile(wheel_rail.rail_profile.value, folder)
    mounting = {"gauge": float(wheel_rail.gauge.value),
                "flange_back": float(wheel_rail.flange_back_spacing.value),
                "wheel_radius": float(radius),
                "rail_inclination": float(wheel_rail.rail_inclination.value)}
    key = json.dumps({"wheel": wheel_id, "rail": rail_id, "mounting": mounting, "slots": SLOTS,
                      "half_width": GRID_HALF_WIDTH, "step": GRID_STEP, "jump": JUMP,
                      "version": TABLE_VERSION},
                     sort_keys=True)
    path = _folder() / f"{hashlib.sha256(key.encode()).hexdigest()[:24]}.npz"
    if path.is_file():
        try:
            return _read(path, wheel, rail, mounting)
        except (OSError, ValueError, KeyError):
            pass  # damaged or from another version: build it again
    lateral = np.linspace(-GRID_HALF_WIDTH, GRID_HALF_WIDTH,
                          int(round(2 * GRID_HALF_WIDTH / GRID_STEP)) + 1)
    table = contact_table(wheel, rail, lateral, slots=SLOTS, jump=JUMP, **mounting)
    _write(path, table)
    return table


_ARRAYS = ("lateral_displacement", "yaw_angle", "values", "slopes", "transitions", "kinks",
           "roll_angle", "vertical_displacement", "wheelset_slopes")


def _write(path: Path, table: ContactTable) -> None:
    handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".npz")
    os.close(handle)
    try:
        np.savez(temporary, max_separation=table.max_separation,
                 **{name: getattr(table, name) for name in _ARRAYS})
        os.replace(temporary, path)
    except OSError:
        Path(temporary).unlink(missing_ok=True)  # a read-only cache: the run goes on without it


def _read(path: Path, wheel, rail, mounting) -> ContactTable:
    with np.load(path) as stored:
        arrays = {name: np.array(stored[name]) for name in _ARRAYS}
        max_separation = float(stored["max_separation"])
    wheelset = mount(wheel, rail, Mounting.from_kwargs(**mounting))
    return ContactTable(**arrays, wheelset=wheelset, max_separation=max_separation)
