"""Vehicle descriptions: TOML data with a pydantic schema, every value with units and source.

A description names its sections and, in each, its values as ``{ value = …, units = "…",
source = "…" }``. The schema below (``SECTIONS``) says for every value its units (a value given in
other units is refused, not converted), what it may be (positive, a fraction, an integer …) and
whether it may differ per instance: in the per-instance sections (``wheelset``, ``drive`` per
wheelset, ``motor`` per motor) a value is either one number for all instances or a list with one
number per instance. Physically impossible vehicles are refused before anything runs.

Durability data (optional): ``[gear_pair]`` (ISO 6336 inputs) and one ``[durability.NAME]`` table
per drive-train component with its load, counting and S–N curve, validated by the models of
:mod:`locodyn.fatigue.parameters` (see there for the keys).

Any value can be overridden by its dotted name (:func:`apply_overrides`), per instance where the
section has instances: ``wheelset[3].radius`` (wheelsets from the front, 1-based),
``motor[S2].emf_constant`` or ``motor[2].emf_constant``, ``body.mass``; durability values by their
path, ``gear_pair.dynamic_factor``, ``durability.pinion_tooth_root.curve.slope``.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    create_model,
    model_validator,
)

from ..fatigue.errors import DurabilityError
from ..fatigue.parameters import Component, DurabilityParameters, GearPair
from ..tomlfile import read_toml
from ..traction.magnetisation import relative_flux_slope
from ..validation import error_lines, suggestion


class VehicleError(ValueError):
    """A vehicle description that cannot be used; the message names the key and the value."""


@dataclass(frozen=True)
class Spec:
    """What one value may be: units, kind of value, bounds, per instance or not."""

    units: str
    description: str
    kind: str = "number"  # number | integer | table | text | groups | range
    minimum: float | None = None  # inclusive
    above: float | None = None  # exclusive lower bound
    maximum: float | None = None  # inclusive
    below: float | None = None  # exclusive upper bound
    infinite: bool = False  # +inf allowed (e.g. a flat profile's radius)
    optional: bool = False

    def allowed(self) -> str:
        parts = []
        if self.above is not None:
            parts.append(f"> {self.above:g}")
        if self.minimum is not None:
            parts.append(f"≥ {self.minimum:g}")
        if self.below is not None:
            parts.append(f"< {self.below:g}")
        if self.maximum is not None:
            parts.append(f"≤ {self.maximum:g}")
        kind = {"integer": "an integer", "table": "a list of numbers", "text": "a text",
                "groups": "a list of lists of field-group numbers",
                "range": "a pair [first, last] of positions"}.get(self.kind, "a number")
        return kind + (" " + " and ".join(parts) if parts else "") + f" [{self.units}]"


POSITIVE = dict(above=0.0)
NONNEGATIVE = dict(minimum=0.0)
FRACTION = dict(above=0.0, maximum=1.0)

# section → (instances: None or the name of its count, {value name: Spec})
SECTIONS: dict[str, tuple[str | None, dict[str, Spec]]] = {
    "body": (None, {
        "mass": Spec("kg", "service mass of the vehicle", **POSITIVE),
        "carbody_mass": Spec("kg", "carbody mass (without bogies)", **POSITIVE),
        "carbody_centre_of_gravity_height": Spec("m", "carbody centre of gravity above rail", **POSITIVE),
        "coupler_height": Spec("m", "coupler height above rail", **POSITIVE),
        "traction_linkage_height": Spec("m", "bogie-to-body traction linkage above rail", **NONNEGATIVE),
        "bogie_pivot_distance": Spec("m", "distance between the bogie pivots", **POSITIVE),
        "bogie_wheelbase": Spec("m", "wheelbase of a bogie", **POSITIVE),
        "length": Spec("m", "length over buffers", optional=True, **POSITIVE),
        "frontal_area": Spec("m^2", "frontal area, for the air resistance of a light engine",
                             optional=True, **POSITIVE),
    }),
    "wheelset": ("count", {
        "count": Spec("1", "number of wheelsets", kind="integer", minimum=1, maximum=12),
        "bogie": Spec("1", "bogie carrying the wheelset (1 = front)", kind="integer", minimum=1),
        "radius": Spec("m", "nominal rolling radius", above=0.0, maximum=1.5),
        "inertia": Spec("kg m^2", "polar inertia of the wheelset with gear and coupling", **POSITIVE),
    }),
    "drive": ("wheelset.count", {
        "gear_teeth_pinion": Spec("1", "teeth of the pinion", kind="integer", minimum=1),
        "gear_teeth_wheel": Spec("1", "teeth of the gear wheel", kind="integer", minimum=1),
        "gear_efficiency": Spec("1", "gear efficiency in the direction power flows", **FRACTION),
        "rotor_inertia": Spec("kg m^2", "rotor inertia with the pinion", **POSITIVE),
        "flexible_model": Spec("", "drive-train description for drivetrain = \"flexible\"", kind="text"),
    }),
    "motor": ("count", {
        "count": Spec("1", "number of traction motors", kind="integer", minimum=1, maximum=12),
        "wheelset": Spec("1", "wheelset the motor drives (1 = front)", kind="integer", minimum=1),
        "field_group": Spec("1", "field group whose shunt bridges its field winding", kind="integer",
                            minimum=1),
        "emf_constant": Spec("V s/rad", "k_E: EMF per unit flux and rotor speed", **POSITIVE),
        "torque_constant": Spec("N m/A", "k_M: torque per unit flux and current (≤ k_E)", **POSITIVE),
        "saturation_current": Spec("A", "current at which the saturating term is one half", **POSITIVE),
        "flux_offset": Spec("1", "offset Φ0 of the magnetisation fit", minimum=0.0, below=1.0),
        "flux_offset_current": Spec("A", "current scale over which the offset sets in", **POSITIVE),
        "armature_resistance": Spec("ohm", "armature resistance (with interpoles)", **POSITIVE),
        "field_resistance": Spec("ohm", "series field winding resistance", **POSITIVE),
        "armature_inductance": Spec("H", "armature circuit inductance", **POSITIVE),
        "field_inductance": Spec("H", "series field winding inductance", **POSITIVE),
        "maximum_speed": Spec("rad/s", "highest permitted rotor speed", **POSITIVE),
    }),
    "circuit": (None, {
        "fixed_resistance": Spec("ohm", "fixed extra resistance per branch", **NONNEGATIVE),
        "discharge_resistance": Spec("ohm", "arc and discharge path after a trip", **POSITIVE),
        "overcurrent_trip": Spec("A", "overcurrent relay setting", **POSITIVE),
        "slip_relay_pickup": Spec("rad/s", "motor speed spread at which the slip relay picks up", **POSITIVE),
        "slip_relay_dropout": Spec("rad/s", "spread at which it drops out (< pick-up)", **POSITIVE),
        "contactor_delay_first": Spec("s", "from the command to the first position", **NONNEGATIVE),
        "contactor_delay": Spec("s", "between successive steps up", **POSITIVE),
        "contactor_delay_down": Spec("s", "for a step down", **POSITIVE),
        "line_voltage_nominal": Spec("V", "nominal line voltage", **POSITIVE),
        "line_voltage_minimum": Spec("V", "lowest line voltage in service", **POSITIVE),
        "line_voltage_maximum": Spec("V", "highest line voltage in service", **POSITIVE),
        "field_weakening_shunt_resistance": Spec("ohm", "shunt per field-weakening step", kind="table",
                                                 **POSITIVE),
        "rheostat_resistance": Spec("ohm", "external resistance per branch, positions 1…N", kind="table",
                                    **NONNEGATIVE),
    }),
    "running_resistance": (None, {
        "a": Spec("1", "Davis a per unit weight", **NONNEGATIVE),
        "b": Spec("s/m", "Davis b per unit weight", **NONNEGATIVE),
        "c": Spec("s^2/m^2", "Davis c per unit weight", **NONNEGATIVE),
    }),
    "brake": (None, {
        "material": Spec("", "\"cast-iron\" blocks on the treads or \"disc\" pads", kind="text"),
        "blocks_per_wheelset": Spec("1", "blocks (pads) acting on each wheelset", kind="integer",
                                    minimum=1),
        "block_force": Spec("N", "normal force of one block (pad) at full cylinder pressure",
                            **POSITIVE),
        "maximum_cylinder_pressure": Spec("Pa", "brake-cylinder pressure of a full application",
                                          **POSITIVE),
        "application_time": Spec("s", "time to 95 % of the full cylinder pressure", **POSITIVE),
        "release_time": Spec("s", "time from full pressure to 0.4 bar", **POSITIVE),
        "pad_friction": Spec("1", "friction coefficient of disc pads", **FRACTION),
        "friction_radius_ratio": Spec("1", "disc friction radius over wheel radius", **FRACTION),
        "slide_on": Spec("1", "wheel-slide protection: slip at which it vents a cylinder", **FRACTION),
        "slide_off": Spec("1", "slip at which it lets the cylinder refill (< slide_on)", **FRACTION),
        "vent_time_constant": Spec("s", "time constant of the dump valve venting a cylinder",
                                   **POSITIVE),
    }),
    "contact": (None, {
        "rail_crown_radius": Spec("m", "rail head crown radius", **POSITIVE),
        "wheel_transverse_radius": Spec("m", "wheel tread transverse radius (inf: conical)", above=0.0,
                                        infinite=True),
        "tangential_damping_time": Spec("s", "Kelvin-Voigt time of the tangential deformation", **NONNEGATIVE),
        "shear_modulus": Spec("Pa", "shear modulus of wheel and rail steel", **POSITIVE),
        "poisson_ratio": Spec("1", "Poisson's ratio", minimum=0.0, below=0.5),
    }),
}
DURABILITY_TABLES = ("gear_pair", "durability")
"""Optional tables of durability data (:mod:`locodyn.fatigue.parameters`), overridden by path."""
OPTIONAL_SECTIONS = ("brake",)
"""Sections a vehicle may leave out (a vehicle without them cannot do what they describe)."""
CONNECTION = {
    "groups": Spec("1", "field groups (1-based) in each parallel branch", kind="groups"),
    "positions": Spec("1", "first and last controller position of the connection", kind="range"),
}

# one spelling of each unit; written alternatives are accepted
_UNIT_SPELLINGS = {"N·m": "N m", "N*m": "N m", "Nm": "N m", "kg·m²": "kg m^2", "kg m2": "kg m^2",
                   "kg*m^2": "kg m^2", "Ω": "ohm", "ohms": "ohm", "V·s/rad": "V s/rad",
                   "N·m/A": "N m/A", "s²/m²": "s^2/m^2", "s2/m2": "s^2/m^2", "-": "1"}


def canonical_units(units: str) -> str:
    text = " ".join(str(units).split())
    return _UNIT_SPELLINGS.get(text, text)


class Value(BaseModel):
    """``{ value = …, units = "…", source = "…" }``."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)
    value: Any
    units: str
    source: str = Field(min_length=1)

    @model_validator(mode="before")
    @classmethod
    def _table(cls, data):
        if not isinstance(data, (dict, Value)):
            raise ValueError(f"{data!r}: must be a table {{ value = …, units = \"…\", source = \"…\" }}")
        return data


