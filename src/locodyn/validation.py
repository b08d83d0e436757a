"""Messages for people from pydantic's validation errors: the key, the value, what is allowed.

Shared by every input schema (scenario, vehicle description, studies …), so all inputs answer in
the same words: ``'train.mass' = -5.0: Input should be greater than or equal to 0``,
``unknown key 'train.mas'; did you mean 'mass'? (allowed here: …)``.
"""

from __future__ import annotations

import difflib
import types
import typing

from pydantic import BaseModel, ValidationError


def _models_of(annotation) -> list[type[BaseModel]]:
    """The pydantic models an annotation can be (through Annotated, Optional, unions, lists)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _models_of(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        return [m for arg in typing.get_args(annotation) for m in _models_of(arg)]
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return []


def _containers(annotation) -> list:
    """The dict, list and tuple annotations an annotation can be (through Annotated and Optional)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _containers(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        return [c for arg in typing.get_args(annotation) for c in _containers(arg)]
    return [annotation] if origin in (dict, list, tuple) else []


def _tag_of(model: type[BaseModel], value) -> bool:
    """Whether a Literal field of the model (a union's discriminator) takes ``value``."""
    for info in model.model_fields.values():
        if typing.get_origin(info.annotation) is typing.Literal and value in typing.get_args(info.annotation):
            return True
    return False


def _walk(root: type[BaseModel], loc) -> tuple[str, type[BaseModel] | None]:
    """The key path of a location (union tags left out) and the model at its end."""
    text = ""
    models = [root]
    dict_key = False  # the previous field was a dict of models: this part is one of its keys
    for part in loc:
        if isinstance(part, int):
            text += f"[{part}]"
            continue
        if dict_key:
            text += f".{part}"
            dict_key = False
            continue
        owners = [m for m in models if part in m.model_fields]
        tagged = [m for m in models if _tag_of(m, part)]
        if not owners and tagged:  # a discriminated union's tag: not a key the user wrote
            models = tagged
            continue
        text += f".{part}" if text else str(part)
        if not owners:
            models = []
            continue
        inner = []
        for owner in owners:
            annotation = owner.model_fields[part].annotation
            inner += _models_of(annotation)
            for container in _containers(annotation):  # dict[str, Model], list[Model]
                for arg in typing.get_args(container):
                    inner += _models_of(arg)
                dict_key = dict_key or typing.get_origin(container) is dict
        models = list(dict.fromkeys(inner))
    return text, (models[0] if len(models) == 1 else None)


def describe_error(error: dict, root: type[BaseModel]) -> str:
    """One line for one pydantic error of a document validated against ``root``."""
    loc = error["loc"]
    key, _ = _walk(root, loc)
    kind = error["type"]
    if kind == "extra_forbidden":
        _, parent = _walk(root, loc[:-1])
        allowed = list(parent.model_fields) if parent else []
        return f"unknown key '{key}'{suggestion(str(loc[-1]), allowed)}" + (
            f" (allowed here: {', '.join(allowed)})" if allowed else "")
    if kind == "missing":
        return f"missing key '{key}'"
    message = error["msg"].removeprefix("Value error, ")
    value = error.get("input")
    if value is not None and not isinstance(value, (dict, BaseModel)):
        return f"'{key}' = {value!r}: {message}"
    return f"'{key}': {message}" if key else message


def suggestion(name: str, allowed) -> str:
    """'; did you mean 'x'?' for a near miss among the allowed names, else ''."""
    close = difflib.get_close_matches(name, list(allowed), n=1)
    return f"; did you mean '{close[0]}'?" if close else ""


def error_lines(exc: ValidationError, root: type[BaseModel]) -> list[str]:
    return [describe_error(e, root) for e in exc.errors(include_url=False)]
