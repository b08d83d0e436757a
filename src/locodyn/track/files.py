"""Measured irregularity files: CSV with named columns and units, read into a record.

Format: comma-separated text (UTF-8).  Lines starting with ``#`` and blank lines are skipped.
The first other line is the header: each column ``name [unit]``, e.g.

    # line 1, track 2, recorded 2024-05-12
    distance [m], lateral [mm], vertical [mm], cross_level [mrad], gauge [mm]
    0.00, 0.12, -0.85, 0.10, 0.4
    0.25, 0.15, -0.80, 0.12, 0.3

Columns: ``distance`` (required, strictly increasing) and at least one of ``lateral``,
``vertical``, ``cross_level``, ``gauge``, in any order, defined and signed as in
:mod:`locodyn.track.rails`.  Units: distance m, km; lateral, vertical, gauge m, cm, mm, µm
(or um); cross_level an angle rad, mrad, µrad (urad) — or a height difference
z_right − z_left in m, cm, mm, which is divided by the rail-centre distance G.
"""

from __future__ import annotations

import csv
import difflib
import math
import re
from pathlib import Path

import numpy as np

from .errors import TrackError
from .records import check_record, irregularity_record
from .spectra import COMPONENTS

__all__ = ["read_irregularities", "write_irregularities"]

LENGTH_UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "µm": 1e-6, "um": 1e-6}
DISTANCE_UNITS = {"m": 1.0, "km": 1e3}
ANGLE_UNITS = {"rad": 1.0, "mrad": 1e-3, "µrad": 1e-6, "urad": 1e-6}
COLUMN_UNITS = {
    "distance": DISTANCE_UNITS, "lateral": LENGTH_UNITS, "vertical": LENGTH_UNITS,
    "gauge": LENGTH_UNITS, "cross_level": {**ANGLE_UNITS, **LENGTH_UNITS},
}
_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*\[\s*([^\]]*?)\s*\]\s*$")


def header_columns(cells, where, units: dict, example: str, error=TrackError) -> list[tuple[str, str]]:
    """(name, unit) of each cell of a CSV header written as 'name [unit]': the names those of
    ``units`` (name -> its units), each once, 'distance' among them; ``error`` (a ValueError
    subclass) names ``where``, the cell and what is allowed."""
    columns = []
    for index, cell in enumerate(cells):
        match = _HEADER.match(cell)
        if not match:
            hint = " (columns are separated by commas)" if ";" in cell or "\t" in cell else ""
            raise error(f"{where}: header column {index + 1} = {cell.strip()!r}: write it as "
                        f"'name [unit]', e.g. '{example}'{hint}")
        name, unit = match.group(1), match.group(2)
        if name not in units:
            close = difflib.get_close_matches(name, list(units), n=1)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            raise error(f"{where}: unknown column {name!r}{hint} (allowed: {', '.join(units)})")
        if unit not in units[name]:
            raise error(f"{where}: column '{name}' has unknown unit {unit!r} (allowed: "
                        f"{', '.join(units[name])})")
        if name in (c for c, _ in columns):
            raise error(f"{where}: column '{name}' appears twice")
        columns.append((name, unit))
    names = [c for c, _ in columns]
    if "distance" not in names:
        raise error(f"{where}: missing column 'distance' (the header names {', '.join(names)})")
    return columns


def _header(cells, where):
    columns = header_columns(cells, where, COLUMN_UNITS, "vertical [mm]")
    names = [c for c, _ in columns]
    if not any(c in names for c in COMPONENTS):
        raise TrackError(f"{where}: no irregularity column; give at least one of "
                         f"{', '.join(COMPONENTS)}")
    return columns


def read_irregularities(path, rail_centre_distance: float = 1.5):
    """Read a measured irregularity CSV file (module docstring) into a record in SI units.

    ``rail_centre_distance`` G [m] converts a cross level given as a height into an angle.
    Returns an ``xarray.Dataset`` over ``distance`` [m]; attrs ``source`` = the file name.
    Raises :class:`TrackError` naming the line and column of the first bad entry."""
    path = Path(path)
    where = str(path)
    try:
        text = path.read_text(encoding="utf-8-sig")  # a byte-order mark is not a column name
    except (OSError, UnicodeDecodeError) as exc:
        raise TrackError(f"irregularity file {where}: cannot read it: {exc}") from None
    rows = [(n, cells) for n, cells in enumerate(csv.reader(text.splitlines()), start=1)
            if cells and "".join(cells).strip() and not cells[0].lstrip().startswith("#")]
    if not rows:
        raise TrackError(f"irregularity file {where}: no header line")
    header_line, header = rows[0]
    columns = _header(header, f"{where} line {header_line}")
    data = np.empty((len(rows) - 1, len(columns)))
    for r, (line, cells) in enumerate(rows[1:]):
        if len(cells) != len(columns):
            raise TrackError(f"{where} line {line}: {len(cells)} values, the header names "
                             f"{len(columns)} columns")
        for c, cell in enumerate(cells):
            name = columns[c][0]
            try:
                value = float(cell)
            except ValueError:
                raise TrackError(f"{where} line {line}, column '{name}': {cell.strip()!r} is not "
                                 "a number") from None
            if not math.isfinite(value):
                raise TrackError(f"{where} line {line}, column '{name}': {cell.strip()!r} is not "
                                 "a finite number")
            data[r, c] = value
    if data.shape[0] < 2:
        raise TrackError(f"irregularity file {where}: needs at least two data lines, has "
                         f"{data.shape[0]}")
    index = {name: c for c, (name, _) in enumerate(columns)}
    units = dict(columns)
    distance = data[:, index["distance"]] * DISTANCE_UNITS[units["distance"]]
    steps = np.diff(distance)
    if np.any(steps <= 0.0):
        r = int(np.argmax(steps <= 0.0)) + 1  # first data row that does not increase
        line, previous = rows[r + 1][0], rows[r][0]
        value, before = (float(data[k, index["distance"]]) for k in (r, r - 1))
        raise TrackError(
            f"{where} line {line}, column 'distance': {value!r} does not increase (line "
            f"{previous} has {before!r}); distance must increase strictly"
        )
    values = {}
    for name in COMPONENTS:
        if name in index:
            unit = units[name]
            scale = COLUMN_UNITS[name][unit]
            if name == "cross_level" and unit in LENGTH_UNITS:
                scale /= rail_centre_distance  # a height difference → an angle
            values[name] = data[:, index[name]] * scale
    return check_record(irregularity_record(distance, values, {"source": path.name}))


_WRITE_UNITS = {"distance": "m", "lateral": "mm", "vertical": "mm", "cross_level": "mrad",
                "gauge": "mm"}


def write_irregularities(record, path) -> None:
    """Write a record as CSV readable by :func:`read_irregularities` (distance in m,
    lengths in mm, cross level in mrad; 17 significant digits so nothing is lost)."""
    record = check_record(record)
    names = [n for n in COMPONENTS if n in record.data_vars]
    columns = ["distance"] + names
    scale = {n: 1.0 / COLUMN_UNITS[n][_WRITE_UNITS[n]] for n in columns}
    table = np.column_stack([record[n].values * scale[n] for n in columns])
    lines = [", ".join(f"{n} [{_WRITE_UNITS[n]}]" for n in columns)]
    lines += [", ".join(f"{v:.17g}" for v in row) for row in table]
    header = "".join(f"# {k}: {v}\n" for k, v in record.attrs.items())
    Path(path).write_text(header + "\n".join(lines) + "\n", encoding="utf-8")