def _number_problem(spec: Spec, number) -> str | None:
    if isinstance(number, bool) or not isinstance(number, (int, float)):
        return f"{number!r} is not a number"
    if math.isnan(number) or (math.isinf(number) and not (spec.infinite and number > 0)):
        return f"{number!r} is not a finite number"
    if spec.kind in ("integer", "range") and not float(number).is_integer():
        return f"{number!r} is not an integer"
    if spec.above is not None and not number > spec.above:
        return f"{number!r} must be > {spec.above:g}"
    if spec.minimum is not None and number < spec.minimum:
        return f"{number!r} must be ≥ {spec.minimum:g}"
    if spec.below is not None and not number < spec.below:
        return f"{number!r} must be < {spec.below:g}"
    if spec.maximum is not None and number > spec.maximum:
        return f"{number!r} must be ≤ {spec.maximum:g}"
    return None


def check_value(spec: Spec, entry: Value, per_instance: bool) -> Value:
    """Raise ValueError naming what is wrong with one value against its spec."""
    if canonical_units(entry.units) != canonical_units(spec.units):
        raise ValueError(f"units {entry.units!r}: this value is in {spec.units!r} "
                         f"({spec.description}); give it in those units")
    value = entry.value
    if spec.kind == "text":
        if not isinstance(value, str):
            raise ValueError(f"value {value!r}: a text is needed ({spec.description})")
        return entry
    if spec.kind == "groups":
        ok = (isinstance(value, list) and value and all(
            isinstance(b, list) and b and all(isinstance(g, int) and not isinstance(g, bool) and g >= 1
                                              for g in b) for b in value))
        if not ok:
            raise ValueError(f"value {value!r}: {spec.allowed()}, e.g. [[1, 2]] or [[1], [2]]")
        return entry
    if spec.kind == "range":
        if not (isinstance(value, list) and len(value) == 2):
            raise ValueError(f"value {value!r}: {spec.allowed()}")
        for number in value:
            problem = _number_problem(Spec(spec.units, "", "integer", minimum=1), number)
            if problem:
                raise ValueError(f"value {value!r}: {problem}")
        if value[1] < value[0]:
            raise ValueError(f"value {value!r}: the last position must not be before the first")
        return entry
    numbers = value if isinstance(value, list) else [value]
    if spec.kind == "table":
        if not isinstance(value, list):
            raise ValueError(f"value {value!r}: {spec.allowed()}")
    elif isinstance(value, list) and not per_instance:
        raise ValueError(f"value {value!r}: one number is needed here, not a list ({spec.allowed()})")
    if isinstance(value, list) and not value and spec.kind != "table":
        raise ValueError("value []: an empty list")
    for number in numbers:
        problem = _number_problem(spec, number)
        if problem:
            raise ValueError(f"value {problem}; allowed: {spec.allowed()}")
    return entry


