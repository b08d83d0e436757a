"""Descriptions of 3-D multibody vehicles: bodies, suspension elements, wheels on rails.

A multibody description (``model = "multibody"``) lists

- ``[bodies.NAME]``: ``type`` (carbody, bogie, wheelset, motor), ``mass`` [kg], ``inertia``
  [roll, pitch, yaw] [kg m^2] (a wheelset's pitch inertia is its polar inertia), ``position``
  [x, y, z] [m] of the centre of gravity in vehicle coordinates (x forward from the vehicle's
  centre, y to the left, z above the rails); a wheelset its nominal rolling ``radius`` [m]; a
  motor the wheelset it ``drives`` (1 = the front one). Exactly one carbody: the reference body.
  The carbody may list its ``floor_points``: ``NAME = { value = [x, y, z], units = "m", … }`` in
  vehicle coordinates, where accelerometers on the floor measure the ride (EN 12299: above the
  bogie centres and at the carbody's centre). A description without them gives no
  ``floor_acceleration``: the floor's height is the vehicle's own, nothing else in the
  description tells it, so no points are made up.
- ``[elements.GROUP]``: ``type`` (a force law of :data:`locodyn.mechanics.suspension.FORCE_LAWS`
  or a torsion law of ``TORSION_LAWS``), ``connects`` = [[body A, body B], …] and for force
  elements ``points`` = one [x, y, z] per pair in vehicle coordinates (where the two bodies are
  joined; a traction rod's end on A, with ``points_b`` its end on B); the law's values, one set
  for the whole group. The elements are named ``GROUP_1``, ``GROUP_2``, ….
- ``[wheel_rail]``: profiles and their mounting, the contact's material and damping, the lift
  limit; ``[running_resistance]``: Davis coefficients of the vehicle.
- ``traction = "NAME"``: a longitudinal description (built-in name or path) whose traction
  circuit, motors and drives power the wheelsets; absent for an unpowered vehicle.

Every physical value is ``{ value = …, units = "…", source = "…" }`` as in the longitudinal
descriptions; values in other units are refused. Overrides by dotted name: ``bodies.carbody.mass``,
``elements.primary.stiffness``, ``wheel_rail.static_friction`` …, and the traction description's
own names (``motor[S2].emf_constant``).
"""

from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from ..fatigue.errors import DurabilityError
from ..mechanics.suspension import FORCE_LAWS, TORSION_LAWS
from ..tomlfile import read_toml
from ..validation import error_lines, suggestion
from .description import (DURABILITY_TABLES, SECTIONS, Value, Vehicle, VehicleError, canonical_units, load_vehicle,
                          override_table, resolve_vehicle)

BODY_TYPES = ("carbody", "bogie", "wheelset", "motor")
MAX_FLOOR_POINTS = 16
"""Floor points a carbody may carry: EN 12299 measures at three; a test with a few more per car is
common, dozens would be a description error (and a large results file)."""
FLOOR_POINT_REACH = 20.0
"""[m] a floor point lies within this horizontal distance of the carbody's centre of gravity (half
the 26.4 m of the longest UIC coach, with room to spare)."""
FLOOR_POINT_HEIGHT = 5.0
"""[m] and below this height above rail (the kinematic gauge's 4.65 m, with room)."""
_POINT_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_-]{0,31}")
ELEMENT_TYPES = FORCE_LAWS + TORSION_LAWS
AXES = ("x", "y", "z")


def _number(value, what, positive=False, nonnegative=False, finite=True):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (finite and not math.isfinite(value)):
        raise ValueError(f"{what}: {value!r} is not a finite number")
    if positive and not value > 0:
        raise ValueError(f"{what}: {value!r} must be > 0")
    if nonnegative and value < 0:
        raise ValueError(f"{what}: {value!r} must be ≥ 0")
    return float(value)


