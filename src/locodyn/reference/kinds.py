"""The component kinds as they declare themselves: discovered in their package, rendered as tables.

Every module of the package is imported; a kind is a :class:`~locodyn.components.base.Kind`
assigned at the module's top level to ``KIND`` or to a name ending in ``_KIND``. Nothing here
lists the kinds: a new module that declares one appears in the reference.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import types
from dataclasses import dataclass

from ..components.base import Kind
from .markdown import code, first_line, heading, link, table, text_block, value_text
from .physics import PhysicsIndex, kind_anchor

DIRECTIONS = {"in": "in (reads)", "out": "out (writes)", "sum": "sum (owns; others add into it)",
              "add": "add (into another's sum)"}
EVENT_DIRECTIONS = {-1: "falling", 1: "rising", 0: "either"}


@dataclass(frozen=True)
class DeclaredKind:
    module: types.ModuleType
    attribute: str
    kind: Kind


def _declared_names(module: types.ModuleType) -> list[str]:
    """Top-level names assigned in the module's source that name a kind (KIND, *_KIND)."""
    tree = ast.parse(inspect.getsource(module))
    names = []
    for node in tree.body:
        targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(
            node, ast.AnnAssign) else []
        for target in targets:
            if isinstance(target, ast.Name) and (target.id == "KIND" or target.id.endswith("_KIND")):
                names.append(target.id)
    return names


def discover_kinds(package: str = "locodyn.components") -> list[DeclaredKind]:
    """Every kind the package's modules declare, by module name, then in declaration order."""
    root = importlib.import_module(package)
    found = []
    for info in sorted(pkgutil.iter_modules(root.__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{package}.{info.name}")
        for name in _declared_names(module):
            kind = getattr(module, name, None)
            if isinstance(kind, Kind):
                found.append(DeclaredKind(module, name, kind))
    names = [d.kind.name for d in found]
    doubled = sorted({n for n in names if names.count(n) > 1})
    if doubled:
        raise ValueError(f"kind names declared twice: {', '.join(doubled)}")
    return found


def _count(count) -> str:
    return str(count) if isinstance(count, int) else f"one per {count}"


def _parameters(kind: Kind) -> str:
    defaults = any(p.default is not None for p in kind.parameters)
    rows = [[code(p.name), p.units, "yes" if p.discrete else ""]
            + ([value_text(p.default)] if defaults else []) + [p.description] for p in kind.parameters]
    header = ["parameter", "units", "discrete (set between segments)"] + (["default"] if defaults else [])
    return table(header + ["description"], rows)


def _states(kind: Kind) -> str:
    rows = [[code(s.name), s.units, _count(s.count), f"{s.scale:g}", "yes" if s.quadrature else "",
             s.description] for s in kind.states]
    return table(["state", "units", "count", "scale", "quadrature", "description"], rows)


def _ports(kind: Kind) -> str:
    rows = [[code(p.name), DIRECTIONS[p.direction], p.units, _count(p.count), "yes" if p.optional else "",
             p.description] for p in kind.ports]
    return table(["port", "direction", "units", "count", "optional", "description"], rows)


def _stage_notes(stage) -> str:
    notes = []
    if stage.iterations:
        notes.append(f"closes an algebraic loop ({stage.iterations} iterations)")
    if stage.linear:
        notes.append("linear (constant Jacobian block)")
    if stage.rates is not None:
        notes.append("rates of: " + (", ".join(stage.rates) if stage.rates else "none"))
    summary = first_line(getattr(stage.kernel, "__doc__", None))
    if summary:
        notes.append(summary)
    return "; ".join(notes)


def _stages(kind: Kind) -> str:
    rows = [[code(s.name), s.role, ", ".join(s.reads), ", ".join(s.writes), _stage_notes(s)]
            for s in kind.stages]
    return table(["stage", "role", "reads", "writes", "notes"], rows)


def _events(kind: Kind) -> str:
    rows = [[code(e.name), EVENT_DIRECTIONS.get(e.direction, e.direction), e.description]
            for e in kind.events]
    text = table(["event", "root crosses zero", "description"], rows)
    kernel = first_line(getattr(kind.event_kernel, "__doc__", None))
    if kind.event_reads or kernel:
        reads = f" reads {', '.join(code(p) for p in kind.event_reads)}" if kind.event_reads else ""
        text += f"\nThe event kernel{reads}" + (f": {kernel}" if kernel else ".") + "\n"
    return text


def _outputs(kind: Kind) -> str:
    rows = []
    for o in kind.outputs:
        dims = ", ".join(f"{name} ({', '.join(map(str, labels))})" for name, labels in o.dims)
        rows.append([code(o.variable), code(o.source), o.units, o.long_name, dims])
    text = table(["result variable", "from", "units", "long name", "dims inside an instance"], rows)
    if any("{" in o.variable for o in kind.outputs):
        text += ("\n`{label}` is the instance's label; `{entry}`, `{units}`, `{long_name}` come from "
                 "the entries the model builder gives the source port.\n")
    return text


def _physics_list(names: list[str], physics: PhysicsIndex) -> str:
    lines = []
    for name in names:
        doc = physics.docstring(name)
        lines.append(f"- {link(code(name), name)}" + (f": {first_line(doc)}" if first_line(doc) else ""))
    return "\n".join(lines) + "\n"


def render_kind(declared: DeclaredKind, physics: PhysicsIndex, direct: list[str]) -> str:
    """A kind's section; ``direct``: the physics entries its module uses itself (the index
    already holds every kind's references, for the entries reached through them)."""
    kind = declared.kind
    module = declared.module.__name__
    parts = [heading(3, code(kind.name), f"kind {kind.name}"),
             f"Declared as `{module}.{declared.attribute}`.\n",
             text_block(kind.description)]
    for title, present, render in (("Parameters", kind.parameters, _parameters), ("States", kind.states, _states),
                                   ("Ports", kind.ports, _ports), ("Stages", kind.stages, _stages),
                                   ("Events", kind.events, _events), ("Outputs", kind.outputs, _outputs)):
        parts.append(f"**{title}**\n")
        parts.append(render(kind) if present else "none\n")
    if kind.uses_data:
        parts.append("The kind keeps per-instance data in a float64 blob (see its description).\n")
    if kind.hybrid is not None:
        parts.append("**Between integration segments** (`" + kind.hybrid.__qualname__ + "`)\n")
        parts.append(text_block(kind.hybrid.__doc__))
    parts.append("**Physics it uses**\n")
    parts.append(_physics_list(direct, physics) if direct else "none\n")
    through = [name for name in physics.used_by(kind.name) if name not in direct]
    if through:
        parts.append("and through these: " + ", ".join(link(code(n.rsplit(".", 1)[-1]), n) for n in through)
                     + ".\n")
    return "\n".join(parts)


def render_overview(kinds: list[DeclaredKind]) -> str:
    rows = []
    for d in kinds:
        summary = first_line(d.kind.description).removeprefix(f"Component kind ``{d.kind.name}``: ")
        rows.append([link(code(d.kind.name), f"kind {d.kind.name}"), code(d.module.__name__),
                     summary[:1].upper() + summary[1:]])
    return table(["kind", "module", "summary"], rows)


__all__ = ["DeclaredKind", "discover_kinds", "kind_anchor", "render_kind", "render_overview"]
