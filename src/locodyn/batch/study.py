"""A parameter study: its description checked against the base scenario, its cases, its hash.

The case table is the Cartesian product of every grid axis, every zip group (its axes varied
together, as one factor) and the random draws (as one factor of ``random.cases`` draws), with the
last factor varying fastest. Cases are numbered from 1. Random values come from numpy's PCG64
generator seeded with ``random.seed``, one axis after another in the order written, so the same
study gives the same cases everywhere.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import tomli_w
from pydantic import ValidationError

from ..scenario import ScenarioError, builtin_scenarios, parse_scenario
from ..tomlfile import read_toml
from ..validation import error_lines, suggestion
from ..vehicle.description import VehicleError, builtin_vehicles, resolve_vehicle
from .parameters import ParameterError, set_scenario_value, split_name, units_and_meaning
from .schema import Choice, Normal, StudySchema, Uniform

MAX_CASES = 1_000_000  # more cases than this need an explicit confirmation
FULL_CHECK_LIMIT = 1000  # up to this many cases every case is validated whole before running
MAX_REPORTED = 10  # problems listed in one error message
FORMAT = "locodyn-study-1"


class StudyError(ValueError):
    """A study that cannot be run; the message names the axis, the case and the value."""


@dataclass(frozen=True)
class Axis:
    name: str
    kind: str  # "scenario" or "vehicle"
    source: str  # "grid", "zip group N" or "random"
    units: str
    long_name: str


def _scenario_problems(exc: ScenarioError) -> str:
    """The lines of a scenario error without its heading."""
    text = str(exc)
    return text.split("\n", 1)[1].strip() if "\n" in text else text


def _plain(value):
    """Python scalars for numpy ones (the scenario schema is strict about types)."""
    if isinstance(value, np.generic):
        return value.item()
    return value


def _key(value) -> str:
    return json.dumps(value, sort_keys=True, default=str)


class Study:
    """A validated study description, its base scenario and its case table."""

    def __init__(self, schema: StudySchema, text: str, origin: str, folder: Path):
        self.schema = schema
        self.text = text
        self.origin = origin
        self.folder = folder
        self.base_name, self.base_data = _load_base(schema.base, folder)
        self.axes = tuple(self._axis(name, source) for name, source in schema.axis_sources())
        # one factor of the product per grid axis, per zip group and for the random draws
        self._factors: list[dict[str, list]] = [{name: list(values)} for name, values in schema.grid.items()]
        self._factors += [{name: list(values) for name, values in group.items()} for group in schema.zip]
        if schema.random:
            self._factors.append(self.draws)
        self.shape = tuple(len(next(iter(factor.values()))) for factor in self._factors)
        self.case_count = math.prod(self.shape)
        self._checked: dict[tuple[str, str], str | None] = {}

    # -- description ---------------------------------------------------------------------------

    def _axis(self, name: str, source: str) -> Axis:
        try:
            kind, _ = split_name(name)
        except ParameterError as exc:
            raise StudyError(f"study '{self.origin}': axis '{name}' ({source}): {exc}") from None
        units, long_name = units_and_meaning(name)
        return Axis(name, kind, source, units, long_name)

    @property
    def axis_names(self) -> list[str]:
        return [axis.name for axis in self.axes]

    @cached_property
    def draws(self) -> dict[str, list]:
        """The random axes' values, one per draw."""
        random = self.schema.random
        if random is None:
            return {}
        generator = np.random.Generator(np.random.PCG64(random.seed))
        found = {}
        for name, law in random.axes.items():
            if isinstance(law, Uniform):
                found[name] = [float(x) for x in generator.uniform(law.low, law.high, random.cases)]
            elif isinstance(law, Normal):
                found[name] = [float(x) for x in generator.normal(law.mean, law.std, random.cases)]
            elif isinstance(law, Choice):
                weights = None
                if law.weights is not None:
                    weights = np.asarray(law.weights, float) / sum(law.weights)
                picks = generator.choice(len(law.values), size=random.cases, p=weights)
                found[name] = [law.values[int(i)] for i in picks]
        return found

    # -- cases ---------------------------------------------------------------------------------

    def _check_number(self, number: int) -> None:
        if isinstance(number, bool) or not isinstance(number, (int, np.integer)) or not 1 <= number <= self.case_count:
            raise StudyError(f"case {number!r}: the study has cases 1…{self.case_count}")

    def case_values(self, number: int) -> dict:
        """The axis values of case ``number`` (1-based), by axis name."""
        self._check_number(number)
        index = np.unravel_index(int(number) - 1, self.shape) if self.shape else ()
        values = {}
        for k, factor in enumerate(self._factors):
            for name, listed in factor.items():
                values[name] = listed[int(index[k])]
        return {name: _plain(values[name]) for name in self.axis_names}

    def scenario(self, number: int) -> dict:
        """Case ``number`` as a scenario dictionary (base, study overrides, the case's values)."""
        return self._apply({**self.schema.overrides, **self.case_values(number)})

    def _apply(self, values: dict) -> dict:
        data = copy.deepcopy(self.base_data)
        vehicle = dict(data.get("overrides") or {})
        for name, value in values.items():
            try:
                kind, _ = split_name(name)
                if kind == "vehicle":
                    vehicle[name] = value
                else:
                    set_scenario_value(data, name, value)
            except ParameterError as exc:
                raise StudyError(str(exc)) from None
        if vehicle:
            data["overrides"] = vehicle
        return data

    def case_table(self) -> dict[str, list]:
        """Every axis's value in every case, by axis name (case k at position k − 1)."""
        table = {name: [] for name in self.axis_names}
        for number in range(1, self.case_count + 1):
            for name, value in self.case_values(number).items():
                table[name].append(value)
        return table

    # -- checks --------------------------------------------------------------------------------

    def check_base(self) -> None:
        """The base scenario with the study's overrides must be a valid scenario."""
        for name in self.schema.overrides:
            try:
                split_name(name)
            except ParameterError as exc:
                raise StudyError(f"study '{self.origin}': 'overrides': {exc}") from None
        try:
            parse_scenario(self._apply(dict(self.schema.overrides)), origin=self.base_name)
        except ScenarioError as exc:
            raise StudyError(f"study '{self.origin}': the base scenario '{self.base_name}' with the "
                             f"study's overrides is invalid\n  {_scenario_problems(exc)}") from None

    def check_names(self) -> None:
        """Apply every axis's first value alone to the base: an unknown name (or a wrong first
        value) fails here, before the cases are counted or enumerated."""
        first = self.case_values(1)
        for axis in self.axes:
            wrong = self._single(axis.name, first[axis.name])
            if wrong:
                raise StudyError(f"study '{self.origin}': axis '{axis.name}' ({axis.source}), case 1, "
                                 f"value {first[axis.name]!r}: {wrong}")

    def _single(self, name: str, value) -> str | None:
        """What is wrong with one axis value applied alone to the base, or None."""
        key = (name, _key(value))
        if key not in self._checked:
            try:
                parse_scenario(self._apply({**self.schema.overrides, name: value}))
                self._checked[key] = None
            except ScenarioError as exc:
                self._checked[key] = _scenario_problems(exc)
        return self._checked[key]

    def check_cases(self) -> None:
        """Validate every case before anything runs; StudyError lists what is wrong.

        Up to FULL_CHECK_LIMIT cases every case is validated whole. Beyond, every distinct value
        of every axis is validated on the base; a combination of valid values that is invalid
        together then fails its case when it runs, with the message recorded.
        """
        problems: dict[tuple, tuple[str, list[int]]] = {}  # one entry per wrong value or case

        def note(key, number, message):
            problems.setdefault(key, (message, []))[1].append(number)

        if self.case_count <= FULL_CHECK_LIMIT:
            for number in range(1, self.case_count + 1):
                try:
                    parse_scenario(self.scenario(number))
                except ScenarioError as exc:
                    note(*self._diagnose(number, exc))
        else:
            for name, number, value in self._distinct_values():
                wrong = self._single(name, value)
                if wrong:
                    note((name, _key(value)), number, self._value_message(name, number, value, wrong))
        if problems:
            lines = []
            for message, numbers in list(problems.values())[:MAX_REPORTED]:
                more = f" (and {len(numbers) - 1} more cases)" if len(numbers) > 1 else ""
                lines.append(message.replace("\n", "\n    ") + more)
            if len(problems) > MAX_REPORTED:
                lines.append(f"… and {len(problems) - MAX_REPORTED} more problems")
            raise StudyError(f"study '{self.origin}': invalid cases\n  " + "\n  ".join(lines))

    @staticmethod
    def _value_message(name, number, value, wrong) -> str:
        return f"axis '{name}', case {number}, value {value!r}: {wrong}"

    def _diagnose(self, number: int, exc: ScenarioError) -> tuple[tuple, int, str]:
        """(key, case, message) of an invalid case: the axis value at fault, or the combination."""
        values = self.case_values(number)
        for name, value in values.items():
            wrong = self._single(name, value)
            if wrong:
                return (name, _key(value)), number, self._value_message(name, number, value, wrong)
        described = ", ".join(f"{name} = {value!r}" for name, value in values.items())
        return (("case", number), number,
                f"case {number} ({described}): these values are invalid together: {_scenario_problems(exc)}")

    def _distinct_values(self):
        """(axis, first case using it, value) for every distinct value of every axis."""
        for k, factor in enumerate(self._factors):
            for i in range(self.shape[k]):
                index = [0] * len(self.shape)
                index[k] = i
                number = int(np.ravel_multi_index(index, self.shape)) + 1
                for name, listed in factor.items():
                    yield name, number, _plain(listed[i])

    # -- identity ------------------------------------------------------------------------------

    @cached_property
    def hash(self) -> str:
        """SHA-256 of what decides the cases' results: base scenario, overrides, case table, vehicle files.

        Metrics and time series are left out: they are computed from the case files, so changing
        them does not make the finished cases another study's.
        """
        digest = hashlib.sha256()
        definition = {
            "format": FORMAT,
            "base": self.base_data,
            "overrides": self.schema.overrides,
            "axes": [(axis.name, axis.source) for axis in self.axes],
            "grid": self.schema.grid,
            "zip": self.schema.zip,
            "random": self.schema.random.model_dump(mode="json") if self.schema.random else None,
        }
        digest.update(_key(definition).encode())
        digest.update(_key(self.draws).encode())
        for vehicle in sorted(self._vehicles()):
            try:
                digest.update(resolve_vehicle(vehicle).read_bytes())
            except (VehicleError, OSError):
                digest.update(vehicle.encode())  # reported when the case is validated
        return digest.hexdigest()

    def _vehicles(self) -> set[str]:
        found = {str(self.base_data.get("vehicle", "eu07"))}
        if "vehicle" in self.schema.overrides:
            found.add(str(self.schema.overrides["vehicle"]))
        if "vehicle" in self.axis_names:
            found.update(str(v) for v in self.values_of("vehicle"))
        return found

    def values_of(self, name: str) -> list:
        """The values an axis takes (its list, or its draws)."""
        for factor in self._factors:
            if name in factor:
                return factor[name]
        raise StudyError(f"'{name}' is not an axis of this study (axes: {', '.join(self.axis_names)})")


