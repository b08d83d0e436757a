"""Routes: a line's alignment with its speed limits and timetable stops.

A route is written as a ``[route]`` table (in a scenario, or a TOML file of its own), either with
the track elements of :mod:`locodyn.track.schema` or as a CSV file of the line's profile::

    [route]
    description = "..."
    speed_units = "km/h"          # units of the limits below: "km/h" (default) or "m/s"

    [[route.elements]]            # as [[track.elements]]: straight, arc, transition, curve
    type = "straight"
    length = 4000.0               # [m]
    grade = 6.0                   # [‰] positive uphill

    [[route.speed_limits]]        # each limit holds from its start to the next one's
    start = 0.0                   # [m] chainage
    limit = 80.0                  # [speed_units], > 0

    [[route.stops]]               # optional timetable stops
    position = 12000.0            # [m] where the locomotive's front stops
    dwell = 60.0                  # [s]

The CSV profile (comma-separated, ``#`` comments) has a header of ``name [unit]`` columns:
``distance`` (m, km; strictly increasing), ``grade`` (permille, ‰, %, 1), the curvature as
``radius`` (m; positive curving to the left, negative to the right, 0 for straight) or
``curvature`` (1/m, signed the same way), and optionally ``speed_limit`` (km/h, m/s). Each row's
values hold from its distance to the next row's; the last row's distance is the route's end. The
rows become straights and arcs (curves without transitions, without cant).

Chainages are the track library's (plan length). The locomotive's front starts at ``start``
(default the route's start) and the run ends when it stops at the route's end.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from ..tomlfile import read_toml
from ..track import alignment as al
from ..track.errors import TrackError
from ..track.files import header_columns
from ..track.lookup import pack_track
from ..track.schema import Element, TrackDescription
from ..validation import error_lines, suggestion

KMH = 1.0 / 3.6
SPEED_UNITS = {"km/h": KMH, "m/s": 1.0}


class RouteError(ValueError):
    """A route that cannot be run; the message names the key or the file line and column."""


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


class SpeedLimit(_Section):
    start: float
    """[m] chainage where the limit begins; it holds until the next limit's start."""
    limit: float
    """The limit in the route's speed_units; > 0."""

    @field_validator("limit")
    @classmethod
    def _positive(cls, value):
        if not value > 0.0:
            raise ValueError("a speed limit must be > 0: the train must pass every part of the "
                             "route (to stop it, give a timetable stop in [[route.stops]])")
        return value


class Stop(_Section):
    position: float
    """[m] chainage where the locomotive's front stops."""
    dwell: Annotated[float, Field(ge=0.0, le=86400.0)] = 60.0
    """[s] standing time before the train departs again."""


class RouteDescription(_Section):
    """A route: the alignment (built-in name, file, or elements) with limits and stops."""

    name: str | None = None
    """A built-in route (locodyn/data/routes)."""
    file: str | None = None
    """A route file: TOML (a [route] table or its keys) or a CSV profile; relative to the
    scenario file."""
    elements: list[Element] | None = None
    """Track elements in the order of travel, as [[track.elements]]."""
    speed_limits: list[SpeedLimit] | None = None
    """Speed limits; given with a name or a file, they replace the route's own."""
    speed_units: Literal["km/h", "m/s"] = "km/h"
    stops: list[Stop] = []
    """Timetable stops, in the order of travel (added to a file's own)."""
    start: float | None = None
    """[m] chainage of the locomotive's front at the start; default the route's start."""
    description: str = ""

    @model_validator(mode="after")
    def _one_source(self):
        given = [k for k in ("name", "file", "elements") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give the route as one of name (built-in), file (TOML or CSV) or "
                             f"elements (track elements){'; given: ' + ', '.join(given) if given else ''}")
        if self.elements is not None and not self.speed_limits:
            raise ValueError("speed_limits: a route given by its elements needs its speed limits")
        return self


@dataclass(frozen=True)
class Route:
    """A built route: alignment (and its packed lookup), limits [m/s], stops, start and end [m]."""

    alignment: al.Alignment
    limit_starts: np.ndarray
    limits: np.ndarray
    stops: tuple
    start: float
    label: str = "route"
    description: str = ""

    @property
    def end(self) -> float:
        return self.alignment.end

    @property
    def length(self) -> float:
        """[m] from the locomotive's start to the route's end."""
        return self.end - self.start

    def packed(self) -> np.ndarray:
        return pack_track(self.alignment)

    def limit_at(self, position: float) -> float:
        """The speed limit [m/s] at a chainage [m]."""
        index = int(np.searchsorted(self.limit_starts, position, side="right")) - 1
        return float(self.limits[max(index, 0)])

    def lowest_limit(self, rear: float, front: float) -> float:
        """The lowest limit [m/s] anywhere between two chainages [m] (the whole train)."""
        first = max(int(np.searchsorted(self.limit_starts, rear, side="right")) - 1, 0)
        last = max(int(np.searchsorted(self.limit_starts, front, side="right")) - 1, 0)
        return float(self.limits[first:last + 1].min())

    def limit_changes(self):
        """(chainage [m], limit [m/s]) where each limit begins."""
        return list(zip(self.limit_starts.tolist(), self.limits.tolist()))