def quantity(entry: Value, units: str, shape: str = "scalar", positive=False, nonnegative=False,
             what: str = "value", finite=True):
    """The checked value of an entry: units, shape ("scalar", "vector" of 3, "points": a list of
    [x, y, z], "list" of numbers) and sign; ``finite=False`` lets a scalar be inf."""
    if canonical_units(entry.units) != canonical_units(units):
        raise ValueError(f"units {entry.units!r}: {what} is in {units!r}; give it in those units")
    value = entry.value
    if shape == "scalar":
        return _number(value, f"value {what}", positive, nonnegative, finite)
    if shape == "vector":
        if not (isinstance(value, list) and len(value) == 3):
            raise ValueError(f"value {value!r}: {what} needs three numbers [x, y, z] [{units}]")
        return [_number(v, f"value {what}", positive, nonnegative) for v in value]
    if shape == "list":
        if not (isinstance(value, list) and value):
            raise ValueError(f"value {value!r}: {what} needs a list of numbers [{units}]")
        return [_number(v, f"value {what}", positive, nonnegative) for v in value]
    if not (isinstance(value, list) and value and all(isinstance(p, list) and len(p) == 3 for p in value)):
        raise ValueError(f"value {value!r}: {what} needs a list of points [x, y, z] [{units}]")
    return [[_number(v, f"value {what}") for v in p] for p in value]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class Body(_Strict):
    type: Literal[BODY_TYPES]
    mass: Value
    inertia: Value
    position: Value
    radius: Value | None = None
    drives: int | None = Field(default=None, ge=1)
    floor_points: dict[str, Value] | None = None
    """Accelerometer points on a carbody's floor: name → [x, y, z] [m] in vehicle coordinates."""

    @model_validator(mode="after")
    def _check(self):
        quantity(self.mass, "kg", positive=True, what="mass")
        quantity(self.inertia, "kg m^2", "vector", positive=True, what="inertia [roll, pitch, yaw]")
        position = quantity(self.position, "m", "vector", what="position [x, y, z]")
        if self.floor_points is not None:
            _check_floor_points(self.type, self.floor_points, position)
        if self.type == "wheelset":
            if self.radius is None:
                raise ValueError("a wheelset needs its nominal rolling radius 'radius' [m]")
            if not 0.1 <= quantity(self.radius, "m", positive=True, what="radius") <= 1.5:
                raise ValueError(f"radius = {self.radius.value!r} m: a wheel radius is 0.1…1.5 m")
        elif self.radius is not None:
            raise ValueError(f"'radius' belongs to a wheelset, not a {self.type}")
        if self.type == "motor" and self.drives is None:
            raise ValueError("a motor needs 'drives' = the wheelset it drives (1 = the front one)")
        if self.type != "motor" and self.drives is not None:
            raise ValueError(f"'drives' belongs to a motor, not a {self.type}")
        return self


def _check_floor_points(body_type: str, points: dict, centre: list) -> None:
    if body_type != "carbody":
        raise ValueError(f"'floor_points' belong to the carbody (where EN 12299 measures the ride), "
                         f"not to a {body_type}")
    if not 1 <= len(points) <= MAX_FLOOR_POINTS:
        raise ValueError(f"floor_points: {len(points)} points; give 1 to {MAX_FLOOR_POINTS}")
    for name, entry in points.items():
        if not _POINT_NAME.fullmatch(name):
            raise ValueError(f"floor_points: name {name!r}: a letter, then up to 31 letters, digits, "
                             f"'_' or '-'")
        x, y, z = quantity(entry, "m", "vector", what=f"floor_points.{name} [x, y, z]")
        reach = math.hypot(x - centre[0], y - centre[1])
        if reach > FLOOR_POINT_REACH or not 0.0 < z < FLOOR_POINT_HEIGHT:
            raise ValueError(
                f"floor_points.{name} = {[x, y, z]} m: a point on the carbody's floor lies within "
                f"{FLOOR_POINT_REACH:g} m of its centre of gravity horizontally (this one "
                f"{reach:.3g} m) and 0 to {FLOOR_POINT_HEIGHT:g} m above rail (vehicle coordinates)")


