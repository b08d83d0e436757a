"""The scenario schema (from the pydantic models and the docstrings under their fields) and the
result variables of the built-in scenarios (from their assembled systems' outputs).

A field's docstring is the string literal written under it in the class body; pydantic does not
keep it unless asked to, so it is read from the class's source.
"""

from __future__ import annotations

import ast
import inspect
import textwrap
import types
import typing
from dataclasses import dataclass

import annotated_types
from pydantic import BaseModel
from pydantic.fields import FieldInfo
from pydantic_core import PydanticUndefined

from ..scenario import Scenario, builtin_scenarios, load_scenario
from ..simulation import assemble, run
from .markdown import anchor, code, heading, link, table, text_block, value_text

BOUNDS = ((annotated_types.Gt, "gt", ">"), (annotated_types.Ge, "ge", "≥"),
          (annotated_types.Lt, "lt", "<"), (annotated_types.Le, "le", "≤"))


def field_docstrings(model: type[BaseModel]) -> dict[str, str]:
    """Field name → the docstring written under it, for the model and its bases."""
    found = {}
    for cls in reversed(model.__mro__):
        if not (isinstance(cls, type) and issubclass(cls, BaseModel)) or cls is BaseModel:
            continue
        try:
            tree = ast.parse(textwrap.dedent(inspect.getsource(cls)))
        except (OSError, TypeError):
            continue
        body = tree.body[0].body if tree.body and isinstance(tree.body[0], ast.ClassDef) else []
        for node, after in zip(body, body[1:]):
            if (isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)
                    and isinstance(after, ast.Expr) and isinstance(after.value, ast.Constant)
                    and isinstance(after.value.value, str)):
                found[node.target.id] = inspect.cleandoc(after.value.value)
    return found


def _bounds(metadata) -> list[str]:
    texts = []
    for item in metadata:
        if isinstance(item, FieldInfo):
            texts += _bounds(item.metadata)
            continue
        for cls, attribute, symbol in BOUNDS:
            if isinstance(item, cls):
                texts.append(f"{symbol} {value_text(getattr(item, attribute))}")
        if isinstance(item, annotated_types.MinLen):
            texts.append(f"at least {item.min_length} entries")
        if isinstance(item, annotated_types.MaxLen):
            texts.append(f"at most {item.max_length} entries")
    return texts


def models_of(annotation) -> list[type[BaseModel]]:
    """The pydantic models an annotation can hold (through Annotated, unions, lists, dicts)."""
    origin = typing.get_origin(annotation)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    if origin is None:
        return []
    return [m for arg in typing.get_args(annotation) for m in models_of(arg)]


def _discriminator_value(model: type[BaseModel]) -> str | None:
    for name, info in model.model_fields.items():
        if typing.get_origin(info.annotation) is typing.Literal and len(typing.get_args(info.annotation)) == 1:
            if info.is_required():
                return f"{name} = {value_text(typing.get_args(info.annotation)[0])}"
    return None


def type_text(annotation, sections: dict) -> str:
    """A reader's description of an annotation: number, list of [time, integer], one of … ."""
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is typing.Annotated:
        text = type_text(args[0], sections)
        bounds = _bounds(args[1:])
        return text + (" " + ", ".join(bounds) if bounds else "")
    if origin in (typing.Union, types.UnionType):
        options = [a for a in args if a is not type(None)]
        text = " or ".join(type_text(a, sections) for a in options)
        return text + (", or unset" if len(options) < len(args) else "")
    if origin is typing.Literal:
        return " | ".join(value_text(a) for a in args)
    if origin is list:
        return f"list of {type_text(args[0], sections)}" if args else "list"
    if origin is tuple:
        return "[" + ", ".join(type_text(a, sections) for a in args) + "]"
    if origin is dict:
        return "table" + (f" of {type_text(args[1], sections)}" if args and args[1] is not typing.Any else "")
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        path = sections.get(annotation)
        return link(f"section [{path}]", f"scenario {path} {annotation.__name__}") if path else annotation.__name__
    return {float: "number", int: "integer", str: "text", bool: "true | false", dict: "table",
            list: "list", typing.Any: "any value"}.get(annotation, getattr(annotation, "__name__", str(annotation)))


@dataclass
class Section:
    path: str
    model: type[BaseModel]
    default: BaseModel | None  # the instance used when the section is left out


def sections_of(root: type[BaseModel] = Scenario) -> list[Section]:
    """Every section reachable from the root model's fields, depth first, in field order."""
    found: list[Section] = []

    def walk(model, path, ancestors):
        for name, info in model.model_fields.items():
            for sub in models_of(info.annotation):
                child = f"{path}.{name}" if path else name
                default = info.default if isinstance(info.default, BaseModel) else None
                if sub in ancestors or any(s.model is sub and s.path == child for s in found):
                    continue  # a model that contains itself is documented once
                found.append(Section(child, sub, default))
                walk(sub, child, ancestors | {sub})

    walk(root, "", {root})
    return found