def builtin_routes() -> dict[str, Path]:
    """Names and files of the built-in routes."""
    folder = resources.files("locodyn") / "data" / "routes"
    return {p.name.rsplit(".", 1)[0]: Path(str(p)) for p in folder.iterdir()
            if p.name.endswith((".toml", ".csv"))}


def load_route(source, folder: str | Path | None = None) -> Route:
    """A built :class:`Route` from a :class:`RouteDescription`, a ``[route]`` dict, a built-in
    name or a file path (TOML or CSV); relative files are taken from ``folder``."""
    if isinstance(source, (str, Path)) and not isinstance(source, dict):
        source = {"name": str(source)} if str(source) in builtin_routes() else {"file": str(source)}
    if isinstance(source, dict):
        source = parse_route(source)
    if not isinstance(source, RouteDescription):
        raise RouteError(f"route: expected a table, a name or a file, got {type(source).__name__}")
    return _build(source, Path(folder) if folder is not None else None)


def parse_route(data: dict, origin: str = "route") -> RouteDescription:
    """Validate a ``[route]`` table; a :class:`RouteError` lists every problem."""
    try:
        return RouteDescription.model_validate(data)
    except ValidationError as exc:
        lines = [line.replace("'elements", "'route.elements") for line in error_lines(exc, RouteDescription)]
        raise RouteError(f"{origin}: invalid route\n  " + "\n  ".join(lines)) from None


def _resolve(description: RouteDescription, folder: Path | None) -> Path:
    if description.name is not None:
        routes = builtin_routes()
        if description.name not in routes:
            raise RouteError(f"route.name = {description.name!r}: no built-in route of that name"
                             f"{suggestion(description.name, routes)} (built-in: "
                             f"{', '.join(sorted(routes)) or 'none'})")
        return routes[description.name]
    path = Path(description.file)
    if not path.is_absolute() and folder is not None:
        path = folder / path
    if not path.is_file():
        raise RouteError(f"route.file = {description.file!r}: no such file ({path})")
    return path


def _build(description: RouteDescription, folder: Path | None) -> Route:
    label = "route"
    limits = description.speed_limits
    units = SPEED_UNITS[description.speed_units]
    stops = list(description.stops)
    text = description.description
    if description.elements is not None:
        try:
            alignment = TrackDescription(elements=description.elements).alignment()
        except (TrackError, ValidationError, ValueError) as exc:
            raise RouteError(f"route: {exc}") from None
        limit_pairs = [(lim.start, lim.limit * units) for lim in limits]
    else:
        path = _resolve(description, folder)
        label = path.name
        if path.suffix.lower() == ".csv":
            alignment, limit_pairs = read_route_csv(path)
        else:
            data = read_toml(path, f"route '{path}'", RouteError)
            if set(data) == {"route"} and isinstance(data["route"], dict):
                data = data["route"]
            inner = parse_route(data, origin=f"route '{path}'")
            if inner.elements is None:
                raise RouteError(f"route '{path}': a route file gives its elements itself")
            own = _build(inner, path.parent)
            alignment = own.alignment
            limit_pairs = list(zip(own.limit_starts.tolist(), own.limits.tolist()))
            stops = [Stop(position=p, dwell=d) for p, d in own.stops] + stops
            text = text or own.description
        if limits:
            limit_pairs = [(lim.start, lim.limit * units) for lim in limits]
        if not limit_pairs:
            raise RouteError(f"route '{label}': no speed limits (give speed_limits, or a "
                             "speed_limit column in the CSV profile)")
    start = alignment.start if description.start is None else description.start
    route = Route(alignment, np.array([p for p, _ in limit_pairs], float),
                  np.array([v for _, v in limit_pairs], float),
                  tuple((s.position, s.dwell) for s in stops), float(start), label, text)
    check_route(route)
    return route


def check_route(route: Route) -> None:
    """Refuse limits and stops that do not fit the route, naming the entry."""
    problems = []
    begin, end = route.alignment.start, route.alignment.end
    starts = route.limit_starts
    if starts.size and starts[0] > begin + 1e-9:
        problems.append(f"speed_limits[0].start = {starts[0]:g} m: the first limit must begin at the "
                        f"route's start ({begin:g} m), or the train would start without one")
    for k in range(1, starts.size):
        if not starts[k] > starts[k - 1]:
            problems.append(f"speed_limits[{k}].start = {starts[k]:g} m: not after "
                            f"speed_limits[{k - 1}].start = {starts[k - 1]:g} m; limits must be in "
                            "the order of travel, without overlaps")
    for k, start in enumerate(starts):
        if start >= end:
            problems.append(f"speed_limits[{k}].start = {start:g} m: at or beyond the route's end "
                            f"({end:g} m)")
    for k, limit in enumerate(route.limits):
        if not limit > 0.0:
            problems.append(f"speed_limits[{k}].limit = {limit:g}: must be > 0 (the train must pass)")
    if not begin <= route.start < end:
        problems.append(f"route.start = {route.start:g} m: must lie on the route ({begin:g} … "
                        f"{end:g} m)")
    previous = route.start
    for k, (position, _) in enumerate(route.stops):
        if not route.start < position < end:
            problems.append(f"stops[{k}].position = {position:g} m: must lie between the start "
                            f"({route.start:g} m) and the end ({end:g} m) of the run")
        elif not position > previous:
            problems.append(f"stops[{k}].position = {position:g} m: stops must be in the order of "
                            "travel")
        previous = max(previous, position)
    if problems:
        raise RouteError(f"route '{route.label}': " + "; ".join(problems))