class Element(_Strict):
    type: Literal[ELEMENT_TYPES]
    connects: list[Annotated[list[str], Field(min_length=2, max_length=2)]] = Field(min_length=1)
    """Pairs [body A, body B] the group's elements join."""
    points: Value | None = None
    points_b: Value | None = None
    stiffness: Value | None = None
    damping: Value | None = None
    axis: Literal[AXES] | None = None
    series_stiffness: Value | None = None
    friction_force: Value | None = None
    friction_speed: Value | None = None
    deflections: Value | None = None
    forces: Value | None = None

    @model_validator(mode="after")
    def _check(self):
        kind = self.type
        needs = {
            "spring_damper": ("points", "stiffness"),
            "series_damper": ("points", "axis", "series_stiffness", "damping"),
            "bump_stop": ("points", "axis", "deflections", "forces"),
            "friction_damper": ("points", "axis", "friction_force", "friction_speed"),
            "traction_rod": ("points", "points_b", "stiffness"),
            "anti_roll_bar": ("stiffness",),
            "torsion_spring": ("axis", "stiffness"),
        }[kind]
        missing = [k for k in needs if getattr(self, k) is None]
        if missing:
            raise ValueError(f"a {kind} needs {', '.join(missing)}")
        allowed = set(needs) | {"type", "connects", "damping"}
        extra = [k for k in type(self).model_fields if getattr(self, k) is not None and k not in allowed]
        if extra:
            raise ValueError(f"a {kind} takes no {', '.join(extra)}")
        pairs = len(self.connects)
        for name in ("points", "points_b"):
            entry = getattr(self, name)
            if entry is not None:
                points = quantity(entry, "m", "points", what=name)
                if len(points) != pairs:
                    raise ValueError(f"'{name}' has {len(points)} points for {pairs} pairs in 'connects'")
        vector = kind == "spring_damper"
        torsion = kind in TORSION_LAWS
        if self.stiffness is not None:
            quantity(self.stiffness, "N m/rad" if torsion else "N/m", "vector" if vector else "scalar",
                     nonnegative=True, what="stiffness")
        if self.damping is not None:
            positive = kind == "series_damper"
            quantity(self.damping, "N m s/rad" if torsion else "N s/m", "vector" if vector else "scalar",
                     positive=positive, nonnegative=True, what="damping")
        if self.series_stiffness is not None:
            quantity(self.series_stiffness, "N/m", positive=True, what="series_stiffness")
        if self.friction_force is not None:
            quantity(self.friction_force, "N", nonnegative=True, what="friction_force")
        if self.friction_speed is not None:
            quantity(self.friction_speed, "m/s", positive=True, what="friction_speed")
        if kind == "bump_stop":
            deflections = quantity(self.deflections, "m", "list", nonnegative=True, what="deflections")
            forces = quantity(self.forces, "N", "list", nonnegative=True, what="forces")
            if len(deflections) != len(forces) or len(deflections) < 2:
                raise ValueError(f"deflections and forces need the same length, at least 2 "
                                 f"(got {len(deflections)} and {len(forces)})")
            if deflections[0] != 0.0 or any(b <= a for a, b in zip(deflections, deflections[1:])):
                raise ValueError(f"deflections {deflections}: start at 0 and increase strictly")
            if any(b < a for a, b in zip(forces, forces[1:])):
                raise ValueError(f"forces {forces}: a bump stop's force must not fall as it compresses")
        if kind == "anti_roll_bar" and self.axis not in (None, "x"):
            raise ValueError("an anti_roll_bar acts about x (roll); use torsion_spring for another axis")
        return self


class WheelRail(_Strict):
    wheel_profile: Value
    rail_profile: Value
    rail_inclination: Value
    gauge: Value
    flange_back_spacing: Value
    shear_modulus: Value
    poisson_ratio: Value
    tangential_damping_time: Value
    normal_damping_ratio: Value
    lift_limit: Value
    steady_creep_speed: Value | None = None
    """[m/s] above it the steady creep law at the kinematic creepages; absent: transient creep
    at every speed."""

    @model_validator(mode="after")
    def _check(self):
        for name in ("wheel_profile", "rail_profile"):
            entry = getattr(self, name)
            if not isinstance(entry.value, str) or not entry.value:
                raise ValueError(f"{name}: a profile name or file path is needed")
        inclination = quantity(self.rail_inclination, "1", nonnegative=True, what="rail_inclination")
        if inclination > 0.1:
            raise ValueError(f"rail_inclination = {inclination!r}: a rail inclination is a slope "
                             f"such as 0.025 (1:40), at most 0.1")
        gauge = quantity(self.gauge, "m", positive=True, what="gauge")
        back = quantity(self.flange_back_spacing, "m", positive=True, what="flange_back_spacing")
        if not 0.9 < gauge < 2.0 or not back < gauge:
            raise ValueError(f"gauge = {gauge} m, flange_back_spacing = {back} m: a gauge of 0.9…2 m "
                             f"and a flange-back spacing below it are needed")
        quantity(self.shear_modulus, "Pa", positive=True, what="shear_modulus")
        nu = quantity(self.poisson_ratio, "1", nonnegative=True, what="poisson_ratio")
        if not nu < 0.5:
            raise ValueError(f"poisson_ratio = {nu}: must be < 0.5")
        quantity(self.tangential_damping_time, "s", nonnegative=True, what="tangential_damping_time")
        ratio = quantity(self.normal_damping_ratio, "1", nonnegative=True, what="normal_damping_ratio")
        if ratio > 1.0:
            raise ValueError(f"normal_damping_ratio = {ratio}: at most 1 (critical damping)")
        quantity(self.lift_limit, "m", positive=True, what="lift_limit")
        self.steady_creep()
        return self

    def steady_creep(self) -> float:
        """The steady-creep speed [m/s]; inf (absent, or given as inf): transient creep always."""
        if self.steady_creep_speed is None:
            return math.inf
        return quantity(self.steady_creep_speed, "m/s", positive=True, what="steady_creep_speed",
                        finite=False)