def _default_text(info: FieldInfo) -> str:
    if info.is_required():
        return "**required**"
    if info.default is PydanticUndefined and info.default_factory is not None:
        return value_text(info.default_factory())
    if isinstance(info.default, BaseModel):
        return "the section's defaults"
    return value_text(info.default)


def fields_table(model: type[BaseModel], sections: dict) -> str:
    docs = field_docstrings(model)
    rows = []
    for name, info in model.model_fields.items():
        rows.append([code(name), type_text(info.annotation, sections) + (
            " " + ", ".join(_bounds(info.metadata)) if _bounds(info.metadata) else ""),
            _default_text(info), docs.get(name, info.description or "")])
    return table(["key", "type and bounds", "default", "description"], rows)


def _changed_defaults(section: Section) -> str:
    """What the section's default instance sets unlike its fields' own defaults."""
    if section.default is None:
        return ""
    changed = []
    for name, info in section.model.model_fields.items():
        value = getattr(section.default, name)
        if isinstance(value, BaseModel) or info.is_required():
            continue
        if value != info.default:
            changed.append(f"`{name} = {value_text(value)}`")
    return f"Left out, the section is its defaults with {', '.join(changed)}.\n" if changed else ""


def _own_docstring(model: type[BaseModel]) -> str:
    """The model's docstring as a text block, unless it has none of its own."""
    doc = model.__doc__
    if not doc or any(doc == base.__doc__ for base in model.__mro__[1:]):
        return ""
    return text_block(doc)


def render_scenario_schema() -> str:
    sections = sections_of(Scenario)
    paths = {}
    for s in sections:
        paths.setdefault(s.model, s.path)
    required = [name for name, info in Scenario.model_fields.items() if info.is_required()]
    parts = [f"Required keys: {', '.join(code(k) for k in required)}; every other key has the default "
             f"shown. Unknown keys are refused.\n",
             heading(3, "top level", "scenario top level"),
             _own_docstring(Scenario),
             fields_table(Scenario, paths)]
    for section in sections:
        tag = _discriminator_value(section.model)
        title = code(f"[{section.path}]") + (f" with {code(tag)}" if tag else "")
        parts.append(heading(3, title, f"scenario {section.path} {section.model.__name__}"))
        parts.append(_own_docstring(section.model))
        parts.append(_changed_defaults(section))
        parts.append(fields_table(section.model, paths))
    return "\n".join(p for p in parts if p)


def _variable_kinds(system) -> dict[str, set]:
    """Result variable → the kinds whose outputs fill it."""
    kinds: dict[str, set] = {}
    for instance in system.instances:
        for output in instance.kind.outputs:
            if "{entry}" in output.variable:
                names = [e[0] for e in instance.entries.get(output.source, []) if e is not None]
                variables = [output.variable.format(entry=n, label=instance.label) for n in names]
            else:
                variables = [output.variable.format(label=instance.label)]
            for variable in variables:
                kinds.setdefault(variable, set()).add(instance.kind.name)
    return kinds


def scenario_order() -> list[str]:
    """The built-in scenarios, the default of :func:`locodyn.simulation.run` first."""
    default = inspect.signature(run).parameters["scenario"].default
    return sorted(builtin_scenarios(), key=lambda name: (name != default, name))


def render_results() -> str:
    names = scenario_order()
    variables: dict[str, dict] = {}
    for name in names:
        scenario, _ = load_scenario(name)
        system = assemble(scenario)
        kinds = _variable_kinds(system)
        for output in system.outputs:
            entry = variables.setdefault(output.variable, {
                "dims": ("time",) + tuple(output.dims), "units": output.units,
                "long_name": output.long_name, "kinds": set(), "scenarios": []})
            entry["kinds"] |= kinds.get(output.variable, set())
            entry["scenarios"].append(name)
    rows = []
    for variable, entry in variables.items():
        present = "all" if entry["scenarios"] == names else ", ".join(entry["scenarios"])
        rows.append([code(variable), ", ".join(entry["dims"]), entry["units"], entry["long_name"],
                     ", ".join(link(code(k), f"kind {k}") for k in sorted(entry["kinds"])), present])
    intro = (f"The variables the components declare in the assembled systems of the built-in "
             f"scenarios ({', '.join(code(n) for n in names)}), in the order the first of them "
             f"declares them; in the results every one carries these `units` and `long_name` "
             f"attributes. `locodyn.simulation` adds a few variables no component declares (the "
             f"README's results table lists them).\n")
    return intro + "\n" + table(["variable", "dims", "units", "long name", "from kind", "in scenarios"], rows)


__all__ = ["anchor", "field_docstrings", "render_results", "render_scenario_schema", "sections_of",
           "type_text"]