def _field(spec: Spec, per_instance: bool):
    """The annotated type of one value: a :class:`Value` checked against its spec."""
    checked = Annotated[Value, AfterValidator(lambda entry: check_value(spec, entry, per_instance)),
                        Field(description=f"{spec.description} [{spec.units}]")]
    return (checked | None, None) if spec.optional else (checked, ...)


def _section_model(name: str, per_instance: bool, specs: dict[str, Spec]) -> type[BaseModel]:
    return create_model(
        f"{name.title().replace('_', '')}Section",
        __config__=ConfigDict(extra="forbid", strict=True, frozen=True),
        **{key: _field(spec, per_instance and key != "count") for key, spec in specs.items()},
    )


_Connection = create_model(
    "Connection",
    __config__=ConfigDict(extra="forbid", strict=True, frozen=True),
    **{key: _field(spec, False) for key, spec in CONNECTION.items()},
)


_SECTION_MODELS = {name: _section_model(name, per is not None, specs)
                   for name, (per, specs) in SECTIONS.items()}
CircuitSection = create_model(
    "CircuitSectionWithConnections",
    __base__=_SECTION_MODELS["circuit"],
    connections=(dict[str, _Connection], ...),
)
_SECTION_MODELS["circuit"] = CircuitSection


VehicleSchema = create_model(
    "VehicleSchema",
    __doc__="The vehicle description: its name and the sections of SECTIONS.",
    __config__=ConfigDict(extra="forbid", strict=True, frozen=True),
    __validators__={"_consistent": model_validator(mode="after")(
        lambda self: _raise_problems(self, _consistency(self)))},
    name=(str, Field(min_length=1)),
    description=(str, ""),
    **{name: ((model | None, None) if name in OPTIONAL_SECTIONS else (model, ...))
       for name, model in _SECTION_MODELS.items()},
    gear_pair=(GearPair | None, None),
    durability=(Annotated[dict[str, Component], Field(min_length=1)] | None, None),
)