class Resistance(_Strict):
    a: Value
    b: Value
    c: Value

    @model_validator(mode="after")
    def _check(self):
        for name, units in (("a", "1"), ("b", "s/m"), ("c", "s^2/m^2")):
            quantity(getattr(self, name), units, nonnegative=True, what=name)
        return self


class MultibodySchema(_Strict):
    name: str = Field(min_length=1)
    description: str = ""
    model: Literal["multibody"]
    traction: str | None = None
    bodies: dict[str, Body] = Field(min_length=2)
    elements: dict[str, Element] = Field(min_length=1)
    wheel_rail: WheelRail
    running_resistance: Resistance

    @field_validator("bodies")
    @classmethod
    def _one_carbody(cls, bodies):
        carbodies = [name for name, body in bodies.items() if body.type == "carbody"]
        if len(carbodies) != 1:
            raise ValueError(f"exactly one body of type carbody is needed (the reference), found "
                             f"{len(carbodies)}: {carbodies}")
        if not any(body.type == "wheelset" for body in bodies.values()):
            raise ValueError("a vehicle needs wheelsets")
        return bodies

    @model_validator(mode="after")
    def _references(self):
        problems = []
        for group, element in self.elements.items():
            for k, (a, b) in enumerate(element.connects):
                for end, name in (("A", a), ("B", b)):
                    if name not in self.bodies:
                        problems.append(f"'elements.{group}.connects'[{k}]: body {end} {name!r} is not "
                                        f"in 'bodies'{suggestion(name, self.bodies)}")
                if a == b:
                    problems.append(f"'elements.{group}.connects'[{k}]: an element joins two different "
                                    f"bodies, not {a!r} with itself")
        wheelsets = [n for n, body in self.bodies.items() if body.type == "wheelset"]
        motors = {n: body.drives for n, body in self.bodies.items() if body.type == "motor"}
        for name, drives in motors.items():
            if drives > len(wheelsets):
                problems.append(f"'bodies.{name}.drives' = {drives}: the vehicle has {len(wheelsets)} "
                                f"wheelsets")
        if len(set(motors.values())) != len(motors):
            problems.append(f"'bodies.*.drives' = {sorted(motors.values())}: one motor per wheelset")
        joined = {n for e in self.elements.values() for pair in e.connects for n in pair}
        loose = [n for n in self.bodies if n not in joined]
        if loose:
            problems.append(f"bodies {loose} are joined to nothing by any element")
        if problems:
            raise ValueError("; ".join(problems))
        return self


@dataclass(frozen=True)
class MultibodyVehicle:
    """A validated multibody description; ``traction`` its longitudinal traction description."""

    name: str
    path: Path
    schema: MultibodySchema
    data: dict
    traction: Vehicle | None

    def body_names(self, kind: str | None = None) -> list[str]:
        return [n for n, b in self.schema.bodies.items() if kind is None or b.type == kind]

    def wheelsets(self) -> list[str]:
        """Wheelset bodies from the front (largest x first)."""
        names = self.body_names("wheelset")
        return sorted(names, key=lambda n: -self.schema.bodies[n].position.value[0])

    def total_mass(self) -> float:
        return float(sum(b.mass.value for b in self.schema.bodies.values()))

    def floor_points(self) -> dict[str, list[float]]:
        """The carbody's floor points: name → position [x, y, z] [m] relative to its centre of
        gravity (vehicle axes), in the description's order; empty if it gives none."""
        carbody = self.schema.bodies[self.body_names("carbody")[0]]
        centre = carbody.position.value
        return {name: [float(v) - float(c) for v, c in zip(entry.value, centre)]
                for name, entry in (carbody.floor_points or {}).items()}

    def durability_parameters(self):
        """The durability data of the drive: those of the traction description, which owns the
        drive (a multibody description names its drive through ``traction``, it does not copy it)."""
        if self.traction is None:
            raise DurabilityError(f"vehicle '{self.name}' ({self.path}) has no traction description, "
                                  "hence no drive train whose durability could be analysed")
        return self.traction.durability_parameters()

    def entries(self):
        """(dotted name, value, units, source) of every physical value."""
        def walk(prefix, model):
            for key in type(model).model_fields:
                item = getattr(model, key)
                if isinstance(item, Value):
                    yield f"{prefix}.{key}", item.value, item.units, item.source
        for name, body in self.schema.bodies.items():
            yield from walk(f"bodies.{name}", body)
            for point, entry in (body.floor_points or {}).items():
                yield f"bodies.{name}.floor_points.{point}", entry.value, entry.units, entry.source
        for name, element in self.schema.elements.items():
            yield from walk(f"elements.{name}", element)
        yield from walk("wheel_rail", self.schema.wheel_rail)
        yield from walk("running_resistance", self.schema.running_resistance)


