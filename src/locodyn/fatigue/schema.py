"""Shared pieces of the durability input schemas: sourced values and readable validation errors."""

from __future__ import annotations

import difflib
import tomllib
from pathlib import Path
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError

from .errors import DurabilityError


class Strict(BaseModel):
    """A table of a durability file: unknown keys are errors, numbers must be numbers and finite."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


class Value(Strict):
    """A parameter value with its units and its source (a document, or "assumed: reason")."""

    value: float
    units: str
    source: Annotated[str, Field(min_length=1)]


def _units_check(allowed: tuple[str, ...]):
    def check(entry: Value) -> Value:
        if entry.units not in allowed:
            raise ValueError(f"units = {entry.units!r}: allowed {' or '.join(map(repr, allowed))}")
        return entry

    return AfterValidator(check)


def _positive(entry: Value) -> Value:
    if not entry.value > 0:
        raise ValueError(f"value = {entry.value!r}: must be > 0")
    return entry


def _non_negative(entry: Value) -> Value:
    if entry.value < 0:
        raise ValueError(f"value = {entry.value!r}: must be ≥ 0")
    return entry


def measured(*units: str, positive: bool = True, non_negative: bool = False):
    """A Value annotation whose units must be one of ``units`` and whose value is > 0 (or ≥ 0)."""
    checks = [_units_check(units)]
    if non_negative:
        checks.append(AfterValidator(_non_negative))
    elif positive:
        checks.append(AfterValidator(_positive))
    return Annotated[Value, *checks]


def _key_path(loc) -> str:
    text = ""
    for part in loc:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            text += f".{part}" if text else str(part)
    return text


def _inner_model(annotation):
    """The BaseModel class inside an annotation (X, X | None, list[X], dict[str, X]), or None."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for argument in getattr(annotation, "__args__", ()):
        found = _inner_model(argument)
        if found is not None:
            return found
    return None


def _model_at(model: type[BaseModel], loc):
    """The table model at a location, stepping over list indices and dictionary keys."""
    container = False
    for part in loc:
        if model is None:
            return None
        field = model.model_fields.get(part) if isinstance(part, str) else None
        if field is not None:
            annotation = field.annotation
            inner = _inner_model(annotation)
            container = inner is not None and inner is not annotation and (
                getattr(annotation, "__origin__", None) in (list, dict))
            model = inner
        elif container:  # an index into a list or a key of a dict of tables
            container = False
        else:
            return None
    return model


def describe(errors, root: type[BaseModel]) -> list[str]:
    """One line per pydantic error: the key, the value and what is allowed."""
    lines = []
    for error in errors:
        key = _key_path(error["loc"])
        kind = error["type"]
        if kind == "extra_forbidden":
            parent = _model_at(root, error["loc"][:-1])
            allowed = list(parent.model_fields) if parent else []
            close = difflib.get_close_matches(str(error["loc"][-1]), allowed, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            listing = f" (allowed here: {', '.join(allowed)})" if allowed else ""
            lines.append(f"unknown key '{key}'{hint}{listing}")
            continue
        if kind == "missing":
            lines.append(f"missing key '{key}'")
            continue
        message = error["msg"].removeprefix("Value error, ")
        value = error.get("input")
        if value is not None and not isinstance(value, dict):
            lines.append(f"'{key}' = {value!r}: {message}")
        else:
            lines.append(f"'{key}': {message}" if key else message)
    return lines


def validate(model: type[BaseModel], data: dict, origin: str):
    """model.model_validate(data), with every problem in one DurabilityError."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        lines = describe(exc.errors(include_url=False), model)
        raise DurabilityError(f"{origin}: invalid\n  " + "\n  ".join(lines)) from None


def read_toml(path: Path, what: str) -> dict:
    """A TOML file as a dictionary, or a DurabilityError naming the file."""
    if not path.is_file():
        raise DurabilityError(f"{what} '{path}': no such file")
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise DurabilityError(f"{what} '{path}': cannot read the file: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise DurabilityError(f"{what} '{path}': not valid TOML: {exc}") from None