def _raise_problems(schema, problems):
    if problems:
        raise ValueError("; ".join(problems))
    return schema


def _values(section, key, count):
    value = getattr(section, key).value
    return list(value) if isinstance(value, list) else [value] * count


def _consistency(v) -> list[str]:
    """Cross-checks between values: counts, topology, physics."""
    problems = []
    wheelsets = int(v.wheelset.count.value)
    motors = int(v.motor.count.value)
    for section, count in (("wheelset", wheelsets), ("drive", wheelsets), ("motor", motors)):
        for key in SECTIONS[section][1]:
            entry = getattr(getattr(v, section), key)
            if key != "count" and isinstance(entry.value, list) and len(entry.value) != count:
                problems.append(f"'{section}.{key}' has {len(entry.value)} values for {count} "
                                f"{'motors' if section == 'motor' else 'wheelsets'}")
    if problems:
        return problems
    driven = _values(v.motor, "wheelset", motors)
    bad = [w for w in driven if not 1 <= w <= wheelsets]
    if bad:
        problems.append(f"'motor.wheelset' = {driven}: wheelsets are 1…{wheelsets}")
    elif len(set(driven)) != len(driven):
        problems.append(f"'motor.wheelset' = {driven}: a wheelset is driven by one motor")
    groups = _values(v.motor, "field_group", motors)
    group_count = max(groups)
    if sorted(set(groups)) != list(range(1, group_count + 1)):
        problems.append(f"'motor.field_group' = {groups}: groups must be numbered 1…{group_count} "
                        f"without gaps")
    positions = len(v.circuit.rheostat_resistance.value)
    if positions == 0:
        problems.append("'circuit.rheostat_resistance' is empty: the controller needs positions")
    covered = []
    for name, connection in v.circuit.connections.items():
        branches = connection.groups.value
        flat = sorted(g for branch in branches for g in branch)
        if flat != list(range(1, group_count + 1)):
            problems.append(
                f"'circuit.connections.{name}.groups' = {branches}: each of the {group_count} field "
                f"groups ({motors} motors) must be in exactly one branch")
        first, last = connection.positions.value
        if last > positions:
            problems.append(f"'circuit.connections.{name}.positions' = {[first, last]}: the rheostat "
                            f"table has {positions} positions")
        covered += list(range(int(first), int(last) + 1))
    if sorted(covered) != list(range(1, positions + 1)):
        problems.append(f"'circuit.connections': their positions must cover 1…{positions} once each")
    pickup, dropout = v.circuit.slip_relay_pickup.value, v.circuit.slip_relay_dropout.value
    if not dropout < pickup:
        problems.append(f"'circuit.slip_relay_dropout' = {dropout}: must be below the pick-up {pickup}")
    low, nominal, high = (v.circuit.line_voltage_minimum.value, v.circuit.line_voltage_nominal.value,
                          v.circuit.line_voltage_maximum.value)
    if not low <= nominal <= high:
        problems.append(f"'circuit.line_voltage_*': minimum {low} ≤ nominal {nominal} ≤ maximum {high} "
                        f"is needed")
    if v.brake is not None:
        if v.brake.material.value not in ("cast-iron", "disc"):
            problems.append(f"'brake.material' = {v.brake.material.value!r}: allowed: cast-iron, disc")
        if not v.brake.slide_off.value < v.brake.slide_on.value:
            problems.append(f"'brake.slide_off' = {v.brake.slide_off.value}: must be below "
                            f"brake.slide_on = {v.brake.slide_on.value}")
    if not v.body.carbody_mass.value < v.body.mass.value:
        problems.append(f"'body.carbody_mass' = {v.body.carbody_mass.value}: must be below the vehicle's "
                        f"mass {v.body.mass.value}")
    problems += _durability_consistency(v, wheelsets)
    k_e, k_m = _values(v.motor, "emf_constant", motors), _values(v.motor, "torque_constant", motors)
    for k, (e, m) in enumerate(zip(k_e, k_m), start=1):
        if m > e:
            problems.append(f"'motor[{k}].torque_constant' = {m}: above the EMF constant {e} the "
                            f"motor would give more shaft power than it takes (k_M ≤ k_E)")
    for k in range(motors):
        args = [_values(v.motor, key, motors)[k] for key in
                ("saturation_current", "flux_offset", "flux_offset_current")]
        currents = [0.0, *[10.0 ** (e / 8) for e in range(-8, 33)]]
        if min(relative_flux_slope(i, *args) for i in currents) <= 0.0:
            problems.append(f"'motor[{k + 1}]': the magnetisation (saturation_current, flux_offset, "
                            f"flux_offset_current = {args}) does not rise monotonically with the current")
    return problems