# --- CSV profiles --------------------------------------------------------------------------------

DISTANCE_UNITS = {"m": 1.0, "km": 1e3}
GRADE_UNITS = {"permille": 1e-3, "‰": 1e-3, "%": 1e-2, "1": 1.0}
RADIUS_UNITS = {"m": 1.0, "km": 1e3}
CURVATURE_UNITS = {"1/m": 1.0, "1/km": 1e-3}
COLUMNS = {"distance": DISTANCE_UNITS, "grade": GRADE_UNITS, "radius": RADIUS_UNITS,
           "curvature": CURVATURE_UNITS, "speed_limit": SPEED_UNITS}


def read_route_csv(path) -> tuple[al.Alignment, list]:
    """The alignment and the speed limits [(chainage [m], limit [m/s])] of a CSV profile
    (module docstring); a :class:`RouteError` names the line and column of a bad entry."""
    path = Path(path)
    where = str(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise RouteError(f"route file {where}: cannot read it: {exc}") from None
    rows = [(n, cells) for n, cells in enumerate(csv.reader(text.splitlines()), start=1)
            if cells and "".join(cells).strip() and not cells[0].lstrip().startswith("#")]
    if len(rows) < 3:
        raise RouteError(f"route file {where}: needs a header and at least two data lines")
    columns = _header(rows[0][1], f"{where} line {rows[0][0]}")
    names = [name for name, _ in columns]
    values = np.empty((len(rows) - 1, len(columns)))
    for r, (line, cells) in enumerate(rows[1:]):
        if len(cells) != len(columns):
            raise RouteError(f"{where} line {line}: {len(cells)} values, the header names "
                             f"{len(columns)} columns")
        for c, cell in enumerate(cells):
            try:
                value = float(cell)
            except ValueError:
                raise RouteError(f"{where} line {line}, column '{names[c]}': {cell.strip()!r} is "
                                 "not a number") from None
            if not math.isfinite(value):
                raise RouteError(f"{where} line {line}, column '{names[c]}': {cell.strip()!r} is "
                                 "not a finite number")
            values[r, c] = value * COLUMNS[names[c]][columns[c][1]]
    lines = [line for line, _ in rows[1:]]
    column = dict(zip(names, values.T))
    distance = column["distance"]
    for r in range(1, distance.size):
        if not distance[r] > distance[r - 1]:
            raise RouteError(f"{where} line {lines[r]}, column 'distance': {distance[r]:g} m does not "
                             f"increase (line {lines[r - 1]} has {distance[r - 1]:g} m); distances "
                             "must increase strictly, without overlapping rows")
    grade = column.get("grade", np.zeros(distance.size))
    if "radius" in column:
        radius = column["radius"]
        curvature = np.where(radius == 0.0, 0.0, 1.0 / np.where(radius == 0.0, 1.0, radius))
    else:
        curvature = column.get("curvature", np.zeros(distance.size))
    segments = []
    for r in range(distance.size - 1):
        label = f"{where} line {lines[r]}"
        length = distance[r + 1] - distance[r]
        try:
            if curvature[r] == 0.0:
                segments.append(al.straight(length, grade[r], label=label))
            else:
                segments.append(al.arc(length, 1.0 / abs(curvature[r]),
                                       "left" if curvature[r] > 0 else "right", 0.0, grade[r],
                                       label=label))
        except TrackError as exc:
            raise RouteError(str(exc)) from None
    try:
        alignment = al.Alignment(segments, start=float(distance[0]))
    except TrackError as exc:
        raise RouteError(f"route file {where}: {exc}") from None
    limits = []
    if "speed_limit" in column:
        for r in range(distance.size - 1):
            limit = column["speed_limit"][r]
            if not limit > 0.0:
                raise RouteError(f"{where} line {lines[r]}, column 'speed_limit': {limit:g} m/s: a "
                                 "speed limit must be > 0 (the train must pass; a stop is a "
                                 "timetable stop in the scenario's [[route.stops]])")
            if not limits or limits[-1][1] != limit:
                limits.append((float(distance[r]), float(limit)))
    return alignment, limits


def _header(cells, where):
    columns = header_columns(cells, where, COLUMNS, "grade [permille]", RouteError)
    names = [n for n, _ in columns]
    if "radius" in names and "curvature" in names:
        raise RouteError(f"{where}: give the curvature as 'radius' or as 'curvature', not both")
    return columns