def is_multibody(data: dict) -> bool:
    return isinstance(data, dict) and data.get("model") == "multibody"


def _apply(data: dict, overrides: dict) -> tuple[dict, dict]:
    """The description with its own overrides applied, and the ones for its traction."""
    data = copy.deepcopy(data)
    traction = {}
    for name, new in overrides.items():
        head = str(name).split(".", 1)[0].split("[", 1)[0]
        if head in SECTIONS or head in DURABILITY_TABLES:
            traction[name] = new
            continue
        table, key = override_table(data, name, "the description")
        entry = table.get(key) if isinstance(table, dict) else None
        if not isinstance(entry, dict) or "value" not in entry:
            raise VehicleError(f"override '{name}': the vehicle has no value '{name}' to override")
        if isinstance(new, dict):
            if "units" in new and canonical_units(new["units"]) != canonical_units(entry.get("units", "")):
                raise VehicleError(f"override '{name}': units {new['units']!r}, but this value is in "
                                   f"{entry.get('units')!r}")
            new = new.get("value")
        entry.update(value=new, source=f"override: {name}")
    return data, traction


def load_multibody(source, overrides: dict | None = None, relative_to: Path | None = None,
                   data: dict | None = None) -> MultibodyVehicle:
    """A validated multibody vehicle from a built-in name or a path (or its data, read already)."""
    path = resolve_vehicle(source, relative_to)
    if data is None:
        data = read_toml(path, f"vehicle {str(source)!r}", VehicleError)
    data, traction_overrides = _apply(data, overrides or {})
    try:
        schema = MultibodySchema.model_validate(data)
    except ValidationError as exc:
        lines = error_lines(exc, MultibodySchema)
        raise VehicleError(f"vehicle {path}: invalid multibody description\n  " + "\n  ".join(lines)) from None
    traction = None
    if schema.traction is not None:
        traction = load_vehicle(schema.traction, traction_overrides, relative_to=path.parent)
        wheelsets = len([b for b in schema.bodies.values() if b.type == "wheelset"])
        if traction.count("wheelset") != wheelsets:
            raise VehicleError(f"vehicle {path}: traction = {schema.traction!r} has "
                               f"{traction.count('wheelset')} wheelsets, this vehicle {wheelsets}")
        driven = set(traction.per_instance("motor.wheelset"))
        carried = {b.drives for b in schema.bodies.values() if b.type == "motor"}
        if carried and carried != driven:
            raise VehicleError(f"vehicle {path}: motor bodies drive wheelsets {sorted(carried)}, the "
                               f"traction description's motors {sorted(driven)}")
    elif traction_overrides:
        raise VehicleError(f"overrides {sorted(traction_overrides)}: vehicle {schema.name!r} has no "
                           f"traction description")
    return MultibodyVehicle(schema.name, path, schema, data, traction)


def load_any_vehicle(source, overrides: dict | None = None, relative_to: Path | None = None):
    """A longitudinal :class:`Vehicle` or a :class:`MultibodyVehicle`, whichever the file describes."""
    if isinstance(source, (Vehicle, MultibodyVehicle)):
        return load_vehicle(source, overrides) if isinstance(source, Vehicle) else (
            load_multibody(source.path, overrides, data=source.data) if overrides else source)
    path = resolve_vehicle(source, relative_to)
    data = read_toml(path, f"vehicle {str(source)!r}", VehicleError)
    if is_multibody(data):
        return load_multibody(path, overrides, data=data)
    return load_vehicle(path, overrides)