def _durability_consistency(v, wheelsets: int) -> list[str]:
    """The gear pair the tooth components need, with the teeth of the drive section."""
    problems = []
    if v.durability is not None and v.gear_pair is None:
        needs = [name for name, c in v.durability.items() if c.stress != "load" or c.cycles == "engagements"]
        if needs:
            problems.append(f"'durability.{needs[0]}' (stress = {v.durability[needs[0]].stress!r}, cycles = "
                            f"{v.durability[needs[0]].cycles!r}) needs a [gear_pair] table"
                            + (f"; so do {', '.join(needs[1:])}" if len(needs) > 1 else ""))
    if v.gear_pair is not None:
        for pair_key, drive_key in (("pinion_teeth", "gear_teeth_pinion"), ("gear_teeth", "gear_teeth_wheel")):
            teeth = getattr(v.gear_pair, pair_key).value
            drive = _values(v.drive, drive_key, wheelsets)
            if any(z != teeth for z in drive):
                problems.append(f"'gear_pair.{pair_key}' = {teeth:g}: the drive's {drive_key} = {drive}; "
                                f"the rated gear pair must be the one that drives")
    return problems


@dataclass(frozen=True)
class Vehicle:
    """A validated vehicle description: ``vehicle["motor.emf_constant"]`` gives the SI value.

    For a per-instance value that differs between instances, the list of values; use
    :meth:`per_instance` for one value per instance always.
    """

    name: str
    path: Path
    schema: BaseModel  # VehicleSchema
    data: dict  # the TOML data as read, overrides applied

    def has(self, key: str) -> bool:
        """Whether the description gives this value (or, for a bare name, this section)."""
        section, _, name = key.partition(".")
        part = getattr(self.schema, section, None)
        return part is not None and (not name or getattr(part, name, None) is not None)

    def get(self, key: str, default=None):
        """The value of key, or default where the description leaves it out."""
        return self[key] if self.has(key) else default

    def _entry(self, key: str) -> Value:
        section, _, name = key.partition(".")
        try:
            entry = getattr(getattr(self.schema, section), name)
        except AttributeError:
            raise VehicleError(f"vehicle '{self.name}' has no value '{key}'") from None
        if not isinstance(entry, Value):
            raise VehicleError(f"vehicle '{self.name}': '{key}' is not a value")
        return entry

    def __getitem__(self, key: str):
        value = self._entry(key).value
        if isinstance(value, list) and SECTIONS[key.partition(".")[0]][0] and len(set(value)) == 1:
            return value[0]
        return value

    def per_instance(self, key: str) -> list:
        section = key.partition(".")[0]
        count = self.count(section)
        value = self._entry(key).value
        return list(value) if isinstance(value, list) else [value] * count

    def count(self, section: str) -> int:
        counter = SECTIONS[section][0]
        if counter is None:
            return 1
        owner, _, key = counter.rpartition(".")
        return int(getattr(getattr(self.schema, owner or section), key).value)

    def units(self, key: str) -> str:
        return self._entry(key).units

    def source(self, key: str) -> str:
        return self._entry(key).source

    def entries(self):
        """(dotted name, value, units, source) of every value, in file order."""
        for section in SECTIONS:
            if getattr(self.schema, section) is None:
                continue
            for key in SECTIONS[section][1]:
                entry = getattr(getattr(self.schema, section), key)
                if entry is not None:
                    yield f"{section}.{key}", entry.value, entry.units, entry.source
        for name, connection in self.schema.circuit.connections.items():
            for key in CONNECTION:
                entry = getattr(connection, key)
                yield f"circuit.connections.{name}.{key}", entry.value, entry.units, entry.source
        if self.schema.gear_pair is not None:
            for key in type(self.schema.gear_pair).model_fields:
                entry = getattr(self.schema.gear_pair, key)
                yield f"gear_pair.{key}", entry.value, entry.units, entry.source
        for name, component in (self.schema.durability or {}).items():
            curve = component.curve
            for key in type(curve).model_fields:
                entry = getattr(curve, key)
                if entry is not None and hasattr(entry, "source"):
                    yield f"durability.{name}.curve.{key}", entry.value, entry.units, entry.source

    def durability_parameters(self) -> DurabilityParameters:
        """The vehicle's gear pair and components with their S–N curves, for the durability analysis."""
        if self.schema.durability is None:
            raise DurabilityError(
                f"vehicle '{self.name}' ({self.path}) has no [durability.<component>] tables: the durability "
                "analysis needs each drive-train component's load, counting and S-N curve there "
                "(and a [gear_pair] table for gear teeth), as in the built-in eu07.toml")
        return DurabilityParameters(name=self.name, description=self.schema.description,
                                    gear_pair=self.schema.gear_pair, durability=dict(self.schema.durability))

    @property
    def values(self) -> dict:
        return {key: value for key, value, _, _ in self.entries()}

    @property
    def sources(self) -> dict:
        return {key: source for key, _, _, source in self.entries()}

    @property
    def units_by_key(self) -> dict:
        return {key: units for key, _, units, _ in self.entries()}