def _load_base(base: str, folder: Path) -> tuple[str, dict]:
    """(name, scenario data) of the base; a relative vehicle path is made absolute."""
    builtins = builtin_scenarios()
    if base in builtins:
        path = builtins[base]
    else:
        path = Path(base) if Path(base).is_absolute() else folder / base
        if not path.is_file():
            raise StudyError(f"'base' = {base!r}: no scenario file {path} and no built-in scenario of that "
                             f"name{suggestion(base, builtins)} (built-in: {', '.join(sorted(builtins))})")
    data = read_toml(path, f"'base' = {base!r}", StudyError)
    vehicle = data.get("vehicle")
    if isinstance(vehicle, str) and vehicle not in builtin_vehicles() and not Path(vehicle).is_absolute():
        data["vehicle"] = str((path.parent / vehicle).resolve())
    return base, data


def parse_study(data: dict, origin: str = "study", folder: Path | None = None, text: str | None = None) -> Study:
    """A study from its description as a dictionary; StudyError names every problem.

    folder: where a relative base scenario path is looked up (the study file's folder).
    """
    if not isinstance(data, dict):
        raise StudyError(f"study '{origin}': a study is a table of keys, not {type(data).__name__}")
    try:
        schema = StudySchema.model_validate(data)
    except ValidationError as exc:
        raise StudyError(f"study '{origin}': invalid study\n  " + "\n  ".join(error_lines(exc, StudySchema))) from None
    if text is None:
        try:
            text = tomli_w.dumps(data)
        except (TypeError, ValueError):
            text = json.dumps(data, sort_keys=True, default=str)
    return Study(schema, text, origin, Path(folder) if folder is not None else Path.cwd())


def load_study(source) -> Study:
    """A study from a TOML path, a dictionary or a :class:`Study` (returned as it is).

    Checks the description's form, the base scenario and every axis name; the values of the
    cases are checked by :meth:`Study.check_cases`.
    """
    if isinstance(source, Study):
        return source
    if isinstance(source, dict):
        study = parse_study(source)
    elif isinstance(source, (str, Path)):
        path = Path(source)
        data = read_toml(path, f"study '{source}'", StudyError)
        study = parse_study(data, str(source), path.parent, path.read_text(encoding="utf-8"))
    else:
        raise StudyError(f"study: a {type(source).__name__} is not a study; give a TOML path or a dict")
    study.check_base()
    study.check_names()
    return study