def builtin_vehicles() -> dict[str, Path]:
    """Names and files of the built-in vehicle descriptions (files without '_' in the name)."""
    folder = resources.files("locodyn") / "data" / "vehicles"
    return {entry.name.removesuffix(".toml"): Path(str(entry)) for entry in folder.iterdir()
            if entry.name.endswith(".toml") and "_" not in entry.name}


def resolve_vehicle(source: str | Path, relative_to: Path | None = None) -> Path:
    """The file of a built-in name or a path (relative to ``relative_to``'s folder if given)."""
    builtins = builtin_vehicles()
    if str(source) in builtins:
        return builtins[str(source)]
    path = Path(source)
    if relative_to is not None and not path.is_absolute():
        path = relative_to / path
    if not path.is_file():
        where = f" (looked in {relative_to})" if relative_to is not None else ""
        raise VehicleError(
            f"no vehicle description file {str(source)!r}{where} and no built-in vehicle of that "
            f"name{suggestion(str(source), builtins)} (built-in: {', '.join(sorted(builtins))})")
    return path


def load_vehicle(source, overrides: dict | None = None, relative_to: Path | None = None) -> Vehicle:
    """A validated vehicle from a built-in name, a TOML path or a :class:`Vehicle`.

    overrides: ``{"wheelset[3].radius": 0.6125, ...}`` applied before validation (see
    :func:`apply_overrides`).
    """
    if isinstance(source, Vehicle):
        if not overrides:
            return source
        path, data = source.path, copy.deepcopy(source.data)
    else:
        path = resolve_vehicle(source, relative_to)
        data = read_toml(path, f"vehicle {str(source)!r}", VehicleError)
    if overrides:
        data = apply_overrides(data, overrides)
    try:
        schema = VehicleSchema.model_validate(data)
    except ValidationError as exc:
        lines = error_lines(exc, VehicleSchema)
        changed = f" with the overrides {', '.join(map(str, overrides))}" if overrides else ""
        raise VehicleError(f"vehicle {path}{changed}: invalid description\n  " + "\n  ".join(lines)) from None
    return Vehicle(name=schema.name, path=path, schema=schema, data=data)


def _parse_name(name: str) -> tuple[str, str | None, str]:
    """'wheelset[3].radius' → ('wheelset', '3', 'radius'); 'body.mass' → ('body', None, 'mass')."""
    section, dot, key = name.partition(".")
    if not dot or not key:
        raise VehicleError(f"override '{name}': write section.value or section[instance].value, "
                           f"e.g. 'wheelset[3].radius'")
    index = None
    if section.endswith("]") and "[" in section:
        section, _, index = section[:-1].partition("[")
    return section, index, key


def apply_overrides(data: dict, overrides: dict) -> dict:
    """A copy of the description data with values replaced by dotted name.

    A value is a number (or list, or text) in the schema's units, or ``{value, units}`` with the
    units checked. The entry's source becomes "override: <name>".
    """
    data = copy.deepcopy(data)
    for name, new in overrides.items():
        if str(name).split(".", 1)[0] in DURABILITY_TABLES:
            _override_path(data, str(name), new)
            continue
        section, index, key = _parse_name(str(name))
        if section not in SECTIONS:
            raise VehicleError(f"override '{name}': no section '{section}'"
                               f"{suggestion(section, SECTIONS)} (sections: {', '.join(SECTIONS)})")
        per, specs = SECTIONS[section]
        if key not in specs:
            raise VehicleError(f"override '{name}': section '{section}' has no value '{key}'"
                               f"{suggestion(key, specs)} (values: {', '.join(specs)})")
        spec = specs[key]
        if isinstance(new, dict):
            unknown = set(new) - {"value", "units"}
            if unknown or "value" not in new:
                raise VehicleError(f"override '{name}' = {new!r}: give a value, or a table with "
                                   f"'value' and 'units'")
            units = str(new.get("units", spec.units))
            if canonical_units(units) != canonical_units(spec.units):
                raise VehicleError(f"override '{name}': units {units!r}, but this value is in "
                                   f"{spec.units!r}")
            new = new["value"]
        entry = data.setdefault(section, {}).get(key)
        if not isinstance(entry, dict):
            raise VehicleError(f"override '{name}': the vehicle has no value '{section}.{key}' to override")
        if index is None:
            entry.update(value=new, source=f"override: {name}")
            continue
        if per is None or key == "count":
            raise VehicleError(f"override '{name}': '{section}.{key}' is one value for the whole "
                               f"vehicle; write '{section}.{key}'")
        count = _count_of(data, section)
        position = _instance_index(index, section, count, name)
        values = entry["value"] if isinstance(entry["value"], list) else [entry["value"]] * count
        if len(values) != count:
            raise VehicleError(f"override '{name}': '{section}.{key}' has {len(values)} values for "
                               f"{count} instances")
        values = list(values)
        values[position] = new
        entry.update(value=values, source=f"{entry.get('source', '')}; override: {name}")
    return data


def override_table(data: dict, name: str, top: str) -> tuple:
    """The table holding the value a dotted override ``name`` names, and its last key; a missing
    table on the way is an error naming it (``top``: what the description is called there)."""
    parts = str(name).split(".")
    table = data
    for depth, part in enumerate(parts[:-1]):
        if not isinstance(table, dict) or part not in table:
            where = ".".join(parts[:depth]) or top
            known = list(table) if isinstance(table, dict) else []
            raise VehicleError(f"override '{name}': {where} has no '{part}'{suggestion(part, known)}"
                               + (f" (has: {', '.join(known)})" if known else ""))
        table = table[part]
    return table, parts[-1]


def _override_path(data: dict, name: str, new) -> None:
    """Replace a durability value by its path, e.g. 'durability.pinion_tooth_root.curve.slope'.

    A ``{ value, units, source }`` entry takes a number (or ``{value, units}``, units checked) and
    the source "override: <name>"; a plain key (a component's ``load``, ``cycles`` …) takes its new text.
    """
    parts = name.split(".")
    table, key = override_table(data, name, "the vehicle")
    if not isinstance(table, dict) or key not in table or len(parts) < 2:
        known = list(table) if isinstance(table, dict) else []
        raise VehicleError(f"override '{name}': the vehicle has no value '{name}' to override"
                           f"{suggestion(key, known)}")
    entry = table[key]
    if isinstance(entry, dict) and "value" in entry:
        if isinstance(new, dict):
            unknown = set(new) - {"value", "units"}
            if unknown or "value" not in new:
                raise VehicleError(f"override '{name}' = {new!r}: give a value, or a table with "
                                   f"'value' and 'units'")
            if "units" in new and canonical_units(new["units"]) != canonical_units(entry.get("units", "")):
                raise VehicleError(f"override '{name}': units {new['units']!r}, but this value is in "
                                   f"{entry.get('units')!r}")
            new = new["value"]
        entry.update(value=new, source=f"override: {name}")
    elif isinstance(entry, dict):
        raise VehicleError(f"override '{name}': a table, not a value; name one of its values "
                           f"({', '.join(entry)})")
    else:
        table[key] = new


def _count_of(data, section) -> int:
    counter = SECTIONS[section][0]
    owner, _, key = counter.rpartition(".")
    try:
        return int(data[owner or section][key]["value"])
    except (KeyError, TypeError, ValueError):
        raise VehicleError(f"the vehicle has no valid '{owner or section}.{key}'") from None


def _instance_index(index: str, section: str, count: int, name: str) -> int:
    text = index.strip()
    if section == "motor" and text.upper().startswith("S"):
        text = text[1:]
    if not text.isdigit() or not 1 <= int(text) <= count:
        labels = "S1…S%d or 1…%d" % (count, count) if section == "motor" else f"1…{count}"
        raise VehicleError(f"override '{name}': no {section} [{index}]; the vehicle has {count} "
                           f"({labels})")
    return int(text) - 1
